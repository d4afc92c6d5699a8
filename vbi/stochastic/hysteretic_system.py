"""Linear systems with Bouc–Wen elements under white noise: equivalent linearisation and MCS.

A :class:`HystereticSystem` is a linear time-invariant state-space system with E Bouc–Wen
elements whose hysteretic displacements z_e are extra first-order states:

    ẋ = A·x + H·z + B·w(t),      Δ̇_e = D_e·x,      ż_e = (BW2) of element e,      (HS1)

x (N,) the linear states, z (E,), w (n_w,) white noise with E[w(t)·w(t')ᵀ] = Q·δ(t − t')
(Q the *intensity*; a scalar process of two-sided PSD S0 has Q = 2π·S0). A coloured or
modulated excitation is a shaping filter appended to x. :meth:`HystereticSystem.from_second_order`
builds (HS1) from M·q̈ + C·q̇ + K·q + Σ_e b_e·f_e = L·w.

Gaussian equivalent linearisation replaces each ż_e by c_e·Δ̇_e + k_e·z_e (Eq. EL1 of
:mod:`vbi.elements.linearization`), giving the augmented linear system y = [x; z],

    ẏ = 𝔄(c, k)·y + G·w,   𝔄 = [[A, H], [diag(c)·D, diag(k)]],   G = [B; 0],      (HS2)

whose covariance P obeys the Lyapunov equation  Ṗ = 𝔄P + P𝔄ᵀ + G·Q·Gᵀ.               (HS3)

* :func:`stationary_linearization` solves 0 = (HS3) and re-linearises from P until the
  coefficients stop changing;
* :func:`nonstationary_linearization` marches P(t) through (HS3), coefficients updated
  from P at every step (exponential midpoint rule: second order in Δt);
* :func:`simulate_white_noise` is the brute-force Monte Carlo reference of (HS1).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .._deprecation import legacy_call
from .._lazy import LazyModule
from .._validation import choice, finite_array, integer_at_least, nonnegative, positive
from ..elements.bouc_wen import BoucWen
from ..elements.linearization import LINEARIZATION_METHODS, linearize

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = [
    "HystereticSystem", "bouc_wen_oscillator",
    "StationaryLinearization", "stationary_linearization",
    "NonstationaryLinearization", "nonstationary_linearization",
    "WhiteNoiseSimulation", "simulate_white_noise",
    "LinearizationError",
]


class LinearizationError(RuntimeError):
    """The equivalent-linearisation iteration did not converge or went unstable.

    Parameters
    ----------
    message : str
        What did not converge, where, and what to try.
    """

    def __init__(self, message: str) -> None:
        """``message``: what did not converge, where, and what to try."""
        super().__init__(message)


def _intensity(value, n_w: int, name: str = "intensity") -> np.ndarray:
    Q = finite_array(name, np.atleast_2d(np.asarray(value, dtype=float)) if np.ndim(value) < 2 else value)
    if Q.shape != (n_w, n_w):
        raise ValueError(f"{name} must be a scalar or an ({n_w}, {n_w}) matrix, got shape {Q.shape}")
    if not np.allclose(Q, Q.T, rtol=1e-12, atol=0.0):
        raise ValueError(f"{name} must be symmetric")
    if np.min(np.linalg.eigvalsh(Q)) < -1e-12 * max(1.0, float(np.max(np.abs(Q)))):
        raise ValueError(f"{name} must be positive semidefinite")
    return Q


class HystereticSystem:
    """Eq. (HS1): a linear state-space system with Bouc–Wen elements, under white noise.

    Parameters
    ----------
    A : (N, N) array_like
        Linear state matrix (the elements' α·k part included).
    H : (N, E) array_like
        How the hysteretic displacements z (m) enter ẋ: for a mechanical system,
        −M⁻¹·b_e·(1 − α_e)·k_e in the velocity rows.
    D : (E, N) array_like
        Deflection rates of the elements, Δ̇ = D·x (m/s).
    B : (N, n_w) array_like
        Noise input matrix.
    elements : sequence of BoucWen, length E
        The hysteretic elements.
    intensity : float or (n_w, n_w) array_like
        Q of E[w(t)·w(t')ᵀ] = Q·δ(t − t') (units of w² · s).

    All arrays are copied read-only.

    Raises
    ------
    ValueError
        For arrays of inconsistent shapes or non-finite values, an element that is not a
        :class:`vbi.BoucWen`, or a negative intensity.
    """

    def __repr__(self) -> str:
        return (f"HystereticSystem({self.A.shape[0]} states, {len(self.elements)} Bouc–Wen element(s), "
                f"{self.B.shape[1]} white-noise input(s))")

    def __init__(self, A, H, D, B, elements: Sequence[BoucWen], intensity):
        A = finite_array("A", A, ndim=2)
        N = A.shape[0]
        if A.shape != (N, N):
            raise ValueError(f"A must be square, got shape {A.shape}")
        if isinstance(elements, BoucWen):
            elements = (elements,)
        elements = tuple(elements)
        if not elements or not all(isinstance(e, BoucWen) for e in elements):
            raise ValueError("elements must be a non-empty sequence of vbi.BoucWen")
        E = len(elements)
        H = finite_array("H", H, shape=(N, E))
        D = finite_array("D", D, shape=(E, N))
        B = finite_array("B", np.reshape(B, (N, -1)) if np.ndim(B) == 1 else B, ndim=2)
        if B.shape[0] != N:
            raise ValueError(f"B must have {N} rows, got shape {B.shape}")
        self.A, self.H, self.D, self.B = A, H, D, B
        self.elements = elements
        self.intensity = _intensity(intensity, B.shape[1])
        G = np.vstack([B, np.zeros((E, B.shape[1]))])
        self._G = G
        self._GQG = G @ self.intensity @ G.T

    n_linear = property(lambda self: self.A.shape[0], doc="N, number of linear states")
    n_elements = property(lambda self: len(self.elements), doc="E, number of Bouc–Wen elements")
    n_states = property(lambda self: self.A.shape[0] + len(self.elements), doc="N + E")

    @classmethod
    def from_second_order(cls, M, C, K, directions, elements: Sequence[BoucWen], L, intensity):
        """(HS1) from ``M q̈ + C q̇ + K q + Σ_e b_e f_e(Δ_e, z_e) = L w``, Δ_e = b_e·q.

        Parameters
        ----------
        M, C : (n, n) array_like
            Mass and damping (kg, N·s/m).
        K : (n, n) array_like
            Stiffness of everything *except* the Bouc–Wen elements (N/m); each element adds
            α_e·k_e·b_e·b_eᵀ here and (1 − α_e)·k_e·b_e·z_e in H. So a model whose stiffness
            matrix is K + Σ k_e b_e b_eᵀ is exactly recovered when every α_e = 1.
        directions : (E, n) array_like
            b_e: the element deflections Δ_e = b_e·q (m).
        elements : sequence of BoucWen, length E
            The elements, their stiffness k_e included.
        L : (n, n_w) array_like
            Load distribution of the white noise.
        intensity : float or (n_w, n_w)
            Q of the white noise w (units of w² · s).

        Returns
        -------
        HystereticSystem
            The state is x = [q; q̇] (2n); the elements' hysteretic states follow.

        Raises
        ------
        ValueError
            For arrays of inconsistent shapes or non-finite values.
        """
        M = finite_array("M", M, ndim=2)
        n = M.shape[0]
        C = finite_array("C", C, shape=(n, n))
        K = finite_array("K", K, shape=(n, n))
        if isinstance(elements, BoucWen):
            elements = (elements,)
        elements = tuple(elements)
        b = finite_array("directions", np.atleast_2d(directions), shape=(len(elements), n))
        L = finite_array("L", np.reshape(L, (n, -1)) if np.ndim(L) == 1 else L, ndim=2)
        k = np.array([e.stiffness for e in elements])
        a = np.array([e.alpha for e in elements])
        K_tot = K + (b.T * (a * k)) @ b
        Minv = np.linalg.inv(M)
        Z, I = np.zeros((n, n)), np.eye(n)
        A = np.block([[Z, I], [-Minv @ K_tot, -Minv @ C]])
        H = np.vstack([np.zeros((n, len(elements))), -Minv @ (b.T * ((1.0 - a) * k))])
        D = np.hstack([np.zeros((len(elements), n)), b])
        B = np.vstack([np.zeros((n, L.shape[1])), Minv @ L])
        return cls(A, H, D, B, elements, intensity)

    # ------------------------------------------------------------------ linearisation
    def augmented_matrix(self, c_eq, k_eq) -> np.ndarray:
        """The augmented state matrix 𝔄(c, k) of (HS2).

        Parameters
        ----------
        c_eq, k_eq : (E,) array_like
            Equivalent linear coefficients of the elements, ż ≈ c·Δ̇ + k·z
            (dimensionless, 1/s).

        Returns
        -------
        (N + E, N + E) ndarray
        """
        N, E = self.n_linear, self.n_elements
        out = np.zeros((N + E, N + E))
        out[:N, :N] = self.A
        out[:N, N:] = self.H
        out[N:, :N] = np.asarray(c_eq, dtype=float).reshape(E)[:, None] * self.D
        out[np.arange(N, N + E), np.arange(N, N + E)] = np.asarray(k_eq, dtype=float).reshape(E)
        return out

    @property
    def noise_covariance_rate(self) -> np.ndarray:
        """G·Q·Gᵀ of (HS3), (N + E, N + E)."""
        return self._GQG

    def element_covariances(self, P) -> np.ndarray:
        """Covariances of each element's (Δ̇_e, z_e) from the state covariance.

        Parameters
        ----------
        P : (…, N + E, N + E) array_like
            Covariance of the states [x; z].

        Returns
        -------
        (…, E, 2, 2) ndarray
            Per element, the covariance of (Δ̇_e in m/s, z_e in m).
        """
        P = np.asarray(P, dtype=float)
        N, E = self.n_linear, self.n_elements
        Pxx, Pxz, Pzz = P[..., :N, :N], P[..., :N, N:], P[..., N:, N:]
        var_v = np.einsum("en,...nm,em->...e", self.D, Pxx, self.D)
        cvz = np.einsum("en,...ne->...e", self.D, Pxz)
        var_z = np.diagonal(Pzz, axis1=-2, axis2=-1)
        out = np.empty(P.shape[:-2] + (E, 2, 2))
        out[..., 0, 0] = np.maximum(var_v, 0.0)
        out[..., 1, 1] = np.maximum(var_z, 0.0)
        lim = np.sqrt(out[..., 0, 0] * out[..., 1, 1])
        out[..., 0, 1] = out[..., 1, 0] = np.clip(cvz, -lim, lim)  # round-off only
        return out

    def coefficients(self, P, method: str = "auto"):
        """Equivalent linear coefficients from the state covariance (EL1).

        :func:`vbi.gaussian_linearization` of each element's (Δ̇_e, z_e) covariance.

        Parameters
        ----------
        P : (…, N + E, N + E) array_like
            Covariance of the states [x; z].
        method : str
            One of :data:`vbi.elements.LINEARIZATION_METHODS`.

        Returns
        -------
        c_eq, k_eq : (…, E) ndarray
            Dimensionless and 1/s.

        Raises
        ------
        ValueError
            For an unknown ``method``.
        """
        choice("method", method, LINEARIZATION_METHODS)
        return self._coefficients(np.asarray(P, dtype=float), method)

    def _coefficients(self, P, method):
        cov = self.element_covariances(P)
        c = np.empty(cov.shape[:-2])
        k = np.empty(cov.shape[:-2])
        for e, el in enumerate(self.elements):
            c[..., e], k[..., e] = linearize(el, cov[..., e, :, :], method)
        return c, k

    # ------------------------------------------------------------------ nonlinear drift
    def drift(self, x, z):
        """Right-hand side of (HS1) without noise.

        Parameters
        ----------
        x : (…, N) ndarray
            Linear states.
        z : (…, E) ndarray
            Hysteretic displacements, m.

        Returns
        -------
        xdot : (…, N) ndarray
        zdot : (…, E) ndarray
            m/s.
        """
        xdot = x @ self.A.T + z @ self.H.T
        v = x @ self.D.T
        zdot = np.empty_like(z)
        for e, el in enumerate(self.elements):
            zdot[..., e] = el.rate(z[..., e], v[..., e])
        return xdot, zdot


def bouc_wen_oscillator(omega0: float = 1.0, zeta: float = 0.05, element: BoucWen | None = None,
                        intensity: float = 0.02) -> HystereticSystem:
    """The single-DOF Bouc–Wen oscillator per unit mass (Wen 1980).

    ``ẍ + 2ζω0·ẋ + ω0²·(α·x + (1 − α)·z) = w(t)``, ``E[w(t)w(t + τ)] = intensity·δ(τ)``,
    ż by (BW2) with Δ = x.

    Parameters
    ----------
    omega0 : float
        Natural circular frequency, rad/s (> 0).
    zeta : float
        Viscous damping ratio (>= 0).
    element : BoucWen, optional
        Default Wen's example α = 0.1, A = 1, β = γ = 0.5, n = 1 with Δ_y = 1 (so
        β' = β, γ' = γ in the units of x); a given element's stiffness is replaced by
        ω0² (N/m per kg).
    intensity : float
        2π·S0 of the white noise (0.02 in Wen's example), (m/s²)²·s.

    Returns
    -------
    HystereticSystem

    Raises
    ------
    ValueError
        For ``omega0`` or ``intensity`` not > 0, ``zeta`` < 0, or an element that is not
        a :class:`vbi.BoucWen`.

    Examples
    --------
    >>> result = vbi.stationary_linearization(vbi.bouc_wen_oscillator())
    >>> round(float(result.std[0]), 4)        # σx; Wen (1980) publishes 0.2615
    0.2615
    """
    omega0 = positive("omega0", omega0, "rad/s")
    zeta = nonnegative("zeta", zeta)
    positive("intensity", intensity)
    if element is None:
        element = BoucWen(alpha=0.1, A=1.0, beta=0.5, gamma=0.5, n=1.0, stiffness=1.0,
                          yield_displacement=1.0)
    if not isinstance(element, BoucWen):
        raise ValueError(f"element must be a vbi.BoucWen, got {type(element).__name__}")
    element = element.replace(stiffness=omega0**2)
    return HystereticSystem.from_second_order([[1.0]], [[2.0 * zeta * omega0]], [[0.0]], [[1.0]],
                                              (element,), [[1.0]], intensity)


# ---------------------------------------------------------------------- stationary
@dataclass(frozen=True)
class StationaryLinearization:
    """Result of :func:`stationary_linearization`.

    Parameters
    ----------
    covariance : (N + E, N + E) ndarray
        Stationary P of (HS3), states [x; z].
    std : (N + E,) ndarray
        √diag P.
    c_eq, k_eq : (E,) ndarray
        Converged coefficients (dimensionless, 1/s).
    iterations : int
        Iterations used.
    change : float
        Last relative change of P.
    """

    covariance: np.ndarray
    std: np.ndarray
    c_eq: np.ndarray
    k_eq: np.ndarray
    iterations: int
    change: float

    def __repr__(self) -> str:
        std = np.array2string(np.asarray(self.std), precision=4, threshold=6)
        return (f"StationaryLinearization(std={std}, iterations={self.iterations}, "
                f"change={self.change:.2g})")


def _lyapunov(Aaug, Qn):
    if np.max(np.linalg.eigvals(Aaug).real) >= 0:
        return None
    P = sla.solve_continuous_lyapunov(Aaug, -Qn)
    return 0.5 * (P + P.T)


def stationary_linearization(system: HystereticSystem, tol: float = 1e-12, max_iterations: int = 500,
                             relaxation: float = 1.0, method: str = "auto") -> StationaryLinearization:
    """Stationary Gaussian equivalent linearisation of (HS1): iterate (EL1) ↔ 0 = (HS3).

    Start: c = A_e, k = −10⁻³·max|eig A| (a z that follows A·Δ and leaks slowly). Each
    iteration solves the Lyapunov equation 𝔄P + P𝔄ᵀ + GQGᵀ = 0 for the current (c, k),
    then sets (c, k) ← (1 − r)·(c, k) + r·(EL1 at P), r the relaxation. Converged when
    ``max(abs(ΔP)) <= tol·max(diag P)``.

    Parameters
    ----------
    system : HystereticSystem
        The system under stationary white noise.
    tol : float
        Convergence tolerance, relative to the largest variance.
    max_iterations : int
        Iterations allowed.
    relaxation : float
        r in (0, 1]; below 1 for systems whose iteration oscillates.
    method : str
        One of :data:`vbi.elements.LINEARIZATION_METHODS`.

    Returns
    -------
    StationaryLinearization

    Raises
    ------
    LinearizationError
        If the iteration does not converge in ``max_iterations`` or the equivalent linear
        system is unstable at some iteration.
    """
    if not isinstance(system, HystereticSystem):
        raise ValueError(f"system must be a HystereticSystem, got {type(system).__name__}")
    choice("method", method, LINEARIZATION_METHODS)
    positive("tol", tol)
    max_iterations = integer_at_least("max_iterations", max_iterations, 1)
    relaxation = positive("relaxation", relaxation)
    if relaxation > 1:
        raise ValueError(f"relaxation must be in (0, 1], got {relaxation!r}")
    scale = float(np.max(np.abs(np.linalg.eigvals(system.A)))) or 1.0
    c = np.array([e.A for e in system.elements])
    k = np.full(system.n_elements, -1e-3 * scale)
    P_old = None
    change = math.inf
    for it in range(1, max_iterations + 1):
        P = _lyapunov(system.augmented_matrix(c, k), system.noise_covariance_rate)
        if P is None:
            raise LinearizationError(f"equivalent linear system unstable at iteration {it} "
                                     f"(c_eq = {c}, k_eq = {k})")
        if P_old is not None:
            change = float(np.max(np.abs(P - P_old)) / np.max(np.diag(P)))
            if change <= tol:
                c_new, k_new = system._coefficients(P, method)
                return StationaryLinearization(P, np.sqrt(np.diag(P)), c_new, k_new, it, change)
        c_new, k_new = system._coefficients(P, method)
        c = (1.0 - relaxation) * c + relaxation * c_new
        k = (1.0 - relaxation) * k + relaxation * k_new
        P_old = P
    raise LinearizationError(f"stationary linearisation did not converge in {max_iterations} "
                             f"iterations (last relative change of P {change:.3g} > tol {tol:g}); "
                             f"try relaxation < 1")


# ---------------------------------------------------------------------- non-stationary
@dataclass(frozen=True)
class NonstationaryLinearization:
    """Result of :func:`nonstationary_linearization`.

    Parameters
    ----------
    t : (n_t,) ndarray
        Time, s.
    covariance : (n_t, N + E, N + E) ndarray
        P(t) of (HS3), states [x; z].
    std : (n_t, N + E) ndarray
        √diag P(t).
    c_eq, k_eq : (n_t, E) ndarray
        Coefficients (EL1) at P(t) (dimensionless, 1/s).
    """

    t: np.ndarray
    covariance: np.ndarray = field(repr=False)
    std: np.ndarray = field(repr=False)
    c_eq: np.ndarray = field(repr=False)
    k_eq: np.ndarray = field(repr=False)


def _van_loan(Aaug, Qn, dt):
    """Φ = e^(𝔄Δt) and Q_d = ∫₀^Δt e^(𝔄s)·GQGᵀ·e^(𝔄ᵀs) ds (Van Loan 1978)."""
    n = Aaug.shape[0]
    Mx = np.zeros((2 * n, 2 * n))
    Mx[:n, :n] = -Aaug
    Mx[:n, n:] = Qn
    Mx[n:, n:] = Aaug.T
    Ex = sla.expm(Mx * dt)
    Phi = Ex[n:, n:].T
    Qd = Phi @ Ex[:n, n:]
    return Phi, 0.5 * (Qd + Qd.T)


def nonstationary_linearization(system: HystereticSystem, t, initial_covariance=None,
                                intensity: Callable[[float], np.ndarray] | None = None,
                                method: str = "auto") -> NonstationaryLinearization:
    """Time-varying Gaussian equivalent linearisation: march P(t) through (HS3).

    Step t_j → t_{j+1} (exponential midpoint rule, second order in Δt):

    1. (c, k) ← (EL1) at P_j; P* = Φ P_j Φᵀ + Q_d with Φ, Q_d of 𝔄(c, k) over Δt
       (exact for frozen coefficients, Van Loan's matrix exponential);
    2. (c, k) ← (EL1) at (P_j + P*)/2; P_{j+1} = Φ P_j Φᵀ + Q_d with these.

    Parameters
    ----------
    system : HystereticSystem
    t : (n_t,) array_like, s
        Increasing output times; P(t_0) = ``initial_covariance``.
    initial_covariance : (N + E, N + E) array_like, optional
        Default zero (start from rest).
    intensity : callable t → Q(t), optional
        A time-varying noise intensity (n_w, n_w) evaluated at step midpoints (a uniformly
        modulated white noise); default the system's constant Q.
    method : str
        Passed to :func:`gaussian_linearization`.

    Returns
    -------
    NonstationaryLinearization

    Raises
    ------
    ValueError
        For a ``system`` that is not a HystereticSystem, an unknown ``method``, ``t`` not
        strictly increasing, or a wrongly shaped ``initial_covariance``.
    LinearizationError
        If the equivalent linear system becomes unstable.
    """
    if not isinstance(system, HystereticSystem):
        raise ValueError(f"system must be a HystereticSystem, got {type(system).__name__}")
    choice("method", method, LINEARIZATION_METHODS)
    t = finite_array("t", t, ndim=1)
    if t.size < 1 or np.any(np.diff(t) <= 0):
        raise ValueError("t must be a non-empty strictly increasing array of times (s)")
    ns = system.n_states
    if initial_covariance is None:
        P = np.zeros((ns, ns))
    else:
        P = np.array(finite_array("initial_covariance", initial_covariance, shape=(ns, ns)))
    G = system._G
    Ps = np.empty((t.size, ns, ns))
    cs = np.empty((t.size, system.n_elements))
    ks = np.empty((t.size, system.n_elements))
    Ps[0] = P
    cs[0], ks[0] = system._coefficients(P, method)
    for j in range(t.size - 1):
        dt = t[j + 1] - t[j]
        if intensity is None:
            Qn = system.noise_covariance_rate
        else:
            Qn = G @ _intensity(intensity(0.5 * (t[j] + t[j + 1])), G.shape[1], "intensity(t)") @ G.T
        Phi, Qd = _van_loan(system.augmented_matrix(cs[j], ks[j]), Qn, dt)
        P_pred = Phi @ P @ Phi.T + Qd
        c_m, k_m = system._coefficients(0.5 * (P + P_pred), method)
        Phi, Qd = _van_loan(system.augmented_matrix(c_m, k_m), Qn, dt)
        P = Phi @ P @ Phi.T + Qd
        P = 0.5 * (P + P.T)
        Ps[j + 1] = P
        cs[j + 1], ks[j + 1] = system._coefficients(P, method)
    std = np.sqrt(np.maximum(np.diagonal(Ps, axis1=1, axis2=2), 0.0))
    for a in (Ps, std, cs, ks):
        a.setflags(write=False)
    return NonstationaryLinearization(t=t, covariance=Ps, std=std, c_eq=cs, k_eq=ks)


# ---------------------------------------------------------------------- Monte Carlo
@dataclass(frozen=True)
class WhiteNoiseSimulation:
    """Result of :func:`simulate_white_noise` (states [x; z]).

    Parameters
    ----------
    t : (n_kept,) ndarray
        Time, s.
    mean, std : (n_kept, N + E) ndarray
        Ensemble statistics at t.
    stationary_std : (N + E,) ndarray or None
        √ of the ensemble mean of each sample's time-averaged y² over t >= ``stationary_from``
        (zero-mean stationary response assumed).
    stationary_std_error : (N + E,) ndarray or None
        Its standard error: the samples are independent, so
        SE(σ̂²) = std_s(⟨y²⟩_t)/√S and SE(σ̂) = SE(σ̂²)/(2σ̂).
    n_samples : int
        Number of samples.
    seed : int or None
        The seed used.
    """

    t: np.ndarray
    mean: np.ndarray = field(repr=False)
    std: np.ndarray = field(repr=False)
    stationary_std: np.ndarray | None
    stationary_std_error: np.ndarray | None
    n_samples: int
    seed: int | None

    def __repr__(self) -> str:
        end = float(self.t[-1]) if len(self.t) else 0.0
        stationary = "" if self.stationary_std is None else \
            f", stationary_std={np.array2string(np.asarray(self.stationary_std), precision=4, threshold=6)}"
        return (f"WhiteNoiseSimulation(n_samples={self.n_samples}, seed={self.seed}, "
                f"time=0–{end:.4g} s in {len(self.t)} instants{stationary})")


@legacy_call(renamed={"seed": "rng"}, name="simulate_white_noise")
def simulate_white_noise(system: HystereticSystem, dt: float, n_steps: int, n_samples: int,
                         rng: int | np.random.SeedSequence | np.random.Generator | None = 0,
                         keep_every: int = 1, stationary_from: float | None = None) -> WhiteNoiseSimulation:
    """Brute-force Monte Carlo of the nonlinear system (HS1) from rest, vectorised over samples.

    Stochastic Heun scheme (predictor–corrector with the same Wiener increment; strong
    order 1 for additive noise). The Bouc–Wen drift is only Lipschitz where Δ̇ = 0 (and
    z = 0), so the step error is checked, not assumed: :file:`benchmarks/bench_nonlinear.py`
    runs Wen's oscillator at Δt = 0.05, 0.025, 0.0125 s and finds σx equal within the
    sampling error (±0.0004).

    Parameters
    ----------
    system : HystereticSystem
    dt : float > 0, s
    n_steps : int >= 1
    n_samples : int >= 2
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        For ``numpy.random.default_rng`` (SPEC 7; default 0). Before this release
        ``seed=``, still accepted with a DeprecationWarning.
    keep_every : int >= 1
        Ensemble statistics are kept every this many steps.
    stationary_from : float, optional, s
        Also accumulate time averages of y² over t >= this (see the result).

    Returns
    -------
    WhiteNoiseSimulation

    Raises
    ------
    ValueError
        For a ``system`` that is not a HystereticSystem or an argument out of its range.
    """

    if not isinstance(system, HystereticSystem):
        raise ValueError(f"system must be a HystereticSystem, got {type(system).__name__}")
    dt = positive("dt", dt, "s")
    n_steps = integer_at_least("n_steps", n_steps, 1)
    S = integer_at_least("n_samples", n_samples, 2)
    keep_every = integer_at_least("keep_every", keep_every, 1)
    if stationary_from is not None:
        stationary_from = nonnegative("stationary_from", stationary_from, "s")
        if stationary_from > n_steps * dt:
            raise ValueError(f"stationary_from must be <= the duration n_steps·dt = {n_steps * dt:g} s, "
                             f"got {stationary_from!r}")
    seed, rng = rng, np.random.default_rng(rng)
    N, E = system.n_linear, system.n_elements
    w_vals, w_vecs = np.linalg.eigh(system.intensity)
    Lq = w_vecs * np.sqrt(np.maximum(w_vals, 0.0))  # Q = Lq Lqᵀ
    BL = system.B @ Lq * math.sqrt(dt)
    x = np.zeros((S, N))
    z = np.zeros((S, E))
    kept_t, means, stds = [0.0], [np.zeros(N + E)], [np.zeros(N + E)]
    acc = np.zeros((S, N + E))
    n_acc = 0
    for j in range(1, n_steps + 1):
        dW = rng.standard_normal((S, Lq.shape[1])) @ BL.T
        fx, fz = system.drift(x, z)
        xp = x + fx * dt + dW
        zp = z + fz * dt
        gx, gz = system.drift(xp, zp)
        x = x + 0.5 * dt * (fx + gx) + dW
        z = z + 0.5 * dt * (fz + gz)
        tj = j * dt
        if stationary_from is not None and tj >= stationary_from - 1e-12 * dt:
            acc[:, :N] += x * x
            acc[:, N:] += z * z
            n_acc += 1
        if j % keep_every == 0:
            y = np.hstack([x, z])
            kept_t.append(tj)
            means.append(y.mean(axis=0))
            stds.append(y.std(axis=0, ddof=1))
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise FloatingPointError(f"Monte Carlo diverged at step {j} (t = {tj:g} s): reduce dt")
    s_std = s_err = None
    if stationary_from is not None:
        ms = acc / n_acc  # per-sample time-averaged y²
        var = ms.mean(axis=0)
        s_std = np.sqrt(var)
        s_err = ms.std(axis=0, ddof=1) / math.sqrt(S) / (2.0 * s_std)
    return WhiteNoiseSimulation(t=np.array(kept_t), mean=np.array(means), std=np.array(stds),
                                stationary_std=s_std, stationary_std_error=s_err,
                                n_samples=S, seed=seed)
