"""The correlation engine every spectrum shares: R_W(τ) by composite Gauss–Legendre
quadrature of the band, tabulated and interpolated for many lags.

See :mod:`vbi.track.spectra` for the method and its proven error bounds
(:data:`INTERPOLATION_BOUND`, :data:`CORRELATION_RTOL`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.polynomial.legendre import leggauss
from numpy.typing import NDArray

from .._lazy import LazyModule

special = LazyModule("scipy.special")  # imported on first use: import vbi stays light

__all__ = ["GL_NODES", "GL_OSCILLATION", "GL_SINGULARITY", "TABLE_STEP", "STENCIL", "STENCIL_DENOMINATORS",
           "INTERPOLATION_BOUND", "CORRELATION_RTOL", "CHUNK_ELEMENTS", "leggauss_nodes", "cos_sum",
           "cos_sum_uniform", "interpolate_table", "power_integral", "segment_integral"]

GL_NODES = 12  # Gauss-Legendre nodes per panel
GL_OSCILLATION = 8.0  # panel width * |tau|_max <= 8 rad
GL_SINGULARITY = 0.4  # panel width <= 0.4 * distance to the nearest singularity
TABLE_STEP = 0.125  # delta * omega_max of the correlation table
STENCIL = np.arange(-4, 6)  # 10-point Lagrange stencil around [m, m + 1]
STENCIL_DENOMINATORS = np.array(
    [np.prod([s - r for r in STENCIL if r != s]) for s in STENCIL], dtype=np.float64
)
_u = np.linspace(0.0, 1.0, 20001)
_NODAL_MAX = float(np.max(np.abs(np.prod(_u[:, None] - STENCIL[None, :], axis=1))))
del _u
#: Proven bound on the table interpolation error of :meth:`Spectrum.correlation`,
#: relative to the variance: (0.125)^10 * max|prod(u - r)| / 10!.
INTERPOLATION_BOUND = TABLE_STEP**10 * _NODAL_MAX / math.factorial(10)
#: Error bound of :meth:`Spectrum.correlation` relative to the variance, used when
#: :meth:`Spectrum.quadrature` reports its error (quadrature estimate + interpolation).
CORRELATION_RTOL = 1e-12
CHUNK_ELEMENTS = 1 << 21  # elements of the largest temporary (16 MB of doubles)


def leggauss_nodes(n: int) -> tuple[NDArray, NDArray]:
    return leggauss(n)


def cos_sum(omega: NDArray, weight: NDArray, tau: NDArray) -> NDArray:
    """sum_k weight_k cos(omega_k tau_p) for a 1-D tau, chunked over tau."""
    out = np.empty(tau.size, dtype=np.float64)
    chunk = max(1, CHUNK_ELEMENTS // max(1, omega.size))
    for p0 in range(0, tau.size, chunk):
        p1 = min(tau.size, p0 + chunk)
        out[p0:p1] = np.cos(np.multiply.outer(tau[p0:p1], omega)) @ weight
    return out


def cos_sum_uniform(omega: NDArray, weight: NDArray, step: float, n_points: int) -> NDArray:
    """sum_k weight_k cos(omega_k m step), m = 0 .. n_points - 1, by two BLAS products.

    With m = jB + l: cos(w (jB + l) d) = cos(w jBd) cos(w ld) - sin(w jBd) sin(w ld), so the
    (J, B) table is (C_j * w) C_l^T - (S_j * w) S_l^T, summed over chunks of frequencies.
    """
    b = int(math.ceil(math.sqrt(n_points)))
    j = -(-n_points // b)
    arg_j = (step * b) * np.arange(j, dtype=np.float64)
    arg_l = step * np.arange(b, dtype=np.float64)
    table = np.zeros((j, b), dtype=np.float64)
    chunk = max(1, CHUNK_ELEMENTS // (j + b))
    for k0 in range(0, omega.size, chunk):
        k1 = min(omega.size, k0 + chunk)
        w, om = weight[k0:k1], omega[k0:k1]
        aj = np.multiply.outer(arg_j, om)
        al = np.multiply.outer(arg_l, om)
        table += (np.cos(aj) * w) @ np.cos(al).T
        table -= (np.sin(aj) * w) @ np.sin(al).T
    return table.reshape(-1)[:n_points]


def interpolate_table(table: NDArray, step: float, tau: NDArray) -> NDArray:
    """10-point Lagrange interpolation of an even function tabulated at m * step, m >= 0."""
    out = np.empty(tau.size, dtype=np.float64)
    chunk = max(1, CHUNK_ELEMENTS // 16)
    for p0 in range(0, tau.size, chunk):
        p1 = min(tau.size, p0 + chunk)
        s = tau[p0:p1] / step
        i = np.floor(s)
        u = s - i
        idx = np.abs(i.astype(np.int64)[:, None] + STENCIL[None, :])  # R is even
        diff = u[:, None] - STENCIL[None, :]  # (P, 10)
        prefix = np.ones((u.size, STENCIL.size + 1))
        suffix = np.ones((u.size, STENCIL.size + 1))
        np.cumprod(diff, axis=1, out=prefix[:, 1:])
        np.cumprod(diff[:, ::-1], axis=1, out=suffix[:, 1:])
        suffix = suffix[:, ::-1]  # suffix[:, s] = prod_{r >= s} diff_r
        basis = prefix[:, :-1] * suffix[:, 1:] / STENCIL_DENOMINATORS
        out[p0:p1] = np.einsum("ps,ps->p", basis, table[idx])
    return out


def power_integral(coef, power, x0, x1):
    """int_{x0}^{x1} coef * w**power dw for 0 < x0 <= x1 (stable at power = -1)."""
    log_ratio = np.log(x1 / x0)
    return coef * x0 ** (power + 1.0) * log_ratio * special.exprel((power + 1.0) * log_ratio)


def segment_integral(g0, w0, slope, hi):
    """int_{w0}^{hi} g0 (w / w0)**slope dw = g0 w0 L exprel((slope + 1) L), L = ln(hi/w0)."""
    log_ratio = np.log(hi / w0)
    return g0 * w0 * log_ratio * special.exprel((slope + 1.0) * log_ratio)
