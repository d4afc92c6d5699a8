"""Parameter sweeps (vbi.sweep) and Monte Carlo, serially, on Dask's synchronous scheduler and
on a local cluster of two worker processes: the same bits everywhere; the store resumes."""

import os
import sys
from pathlib import Path

import numpy as np
import pytest

import vbi
from vbi import Irregularity, etdm, monte_carlo, paper_problem
from vbi.stochastic.montecarlo import combine_batches, monte_carlo_batch

xr = pytest.importorskip("xarray")
distributed = pytest.importorskip("distributed")
threadpoolctl = pytest.importorskip("threadpoolctl")

import cloudpickle  # noqa: E402  (a dependency of distributed)

# the builds below are defined in this test module, which the workers cannot import
cloudpickle.register_pickle_by_value(sys.modules[__name__])

DT = 0.05  # s: small crossings (the sweep machinery is tested, not the physics of the band)
OUTPUTS = ["bridge_midspan", "body_bounce_acc", "contact_force"]
GRID = {"speed": [20.0, 35.0], "model": ["simplified", "conventional"]}


def fast_problem(speed, model="simplified"):
    return paper_problem(model, speed=speed, dt=DT)


@pytest.fixture(scope="module")
def cluster_client():
    import dask

    # the scheduler does not reschedule a task whose worker died: sweep's retries do
    with dask.config.set({"distributed.scheduler.allowed-failures": 0}):
        cluster = vbi.studies.local_cluster(2, dashboard_address=None)  # 2 processes × 1 thread
    client = distributed.Client(cluster)
    assert len(client.scheduler_info()["workers"]) == 2
    assert all(env == ("1", None) for env in client.run(
        lambda: (os.environ.get("OPENBLAS_NUM_THREADS"), os.environ.get("MALLOC_TRIM_THRESHOLD_"))).values())
    yield client
    client.close()
    cluster.close()


@pytest.fixture(scope="module")
def serial_sweep():
    return vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, progress=False)


# ---------------------------------------------------------------- the Dataset
def test_dataset_layout_values_and_provenance(serial_sweep):
    ds = serial_sweep
    assert dict(ds.sizes) == {"speed": 2, "model": 2, "time": fast_problem(20.0).n_steps + 1, "axle": 4}
    assert ds["bridge_midspan_std"].dims == ("speed", "model", "time")
    assert ds["contact_force_std"].dims == ("speed", "model", "time", "axle")
    assert ds["contact_force_peak"].dims == ("speed", "model", "axle")
    # each point is the ETDM of its problem, bit for bit (one BLAS thread, as in the sweep)
    for v in GRID["speed"]:
        for m in GRID["model"]:
            p = fast_problem(v, m)
            with threadpoolctl.threadpool_limits(1):
                ref = etdm(p, outputs=OUTPUTS)
            point = ds.sel(speed=v, model=m)
            n = p.n_steps + 1
            for name in OUTPUTS:
                np.testing.assert_array_equal(point[f"{name}_std"].values[:n], ref.std[name])
                np.testing.assert_array_equal(point[f"{name}_mean"].values[:n], ref.mean[name])
                # the common time axis is NaN-padded after the shorter crossing ends
                assert np.all(np.isnan(point[f"{name}_std"].values[n:]))
                assert point[f"{name}_peak_std"].values.tolist() == np.max(ref.std[name], axis=0).tolist()
                np.testing.assert_array_equal(point[f"{name}_peak"].values,
                                              np.max(np.abs(ref.mean[name]) + 3 * ref.std[name], axis=0))
            assert float(point.duration) == p.duration and int(point.n_steps) == p.n_steps
            np.testing.assert_array_equal(ds.time.values[:n], p.t)
    assert ds["bridge_midspan_std"].attrs["units"] == "m"
    assert ds["body_bounce_acc_peak"].attrs == {
        "units": "m s-2", "long_name": "peak over time of |mean| + 3 std of car-body vertical acceleration"}
    assert ds["contact_force_mean"].attrs["units"] == "N"
    assert ds.time.attrs["units"] == "s" and ds.vehicle_speed.attrs["units"] == "m s-1"
    a = ds.attrs
    assert a["vbi_version"] == vbi.__version__ and a["method"] == "etdm" and a["dt"] == DT
    assert a["spectrum"] == repr(Irregularity()) and a["build"].endswith("fast_problem")
    assert '"etdm_method":"auto"' in a["options"]


