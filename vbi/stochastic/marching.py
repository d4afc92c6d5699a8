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

from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from .._cores import usable_cores
from ..solvers.coupled import OutputTaps, march
from ..solvers.outputs import OutputSpec
from ..solvers.problem import Problem

__all__ = ["CovarianceColumns", "QuadratureColumns", "FactorColumns", "march_moments", "march_columns"]


class CovarianceColumns:
    """Columns of a covariance factor of the (windowed) irregularity at the contact points.

    ``columns(j, chunk)`` gives the rows of step j (t_j, j = 1 … n) of the columns in
    ``chunk`` (a slice), shape ``(len(chunk), n_axles)``, m.
    """

    n_columns: int

    def columns(self, j: int, chunk: slice) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError


class FactorColumns(CovarianceColumns):
    """Columns of a stored factor U (N × q), rows ordered (j, axle) for j = 1 … n."""

    def __init__(self, problem: Problem, U: np.ndarray):
        n, na = problem.n_steps, problem.vehicle.n_axles
        if U.ndim != 2 or U.shape[0] != n * na:
            raise ValueError(f"U must have shape ({n * na}, q), got {U.shape}")
        self._U = U.reshape(n, na, U.shape[1])
        self.n_columns = U.shape[1]

    def columns(self, j, chunk):
        return self._U[j - 1, :, chunk].T


class QuadratureColumns(CovarianceColumns):
    """Cos/sin columns of a quadrature of the band: ``R_W(τ) ≈ Σ_k w_k cos(Ω_k τ)``.

    Column 2k is ``w(v t_j) √w_k cos(Ω_k x_a(t_j))``, column 2k + 1 the same with sin.
    """

    def __init__(self, problem: Problem, nodes: np.ndarray, weights: np.ndarray):
        self._x = problem.axle_positions  # (n + 1, na)
        self._window = problem.irregularity_window
        self._nodes = np.repeat(np.asarray(nodes, dtype=float), 2)
        amp = np.sqrt(np.asarray(weights, dtype=float))
        self._amp = np.repeat(amp, 2)
        self._phase = np.tile([0.0, -np.pi / 2], len(amp))  # cos, then cos(· − π/2) = sin
        self.n_columns = self._nodes.size

    def columns(self, j, chunk):
        arg = np.multiply.outer(self._nodes[chunk], self._x[j]) + self._phase[chunk, None]
        return (self._window[j] * self._amp[chunk])[:, None] * np.cos(arg)


def default_workers() -> int:
    """Threads that march column chunks at once: the cores this process may use."""
    return usable_cores()


def history_arrays(taps: OutputTaps, problem: Problem, extra: tuple = ()) -> dict[str, np.ndarray]:
    """Zeroed histories of every output: ``(n + 1, *extra)``, ``(n + 1, n_axles, *extra)`` for
    contact forces and wheel unloading."""
    n1, na = problem.n_steps + 1, problem.vehicle.n_axles
    return {s.name: np.zeros((n1, na, *extra) if s.kind in ("contact", "unloading") else (n1, *extra))
            for s in taps.specs}


class _SumOfSquares:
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


class _First:
    """Keeps the first (only) batch entry of every output: the mean run."""

    def __init__(self, taps: OutputTaps, problem: Problem):
        self.taps = taps
        self.value = history_arrays(taps, problem)

    def __call__(self, j, veh, bri, F):
        for name, value in self.taps(veh, bri, F).items():
            self.value[name][j] = value[0]


def march_moments(problem: Problem, specs: tuple[OutputSpec, ...], source: CovarianceColumns,
                  mean_excitation: Callable[[int], np.ndarray] | None = None,
                  chunk_size: int = 1024, workers: int | None = None):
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

    Returns
    -------
    mean, std, lag : dict name → (n + 1,) or (n + 1, n_axles) arrays
        ``lag[j] = cov(y(t_{j−1}), y(t_j))`` (0 at j = 0).
    """
    taps = OutputTaps(problem, specs)
    na = problem.vehicle.n_axles
    mean_run = _First(taps, problem)
    if mean_excitation is None:
        zero = np.zeros((1, na))
        march(problem, lambda j: zero, 1, mean_run, gravity=True)
    else:
        march(problem, lambda j: mean_excitation(j)[None, :], 1, mean_run, gravity=True)

    chunks = [slice(start, min(start + chunk_size, source.n_columns))
              for start in range(0, source.n_columns, chunk_size)]
    parts = march_columns(problem, source, chunks, lambda chunk: _SumOfSquares(taps, problem), workers)
    sums = _SumOfSquares(taps, problem)
    total, lag = sums.total, sums.lag
    for part in parts:  # in chunk order: the same sums for any number of workers
        for name in total:
            total[name] += part.total[name]
            lag[name] += part.lag[name]
    std = {name: np.sqrt(value) for name, value in total.items()}
    return mean_run.value, std, lag


def march_columns(problem: Problem, source: CovarianceColumns, chunks: list[slice],
                  observer: Callable[[slice], Callable], workers: int | None = None) -> list:
    """March each chunk of ``source``'s columns (gravity off) with its own observer.

    ``observer(chunk)`` makes the observer of one chunk; the observers are returned in
    chunk order. Chunks run on ``workers`` threads at once (default: the usable cores),
    each with single-threaded BLAS.
    """
    workers = default_workers() if workers is None else workers

    def run(chunk: slice):
        obs = observer(chunk)
        march(problem, lambda j: source.columns(j, chunk), chunk.stop - chunk.start, obs, gravity=False)
        return obs

    if workers > 1 and len(chunks) > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            return list(pool.map(run, chunks))
    return [run(c) for c in chunks]
