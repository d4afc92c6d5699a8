"""The interface a Jupyter user already knows: real signatures, one calling convention,
deprecated spellings that still work (and warn), early named errors, compact reprs,
results as xarray Datasets and plots from results."""

import inspect
import pickle

import pytest

import vbi


# ---------------------------------------------------------------- signatures
def _public_callables():
    return [(name, getattr(vbi, name)) for name in vbi.__all__ if callable(getattr(vbi, name))]


@pytest.mark.parametrize("name,obj", _public_callables(), ids=[n for n, _ in _public_callables()])
def test_every_public_name_has_a_real_signature(name, obj):
    signature = inspect.signature(obj)
    kinds = {p.kind for p in signature.parameters.values()}
    assert not {inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD} <= kinds, \
        f"{name}{signature} hides its parameters"


def test_immutable_models_show_their_constructor_and_stay_values():
    signature = inspect.signature(vbi.Problem)
    assert list(signature.parameters)[:5] == ["vehicle", "bridge", "speed", "contact_stiffness", "dt"]
    assert "self" not in inspect.signature(vbi.Beam).parameters
    assert list(inspect.signature(vbi.Bridge).parameters) == []  # abstract: no constructor
    problem = vbi.paper_problem("simplified", speed=20.0, dt=0.02)
    assert not hasattr(problem, "__signature__")  # the class's, not the instance's
    with pytest.raises(AttributeError):
        problem.speed = 30.0
    faster = problem.replace(speed=30.0)
    assert (faster.speed, problem.speed) == (30.0, 20.0)
    again = pickle.loads(pickle.dumps(problem))
    assert again.speed == problem.speed and (again.t == problem.t).all()


# ---------------------------------------------------------------- one calling convention
import warnings  # noqa: E402

import numpy as np  # noqa: E402

FRONT_DOORS = ["simulate", "etdm", "pem", "monte_carlo", "reduced_monte_carlo", "stationary_std", "sweep"]


@pytest.fixture(scope="module")
def problem():
    return vbi.paper_problem("simplified", speed=20.0, dt=0.05)


@pytest.mark.parametrize("name", FRONT_DOORS)
def test_front_doors_share_one_convention(name):
    params = list(inspect.signature(getattr(vbi, name)).parameters.values())
    positional = [p.name for p in params if p.kind is p.POSITIONAL_OR_KEYWORD]
    assert positional == (["build", "grid"] if name == "sweep" else ["problem", "irregularity"])
    assert all(p.kind in (p.KEYWORD_ONLY, p.VAR_KEYWORD) for p in params[len(positional):])
    assert "method" not in [p.name for p in params] and "seed" not in [p.name for p in params]


def _deprecated(call, match):
    with pytest.warns(DeprecationWarning, match=match) as record:
        result = call()
    assert all(w.filename == __file__ for w in record if issubclass(w.category, DeprecationWarning)), \
        "the warning must name the caller's line"
    return result


