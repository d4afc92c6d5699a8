"""Parameter sweeps: one random-vibration analysis per grid point, results as an xarray Dataset.

A bridge designer sweeps speed (and trains, spectra, damping ratios, …) and looks for
resonance. :func:`sweep` runs ETDM, PEM or Monte Carlo at every point of a grid, serially
or on any Dask cluster (``client=``), optionally storing every point as it finishes so an
interrupted sweep resumes where it stopped (``store=``), and returns labelled data:

* one dimension per grid axis (or one ``point`` dimension for an explicit list of points),
  plus ``time`` (and ``axle`` for per-axle outputs);
* ``<output>_mean``, ``<output>_std`` over time, and their peaks over time:
  ``<output>_peak_std`` (max σ), ``<output>_peak_mean`` (max abs(μ)) and ``<output>_peak``
  (max of abs(μ) + n_sigma·σ, the characteristic extreme a designer checks against a limit,
  e.g. the deck acceleration of EN 1990 Annex A2);
* units (CF style, SI) and long names as variable attributes; provenance (vbi version,
  method, options with the seeds, Δt, spectrum, build function, and every input of the
  problem) as Dataset attributes.

**Time axis.** ``time`` is a common time axis, s, from the start of each crossing (the
front axle at the bridge entrance, or at ``−approach``). When every point has the same Δt
it holds their instants ``t_j = j·Δt`` (crossings of different durations, e.g. speeds or
trains, are NaN-padded after they end). When Δt differs it is one grid at the finest Δt,
the coarser points linearly interpolated between their instants (``time_axis="union"``
keeps the union of every point's instants instead, NaN where a point has none).
``vehicle_speed``, ``duration``, ``n_steps`` and ``time_step`` are per-point coordinates,
and ``front_axle_position`` (m, 0 at the bridge entrance) = ``vehicle_speed * time −
approach`` puts points of different speeds on the deck's axis.

**Provenance.** Every input of each point's problem (:meth:`vbi.Problem.provenance`:
vehicle, axle loads, bridge, its kept modes and cut-off, approach, taper, contact
stiffness and law, integrator) is a Dataset attribute ``problem_<name>``, or, where the
points differ, a per-point coordinate of that name (the attribute then says so); with
the vbi version, method, options with the seeds, Δt, spectrum and build function.

**Files.** netCDF-4 through the ``h5netcdf`` engine (:data:`ENGINE`); :func:`save_sweep`
and :func:`load_sweep` write and read it losslessly (or ``ds.to_netcdf(path,
engine="h5netcdf")``). The store (``store=``) is a directory of one netCDF file per grid
point, named by a stable hash of the point's parameters, the method, outputs and options
(:func:`point_key`); each file is written atomically (a temporary file renamed), so a
point is either complete or absent. Each file is the point's own Dataset (store format 3,
:mod:`vbi.studies.store`): its statistics' ``to_dataset()`` means and standard deviations
with their units, long names, coordinates and provenance (:mod:`vbi.studies.points`). A
store holding this sweep's points in the older format 2 is refused (ValueError naming the
files) before anything runs.

**Assembly.** The Dataset is the ``xr.concat`` of the points' Datasets along the grid's
dimensions (:mod:`vbi.studies.assembly`), each first put on the common ``time`` (and
``axle``) axis: the values at a point's instants are its own bit for bit, its scalar
coordinates become the per-point coordinates, the variables keep the attributes the
points agree on (``units``, ``long_name``, ``output``, the ``deck_position`` of deck
outputs) and, for trains, ``car`` labels the axles (per point where the points differ).

Dask, xarray and h5netcdf are the optional extra ``vbi[studies]``.
"""

from __future__ import annotations

import difflib
import inspect
import math
import os
import warnings
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path

