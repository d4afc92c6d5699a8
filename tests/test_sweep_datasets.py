"""A sweep is assembled from its points' own Datasets (their statistics' to_dataset()): the
assembled values, coordinates and attributes are the points', the store keeps those
Datasets (format 3) and resumes to the same Dataset (tests/test_sweep.py: the workers do
not matter, and a store written on a cluster resumes serially to the same Dataset)."""

import json
import warnings

import numpy as np
import pytest

import vbi
from vbi import paper_problem
from vbi.studies.builds import SpeedBuild
from vbi.studies.grid import point_key

xr = pytest.importorskip("xarray")
pytest.importorskip("h5netcdf")
threadpoolctl = pytest.importorskip("threadpoolctl")

DT = 0.05  # s: small crossings (the assembly is tested, not the physics)
OUTPUTS = ["bridge_midspan", "body_bounce_acc", "contact_force"]
GRID = {"speed": [20.0, 35.0], "model": ["simplified", "conventional"]}


def fast_problem(speed, model="simplified", dt=DT):
    return paper_problem(model, speed=speed, dt=dt)


class Counting:
    """A build that records its calls."""

    def __init__(self):
        self.calls = []

    def __call__(self, speed, model="simplified", dt=DT):
        self.calls.append((speed, model, dt))
        return fast_problem(speed, model, dt)


def _store_files(store):
    return {p.name: xr.load_dataset(p, engine="h5netcdf") for p in sorted(store.glob("*.nc"))}


@pytest.fixture(scope="module")
def stored(tmp_path_factory):
    store = tmp_path_factory.mktemp("store")
    ds = vbi.sweep(fast_problem, GRID, outputs=OUTPUTS, store=store, progress=False)
    return ds, store


def test_the_assembled_sweep_is_the_points_own_datasets(stored):
    ds, store = stored
    for v in GRID["speed"]:
        for m in GRID["model"]:
            p = fast_problem(v, m)
            with threadpoolctl.threadpool_limits(1):  # as in the sweep
                ref = vbi.etdm(p, outputs=OUTPUTS, progress=False).to_dataset()
            point = ds.sel(speed=v, model=m).isel(time=slice(0, p.n_steps + 1))
            for name in OUTPUTS:
                for kind in ("mean", "std"):
                    var = f"{name}_{kind}"
                    np.testing.assert_array_equal(point[var].values, ref[var].values)  # bit for bit
                    assert point[var].attrs == ref[var].attrs  # units, long name, output, deck position
                    assert np.isnan(ds[var].sel(speed=v, model=m).values[p.n_steps + 1:]).all()
            np.testing.assert_array_equal(point.time.values, ref.time.values)
            assert ds.time.attrs == ref.time.attrs and ds.axle.attrs == ref.axle.attrs
            assert float(point.vehicle_speed) == p.speed and int(point.n_steps) == p.n_steps
            assert float(point.time_step) == p.dt and float(point.duration) == p.duration
    assert ds.bridge_midspan_mean.attrs["deck_position"] == 50.0  # the paper's 100 m span
    # each stored file is that point's Dataset, with the store's own attributes
    files = _store_files(store)
    assert len(files) == 4
    for f in files.values():
        assert f.attrs["store_format"] == 3 and f.attrs["analysis"] == "etdm"
        point = json.loads(f.attrs["point"])
        sel = ds.sel(**point).isel(time=slice(0, f.sizes["time"]))
        assert sorted(f.data_vars) == sorted(f"{o}_{k}" for o in OUTPUTS for k in ("mean", "std"))
        for var in f.data_vars:
            # the sweep's own coordinates (grid, front axle position, varying problem inputs) aside
            extra = [c for c in sel[var].coords if c not in f[var].coords]
            assert {"speed", "model", "front_axle_position"} <= set(extra)
            xr.testing.assert_identical(sel[var].drop_vars(extra), f[var])


def test_a_partial_store_resumes_to_the_same_dataset(stored, tmp_path):
    full, store = stored
    partial = tmp_path / "partial"
    partial.mkdir()
    for name in sorted(p.name for p in store.glob("*.nc"))[:2]:  # two of the four points
        (partial / name).write_bytes((store / name).read_bytes())
    build = Counting()
    resumed = vbi.sweep(build, GRID, outputs=OUTPUTS, store=partial, progress=False)
    assert len(build.calls) == 2  # only the missing points
    xr.testing.assert_identical(resumed.drop_attrs(deep=False), full.drop_attrs(deep=False))
    assert {k: v for k, v in resumed.attrs.items() if k != "build"} == \
        {k: v for k, v in full.attrs.items() if k != "build"}
    # the points stored by the resumed run are those of the full run, bit for bit
    mine, theirs = _store_files(partial), _store_files(store)
    assert mine.keys() == theirs.keys()
    for name in mine:
        xr.testing.assert_identical(mine[name].drop_attrs(deep=False), theirs[name].drop_attrs(deep=False))
        assert mine[name].attrs.keys() == theirs[name].attrs.keys()
        assert {k: v for k, v in mine[name].attrs.items() if k != "elapsed"} == \
            {k: v for k, v in theirs[name].attrs.items() if k != "elapsed"}  # elapsed: wall-clock
    # a file that is unreadable is recomputed, with a warning, to the same Dataset
    victim = sorted(partial.glob("*.nc"))[0]
    victim.write_bytes(b"not netCDF")
    build.calls.clear()
    with pytest.warns(UserWarning, match="is unreadable"):
        again = vbi.sweep(build, GRID, outputs=OUTPUTS, store=partial, progress=False)
    assert len(build.calls) == 1
    xr.testing.assert_identical(again, resumed)


