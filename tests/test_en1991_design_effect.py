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


def _lm71_by_quadrature(shift, L, EI):
    """Mid-span effects of LM71 with its axle group centred at L/2 + shift, from the general
    Euler–Bernoulli influence line (Macaulay) and numerical quadrature of the distributed part."""
    centre = L / 2 + shift
    axles = [centre + o for o in (-2.4, -0.8, 0.8, 2.4) if 0 <= centre + o <= L]
    w = sum(LM71_AXLE_LOAD * _deflection_at(L / 2, x, L, EI) for x in axles)
    m = sum(LM71_AXLE_LOAD * min(x, L - x) / 2 for x in axles)
    for lo, hi in ((0.0, centre - 3.2), (centre + 3.2, L)):
        lo, hi = max(lo, 0.0), min(hi, L)
        if hi > lo:
            w += LM71_DISTRIBUTED_LOAD * quad(lambda x: _deflection_at(L / 2, x, L, EI), lo, hi,
                                              points=[L / 2] if lo < L / 2 < hi else None)[0]
            m += LM71_DISTRIBUTED_LOAD * quad(lambda x: min(x, L - x) / 2, lo, hi,
                                              points=[L / 2] if lo < L / 2 < hi else None)[0]
    return w, m


@pytest.mark.parametrize("L", [3.0, 5.0, 6.4, 10.0, 20.0, 45.0])
def test_lm71_is_the_worst_position_of_a_brute_force_scan(L):
    """Every position of the group on a 1 cm grid (both signs of the shift), by quadrature of
    the general influence line: no position exceeds the module's maximum, and the best grid
    position is within the grid's reach of it (measured: 6e-6 of the moment at worst)."""
    EI = 3.0e10
    e = en1991.lm71_midspan_effects(L, EI)
    shifts = np.arange(-L / 2 - 3.3, L / 2 + 3.3, 0.01)
    scan = np.array([_lm71_by_quadrature(d, L, EI) for d in shifts])
    assert scan[:, 0].max() <= e.deflection * (1 + 1e-12) and scan[:, 1].max() <= e.moment * (1 + 1e-12)
    assert scan[:, 0].max() == pytest.approx(e.deflection, rel=1e-4)
    assert scan[:, 1].max() == pytest.approx(e.moment, rel=1e-4)


def test_lm71_on_20_m_by_hand():
    """The worst moment has an axle at mid-span (group shifted 0.8 m): axles at s = 8.4, 10,
    8.4, 6.8 m from the nearer support, 80 kN/m on [0, 7.6] and [14, 20] m:
    M = 250 kN · 33.6/2 m + 80 kN/m · (7.6²/4 + 6²/4) m² = 6.0752 MN·m — not the centred
    group's 6.0496 MN·m."""
    e = en1991.lm71_midspan_effects(20.0, 1.0e11)
    assert e.moment == pytest.approx(250e3 * 33.6 / 2 + 80e3 * (7.6**2 / 4 + 6.0**2 / 4), rel=1e-12)
    assert e.moment == pytest.approx(_lm71_by_quadrature(0.8, 20.0, 1.0e11)[1], rel=1e-10)
    assert e.deflection >= _lm71_by_quadrature(0.0, 20.0, 1.0e11)[0] * (1 - 1e-12)


def test_lm71_on_a_long_span_tends_to_the_distributed_load():
    """For L ≫ 6.4 m the axles replace 512 kN of the 80 kN/m by 1000 kN near mid-span: the
    moment exceeds qL²/8 by about (1000 − 512) kN · L/4 − O(1)."""
    L, EI = 100.0, 1.0e12
    e = en1991.lm71_midspan_effects(L, EI)
    q = LM71_DISTRIBUTED_LOAD
    excess = e.moment - q * L**2 / 8
    assert 0.95 * (1000e3 - 512e3) * L / 4 < excess < (1000e3 - 512e3) * L / 4
    assert e.deflection > 5 * q * L**4 / (384 * EI)


def test_lm71_axles_against_the_fe_beam_static_solve():
    """The influence line itself against the FE beam's static solve (Hermite elements with
    consistent loads give exact nodal deflections of an Euler–Bernoulli beam)."""
    L, EI = 16.0, 2.0e10
    beam = vbi.Beam(L, EI, 1.0e4, n_elements=20)
    axles = L / 2 + 0.3 + np.array([-2.4, -0.8, 0.8, 2.4])
    w_fe = -beam.static_deflection(axles, np.full(4, LM71_AXLE_LOAD), [L / 2])[0]
    w_axles = sum(LM71_AXLE_LOAD * _deflection_at(L / 2, x, L, EI) for x in axles)
    assert w_fe == pytest.approx(w_axles, rel=1e-10)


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


def test_standard_maintenance_takes_the_whole_phi_irregularity():
    pytest.importorskip("xarray")
    L, F1, MU = 20.0, 4.5, 2.0e4
    EI = (2 * L**2 * F1 / np.pi) ** 2 * MU
    beam = vbi.Beam(L, EI, MU, n_elements=10, damping=vbi.ModalDamping(0.01))
    kw = dict(trains=[vbi.hslm(1)], speeds=[85.0], v_max=350 / 3.6)
    careful = en1991.dynamic_check(beam, maintenance="careful", **kw)
    standard = en1991.dynamic_check(beam, maintenance="standard", **kw)
    phi_pp = standard.attrs["phi_irregularity"]
    gap = float(standard["design_factor"][0] - careful["design_factor"][0])
    assert gap == pytest.approx(phi_pp / 2, rel=1e-12)
    assert standard.attrs["irregularity_allowance"] == "phi''"
    assert standard["design_factor"].attrs["long_name"].startswith("1 + max phi'dyn + phi'' (")
    assert "+ φ″)" in en1991.check_summary(standard) and "+ φ″/2)" in en1991.check_summary(careful)
