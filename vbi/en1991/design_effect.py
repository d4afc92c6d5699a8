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
largest mid-span effect (each effect's own worst position of the axle group, the
distributed load covering the rest of the span); :func:`static_midspan_effects` moves a
train across the span.

Examples
--------
>>> e = lm71_midspan_effects(20.0, 1.0e11)
>>> round(e.moment / 1e6, 4), round(e.deflection * 1e3, 4)  # MN·m, mm
(6.0752, 2.4462)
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

    LM71 is placed where each effect is largest: its four axles (those on the span) and
    80 kN/m on the span beyond 0.8 m from the outer axles, the group at every position
    (the worst one is not the centred group: the moment's has an axle at mid-span, the
    distributed load then reaching 0.8 m closer to the peak). The distributed part
    integrates the influence lines in closed form; the maximum over the group's position
    is exact (piecewise polynomials, :func:`_lm71_maxima`).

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
    w, m = _lm71_maxima(L, EI)
    return MidspanEffects(deflection=float(alpha * w), moment=float(alpha * m))


#: The LM71 axles' offsets from the centre of their group, and the half-width of the
#: group's window free of the distributed load (0.8 m beyond the outer axles), m.
_AXLE_OFFSETS = LM71_AXLE_SPACING * np.array([-1.5, -0.5, 0.5, 1.5])
_WINDOW = 2 * LM71_AXLE_SPACING


def _influence_integral(a: float, b: float, L: float, EI: float) -> tuple[float, float]:
    """∫ₐᵇ of the mid-span deflection (m²/N) and moment (m²) influence lines, 0 ≤ a ≤ b ≤ L.

    On the left half, with s the distance to the support, the antiderivatives are
    ``(3L² s²/2 − s⁴)/(48 EI)`` and ``s²/4``; the right half by symmetry.
    """
    c = L / 2

    def left(s):  # ∫₀ˢ on the left half
        return (1.5 * L**2 * s**2 - s**4) / (48 * EI), s**2 / 4

    w = m = 0.0
    if a < c:  # the part on the left half
        (w1, m1), (w0, m0) = left(min(b, c)), left(a)
        w, m = w1 - w0, m1 - m0
    if b > c:  # the part on the right half, s = L − x
        (w1, m1), (w0, m0) = left(L - max(a, c)), left(L - b)
        w, m = w + w1 - w0, m + m1 - m0
    return w, m


def _lm71_at(shift: float, L: float, EI: float) -> tuple[float, float]:
    """Mid-span deflection (m) and moment (N·m) of LM71 with its axle group centred at
    ``L/2 + shift``: the four axles (those on the span) and 80 kN/m on the span outside
    the group's window."""
    centre = L / 2 + shift
    w_p, m_p = _influence(centre + _AXLE_OFFSETS, L, EI)
    w = LM71_AXLE_LOAD * float(w_p.sum())
    m = LM71_AXLE_LOAD * float(m_p.sum())
    for a, b in ((0.0, centre - _WINDOW), (centre + _WINDOW, L)):
        a, b = max(a, 0.0), min(b, L)
        if b > a:
            wq, mq = _influence_integral(a, b, L, EI)
            w += LM71_DISTRIBUTED_LOAD * wq
            m += LM71_DISTRIBUTED_LOAD * mq
    return w, m


def _lm71_maxima(L: float, EI: float) -> tuple[float, float]:
    """The largest mid-span deflection and moment of LM71 over every position of its axles.

    Centring the axles is not the worst place: the distributed load stops 0.8 m beyond
    the outer axles, so shifting the group uncovers part of the peak of the influence
    lines to the distributed load, while (for the moment) the axles' share stays the same
    until one passes mid-span. By symmetry shifts ``δ ≥ 0`` suffice, up to the window
    leaving the span. Between the shifts where an axle or a window edge crosses a
    support or mid-span both effects are polynomials of degree ≤ 4 in δ (cubic influence
    line, integrated once): on each such piece the polynomial is fitted exactly at 9
    Chebyshev points and its stationary points are evaluated with the ends — the exact
    maxima, to rounding.
    """
    c = L / 2
    features = np.concatenate([_AXLE_OFFSETS, [-_WINDOW, _WINDOW]])
    kinks = {x - c - f for x in (0.0, c, L) for f in features}
    hi = c + _WINDOW
    cuts = np.unique(np.clip(np.array(sorted(kinks | {0.0, hi})), 0.0, hi))
    candidates = set(cuts.tolist())
    k = np.arange(9)
    for lo, up in zip(cuts[:-1], cuts[1:]):
        if up - lo < 1e-12:
            continue
        nodes = lo + (up - lo) * (1 - np.cos(np.pi * (k + 0.5) / 9)) / 2
        at_nodes = np.array([_lm71_at(d, L, EI) for d in nodes])  # (9, 2): deflection, moment
        for values in at_nodes.T:
            poly = np.polynomial.Polynomial.fit(nodes, values, 4)
            for r in poly.deriv().roots():
                if abs(r.imag) < 1e-9 and lo < r.real < up:
                    candidates.add(float(r.real))
    effects = np.array([_lm71_at(d, L, EI) for d in sorted(candidates)])
    return float(effects[:, 0].max()), float(effects[:, 1].max())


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
        last axle's exit, and every placement with an axle at mid-span. The moment's
        maximum is exact (the moment is piecewise linear in the train's position, its
        peaks with an axle at mid-span); the deflection's is that of the grid, whose
        relative error is of order ``(step / L)²`` (its peak need not have an axle there).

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
