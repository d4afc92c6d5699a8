"""ETDM without N × N matrices: the moments marched step by step with the coupled solver.

The explicit map ``F = A r + B`` (Eqs. 45–46) is linear in the irregularity, and so is
every response: ``y = Ã F (+ c)``. With a covariance factor of the irregularity at the
contact points, ``cov(r̃) ≈ U Uᵀ`` (U: N × q, N = n·n_axles), the responses' covariance is
``(Ã A U)(Ã A U)ᵀ``, and the variance of output y at ``t_j`` is the sum of squares of
row j of ``Ã A U`` (Eqs. 48, 54–55). Each column of ``A U`` is the contact-force history
the coupled system produces when the deck carries column ``u_c`` of U as its
irregularity — which is exactly what the direct solver :func:`vbi.solvers.march`
computes, for all columns at once as one batch. So the moments follow from one pass of
the time stepping over the q columns (without gravity) plus one pass for the mean
(gravity and ``E(r)``), accumulating ``Σ_c y_c(t_j)²`` as it goes: no N × N matrix is
ever formed, the memory is O(q · (DOFs + modes + axles)) per step plus the output
histories, and the time is O(n · q · (DOFs + modes + axles²)).

The columns never need to be stored either. From the spectrum itself (a deterministic
quadrature of the band, :meth:`vbi.track.Spectrum.quadrature`), ``R_W(τ) ≈ Σ_k w_k
cos(Ω_k τ)``, so ``r(x) = Σ_k √w_k (ξ_k cos Ω_k x + η_k sin Ω_k x)`` with independent
standard normal ξ, η has that covariance, and the columns at step j are
``w(v t_j) √w_k cos(Ω_k x_a(t_j))`` and ``… sin …`` — made on the fly, step by step.
A pivoted-Cholesky factor (:func:`irregularity_covariance_factor`) serves as well for
small problems.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .._cores import usable_cores
from .._progress import format_bytes, progress_bar
from ..solvers.excitation import evaluate_profile, evaluate_profile_rate
from ..solvers.linear import march
from ..solvers.outputs import OutputSpec
from ..solvers.problem import Problem
from ..solvers.taps import OutputTaps
from .covariance import CovarianceColumns, covariance_columns
from .statistics import Statistics

__all__ = ["march_moments", "march_columns", "default_workers", "history_arrays", "SumOfSquares",
           "FirstSample", "marching_etdm", "MeanExcitation", "mean_rate_of", "chunk_memory"]


def default_workers() -> int:
    """Threads that march column chunks at once: the cores this process may use."""
    return usable_cores()


def history_arrays(taps: OutputTaps, problem: Problem, extra: tuple = ()) -> dict[str, np.ndarray]:
    """Zeroed histories of every output: ``(n + 1, *extra)``, ``(n + 1, n_axles, *extra)`` for
    contact forces and wheel unloading."""
    n1, na = problem.n_steps + 1, problem.vehicle.n_axles
    return {s.name: np.zeros((n1, na, *extra) if s.kind in ("contact", "unloading") else (n1, *extra))
            for s in taps.specs}


class SumOfSquares:
    """Accumulates ``Σ_c y_c(t_j)²`` and the lag-one products ``Σ_c y_c(t_{j−1})·y_c(t_j)``
    over the batch for every output."""

    def __init__(self, taps: OutputTaps, problem: Problem):
        self.taps = taps
        self.total = history_arrays(taps, problem)
        self.lag = history_arrays(taps, problem)
        self._previous = {}

    def __call__(self, j, veh, bri, F):
        for name, value in self.taps(veh, bri, F).items():
            self.total[name][j] += np.einsum("c...,c...->...", value, value)
            if j > 0:
                self.lag[name][j] += np.einsum("c...,c...->...", self._previous[name], value)
            self._previous[name] = np.array(value)  # the taps may return views of the state


class FirstSample:
    """Keeps the first (only) batch entry of every output: the mean run."""

    def __init__(self, taps: OutputTaps, problem: Problem):
        self.taps = taps
        self.value = history_arrays(taps, problem)

    def __call__(self, j, veh, bri, F):
        for name, value in self.taps(veh, bri, F).items():
            self.value[name][j] = value[0]


def march_moments(problem: Problem, specs: tuple[OutputSpec, ...], source: CovarianceColumns,
                  mean_excitation: Callable[[int], np.ndarray] | None = None,
                  chunk_size: int = 1024, workers: int | None = None, progress: bool | None = False,
                  contact_blocks: bool = False):
    """Means and standard deviations of ``specs`` by marching (see the module docstring).

    Parameters
    ----------
    source : CovarianceColumns
        The factor's columns, made step by step.
    mean_excitation : callable j → (n_axles,), optional
        The (windowed) mean irregularity E(r̃) at the contact points at t_j, m.
    chunk_size : int
        Columns marched together; memory grows linearly with it.
    workers : int, optional
        Threads marching chunks at once (default: the usable cores), each with
        single-threaded BLAS. The chunks are fixed by ``chunk_size`` and their sums are
        added in chunk order, so the result does not depend on ``workers``.
    progress : bool or None
        A progress bar over the factor's columns (:func:`vbi._progress.show_progress`),
        its description the memory of the chunks in flight (:func:`chunk_memory`).
    contact_blocks : bool
        March with the nonzero blocks of the contact-point mode shapes only
        (:func:`vbi.solvers.linear.march`); equal to rounding.

    Returns
    -------
    mean, std, lag : dict name → (n + 1,) or (n + 1, n_axles) arrays
        ``lag[j] = cov(y(t_{j−1}), y(t_j))`` (0 at j = 0).
    """
    taps = OutputTaps(problem, specs)
    na = problem.vehicle.n_axles
    mean_run = FirstSample(taps, problem)
    mean_rate = mean_rate_of(problem, mean_excitation)
    if mean_excitation is None:
        zero = np.zeros((1, na))
        march(problem, lambda j: zero, 1, mean_run, gravity=True, rate=mean_rate,
              contact_blocks=contact_blocks)
    else:
        march(problem, lambda j: mean_excitation(j)[None, :], 1, mean_run, gravity=True, rate=mean_rate,
              contact_blocks=contact_blocks)

    chunks = [slice(start, min(start + chunk_size, source.n_columns))
              for start in range(0, source.n_columns, chunk_size)]
    workers = default_workers() if workers is None else workers
    memory = chunk_memory(problem, min(chunk_size, source.n_columns), len(specs)) * min(workers, len(chunks))
    desc = f"marching ETDM, {source.n_columns} columns × {problem.n_steps} steps (≈ {format_bytes(memory)})"
    with progress_bar(source.n_columns, desc, progress, unit="col") as bar:
        parts = march_columns(problem, source, chunks, lambda chunk: SumOfSquares(taps, problem), workers,
                              on_done=bar.update, contact_blocks=contact_blocks)
    sums = SumOfSquares(taps, problem)
    total, lag = sums.total, sums.lag
    for part in parts:  # in chunk order: the same sums for any number of workers
        for name in total:
            total[name] += part.total[name]
            lag[name] += part.lag[name]
    std = {name: np.sqrt(value) for name, value in total.items()}
    return mean_run.value, std, lag


def chunk_memory(problem: Problem, n_columns: int, n_outputs: int) -> int:
    """Bytes one chunk of ``n_columns`` holds while it marches (an estimate).

    The vehicle and bridge states (displacement, velocity, acceleration and their
    predictors) and the contact excitation per column, and two running sums per output.
    """
    n_states = 6 * (problem.vehicle.n_dof + problem.n_modes) + 4 * problem.vehicle.n_axles
    return int(8 * n_columns * n_states + 16 * n_outputs * (problem.n_steps + 1) * problem.vehicle.n_axles)


def mean_rate_of(problem: Problem, mean_excitation):
    """The rate of the mean irregularity for contact damping (None without damping)."""
    if not problem.has_contact_damping:
        return None
    rate = getattr(mean_excitation, "rate", None)
    if mean_excitation is not None and rate is None:
        raise ValueError("with contact damping a mean profile needs its rate "
                         "(give mean_profile as a callable)")
    zero = np.zeros((1, problem.vehicle.n_axles))
    return (lambda j: zero) if mean_excitation is None else (lambda j: rate(j)[None, :])


def march_columns(problem: Problem, source: CovarianceColumns, chunks: list[slice],
                  observer: Callable[[slice], Callable], workers: int | None = None,
                  on_done: Callable[[int], object] | None = None, contact_blocks: bool = False) -> list:
    """March each chunk of ``source``'s columns (gravity off) with its own observer.

    ``observer(chunk)`` makes the observer of one chunk; the observers are returned in
    chunk order. Chunks run on ``workers`` threads at once (default: the usable cores),
    each with single-threaded BLAS. ``on_done(k)`` is called with the chunk's number of
    columns when it finishes (e.g. a progress bar's ``update``). ``contact_blocks`` as in
    :func:`vbi.solvers.linear.march`.
    """
    workers = default_workers() if workers is None else workers

    if problem.has_contact_damping and not hasattr(source, "rates"):
        raise ValueError("contact damping needs the rate of the irregularity: use a spectrum with a "
                         "quadrature (every vbi spectrum has one)")

    def run(chunk: slice):
        obs = observer(chunk)
        rate = (lambda j: source.rates(j, chunk)) if problem.has_contact_damping else None
        march(problem, lambda j: source.columns(j, chunk), chunk.stop - chunk.start, obs, gravity=False,
              rate=rate, contact_blocks=contact_blocks)
        if on_done is not None:
            on_done(chunk.stop - chunk.start)
        return obs

    if workers > 1 and len(chunks) > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(run, chunks))
    return [run(c) for c in chunks]


class MeanExcitation:
    """A deterministic mean profile at the contact points, step by step (windowed, m), with
    its rate (m/s) when the problem has contact damping."""

    def __init__(self, problem: Problem, profile):
        self._r = evaluate_profile(problem, profile)  # windowed, (n + 1, na)
        self._rate = evaluate_profile_rate(problem, profile) if problem.has_contact_damping else None

    def __call__(self, j: int) -> np.ndarray:
        return self._r[j]

    def rate(self, j: int) -> np.ndarray:
        return self._rate[j]


def marching_etdm(problem: Problem, irregularity, specs: tuple[OutputSpec, ...], mean_profile=None,
                  factor_rtol: float = 1e-8, chunk_size: int = 1024, workers: int | None = None,
                  start: float | None = None, progress: bool | None = False,
                  compression_rtol: float | None = None) -> Statistics:
    """The marching ETDM engine of :func:`vbi.etdm` (``variant="marching"``).

    The covariance-factor columns of :func:`~vbi.stochastic.covariance.covariance_columns`
    are marched with :func:`march_moments`; ``mean_profile`` (a deterministic E(r)) is run
    through the same solver. ``start`` is the ``time.perf_counter()`` of the call (for
    ``Statistics.elapsed``). ``progress``: a bar over the columns (:func:`march_moments`).
    ``compression_rtol`` compresses the quadrature's columns
    (:mod:`vbi.stochastic.compressed`): every variance is then lowered by at most
    ``info["dropped_covariance"]`` times the squared norm of its row of the explicit map;
    that path also marches with the nonzero contact blocks only (equal to rounding).
    """
    start = time.perf_counter() if start is None else start
    source, factor = covariance_columns(problem, irregularity, factor_rtol, compression_rtol)
    info = {"method": "marching", "n_unknowns": problem.n_steps * problem.vehicle.n_axles} | factor
    mean_excitation = None
    if mean_profile is not None:
        mean_excitation = MeanExcitation(problem, mean_profile)
    mean, std, lag = march_moments(problem, specs, source, mean_excitation, chunk_size, workers, progress,
                                   contact_blocks=compression_rtol is not None)
    return Statistics(problem=problem, t=problem.t, mean=mean, std=std, method="etdm",
                      elapsed=time.perf_counter() - start, info=info, lag_covariance=lag)