from .._deprecation import legacy_call, renamed_keyword
from .._parallel import TaskError, check_client, require_studies, run_tasks
from .._validation import integer_at_least, nonnegative
from ..solvers.coupled import SOLVERS, check_engine_options
from ..solvers.outputs import output_attributes
from ..solvers.problem import Problem, ResolutionWarning
from ..stochastic.explicit import etdm
from ..stochastic.montecarlo import monte_carlo
from ..stochastic.pseudo_excitation import pem
from ..track.registry import as_spectrum
from .assembly import TIME_AXES, assemble
from .builds import SPEED_UNITS, SpeedBuild
from .grid import SweepGrid, describe, point_key
from .points import point_dataset
from .store import ENGINE, LEGACY_STORE_FORMATS, atomic_netcdf, check_no_legacy_points, load_point, save_point

__all__ = ["sweep", "save_sweep", "load_sweep", "point_key", "output_attributes", "SpeedBuild", "ENGINE",
           "SWEEP_METHODS", "DEFAULT_SWEEP_OUTPUTS", "SPEED_UNITS"]

#: Analyses of :func:`sweep` (its ``analysis=``): ETDM, PEM or Monte Carlo simulation.
SWEEP_METHODS = ("etdm", "pem", "mcs")
#: Outputs of :func:`sweep` when none are named: valid for any vehicle.
DEFAULT_SWEEP_OUTPUTS = ("bridge_midspan", "bridge_midspan_acc")
# arguments of the methods that sweep supplies itself
_SUPPLIED = {"problem", "irregularity", "outputs", "progress", "client", "keep_samples"}


# Options under the names they are stored with (store keys, the Dataset's ``options``
# attribute): the names of the release that introduced stores, so that stores resume.
_STORED_NAMES = {"etdm": {"variant": "etdm_method"}, "pem": {}, "mcs": {"rng": "seed"}}
# the previous release's spellings of the options, accepted with a DeprecationWarning
_DEPRECATED_OPTIONS = {"etdm_method": "variant", "seed": "rng"}


# ---------------------------------------------------------------- one point
def _method_options(method: str, options: Mapping) -> dict:
    """The analysis's options with their defaults filled in, under their stored names.

    Unknown names are refused (ValueError naming the nearest valid one) before anything
    runs; for Monte Carlo the solver options of every :data:`vbi.solvers.coupled.SOLVERS`
    engine are known names.
    """
    options = dict(options)
    for old, new in _DEPRECATED_OPTIONS.items():
        options = renamed_keyword("sweep", old, new, options, stacklevel=4)
    fn = {"etdm": etdm, "pem": pem, "mcs": monte_carlo}[method]
    params = inspect.signature(fn).parameters
    supplied = sorted(_SUPPLIED & set(options))
    if supplied:
        raise ValueError(f"options {supplied} are set by sweep itself; build returns the spectrum")
    known = {k for k, p in params.items() if p.kind is not p.VAR_KEYWORD} - _SUPPLIED
    engine_options = {k for e in SOLVERS.values() for k in e.options} if method == "mcs" else set()
    unknown = sorted(set(options) - known - engine_options)
    if unknown:
        near = difflib.get_close_matches(unknown[0], sorted(known | engine_options), n=1)
        hint = f" (did you mean {near[0]!r}?)" if near else ""
        raise ValueError(f"unknown option(s) {unknown} for analysis={method!r}{hint}; "
                         f"allowed: {sorted(known | engine_options)}")
    if method == "mcs" and options.get("solver") is not None:  # an option of another solver: refused now
        solver = options["solver"]
        if solver in SOLVERS:
            given = {k: options[k] for k in engine_options & set(options)}
            check_engine_options("sweep", SOLVERS, solver, given)
    full = {k: params[k].default for k in sorted(known) if params[k].default is not inspect.Parameter.empty}
    full.update(options)
    for name, stored in _STORED_NAMES[method].items():
        full[stored] = full.pop(name)
    return full


def _call_method(method, problem, spectrum, outputs, options):
    """Run the analysis ``method`` on one point; ``options`` under their stored names."""
    options = dict(options)
    for name, stored in _STORED_NAMES[method].items():
        options[name] = options.pop(stored)
    # the sweep shows one bar over its points, none per point
    if method == "etdm":
        return etdm(problem, spectrum, outputs=outputs, progress=False, **options)
    if method == "pem":
        return pem(problem, spectrum, outputs=outputs, progress=False, **options)
    return monte_carlo(problem, spectrum, outputs=outputs, progress=False, **options)


