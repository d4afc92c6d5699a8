"""Monte Carlo simulation: the reference the explicit time-domain method is checked against.

Samples of the irregularity come from the spectral representation method
(:meth:`vbi.Irregularity.sample`); each batch of samples is run by the coupled solvers
of :mod:`vbi.solvers.coupled`, vectorised over the batch (no Python loop per sample).

The N samples are drawn in batches of a fixed ``batch_size``; batch b has its own random
stream, ``numpy.random.SeedSequence(seed).spawn(n_batches)[b]``, and returns its shifted
sums (:func:`monte_carlo_batch`). The batches' sums are combined in batch order
(:func:`combine_batches`), so the result depends on the seed and the batch size only,
and is the same bit for bit whether the batches run in a loop here or on any number of
Dask workers in any order (``client=``).
"""

from __future__ import annotations

import inspect
import time
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .._deprecation import legacy_call
from .._parallel import TaskError, check_client, run_tasks
from .._validation import choice, integer_at_least
from ..solvers.coupled import SOLVERS, check_engine_options, check_rigid_solver, simulate
from ..solvers.excitation import evaluate_profile
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem, ResolutionWarning
from ..track.irregularity import DEFAULT_N_FREQUENCIES, Irregularity
from ..track.registry import as_spectrum
from ..track.spectra import band_max
from .covariance import path_length
from .statistics import Statistics

__all__ = ["monte_carlo", "monte_carlo_batch", "combine_batches", "BatchSums", "batch_seeds", "seed_root",
           "draw_samples", "batch_irregularity", "batch_sums"]


@legacy_call(renamed={"seed": "rng"}, name="draw_samples")
def draw_samples(problem: Problem, spectrum, n_samples: int, rng, check_resolution: bool = True):
    """Seeded irregularity samples for ``problem``, with a period of at least 4× its path.

    Eq. 56 keeps its historical frequency grid (period 2π·4096/Ω_max ≈ 2573 m) while
    that is long enough, so the paper's results stay bit for bit; any other spectrum (or
    a longer path) gets the grid :meth:`vbi.Spectrum.sample` chooses from the path length.
    Warns with :class:`vbi.ResolutionWarning` when Δt does not resolve the band (unless
    ``check_resolution`` is False).

    Parameters
    ----------
    problem : Problem
        Its path (approach, deck, axle spread) sets the period of the samples.
    spectrum : Spectrum or str
        The irregularity spectrum, a spectrum name or None (Eq. 56), as
        :func:`vbi.track.as_spectrum` takes it.
    n_samples : int
        Sample functions S >= 1.
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        For :func:`numpy.random.default_rng`; the same value gives the same samples.
        Before this release ``seed=``, still accepted with a DeprecationWarning.
    check_resolution : bool
        Warn with :class:`vbi.ResolutionWarning` when Δt does not resolve the band.

    Returns
    -------
    IrregularitySamples
        S sample functions r(x), m.
    """
    spectrum = as_spectrum(spectrum)
    if check_resolution:
        problem.check_resolution(band_max(spectrum), stacklevel=5)
    length = path_length(problem)
    if isinstance(spectrum, Irregularity):
        default_period = 2 * np.pi * DEFAULT_N_FREQUENCIES / spectrum.omega_max
        if default_period >= 4 * length:
            return spectrum.sample(n_samples, rng)
    return spectrum.sample(n_samples, rng, length=length)


@dataclass(frozen=True, eq=False)
class BatchSums:
    """What one batch of Monte Carlo samples contributes (shifted sums, per output).

    Attributes
    ----------
    index : int
        Batch number b (0-based).
    n_samples : int
        Samples in the batch, n_b.
    shift : mapping name → ndarray
        The batch's first sample history s_b, shape of the output ``(n + 1[, n_axles])``.
    total, total_sq : mapping name → ndarray
        ``Σ (h − s_b)`` and ``Σ (h − s_b)²`` over the batch's samples.
    max_sweeps : int
        Largest number of iteration sweeps the coupled solver needed.
    n_frequencies : int
        Frequencies K of the spectral representation.
    samples : mapping name → ndarray, optional
        Every history ``(n_b, n + 1[, n_axles])`` when asked for.
    """

    index: int
    n_samples: int
    shift: dict
    total: dict
    total_sq: dict
    max_sweeps: int
    n_frequencies: int
    samples: dict | None = field(default=None, repr=False)


