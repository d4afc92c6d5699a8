"""Time integration: Newmark-β in the form of the paper's Eqs. 19–36, and generalised-α.

The integrator advances ``M ÿ + C ẏ + K y = f`` with the average-acceleration rule
(γ = 1/2, β = 1/4 by default, unconditionally stable, no numerical damping):

* Eq. 23 gives the coefficients a0 … a5 (:class:`NewmarkCoefficients`);
* Eqs. 25–27 give the displacement from the effective stiffness ``K̂ = K + a0 M + a3 C``
  and the effective load ``f̂_j = f_j + M(a0 y + a1 ẏ + a2 ÿ) + C(a3 y + a4 ẏ + a5 ÿ)``;
* Eqs. 21–22 update acceleration and velocity.

Generalised-α (Chung & Hulbert 1993) keeps the Newmark updates (Eqs. 21–22) but
enforces equilibrium at an intermediate instant,

.. math::

    (1-α_m) M ÿ_{j} + α_m M ÿ_{j-1} + (1-α_f)(C ẏ_j + K y_j) + α_f (C ẏ_{j-1} + K y_{j-1})
        = (1-α_f) f_j + α_f f_{j-1},

with, for a spectral radius ρ∞ ∈ [0, 1] at ωΔt → ∞ (:func:`generalized_alpha`),
``α_m = (2ρ∞ − 1)/(ρ∞ + 1)``, ``α_f = ρ∞/(ρ∞ + 1)``, ``γ = 1/2 − α_m + α_f``,
``β = (1 − α_m + α_f)²/4``. It is second order, unconditionally stable and damps the
unresolved high frequencies (ρ∞ < 1) while leaving the resolved ones nearly untouched.
ρ∞ = 1 is the trapezoidal rule: vbi then uses α_m = α_f = 0, γ = 1/2, β = 1/4 — the
paper's average-acceleration Newmark exactly (the two forms have the same solution when
the initial acceleration satisfies the equation of motion, as with vbi's zero start).
A load at ``t_{j−1}`` enters step j through α_f: :meth:`Newmark.predict` takes it.

:class:`Newmark` works on dense matrices or, for a modal (diagonal) system, on 1-D
arrays of modal mass, damping and stiffness, and on any batch of samples: states have
shape ``(..., n)``. :func:`recursion_matrices` returns the state-space form of Eq. 34,
``V_j = T V_{j−1} + Q1 f_{j−1} + Q2 f_j`` with ``V = [y; ẏ]``, used for impulse
responses in the explicit time-domain method; :func:`amplification_matrices` the same
for any of these schemes with ``X = [y; ẏ; ÿ]``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._lazy import LazyModule
from .._validation import positive

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = ["NewmarkCoefficients", "Newmark", "generalized_alpha", "check_scheme",
           "recursion_matrices", "amplification_matrices"]


def check_scheme(gamma: float, beta: float, alpha_m: float = 0.0, alpha_f: float = 0.0) -> None:
    """ValueError unless (γ, β, α_m, α_f) is unconditionally stable for linear systems.

    Newmark (α_m = α_f = 0): γ ≥ 1/2 and β ≥ γ/2. Generalised-α: α_m ≤ α_f ≤ 1/2 and
    β ≥ 1/4 + (α_f − α_m)/2, γ ≥ 1/2 (Chung & Hulbert 1993, Eq. 25).
    """
    for name, value in (("gamma", gamma), ("beta", beta), ("alpha_m", alpha_m), ("alpha_f", alpha_f)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.floating)) \
                or not math.isfinite(value):
            raise ValueError(f"{name} must be a finite number, got {value!r}")
    tol = 1e-12
    if not alpha_m <= alpha_f + tol or not alpha_f <= 0.5 + tol:
        raise ValueError(f"alpha_m <= alpha_f <= 1/2 is needed for unconditional stability, got "
                         f"alpha_m = {alpha_m!r}, alpha_f = {alpha_f!r}")
    if gamma < 0.5 - tol:
        raise ValueError(f"Newmark gamma must be >= 1/2 (unconditional stability), got {gamma!r}")
    beta_min = max(gamma / 2, 0.25 + (alpha_f - alpha_m) / 2) if (alpha_m or alpha_f) else gamma / 2
    if beta < beta_min - tol:
        raise ValueError(f"Newmark beta must be >= {beta_min:g} for gamma = {gamma:g} "
                         f"(unconditional stability), got {beta!r}")


def generalized_alpha(rho_inf: float) -> dict[str, float]:
    """Chung–Hulbert parameters for spectral radius ``rho_inf`` at ωΔt → ∞.

    Parameters
    ----------
    rho_inf : float
        Spectral radius at infinite frequency, in [0, 1]; 1 gives the paper's
        average-acceleration Newmark (α_m = α_f = 0, γ = 1/2, β = 1/4), see the module notes.

    Returns
    -------
    dict of str to float
        ``gamma``, ``beta``, ``alpha_m``, ``alpha_f``: α_m = (2ρ∞ − 1)/(ρ∞ + 1),
        α_f = ρ∞/(ρ∞ + 1), γ = 1/2 − α_m + α_f, β = (1 − α_m + α_f)²/4.

    Raises
    ------
    ValueError
        If ``rho_inf`` is not a number in [0, 1].

    Examples
    --------
    >>> vbi.generalized_alpha(1.0)
    {'gamma': 0.5, 'beta': 0.25, 'alpha_m': 0.0, 'alpha_f': 0.0}
    >>> round(vbi.generalized_alpha(0.8)["alpha_f"], 6)
    0.444444
    """
    if isinstance(rho_inf, bool) or not isinstance(rho_inf, (int, float, np.floating)) \
            or not 0.0 <= rho_inf <= 1.0:
        raise ValueError(f"rho_inf must be a number in [0, 1] (spectral radius at infinite "
                         f"frequency; 1: average-acceleration Newmark), got {rho_inf!r}")
    if rho_inf == 1.0:
        return dict(gamma=0.5, beta=0.25, alpha_m=0.0, alpha_f=0.0)
    am = (2 * rho_inf - 1) / (rho_inf + 1)
    af = rho_inf / (rho_inf + 1)
    return dict(gamma=0.5 - am + af, beta=(1 - am + af) ** 2 / 4, alpha_m=am, alpha_f=af)


@dataclass(frozen=True)
class NewmarkCoefficients:
    """The constants a0 … a5 of Eq. 23.

    Parameters
    ----------
    dt : float
        Time step, s (> 0).
    gamma, beta : float
        Newmark parameters (Eqs. 19–20), > 0; default average acceleration.

    Raises
    ------
    ValueError
        If ``dt``, ``gamma`` or ``beta`` is not > 0.
    """

    dt: float
    gamma: float = 0.5
    beta: float = 0.25

    def __post_init__(self):
        positive("dt", self.dt, "s")
        if not (0 < self.beta and 0 < self.gamma):
            raise ValueError(f"Newmark gamma and beta must be > 0, got {self.gamma}, {self.beta}")

    @property
    def a(self) -> tuple[float, float, float, float, float, float]:
        """(a0, …, a5) of Eq. 23.

        1/(βΔt²), 1/(βΔt), 1/(2β) − 1, γ/(βΔt), γ/β − 1 and Δt/2 (γ/β − 2).
        """
        g, b, dt = self.gamma, self.beta, self.dt
        return (1 / (b * dt**2), 1 / (b * dt), 1 / (2 * b) - 1,
                g / (b * dt), g / b - 1, dt / 2 * (g / b - 2))


class Newmark:
    """Newmark-β (optionally generalised-α) integrator for a linear, constant system.

    Parameters
    ----------
    M, C, K : (n, n) arrays, or (n,) arrays for a diagonal (modal) system
        Mass, damping and stiffness, SI (kg, N·s/m, N/m or their modal counterparts).
    dt : float
        Time step, s.
    gamma, beta : float
        Newmark parameters (Eqs. 19–20).
    alpha_m, alpha_f : float
        Generalised-α weights (0, 0: plain Newmark); see :func:`generalized_alpha`.
    check_stability : bool
        Refuse parameters outside the unconditionally stable range (:func:`check_scheme`).

    Notes
    -----
    State arrays have shape ``(..., n)``; the leading axes are samples. The step from
    ``t_{j-1}`` to ``t_j`` is split into :meth:`predict` (the response with ``f_j = 0``,
    including the previous load's share ``α_f f_{j−1}``) and the load term ``K̂⁻¹ f_j`` so
    that coupled solvers can enforce compatibility at ``t_j`` before finishing the step
    with :meth:`finish`. With α's, ``K̂ = K + a0 (1−α_m)/(1−α_f) M + a3 C``.
    """

    def __init__(self, M, C, K, dt: float, gamma: float = 0.5, beta: float = 0.25,
                 alpha_m: float = 0.0, alpha_f: float = 0.0, check_stability: bool = True):
        self.coefficients = NewmarkCoefficients(dt, gamma, beta)
        if check_stability:
            check_scheme(gamma, beta, alpha_m, alpha_f)
        self.alpha_m, self.alpha_f = float(alpha_m), float(alpha_f)
        a0, a1, a2, a3, a4, a5 = self.coefficients.a
        self.M, self.C, self.K = (np.asarray(X, dtype=float) for X in (M, C, K))
        self.diagonal = self.M.ndim == 1
        rm = (1 - self.alpha_m) / (1 - self.alpha_f)  # 1 for Newmark
        sf = self.alpha_f / (1 - self.alpha_f)  # 0 for Newmark
        qm = self.alpha_m / (1 - self.alpha_f)  # 0 for Newmark
        Khat = self.K + rm * a0 * self.M + a3 * self.C  # Eq. 26 (generalised-α form)
        # predictor: K̂⁻¹[M(a0 y + a1 ẏ + a2 ÿ) + C(a3 y + a4 ẏ + a5 ÿ)] (Eq. 27), plus the
        # generalised-α terms, which vanish for α_m = α_f = 0
        Sy = rm * a0 * self.M + a3 * self.C - sf * self.K
        Sv = rm * a1 * self.M + (a4 - sf) * self.C
        Sa = (rm * a2 - qm) * self.M + a5 * self.C
        self._f_prev_gain = sf
        if self.diagonal:
            self.Khat_inv = 1.0 / Khat
            self._Py, self._Pv, self._Pa = (S * self.Khat_inv for S in (Sy, Sv, Sa))
        else:
            self.Khat_inv = sla.inv(Khat)
            # stored transposed, to act on row-vector batches: y_pred = y @ Py + …
            self._Py, self._Pv, self._Pa = ((self.Khat_inv @ S).T.copy() for S in (Sy, Sv, Sa))
            # a train's matrices are block diagonal (one block per car): predict block by block
            self._block = _block_size(self.M, self.C, self.K)
            if self._block:
                nb, b = self.M.shape[0] // self._block, self._block
                idx = np.arange(nb)
                self._Pblocks = tuple(P.reshape(nb, b, nb, b)[idx, :, idx, :]
                                      for P in (self._Py, self._Pv, self._Pa))

    @classmethod
    def generalized_alpha(cls, M, C, K, dt: float, rho_inf: float = 1.0) -> Newmark:
        """Generalised-α with spectral radius ``rho_inf`` at infinite frequency.

        Parameters
        ----------
        M, C, K : (n, n) arrays, or (n,) arrays for a diagonal (modal) system
            Mass, damping and stiffness, SI.
        dt : float
            Time step, s.
        rho_inf : float
            Spectral radius at infinite frequency, in [0, 1] (:func:`generalized_alpha`).

        Returns
        -------
        Newmark
        """
        return cls(M, C, K, dt, **generalized_alpha(rho_inf))

    @property
    def dt(self) -> float:
        """Time step, s."""
        return self.coefficients.dt

    @property
    def predictor_gains(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
        """``(P_y, P_v, P_a, s)`` of :meth:`predict`: ``y_pred = P_y y + P_v ẏ + P_a ÿ +
        s K̂⁻¹ f_{j−1}`` (diagonal systems: elementwise; dense: stored transposed, for
        row-vector batches ``y @ P_y``)."""
        return self._Py, self._Pv, self._Pa, self._f_prev_gain

    def predict(self, y, v, a, f_prev=None):
        """Displacement at ``t_j`` for zero load at ``t_j`` (Eqs. 25, 27 with f_j = 0).

        Parameters
        ----------
        y, v, a : (..., n) ndarray
            Displacement, velocity and acceleration at ``t_{j−1}`` (SI); leading axes are
            samples.
        f_prev : (..., n) ndarray, optional
            The load at ``t_{j−1}``, N; it matters only for α_f ≠ 0.

        Returns
        -------
        (..., n) ndarray
            The displacement at ``t_j`` without the load at ``t_j``.
        """
        if self.diagonal:
            out = self._Py * y + self._Pv * v + self._Pa * a
        elif self._block:
            b = self._block
            shape = y.shape
            nb = shape[-1] // b
            acc = None
            for x, P in zip((y, v, a), self._Pblocks):  # (nb, S, b) @ (nb, b, b) per car
                term = np.matmul(x.reshape(-1, nb, b).transpose(1, 0, 2), P)
                acc = term if acc is None else acc.__iadd__(term)
            out = acc.transpose(1, 0, 2).reshape(shape)
        else:
            out = y @ self._Py + v @ self._Pv + a @ self._Pa
        if self._f_prev_gain and f_prev is not None:
            out = out + self._f_prev_gain * self.load_response(f_prev)
        return out

    def load_response(self, f):
        """Displacement increment ``K̂⁻¹ f`` due to the load ``f`` at ``t_j``.

        Parameters
        ----------
        f : (..., n) ndarray
            Load at ``t_j``, N.

        Returns
        -------
        (..., n) ndarray
            Displacement increment, m.
        """
        if self.diagonal:
            return self.Khat_inv * f
        return f @ self.Khat_inv.T

    def finish(self, y_new, y, v, a):
        """Velocity and acceleration at ``t_j`` from Eqs. 22 and 21.

        Parameters
        ----------
        y_new : (..., n) ndarray
            Displacement at ``t_j``.
        y, v, a : (..., n) ndarray
            Displacement, velocity and acceleration at ``t_{j−1}``.

        Returns
        -------
        v_new, a_new : (..., n) ndarray
            Velocity and acceleration at ``t_j``.
        """
        a0, a1, a2, a3, a4, a5 = self.coefficients.a
        dy = y_new - y
        v_new = a3 * dy
        v_new -= a4 * v
        if a5:  # zero for average acceleration (γ = 2β)
            v_new -= a5 * a
        a_new = a0 * dy
        a_new -= a1 * v
        a_new -= a2 * a
        return v_new, a_new

    def step(self, y, v, a, f, f_prev=None):
        """One step: states at ``t_{j-1}``, load at ``t_j`` (and at ``t_{j−1}``) → states at ``t_j``.

        Parameters
        ----------
        y, v, a : (..., n) ndarray
            Displacement, velocity and acceleration at ``t_{j−1}``.
        f : (..., n) ndarray
            Load at ``t_j``, N.
        f_prev : (..., n) ndarray, optional
            Load at ``t_{j−1}`` (needed for α_f ≠ 0).

        Returns
        -------
        y_new, v_new, a_new : (..., n) ndarray
            The states at ``t_j``.
        """
        y_new = self.predict(y, v, a, f_prev) + self.load_response(f)
        v_new, a_new = self.finish(y_new, y, v, a)
        return y_new, v_new, a_new

    def run(self, f, y0=None, v0=None, a0=None):
        """Integrate a whole load history.

        Parameters
        ----------
        f : (..., n_steps + 1, n) array
            Load at ``t_0 … t_n``; ``f[..., 0, :]`` enters through ``a0`` (and, for
            α_f ≠ 0, the first step).
        y0, v0 : (..., n) arrays, optional
            Initial displacement and velocity (default zero).
        a0 : (..., n) array, optional
            Initial acceleration; default from the equation of motion at ``t_0``.

        Returns
        -------
        y, v, a : (..., n_steps + 1, n) arrays
        """
        f = np.asarray(f, dtype=float)
        shape = f.shape
        y = np.zeros(shape[:-2] + shape[-1:]) if y0 is None else np.array(y0, dtype=float)
        v = np.zeros_like(y) if v0 is None else np.array(v0, dtype=float)
        a = self.initial_acceleration(f[..., 0, :], y, v) if a0 is None else np.array(a0, dtype=float)
        Y, V, A = (np.empty(shape) for _ in range(3))
        Y[..., 0, :], V[..., 0, :], A[..., 0, :] = y, v, a
        for j in range(1, shape[-2]):
            y, v, a = self.step(y, v, a, f[..., j, :], f[..., j - 1, :])
            Y[..., j, :], V[..., j, :], A[..., j, :] = y, v, a
        return Y, V, A

    def initial_acceleration(self, f0, y0, v0) -> np.ndarray:
        """``M⁻¹ (f_0 − C v_0 − K y_0)``: the acceleration of the equation of motion at t_0.

        Parameters
        ----------
        f0, y0, v0 : (..., n) array_like
            Load (N), displacement (m) and velocity (m/s) at t_0.

        Returns
        -------
        (..., n) ndarray
            m/s².
        """
        r0 = np.asarray(f0, dtype=float) - self._apply(self.C, v0) - self._apply(self.K, y0)
        return r0 / self.M if self.diagonal else np.linalg.solve(self.M, r0[..., None])[..., 0]

    def _apply(self, X, y):
        return X * y if self.diagonal else y @ X.T


def recursion_matrices(M, C, K, dt: float, gamma: float = 0.5, beta: float = 0.25):
    """State-space form of Newmark-β, Eqs. 30–36.

    The acceleration is eliminated with the equation of motion (Eq. 29), so this equals
    :class:`Newmark` when the initial acceleration satisfies the equation of motion.

    Parameters
    ----------
    M, C, K : (n, n) array_like
        Mass, damping and stiffness, SI.
    dt : float
        Time step, s.
    gamma, beta : float
        Newmark parameters (Eqs. 19–20).

    Returns
    -------
    T : (2n, 2n) ndarray
    Q1, Q2 : (2n, n) ndarray
        For the state ``V = [y; ẏ]`` and loads f, ``V_j = T V_{j−1} + Q1 f_{j−1} + Q2 f_j``
        (Eq. 34 with L_v = I; multiply Q1, Q2 by L_v on the right for contact forces).

    Raises
    ------
    ValueError
        If ``dt``, ``gamma`` or ``beta`` is not > 0.
    """
    a0, a1, a2, a3, a4, a5 = NewmarkCoefficients(dt, gamma, beta).a
    M, C, K = (np.asarray(X, dtype=float) for X in (M, C, K))
    n = M.shape[0]
    I = np.eye(n)
    Minv = np.linalg.inv(M)
    Kinv = np.linalg.inv(K + a0 * M + a3 * C)  # K̂⁻¹, Eq. 26
    S1, S2, S3 = a0 * M + a3 * C, a1 * M + a4 * C, a2 * M + a5 * C  # Eq. 31
    H11 = Kinv @ (S1 - S3 @ Minv @ K)
    H12 = Kinv @ (S2 - S3 @ Minv @ C)
    R1, R2 = Kinv @ S3 @ Minv, Kinv
    H21 = a3 * (H11 - I) + a5 * Minv @ K  # Eq. 33
    H22 = a3 * H12 - a4 * I + a5 * Minv @ C
    R3, R4 = a3 * R1 - a5 * Minv, a3 * R2
    T = np.block([[H11, H12], [H21, H22]])  # Eq. 36
    Q1 = np.vstack([R1, R3])
    Q2 = np.vstack([R2, R4])
    return T, Q1, Q2


def _block_size(*matrices) -> int:
    """Size b of equal diagonal blocks that hold every nonzero of ``matrices`` (0: none)."""
    n = matrices[0].shape[0]
    nonzero = np.zeros((n, n), dtype=bool)
    for X in matrices:
        nonzero |= X != 0
    for b in range(1, n // 2 + 1):
        if n % b:
            continue
        blocks = np.kron(np.eye(n // b, dtype=bool), np.ones((b, b), dtype=bool))
        if not np.any(nonzero & ~blocks):
            return b
    return 0


def amplification_matrices(integrator: Newmark):
    """One step of ``integrator`` as ``X_j = T X_{j−1} + Q1 f_{j−1} + Q2 f_j``, X = [y; ẏ; ÿ].

    Holds for Newmark and generalised-α alike (3n × 3n and 3n × n, dense). The
    eigenvalues of T are the scheme's amplification factors: for an undamped
    oscillator their largest modulus is the spectral radius, → ρ∞ as ωΔt → ∞. The
    discrete transfer function of the scheme is ``(zI − T)⁻¹ (Q1 + z Q2)``.

    Parameters
    ----------
    integrator : Newmark
        The scheme and the system it integrates.

    Returns
    -------
    T : (3n, 3n) ndarray
    Q1, Q2 : (3n, n) ndarray
        ``X_j = T X_{j−1} + Q1 f_{j−1} + Q2 f_j`` for ``X = [y; ẏ; ÿ]``.
    """

    a0, a1, a2, a3, a4, a5 = integrator.coefficients.a
    it = integrator
    n = it.M.shape[0]
    if it.diagonal:
        Py, Pv, Pa, Kinv = (np.diag(X) for X in (it._Py, it._Pv, it._Pa, it.Khat_inv))
    else:  # stored transposed for row-vector batches
        Py, Pv, Pa, Kinv = it._Py.T, it._Pv.T, it._Pa.T, it.Khat_inv
    I = np.eye(n)
    Y = np.hstack([Py, Pv, Pa])  # y_j = Y X_{j−1} + s K̂⁻¹ f_{j−1} + K̂⁻¹ f_j
    base = np.hstack([I, np.zeros((n, 2 * n))])
    Vsel = np.hstack([np.zeros((n, n)), I, np.zeros((n, n))])
    Asel = np.hstack([np.zeros((n, 2 * n)), I])
    T = np.vstack([Y, a3 * (Y - base) - a4 * Vsel - a5 * Asel, a0 * (Y - base) - a1 * Vsel - a2 * Asel])
    F1 = it._f_prev_gain * Kinv
    Q1 = np.vstack([F1, a3 * F1, a0 * F1])
    Q2 = np.vstack([Kinv, a3 * Kinv, a0 * Kinv])
    return T, Q1, Q2