def test_old_spellings_warn_and_give_the_same_bits(problem):
    spectrum = vbi.Irregularity()
    new = spectrum.sample(3, rng=5)
    old = _deprecated(lambda: spectrum.sample(3, seed=5), "seed= is deprecated")
    np.testing.assert_array_equal(old.phase, new.phase)
    old = _deprecated(lambda: spectrum.sample(3, 5, 1024), "n_frequencies by position")
    np.testing.assert_array_equal(old.phase, spectrum.sample(3, 5, n_frequencies=1024).phase)
    german = vbi.German("low")
    np.testing.assert_array_equal(
        _deprecated(lambda: german.sample(2, seed=1, length=300.0), "seed= is deprecated").phase,
        german.sample(2, rng=1, length=300.0).phase)
    np.testing.assert_array_equal(
        _deprecated(lambda: vbi.draw_samples(problem, spectrum, 2, seed=4), "seed=").phase,
        vbi.draw_samples(problem, spectrum, 2, rng=4).phase)

    sample = new[0]
    ref = vbi.simulate(problem, sample, solver="direct", outputs=["Zc"])["Zc"]
    for call, match in [
            (lambda: vbi.simulate(problem, profile=sample, solver="direct", outputs=["Zc"]), "profile="),
            (lambda: vbi.simulate(problem, sample, "direct", ["Zc"]), "solver, outputs by position")]:
        np.testing.assert_array_equal(_deprecated(call, match)["Zc"], ref)

    ref = vbi.etdm(problem, outputs=["Zc"], variant="dense")
    for call, match in [(lambda: vbi.etdm(problem, outputs=["Zc"], method="dense"), "method= is deprecated"),
                        (lambda: vbi.etdm(problem, None, ["Zc"], None, None, None, "dense"),
                         "outputs, max_memory, rank_rtol, mean_profile, method by position")]:
        np.testing.assert_array_equal(_deprecated(call, match).std["Zc"], ref.std["Zc"])
    assert ref.info["method"] == "dense"

    kw = dict(n_samples=6, solver="direct", outputs=["Zc"], batch_size=3, progress=False)
    ref = vbi.monte_carlo(problem, rng=9, **kw)
    old = _deprecated(lambda: vbi.monte_carlo(problem, seed=9, **kw), "monte_carlo: seed=")
    np.testing.assert_array_equal(old.std["Zc"], ref.std["Zc"])
    old = _deprecated(lambda: vbi.monte_carlo(problem, None, 6, 9, "direct", ["Zc"], 3, False), "by position")
    np.testing.assert_array_equal(old.std["Zc"], ref.std["Zc"])
    assert ref.info["seed"] == 9

    ref = vbi.pem(problem, outputs=["Zc"], n_frequencies=64)
    old = _deprecated(lambda: vbi.pem(problem, None, ["Zc"], 64), "outputs, n_frequencies by position")
    np.testing.assert_array_equal(old.std["Zc"], ref.std["Zc"])

    ref = vbi.stationary_std(problem, spectrum, outputs=["Zc"], epsrel=1e-3)
    old = _deprecated(lambda: vbi.stationary_std(problem, spectrum=spectrum, outputs=["Zc"], epsrel=1e-3),
                      "spectrum=")
    np.testing.assert_array_equal(old["Zc"], ref["Zc"])
    np.testing.assert_array_equal(_deprecated(lambda: vbi.stationary_std(problem, spectrum, ["Zc"], 1e-3),
                                              "outputs, epsrel by position")["Zc"], ref["Zc"])


def test_old_spelling_of_simulate_white_noise():
    oscillator = vbi.bouc_wen_oscillator()
    ref = vbi.simulate_white_noise(oscillator, 0.05, 40, 6, rng=3)
    old = _deprecated(lambda: vbi.simulate_white_noise(oscillator, 0.05, 40, 6, seed=3), "seed=")
    np.testing.assert_array_equal(old.std, ref.std)
    assert old.seed == ref.seed == 3


def test_old_spelling_of_reduced_monte_carlo(problem):
    p = problem.replace(dt=0.1)
    ref = vbi.reduced_monte_carlo(p, n_samples=4, rng=2, outputs=["Zc"], batch_size=2)
    old = _deprecated(lambda: vbi.reduced_monte_carlo(p, n_samples=4, seed=2, outputs=["Zc"], batch_size=2),
                      "seed=")
    np.testing.assert_array_equal(old.std["Zc"], ref.std["Zc"])


def test_old_spelling_of_the_studies_seed():
    """The study helpers take rng= like the analyses; seed= warns and gives the same draw."""
    import matplotlib

    matplotlib.use("Agg")
    from vbi import studies
    from vbi.workbook import plotting

    for func in (studies.mc_convergence, studies.compare_methods, studies.contact_loss_study,
                 studies.drive_by_study, plotting.plot_profiles):
        params = inspect.signature(func).parameters
        assert "rng" in params and "seed" not in params
    spectra = {"German low": vbi.German("low")}
    ref = plotting.plot_profiles(spectra, length=20.0, rng=4)
    old = _deprecated(lambda: plotting.plot_profiles(spectra, length=20.0, seed=4), "seed=")
    np.testing.assert_array_equal(np.atleast_1d(old)[0].lines[0].get_ydata(),
                                  np.atleast_1d(ref)[0].lines[0].get_ydata())


def test_both_spellings_at_once_is_an_error(problem):
    with pytest.raises(TypeError, match="give rng= only"):
        vbi.Irregularity().sample(1, rng=1, seed=1)
    with pytest.raises(TypeError, match="give variant= only"):
        vbi.etdm(problem, variant="dense", method="dense")
    with pytest.raises(TypeError, match="multiple values for argument 'outputs'"):
        vbi.etdm(problem, None, ["Zc"], outputs=["Zc"])
    with pytest.raises(TypeError, match="takes 2 positional arguments"):
        vbi.pem(problem, None, ["Zc"], 64, None, 512, None, "extra")