def seed_root(rng) -> np.random.SeedSequence:
    """The root :class:`numpy.random.SeedSequence` of a seed given as ``rng=``.

    Parameters
    ----------
    rng : int, sequence of int, numpy.random.SeedSequence, numpy.random.Generator or None
        An int (or sequence of ints) seeds the root; a SeedSequence is copied (not
        modified, so the same one gives the same root again); a Generator is advanced once
        to draw a root; None takes fresh entropy (the root's ``entropy`` repeats the run).

    Returns
    -------
    numpy.random.SeedSequence
        A new root. Studies that must give several runs the same samples pass it to each.

    Raises
    ------
    ValueError
        ``rng`` is none of these.
    """
    if isinstance(rng, np.random.SeedSequence):
        return np.random.SeedSequence(rng.entropy, spawn_key=rng.spawn_key, pool_size=rng.pool_size)
    if isinstance(rng, np.random.Generator):
        return np.random.SeedSequence([int(v) for v in rng.integers(0, 2**63, size=4)])
    try:
        return np.random.SeedSequence(rng)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"rng (seed) must be a non-negative integer, a numpy SeedSequence or Generator, "
                         f"or None, got {rng!r}") from exc


def batch_seeds(seed, n_batches: int) -> tuple[list[np.random.SeedSequence], object]:
    """The batches' seed sequences ``seed_root(seed).spawn(n_batches)`` and the root entropy.

    ``seed`` is an int (or sequence of ints), a :class:`numpy.random.SeedSequence` (used
    as the root, not modified), a :class:`numpy.random.Generator` (advanced once to draw a
    root) or None (fresh entropy, returned so the run can be repeated); see
    :func:`seed_root`.
    """
    root = seed_root(seed)
    return root.spawn(n_batches), root.entropy


def monte_carlo_batch(problem: Problem, irregularity, index: int, seed_sequence: np.random.SeedSequence,
                      n_samples: int, outputs: Sequence[str], solver: str = "iteration",
                      mean_r=0.0, keep_samples: bool = False,
                      solver_options: dict | None = None) -> BatchSums:
    """Run one batch of Monte Carlo samples and return its shifted sums.

    Parameters
    ----------
    problem : Problem
    irregularity : spectrum
        :func:`draw_samples` draws the batch's irregularity samples from it.
    index : int
        Batch number (kept in the result to combine batches in order).
    seed_sequence : numpy.random.SeedSequence
        The batch's stream (see :func:`batch_seeds`).
    n_samples : int
        Samples in this batch.
    outputs : sequence of str
        Response names.
    solver : {"iteration", "direct"}
    mean_r : float or (n + 1, n_axles) ndarray
        Deterministic mean irregularity at the axles added to every sample, m.
    keep_samples : bool
        Return every history too.
    solver_options : dict, optional
        Passed to :func:`vbi.simulate`.

    Returns
    -------
    BatchSums
        Shifted by the batch's first sample, so the variance stays accurate when the mean
        dominates (bridge deflection).
    """
    options = dict(solver_options or {})
    if problem.has_contact_damping:
        if not np.isscalar(mean_r) or mean_r != 0.0:
            raise ValueError("monte_carlo with contact damping and a mean profile is not supported: the "
                             "mean profile's slope is not known from its values")
        r, n_frequencies, options["profile_slope"] = batch_irregularity(
            problem, irregularity, seed_sequence, n_samples, mean_r, slope=True)
    else:
        r, n_frequencies = batch_irregularity(problem, irregularity, seed_sequence, n_samples, mean_r)
    res = simulate(problem, r, solver=solver, outputs=list(outputs), **options)
    return batch_sums(index, res, outputs, keep_samples, max_sweeps=int(res.sweeps),
                      n_frequencies=n_frequencies)


def batch_irregularity(problem: Problem, spectrum, seed_sequence, n_samples: int, mean_r=0.0,
                       slope: bool = False):
    """A batch's irregularity at the contact points, ``(n_b, n + 1, n_axles)`` (m), and K.

    For one vehicle at constant speed axle a runs along ``x_a(0) + v Δt j``: the samples
    are evaluated there by the chirp-z transform (:meth:`vbi.IrregularitySamples.on_tracks`);
    otherwise exactly at the axle positions. The solvers apply the taper. With ``slope``
    the samples' slopes r′ there too (a third value; for contact damping).
    """
    samples = draw_samples(problem, spectrum, n_samples, seed_sequence, check_resolution=False)
    if problem.uniform_motion:
        x0 = problem.axle_positions[0]
        r = samples.on_tracks(x0, problem.speed * problem.dt, problem.n_steps + 1) + mean_r
    else:  # the axles do not move by equal steps: evaluate the samples where they are
        r = samples(problem.axle_positions) + mean_r
    if not slope:
        return r, samples.n_frequencies
    ds = samples.derivative()
    if problem.uniform_motion:
        r_slope = ds.on_tracks(x0, problem.speed * problem.dt, problem.n_steps + 1)
    else:
        r_slope = ds(problem.axle_positions)
    return r, samples.n_frequencies, r_slope


