"""Newmark-β and generalised-α for large sparse systems, factorised once.

The same scheme as :class:`vbi.Newmark` (Eqs. 19–36 and Chung & Hulbert's
generalised-α, the coefficients of :class:`vbi.NewmarkCoefficients` and
:func:`vbi.generalized_alpha`), for ``M ÿ + C ẏ + K y = f`` with sparse M, C, K — a
track's finite-element model, thousands of DOFs with a few nonzeros per row — where
:class:`vbi.Newmark`'s dense inverse K̂⁻¹ and dense predictor matrices would cost
O(n²) memory and O(n²) work per step. Here K̂ = K + a0 (1−α_m)/(1−α_f) M + a3 C is
factorised once (sparse LU, SuperLU), and each step is one sparse product and one
triangular solve pair:

    y_j = K̂⁻¹ (S_y y_{j−1} + S_v ẏ_{j−1} + S_a ÿ_{j−1} + s f_{j−1} + f_j),

the S's being the sparse matrices of Eq. 27 in the generalised-α form. Velocities and
accelerations follow from Eqs. 21–22 (:meth:`vbi.Newmark.finish`). The results equal
:class:`vbi.Newmark`'s to round-off (tested).

K̂ is factorised by SuperLU, or — for a symmetric positive definite K̂ whose leading
block is banded and whose trailing block is small and dense, the structure of a track
(numbered along the rail) coupled to a bridge's modes — by :class:`BandedSchur`: a
banded Cholesky factor of the leading block and a dense Cholesky factor of its Schur
complement, so that a solve costs two banded sweeps and a few small dense products.
"""

from __future__ import annotations

import numpy as np

from .._lazy import LazyModule
from .integrators import Newmark, NewmarkCoefficients, check_scheme, generalized_alpha

# SciPy's linear algebra, imported on first use: import vbi stays light
sla = LazyModule("scipy.linalg")
lapack = LazyModule("scipy.linalg.lapack")
sp = LazyModule("scipy.sparse")
spla = LazyModule("scipy.sparse.linalg")

__all__ = ["SparseNewmark", "BandedSchur"]


class BandedSchur:
    """Solver of ``K x = b`` for a symmetric positive definite ``K = [[A, B], [Bᵀ, Q]]``.

    ``A`` (the leading ``n_banded`` DOFs) is banded, ``Q`` small and dense: ``A = R_Aᵀ R_A``
    (banded Cholesky, LAPACK pbtrf), ``W = A⁻¹ B`` and the Schur complement
    ``S = Q − Bᵀ W = R_Sᵀ R_S`` (dense Cholesky) are formed once; then with
    ``x₁ = A⁻¹ b_a`` (one banded sweep pair), ``y = S⁻¹ (b_q − Bᵀ x₁)`` and
    ``x_a = x₁ − W y`` (a dense product, faster than a second banded sweep).

    Parameters
    ----------
    K : (n, n) sparse matrix
    n_banded : int
        Size of the banded leading block (0 < n_banded <= n).
    """

    def __init__(self, K, n_banded: int):
        K = sp.csr_matrix(K)
        n = K.shape[0]
        if not 0 < n_banded <= n:
            raise ValueError(f"n_banded must be in (0, {n}], got {n_banded}")
        self.n, self.n_banded = n, n_banded
        A = K[:n_banded, :n_banded].tocoo()
        upper = A.row <= A.col
        self.bandwidth = int(np.max(A.col[upper] - A.row[upper])) if A.nnz else 0
        ab = np.zeros((self.bandwidth + 1, n_banded))
        ab[self.bandwidth + A.row[upper] - A.col[upper], A.col[upper]] = A.data[upper]
        self._RA = sla.cholesky_banded(ab, lower=False)
        B = K[:n_banded, n_banded:].tocsr()
        # only a few rows of B are nonzero (the DOFs tied to the dense block): keep them dense
        self._rows = np.flatnonzero(np.diff(B.indptr))
        self._Brows = B[self._rows].toarray()
        if n > n_banded:
            self._W = self._solve_banded(B.toarray())
            S = K[n_banded:, n_banded:].toarray() - self._Brows.T @ self._W[self._rows]
            self._RS = sla.cho_factor(S)

    def _solve_banded(self, b):
        x, info = lapack.dpbtrs(self._RA, b, lower=0)
        if info:
            raise ValueError(f"banded Cholesky solve failed (LAPACK pbtrs info = {info})")
        return x

    def solve(self, b: np.ndarray) -> np.ndarray:
        """``K⁻¹ b`` for ``b`` of shape ``(n,)`` or ``(n, k)``."""
        b = np.asarray(b, dtype=float)
        nb = self.n_banded
        if self.n == nb:
            return self._solve_banded(b)
        x1 = self._solve_banded(b[:nb])
        y = sla.cho_solve(self._RS, b[nb:] - self._Brows.T @ x1[self._rows], check_finite=False)
        return np.concatenate([x1 - self._W @ y, y], axis=0)