def test_vbi_itself_uses_no_deprecated_spelling(problem):
    """The package's own calls use the current spellings: no DeprecationWarning from vbi."""
    with warnings.catch_warnings():
        warnings.filterwarnings("error", category=DeprecationWarning, module=r"vbi(\.|$)")
        warnings.filterwarnings("error", category=DeprecationWarning,
                                message=r".*(deprecated and will be removed)")
        vbi.simulate(problem, vbi.draw_samples(problem, vbi.Irregularity(), 1, 0)[0], solver="direct")
        vbi.monte_carlo(problem, n_samples=4, batch_size=2, solver="direct", outputs=["Zc"], progress=False)
        vbi.etdm(problem, outputs=["Zc"])
        vbi.pem(problem, outputs=["Zc"], n_frequencies=16)
        vbi.stationary_std(problem, vbi.Irregularity(), outputs=["Zc"], epsrel=1e-3)
        vbi.studies.paper.mc_convergence(problem, vbi.etdm(problem, outputs=["Zc"]), [2, 4], n_total=4,
                                         outputs=["Zc"], solver="direct")


# ---------------------------------------------------------------- early, named errors
def test_unknown_keywords_are_named_with_the_nearest_valid_one(problem):
    for call, near in [(lambda: vbi.simulate(problem, solvr="direct"), "solver"),
                       (lambda: vbi.etdm(problem, output=["Zc"]), "outputs"),
                       (lambda: vbi.pem(problem, n_frequency=8), "n_frequencies"),
                       (lambda: vbi.monte_carlo(problem, n_sample=10), "n_samples"),
                       (lambda: vbi.reduced_monte_carlo(problem, batchsize=10), "batch_size"),
                       (lambda: vbi.stationary_std(problem, vbi.Irregularity(), outputs=["Zc"], eps=1e-6),
                        "epsrel")]:
        with pytest.raises(TypeError, match=f"unexpected keyword argument .*did you mean '{near}'"):
            call()


def test_a_spectrum_where_a_profile_is_expected_says_what_to_call(problem):
    with pytest.raises(TypeError, match=r"vbi\.etdm\(problem, spectrum\).*spectrum\.sample\(1, rng=0\)\[0\]"):
        vbi.simulate(problem, vbi.German())
    with pytest.raises(TypeError, match="one profile"):
        vbi.simulate(problem, "german-low")


def test_sweep_old_spellings_and_early_errors():
    pytest.importorskip("xarray")
    grid = {"speed": [20.0], "dt": [0.1]}
    ref = vbi.sweep(vbi.paper_problem, grid, analysis="etdm", variant="dense", outputs=["Zc"], progress=False)
    for call, match in [
        (lambda: vbi.sweep(vbi.paper_problem, grid, method="etdm", variant="dense", outputs=["Zc"],
                           progress=False), "sweep: method= is deprecated"),
        (lambda: vbi.sweep(vbi.paper_problem, grid, etdm_method="dense", outputs=["Zc"], progress=False),
         "etdm_method= is deprecated"),
        (lambda: vbi.sweep(vbi.paper_problem, grid, "etdm", ["Zc"], progress=False, variant="dense"),
         "method, outputs by position")]:
        old = _deprecated(call, match)
        assert old.attrs["options"] == ref.attrs["options"]  # the stored names, so stores resume
        np.testing.assert_array_equal(old["Zc_std"].values, ref["Zc_std"].values)
    mcs = dict(analysis="mcs", n_samples=4, batch_size=2, solver="direct", outputs=["Zc"], progress=False)
    new = vbi.sweep(vbi.paper_problem, grid, rng=3, **mcs)
    old = _deprecated(lambda: vbi.sweep(vbi.paper_problem, grid, seed=3, **mcs), "sweep: seed= is deprecated")
    assert new.attrs["seed"] == old.attrs["seed"] == 3
    np.testing.assert_array_equal(old["Zc_std"].values, new["Zc_std"].values)
    with pytest.raises(ValueError, match=r"unknown option\(s\) \['n_sample'\] .*did you mean 'n_samples'"):
        vbi.sweep(vbi.paper_problem, grid, analysis="mcs", n_sample=10)
    with pytest.raises(ValueError, match=r"unknown option\(s\) \['n_sample'\] for analysis='etdm'"):
        vbi.sweep(vbi.paper_problem, grid, n_sample=10)
    with pytest.raises(TypeError, match="max_sweeps= does not apply to solver='direct'"):
        vbi.sweep(vbi.paper_problem, grid, analysis="mcs", solver="direct", max_sweeps=3)