def test_netcdf_round_trip_is_lossless_and_out_is_never_overwritten(serial_sweep, tmp_path):
    path = vbi.save_sweep(serial_sweep, tmp_path / "sweep.nc")
    xr.testing.assert_identical(vbi.load_sweep(path), serial_sweep)
    calls = []

    def counting(speed, model):
        calls.append(speed)
        return fast_problem(speed, model)

    before = path.read_bytes()
    with pytest.raises(ValueError, match="sweep.nc' exists; pass overwrite=True"):
        vbi.sweep(counting, GRID, outputs=OUTPUTS, out=path, progress=False)
    assert calls == [] and path.read_bytes() == before  # refused before anything ran
    ds = vbi.sweep(fast_problem, {"speed": [20.0]}, outputs=["bridge_midspan"], out=path, overwrite=True,
                   progress=False)
    xr.testing.assert_identical(vbi.load_sweep(path), ds)
    assert [p.name for p in tmp_path.iterdir()] == ["sweep.nc"]  # no temporary file left


def test_explicit_points_and_object_axes_with_labels():
    # explicit points: one `point` dimension, each name a coordinate on it
    pts = [{"speed": 20.0, "model": "simplified"}, {"speed": 30.0, "model": "conventional"}]
    ds = vbi.sweep(fast_problem, pts, outputs=["bridge_midspan"], progress=False)
    assert ds["bridge_midspan_std"].dims == ("point", "time")
    assert ds.model.values.tolist() == ["simplified", "conventional"] and ds.speed.dims == ("point",)
    # a spectrum axis given as label → object; build returns (Problem, spectrum).
    # ETDM is linear in the covariance: std scales with sqrt(gamma) (to rounding)
    spectra = {"paper": Irregularity(), "4x": Irregularity(gamma=4e-4)}
    ds = vbi.sweep(lambda speed, spectrum: (fast_problem(speed), spectrum),
                   {"speed": [20.0], "spectrum": spectra}, outputs=["bridge_midspan", "body_bounce_acc"],
                   progress=False)
    assert ds.spectrum.values.tolist() == ["paper", "4x"]
    assert ds.spectrum_repr.values[0, 1] == repr(spectra["4x"]) and ds.attrs["spectrum"].startswith("varies")
    for name in ("bridge_midspan", "body_bounce_acc"):
        s = ds[f"{name}_peak_std"].sel(speed=20.0)
        assert float(s.sel(spectrum="4x") / s.sel(spectrum="paper")) == pytest.approx(2.0, rel=1e-9)
        # the mean does not depend on the spectrum
        np.testing.assert_allclose(ds[f"{name}_mean"].sel(spectrum="4x"),
                                   ds[f"{name}_mean"].sel(spectrum="paper"), rtol=1e-12, atol=0)


def test_pem_sweep_agrees_with_etdm_and_crossings_of_other_dt_share_one_time_axis(serial_sweep):
    pem = vbi.sweep(fast_problem, GRID, analysis="pem", n_frequencies=256, outputs=OUTPUTS[:2],
                    progress=False)
    assert '"n_frequencies":256' in pem.attrs["options"] and pem.attrs["method"] == "pem"
    # the same discrete system; PEM's midpoint quadrature of the band, 256 cells: measured
    # agreement 8e-5 for the peak std of the deflection, 1e-7 for the body acceleration
    for name in OUTPUTS[:2]:
        np.testing.assert_allclose(pem[f"{name}_peak_std"], serial_sweep[f"{name}_peak_std"], rtol=1e-3)
    ds = vbi.sweep(lambda speed, dt: paper_problem(speed=speed, dt=dt), {"speed": [20.0], "dt": [0.05, 0.04]},
                   outputs=["bridge_midspan"], progress=False, time_axis="union")
    assert ds.attrs["dt"].startswith("varies") and ds.time_step.values.tolist() == [[0.05, 0.04]]
    t = ds.time.values
    assert np.all(np.diff(t) > 0) and {0.04, 0.05, 0.08, 0.1}.issubset(set(np.round(t, 12)))
    at_05 = ds.bridge_midspan_std.sel(dt=0.05)
    assert np.isnan(at_05.sel(time=0.04, method="nearest"))  # not an instant of the dt = 0.05 s run
    assert not np.isnan(at_05.sel(time=0.05, method="nearest"))