class SparseNewmark(Newmark):
    """Newmark-β / generalised-α for sparse ``M, C, K`` (see the module notes).

    Parameters
    ----------
    M, C, K : (n, n) sparse matrices (or arrays), kg, N·s/m, N/m
    dt : float
        Time step, s.
    gamma, beta, alpha_m, alpha_f : float
        As for :class:`vbi.Newmark`.
    check_stability : bool
        Refuse parameters outside the unconditionally stable range.
    banded : int, optional
        Factorise K̂ by :class:`BandedSchur` with this many leading banded DOFs (K̂ must
        then be symmetric positive definite); default SuperLU.

    Notes
    -----
    States have shape ``(..., n)`` as for :class:`vbi.Newmark`; a batch is solved as
    one multiple right-hand side. :meth:`solve` applies K̂⁻¹ to any load.
    """

    def __init__(self, M, C, K, dt: float, gamma: float = 0.5, beta: float = 0.25,
                 alpha_m: float = 0.0, alpha_f: float = 0.0, check_stability: bool = True,
                 banded: int | None = None):
        self.coefficients = NewmarkCoefficients(dt, gamma, beta)
        if check_stability:
            check_scheme(gamma, beta, alpha_m, alpha_f)
        self.alpha_m, self.alpha_f = float(alpha_m), float(alpha_f)
        a0, a1, a2, a3, a4, a5 = self.coefficients.a
        self.M, self.C, self.K = (sp.csr_matrix(X, dtype=float) for X in (M, C, K))
        n = self.M.shape[0]
        if any(X.shape != (n, n) for X in (self.M, self.C, self.K)):
            raise ValueError(f"M, C, K must be square and of one size, got {self.M.shape}, "
                             f"{self.C.shape}, {self.K.shape}")
        self.diagonal = False
        rm = (1 - self.alpha_m) / (1 - self.alpha_f)
        sf = self.alpha_f / (1 - self.alpha_f)
        qm = self.alpha_m / (1 - self.alpha_f)
        self.Khat = (self.K + rm * a0 * self.M + a3 * self.C).tocsc()
        self._lu = spla.splu(self.Khat) if banded is None else BandedSchur(self.Khat, banded)
        Sy = rm * a0 * self.M + a3 * self.C - sf * self.K
        Sv = rm * a1 * self.M + (a4 - sf) * self.C
        Sa = (rm * a2 - qm) * self.M + a5 * self.C
        self._S = sp.hstack([Sy, Sv, Sa], format="csr")  # acts on [y; ẏ; ÿ]
        self._f_prev_gain = sf

    @classmethod
    def generalized_alpha(cls, M, C, K, dt: float, rho_inf: float = 1.0,
                          banded: int | None = None) -> SparseNewmark:
        """Generalised-α with spectral radius ``rho_inf`` at infinite frequency."""
        return cls(M, C, K, dt, banded=banded, **generalized_alpha(rho_inf))

    @property
    def Khat_inv(self):
        raise AttributeError("SparseNewmark keeps K̂ factorised, not inverted: use .solve(f)")

    def solve(self, f) -> np.ndarray:
        """``K̂⁻¹ f`` for loads ``f`` of shape ``(..., n)``."""
        f = np.asarray(f, dtype=float)
        if f.ndim == 1:
            return self._lu.solve(f)
        flat = f.reshape(-1, f.shape[-1])
        if isinstance(self._lu, BandedSchur):  # LAPACK works in place on the F-ordered (n, S) view
            return self._lu.solve(flat.T).T.reshape(f.shape)
        return np.ascontiguousarray(self._lu.solve(np.ascontiguousarray(flat.T)).T).reshape(f.shape)

    def predictor_rhs(self, y, v, a, f_prev=None) -> np.ndarray:
        """The right-hand side whose solve is :meth:`predict`: ``S_y y + S_v ẏ + S_a ÿ (+ s f_{j−1})``."""
        y, v, a = (np.asarray(x, dtype=float) for x in (y, v, a))
        if y.ndim == 1:
            rhs = self._S @ np.concatenate([y, v, a])
        else:
            n = y.shape[-1]
            stacked = np.concatenate([x.reshape(-1, n).T for x in (y, v, a)], axis=0)  # (3n, S), C order
            rhs = (self._S @ stacked).T.reshape(y.shape)
        if self._f_prev_gain and f_prev is not None:
            rhs = rhs + self._f_prev_gain * np.asarray(f_prev, dtype=float)
        return rhs

    def predict(self, y, v, a, f_prev=None):
        """Displacement at ``t_j`` for zero load at ``t_j`` (f_prev: the load at t_{j−1})."""
        return self.solve(self.predictor_rhs(y, v, a, f_prev))

    def load_response(self, f):
        """Displacement increment ``K̂⁻¹ f`` due to the load ``f`` at ``t_j``."""
        return self.solve(f)

    def step(self, y, v, a, f, f_prev=None):
        """One step with a single solve: states at t_{j−1}, loads at t_j (and t_{j−1})."""
        y_new = self.solve(self.predictor_rhs(y, v, a, f_prev) + np.asarray(f, dtype=float))
        v_new, a_new = self.finish(y_new, y, v, a)
        return y_new, v_new, a_new

    def initial_acceleration(self, f0, y0, v0) -> np.ndarray:
        """``M⁻¹ (f_0 − C v_0 − K y_0)``: the acceleration of the equation of motion at t_0."""
        r0 = np.asarray(f0, dtype=float) - (self.C @ np.asarray(v0).T).T - (self.K @ np.asarray(y0).T).T
        lu = spla.splu(self.M.tocsc())
        if r0.ndim == 1:
            return lu.solve(r0)
        flat = r0.reshape(-1, r0.shape[-1])
        return lu.solve(np.ascontiguousarray(flat.T)).T.reshape(r0.shape)