def batch_sums(index: int, histories, outputs: Sequence[str], keep_samples: bool = False,
               max_sweeps: int = 1, n_frequencies: int = 0) -> BatchSums:
    """The shifted sums of one batch's histories (``histories[name]``: ``(n_b, n + 1[, …])``)."""
    shift, total, total_sq, kept = {}, {}, {}, {}
    for name in outputs:
        h = histories[name]
        shift[name] = h[0].copy()
        d = h - shift[name]
        total[name] = d.sum(axis=0)
        total_sq[name] = (d**2).sum(axis=0)
        if keep_samples:
            kept[name] = h
    return BatchSums(index=int(index), n_samples=int(h.shape[0]), shift=shift, total=total,
                     total_sq=total_sq, max_sweeps=int(max_sweeps), n_frequencies=int(n_frequencies),
                     samples=kept if keep_samples else None)


def combine_batches(batches: Sequence[BatchSums]) -> tuple[dict, dict]:
    """Mean and standard deviation (ddof = 1) from batch sums, combined in batch order.

    Batch b gives its mean ``m_b = s_b + S_b/n_b`` and sum of squared deviations
    ``M_b = Q_b − S_b²/n_b`` (S, Q the shifted sums); batches are merged pairwise in
    order (Chan, Golub & LeVeque 1979): with δ = m_b − m,
    ``m ← m + δ n_b/(n + n_b)``, ``M ← M + M_b + δ² n n_b/(n + n_b)``, ``n ← n + n_b``;
    finally ``var = M/(N − 1)``.
    """
    batches = sorted(batches, key=lambda b: b.index)
    names = list(batches[0].shift)
    mean, std = {}, {}
    n_total = sum(b.n_samples for b in batches)
    for name in names:
        n = 0
        m = m2 = None
        for b in batches:
            nb = b.n_samples
            mb = b.shift[name] + b.total[name] / nb
            m2b = b.total_sq[name] - b.total[name] ** 2 / nb
            if m is None:
                n, m, m2 = nb, mb, m2b
                continue
            delta = mb - m
            m = m + delta * (nb / (n + nb))
            m2 = m2 + m2b + delta**2 * (n * nb / (n + nb))
            n += nb
        mean[name] = m
        std[name] = np.sqrt(np.clip(m2 / (n_total - 1), 0.0, None))
    return mean, std


@legacy_call(positional=("n_samples", "seed", "solver", "outputs", "batch_size", "progress",
                         "keep_samples", "mean_profile", "client"), renamed={"seed": "rng"},
             name="monte_carlo")