# ---------------------------------------------------------------- reprs
def test_reprs_are_short_and_html_tables_exist(problem):
    result = vbi.simulate(problem, vbi.Irregularity().sample(1, rng=0)[0], solver="direct")
    stats = vbi.etdm(problem, outputs=["bridge_midspan", "contact_force"])
    entry = vbi.catalogue_entry("ave_s103_intermediate_coach")
    train = vbi.Train.repeat(vbi.catalogue_vehicle("ave_s103_intermediate_coach"), 2, car_length=24.775)
    objects = [result, stats, problem, problem.vehicle, problem.bridge, train, entry, vbi.PAPER,
               vbi.German("low"), vbi.Irregularity().sample(3, rng=0),
               vbi.MultiSpanBeam(spans=[32.0] * 3, EI=2.8e11, mass_per_length=3e4)]
    oscillator = vbi.bouc_wen_oscillator()
    objects += [stats.explicit_map, problem.bridge.modes, vbi.derive_vehicle("simplified"), oscillator,
                vbi.simulate_white_noise(oscillator, 0.05, 20, 4, rng=0),
                stats.first_passage("contact_force", 2e5)]
    for obj in objects:
        assert len(repr(obj)) < 500, f"{type(obj).__name__}: {len(repr(obj))} characters"
        assert "array(" not in repr(obj), f"{type(obj).__name__} prints an array"
    assert "direct" in repr(result) and "27 outputs" in repr(result) and "6.3 s" in repr(result)
    assert "variant='dense'" in repr(stats) and "bridge_midspan" in repr(stats)
    for obj in [result, stats, problem, problem.vehicle, train, entry, vbi.PAPER, vbi.German("low")]:
        html = obj._repr_html_()
        assert html.startswith("<div>") and "<table" in html and len(html) < 12_000
    # the result's table: one row per output, with SI units
    assert result._repr_html_().count("<tr>") == len(result.names) + 1
    # a catalogue entry cites each distinct source once, not once per parameter
    html = entry._repr_html_()
    distinct = {entry.source} | {p.source for p in entry.parameters.values()}  # each extends entry.source
    assert html.count(entry.source) == len(distinct) == 2 < len(entry.parameters)
    assert entry.source[:40] not in repr(entry)[repr(entry).index("parameters:"):]


# ---------------------------------------------------------------- xarray
def test_simulation_result_to_dataset(problem):
    xr = pytest.importorskip("xarray")
    outs = ["bridge_midspan", "bridge@30", "Zc_acc", "contact_force"]
    one = vbi.simulate(problem, vbi.Irregularity().sample(1, rng=0)[0], solver="direct", outputs=outs)
    ds = one.to_dataset()
    assert isinstance(ds, xr.Dataset) and dict(ds.sizes) == {"time": problem.t.size, "axle": 4}
    np.testing.assert_array_equal(ds["time"].values, problem.t)
    np.testing.assert_array_equal(ds["axle"].values, [1, 2, 3, 4])
    for name in outs:
        np.testing.assert_array_equal(ds[name].values, one[name])
    assert ds["contact_force"].dims == ("time", "axle") and ds["contact_force"].attrs["units"] == "N"
    assert ds["Zc_acc"].attrs["units"] == "m s-2" and "acceleration" in ds["Zc_acc"].attrs["long_name"]
    assert ds["bridge@30"].attrs["deck_position"] == 30.0
    assert ds["bridge_midspan"].attrs["deck_position"] == problem.bridge.length / 2
    assert ds.attrs["solver"] == "direct" and ds.attrs["dt"] == problem.dt and "vbi_version" in ds.attrs
    batch = vbi.simulate(problem, vbi.Irregularity().sample(3, rng=0), solver="direct", outputs=outs)
    bds = batch.to_dataset()
    assert bds["contact_force"].dims == ("sample", "time", "axle") and bds.sizes["sample"] == 3
    np.testing.assert_array_equal(bds["Zc_acc"].values, batch["Zc_acc"])


