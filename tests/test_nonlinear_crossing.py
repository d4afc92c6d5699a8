"""Nonlinear crossings: hysteretic suspensions and contact laws, the Newton direct solver,
the dimension-reduced Monte Carlo and the Gaussian linearisation on marching ETDM.

Tolerances: "reproduces the linear result" is 1e-10 of each history's largest magnitude
(the two paths differ only in the order of floating-point operations: measured 1e-14 to
4e-11, the largest for the small conventional body pitch acceleration next to wheel
accelerations 10^3 times larger); "equals the brute-force crossing" is 1e-8 with Newton
tolerance 1e-12 (measured up to 1.5e-9, body acceleration).
"""

import pickle
import warnings

import numpy as np
import pytest

import vbi
from vbi.elements.bouc_wen import flow_n1
from vbi.nonlinear import (
    ContactLaw,
    HystereticElement,
    NewtonConvergenceError,
    NonlinearVehicle,
    ReducedCrossing,
    hysteretic_elements,
    reduced_monte_carlo,
)
from vbi.parameters import PAPER

OUTS = ["bridge_midspan", "body_bounce", "body_bounce_acc", "body_pitch_acc", "contact_force", "Zw1_acc"]


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        yield


def rel(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def samples(n=4, seed=11, scale=1.0):
    s = vbi.Irregularity().sample(n, rng=seed)
    return lambda x: scale * s(x)


# ---------------------------------------------------------------------- models
@pytest.mark.parametrize("model", ["simplified", "conventional"])
def test_element_vectors_rebuild_the_symbolic_stiffness_and_damping(model):
    """Σ k a bᵀ over the six suspension elements is K (and with c, C) of the SymPy model."""
    v = PAPER.group("vehicle")
    veh = vbi.vehicle_model(model)
    nl = vbi.vehicle_model(model, secondary=vbi.BoucWen(), primary=vbi.BoucWen())
    K = np.zeros((10, 10))
    C = np.zeros((10, 10))
    for e in nl.elements:
        kk, cc = (v["K_sz"], v["C_sz"]) if e.name.startswith("secondary") else (v["K_pz"], v["C_pz"])
        assert e.element.stiffness == kk
        K += kk * np.outer(e.force_direction, e.deflection)
        C += cc * np.outer(e.force_direction, e.deflection)
    np.testing.assert_allclose(K, veh.K, rtol=1e-13, atol=1e-9 * np.abs(veh.K).max())
    np.testing.assert_allclose(C, veh.C, rtol=1e-13, atol=1e-9 * np.abs(veh.C).max())
    if model == "simplified":  # deflection from bounce only, moments on the pitch DOF
        front = nl.elements[0]
        assert front.deflection[1] == 0.0 and front.force_direction[1] == -v["l_c"]


def test_linear_part_keeps_alpha_k_and_alpha_one_is_the_linear_vehicle():
    veh = vbi.vehicle_model("conventional")
    bw = vbi.BoucWen(alpha=0.3)
    nl = vbi.vehicle_model("conventional", secondary=bw)
    a = nl.elements[0].force_direction
    assert nl.K[0, 0] == pytest.approx(veh.K[0, 0] - 0.7 * 2 * PAPER["K_sz"].value, rel=1e-14)
    assert np.array_equal(vbi.vehicle_model("conventional", secondary=vbi.BoucWen(alpha=1.0),
                                            primary=vbi.BoucWen(alpha=1.0)).K, veh.K)
    assert nl.linear_vehicle is not None and np.array_equal(nl.linear_vehicle.K, veh.K)
    assert a.shape == (10,)
    with pytest.raises(AttributeError):
        nl.elements = ()
    # the element's stiffness follows the vehicle's parameters
    stiff = vbi.vehicle_model("simplified", {"K_sz": 2.0e5}, secondary=bw)
    assert stiff.elements[0].element.stiffness == 2.0e5 and bw.stiffness == PAPER["K_sz"].value


def test_bad_input():
    with pytest.raises(ValueError, match="contact"):
        vbi.paper_problem("simplified", contact="elastic")
    with pytest.raises(ValueError, match="moving loads"):
        vbi.Problem(vbi.hslm(1), vbi.Beam(20.0, 1e10, 1e4), 20.0, 1e9, 0.05, contact="loss")
    with pytest.raises(ValueError, match="secondary"):
        vbi.vehicle_model("simplified", secondary=0.5)
    with pytest.raises(ValueError, match="alpha"):
        vbi.vehicle_model("simplified", secondary=vbi.BoucWen(alpha=1.5))
    with pytest.raises(ValueError, match="length"):
        vbi.vehicle_model("simplified").with_elements(
            [HystereticElement(vbi.BoucWen(), [1.0, -1.0], [1.0, -1.0])])
    with pytest.raises(ValueError, match="not be zero"):
        HystereticElement(vbi.BoucWen(), np.zeros(10), np.zeros(10))
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    with pytest.raises(ValueError, match="linearization='gaussian'"):
        vbi.etdm(p, outputs=["body_bounce"])
    with pytest.raises(ValueError, match="linearization"):
        vbi.etdm(p, outputs=["body_bounce"], linearization="harmonic")
    with pytest.raises(ValueError, match="contact loss"):
        vbi.etdm(p.replace(contact="loss"), outputs=["body_bounce"], linearization="gaussian")


def test_hertz_constants_and_contact_laws():
    k, G = np.array([2e9, 1e9]), np.array([1.1e5, 5e4])
    law = ContactLaw("hertz", k, G)
    d0 = law.delta0
    np.testing.assert_allclose(law.C_H * d0**1.5, G, rtol=1e-14)  # static load (CL2)
    np.testing.assert_allclose(1.5 * law.C_H * d0**0.5, k, rtol=1e-14)  # linearised stiffness
    F, dF = law.force(np.array([0.0, 0.0]))
    np.testing.assert_allclose(F, 0.0, atol=1e-9 * G.max())
    np.testing.assert_allclose(dF, k, rtol=1e-14)
    F, dF = law.force(-2 * d0)  # wheel in the air: total force zero
    np.testing.assert_allclose(F, -G)
    assert np.all(dF == 0)
    loss = ContactLaw("loss", k, G)
    F, _ = loss.force(np.array([-1e-3, 1e-6]))
    assert F[0] == -G[0] and F[1] == pytest.approx(k[1] * 1e-6)
    with pytest.raises(ValueError, match="axle load"):
        ContactLaw("loss", k, np.array([1.0, 0.0]))


def test_lean_n1_flow_equals_increment():
    rng = np.random.default_rng(3)
    for bw in (vbi.BoucWen(), vbi.BoucWen(beta=0.6, gamma=0.3), vbi.BoucWen(beta=0.2, gamma=0.6, A=1.3),
               vbi.BoucWen(beta=0.5, gamma=-0.3)):
        dy = bw.yield_displacement
        z0 = rng.uniform(-1.2, 1.2, 20000) * dy * (rng.random(20000) > 0.05)
        d0 = rng.normal(0, dy, 20000)
        d1 = d0 + rng.normal(0, dy, 20000) * rng.choice([0, 1e-6, 1e-2, 1, 3], 20000)
        z_ref, s_ref = bw.increment(z0, d0, d1)
        z, s = flow_n1(bw, z0, d0, d1)
        np.testing.assert_allclose(z, z_ref, rtol=0, atol=1e-14 * dy)
        np.testing.assert_allclose(s, s_ref, rtol=0, atol=1e-14)


# ---------------------------------------------------------------------- α = 1 is linear
@pytest.mark.parametrize("model", ["simplified", "conventional"])
def test_alpha_one_and_untriggered_contact_loss_reproduce_the_linear_crossing(model):
    lin = vbi.paper_problem(model, dt=0.05)
    nl = vbi.paper_problem(model, dt=0.05, secondary=vbi.BoucWen(alpha=1.0),
                           primary=vbi.BoucWen(alpha=1.0), contact="loss")
    r = samples(3, scale=0.01)  # 0.08 mm r.m.s.: |F| stays far below G, loss never triggers
    a = vbi.simulate(lin, r, solver="direct", outputs=OUTS)
    # Newton stops at a scaled residual 1e-12 (1e-7 N): the agreement is then round-off
    b = vbi.simulate(nl, r, outputs=OUTS, tol=1e-12)
    assert b.solver == "direct-newton" and b.newton_tol == 1e-12
    assert np.min(b["contact_force"]) > -0.5 * lin.vehicle.axle_loads[0]
    for name in OUTS:
        assert rel(b[name], a[name]) < 1e-10, name


def test_alpha_one_train_reproduces_the_linear_train():
    car = vbi.vehicle_model("simplified")
    nl_car = vbi.vehicle_model("simplified", secondary=vbi.BoucWen(alpha=1.0))
    lin_train, nl_train = vbi.Train.repeat(car, 2, 30.0), vbi.Train.repeat(nl_car, 2, 30.0)
    els = hysteretic_elements(nl_train)
    assert [e.name for e in els] == ["car1.secondary_front", "car1.secondary_rear",
                                     "car2.secondary_front", "car2.secondary_rear"]
    np.testing.assert_array_equal(els[2].deflection[10:], nl_car.elements[0].deflection)
    assert not np.any(els[2].deflection[:10])
    beam = vbi.Beam(40.0, 2.658e12, 6067.0, n_elements=10)
    lin = vbi.Problem(lin_train, beam, 25.0, 2e9, 0.05)
    nl = lin.replace(vehicle=nl_train)
    assert nl.is_nonlinear and not lin.is_nonlinear
    outs = ["bridge_midspan", "car2.Zc_acc", "contact_force"]
    a = vbi.simulate(lin, samples(2), solver="direct", outputs=outs)
    b = vbi.simulate(nl, samples(2), outputs=outs)
    for name in outs:
        assert rel(b[name], a[name]) < 1e-10, name


# ---------------------------------------------------------------------- Newton
def test_newton_failure_names_step_and_time():
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    with pytest.raises(NewtonConvergenceError, match=r"step 1 \(t = 0.05 s\)"):
        vbi.simulate(p, samples(2), max_iterations=1, tol=1e-15)
    with pytest.raises(NewtonConvergenceError, match="did not converge at step"):
        ReducedCrossing(p, ["body_bounce"]).simulate(samples(2), max_iterations=1, tol=1e-15)


def test_hysteretic_crossing_reports_newton_and_element_histories():
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    res = vbi.simulate(p, samples(1))
    assert res.element_names == ("secondary_front", "secondary_rear")
    assert res.newton_iterations[0] == 0 and 1 <= res.newton_iterations.max() <= 10
    assert res.newton_residual <= 1e-10
    bw = p.vehicle.elements[0].element
    # the element force follows (BW1) and z never exceeds z_u = Δ_y
    np.testing.assert_allclose(res.element_force, bw.force(res.element_deflection, res.element_z))
    assert np.max(np.abs(res.element_z)) <= bw.ultimate_z * (1 + 1e-12)
    assert np.max(np.abs(res.element_z)) > 0.5 * bw.ultimate_z  # the element yields


def test_contact_loss_keeps_the_total_force_compressive():
    p = vbi.paper_problem("simplified", dt=0.02, contact="loss")  # unresolved band: wheels jump
    G = p.vehicle.axle_loads[0]
    res = vbi.simulate(p, samples(2), outputs=["contact_force"])
    F = res["contact_force"]
    assert F.min() >= -G * (1 + 1e-12)
    assert np.mean(np.isclose(F, -G, rtol=1e-12)) > 0.01  # some wheels are in the air


def test_second_order_convergence_in_dt():
    """Smooth deterministic deck, a secondary suspension working at z ≈ z_u: differences
    between successive halvings of Δt fall by ~4 (second order; measured 4.6 for the body,
    3.9 for the bridge; first order would give 2)."""
    def profile(x):
        return 0.012 * np.sin(2 * np.pi * x / 30.0) + 0.004 * np.sin(2 * np.pi * x / 11.0)

    out = {}
    for dt in (0.01, 0.005, 0.0025):
        p = vbi.paper_problem("simplified", dt=dt, secondary=vbi.BoucWen(), taper=20.0).replace(duration=4.0)
        res = vbi.simulate(p, profile, outputs=["body_bounce", "bridge_midspan"])
        step = int(round(0.01 / dt))
        out[dt] = (res["body_bounce"][::step], res["bridge_midspan"][::step])
        assert np.max(np.abs(res.element_z)) > 0.95 * p.vehicle.elements[0].element.ultimate_z
    for i in range(2):
        e1 = np.max(np.abs(out[0.01][i] - out[0.005][i]))
        e2 = np.max(np.abs(out[0.005][i] - out[0.0025][i]))
        assert 3.0 < e1 / e2 < 6.0, (i, e1 / e2)


# ---------------------------------------------------------------------- reduced MCS
@pytest.mark.parametrize("case", ["secondary", "both_generalized_alpha", "contact_loss", "hertz"])
def test_reduced_crossing_equals_brute_force_sample_by_sample(case):
    """Newton tolerance 1e-11 in both (the reduced residual's round-off floor is ~1e-12).
    The contact cases run a 30 m/s crossing over a local dip that makes every wheel leave
    the rail briefly (resolved Δt, tapered start): after long flights (bouncing wheels)
    the crossing itself is chaotic — a 1e-13 relative change of r changes the brute-force
    result at O(1) — and no two methods can agree sample by sample there."""
    if case in ("secondary", "both_generalized_alpha"):
        kw = {"secondary": dict(model="simplified", secondary=vbi.BoucWen()),
              "both_generalized_alpha": dict(model="conventional", secondary=vbi.BoucWen(),
                                             primary=vbi.BoucWen(alpha=0.8), rho_inf=0.8)}[case]
        p = vbi.paper_problem(kw.pop("model"), dt=0.05, **kw)
        r = samples(5)
    else:
        contact, depth = ("loss", 4e-3) if case == "contact_loss" else ("hertz", 6e-3)
        p = vbi.paper_problem("simplified", dt=0.005, speed=30.0, taper=10.0, contact=contact,
                              secondary=vbi.BoucWen(alpha=0.2)).replace(duration=2.0)
        base = samples(3)

        def r(x):
            return 0.2 * base(x) - depth * np.exp(-(((x - 30.0) / 0.3) ** 2))
    a = vbi.simulate(p, r, outputs=OUTS, tol=1e-11)
    b = ReducedCrossing(p, OUTS).simulate(r, tol=1e-11)
    if case in ("contact_loss", "hertz"):  # every wheel 1 of every sample flies
        G = p.vehicle.axle_loads[0]
        assert np.all(np.any(a["contact_force"][:, :, 0] <= -G * (1 - 1e-9), axis=1))
    for name in OUTS:
        assert rel(b[name], a[name]) < 1e-8, name
    assert rel(b.element_z, a.element_z) < 1e-8


def test_reduced_with_alpha_one_is_the_explicit_map():
    p1 = vbi.paper_problem("conventional", dt=0.05, secondary=vbi.BoucWen(alpha=1.0))
    lin = vbi.paper_problem("conventional", dt=0.05)
    emap = vbi.explicit_map(lin, OUTS)
    r = samples(3)(lin.axle_positions)
    b = ReducedCrossing(p1, OUTS).simulate(r)
    # the bound is rounding: measured 8.5e-11 (body_pitch_acc) one way, but the explicit map
    # itself moves by 2.9e-10 there between one and two BLAS threads (Δt = 0.05 s does not
    # resolve the pitch acceleration, which amplifies round-off), so it depends on what ran
    # before in the process: 1e-9, three times that
    for name in OUTS:
        assert rel(b[name], emap.response(name, r)) < 1e-9, name


def test_monte_carlo_of_a_nonlinear_problem_equals_reduced_monte_carlo():
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    outs = ["bridge_midspan", "body_bounce_acc", "contact_force"]
    # the same seed and batch size draw the same samples (one random stream per batch)
    mc = vbi.monte_carlo(p, n_samples=40, rng=5, outputs=outs, batch_size=15, progress=False, tol=1e-11)
    rd = reduced_monte_carlo(p, n_samples=40, rng=5, outputs=outs, batch_size=15, tol=1e-11)
    assert rd.method == "reduced_monte_carlo" and rd.info["pseudo_forces_per_step"] == 2
    for name in outs:
        assert rel(rd.std[name][1:], mc.std[name][1:]) < 1e-8, name
        assert rel(rd.mean[name][1:], mc.mean[name][1:]) < 1e-8, name


def test_reduced_monte_carlo_does_not_depend_on_how_batches_are_grouped(monkeypatch):
    """Consecutive batches run as one recursion; one batch per pass gives the same
    statistics and samples (each sample's Newton iteration is its own)."""
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    outs = ["bridge_midspan", "contact_force"]
    kw = dict(n_samples=30, rng=3, outputs=outs, batch_size=7, tol=1e-11, keep_samples=True)
    together = reduced_monte_carlo(p, **kw)
    monkeypatch.setattr(ReducedCrossing, "samples_per_pass", lambda self, budget=0: 1)
    apart = reduced_monte_carlo(p, **kw)
    for name in outs:
        assert rel(together.samples[name], apart.samples[name]) < 1e-12, name
        assert rel(together.std[name][1:], apart.std[name][1:]) < 1e-12, name


def test_reduced_monte_carlo_names_step_time_and_samples_when_newton_fails():
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    with pytest.raises(vbi.NewtonConvergenceError, match=r"at step \d+ \(t = .* s\).*count from sample 0 "
                                                         r"of the run, the first of batch 0"):
        reduced_monte_carlo(p, n_samples=6, rng=1, batch_size=3, max_iterations=1)


# ---------------------------------------------------------------------- linearisation
def test_gaussian_linearization_with_alpha_one_is_linear_marching_etdm():
    outs = ["bridge_midspan", "body_bounce_acc", "contact_force", "beta_c"]
    lin = vbi.paper_problem("conventional", dt=0.05)
    p1 = vbi.paper_problem("conventional", dt=0.05, secondary=vbi.BoucWen(alpha=1.0),
                           primary=vbi.BoucWen(alpha=1.0))
    a = vbi.etdm(lin, outputs=outs, variant="marching")
    b = vbi.etdm(p1, outputs=outs, linearization="gaussian")
    assert b.info["linearization"] == "gaussian"
    for name in outs:
        assert rel(b.std[name], a.std[name]) < 1e-10, name
        assert rel(b.mean[name], a.mean[name]) < 1e-10, name


def test_gaussian_linearization_captures_the_hysteretic_softening():
    """Against Monte Carlo of the nonlinear system: the linearised std of body
    acceleration is much closer to it than the linear vehicle's (the error is the
    method's, quoted in the benchmark)."""
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    lin = vbi.paper_problem("simplified", dt=0.05)
    outs = ["body_bounce_acc", "body_bounce"]
    el = vbi.etdm(p, outputs=outs, linearization="gaussian")
    ln = vbi.etdm(lin, outputs=outs, variant="marching")
    mc = reduced_monte_carlo(p, n_samples=300, rng=2, outputs=outs)
    c = el.info["c_eq"]
    assert np.all(c[1:] < 1.0) and np.all(el.info["k_eq"][1:] <= 0)  # A = 1: c_eq < A, k_eq <= 0
    for name in outs:
        def rms(s):
            return np.sqrt(np.mean(s.std[name] ** 2))
        assert abs(rms(el) - rms(mc)) < 0.4 * abs(rms(ln) - rms(mc)), name


# ---------------------------------------------------------------------- front doors
def test_simulate_chooses_newton_and_refuses_options_of_other_solvers():
    """A nonlinear problem runs on the Newton engine; a linear engine or an option of
    another engine is an error naming it, never silently dropped or reinterpreted."""
    p = vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen())
    assert vbi.simulate(p, None, outputs=["body_bounce"]).solver == "direct-newton"
    with pytest.raises(ValueError, match="solver='newton'"):
        vbi.simulate(p, None, solver="iteration", outputs=["body_bounce"])
    with pytest.raises(ValueError, match="solver='newton'"):
        vbi.simulate(p, None, solver="direct", outputs=["body_bounce"])
    with pytest.raises(TypeError, match=r"max_sweeps= does not apply to solver='newton'.*'iteration'"):
        vbi.simulate(p, None, max_sweeps=3)
    linear = vbi.paper_problem("simplified", dt=0.05)
    with pytest.raises(TypeError, match=r"max_iterations= does not apply to solver='iteration'.*'newton'"):
        vbi.simulate(linear, None, max_iterations=3)
    with pytest.raises(TypeError, match=r"relaxation= does not apply to solver='direct'"):
        vbi.simulate(linear, None, solver="direct", relaxation=0.5)


def test_nonlinear_vehicle_is_a_vehicle_with_elements():
    """The former subclass is a deprecated function returning a VehicleModel with elements."""
    base = vbi.vehicle_model("conventional")
    element = vbi.vehicle_model("conventional", secondary=vbi.BoucWen(alpha=0.3)).elements
    with pytest.warns(DeprecationWarning, match="with_elements"):
        old = NonlinearVehicle(base, element)
    new = base.with_elements(element)
    assert type(old) is type(new) is vbi.VehicleModel
    np.testing.assert_array_equal(old.K, new.K)
    assert new.linear_vehicle.elements == () and np.array_equal(new.linear_vehicle.K, base.K)
    assert pickle.loads(pickle.dumps(new)).elements[0].name == new.elements[0].name
