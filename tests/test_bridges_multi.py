"""Multi-span beams, modal bridges and modal damping: closed forms, exact identities, bad input."""

import numpy as np
import pytest
from scipy.optimize import brentq

import vbi
from vbi import (
    Beam,
    Irregularity,
    ModalBridge,
    ModalDamping,
    MultiSpanBeam,
    Problem,
    Rayleigh,
    etdm,
    paper_problem,
    simulate,
)

EI, MU = 2.658069e12, 6067.0  # the paper's deck, N·m² and kg/m
C_PAPER = paper_problem("conventional")


def crossing(bridge, dt=0.02, **kw):
    """The paper's conventional coach over ``bridge`` at the paper's speed and contact stiffness."""
    return Problem(C_PAPER.vehicle, bridge, C_PAPER.speed, C_PAPER.contact_stiffness, dt, **kw)


def profile(seed=0, n=200):
    """A smooth deterministic profile (m) built here, independent of vbi.Irregularity."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(0.05, 3.0, n)
    phase = rng.uniform(0, 2 * np.pi, n)
    amp = np.sqrt(2 * 4e-5 / n) / (1 + k)
    return lambda x: (amp * np.cos(k * np.asarray(x)[..., None] + phase)).sum(-1)


def uniform_load_points(start, length, n_elements, w):
    """A uniform load w (N/m) as point loads at 3 Gauss points per element: exact consistent loads."""
    gx, gw = np.polynomial.legendre.leggauss(3)
    le = length / n_elements
    left = start + le * np.arange(n_elements)
    x = (left[:, None] + le * (gx + 1) / 2).ravel()
    return x, np.tile(w * gw * le / 2, n_elements)


# --------------------------------------------------------------------------- frequencies
def test_chain_has_each_spans_closed_form_frequencies():
    # 50 Hermite elements per span resolve f1–f3 of a span to 8.8e-7 (the paper's mesh)
    chain = MultiSpanBeam([30.0, 40.0, 25.0], EI, [MU, 1.2 * MU, MU], n_elements_per_span=50)
    exact = chain.closed_form_frequencies(3)
    for k in range(3):
        fe = chain.frequencies[chain.mode_spans == k][:3]
        np.testing.assert_allclose(fe, exact[k], rtol=1e-6)
    assert np.all(np.diff(chain.frequencies) >= 0)
    # each mode lives on its span only
    x = np.linspace(-5.0, 100.0, 2101)
    phi = chain.modal_values(x)
    for k in range(3):
        start, end = chain.supports[k], chain.supports[k + 1]
        off = (x < start) | (x > end)
        assert not phi[np.ix_(off, chain.mode_spans == k)].any()
    assert not phi[(x < 0) | (x > 95.0)].any()  # rigid ground off the deck


def test_two_equal_continuous_spans_f1_single_span_f2_clamped_pinned():
    L = 40.0
    beam = MultiSpanBeam([L, L], EI, MU, continuous=True, n_elements_per_span=30)
    f_single = np.pi / (2 * L**2) * np.sqrt(EI / MU)
    lam = brentq(lambda s: np.tan(s) - np.tanh(s), 3.5, 4.5)  # clamped–pinned: tan λ = tanh λ
    assert lam == pytest.approx(3.9266, abs=5e-5)
    f2 = lam**2 / (2 * np.pi * L**2) * np.sqrt(EI / MU)
    # 30 elements per span: FE error 8e-8 (f1) and 2e-7 (f2), measured
    assert beam.frequencies[0] == pytest.approx(f_single, rel=1e-6)
    assert beam.frequencies[1] == pytest.approx(f2, rel=1e-6)
    assert beam.mode_spans is None


@pytest.mark.parametrize("continuous", [False, True])
def test_one_span_multispan_beam_is_the_beam(continuous):
    one = MultiSpanBeam([35.0], EI, MU, continuous=continuous, n_elements_per_span=12)
    beam = Beam(35.0, EI, MU, n_elements=12)
    # node coordinates may differ by an ulp; eigh resolves the low modes of this stiff
    # pencil to about eps·(ω_max/ω_1)² = 6e-12, hence 1e-10
    np.testing.assert_allclose(one.frequencies, beam.frequencies, rtol=1e-10)
    x = np.linspace(0, 35, 71)
    np.testing.assert_allclose(np.abs(one.modal_values(x)), np.abs(beam.modal_values(x)),
                               rtol=0, atol=1e-10 * np.abs(beam.modal_values(x)).max())


def test_modes_are_mass_normalised_on_every_layout():
    for bridge in (MultiSpanBeam([20.0, 30.0], EI, MU, n_elements_per_span=8),
                   MultiSpanBeam([20.0, 30.0, 20.0], [EI, 2 * EI, EI], MU, continuous=True,
                                 n_elements_per_span=[6, 8, 6])):
        phi = bridge.modes.shapes
        np.testing.assert_allclose(phi.T @ bridge.M @ phi, np.eye(bridge.n_dof), atol=1e-9)
        np.testing.assert_allclose(phi.T @ bridge.K @ phi, np.diag(bridge.modes.omega**2),
                                   atol=1e-9 * bridge.modes.omega.max() ** 2)


# --------------------------------------------------------------------------- statics
def test_static_deflections_match_beam_tables():
    # Hermite elements with consistent loads are exact at the nodes: tables to round-off
    P, w, L = 1.0e5, 2.0e4, 40.0
    two = MultiSpanBeam([L, L], EI, MU, continuous=True, n_elements_per_span=10)
    # point load at mid-span of span 1: 23 P L³/(1536 EI) under the load
    assert two.static_deflection(L / 2, P, L / 2)[0] == pytest.approx(
        -23 * P * L**3 / (1536 * EI), rel=1e-10)
    # uniform load on both spans: each span is a propped cantilever, w L⁴/(192 EI) at mid-span
    xl, loads = uniform_load_points(0.0, 2 * L, 20, w)
    mid = two.static_deflection(xl, loads, [L / 2, 3 * L / 2])
    np.testing.assert_allclose(mid, -w * L**4 / (192 * EI), rtol=1e-10)
    # a chain: P L³/(48 EI) and 5 w L⁴/(384 EI) on span 2; span 1 does not move
    chain = MultiSpanBeam([30.0, L], [EI, 0.5 * EI], MU, n_elements_per_span=10)
    x_mid2 = chain.named_points()["span2_midspan"]
    assert x_mid2 == 50.0
    assert chain.static_deflection(x_mid2, P, x_mid2)[0] == pytest.approx(
        -P * L**3 / (48 * 0.5 * EI), rel=1e-10)
    xl, loads = uniform_load_points(30.0, L, 10, w)
    d = chain.static_deflection(xl, loads, [15.0, x_mid2])
    assert d[0] == 0.0
    assert d[1] == pytest.approx(-5 * w * L**4 / (384 * 0.5 * EI), rel=1e-10)


# --------------------------------------------------------------------------- crossings
def test_a_chain_crossing_is_the_spans_crossed_one_after_another():
    """Uncoupled spans: two exact statements about a chain crossing.

    (a) Until the front axle passes the first pier, no load reaches span 2, whose modes
        vanish on span 1; the chain is then the vehicle on span 1 alone, so vehicle,
        contact forces and span-1 deflection equal the single-span crossing (to
        round-off: the chain only sums the same modes in another order), and span 2
        stays exactly at rest.
    (b) Over the whole crossing, each span responds to the wheel loads on it alone: the
        chain's span-k deflection equals span k as a separate beam under the chain's
        wheel loads −(G + F_i) at x_i, integrated by Newmark mode by mode and on its full
        FE matrices (algebraically the same recursion).
    """
    L1, L2, n_el = 30.0, 25.0, 20
    chain = MultiSpanBeam([L1, L2], EI, MU, n_elements_per_span=n_el)
    spans = [Beam(L1, EI, MU, n_elements=n_el), Beam(L2, EI, MU, n_elements=n_el)]
    p_chain = crossing(chain, dt=0.01)
    p_single = crossing(spans[0], dt=0.01, duration=p_chain.duration)
    r = profile(1)
    names = ["body_bounce", "body_bounce_acc", "body_pitch", "Zw1_acc", "contact_force"]
    res = simulate(p_chain, r, solver="direct", outputs=names + ["span1_midspan", "span2_midspan"])
    ref = simulate(p_single, r, solver="direct", outputs=names + ["bridge_midspan"])
    before = int(np.argmax(p_chain.axle_positions[:, 0] > L1))  # first step on span 2
    assert 100 < before < p_chain.n_steps
    for a, b in [(n, n) for n in names] + [("span1_midspan", "bridge_midspan")]:
        scale = np.abs(ref[b]).max()
        assert np.abs(res[a][:before] - ref[b][:before]).max() <= 1e-12 * scale, a
    assert not res["span2_midspan"][:before].any()
    # the comparison window is tight: once on span 2 the coach feels it
    gap = np.abs(res["Zw1_acc"][before:] - ref["Zw1_acc"][before:]).max()
    assert gap > 1e-3 * np.abs(ref["Zw1_acc"]).max()

    # (b) each span alone under the chain's wheel loads
    G = p_chain.vehicle.axle_loads
    load = -(G + res["contact_force"])  # (n + 1, n_axles), downward
    load[0] = 0.0  # zero state at t_0: loads act from t_1 (F_0 = 0, the model's start)
    for k, (beam, name) in enumerate(zip(spans, ["span1_midspan", "span2_midspan"])):
        N = beam.shape_matrix(p_chain.axle_positions - chain.span_starts[k])  # (n+1, na, n_dof)
        f = np.einsum("jad,ja->jd", N, load)
        mid = beam.shape_matrix(beam.length / 2)
        scale = np.abs(res[name]).max()
        # mode by mode, with the span's own modes: round-off only
        omega, phi = beam.modes.omega, beam.modes.shapes
        q, _, _ = vbi.Newmark(np.ones_like(omega), np.zeros_like(omega), omega**2, p_chain.dt).run(f @ phi)
        assert np.abs(q @ (mid @ phi) - res[name]).max() <= 1e-11 * scale, name
        # on the full FE matrices: per-step round-off eps·cond(K̂) accumulates over the n
        # steps of an undamped recursion; allow ten times n·eps·cond(K̂) (≈ 6e-8 here)
        Y, _, _ = vbi.Newmark(beam.M, beam.C, beam.K, p_chain.dt).run(f)
        Khat = beam.K + 4 / p_chain.dt**2 * beam.M
        tol = 10 * p_chain.n_steps * np.finfo(float).eps * np.linalg.cond(Khat)
        assert np.abs(mid @ Y.T - res[name]).max() <= tol * scale, name


@pytest.mark.parametrize("damping", [None, Rayleigh.from_ratio(0.02, 3.29, 13.2)])
def test_a_modal_bridge_from_a_beam_reproduces_its_crossing(damping):
    p_beam = paper_problem("conventional", damping=damping)
    modal = ModalBridge.from_bridge(p_beam.bridge)
    assert isinstance(modal, vbi.Bridge) and modal.modes.shapes is None
    np.testing.assert_allclose(modal.modes.zeta, p_beam.bridge.modes.zeta, rtol=0, atol=0)
    p_modal = Problem(p_beam.vehicle, modal, p_beam.speed, p_beam.contact_stiffness, p_beam.dt)
    r = profile(2)
    a = simulate(p_beam, r, solver="direct")
    b = simulate(p_modal, r, solver="direct")
    for name in a.names:
        assert np.abs(a[name] - b[name]).max() <= 1e-10 * np.abs(a[name]).max(), name


def test_a_modal_bridge_keeps_named_points_and_fewer_modes():
    chain = MultiSpanBeam([20.0, 30.0], EI, MU, n_elements_per_span=6)
    modal = ModalBridge.from_bridge(chain, n_modes=5, damping=[0.01, 0.02, 0.03, 0.04, 0.05])
    assert modal.named_points() == chain.named_points()
    assert modal.n_modes == 5
    np.testing.assert_array_equal(modal.modes.zeta, [0.01, 0.02, 0.03, 0.04, 0.05])
    x = np.array([[-1.0, 10.0], [33.0, 51.0]])
    np.testing.assert_array_equal(modal.modal_values(x), chain.modal_values(x, 5))
    assert modal.modal_values(x, 2).shape == (2, 2, 2)


def test_closed_form_modes_pass_the_mass_check_and_unnormalised_ones_fail():
    L, EI_, mu = 30.0, 5e10, 2e4
    j = np.arange(1, 6)
    f = j**2 * np.pi / (2 * L**2) * np.sqrt(EI_ / mu)
    unit = lambda x: np.sin(np.outer(x, j) * np.pi / L)  # noqa: E731 — unit amplitude, 1
    normalised = lambda x: np.sqrt(2 / (mu * L)) * unit(x)  # noqa: E731 — 1/√kg
    ok = ModalBridge(L, f, normalised, damping=0.02, mass_per_length=mu)
    np.testing.assert_array_equal(ok.modes.zeta, 0.02)
    with pytest.raises(ValueError, match=r"mode_shapes are not mass-normalised .* ∫ μ φ_1² dx = 300000"):
        ModalBridge(L, f, unit, mass_per_length=mu)
    scaled = ModalBridge(L, f, unit, modal_masses=np.full(5, mu * L / 2), mass_per_length=mu)
    x = np.linspace(0, L, 13)
    np.testing.assert_allclose(scaled.modal_values(x), ok.modal_values(x), rtol=1e-14, atol=1e-20)
    # unit modal masses but not orthogonal: φ_2 = (φ_1 + φ_2,true)/√2
    mix = np.array([[1.0, 1 / np.sqrt(2)], [0.0, 1 / np.sqrt(2)]])
    with pytest.raises(ValueError, match=r"modes 1 and 2 are not orthogonal \(∫ μ φ_1 φ_2 dx = 0.707\)"):
        ModalBridge(L, f[:2], lambda x: normalised(x)[:, :2] @ mix, mass_per_length=mu)


# --------------------------------------------------------------------------- modal damping
def test_modal_damping_free_decay_logarithmic_decrement():
    """Free decay of two modes through the Problem's own modal integrator.

    Successive maxima of e^{−ζωt} cos(ω_d t + φ) are one damped period apart with ratio
    e^{2πζ/√(1−ζ²)} exactly, so δ = ln(u_0/u_k)/k gives ζ = δ/√(4π² + δ²). The discrete
    solution is exactly a damped sinusoid with the poles of Newmark average acceleration,
    the bilinear transform z = (1 + sΔt/2)/(1 − sΔt/2) of s = ω(−ζ + i√(1−ζ²)), whose ratio
    ζ_d = −Re(ln z)/|ln z| = ζ(1 − (ωΔt)²/6 + …). Measured: δ recovers ζ_d to 3e-10 (the
    parabolic peak fit, O((ωΔt)⁴) ≈ 2e-9, allows 1e-8) and ζ to 6.6e-6 ((ωΔt)²/6 at
    ωΔt = 2π/1000, allowed 1e-5).
    """
    zeta = np.linspace(0.01, 0.05, 20)
    beam = Beam(50.0, EI, MU, n_elements=10, damping=ModalDamping(zeta))
    np.testing.assert_array_equal(beam.modes.zeta, zeta)
    omega = beam.modes.omega
    dt = 2 * np.pi / omega[1] / 1000
    p = crossing(beam, dt=dt, n_modes=2)
    integ = p.bridge_integrator
    n = int(round(12 * 2 * np.pi / omega[0] / dt))
    q, _, _ = integ.run(np.zeros((n + 1, 2)), y0=np.ones(2))
    for m in range(2):
        u = q[:, m]
        i = np.flatnonzero((u[1:-1] > u[:-2]) & (u[1:-1] >= u[2:])) + 1
        a, b, c = u[i - 1], u[i], u[i + 1]
        peaks = b + (a - c) ** 2 / (8 * (2 * b - a - c))  # parabola through three samples
        k = 10
        delta = np.log(peaks[0] / peaks[k]) / k
        measured = delta / np.sqrt(4 * np.pi**2 + delta**2)
        s = omega[m] * (-zeta[m] + 1j * np.sqrt(1 - zeta[m] ** 2))
        log_z = np.log((1 + s * dt / 2) / (1 - s * dt / 2))
        assert measured == pytest.approx(-log_z.real / abs(log_z), rel=1e-8)
        assert measured == pytest.approx(zeta[m], rel=1e-5)
    # and the FE damping matrix gives each mode its ratio: Φᵀ C Φ = diag(2 ζ ω)
    phi = beam.modes.shapes
    np.testing.assert_allclose(phi.T @ beam.C @ phi, np.diag(2 * zeta * omega),
                               atol=1e-9 * 2 * zeta[-1] * omega[-1])


@pytest.mark.parametrize("modal", [False, True], ids=["beam", "modal_bridge"])
def test_etdm_with_modal_damping_on_a_continuous_beam_equals_simulate(modal):
    """As tests/test_random.py for the paper: mean = smooth deck, explicit map = simulate.

    Per-mode ratios on all 40 modes of a continuous two-span beam, and on a ModalBridge
    keeping its 8 lowest modes with ratios of its own.
    """
    beam = MultiSpanBeam([40.0, 40.0], EI, MU, continuous=True, n_elements_per_span=10,
                         damping=ModalDamping(np.linspace(0.01, 0.05, 40)))
    if modal:
        beam = ModalBridge.from_bridge(beam, n_modes=8, damping=np.linspace(0.05, 0.01, 8))
    p = crossing(beam)
    outputs = ["span1_midspan", "span2_midspan_acc", "bridge_midspan", "body_bounce",
               "body_bounce_acc", "contact_force"]
    stats = etdm(p, outputs=outputs)
    smooth = simulate(p, None, solver="direct", outputs=outputs)
    sample = Irregularity().sample(1, rng=3)[0]
    rough = simulate(p, sample, solver="direct", outputs=outputs)
    for name in outputs:
        if name == "bridge_midspan":  # the middle pier: a support, at rest
            assert not smooth[name].any() and not stats.std[name].any()
            continue
        scale = np.abs(smooth[name]).max()
        assert np.abs(stats.mean[name] - smooth[name]).max() <= 1e-9 * scale, name
        mapped = stats.explicit_map.response(name, sample)
        assert np.abs(mapped - rough[name]).max() <= 1e-8 * np.abs(rough[name]).max(), name
    # the std is that of the mapped responses of seeded samples, within sampling error
    n = 200
    many = stats.explicit_map.response("span1_midspan", Irregularity().sample(n, rng=11))
    j = int(np.argmax(stats.std["span1_midspan"]))
    sd = stats.std["span1_midspan"][j]
    assert sd > 0 and abs(many[:, j].std(ddof=1) - sd) <= 4 * sd / np.sqrt(2 * (n - 1))


def test_multispan_float_damping_is_rayleigh_at_the_two_lowest_distinct_frequencies():
    chain = MultiSpanBeam([30.0, 30.0], EI, MU, n_elements_per_span=10, damping=0.02)
    f = chain.frequencies
    assert f[1] == pytest.approx(f[0], rel=1e-12)  # equal spans: a double mode
    lowest = np.isclose(f, f[0], rtol=1e-6) | np.isclose(f, 4 * f[0], rtol=1e-3)
    np.testing.assert_allclose(chain.modes.zeta[lowest][:4], 0.02, rtol=1e-9)
    r = chain.rayleigh
    np.testing.assert_allclose(chain.C, r.alpha * chain.M + r.beta * chain.K)


# --------------------------------------------------------------------------- outputs
def test_named_span_points_are_outputs():
    chain = MultiSpanBeam([30.0, 25.0], EI, MU, n_elements_per_span=10)
    p = crossing(chain, dt=0.02)
    assert chain.named_points() == {"bridge_midspan": 27.5, "span1_midspan": 15.0,
                                    "span2_midspan": 42.5}
    res = simulate(p, profile(3), solver="direct",
                   outputs=["span2_midspan", "span2_midspan_vel", "span2_midspan_acc",
                            "bridge@42.5", "bridge@42.5_acc"])
    np.testing.assert_array_equal(res["span2_midspan"], res["bridge@42.5"])
    np.testing.assert_array_equal(res["span2_midspan_acc"], res["bridge@42.5_acc"])
    # average-acceleration Newmark: y_j − y_{j−1} = Δt (ẏ_j + ẏ_{j−1})/2 exactly
    y, v = res["span2_midspan"], res["span2_midspan_vel"]
    np.testing.assert_allclose(np.diff(y), 0.5 * p.dt * (v[1:] + v[:-1]), rtol=0,
                               atol=1e-12 * np.abs(y).max())
    assert np.abs(v).max() * p.dt > 1e-3 * np.abs(y).max()  # a velocity of the deflection's size
    np.testing.assert_allclose(res.bridge_displacement(15.0),
                               simulate(p, profile(3), outputs=["span1_midspan"])["span1_midspan"],
                               rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match=r"unknown output 'span3_midspan'.*'span2_midspan'"):
        simulate(p, None, outputs=["span3_midspan"])


# --------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("kwargs, match", [
    (dict(spans=[30.0, 0.0]), r"spans must all be > 0 m; span 2 has length 0"),
    (dict(spans=[30.0, -5.0, 20.0]), r"spans must all be > 0 m; span 2"),
    (dict(spans=[]), "spans must be a non-empty"),
    (dict(spans=30.0), "spans must be a sequence"),
    (dict(spans=[30.0, np.nan]), "spans must contain only finite numbers"),
    (dict(EI=[EI, EI, EI]), r"EI must be one number \(N\*m\^2\) or one per span \(2 values\), got 3"),
    (dict(EI=-1.0), "EI must be a finite number > 0"),
    (dict(mass_per_length=[MU, 0.0]), "mass_per_length must be > 0"),
    (dict(n_elements_per_span=1), "n_elements_per_span must be an integer >= 2"),
    (dict(n_elements_per_span=[4]), "n_elements_per_span must be an integer >= 2 or one per span"),
    (dict(continuous="yes"), "continuous must be True or False"),
    (dict(damping=-0.01), "damping must be None, a damping ratio >= 0"),
    (dict(damping=ModalDamping([0.02, 0.03])),
     r"damping: ModalDamping gives 2 ratios but the bridge has 16 modes"),
])
def test_bad_multispan_input(kwargs, match):
    args = dict(spans=[30.0, 25.0], EI=EI, mass_per_length=MU, n_elements_per_span=4) | kwargs
    with pytest.raises(ValueError, match=match):
        MultiSpanBeam(**args)


def _sines(n, L=30.0):
    return lambda x: np.sin(np.outer(x, np.arange(1, n + 1)) * np.pi / L)


@pytest.mark.parametrize("kwargs, match", [
    (dict(length=0.0), "length must be a finite number > 0"),
    (dict(frequencies=[]), "frequencies must list at least one mode"),
    (dict(frequencies=[2.0, 1.0, 3.0]), "frequencies must be in ascending order"),
    (dict(frequencies=[0.0, 1.0, 3.0]), "frequencies must all be > 0 Hz"),
    (dict(mode_shapes=np.ones(3)), "mode_shapes must be a callable"),
    (dict(mode_shapes=lambda x: np.ones(3)),
     r"mode_shapes must return shape \(len\(x\), n_modes\) = \(7, 3\)"),
    (dict(mode_shapes=_sines(2)), r"mode_shapes must return shape .* got \(7, 2\)"),
    (dict(mode_shapes=lambda x: np.full((len(x), 3), np.nan)), "mode_shapes returned non-finite"),
    (dict(mode_shapes=lambda x: float(x)), "mode_shapes failed on a float array of 7 positions"),
    (dict(modal_masses=[1.0, 0.0, 2.0]), "modal_masses must all be > 0 kg"),
    (dict(modal_masses=[1.0, 2.0]), r"modal_masses must give one mass per mode \(3 values, kg\)"),
    (dict(mass_per_length=2e4), "mode_shapes are not mass-normalised to mass_per_length"),
    (dict(mass_per_length=-1.0), "mass_per_length must be a finite number > 0"),
    (dict(damping=[0.01, 0.02]), "damping: ModalDamping gives 2 ratios but the bridge has 3 modes"),
    (dict(damping=[0.01, -0.02, 0.0]), "damping: ModalDamping.zeta must hold finite ratios >= 0"),
    (dict(damping="light"), "damping must be None, a damping ratio >= 0"),
    (dict(points={"pier_acc": 3.0}), "points: 'pier_acc' cannot name a deck point"),
    (dict(points={"pier": 31.0}), r"points\['pier'\] must be a position in \[0, 30\] m"),
])
def test_bad_modal_bridge_input(kwargs, match):
    args = dict(length=30.0, frequencies=[1.0, 4.0, 9.0], mode_shapes=_sines(3)) | kwargs
    with pytest.raises(ValueError, match=match):
        ModalBridge(**args)


def test_bad_modal_damping_and_from_bridge_input():
    with pytest.raises(ValueError, match="ModalDamping.zeta must be a finite number >= 0"):
        ModalDamping(-0.1)
    with pytest.raises(ValueError, match="non-empty 1-D"):
        ModalDamping([[0.01, 0.02]])
    with pytest.raises(ValueError, match="non-empty 1-D"):
        ModalDamping([])
    with pytest.raises(ValueError, match="ModalDamping.zeta must be a finite number >= 0"):
        ModalDamping(np.array(np.nan))
    assert ModalDamping(np.array(0.03)) == ModalDamping(0.03)
    with pytest.raises(ValueError, match="ModalDamping gives 3 ratios but the bridge has 20 modes"):
        Beam(30.0, EI, MU, n_elements=10, damping=ModalDamping([0.01, 0.02, 0.03]))
    beam = Beam(30.0, EI, MU, n_elements=4)
    with pytest.raises(ValueError, match="n_modes must be <= 8"):
        ModalBridge.from_bridge(beam, n_modes=9)
    with pytest.raises(ValueError, match="n_modes must be <= 8"):
        beam.modal_values(10.0, n_modes=9)
    with pytest.raises(ValueError, match="bridge must be a vbi.Bridge"):
        ModalBridge.from_bridge("beam")


def test_inputs_are_not_mutated_and_models_are_immutable():
    spans, EIs, zeta = [30.0, 25.0], np.array([EI, 2 * EI]), np.full(16, 0.02)
    b = MultiSpanBeam(spans, EIs, MU, n_elements_per_span=4, damping=ModalDamping(zeta))
    zeta[:] = 0.5
    EIs[:] = 1.0
    assert spans == [30.0, 25.0]
    np.testing.assert_array_equal(b.modes.zeta, 0.02)
    assert b.EI.tolist() == [EI, 2 * EI]
    with pytest.raises(AttributeError, match="MultiSpanBeam is immutable"):
        b.spans = [1.0]
    with pytest.raises(ValueError, match="read-only"):
        b.modes.omega[0] = 1.0
    masses = np.full(3, 2.0)
    m = ModalBridge(30.0, [1.0, 4.0, 9.0], _sines(3), modal_masses=masses)
    assert masses.tolist() == [2.0, 2.0, 2.0]
    with pytest.raises(AttributeError, match="ModalBridge is immutable"):
        m.length = 40.0
    d = ModalDamping(0.02)
    with pytest.raises(AttributeError):
        d.zeta = 0.03
