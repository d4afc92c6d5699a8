"""Gaussian equivalent linearisation of the Bouc–Wen rate equation.

For jointly Gaussian, zero-mean (Δ̇, z) the Bouc–Wen rate (BW2) is replaced by

    ż ≈ c_eq·Δ̇ + k_eq·z,   c_eq = E[∂ż/∂Δ̇] (–),   k_eq = E[∂ż/∂z] (1/s),      (EL1)

the coefficients that minimise the mean-square error of the replacement (Atalik & Utku
1976: for Gaussian variables the least-squares coefficients are the expected partial
derivatives). For n = 1 the expectations are elementary (Wen 1980; Roberts & Spanos,
*Random Vibration and Statistical Linearization*, Sec. 6.5):

    c_eq = A − √(2/π)·(β'·E[Δ̇z]/σ_Δ̇ + γ'·σ_z),
    k_eq = −√(2/π)·(β'·σ_Δ̇ + γ'·E[Δ̇z]/σ_z),                                    (EL2)

with β', γ' in 1/m (BW3). For any n :func:`gaussian_linearization` integrates the
partial derivatives of :meth:`BoucWen.rate_partials` over the Gaussian law by quadrature:

* ``"polar"`` (default for n ≠ 1): with (Δ̇, z) = L·r·(cos θ, sin θ) (L the Cholesky
  factor of the covariance, r Rayleigh, θ uniform), each partial derivative is a constant
  plus a function homogeneous of degree n in r, so E[·] = g(0) + E[r^n]·⟨g(1, θ) − g(0)⟩_θ
  with E[r^n] = 2^(n/2)·Γ(1 + n/2) exactly. The angular mean is split at the four angles
  where Δ̇ = 0 or z = 0 (where the integrand has kinks or jumps) and each arc is
  integrated by Gauss–Legendre on nodes graded towards the arc ends (for non-integer n
  the integrand has |z|^(n−1) end singularities): agreement with the closed form to
  1e-14 for n = 1 and with adaptive 2-D quadrature to 1e-12 for n = 1.5, 2 with the
  default 40 nodes per arc.
* ``"gauss_hermite"``: the plain tensor-product Gauss–Hermite rule in the standardised
  variables. Because ∂ż/∂Δ̇ jumps where Δ̇ = 0 (and ∂ż/∂z where z = 0), it converges
  only algebraically and unevenly, between 1/√order and 1/order (errors of k_eq up to
  ~5e-2 of its scale at order 64, ~1e-2 at 256, worse for |ρ| → 1): an independent check
  of the other two, not for production.
* ``"closed_form"``: (EL2), n = 1 only.

Degenerate covariances (σ_Δ̇ = 0 or σ_z = 0, e.g. a system starting from rest) take
the correlation as 0, the limit the quadratures also give.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial.hermite_e import hermegauss
from numpy.polynomial.legendre import leggauss

from .._lazy import LazyModule
from .._validation import choice, finite_array, integer_at_least
from .bouc_wen import BoucWen

special = LazyModule("scipy.special")  # imported on first use: import vbi stays light

__all__ = ["gaussian_linearization", "linearize", "LINEARIZATION_METHODS"]

LINEARIZATION_METHODS = ("auto", "closed_form", "polar", "gauss_hermite")

_SQRT_2_PI = math.sqrt(2.0 / math.pi)


def _check_covariance(covariance) -> np.ndarray:
    cov = finite_array("covariance", covariance)
    if cov.ndim < 2 or cov.shape[-2:] != (2, 2):
        raise ValueError(f"covariance must have shape (..., 2, 2) (ordered [Δ̇, z]), got {cov.shape}")
    var_v, var_z = cov[..., 0, 0], cov[..., 1, 1]
    c, c_t = cov[..., 0, 1], cov[..., 1, 0]
    scale = np.maximum(np.sqrt(np.abs(var_v * var_z)), np.finfo(float).tiny)
    if np.any(np.abs(c - c_t) > 1e-10 * scale + 1e-300):
        raise ValueError("covariance must be symmetric (cov[..., 0, 1] == cov[..., 1, 0])")
    if np.any(var_v < 0) or np.any(var_z < 0):
        raise ValueError("covariance must have variances (diagonal) >= 0")
    if np.any(np.abs(c) > np.sqrt(var_v * var_z) * (1.0 + 1e-10) + 1e-300):
        raise ValueError("covariance must be positive semidefinite: |E[Δ̇z]| <= σ_Δ̇·σ_z")
    return cov


def _moments(cov):
    """σ_Δ̇, σ_z and the correlation ρ (0 where a variance vanishes), clipped to [−1, 1]."""
    s_v = np.sqrt(cov[..., 0, 0])
    s_z = np.sqrt(cov[..., 1, 1])
    c = 0.5 * (cov[..., 0, 1] + cov[..., 1, 0])
    denom = s_v * s_z
    with np.errstate(invalid="ignore", divide="ignore"):
        rho = np.where(denom > 0, c / np.where(denom > 0, denom, 1.0), 0.0)
    return s_v, s_z, np.clip(rho, -1.0, 1.0)


def _closed_form(bw: BoucWen, cov):
    s_v, s_z, rho = _moments(cov)
    b, g = bw.beta_si, bw.gamma_si
    # E[Δ̇z]/σ_Δ̇ = ρ σ_z and E[Δ̇z]/σ_z = ρ σ_Δ̇, zero in the degenerate cases
    c_eq = bw.A - _SQRT_2_PI * (b * rho * s_z + g * s_z)
    k_eq = -_SQRT_2_PI * (b * s_v + g * rho * s_v)
    return c_eq, k_eq


def _polar(bw: BoucWen, cov, nodes: int):
    s_v, s_z, rho = _moments(cov)
    s_, w_ = leggauss(nodes)  # on [−1, 1]
    # graded nodes x = ψ(s), ψ' = (35/16)(1 − s²)³: an endpoint singularity |x ∓ 1|^a of the
    # integrand (|z|^(n−1) at z = 0 for non-integer n) becomes |s ∓ 1|^(4a+3), so the
    # Gauss–Legendre rule stays fast; smooth integrands stay smooth.
    x = (35.0 / 16.0) * (s_ - s_**3 + 0.6 * s_**5 - s_**7 / 7.0)
    wts = w_ * (35.0 / 16.0) * (1.0 - s_**2) ** 3
    # breakpoints: Δ̇ = 0 at θ = ±π/2; z = 0 where ρ cos θ + √(1−ρ²) sin θ = 0
    phi = np.arccos(rho)
    brk = np.stack([np.full_like(phi, 0.5 * np.pi), np.full_like(phi, 1.5 * np.pi),
                    phi + 0.5 * np.pi, phi + 1.5 * np.pi], axis=-1) % (2.0 * np.pi)
    brk = np.sort(brk, axis=-1)
    lo = brk
    hi = np.concatenate([brk[..., 1:], brk[..., :1] + 2.0 * np.pi], axis=-1)
    half = 0.5 * (hi - lo)  # (..., 4)
    theta = (lo + half)[..., None] + half[..., None] * x  # (..., 4, nodes)
    weight = (half[..., None] * wts) / (2.0 * np.pi)  # sums to 1 over (4, nodes)
    c, s = np.cos(theta), np.sin(theta)
    rho_ = rho[..., None, None]
    v = s_v[..., None, None] * c
    z = s_z[..., None, None] * (rho_ * c + np.sqrt(1.0 - rho_**2) * s)
    d_z1, d_v1 = bw.rate_partials(z, v)  # at r = 1
    d_z0, d_v0 = bw.rate_partials(0.0, 0.0)  # at r = 0: the constant parts
    mr = 2.0 ** (bw.n / 2.0) * special.gamma(1.0 + bw.n / 2.0)  # E[r^n], r Rayleigh
    k_eq = d_z0 + mr * np.sum(weight * (d_z1 - d_z0), axis=(-2, -1))
    c_eq = d_v0 + mr * np.sum(weight * (d_v1 - d_v0), axis=(-2, -1))
    return c_eq, k_eq


def _gauss_hermite(bw: BoucWen, cov, order: int):
    s_v, s_z, rho = _moments(cov)
    x, wts = hermegauss(order)  # weight e^(−x²/2)
    wts = wts / math.sqrt(2.0 * math.pi)
    X1, X2 = np.meshgrid(x, x, indexing="ij")
    W = np.outer(wts, wts)
    v = s_v[..., None, None] * X1
    rho_ = rho[..., None, None]
    z = s_z[..., None, None] * (rho_ * X1 + np.sqrt(1.0 - rho_**2) * X2)
    d_z, d_v = bw.rate_partials(z, v)
    return np.sum(W * d_v, axis=(-2, -1)), np.sum(W * d_z, axis=(-2, -1))


def gaussian_linearization(element: BoucWen, covariance, method: str = "auto",
                           nodes: int = 40, order: int = 64):
    """Equivalent linear coefficients (EL1) of a Bouc–Wen element for Gaussian (Δ̇, z).

    Parameters
    ----------
    element : BoucWen
    covariance : (..., 2, 2) array_like
        Covariance of (Δ̇, z) — ordered [Δ̇ (m/s), z (m)], units m²/s², m²/s, m² —
        for any batch of (time, element, …) sets at once. Zero mean is assumed.
    method : {"auto", "closed_form", "polar", "gauss_hermite"}
        "auto": closed form for n = 1, polar quadrature otherwise (see the module).
    nodes : int >= 2
        Gauss–Legendre nodes per arc for "polar".
    order : int in [2, 256]
        Gauss–Hermite nodes per variable for "gauss_hermite" (NumPy's rule overflows
        beyond about 300).

    Returns
    -------
    c_eq : ndarray (...), –
        E[∂ż/∂Δ̇].
    k_eq : ndarray (...), 1/s
        E[∂ż/∂z] (<= 0: the hysteretic state decays).

    Raises
    ------
    ValueError
        For an element that is not a :class:`vbi.BoucWen`, an unknown ``method``, or a
        covariance that is not a symmetric positive semi-definite (…, 2, 2) array.
    """
    if not isinstance(element, BoucWen):
        raise ValueError(f"element must be a vbi.BoucWen, got {type(element).__name__}")
    choice("method", method, LINEARIZATION_METHODS)
    cov = _check_covariance(covariance)
    return linearize(element, cov, method, nodes, order)


def linearize(element: BoucWen, cov: np.ndarray, method: str, nodes: int = 40, order: int = 64):
    """:func:`gaussian_linearization` without the input checks (for inner loops).

    Parameters
    ----------
    element : BoucWen
        The element.
    cov : (..., 2, 2) ndarray
        Covariance of (Δ̇, z), already checked.
    method : str
        One of :data:`LINEARIZATION_METHODS` ("auto" resolved here).
    nodes : int
        Gauss–Hermite nodes of the quadrature method.
    order : int
        Series order of the closed form's special function, 2 … 256.

    Returns
    -------
    c_eq, k_eq : ndarray
        Equivalent coefficients, dimensionless and 1/s, the shape of ``cov[..., 0, 0]``.

    Raises
    ------
    ValueError
        For ``method="closed_form"`` with n ≠ 1, or an ``order`` out of range.
    """
    if method == "auto":
        method = "closed_form" if element.n == 1.0 else "polar"
    if method == "closed_form":
        if element.n != 1.0:
            raise ValueError(f"method='closed_form' needs n = 1, got n = {element.n!r}; "
                             f"use 'polar' or 'gauss_hermite'")
        return _closed_form(element, cov)
    if method == "polar":
        return _polar(element, cov, integer_at_least("nodes", nodes, 2))
    order = integer_at_least("order", order, 2)
    if order > 256:
        raise ValueError(f"order must be an integer in [2, 256], got {order!r}")
    return _gauss_hermite(element, cov, order)
