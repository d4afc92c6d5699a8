"""The EN 1991-2 dynamic check of a simply supported railway span (6.4.6), as one call.

:func:`dynamic_check` runs every train at every speed and returns an ``xarray.Dataset``:

1. **Modes** up to the cut-off of EN 1990 A2.4.4.2.1, ``max(30 Hz, 1.5 f₁, f₃)``: the
   exact modes of the uniform span (:class:`SimpleSpan`, from the :class:`vbi.Beam`'s L,
   EI, μ and its own damping ratios). Acceleration summed over every FE mode is not a
   converged quantity; the standard's cut-off is what is checked.
2. **Damping**: the bridge's own (set it to Table 6.6, e.g.
   ``damping=vbi.ModalDamping(vbi.en1991.damping(L, material))``), plus Δζ of eq. (6.13)
   on every kept mode for the moving-force runs when ``added_damping`` and L < 30 m.
3. **Moving forces** (every train): the exact modal solution of
   :mod:`vbi.en1991.moving_forces`, sampled every ``dt`` (default 1/(40 f_top)), at
   ``n_points`` deck points, with the free vibration after the last axle has left.
4. **Speeds**: :func:`check_speeds` — 40 m/s to 1.2 v_max, a constant relative step of
   0.25 % (the refinement near every resonance v_i = n₀D/i that 6.4.6.2(3) asks for,
   everywhere at once; the module docstring of :mod:`vbi.en1991.speeds` gives the error).
5. **Interaction** (``interaction=True``, trains that are vehicles, e.g.
   :func:`vbi.catalogue_train`): :func:`vbi.simulate` (direct solver) of the train on the
   same modes *without* Δζ, and the moving forces without Δζ beside it; ``irregularity=``
   (a spectrum) runs :func:`vbi.etdm` instead: its mean is the interaction result and
   ``max(|μ| + k σ)`` the random one.

Runs are independent tasks: serial, or on Dask with ``client=`` (as :func:`vbi.sweep`).
xarray is the optional extra ``vbi[studies]``.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Mapping, Sequence
from numbers import Real

import numpy as np

from .._parallel import TaskError, check_client, require_studies, run_tasks
from .._validation import finite_array, integer_at_least, nonnegative, positive
from .design_effect import lm71_midspan_effects, phi_irregularity, static_midspan_effects
from .dynamic_factor import TRACK_MAINTENANCE, determinant_length, phi
from .flowchart import dynamic_analysis_required
from .limits import deck_acceleration_limit, frequency_cutoff
from .moving_forces import DEFAULT_SAMPLES_PER_PERIOD, SimpleSpan, moving_force_peaks, moving_force_response
from .speeds import DEFAULT_RELATIVE_STEP, check_speeds
from .structural_damping import ADDED_DAMPING_MAX_SPAN, MATERIALS, damping
from .structural_damping import added_damping as added_damping_ratio

__all__ = ["dynamic_check", "check_summary", "hslm_trains", "DEFAULT_POINTS"]

#: Deck points of the check: L/20, 2L/20, … 19L/20 (mid-span included).
DEFAULT_POINTS = 19


def hslm_trains() -> list:
    """HSLM-A1 … A10 (EN 1991-2 Annex E, :func:`vbi.hslm`).

    The layout is vbi's reading of Figure E.1: two power cars of four axles (3, 11, 3 m),
    3.525 m across each power car–end coach coupling, an end coach D long with its own
    bogie (spacing d) at the coupling end, and N intermediate coaches between N + 1
    articulated bogies (spacing d): 2N + 14 axles, 37.525 + (N + 2) D m from the first to
    the last. (A public transcription drops the second axle of the last articulated
    bogie, 2N + 13 axles; vbi keeps it.)
    """
    from ..vehicles import hslm

    return [hslm(k) for k in range(1, 11)]


def _trains(trains) -> list:
    from ..vehicles import MovingLoads, VehicleModel

    if trains is None:
        trains = hslm_trains()
    if isinstance(trains, Mapping):
        items = list(trains.items())
    elif isinstance(trains, (MovingLoads, VehicleModel)):
        items = [(trains.name, trains)]
    elif isinstance(trains, Sequence) and not isinstance(trains, (str, bytes)):
        items = [(getattr(t, "name", None), t) for t in trains]
    else:
        raise ValueError(
            "trains must be None (HSLM-A1 ... A10), a vbi.MovingLoads or vbi.Train, a list of "
            f"them or a mapping name -> train, got {type(trains).__name__}"
        )
    if not items:
        raise ValueError("trains must name at least one train")
    for name, t in items:
        if not isinstance(t, (MovingLoads, VehicleModel)):
            raise ValueError(
                f"trains: {name!r} must be a vbi.MovingLoads (e.g. vbi.hslm(1)) or a vehicle "
                f"(vbi.Train, vbi.catalogue_train), got {type(t).__name__}"
            )
    names = [str(n) for n, _ in items]
    if len(set(names)) != len(names):
        raise ValueError(f"trains must have distinct names, got {names}; pass a mapping name -> train")
    return [(n, t) for n, (_, t) in zip(names, items)]


def _case_summary(t, points, deflection, acceleration, static_max, exit_time) -> dict:
    """Maxima of one crossing from its histories ``(n_t, n_points)`` and the largest downward
    quasi-static deflection at each point ``static_max``."""
    acc = np.abs(acceleration)
    j, p = np.unravel_index(np.argmax(acc), acc.shape)
    down = -deflection
    jd, pd = np.unravel_index(np.argmax(down), down.shape)
    static = float(static_max[pd])
    return {
        "acc": float(acc[j, p]),
        "acc_x": float(points[p]),
        "acc_t": float(t[j]),
        "defl": float(down[jd, pd]),
        "defl_x": float(points[pd]),
        "phi": float(down[jd, pd] / static - 1.0) if static > 0 else math.nan,
        "after_exit": bool(t[j] > exit_time),
    }


def _peaks_summary(pk) -> dict:
    """The same maxima from :class:`MovingForcePeaks`."""
    p = int(np.argmax(pk.acceleration))
    pd = int(np.argmax(pk.deflection))
    static = float(pk.static_deflection[pd])
    return {
        "acc": float(pk.acceleration[p]),
        "acc_x": float(pk.points[p]),
        "acc_t": float(pk.acceleration_time[p]),
        "defl": float(pk.deflection[pd]),
        "defl_x": float(pk.points[pd]),
        "phi": float(pk.deflection[pd] / static - 1.0) if static > 0 else math.nan,
        "after_exit": bool(pk.acceleration_time[p] > pk.exit_time),
    }


def _moving_force_task(span, speeds, dt, points, loads) -> list[dict]:
    """Task: the moving-force maxima of one train at every speed."""
    return [_peaks_summary(moving_force_peaks(span, loads, float(v), dt, points)) for v in speeds]


def _interaction_task(
    span, dt, dt_interaction, points, contact_stiffness, irregularity, k_sigma, taper, train, speed
) -> dict:
    """Task: one train as a vehicle at one speed (and the moving forces of the same span)."""
    from ..solvers import Problem, simulate

    mf = moving_force_response(span, train, float(speed), dt, points)
    static_max = np.maximum((-mf.static_deflection).max(axis=0), 0.0)
    out = {"bare": _case_summary(mf.t, points, mf.deflection, mf.acceleration, static_max, mf.exit_time)}
    problem = Problem(
        train,
        span.to_bridge(),
        speed=float(speed),
        contact_stiffness=contact_stiffness,
        dt=dt_interaction,
        duration=float(mf.t[-1]),
        taper=taper if irregularity is not None else 0.0,
    )
    names_w = [f"bridge@{float(x)!r}" for x in points]
    names_a = [f"{n}_acc" for n in names_w]
    if irregularity is None:
        res = simulate(problem, outputs=names_w + names_a, solver="direct")
        w = np.stack([res[n] for n in names_w], axis=1)
        a = np.stack([res[n] for n in names_a], axis=1)
    else:
        from ..stochastic import etdm

        stats = etdm(problem, irregularity, outputs=names_w + names_a)
        w = np.stack([stats.mean[n] for n in names_w], axis=1)
        a = np.stack([stats.mean[n] for n in names_a], axis=1)
        sd = np.stack([stats.std[n] for n in names_a], axis=1)
        out["random"] = float(np.max(np.abs(a) + k_sigma * sd))
        out["std"] = float(np.max(sd))
    out["interaction"] = _case_summary(problem.t, points, w, a, static_max, mf.exit_time)
    return out


def _bool(name, value) -> bool:
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return bool(value)


def dynamic_check(
    bridge,
    trains=None,
    speeds=None,
    *,
    v_max: float,
    deck: str = "ballasted",
    added_damping: bool = True,
    interaction: bool = False,
    irregularity=None,
    k_sigma: float = 3.0,
    dt: float | None = None,
    client=None,
    material: str | None = None,
    maintenance: str = "careful",
    n_points: int = DEFAULT_POINTS,
    interaction_speeds=None,
    interaction_dt: float | None = None,
    contact_stiffness: float | None = None,
    taper: float = 20.0,
    alpha: float = 1.0,
    progress: bool = False,
):
    """The EN 1991-2 dynamic check of a simply supported span (see the module docstring).

    Parameters
    ----------
    bridge : vbi.Beam
        The span: L, EI, μ and its damping (modal ratios, the Table 6.6 value).
    trains : None, train, sequence or mapping name → train
        None: HSLM-A1 … A10. Trains are :class:`vbi.MovingLoads` (:func:`vbi.hslm`, your
        own) or vehicles (:class:`vbi.Train`, :func:`vbi.catalogue_train`: their axle loads
        for the moving forces, the whole vehicle with ``interaction``).
    speeds : array_like, optional
        m/s; default :func:`check_speeds` (40 m/s to 1.2 v_max, relative step 0.25 %).
    v_max : float
        Maximum line speed at the site V, m/s (> 0).
    deck : {"ballasted", "ballastless", "direct_fastening"}
        Track form: the deck acceleration limit 3.5 or 5 m/s² (EN 1990 A2.4.4.2.1).
    added_damping : bool
        Add Δζ of EN 1991-2 eq. (6.13) to every kept mode in the moving-force runs
        (L < 30 m; 0 otherwise).
    interaction : bool
        Also run the trains that are vehicles through :func:`vbi.simulate` (no Δζ).
    irregularity : spectrum or str, optional
        A track spectrum (e.g. ``vbi.German("low")``, or a name of
        :func:`vbi.spectrum_from_name`): the vehicles run through
        :func:`vbi.etdm`; ``max(|μ| + k_sigma·σ)`` of the deck acceleration is reported.
    k_sigma : float
        k of mean + k·std (default 3).
    dt : float, optional
        Time step, s; default 1/(40 f_top), f_top the highest kept mode.
    client : None, "synchronous" or dask.distributed.Client
        Where the tasks run (one per train for moving forces, one per train and speed for
        interaction).
    material : str, optional
        Bridge type of Table 6.6 (:data:`MATERIALS`): the table's ζ is recorded, and a
        warning is given when the bridge is damped more.
    maintenance : {"careful", "standard"}
        Track maintenance: Φ₂ or Φ₃ (6.4.5.2) for the comparison with φ′dyn.
    n_points : int
        Deck points L/(n+1), …, nL/(n+1) where maxima are sought (default 19).
    interaction_speeds : array_like, optional
        Speeds (a subset of ``speeds``) for the interaction runs; default all.
    interaction_dt : float, optional
        Time step of the interaction runs, s; default dt/2. They integrate by Newmark
        (average acceleration), whose error in the peak deck acceleration is second order
        in Δt: measured on a 20 m span (f₃ = 40.5 Hz), 1.6 % at Δt = 1/(40 f₃) and 0.09 % at
        a quarter of it, where the moving forces are exact.
    contact_stiffness : float, optional
        Wheel–rail contact spring, N/m per wheelset; default the paper's 2.0e9 N/m.
    taper : float
        m of travel over which the irregularity ramps in (irregularity runs only).
    alpha : float
        Classification factor α of Load Model 71 (EN 1991-2 6.3.2(3)) for the comparison
        of 6.4.6.5(3) (:mod:`vbi.en1991.design_effect`).
    progress : bool
        Show progress bars.

    Returns
    -------
    xarray.Dataset
        Dimensions ``train``, ``speed``. ``deck_acceleration_max`` (m/s²),
        ``deck_acceleration_location`` (m), ``deflection_max`` (m, downward),
        ``deflection_location`` (m), ``phi_dyn`` (φ′dyn = max|y_dyn|/max|y_stat| − 1 at
        the point of the largest deflection), ``peak_after_exit``; with interaction the
        ``*_no_added_damping`` and ``*_interaction`` variables, with an irregularity
        ``deck_acceleration_max_irregular`` and ``deck_acceleration_std_max``. Per train
        (6.4.6.5(3)): ``static_midspan_moment`` and ``static_midspan_deflection`` (exact
        static maxima), ``design_factor`` = 1 + max φ′dyn + φ″/2 (φ″ for standard
        maintenance; φ′dyn that of the deflection, applied to the moment) and
        ``design_moment_ratio`` = design_factor × static moment / (Φ α LM71 moment).
        Attributes: limits, damping, modes and cut-off, Φ, φ″, the LM71 effects, the
        governing train and speed, ``design_effect_governing`` ("LM71" or the train whose
        dynamic effect exceeds Φ × α × LM71), and ``*_check`` = "pass" / "fail".

    Raises
    ------
    ValueError
        Bad input, naming the parameter and the clause, before anything runs.
    ImportError
        Without xarray: ``pip install 'vbi[studies]'``.
    """
    xr = require_studies("xarray", "vbi.en1991.dynamic_check")
    from ..bridges import Beam
    from ..vehicles import VehicleModel

    if not isinstance(bridge, Beam):
        raise ValueError(
            f"bridge must be a vbi.Beam (a uniform simply supported span), got {type(bridge).__name__}"
        )
    if isinstance(v_max, bool) or not isinstance(v_max, Real) or not math.isfinite(v_max) or v_max <= 0:
        raise ValueError(
            f"v_max must be the maximum line speed > 0 m/s (EN 1991-2 6.4.6.2(1)), got {v_max!r}"
        )
    v_max = float(v_max)
    limit = deck_acceleration_limit(deck)
    added_damping = _bool("added_damping", added_damping)
    interaction = _bool("interaction", interaction)
    k_sigma = nonnegative("k_sigma", k_sigma)
    if material is not None and material not in MATERIALS:
        raise ValueError(
            f"material must be None or one of {MATERIALS} (EN 1991-2 Table 6.6), got {material!r}"
        )
    if maintenance not in TRACK_MAINTENANCE:
        raise ValueError(
            f"maintenance must be one of {TRACK_MAINTENANCE} (EN 1991-2 6.4.5.2(2)), got {maintenance!r}"
        )
    n_points = integer_at_least("n_points", n_points, 1)
    taper = nonnegative("taper", taper, "m")
    lm71 = lm71_midspan_effects(bridge.length, bridge.EI, alpha)  # validates alpha (6.3.2(3))
    client = check_client(client)
    items = _trains(trains)
    L = bridge.length
    f_closed = bridge.closed_form_frequencies(3)
    cutoff = frequency_cutoff(float(f_closed[0]), float(f_closed[2]))
    n_modes = int(math.floor(math.sqrt(cutoff / f_closed[0]) + 1e-12))  # f_j = j² f₁ ≤ cut-off
    if n_modes > bridge.n_modes:
        raise ValueError(
            f"bridge has {bridge.n_modes} modes but the cut-off {cutoff:.1f} Hz needs {n_modes}: use "
            f"more elements (n_elements >= {math.ceil(n_modes / 2)})"
        )
    delta = added_damping_ratio(L) if (added_damping and L < ADDED_DAMPING_MAX_SPAN) else 0.0
    span = SimpleSpan.from_beam(bridge, n_modes, delta)
    bare = SimpleSpan.from_beam(bridge, n_modes, 0.0)
    zeta_table = damping(L, material) if material is not None else None
    if zeta_table is not None and bare.zeta[0] > zeta_table * (1 + 1e-9):
        warnings.warn(
            f"the bridge's damping ratio {bare.zeta[0]:.4g} exceeds EN 1991-2 Table 6.6 for "
            f"{material}, L = {L:g} m: {zeta_table:.4g}; the standard asks for no more",
            UserWarning,
            stacklevel=2,
        )
    speeds_given = speeds is not None
    if not speeds_given:
        speeds = check_speeds(v_max, DEFAULT_RELATIVE_STEP)
    else:
        speeds = finite_array("speeds", np.atleast_1d(speeds), ndim=1)
        if speeds.size == 0 or np.any(speeds <= 0) or np.any(np.diff(speeds) <= 0):
            raise ValueError("speeds must be increasing speeds > 0 m/s")
    dt = 1.0 / (DEFAULT_SAMPLES_PER_PERIOD * span.frequencies[-1]) if dt is None else positive("dt", dt, "s")
    points = L * np.arange(1, n_points + 1) / (n_points + 1)
    run_interaction = interaction or irregularity is not None
    if run_interaction:
        if interaction_speeds is None:
            interaction_speeds = speeds
        else:
            interaction_speeds = finite_array("interaction_speeds", np.atleast_1d(interaction_speeds), ndim=1)
            missing = [v for v in interaction_speeds if not np.any(np.isclose(speeds, v, rtol=1e-12, atol=0))]
            if missing:
                raise ValueError(f"interaction_speeds must be among speeds, got {missing[:3]} not in speeds")
        if contact_stiffness is None:
            from ..parameters import PAPER

            k = float(PAPER["k"].value)
        else:
            k = positive("contact_stiffness", contact_stiffness, "N/m")
        dt_int = dt / 2 if interaction_dt is None else positive("interaction_dt", interaction_dt, "s")
        if irregularity is not None:
            from ..track import Spectrum, spectrum_from_name

            if isinstance(irregularity, str):
                irregularity = spectrum_from_name(irregularity)
            elif not isinstance(irregularity, Spectrum):
                raise ValueError(
                    f"irregularity must be None, a vbi spectrum (e.g. vbi.German('low')) or a "
                    f"spectrum name, got {type(irregularity).__name__}"
                )
    names = [n for n, _ in items]
    shape = (len(items), speeds.size)

    started = time.perf_counter()
    mf = [None] * len(items)
    tasks = [(t,) for _, t in items]
    try:
        for i, res in run_tasks(
            _moving_force_task,
            (span, speeds, dt, points),
            tasks,
            [f"moving forces, train {n}" for n in names],
            client=client,
            progress=progress,
            desc="moving forces",
        ):
            mf[i] = res
    except TaskError as exc:
        exc.reraise()
    mf_time = time.perf_counter() - started

    def grid(results, key, fill=np.nan, dtype=float):
        out = np.full(shape, fill, dtype=dtype)
        for i, rows in enumerate(results):
            if rows is None:
                continue
            for j, r in enumerate(rows):
                if r is not None:
                    out[i, j] = r[key]
        return out

    data = {}

    def put(suffix, results, what):
        data[f"deck_acceleration_max{suffix}"] = (
            ("train", "speed"),
            grid(results, "acc"),
            {"units": "m s-2", "long_name": f"peak deck acceleration ({what})"},
        )
        data[f"deck_acceleration_location{suffix}"] = (
            ("train", "speed"),
            grid(results, "acc_x"),
            {"units": "m", "long_name": f"where it occurs ({what})"},
        )
        data[f"deflection_max{suffix}"] = (
            ("train", "speed"),
            grid(results, "defl"),
            {"units": "m", "long_name": f"largest downward deflection ({what})"},
        )
        data[f"deflection_location{suffix}"] = (
            ("train", "speed"),
            grid(results, "defl_x"),
            {"units": "m", "long_name": f"where it occurs ({what})"},
        )
        data[f"phi_dyn{suffix}"] = (
            ("train", "speed"),
            grid(results, "phi"),
            {
                "units": "1",
                "long_name": "dynamic enhancement max|y_dyn|/max|y_stat| - 1 "
                f"at the point of largest deflection ({what})",
            },
        )

    put("", mf, f"moving forces, zeta + delta zeta = {span.zeta[0]:.4g}")
    data["peak_after_exit"] = (
        ("train", "speed"),
        grid(mf, "after_exit", False, bool),
        {"long_name": "the peak deck acceleration comes after the last axle has left"},
    )
    int_time = 0.0
    if run_interaction:
        vehicles = [(i, t) for i, (_, t) in enumerate(items) if isinstance(t, VehicleModel)]
        if not vehicles:
            raise ValueError(
                "interaction=True / irregularity= need trains that are vehicles (vbi.Train, "
                "vbi.catalogue_train); HSLM trains are moving loads only"
            )
        j_of = {float(v): j for j, v in enumerate(speeds)}
        cases = [
            (i, j_of.get(float(v), int(np.argmin(np.abs(speeds - v)))), t, float(v))
            for i, t in vehicles
            for v in interaction_speeds
        ]
        bare_rows = [[None] * speeds.size for _ in items]
        int_rows = [[None] * speeds.size for _ in items]
        random = np.full(shape, np.nan)
        std = np.full(shape, np.nan)
        started = time.perf_counter()
        try:
            for c, res in run_tasks(
                _interaction_task,
                (bare, dt, dt_int, points, k, irregularity, k_sigma, taper),
                [(t, v) for _, _, t, v in cases],
                [f"interaction, train {names[i]} at {v:g} m/s" for i, _, _, v in cases],
                client=client,
                progress=progress,
                desc="interaction",
            ):
                i, j = cases[c][0], cases[c][1]
                bare_rows[i][j] = res["bare"]
                int_rows[i][j] = res["interaction"]
                if "random" in res:
                    random[i, j] = res["random"]
                    std[i, j] = res["std"]
        except TaskError as exc:
            exc.reraise()
        int_time = time.perf_counter() - started
        put("_no_added_damping", bare_rows, f"moving forces, zeta = {bare.zeta[0]:.4g}")
        put(
            "_interaction",
            int_rows,
            "vehicles, vbi.etdm mean" if irregularity is not None else "vehicles, vbi.simulate",
        )
        if irregularity is not None:
            data["deck_acceleration_max_irregular"] = (
                ("train", "speed"),
                random,
                {
                    "units": "m s-2",
                    "long_name": f"peak over time and deck points of |mean| + {k_sigma:g} std of the "
                    "deck acceleration (vehicles, vbi.etdm)",
                },
            )
            data["deck_acceleration_std_max"] = (
                ("train", "speed"),
                std,
                {"units": "m s-2", "long_name": "peak standard deviation of the deck acceleration"},
            )

    acc = data["deck_acceleration_max"][1]
    gi, gj = np.unravel_index(np.nanargmax(acc), acc.shape)
    phi_max = float(np.nanmax(data["phi_dyn"][1]))
    L_phi = determinant_length("simply_supported", span=L)
    Phi = phi(L_phi, maintenance)
    # 6.4.6.5(3): (1 + φ′dyn + φ″/2) × the train's static effect against Φ × α × LM71
    # (φ″ in place of φ″/2 for standard maintenance). φ′dyn is the enhancement of the
    # deflection at its governing point (moving forces, with Δζ), applied to the moment as
    # is usual practice; 6.4.6.5(3) defines it per load effect.
    phi_pp = phi_irregularity(L_phi, float(f_closed[0]), v_max)
    irregularity_part = phi_pp / 2 if maintenance == "careful" else phi_pp
    allowance = "phi''/2" if maintenance == "careful" else "phi''"
    static = [static_midspan_effects(t, L, bridge.EI) for _, t in items]
    moment = np.array([s.moment for s in static])
    factor = 1.0 + np.nanmax(data["phi_dyn"][1], axis=1) + irregularity_part
    ratio = factor * moment / (Phi * lm71.moment)
    for name, values, units, long_name in (
        ("static_midspan_moment", moment, "N m", "largest static mid-span bending moment of the train"),
        ("static_midspan_deflection", np.array([s.deflection for s in static]), "m",
         "largest static mid-span deflection of the train"),
        ("design_factor", factor, "1", f"1 + max phi'dyn + {allowance} (EN 1991-2 6.4.6.5(3))"),
        ("design_moment_ratio", ratio, "1", "design_factor x static moment / (Phi x alpha x LM71 moment)"),
    ):
        data[name] = (("train",), values, {"units": units, "long_name": long_name})
    worst = int(np.nanargmax(ratio))
    decision = (
        dynamic_analysis_required(v_max, L, float(f_closed[0]))
        if 4.0 <= L <= 100.0 or v_max > 200 / 3.6
        else None
    )
    attrs = {
        "title": "EN 1991-2 dynamic check (6.4.6), moving forces"
        + (" and interaction" if run_interaction else ""),
        "span": L,
        "EI": bridge.EI,
        "mass_per_length": bridge.mass_per_length,
        "line_speed": v_max,
        "design_speed": 1.2 * v_max,
        "deck": deck,
        "deck_acceleration_limit": limit,
        "frequency_cutoff": cutoff,
        "n_modes": n_modes,
        "mode_frequencies": span.frequencies.tolist(),
        "damping_ratio": bare.zeta.tolist(),
        "added_damping": delta,
        "damping_used": span.zeta.tolist(),
        "damping_table_6_6": zeta_table if zeta_table is not None else "material not given",
        "material": material if material is not None else "not given",
        "dt": dt,
        "n_points": n_points,
        "speeds": "given"
        if speeds_given
        else f"check_speeds: 40 m/s to 1.2 v_max, relative step {DEFAULT_RELATIVE_STEP:g}",
        "determinant_length": L_phi,
        "Phi": Phi,
        "track_maintenance": maintenance,
        "governing_train": names[gi],
        "governing_speed": float(speeds[gj]),
        "deck_acceleration_max": float(acc[gi, gj]),
        "deck_acceleration_check": "pass" if acc[gi, gj] <= limit else "fail",
        "phi_dyn_max": phi_max,
        "phi_dyn_check": "pass" if 1.0 + phi_max <= Phi else "fail",
        "phi_irregularity": phi_pp,
        "irregularity_allowance": allowance,
        "lm71_alpha": float(alpha),
        "lm71_midspan_moment": lm71.moment,
        "lm71_midspan_deflection": lm71.deflection,
        "design_moment_ratio_max": float(ratio[worst]),
        "design_effect_governing": names[worst] if ratio[worst] > 1.0 else "LM71",
        "peaks_after_exit": int(np.sum(data["peak_after_exit"][1])),
        "figure_6_9": decision.reason if decision is not None else "span outside Figure 6.10",
        "elapsed_moving_forces": mf_time,
        "elapsed_interaction": int_time,
        "method": "exact modal solution of moving forces (vbi.en1991.moving_forces)",
    }
    if run_interaction:
        ai = data["deck_acceleration_max_interaction"][1]
        if np.any(np.isfinite(ai)):
            ii, ij = np.unravel_index(np.nanargmax(ai), ai.shape)
            attrs |= {
                "governing_train_interaction": names[ii],
                "governing_speed_interaction": float(speeds[ij]),
                "deck_acceleration_max_interaction": float(ai[ii, ij]),
                "deck_acceleration_check_interaction": "pass" if ai[ii, ij] <= limit else "fail",
            }
        if irregularity is not None:
            attrs |= {
                "irregularity": repr(irregularity),
                "k_sigma": k_sigma,
                "taper": taper,
                "deck_acceleration_max_irregular": float(np.nanmax(random)),
                "deck_acceleration_check_irregular": "pass" if np.nanmax(random) <= limit else "fail",
            }
        attrs["contact_stiffness"] = k
        attrs["interaction_dt"] = dt_int
    coords = {
        "train": ("train", np.array(names, dtype=str)),
        "speed": ("speed", speeds, {"units": "m s-1", "long_name": "train speed"}),
        "speed_kmh": ("speed", speeds * 3.6, {"units": "km h-1", "long_name": "train speed"}),
    }
    return xr.Dataset(data, coords=coords, attrs=attrs)


def check_summary(ds) -> str:
    """A pass/fail table of a :func:`dynamic_check` Dataset, one row per train (text)."""
    limit = ds.attrs["deck_acceleration_limit"]
    Phi = ds.attrs["Phi"]
    has_int = "deck_acceleration_max_interaction" in ds
    head = (
        f"{'train':<34} {'max a (m/s²)':>12} {'at km/h':>8} {'a check':>8} {'max φ′dyn':>9} {'1+φ′ ≤ Φ':>9}"
    )
    if has_int:
        head += f" {'a interaction':>13}"
    rows = [head]
    for name in ds["train"].values:
        a = ds["deck_acceleration_max"].sel(train=name)
        j = int(np.nanargmax(a.values))
        worst = float(np.nanmax(ds["phi_dyn"].sel(train=name).values))
        a_check = "pass" if float(a[j]) <= limit else "FAIL"
        phi_check = "pass" if 1 + worst <= Phi else "FAIL"
        row = (
            f"{str(name):<34} {float(a[j]):12.3f} {float(ds['speed_kmh'][j]):8.1f} "
            f"{a_check:>8} {worst:9.3f} {phi_check:>9}"
        )
        if has_int:
            ai = ds["deck_acceleration_max_interaction"].sel(train=name).values
            row += f" {np.nanmax(ai):13.3f}" if np.any(np.isfinite(ai)) else f" {'-':>13}"
        rows.append(row)
    at = ds.attrs
    rows.append(
        f"limit {limit:g} m/s² ({at['deck']} deck, EN 1990 A2.4.4.2.1); Φ = {Phi:.3f} "
        f"({at['track_maintenance']} maintenance, L_Φ = {at['determinant_length']:g} m); modes up to "
        f"{at['frequency_cutoff']:.1f} Hz ({at['n_modes']}); ζ = {at['damping_ratio'][0]:.4g} + Δζ "
        f"{at['added_damping']:.4g}"
    )
    rows.append(
        f"governing: {at['governing_train']} at {at['governing_speed'] * 3.6:.1f} km/h, "
        f"{at['deck_acceleration_max']:.3f} m/s²: {at['deck_acceleration_check'].upper()}; "
        f"max φ′dyn = {at['phi_dyn_max']:.3f}: {at['phi_dyn_check'].upper()}"
    )
    if "design_moment_ratio_max" in at:
        allowance = at["irregularity_allowance"].replace("phi''", "φ″")
        rows.append(
            f"6.4.6.5(3): φ″ = {at['phi_irregularity']:.4f}; largest (1 + φ′dyn + {allowance}) M_train / "
            f"(Φ α M_LM71) = {at['design_moment_ratio_max']:.3f} (α = {at['lm71_alpha']:g}, "
            f"M_LM71 = {at['lm71_midspan_moment'] / 1e6:.3f} MN·m): the design moment comes from "
            + ("Φ × α × LM71" if at["design_effect_governing"] == "LM71"
               else f"the dynamic effect of {at['design_effect_governing']}")
        )
    return "\n".join(rows)
