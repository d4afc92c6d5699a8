"""The irregularity at the contact points as ETDM, PEM and the linearised ETDM see it:
its covariance (Eqs. 49–51) and the columns of a factor of it.

``cov(r̃)`` over the N = n·n_axles contact values is ``U Uᵀ`` for a factor U whose columns
are marched as deterministic excitations (marching ETDM, PEM) or solved at once (dense
ETDM). Two factors exist:

* :class:`QuadratureColumns` — the cos/sin columns of a quadrature of the spectrum's band,
  ``R_W(τ) ≈ Σ_k w_k cos(Ω_k τ)``, for spectra with a ``quadrature`` (every vbi spectrum);
* :class:`FactorColumns` — a stored factor, e.g. the rank-revealing pivoted Cholesky
  factor of the N × N covariance (:func:`irregularity_covariance_factor`).

:func:`covariance_columns` is the one place that chooses between them.
"""

from __future__ import annotations

import numpy as np

from .._lazy import LazyModule
from .._memo import ArrayMemo
from ..solvers.problem import Problem
from .compressed import CompressedColumns

lapack = LazyModule("scipy.linalg.lapack")  # imported on first use: import vbi stays light

__all__ = ["CovarianceColumns", "FactorColumns", "QuadratureColumns", "covariance_columns",
           "irregularity_covariance_factor", "path_length"]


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
        # one vehicle: one window for every axle (a scalar per step); traffic: one per axle
        self._window = problem.irregularity_window if len(problem.traffic) == 1 else problem.axle_window
        if problem.has_contact_damping:  # the wheels also need the rate of the irregularity
            self._xdot, self._axle_window = problem.axle_velocities, problem.axle_window
            self._window_rate = problem.axle_window_rate
        self._nodes = np.repeat(np.asarray(nodes, dtype=float), 2)
        amp = np.sqrt(np.asarray(weights, dtype=float))
        self._amp = np.repeat(amp, 2)
        self._phase = np.tile([0.0, -np.pi / 2], len(amp))  # cos, then cos(· − π/2) = sin
        self.n_columns = self._nodes.size

    def columns(self, j, chunk):
        arg = np.multiply.outer(self._nodes[chunk], self._x[j]) + self._phase[chunk, None]
        if self._window.ndim == 1:
            return (self._window[j] * self._amp[chunk])[:, None] * np.cos(arg)
        return self._amp[chunk][:, None] * np.cos(arg) * self._window[j][None, :]

    def rates(self, j, chunk):
        """Time derivatives of :meth:`columns` at step j (m/s): ``w ẋ_a ∂/∂x + (dw/dt)``."""
        arg = np.multiply.outer(self._nodes[chunk], self._x[j]) + self._phase[chunk, None]
        amp = self._amp[chunk][:, None]
        slope = -amp * self._nodes[chunk][:, None] * np.sin(arg) * self._xdot[j][None, :]
        return slope * self._axle_window[j][None, :] + amp * np.cos(arg) * self._window_rate[j][None, :]


def path_length(problem: Problem) -> float:
    """Largest separation between two contact points over the run, m (the lags R_W needs)."""
    x = problem.axle_positions
    return float(x.max() - x.min())


def irregularity_covariance_factor(problem: Problem, irregularity,
                                   rtol: float = 1e-12) -> np.ndarray:
    """U (N × q) with ``cov(r̃_{1−n}) ≈ U Uᵀ`` (Eqs. 49–51), by pivoted Cholesky.

    Without the taper, cov(r) is block Toeplitz: the (a, b) block at steps (j, p) is
    ``R_W(v (t_j − t_p) − d_a + d_b)``, so R_W is evaluated on 2n − 1 lags per axle pair
    only. Pivots below ``rtol · R(0)`` are dropped. The taper window scales row (j, a)
    of the factor by ``w(v t_j)``.
    """
    n = problem.n_steps
    tol = rtol * float(irregularity.variance)
    if problem.uniform_motion:
        h = problem.speed * problem.dt
        d = problem.vehicle.axle_offsets
        lags = np.arange(-(n - 1), n)
        tau = h * lags[:, None, None] - d[None, :, None] + d[None, None, :]  # (2n−1, a, b)
        # the factor is a pure function of these 2n − 1 lags of R_W: kept for equal inputs
        U = _block_toeplitz_factor(irregularity.correlation(tau), tol)
    else:  # several vehicles or a changing speed: R_W at every pair of contact positions
        x = problem.axle_positions[1:].reshape(-1)  # (j, a) order
        U = _pivoted_cholesky(irregularity.correlation(x[:, None] - x[None, :]), tol)
    if problem.taper > 0:
        return U * problem.axle_window[1:].reshape(-1)[:, None]
    return U.copy()  # the kept factor is shared (read-only): the caller gets its own