def test_bad_input_is_refused_clearly(tmp_path):
    with pytest.raises(ValueError, match="grid is empty"):
        vbi.sweep(fast_problem, {})
    with pytest.raises(ValueError, match=r"grid\['speed'\] is empty"):
        vbi.sweep(fast_problem, {"speed": []})
    with pytest.raises(ValueError, match="grid is empty"):
        vbi.sweep(fast_problem, [])
    with pytest.raises(ValueError, match="must be a sequence of values"):
        vbi.sweep(fast_problem, {"speed": 20.0})
    with pytest.raises(ValueError, match="repeated values"):
        vbi.sweep(fast_problem, {"speed": [20.0, 20.0]})
    with pytest.raises(ValueError, match="client must be None .* or a dask.distributed.Client, got str"):
        vbi.sweep(fast_problem, {"speed": [20.0]}, client="tcp://localhost:8786")
    with pytest.raises(ValueError, match="client must be"):
        monte_carlo(fast_problem(20.0), n_samples=4, client=object())
    with pytest.raises(ValueError, match=r"unknown option\(s\) \['n_samples'\] for analysis='etdm'"):
        vbi.sweep(fast_problem, {"speed": [20.0]}, n_samples=10)
    with pytest.raises(ValueError, match="analysis must be one of"):
        vbi.sweep(fast_problem, {"speed": [20.0]}, analysis="fem")
    with pytest.raises(ValueError, match="has no stable label"):
        vbi.sweep(fast_problem, {"speed": [20.0], "thing": [object()]})
    # a value build rejects: the error names the grid point; nothing is written to out
    out = tmp_path / "s.nc"
    with pytest.raises(ValueError,
                       match=r"grid point \{speed=-5.0\}: ValueError: speed must be a finite number > 0"):
        vbi.sweep(fast_problem, {"speed": [20.0, -5.0]}, out=out, progress=False)
    assert not out.exists()
    with pytest.raises(ValueError,
                       match=r"grid point \{speed=20.0\}: ValueError: build must return a vbi.Problem"):
        vbi.sweep(lambda speed: "a problem", {"speed": [20.0]})


def test_without_the_studies_extra_sweep_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "xarray", None)  # import xarray now raises ImportError
    with pytest.raises(ImportError, match=r"vbi.sweep needs .*'xarray'.*pip install 'vbi\[studies\]'"):
        vbi.sweep(fast_problem, {"speed": [20.0]})
    monkeypatch.setitem(sys.modules, "dask", None)
    with pytest.raises(ImportError, match=r"'dask'.*pip install 'vbi\[studies\]'"):
        monte_carlo(fast_problem(20.0), n_samples=4, client="synchronous", progress=False)


# ---------------------------------------------------------------- the store
class Interrupting:
    """A build that counts its calls and, when armed, raises at one speed."""

    def __init__(self, fail_at=None):
        self.calls, self.fail_at = [], fail_at

    def __call__(self, speed, model):
        self.calls.append((speed, model))
        if speed == self.fail_at:
            raise RuntimeError("interrupted")
        return fast_problem(speed, model)


def test_an_interrupted_stored_sweep_resumes_and_equals_an_uninterrupted_one(tmp_path, serial_sweep):
    grid = {"speed": [20.0, 35.0, 50.0], "model": ["simplified", "conventional"]}
    store = tmp_path / "points"
    build = Interrupting(fail_at=50.0)
    with pytest.raises(RuntimeError, match=r"grid point \{speed=50.0, model='simplified'\}: RuntimeError"):
        vbi.sweep(build, grid, outputs=OUTPUTS, store=store, progress=False)
    assert len(build.calls) == 5 and len(list(store.glob("*.nc"))) == 4  # 4 finished, 1 failed
    build.fail_at = None
    build.calls.clear()
    resumed = vbi.sweep(build, grid, outputs=OUTPUTS, store=store, progress=False)
    assert build.calls == [(50.0, "simplified"), (50.0, "conventional")]  # only the missing points
    build.calls.clear()
    uninterrupted = vbi.sweep(build, grid, outputs=OUTPUTS, progress=False)
    xr.testing.assert_identical(resumed, uninterrupted)
    xr.testing.assert_equal(resumed.sel(speed=[20.0, 35.0]), serial_sweep)  # attrs differ: the build
    # a rerun computes nothing; other options are other points
    build.calls.clear()
    xr.testing.assert_identical(vbi.sweep(build, grid, outputs=OUTPUTS, store=store, progress=False), resumed)
    assert build.calls == []
    vbi.sweep(build, {"speed": [20.0], "model": ["simplified"]}, outputs=OUTPUTS, store=store,
              variant="marching", progress=False)
    assert build.calls == [(20.0, "simplified")]


# ---------------------------------------------------------------- the same bits anywhere
def test_etdm_sweep_on_a_cluster_and_the_synchronous_scheduler_equals_serial(serial_sweep, cluster_client):
    on_cluster = vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, client=cluster_client, points_per_task=1,
                           progress=False)
    xr.testing.assert_identical(on_cluster, serial_sweep)
    batched = vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, client=cluster_client, points_per_task=3,
                        progress=False)
    xr.testing.assert_identical(batched, serial_sweep)
    synchronous = vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, client="synchronous", progress=False)
    xr.testing.assert_identical(synchronous, serial_sweep)


def test_a_store_written_on_a_cluster_resumes_serially_to_the_same_dataset(serial_sweep, cluster_client,
                                                                          tmp_path):
    store = tmp_path / "points"
    vbi.sweep(fast_problem, {"speed": [20.0], "model": GRID["model"]}, outputs=OUTPUTS, client=cluster_client,
              store=store, points_per_task=1, progress=False)  # two points on two workers
    assert len(list(store.glob("*.nc"))) == 2
    resumed = vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, store=store, progress=False)
    xr.testing.assert_identical(resumed, serial_sweep)


