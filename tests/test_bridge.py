"""The FE beam against closed forms: frequencies, statics, and Frýba's moving force."""

import numpy as np
import pytest

from vbi import PAPER, Beam, Newmark, Rayleigh


@pytest.fixture(scope="module")
def paper_beam():
    b = PAPER.group("bridge")
    return Beam(b["L"], b["EI"], b["rho_A"], n_elements=50)


def test_first_three_frequencies_match_closed_form(paper_beam):
    fe = paper_beam.frequencies[:3]
    exact = paper_beam.closed_form_frequencies(3)
    np.testing.assert_allclose(fe, exact, rtol=1e-6)
    assert exact[0] == pytest.approx(3.2879, abs=1e-4)  # the model-spec's 3.29 Hz


def test_midspan_static_deflection_matches_pl3_48ei(paper_beam):
    P = 1.0e5
    w = paper_beam.static_deflection(50.0, P, 50.0)
    assert w[0] == pytest.approx(-P * 100.0**3 / (48 * paper_beam.EI), rel=1e-12)


def test_shape_functions_reproduce_a_cubic_and_vanish_off_span(paper_beam):
    # a deflection shape that is cubic within each element is interpolated exactly
    x = np.linspace(0, 100, 1001)
    nodes = paper_beam.nodes
    w = np.sin(np.pi * nodes / 100)
    th = np.pi / 100 * np.cos(np.pi * nodes / 100)
    full = np.ravel(np.column_stack([w, th]))
    Y = full[paper_beam.free_dofs]
    N = paper_beam.shape_matrix(x)
    np.testing.assert_allclose(N @ Y, np.sin(np.pi * x / 100), atol=2e-7)
    assert not paper_beam.shape_matrix(np.array([-3.0, 100.5])).any()


def test_modes_are_mass_normalised(paper_beam):
    phi = paper_beam.modes.shapes
    np.testing.assert_allclose(phi.T @ paper_beam.M @ phi, np.eye(paper_beam.n_dof), atol=1e-9)


def test_rayleigh_damping_hits_the_requested_ratio():
    b = Beam(100.0, 2.658069e12, 6067.0, n_elements=20, damping=0.02)
    np.testing.assert_allclose(b.modes.zeta[:2], 0.02, rtol=1e-3)
    r = Rayleigh.from_ratio(0.05, 1.0, 10.0)
    np.testing.assert_allclose(r.ratio(2 * np.pi * np.array([1.0, 10.0])), 0.05)


def fryba_midspan(P, beam, v, t, n_terms=200):
    """Frýba's series: mid-span deflection (downward positive) under a moving force P."""
    L, EI = beam.length, beam.EI
    omega = np.pi * v / L
    w1 = np.pi**2 / L**2 * np.sqrt(EI / beam.mass_per_length)
    alpha = omega / w1
    v0 = 2 * P * L**3 / (np.pi**4 * EI)
    w = np.zeros_like(t)
    for j in range(1, n_terms + 1):
        wj = j**2 * w1
        if abs(j - alpha) < 1e-9:  # resonance of the first term: the limit α → j
            term = (np.sin(j * omega * t) - j * omega * t * np.cos(j * omega * t)) / (2 * j**4)
        else:
            term = (np.sin(j * omega * t) - alpha / j * np.sin(wj * t)) / (j**2 * (j**2 - alpha**2))
        w += term * np.sin(j * np.pi / 2)
    return v0 * w


@pytest.mark.parametrize("alpha", [0.3, 0.62, 1.0])
def test_moving_force_matches_fryba(paper_beam, alpha):
    beam, P = paper_beam, 1.0e5
    w1 = beam.closed_form_frequencies(1)[0] * 2 * np.pi
    v = alpha * w1 * beam.length / np.pi
    T = beam.length / v
    n = 2000
    t = np.linspace(0.0, T, n + 1)
    f = -P * beam.shape_matrix(v * t)  # the force acts downward
    Y, _, _ = Newmark(beam.M, beam.C, beam.K, T / n).run(f)
    fe = -(beam.shape_matrix(50.0) @ Y.T)
    series = fryba_midspan(P, beam, v, t)
    peak = series.max()
    assert abs(fe.max() - peak) < 0.01 * peak
    np.testing.assert_allclose(fe, series, atol=0.01 * peak)
    static = P * beam.length**3 / (48 * beam.EI)
    if alpha == 0.62:
        assert peak / static == pytest.approx(1.73, abs=0.02)  # Frýba's maximal dynamic factor


@pytest.mark.parametrize("kwargs, match", [
    (dict(length=-1.0, EI=1.0, mass_per_length=1.0), "length must be a finite number > 0"),
    (dict(length=1.0, EI=np.nan, mass_per_length=1.0), "EI must be a finite number > 0"),
    (dict(length=1.0, EI=1.0, mass_per_length=0.0), "mass_per_length must be"),
    (dict(length=1.0, EI=1.0, mass_per_length=1.0, n_elements=1), "n_elements must be an integer >= 2"),
    (dict(length=1.0, EI=1.0, mass_per_length=1.0, damping=-0.1), "damping must be"),
])
def test_bad_beam_input(kwargs, match):
    with pytest.raises(ValueError, match=match):
        Beam(**kwargs)