def _compute_point(build, method, outputs, options, point):
    """Build the point's problem, run the method: the point's Dataset (:func:`point_dataset`)."""
    made = build(**point)
    spectrum = None
    if isinstance(made, tuple):
        if len(made) != 2:
            raise ValueError("build must return a vbi.Problem or (Problem, spectrum), "
                             f"got a tuple of {len(made)}")
        made, spectrum = made
    if not isinstance(made, Problem):
        raise ValueError(f"build must return a vbi.Problem or (Problem, spectrum), got {type(made).__name__}")
    spectrum = as_spectrum(spectrum)
    with warnings.catch_warnings():  # one summary warning for the whole sweep instead
        warnings.simplefilter("ignore", ResolutionWarning)
        stats = _call_method(method, made, spectrum, list(outputs), options)
    return point_dataset(stats, made, spectrum, outputs)


def _run_points(build, method, outputs, options, batch):
    """Task: the Datasets of several points ``(index, point, identity)``; an error names the
    point that raised."""
    done = []
    for index, point, identity in batch:
        try:
            done.append((index, _compute_point(build, method, outputs, options, point)))
        except Exception as exc:  # noqa: BLE001 - re-raised naming the point
            raise TaskError(f"{describe(identity)}: {type(exc).__name__}: {exc}",
                            isinstance(exc, ValueError)) from exc
    return done


# ---------------------------------------------------------------- public
@legacy_call(positional=("method", "outputs", "client", "store", "out", "overwrite", "retries", "progress",
                         "n_sigma", "points_per_task", "units"), renamed={"method": "analysis"}, name="sweep")