def test_statistics_to_dataset_and_train_labels():
    pytest.importorskip("xarray")
    coach = vbi.catalogue_vehicle("ave_s103_intermediate_coach")
    train = vbi.Train.repeat(coach, 2, car_length=24.775)
    p = vbi.Problem(train, vbi.Beam(length=40.0, EI=2.8e11, mass_per_length=3e4, n_elements=10),
                    speed=40.0, contact_stiffness=2e9, dt=0.05)
    stats = vbi.etdm(p, outputs=["car2.body_bounce", "contact_force"])
    ds = stats.to_dataset()
    np.testing.assert_array_equal(ds["car"].values, [1, 1, 1, 1, 2, 2, 2, 2])  # the car of every axle
    np.testing.assert_array_equal(ds["contact_force_std"].values, stats.std["contact_force"])
    np.testing.assert_array_equal(ds["car2.body_bounce_mean"].values, stats.mean["car2.body_bounce"])
    assert ds["contact_force_std"].attrs["long_name"].startswith("standard deviation of")
    assert ds["contact_force_lag_covariance"].attrs["units"] == "N2"
    assert ds.attrs["analysis"] == "etdm" and ds.attrs["info_method"] == stats.info["method"]
    mcs = vbi.monte_carlo(p, n_samples=4, batch_size=2, solver="direct", outputs=["contact_force"],
                          keep_samples=True, progress=False)
    mds = mcs.to_dataset()
    assert mds["contact_force_samples"].dims == ("sample", "time", "axle") and mds.attrs["n_samples"] == 4
    np.testing.assert_array_equal(mds["contact_force_samples"].values, mcs.samples["contact_force"])


def test_result_datasets_save_and_load_losslessly(problem, tmp_path):
    xr = pytest.importorskip("xarray")
    pytest.importorskip("h5netcdf")
    outs = ["bridge@30", "contact_force"]
    batch = vbi.simulate(problem, vbi.Irregularity().sample(2, rng=0), solver="direct", outputs=outs)
    mcs = vbi.monte_carlo(problem, n_samples=4, batch_size=2, solver="direct", outputs=outs,
                          keep_samples=True, progress=False)
    stats = vbi.etdm(problem, outputs=outs)
    for i, ds in enumerate([batch.to_dataset(), mcs.to_dataset(), stats.to_dataset()]):
        path = tmp_path / f"{i}.nc"
        ds.to_netcdf(path, engine="h5netcdf")
        xr.testing.assert_identical(xr.load_dataset(path, engine="h5netcdf"), ds)


def test_to_dataset_without_xarray_names_the_extra(problem, monkeypatch):
    import builtins

    real_import = builtins.__import__

    def no_xarray(name, *args, **kwargs):
        if name == "xarray" or name.startswith("xarray."):
            raise ImportError("No module named 'xarray'")
        return real_import(name, *args, **kwargs)

    result = vbi.simulate(problem, solver="direct", outputs=["Zc"])
    stats = vbi.etdm(problem, outputs=["Zc"])
    monkeypatch.setattr(builtins, "__import__", no_xarray)
    for obj in (result, stats):
        with pytest.raises(ImportError, match=r"'studies' extra.*vbi\[studies\]"):
            obj.to_dataset()


# ---------------------------------------------------------------- plots
def test_plots_from_results_draw_the_values_in_display_units(problem):
    import matplotlib.axes

    result = vbi.simulate(problem, vbi.Irregularity().sample(1, rng=0)[0], solver="direct",
                          outputs=["bridge_midspan", "contact_force"])
    ax = result.plot("bridge_midspan")
    assert isinstance(ax, matplotlib.axes.Axes) and ax.get_ylabel() == "Mid-span deflection (mm)"
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 1e3 * result["bridge_midspan"])
    ax = result.plot("contact_force", axle=2)
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 1e-3 * result["contact_force"][:, 2])
    assert ax.get_title().endswith("axle 3")
    stats = vbi.etdm(problem, outputs=["bridge_midspan", "Zc_acc"])
    import matplotlib.pyplot as plt

    _, given = plt.subplots()
    ax = stats.plot("bridge_midspan", k=2.0, ax=given)
    assert ax is given
    np.testing.assert_allclose(ax.lines[0].get_ydata(), 1e3 * stats.mean["bridge_midspan"])
    band = ax.collections[0].get_paths()[0].vertices[:, 1]  # the filled band's outline, mm
    mu, sd = 1e3 * stats.mean["bridge_midspan"], 1e3 * stats.std["bridge_midspan"]
    np.testing.assert_allclose([band.max(), band.min()], [(mu + 2 * sd).max(), (mu - 2 * sd).min()],
                               rtol=1e-12)
    assert stats.plot("Zc_acc").get_ylabel() == "Vehicle DOF Zc: acceleration (m s-2)"
    with pytest.raises(ValueError, match="k must be"):
        stats.plot("bridge_midspan", k=-1.0)
    with pytest.raises(KeyError, match="no statistics of 'nope'"):
        stats.plot("nope")