def monte_carlo(problem: Problem, irregularity=None, *,
                n_samples: int = 1000, rng=0, solver: str | None = None,
                outputs: Iterable[str] | None = None, batch_size: int = 250,
                progress: bool | None = None, keep_samples: bool = False,
                mean_profile=None, client=None, **solver_options) -> Statistics:
    """Sample means and standard deviations of responses.

    Parameters
    ----------
    problem : Problem
        The crossing, linear or nonlinear.
    irregularity : spectrum or str, optional
        Default: Eq. 56 with the paper's parameters; a vbi spectrum or its name.
    n_samples : int
        Sample size N >= 2 (the paper: 1000).
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        Root of the batches' streams ``SeedSequence(rng).spawn(n_batches)``
        (:func:`batch_seeds`; default 0): the same value and ``batch_size`` give the same
        result bit for bit, serially or on any number of workers (SPEC 7). Before this
        release ``seed=``, still accepted with a DeprecationWarning.
    solver : {"iteration", "direct", "newton"}, optional
        Engine of :func:`vbi.simulate`; default ``"iteration"`` (the paper's Monte Carlo
        uses the whole-process iteration) for a linear problem, ``"direct"`` for one with a
        track, tyre damping or ``contact="rigid"``, ``"newton"`` for a nonlinear one (with
        a track: the track engine's Newton on the contact forces).
    outputs : iterable of str, optional
        Response names (see :mod:`vbi.solvers.outputs`).
    batch_size : int
        Samples run together, one random stream per batch (memory grows linearly with
        it). Part of the definition of the sample set: another batch size draws other
        samples (with the same statistics).
    progress : bool, optional
        Show a progress bar over batches; default when more than one batch is run.
    keep_samples : bool
        Keep every sample's histories in ``Statistics.samples``.
    mean_profile : callable r̄(x), optional
        Deterministic mean irregularity added to every sample (as in :func:`vbi.etdm`).
    client : None, "synchronous" or dask.distributed.Client
        None runs the batches in a loop here; a Dask client runs them on its workers (the
        problem and spectrum scattered once); "synchronous" runs them through Dask's
        synchronous scheduler in this process. The result is the same bit for bit.
    **solver_options
        Options of the solver, passed to :func:`vbi.simulate` (``tol``, ``relaxation``,
        ``max_sweeps`` for "iteration"; ``tol``, ``max_iterations`` for "newton"). An
        option the solver does not take, or a misspelt argument, is a TypeError before
        any sample runs.

    Returns
    -------
    Statistics
        Means and standard deviations (ddof = 1) at t_0 … t_n.

    Raises
    ------
    TypeError
        A solver option the solver does not take, or an unknown keyword (naming the
        nearest valid one), before any sample runs.
    ValueError
        Bad input; a solver that cannot solve the problem (``contact="rigid"`` with
        ``solver="iteration"``, or with ``solver="newton"`` and no track: use
        ``solver="direct"``), before any sample is drawn.

    Examples
    --------
    >>> import vbi
    >>> problem = vbi.paper_problem("simplified", speed=20.0, dt=0.02)
    >>> mcs = vbi.monte_carlo(problem, n_samples=20, rng=0, solver="direct",
    ...                       outputs=["bridge_midspan"], progress=False)
    >>> mcs.n_samples, mcs.std["bridge_midspan"].shape == problem.t.shape
    (20, True)
    """
    start = time.perf_counter()
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    irregularity = as_spectrum(irregularity)
    n_samples = integer_at_least("n_samples", n_samples, 2)
    batch_size = integer_at_least("batch_size", batch_size, 1)
    if solver is None:
        solver = ("newton" if problem.is_nonlinear
                  else "direct" if (problem.has_contact_damping or problem.track is not None
                                    or problem.contact == "rigid")
                  else "iteration")
    choice("solver", solver, tuple(SOLVERS))
    check_rigid_solver("monte_carlo", problem, solver)
    check_engine_options("monte_carlo", SOLVERS, solver, solver_options,
                         valid=tuple(inspect.signature(monte_carlo).parameters))
    client = check_client(client)
    specs = parse_outputs(problem, outputs)
    names = [s.name for s in specs]
    problem.check_resolution(band_max(irregularity), stacklevel=4)  # the user, past legacy_call
    mean_r = 0.0
    if mean_profile is not None:
        with warnings.catch_warnings():  # the unwindowed mean; not the user's problem (rigid, no taper)
            warnings.simplefilter("ignore", ResolutionWarning)
            mean_r = evaluate_profile(problem.replace(taper=0.0), mean_profile)
    sizes = [min(batch_size, n_samples - i) for i in range(0, n_samples, batch_size)]
    seed = rng
    seeds, entropy = batch_seeds(seed, len(sizes))
    show = len(sizes) > 1 if progress is None else bool(progress)
    shared = (problem, irregularity)
    tasks = [(b, seeds[b], sizes[b], names, solver, mean_r, keep_samples, dict(solver_options))
             for b in range(len(sizes))]
    labels = [f"Monte Carlo batch {b} ({sizes[b]} samples)" for b in range(len(sizes))]
    results: list[BatchSums | None] = [None] * len(sizes)
    try:
        for b, sums in run_tasks(monte_carlo_batch, shared, tasks, labels, client=client,
                                 progress=show, desc=f"Monte Carlo ({solver})", weights=sizes):
            results[b] = sums
    except TaskError as exc:
        exc.reraise()
    mean, std = combine_batches(results)
    return Statistics(
        problem=problem, t=problem.t, mean=mean, std=std, method="monte_carlo", n_samples=n_samples,
        elapsed=time.perf_counter() - start,
        info={"solver": solver, "seed": seed if isinstance(seed, (int, np.integer)) else None,
              "seed_entropy": entropy, "batch_size": batch_size, "n_batches": len(sizes),
              "max_sweeps_used": max(r.max_sweeps for r in results),
              "n_frequencies": results[0].n_frequencies},
        samples=None if not keep_samples else
        {k: np.concatenate([r.samples[k] for r in results]) for k in names},
    )