def test_monte_carlo_is_the_same_for_any_workers_and_batch_order(cluster_client):
    p = fast_problem(20.0)
    kw = dict(n_samples=30, batch_size=7, rng=11, solver="direct",
              outputs=["bridge_midspan", "body_bounce_acc"], progress=False)
    serial = monte_carlo(p, **kw)
    assert serial.info["n_batches"] == 5
    for client in (cluster_client, "synchronous"):
        other = monte_carlo(p, client=client, **kw)
        for name in kw["outputs"]:
            np.testing.assert_array_equal(other.mean[name], serial.mean[name])
            np.testing.assert_array_equal(other.std[name], serial.std[name])
    # the batches, run in any order, combine in batch order to the same bits
    seeds = np.random.SeedSequence(11).spawn(5)
    sizes = [7, 7, 7, 7, 2]
    with threadpoolctl.threadpool_limits(1):
        batches = [monte_carlo_batch(p, Irregularity(), b, seeds[b], sizes[b], kw["outputs"], "direct")
                   for b in (4, 2, 0, 3, 1)]
    mean, std = combine_batches(batches)
    for name in kw["outputs"]:
        np.testing.assert_array_equal(mean[name], serial.mean[name])
        np.testing.assert_array_equal(std[name], serial.std[name])


def test_monte_carlo_sweep_on_a_cluster_equals_serial(cluster_client):
    kw = dict(analysis="mcs", outputs=["bridge_midspan", "contact_force"], n_samples=8, batch_size=4, rng=3,
              solver="direct", progress=False)
    serial = vbi.sweep(fast_problem, {"speed": [20.0, 30.0]}, **kw)
    xr.testing.assert_identical(vbi.sweep(fast_problem, {"speed": [20.0, 30.0]}, client=cluster_client, **kw),
                                serial)
    assert serial.attrs["seed"] == 3 and serial.attrs["n_samples"] == 8
    # every point uses the same seed (common random numbers): the 20 m/s point is monte_carlo's
    with threadpoolctl.threadpool_limits(1):
        ref = monte_carlo(fast_problem(20.0), n_samples=8, batch_size=4, rng=3, solver="direct",
                          outputs=kw["outputs"], progress=False)
    n = fast_problem(20.0).n_steps + 1
    np.testing.assert_array_equal(serial["contact_force_std"].sel(speed=20.0).values[:n],
                                  ref.std["contact_force"])


def dying_build(speed, marker):
    """Kills its worker process the first time it runs on a worker (marker file absent)."""
    path = Path(marker)
    if not path.exists() and os.getpid() != int(path.with_suffix(".pid").read_text()):
        path.write_text("died once")
        os._exit(1)
    return fast_problem(speed)


def test_a_lost_worker_is_retried_never_dropped(cluster_client, tmp_path):
    (tmp_path / "m1.pid").write_text(str(os.getpid()))
    (tmp_path / "m2.pid").write_text(str(os.getpid()))
    grid = {"speed": [20.0, 30.0]}
    serial = vbi.sweep(dying_build, {**grid, "marker": [str(tmp_path / "m1")]}, outputs=["bridge_midspan"],
                       progress=False)
    assert not (tmp_path / "m1").exists()  # in this process the build does not die
    with pytest.raises(RuntimeError, match=r"lost 1 time\(s\) .* grid point \{speed="):
        vbi.sweep(dying_build, {**grid, "marker": [str(tmp_path / "m2")]}, outputs=["bridge_midspan"],
                  client=cluster_client, retries=0, points_per_task=2, progress=False)
    (tmp_path / "m2").unlink()
    again = vbi.sweep(dying_build, {**grid, "marker": [str(tmp_path / "m2")]}, outputs=["bridge_midspan"],
                      client=cluster_client, retries=1, points_per_task=2, progress=False)
    assert (tmp_path / "m2").exists()  # a worker did die, and its point was recomputed
    np.testing.assert_array_equal(again["bridge_midspan_std"].values, serial["bridge_midspan_std"].values)


def test_a_sweep_warns_once_about_unresolved_points():
    import warnings

    from vbi.studies.builds import SpeedBuild

    build = SpeedBuild("simplified", "m/s", "eq56", dict(dt=0.05))
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        vbi.sweep(build, {"speed": [20.0, 30.0]}, outputs=["bridge_midspan"], progress=False)
    resolution = [w for w in caught if issubclass(w.category, vbi.ResolutionWarning)]
    assert len(resolution) == 1
    assert "2 of 2 sweep points" in str(resolution[0].message)
    assert "dt <= 0.005236 s (at v = 30 m/s)" in str(resolution[0].message)
