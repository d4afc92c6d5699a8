"""The front door of the deterministic analysis: :func:`simulate` chooses an engine.

An engine is one way of running a crossing (:data:`SOLVERS`, the way
``scipy.integrate.solve_ivp`` chooses from its ``METHODS``):

* ``"iteration"`` — the whole-process inter-system iteration of Zhang & Xia (2013)
  (:func:`vbi.solvers.linear.iterate`), the paper's solver and the default for a linear
  problem; options ``tol``, ``relaxation``, ``max_sweeps``;
* ``"direct"`` — the monolithic, time-varying direct solver (:func:`vbi.solvers.linear.march`);
  no options;
* ``"newton"`` — the direct solver with Newton's method in every step for the local
  nonlinear forces (:func:`vbi.solvers.crossing.newton_crossing`), the only engine (and the
  default) for a problem with :attr:`vbi.Problem.is_nonlinear`; options ``tol``,
  ``max_iterations``.

An option given to an engine that does not take it is refused (``TypeError`` naming the
option and the engines that take it), as is a linear engine for a nonlinear problem.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from .._deprecation import legacy_call
from .._validation import choice, integer_at_least, positive
from ..track.spectra import Spectrum
from .crossing import newton_crossing
from .excitation import evaluate_profile, evaluate_profile_rate
from .linear import iterate, march
from .outputs import parse_outputs
from .problem import Problem
from .results import SimulationResult
from .taps import Recorder
from .track_crossing import simulate_track

__all__ = ["simulate", "SOLVERS", "Engine", "check_engine_options", "check_profile", "check_rigid_solver"]


@dataclass(frozen=True)
class Engine:
    """One engine of a front door: its name, whether it handles nonlinear problems, and
    its options with their defaults (what the front door fills in when an option is None)."""

    name: str
    nonlinear: bool
    options: MappingProxyType
    summary: str


def _engine(name, nonlinear, summary, **options) -> Engine:
    return Engine(name, nonlinear, MappingProxyType(options), summary)


#: The engines of :func:`simulate`, by name.
SOLVERS = MappingProxyType({
    "iteration": _engine("iteration", False, "whole-process iteration (Zhang & Xia 2013)",
                         tol=1e-10, relaxation=1.0, max_sweeps=100),
    "direct": _engine("direct", False, "monolithic direct solver"),
    "newton": _engine("newton", True, "direct solver with Newton's method in every step",
                      tol=1e-10, max_iterations=50),
})


def check_engine_options(door: str, engines, engine: str, given: dict, word: str = "solver",
                         valid: tuple[str, ...] = ()) -> dict:
    """The options of ``engine`` with ``given`` (not None) filled in over its defaults.

    ``TypeError`` for an option given that ``engine`` does not take, naming the engines
    that do; for a name no engine takes, the nearest of ``valid`` and the engines' options.
    """
    accepted = engines[engine].options
    for key, value in given.items():
        if value is not None and key not in accepted:
            takers = [name for name, e in engines.items() if key in e.options]
            if not takers:
                known = sorted(set(valid) | {k for e in engines.values() for k in e.options})
                near = difflib.get_close_matches(key, known, n=1)
                hint = f"; did you mean {near[0]!r}?" if near else f"; valid: {known}"
                raise TypeError(f"{door}() got an unexpected keyword argument {key!r}{hint}")
            raise TypeError(f"{door}: {key}= does not apply to {word}={engine!r} (it is an option of "
                            f"{word}={' or '.join(repr(t) for t in takers)}); remove it or choose "
                            f"that {word}")
    return {key: (default if given.get(key) is None else given[key]) for key, default in accepted.items()}


def check_rigid_solver(door: str, problem: Problem, solver: str) -> None:
    """Refuse an engine that cannot solve a rigid contact (``contact="rigid"``), before any work.

    The rigid tie has no contact spring: the whole-process iteration's vehicle sweep rides
    on the springs, and the Newton crossing of the deck (:mod:`vbi.solvers.crossing`)
    solves the springs' laws. With a track ``solver="newton"`` on a linear problem is the
    track's direct solver, which solves the rigid tie, so only the deck's is refused.

    Parameters
    ----------
    door : str
        The front door calling (``"simulate"``, ``"monte_carlo"``), for the message.
    problem : Problem
        The problem; nothing is checked unless ``problem.contact == "rigid"``.
    solver : str
        The engine chosen, one of :data:`SOLVERS`.

    Raises
    ------
    ValueError
        For ``contact="rigid"`` with ``solver="iteration"``, or with ``solver="newton"``
        and no track; the message names ``solver='direct'`` (the default for a rigid contact).
    """
    if problem.contact != "rigid":
        return
    if solver == "iteration":
        raise ValueError(f"{door}: contact='rigid' is solved by solver='direct' (the default then), not by "
                         f"the whole-process iteration, whose vehicle sweep rides on contact springs")
    if solver == "newton" and problem.track is None:
        raise ValueError(f"{door}: contact='rigid' is solved by solver='direct' (the default then), not by "
                         f"solver='newton', whose Newton crossing solves the laws of contact springs "
                         f"(a rigid contact is linear and has none)")


def check_profile(door: str, irregularity) -> None:
    """``TypeError`` when ``irregularity`` is a spectrum (or its name) instead of one profile.

    A spectrum describes a random field; :func:`simulate` runs one deterministic profile
    (or a batch of them), so the message says how to get either.
    """
    if isinstance(irregularity, (Spectrum, str)):
        what = (f"the spectrum {irregularity.name!r}" if isinstance(irregularity, Spectrum)
                else f"the string {irregularity!r}")
        raise TypeError(
            f"{door}: irregularity must be one profile r(x) (a callable, an array or None), got "
            f"{what}. For the statistics of the random field call vbi.etdm(problem, spectrum) "
            f"(or vbi.pem, vbi.monte_carlo); for one crossing over a sample of it call "
            f"{door}(problem, spectrum.sample(1, rng=0)[0]).")


@legacy_call(positional=("solver", "outputs", "tol", "relaxation", "max_sweeps", "max_iterations"),
             renamed={"profile": "irregularity"}, name="simulate")
def simulate(problem: Problem, irregularity: Callable | np.ndarray | None = None, *,
             solver: str | None = None, outputs: Iterable[str] | None = None,
             tol: float | None = None, relaxation: float | None = None,
             max_sweeps: int | None = None, max_iterations: int | None = None,
             profile_slope: np.ndarray | None = None) -> SimulationResult:
    """Run one crossing (or a batch of crossings) of ``problem``.

    Parameters
    ----------
    problem : Problem
        The crossing: vehicle, bridge, speed, Δt, start.
    irregularity : callable r(x), array or None
        One deterministic deck profile: the irregularity in metres at positions x (m),
        e.g. ``spectrum.sample(1, rng=0)[0]``; a callable returning a leading sample axis
        (such as :class:`vbi.IrregularitySamples`) runs a batch; an array gives r at the
        axles, ``(n + 1, n_axles)`` or ``(S, n + 1, n_axles)``. None: a smooth deck.
        (A spectrum is a random field, not a profile: its statistics come from
        :func:`vbi.etdm`, :func:`vbi.pem` or :func:`vbi.monte_carlo`.) Before this release
        ``profile=``, still accepted with a DeprecationWarning.
    solver : {"iteration", "direct", "newton"}, optional
        The engine (:data:`SOLVERS`); default ``"iteration"`` for a linear problem,
        ``"direct"`` with a track, tyre damping or ``contact="rigid"``, and ``"newton"``
        for a nonlinear one (the only engine that solves it; with a track, the track
        engine with Newton's method on the contact forces,
        :mod:`vbi.solvers.track_crossing`).
    outputs : iterable of str, optional
        Response names (see :mod:`vbi.solvers.outputs`); default every DOF, its
        acceleration, the body aliases, mid-span deflection and acceleration, and the
        contact forces.
    tol : float, optional
        ``"iteration"``: relative change of the contact-point deflections at which to stop
        (default 1e-10). ``"newton"``: tolerance on the scaled residuals of each step's
        local system (default 1e-10, see :mod:`vbi.solvers.crossing`).
    relaxation : float, optional
        ``"iteration"`` only: under-relaxation factor in (0, 1] (default 1: none).
    max_sweeps : int, optional
        ``"iteration"`` only: RuntimeError if not converged after this many sweeps (100).
    max_iterations : int, optional
        ``"newton"`` only: Newton updates allowed per step (50); beyond,
        :class:`vbi.NewtonConvergenceError`.
    profile_slope : array, optional
        With contact damping and ``irregularity`` given as values: the profile's slope r′ at the
        contact points, same shape, m/m (unwindowed, like the values). A callable profile
        gives its own slope (:func:`vbi.solvers.excitation.evaluate_profile_rate`).

    Returns
    -------
    SimulationResult
        (:class:`vbi.solvers.results.NonlinearSimulationResult` from ``"newton"``.)

    Raises
    ------
    TypeError
        An option that the chosen solver does not take, an unknown keyword (naming the
        nearest valid one), or a spectrum where a profile is expected.
    ValueError
        A bad problem, profile, output name or option value; a linear solver for a
        nonlinear problem; for ``contact="rigid"``, ``solver="iteration"`` or (without a
        track) ``solver="newton"`` (:func:`check_rigid_solver`: use ``solver="direct"``).

    Examples
    --------
    >>> import vbi
    >>> problem = vbi.paper_problem("simplified", speed=20.0, dt=0.02)
    >>> sample = vbi.Irregularity().sample(1, rng=7)[0]
    >>> crossing = vbi.simulate(problem, sample, solver="direct", outputs=["bridge_midspan"])
    >>> crossing["bridge_midspan"].shape == problem.t.shape
    True
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    check_profile("simulate", irregularity)
    profile = irregularity
    if solver is None:
        solver = ("newton" if problem.is_nonlinear
                  else "direct" if (problem.has_contact_damping or problem.track is not None
                                    or problem.contact == "rigid")
                  else "iteration")
    if problem.has_contact_damping and solver != "direct":
        raise ValueError(f"contact_damping (tyre damping) is solved by solver='direct', not {solver!r}")
    choice("solver", solver, tuple(SOLVERS))
    check_rigid_solver("simulate", problem, solver)
    if problem.is_nonlinear and not SOLVERS[solver].nonlinear:
        why = "Bouc–Wen vehicle elements" if getattr(problem.vehicle, "elements", ()) else \
            f"contact={problem.contact!r}"
        raise ValueError(f"solver={solver!r} is linear and the problem is nonlinear ({why}): use "
                         f"solver='newton' (the default for a nonlinear problem)")
    options = check_engine_options("simulate", SOLVERS, solver,
                                   dict(tol=tol, relaxation=relaxation, max_sweeps=max_sweeps,
                                        max_iterations=max_iterations))
    if "tol" in options:
        positive("tol", options["tol"])
    if solver == "newton":
        integer_at_least("max_iterations", options["max_iterations"], 1)
    if problem.track is not None:  # wheels on the rail, the rail on the bridge
        rate_values = None
        if problem.has_contact_damping:
            rate_values = _rate_values(problem, profile, profile_slope, evaluate_profile(problem, profile))
        return simulate_track(problem, profile, solver, outputs, rate_values=rate_values,
                              **(options if solver == "newton" else {}))
    if solver == "newton":
        return newton_crossing(problem, profile, outputs, **options)
    if solver == "iteration":
        if not 0 < options["relaxation"] <= 1:
            raise ValueError(f"relaxation must be in (0, 1], got {options['relaxation']!r}")
        integer_at_least("max_sweeps", options["max_sweeps"], 1)
    specs = parse_outputs(problem, outputs)
    r = evaluate_profile(problem, profile)
    squeeze = r.ndim == 2
    r3 = r[None] if squeeze else r
    rec = Recorder(problem, specs, r3.shape[0], keep_modal=squeeze)
    rate = None
    if problem.has_contact_damping:
        rate_values = _rate_values(problem, profile, profile_slope, r)
        rate_values = rate_values[None] if rate_values.ndim == 2 else rate_values
        rate = lambda j: rate_values[:, j]  # noqa: E731
    if solver == "direct" or problem.moving_loads:
        march(problem, lambda j: r3[:, j], r3.shape[0], rec.record, rate=rate)
        sweeps, residual = 1, 0.0
    else:
        sweeps, residual = iterate(problem, r3, rec, options["tol"], options["relaxation"],
                                   options["max_sweeps"])
    return SimulationResult(t=problem.t, histories=rec.histories(squeeze), solver=solver,
                            sweeps=sweeps, residual=residual, problem=problem, _modal=rec.modal)


def _rate_values(problem, profile, profile_slope, r):
    """The rate of the windowed irregularity at the contact points, d r̃/dt (m/s), shaped as
    the profile's values ``r``: from ``profile_slope`` (values given as an array) or from
    the profile itself (:func:`vbi.solvers.excitation.evaluate_profile_rate`)."""
    if profile_slope is None:
        return evaluate_profile_rate(problem, profile)
    slope = np.asarray(profile_slope, dtype=float)
    if slope.shape != r.shape:
        raise ValueError(f"profile_slope must have the shape of the profile values {r.shape}, "
                         f"got {slope.shape}")
    values = np.asarray(profile, dtype=float)  # the values as given (unwindowed)
    return slope * problem.axle_velocities * problem.axle_window + values * problem.axle_window_rate
