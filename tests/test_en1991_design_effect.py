"""EN 1991-2 6.4.6.5(3): LM71's and a train's static mid-span effects, Annex C's φ″, and the
comparison in dynamic_check.

The closed forms are checked against independent computations: the FE beam's static
solve (vbi.Beam, Hermite elements: exact nodal deflections under nodal loads) and a
numerical quadrature of the general Euler–Bernoulli influence line for the distributed part.
"""

import math

import numpy as np
import pytest
from scipy.integrate import quad

import vbi
from vbi import en1991
from vbi.en1991.design_effect import LM71_AXLE_LOAD, LM71_DISTRIBUTED_LOAD


def _deflection_at(a, x, L, EI):
    """Deflection at a of a simply supported beam under a unit load at x (Macaulay)."""
    b_load = L - x
    if a <= x:
        return b_load * a * (L**2 - b_load**2 - a**2) / (6 * EI * L)
    return _deflection_at(L - a, L - x, L, EI)


@pytest.mark.parametrize("L", [5.0, 6.4, 20.0, 45.0])
def test_lm71_against_quadrature_of_the_general_influence_line(L):
    EI = 3.0e10
    e = en1991.lm71_midspan_effects(L, EI)
    c = L / 2
    axles = [c + s for s in (-2.4, -0.8, 0.8, 2.4) if 0 <= c + s <= L]
    w = sum(LM71_AXLE_LOAD * _deflection_at(c, x, L, EI) for x in axles)
    m = sum(LM71_AXLE_LOAD * min(x, L - x) / 2 for x in axles)
    a = max(c - 3.2, 0.0)
    if a > 0:
        for lo, hi in ((0.0, a), (L - a, L)):
            w += LM71_DISTRIBUTED_LOAD * quad(lambda x: _deflection_at(c, x, L, EI), lo, hi)[0]
            m += LM71_DISTRIBUTED_LOAD * quad(lambda x: min(x, L - x) / 2, lo, hi)[0]
    assert e.deflection == pytest.approx(w, rel=1e-12)
    assert e.moment == pytest.approx(m, rel=1e-12)


def test_lm71_on_a_long_span_tends_to_the_distributed_load():
    """For L ≫ 6.4 m the four axles replace 512 kN of the 80 kN/m by 1000 kN near mid-span:
    M = qL²/8 + (1000 − 512)·L/4·(1 − O(1/L)) exactly: check the closed form difference."""
    L, EI = 100.0, 1.0e12
    e = en1991.lm71_midspan_effects(L, EI)
    q = LM71_DISTRIBUTED_LOAD
    central_q = q * (3.2 * L / 2 - 3.2**2 / 2) * 2 / 2  # ∫ over |x − L/2| ≤ 3.2 of (L/2 − |x − L/2|)/2
    central_p = LM71_AXLE_LOAD * 2 * ((L / 2 - 0.8) + (L / 2 - 2.4)) / 2
    assert e.moment == pytest.approx(q * L**2 / 8 - central_q + central_p, rel=1e-12)
    assert e.deflection > 5 * q * L**4 / (384 * EI)


def test_lm71_axles_against_the_fe_beam_static_solve():
    """The FE beam's static solve (Hermite elements with consistent loads give exact nodal
    deflections of an Euler–Bernoulli beam): the four LM71 axles at mid-span."""
    L, EI = 16.0, 2.0e10
    beam = vbi.Beam(L, EI, 1.0e4, n_elements=20)
    axles = L / 2 + np.array([-2.4, -0.8, 0.8, 2.4])
    w_fe = -beam.static_deflection(axles, np.full(4, LM71_AXLE_LOAD), [L / 2])[0]
    w_axles = sum(LM71_AXLE_LOAD * _deflection_at(L / 2, x, L, EI) for x in axles)
    assert w_fe == pytest.approx(w_axles, rel=1e-10)
    # and the closed form of the module with the distributed part (a = L/2 − 3.2 m) removed
    a = L / 2 - 3.2
    w_q = LM71_DISTRIBUTED_LOAD * 2 * (1.5 * L**2 * a**2 - a**4) / (48 * EI)
    assert en1991.lm71_midspan_effects(L, EI).deflection - w_q == pytest.approx(w_fe, rel=1e-10)


