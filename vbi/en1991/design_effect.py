"""The design load effect of a dynamic analysis against Φ × LM71: EN 1991-2, 6.4.6.5(3).

A dynamic analysis does not replace the static design with Load Model 71: 6.4.6.5(3)
takes the more unfavourable of

* ``(1 + φ′dyn + φ″/2) × (HSLM or RT)`` for carefully maintained track
  (``1 + φ′dyn + φ″`` for standard maintenance), the static effect of the train that was
  run dynamically, enhanced by its dynamic enhancement φ′dyn and by Annex C's allowance
  φ″ for the track's irregularity;
* ``Φ × α × LM71``, the static effect of Load Model 71 (6.3.2: four 250 kN axles 1.6 m
  apart and 80 kN/m on either side, beyond 0.8 m from the outer axles; α its
  classification factor) times the static dynamic factor Φ₂ or Φ₃ (6.4.5.2).

On a uniform simply supported span the static effects are closed forms of the
Euler–Bernoulli influence lines at mid-span: for a unit load at ``x ≤ L/2``

    deflection ``w(L/2) = x (3L² − 4x²) / (48 EI)``,   bending moment ``M(L/2) = x / 2``,

symmetric about mid-span. :func:`lm71_midspan_effects` places LM71 where it gives the
largest mid-span effect (its four axles centred on mid-span: both influence lines peak
there and are concave, and the distributed load covers the rest of the span);
:func:`static_midspan_effects` moves a train across the span on a fine grid.

Examples
--------
>>> e = lm71_midspan_effects(20.0, 1.0e11)
>>> round(e.moment / 1e6, 4), round(e.deflection * 1e3, 4)  # MN·m, mm
(6.0496, 2.4462)
>>> round(phi_irregularity(20.0, 4.5, 350 / 3.6), 4)
0.0332
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from numbers import Real

import numpy as np

from .._validation import positive

__all__ = [
    "LM71_AXLE_LOAD",
    "LM71_AXLE_SPACING",
    "LM71_DISTRIBUTED_LOAD",
    "CLASSIFICATION_FACTORS",
    "MidspanEffects",
    "lm71_midspan_effects",
    "static_midspan_effects",
    "phi_irregularity",
]

#: LM71 (EN 1991-2 6.3.2(2), Figure 6.1): four axles of 250 kN …
LM71_AXLE_LOAD = 250.0e3
#: … 1.6 m apart …
LM71_AXLE_SPACING = 1.6
#: … and q_vk = 80 kN/m beyond 0.8 m from the outer axles, on either side.
LM71_DISTRIBUTED_LOAD = 80.0e3
#: The classification factors α of 6.3.2(3).
CLASSIFICATION_FACTORS = (0.75, 0.83, 0.91, 1.00, 1.10, 1.21, 1.33, 1.46)


@dataclass(frozen=True)
class MidspanEffects:
    """Largest static effects at mid-span of a simply supported span.

    Attributes
    ----------
    deflection : float
        Downward mid-span deflection, m.
    moment : float
        Sagging mid-span bending moment, N·m.
    """

    deflection: float
    moment: float


def _influence(x: np.ndarray, L: float, EI: float) -> tuple[np.ndarray, np.ndarray]:
    """Mid-span deflection (m/N) and moment (m) for a unit load at ``x`` (0 on the span's
    left support; zero off the span)."""
    s = np.minimum(x, L - x)  # distance to the nearer support
    on = (x >= 0.0) & (x <= L)
    w = np.where(on, s * (3 * L**2 - 4 * s**2) / (48 * EI), 0.0)
    m = np.where(on, s / 2, 0.0)
    return w, m


def _span_and_stiffness(span, EI) -> tuple[float, float]:
    return positive("span", span, "m"), positive("EI", EI, "N*m^2")


def lm71_midspan_effects(span: float, EI: float, alpha: float = 1.0) -> MidspanEffects:
    """Static mid-span effects of ``α × LM71`` on a simply supported span (6.3.2).

    The four axles are centred on mid-span (at ``L/2 ± 0.8`` and ``± 2.4`` m, those on
    the span) and 80 kN/m covers the span beyond ``L/2 ± 3.2`` m: the most unfavourable
    position for both influence lines, which are symmetric, peak at mid-span and are
    concave. The distributed part integrates the influence lines in closed form.

    Parameters
    ----------
    span : float
        L, m (> 0).
    EI : float
        Bending stiffness, N·m² (> 0).
    alpha : float
        Classification factor α, one of :data:`CLASSIFICATION_FACTORS` (6.3.2(3)).

    Returns
    -------
    MidspanEffects
        Deflection (m) and moment (N·m) at mid-span.

    Raises
    ------
    ValueError
        ``span`` or ``EI`` not > 0, ``alpha`` not a factor of 6.3.2(3).
    """
    L, EI = _span_and_stiffness(span, EI)
    if isinstance(alpha, bool) or not isinstance(alpha, Real) or not any(
        math.isclose(alpha, a, rel_tol=0, abs_tol=1e-12) for a in CLASSIFICATION_FACTORS
    ):
        raise ValueError(
            f"alpha must be a classification factor of EN 1991-2 6.3.2(3), one of "
            f"{CLASSIFICATION_FACTORS}, got {alpha!r}"
        )
    c = L / 2
    axles = c + LM71_AXLE_SPACING * np.array([-1.5, -0.5, 0.5, 1.5])
    w_p, m_p = _influence(axles, L, EI)
    # 80 kN/m on 0 ≤ s ≤ a on both halves, a = L/2 − 3.2 m (s the distance to a support):
    # ∫₀ᵃ s (3L² − 4s²) ds / (48 EI) = (3L² a²/2 − a⁴) / (48 EI), ∫₀ᵃ s/2 ds = a²/4
    a = max(c - 2 * LM71_AXLE_SPACING, 0.0)
    w_q = 2 * (1.5 * L**2 * a**2 - a**4) / (48 * EI)
    m_q = 2 * a**2 / 4
    q = LM71_DISTRIBUTED_LOAD
    return MidspanEffects(
        deflection=float(alpha * (LM71_AXLE_LOAD * w_p.sum() + q * w_q)),
        moment=float(alpha * (LM71_AXLE_LOAD * m_p.sum() + q * m_q)),
    )


def static_midspan_effects(train, span: float, EI: float, step: float = 0.01) -> MidspanEffects:
    """Largest static mid-span effects of a train of axle loads crossing a simple span.

    Parameters
    ----------
    train : vbi.MovingLoads or vehicle
        Its ``axle_offsets`` (m behind the front) and ``axle_loads`` (N, downward).
    span : float
        L, m (> 0).
    EI : float
        Bending stiffness, N·m² (> 0).
    step : float
        Front-axle positions ``step`` apart (m, > 0) from the front axle's arrival to the
        last axle's exit; the maximum is refined to the exact one of the nearest axle
        placement (an axle at mid-span, where the piecewise-smooth effects peak).

    Returns
    -------
    MidspanEffects
        Deflection (m) and moment (N·m) at mid-span, the largest over the crossing.

    Raises
    ------
    ValueError
        ``span``, ``EI`` or ``step`` not > 0.
    """
    L, EI = _span_and_stiffness(span, EI)
    step = positive("step", step, "m")
    d = np.asarray(train.axle_offsets, dtype=float)
    P = np.asarray(train.axle_loads, dtype=float)
    front = np.arange(0.0, L + d.max() + step, step)
    # the effects are piecewise smooth in the front position with kinks where an axle
    # crosses mid-span, where the maxima lie: add those placements exactly
    front = np.union1d(front, L / 2 + d)
    best_w = best_m = 0.0
    for chunk in np.array_split(front, max(1, front.size // 2000)):
        w, m = _influence(chunk[:, None] - d[None, :], L, EI)
        best_w = max(best_w, float((w @ P).max()))
        best_m = max(best_m, float((m @ P).max()))
    return MidspanEffects(deflection=best_w, moment=best_m)


def phi_irregularity(determinant_length: float, first_frequency: float, speed: float) -> float:
    """φ″ of EN 1991-2 Annex C: the dynamic increment due to track irregularities.

    ``φ″ = a/100 · [56 e^{−(L_Φ/10)²} + 50 (L_Φ n₀/80 − 1) e^{−(L_Φ/20)²}]``, ``φ″ ≥ 0``,
    with ``a = v/22`` for ``v ≤ 22`` m/s and 1 above. 6.4.6.5(3) adds φ″/2 (carefully
    maintained track) or φ″ (standard maintenance) to φ′dyn.

    Parameters
    ----------
    determinant_length : float
        L_Φ, m (> 0; Table 6.2).
    first_frequency : float
        n₀, the first natural frequency of the (unloaded) bridge, Hz (> 0).
    speed : float
        Maximum permitted speed v, m/s (> 0).

    Returns
    -------
    float
        φ″ (dimensionless, ≥ 0).

    Raises
    ------
    ValueError
        A parameter not > 0.
    """
    L = positive("determinant_length", determinant_length, "m")
    n0 = positive("first_frequency", first_frequency, "Hz")
    v = positive("speed", speed, "m/s")
    a = min(v / 22.0, 1.0)
    value = a / 100 * (56 * math.exp(-((L / 10) ** 2)) + 50 * (L * n0 / 80 - 1) * math.exp(-((L / 20) ** 2)))
    return max(value, 0.0)