def test_a_resampled_sweep_resumes_to_the_same_dataset(tmp_path):
    grid = {"speed": [20.0], "dt": [0.05, 0.02]}
    build = Counting()
    fresh = vbi.sweep(build, grid, outputs=["bridge_midspan"], progress=False)
    store = tmp_path / "s"
    vbi.sweep(build, {"speed": [20.0], "dt": [0.05]}, outputs=["bridge_midspan"], store=store, progress=False)
    build.calls.clear()
    resumed = vbi.sweep(build, grid, outputs=["bridge_midspan"], store=store, progress=False)
    assert build.calls == [(20.0, "simplified", 0.02)]
    xr.testing.assert_identical(resumed, fresh)
    assert "interpolated" in fresh.attrs["time_axis"]


def test_a_store_of_the_older_format_is_refused_before_anything_runs(tmp_path):
    store = tmp_path / "old"
    store.mkdir()
    build = Counting()
    vbi.sweep(build, {"speed": [20.0]}, outputs=["bridge_midspan"], store=store, progress=False)
    (new_file,) = store.glob("*.nc")
    # a format-2 file of the same point, named as the previous release named it
    from vbi.studies.sweeps import _method_options

    options = _method_options("etdm", {})
    old = point_key({"speed": 20.0}, "etdm", ["bridge_midspan"], options, store_format=2)
    assert old + ".nc" != new_file.name
    (store / f"{old}.nc").write_bytes(b"a format-2 point")
    build.calls.clear()
    with pytest.raises(ValueError, match=rf"holds 1 point\(s\) of this sweep in store format 2 "
                                         rf"\(e.g. {old}.nc\).*pass a new store directory"):
        vbi.sweep(build, {"speed": [20.0]}, outputs=["bridge_midspan"], store=store, progress=False)
    assert build.calls == []


def test_trains_label_their_axles_with_cars():
    def build(speed, n_cars):
        return SpeedBuild("simplified", "m/s", "eq56", {"dt": 0.1}, train="ice3", n_cars=n_cars)(speed)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        one = vbi.sweep(build, {"speed": [30.0], "n_cars": [2]}, outputs=["contact_force"], progress=False)
        two = vbi.sweep(build, {"speed": [30.0], "n_cars": [1, 2]}, outputs=["contact_force"], progress=False)
    assert one.car.dims == ("axle",) and one.car.values.tolist() == [1, 1, 1, 1, 2, 2, 2, 2]
    assert two.car.dims == ("speed", "n_cars", "axle")
    assert two.car.values.tolist() == [[[1, 1, 1, 1, 0, 0, 0, 0], [1, 1, 1, 1, 2, 2, 2, 2]]]
    # the one-car point has NaN on the axles it does not have
    assert np.isnan(two.contact_force_std.sel(n_cars=1).values[..., 4:]).all()
    np.testing.assert_array_equal(two.contact_force_std.sel(n_cars=[2]).values, one.contact_force_std.values)


def test_a_sweep_point_plots_as_its_statistics_do(stored):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ds, _ = stored
    p = fast_problem(35.0, "conventional")  # the shorter crossing: NaN-padded on the common axis
    with threadpoolctl.threadpool_limits(1):
        ref = vbi.etdm(p, outputs=OUTPUTS, progress=False)
    for name, axle in (("bridge_midspan", None), ("contact_force", 2)):
        mine = vbi.studies.plot_sweep_point(ds, name, speed=35.0, model="conventional", axle=axle)
        theirs = ref.plot(name, axle=axle)
        lines_a, lines_b = mine.get_lines(), theirs.get_lines()
        assert len(lines_a) == len(lines_b) > 0
        for a, b in zip(lines_a, lines_b):
            np.testing.assert_array_equal(a.get_xydata(), b.get_xydata())  # the same curve
        (band_a,), (band_b,) = mine.collections, theirs.collections
        np.testing.assert_array_equal(band_a.get_paths()[0].vertices, band_b.get_paths()[0].vertices)
        assert mine.get_ylabel() == theirs.get_ylabel() and mine.get_xlim() == theirs.get_xlim()
        plt.close("all")
    with pytest.raises(KeyError, match=r"no output 'bridge_midspan_acc' in the sweep; outputs: \['body"):
        vbi.studies.plot_sweep_point(ds, "bridge_midspan_acc", speed=35.0, model="conventional")
    with pytest.raises(ValueError, match=r"select one point: give a value for \['model'\]"):
        vbi.studies.plot_sweep_point(ds, "bridge_midspan", speed=35.0)
    with pytest.raises(ValueError, match=r"\['velocity'\] are not grid dimensions"):
        vbi.studies.plot_sweep_point(ds, "bridge_midspan", velocity=35.0, model="conventional")
    # a value off the grid: the grid's values, not xarray's KeyError with its method= hint
    with pytest.raises(ValueError, match=r"speed=36.0 is not a point of the sweep's grid .* "
                                         r"speed takes the values \[20.0, 35.0\]"):
        vbi.studies.plot_sweep_point(ds, "bridge_midspan", speed=36.0, model="conventional")
    with pytest.raises(ValueError, match=r"model='compact' .* model takes the values \['simplified'"):
        vbi.studies.plot_sweep_point(ds, "bridge_midspan", speed=35.0, model="compact")