def _pivoted_cholesky(C: np.ndarray, tol: float) -> np.ndarray:
    """U (N × rank) with ``C ≈ U Uᵀ``, pivots below ``tol`` dropped (LAPACK dpstrf; C is
    overwritten)."""
    N = C.shape[0]
    c, piv, rank, info = lapack.dpstrf(C, lower=1, tol=tol, overwrite_a=1)
    if info < 0:  # pragma: no cover
        raise RuntimeError(f"dpstrf failed (info={info})")
    # dpstrf: Pᵀ C P = L Lᵀ with L = tril(c)[:, :rank], P the permutation piv (1-based)
    U = np.empty((N, rank))
    U[piv - 1] = np.tril(c[:, :rank])
    return U


def _toeplitz_factor(R: np.ndarray, tol: float) -> np.ndarray:
    """The pivoted Cholesky factor of the block-Toeplitz cov(r) whose (a, b) block at steps
    (j, p) is ``R[j − p + n − 1, a, b]`` (R: (2n − 1, na, na))."""
    n, na = (R.shape[0] + 1) // 2, R.shape[1]
    j = np.arange(n)
    lag = (j[:, None] - j[None, :] + n - 1)[:, None, :, None]
    C = R[lag, np.arange(na)[None, :, None, None], np.arange(na)[None, None, None, :]]
    return _pivoted_cholesky(C.reshape(n * na, n * na), tol)  # (j, a, p, b) order: no transposed copy


#: the factors of the last few block-Toeplitz covariances, keyed on (R_W at the lags, tol):
#: problems that share the spectrum, speed, Δt, steps and axle offsets (a study over the
#: vehicle's or the bridge's parameters, or the same analysis run again) share the factor;
#: at most 256 MiB of factors are kept (the paper example's is 5 MiB)
_block_toeplitz_factor = ArrayMemo(_toeplitz_factor, maxsize=4, max_bytes=256 * 2**20)


def covariance_columns(problem: Problem, irregularity, factor_rtol: float,
                       compression_rtol: float | None = None) -> tuple[CovarianceColumns, dict]:
    """The covariance-factor columns of the irregularity for ``problem``, and what they are.

    Parameters
    ----------
    problem : Problem
    irregularity : spectrum
    factor_rtol : float
        The quadrature reproduces ``R_W(τ)`` to ``factor_rtol · variance`` over the path.
    compression_rtol : float, optional
        Compress the quadrature's columns group by group, keeping the directions above
        ``compression_rtol`` times each group's largest eigenvalue over the contact samples
        (:class:`~vbi.stochastic.compressed.CompressedColumns`); None: no compression.

    Returns
    -------
    source : CovarianceColumns
        :class:`QuadratureColumns` when the spectrum has a ``quadrature``, else the pivoted
        Cholesky :class:`FactorColumns`; no columns for moving loads (the irregularity has
        no effect on constant axle loads).
    info : dict
        ``factor`` ("quadrature", "cholesky" or "none (moving loads)"),
        ``covariance_error`` (quadrature) and ``factor_columns``; compressed, also
        ``quadrature_columns``, ``compression_rtol`` and ``dropped_covariance`` (bound on
        the spectral norm of the dropped covariance over the contact samples, m²) and
        ``dropped_covariance_rtol`` (the same relative to the largest group eigenvalue).
    """
    if problem.moving_loads:
        source = FactorColumns(problem, np.zeros((problem.n_steps * problem.vehicle.n_axles, 0)))
        info = {"factor": "none (moving loads)"}
    elif hasattr(irregularity, "quadrature"):
        nodes, weights, error = irregularity.quadrature(path_length(problem), rtol=factor_rtol)
        info = {"factor": "quadrature", "covariance_error": float(error)}
        if compression_rtol is None:
            source = QuadratureColumns(problem, nodes, weights)
        elif not problem.uniform_motion or problem.has_contact_damping:
            raise ValueError("compression_rtol compresses the columns of one vehicle at constant speed "
                             "without tyre damping; this problem has traffic, an acceleration or "
                             "contact_damping: leave compression_rtol=None")
        else:
            source = CompressedColumns(problem, nodes, weights, compression_rtol)
            info |= {"factor": "compressed quadrature", "quadrature_columns": 2 * nodes.size,
                     "compression_rtol": float(compression_rtol),
                     "dropped_covariance": source.dropped_norm,
                     "dropped_covariance_rtol": source.dropped_norm / max(source.largest_eigenvalue, 1e-300)}
    else:  # a spectrum without a quadrature: pivoted Cholesky of the N × N covariance
        if compression_rtol is not None:
            raise ValueError(f"compression_rtol compresses a spectrum's quadrature, and "
                             f"{type(irregularity).__name__} has none (its factor is a pivoted "
                             f"Cholesky factor); leave compression_rtol=None")
        source = FactorColumns(problem, irregularity_covariance_factor(problem, irregularity))
        info = {"factor": "cholesky"}
    info["factor_columns"] = source.n_columns
    return source, info