# ---------------------------------------------------------------- progress
def test_progress_bars_name_the_work_and_its_memory_and_change_nothing(problem, capsys):
    from vbi._progress import show_progress

    assert show_progress(None) is False  # pytest captures standard error: no terminal, no kernel
    quiet = vbi.etdm(problem, outputs=["Zc"], variant="marching", chunk_size=64, progress=False)
    assert capsys.readouterr().err == ""
    loud = vbi.etdm(problem, outputs=["Zc"], variant="marching", chunk_size=64, progress=True)
    err = capsys.readouterr().err
    assert "marching ETDM" in err and "columns" in err and "≈" in err and "iB" in err
    np.testing.assert_array_equal(quiet.std["Zc"], loud.std["Zc"])
    a = vbi.pem(problem, outputs=["Zc"], n_frequencies=32, chunk_size=8, progress=True)
    err = capsys.readouterr().err
    assert "PEM, 32 frequencies" in err and "0/32" in err
    np.testing.assert_array_equal(a.std["Zc"], vbi.pem(problem, outputs=["Zc"], n_frequencies=32,
                                                       chunk_size=8, progress=False).std["Zc"])
    p = problem.replace(dt=0.1)
    r = vbi.reduced_monte_carlo(p, n_samples=4, rng=1, outputs=["Zc"], batch_size=2, progress=True)
    err = capsys.readouterr().err
    assert "reduced Monte Carlo, passes of 4 samples" in err and "0/4" in err
    again = vbi.reduced_monte_carlo(p, n_samples=4, rng=1, outputs=["Zc"], batch_size=2, progress=False)
    np.testing.assert_array_equal(r.std["Zc"], again.std["Zc"])
    s = vbi.stationary_std(problem, vbi.Irregularity(), outputs=["Zc"], epsrel=1e-3, progress=True)
    err = capsys.readouterr().err
    assert "stationary_std" in err and "segments of the band" in err
    assert s["Zc"] == vbi.stationary_std(problem, vbi.Irregularity(), outputs=["Zc"], epsrel=1e-3)["Zc"]
    with pytest.raises(TypeError, match="progress must be True, False or None"):
        vbi.pem(problem, outputs=["Zc"], progress="yes")


def test_nonlinear_result_dataset_has_the_elements():
    pytest.importorskip("xarray")
    p = vbi.paper_problem("simplified", speed=20.0, dt=0.1, secondary=vbi.BoucWen())
    result = vbi.simulate(p, vbi.Irregularity().sample(2, rng=0), outputs=["Zc"])
    ds = result.to_dataset()
    assert list(ds["element"].values) == list(result.element_names)
    assert ds["element_force"].dims == ("sample", "time", "element")
    assert ds["element_force"].attrs["units"] == "N"
    np.testing.assert_array_equal(ds["element_force"].values, result.element_force)
    np.testing.assert_array_equal(ds["newton_iterations"].values, result.newton_iterations)
    assert ds.attrs["newton_tol"] == result.newton_tol


def test_pem_dataset_has_the_evolutionary_psd(problem):
    pytest.importorskip("xarray")
    stats = vbi.pem(problem, outputs=["Zc", "contact_force"], n_frequencies=16)
    ds = stats.to_dataset()
    np.testing.assert_array_equal(ds["omega"].values, stats.omega)
    assert ds["contact_force_evolutionary_psd"].dims == ("time", "axle", "omega")
    assert ds["Zc_evolutionary_psd"].attrs["units"] == "m2 m rad-1"
    np.testing.assert_array_equal(ds["Zc_evolutionary_psd"].values, stats.evolutionary_psd["Zc"])