def test_alpha_scales_and_is_checked():
    base = en1991.lm71_midspan_effects(20.0, 1e11)
    e = en1991.lm71_midspan_effects(20.0, 1e11, alpha=1.33)
    assert e.moment == pytest.approx(1.33 * base.moment, rel=1e-15)
    with pytest.raises(ValueError, match=r"alpha.*6\.3\.2\(3\)"):
        en1991.lm71_midspan_effects(20.0, 1e11, alpha=1.2)
    with pytest.raises(ValueError, match="span"):
        en1991.lm71_midspan_effects(-1.0, 1e11)


def test_static_train_effects_single_axle_and_pair():
    L, EI = 20.0, 1.0e11
    one = vbi.MovingLoads([0.0], [1.0e5], name="one")
    e = en1991.static_midspan_effects(one, L, EI)
    assert e.moment == pytest.approx(1.0e5 * L / 4, rel=1e-12)
    assert e.deflection == pytest.approx(1.0e5 * L**3 / (48 * EI), rel=1e-12)
    # two equal axles 4 m apart: the largest mid-span moment has one axle at mid-span
    pair = vbi.MovingLoads([0.0, 4.0], [1.0e5, 1.0e5], name="pair")
    assert en1991.static_midspan_effects(pair, L, EI).moment == pytest.approx(1.0e5 * (10 + 6) / 2, rel=1e-12)


def test_static_train_effects_below_lm71_for_hslm():
    """HSLM trains (≤ 210 kN axles) load a 20 m span less than LM71 statically."""
    L, EI = 20.0, 1.0e11
    lm = en1991.lm71_midspan_effects(L, EI)
    for k in (1, 5, 10):
        e = en1991.static_midspan_effects(vbi.hslm(k), L, EI)
        assert 0.2 * lm.moment < e.moment < lm.moment


def test_phi_irregularity_annex_c():
    # by hand: L_Φ = 20 m, n₀ = 4.5 Hz: [56 e^-4 + 50 (90/80 − 1) e^-1] / 100
    expected = (56 * math.exp(-4) + 50 * (20 * 4.5 / 80 - 1) * math.exp(-1)) / 100
    assert en1991.phi_irregularity(20.0, 4.5, 100.0) == pytest.approx(expected, rel=1e-15)
    # the speed factor v/22 below 22 m/s, and φ″ ≥ 0 (a long, low-frequency span)
    assert en1991.phi_irregularity(20.0, 4.5, 11.0) == pytest.approx(expected / 2, rel=1e-15)
    assert en1991.phi_irregularity(100.0, 0.5, 100.0) == 0.0
    with pytest.raises(ValueError, match="first_frequency"):
        en1991.phi_irregularity(20.0, 0.0, 100.0)


def test_dynamic_check_compares_with_lm71():
    pytest.importorskip("xarray")
    L, F1, MU = 20.0, 4.5, 2.0e4
    EI = (2 * L**2 * F1 / np.pi) ** 2 * MU
    beam = vbi.Beam(L, EI, MU, n_elements=10, damping=vbi.ModalDamping(0.01))
    ds = en1991.dynamic_check(beam, trains=[vbi.hslm(1), vbi.hslm(10)], speeds=np.linspace(80.0, 90.0, 3),
                              v_max=350 / 3.6)
    at = ds.attrs
    lm = en1991.lm71_midspan_effects(L, EI)
    phi_pp = en1991.phi_irregularity(L, F1, 350 / 3.6)
    assert at["lm71_midspan_moment"] == lm.moment and at["phi_irregularity"] == pytest.approx(phi_pp)
    for name in ("HSLM-A1", "HSLM-A10"):
        row = ds.sel(train=name)
        factor = 1 + float(row["phi_dyn"].max()) + phi_pp / 2
        assert float(row["design_factor"]) == pytest.approx(factor, rel=1e-12)
        static = en1991.static_midspan_effects(vbi.hslm(int(name[6:])), L, EI).moment
        assert float(row["design_moment_ratio"]) == pytest.approx(factor * static / (at["Phi"] * lm.moment))
    ratio = ds["design_moment_ratio"].values
    governing = str(ds["train"].values[ratio.argmax()]) if ratio.max() > 1 else "LM71"
    assert at["design_effect_governing"] == governing
    assert "6.4.6.5(3)" in en1991.check_summary(ds)
    with pytest.raises(ValueError, match="alpha"):
        en1991.dynamic_check(beam, trains=[vbi.hslm(1)], speeds=[80.0], v_max=97.0, alpha=2.0)