def sweep(build: Callable, grid, *, analysis: str = "etdm", outputs: Sequence[str] | None = None,
          client=None, store: str | os.PathLike | None = None, out: str | os.PathLike | None = None,
          overwrite: bool = False, retries: int = 2, progress: bool | None = None,
          n_sigma: float = 3.0, points_per_task: int | None = None,
          units: Mapping[str, str] | None = None, time_axis: str = "auto", **options):
    """Run one random-vibration analysis per grid point; results as an ``xarray.Dataset``.

    Parameters
    ----------
    build : callable
        ``build(**point)`` returns a :class:`vbi.Problem`, or ``(Problem, spectrum)`` (a
        spectrum as accepted by :func:`vbi.etdm`; None: Eq. 56). With a Dask client it
        must be picklable (a module-level function, a ``functools.partial`` of one, …);
        e.g. ``vbi.paper_problem`` itself.
    grid : mapping name → values, or sequence of dicts
        A mapping gives the full product of its axes, one Dataset dimension each, in
        order; an axis is a sequence of values or a mapping label → value (objects such
        as trains or spectra are labelled by their ``name`` attribute, else their repr).
        A sequence of dicts gives explicit points along one ``point`` dimension, each
        name a coordinate on it.
    analysis : {"etdm", "pem", "mcs"}
        :func:`vbi.etdm`, :func:`vbi.pem` or :func:`vbi.monte_carlo` at every point.
        Before this release ``method=``, still accepted with a DeprecationWarning.
    outputs : sequence of str, optional
        Response names; default :data:`DEFAULT_SWEEP_OUTPUTS` (mid-span deflection and
        acceleration).
    client : None, "synchronous" or dask.distributed.Client
        None: serially here, with a progress bar. A client: the points are distributed
        over its workers (``build``, outputs and options scattered once, points batched
        ``points_per_task`` to a task). "synchronous": through Dask's synchronous
        scheduler here. The Dataset is the same bit for bit.
    store : path, optional
        A directory of per-point netCDF files (created if missing; store format 3: each
        point's Dataset), each written when its point finishes; a rerun with the same
        arguments computes only the points missing from it (:func:`point_key`). A file
        that is unreadable or not its point's is recomputed, with a warning.
    out : path, optional
        Write the Dataset to this netCDF file when every point is done (:func:`save_sweep`).
    overwrite : bool
        Replace an existing ``out``; otherwise an existing ``out`` is refused before
        anything is computed.
    retries : int
        Resubmissions of a task whose worker was lost; a task lost more often raises
        RuntimeError naming its points (finished points stay in the store).
    progress : bool, optional
        Progress bar (and the Dask dashboard link); default on for more than one point.
    n_sigma : float
        k of the ``<output>_peak`` variables, max over time of abs(μ) + k·σ (default 3).
    points_per_task : int, optional
        Points per Dask task; default so that each worker gets about four tasks (the
        points of a task are interleaved over the grid, to balance cheap and dear points).
    units : mapping name → str, optional
        ``units`` attributes of the grid coordinates, e.g. ``{"speed": "km/h"}``.
    time_axis : {"auto", "union", "resample"}
        The common ``time`` axis (module docstring): "auto" (default) takes the points'
        instants j·Δt when every point has the same Δt and resamples otherwise; "union"
        is the union of every point's instants (NaN where a point has none); "resample"
        one grid at the finest Δt, coarser points linearly interpolated.
    **options
        Passed to the analysis: e.g. ``n_samples``, ``rng``, ``solver``, ``batch_size`` for
        "mcs" (every point uses the same ``rng``: common random numbers across the grid);
        ``n_frequencies`` for "pem"; ``variant`` ("auto", "dense", "marching") for ETDM.
        The previous spellings ``seed`` and ``etdm_method`` are accepted with a
        DeprecationWarning. The Dataset's ``options`` attribute and the store keys use
        the names ``seed`` and ``etdm_method``, as before, so existing stores resume.

    Returns
    -------
    xarray.Dataset
        See the module docstring for its layout.

    Raises
    ------
    ValueError
        Bad arguments (an empty grid, an unknown option — named with the nearest valid
        one, e.g. ``n_sample`` for ``n_samples`` —, a client that is not a Client,
        an existing ``out`` without ``overwrite``, a ``store`` holding points of this
        sweep in the older store format 2) before anything runs; a point that
        ``build`` or the method rejects (the message names the grid point; nothing is
        written to ``out``, finished points stay in the store).
    TypeError
        A Monte Carlo solver option that the chosen ``solver`` does not take (before
        anything runs).
    ImportError
        Without the optional dependencies: ``pip install 'vbi[studies]'``.
    """
    xr = require_studies("xarray", "vbi.sweep")
    if store is not None or out is not None:
        require_studies("h5netcdf", "vbi.sweep with store= or out=")
        require_studies("h5py", "vbi.sweep with store= or out=")
    if not callable(build):
        raise ValueError(f"build must be callable (build(**point) -> Problem), got {type(build).__name__}")
    method = analysis
    if method not in SWEEP_METHODS:
        raise ValueError(f"analysis must be one of {SWEEP_METHODS}, got {method!r}")
    if outputs is None:
        outputs = DEFAULT_SWEEP_OUTPUTS
    outputs = [outputs] if isinstance(outputs, str) else list(outputs)
    if not outputs or not all(isinstance(o, str) for o in outputs) or len(set(outputs)) != len(outputs):
        raise ValueError(f"outputs must be distinct response names, got {outputs!r}")
    g = SweepGrid(grid)
    options = _method_options(method, options)
    client = check_client(client)
    retries = integer_at_least("retries", retries, 0)
    n_sigma = nonnegative("n_sigma", n_sigma)
    units = dict(units or {})
    if time_axis not in TIME_AXES:
        raise ValueError(f"time_axis must be one of {TIME_AXES}, got {time_axis!r}")
    unknown_units = set(units) - set(g.dims) - (set(g.point_coords) if g.kind == "points" else set())
    if unknown_units:
        raise ValueError(f"units: {sorted(unknown_units)} are not grid names")
    if points_per_task is not None:
        points_per_task = integer_at_least("points_per_task", points_per_task, 1)
    if out is not None:
        out = Path(out)
        if out.exists() and not overwrite:
            raise ValueError(f"out={str(out)!r} exists; pass overwrite=True to replace it")
        if not out.parent.is_dir():
            raise ValueError(f"out={str(out)!r}: folder {str(out.parent)!r} does not exist")
    keys = [point_key(p, method, outputs, options) for p in g.identities]
    points: list = [None] * len(g.points)
    if store is not None:
        store = Path(store)
        if store.exists() and not store.is_dir():
            raise ValueError(f"store={str(store)!r} exists and is not a directory")
        if store.is_dir():
            check_no_legacy_points(store, [[point_key(p, method, outputs, options, store_format=f)
                                            for p in g.identities] for f in LEGACY_STORE_FORMATS])
        store.mkdir(parents=True, exist_ok=True)
        for i, key in enumerate(keys):
            path = store / f"{key}.nc"
            if path.exists():
                points[i] = load_point(xr, path, key, outputs)
    pending = [i for i, r in enumerate(points) if r is None]
    if pending:
        n_tasks = len(pending)
        if points_per_task is None and not (client is None or isinstance(client, str)):
            workers = max(1, len(client.scheduler_info().get("workers", {})))
            points_per_task = max(1, math.ceil(len(pending) / (4 * workers)))
        if points_per_task:
            n_tasks = math.ceil(len(pending) / points_per_task)
        batches = [[(i, g.points[i], g.identities[i]) for i in pending[k::n_tasks]] for k in range(n_tasks)]
        labels = [f"{len(b)} point(s) from {describe(b[0][2])}" for b in batches]
        show = len(g.points) > 1 if progress is None else bool(progress)
        try:
            for _, done in run_tasks(_run_points, (build, method, outputs, options), [(b,) for b in batches],
                                     labels, client=client, retries=retries, progress=show,
                                     desc=f"sweep ({method})", weights=[len(b) for b in batches],
                                     initial=len(g.points) - len(pending), total=len(g.points)):
                for i, point in done:
                    points[i] = point
                    if store is not None:
                        save_point(point, store / f"{keys[i]}.nc", keys[i], g.identities[i])
        except TaskError as exc:
            exc.reraise()
    ds = assemble(xr, g, points, method, outputs, options, n_sigma, build, units, time_axis)
    unresolved = [p for p in points if float(p["time_step"]) > p.attrs["resolved_dt"] * (1 + 1e-12)]
    if unresolved:
        worst = min(unresolved, key=lambda p: p.attrs["resolved_dt"])
        warnings.warn(
            f"{len(unresolved)} of {len(points)} sweep points use a dt that does not resolve the "
            f"irregularity band (v·Ω_max·dt > π/2): deck accelerations, contact forces, wheel "
            f"accelerations and wheel unloading are not meaningful there (the wheel forces near the "
            f"Nyquist frequency land on the deck); body responses and deck deflections are barely "
            f"affected. The fastest needs "
            f"dt <= {worst.attrs['resolved_dt']:.4g} s (at v = {float(worst['vehicle_speed']):g} m/s).",
            ResolutionWarning, stacklevel=2)
    if out is not None:
        save_sweep(ds, out, overwrite=True)
    return ds


def save_sweep(ds, path: str | os.PathLike, overwrite: bool = False) -> Path:
    """Write a sweep Dataset to a netCDF-4 file (engine :data:`ENGINE`), atomically.

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset from :func:`sweep`.
    path : path-like
        The file to write.
    overwrite : bool
        Replace an existing file.

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    ValueError
        If ``path`` exists and ``overwrite`` is False.
    ImportError
        Without the ``studies`` extra (h5netcdf).
    """
    require_studies("h5netcdf", "save_sweep")
    path = Path(path)
    if path.exists() and not overwrite:
        raise ValueError(f"{str(path)!r} exists; pass overwrite=True to replace it")
    atomic_netcdf(ds, path)
    return path


def load_sweep(path: str | os.PathLike):
    """Read a sweep Dataset written by :func:`save_sweep` (fully loaded, file closed).

    Parameters
    ----------
    path : path-like
        A netCDF file written by :func:`save_sweep`.

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ImportError
        Without the ``studies`` extra (xarray, h5netcdf).
    """
    xr = require_studies("xarray", "load_sweep")
    require_studies("h5netcdf", "load_sweep")
    return xr.load_dataset(path, engine=ENGINE)
