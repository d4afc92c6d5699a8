"""The reduced Monte Carlo's maps by marching unit pseudo-forces, against the dense maps of
the explicit map (the construction of earlier releases, kept here as the reference), and
the reduced Monte Carlo of a train against brute force.

Tolerances: maps 1e-10 of the largest response of each local variable (𝒦) or of each
pseudo-force (∂F/∂p); the two constructions differ only by the rounding of a step-by-step
march against N × N block-triangular solves: measured 5e-14 to 2.2e-12 for 𝒦 (the largest
with the Hertz contact) and 6e-12 to 3.3e-11 for ∂F/∂p. Samples 1e-8 with Newton
tolerance 1e-11 in both (the same discrete system: measured 4e-14 to 1.1e-13 on the
two-car case).
"""

import warnings

import numpy as np
import pytest

import vbi
from vbi.solvers.crossing import CrossingModel
from vbi.solvers.local_forces import LocalForceMarch, unit_pseudo_force_responses
from vbi.stochastic.dense import ExplicitMap, block_toeplitz, impulse_responses
from vbi.stochastic.reduced import ReducedCrossing


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        yield


def dense_maps(problem):
    """𝒦 (n, m, n, m) and ∂F/∂p (n, na, n, m) from the explicit map's N × N triangular
    solves: (RD1) of the earlier reduced crossing, term by term."""
    model = CrossingModel(problem)
    emap = ExplicitMap(problem, ())
    n, na, E = problem.n_steps, model.n_axles, model.n_elements
    nonlinear_contact = not model.contact.is_linear
    m = E + (na if nonlinear_contact else 0)
    N = n * na
    kinv = np.tile(1.0 / problem.axle_stiffness, n)
    hvh = impulse_responses(problem.vehicle_integrator, model.Ah.T, n)
    hvF = impulse_responses(problem.vehicle_integrator, problem.vehicle.L.T, n)
    Vwh = hvh[0][:, :, model.wheel].transpose(0, 2, 1)  # (lag, axle, e)
    VDh = np.einsum("ed,kfd->kef", model.Bd, hvh[0])
    VDF = np.einsum("ed,kbd->keb", model.Bd, hvF[0])
    M_DF = block_toeplitz(VDF)
    K_Fh = emap.forces_from_rhs(block_toeplitz(Vwh))  # (N, nE)
    K4 = np.zeros((n, m, n, m))
    F4 = np.zeros((n, na, n, m))
    K4[:, :E, :, :E] = (M_DF @ K_Fh - block_toeplitz(VDh)).reshape(n, E, n, E)
    F4[:, :, :, :E] = K_Fh.reshape(n, na, n, E)
    if nonlinear_contact:
        K_Fc = emap.forces_from_rhs(np.diag(kinv))
        K4[:, :E, :, E:] = (M_DF @ K_Fc).reshape(n, E, n, na)
        K4[:, E:, :, :E] = (K_Fh * kinv[:, None]).reshape(n, na, n, E)
        K4[:, E:, :, E:] = ((K_Fc - np.eye(N)) * kinv[:, None]).reshape(n, na, n, na)
        F4[:, :, :, E:] = K_Fc.reshape(n, na, n, na)
    return K4, F4


def two_cars(**kw):
    car = vbi.vehicle_model("conventional", secondary=vbi.BoucWen(), **kw)
    spans = vbi.MultiSpanBeam([32.0] * 2, 2.658069e12, 6067.0, continuous=True, n_elements_per_span=6)
    return vbi.Problem(vbi.Train.repeat(car, 2, 30.0), spans, 20.0, 2.00554e9, 0.05)


CASES = {
    "secondary": lambda: vbi.paper_problem("simplified", dt=0.05, secondary=vbi.BoucWen()),
    "generalized_alpha": lambda: vbi.paper_problem("conventional", dt=0.05, secondary=vbi.BoucWen(),
                                                   primary=vbi.BoucWen(alpha=0.8), rho_inf=0.8),
    "hertz": lambda: vbi.paper_problem("simplified", dt=0.02, speed=30.0, taper=10.0, contact="hertz",
                                       secondary=vbi.BoucWen(alpha=0.2)).replace(duration=2.0),
    "two_cars_continuous": two_cars,
}


@pytest.mark.parametrize("case", list(CASES))
def test_marched_maps_equal_the_dense_maps(case):
    problem = CASES[case]()
    K, F = dense_maps(problem)
    rc = ReducedCrossing(problem, ["contact_force"])
    maps = rc.maps(forces=True)
    n, m = problem.n_steps, rc.m
    assert maps.K.shape == K.shape == (n, m, n, m) and maps.F.shape == F.shape
    # causality: nothing responds before its pseudo-force
    later = np.arange(n)[:, None] < np.arange(n)[None, :]
    assert np.all(maps.K.transpose(0, 2, 1, 3)[later] == 0.0)
    for a in range(m):  # each local variable (element or contact deflection) on its own scale
        ref = K[:, a]
        assert np.max(np.abs(maps.K[:, a] - ref)) <= 1e-10 * np.max(np.abs(ref)), a
    for b in range(m):
        ref = F[..., b]
        assert np.max(np.abs(maps.F[..., b] - ref)) <= 1e-10 * np.max(np.abs(ref)), b
    assert rc.maps().F is None


def test_diagonal_blocks_of_the_maps_are_the_step_gains():
    """𝒦_jj, which the recursion uses, is the closed-form gain (LF1) of the step."""
    problem = CASES["hertz"]()
    march = LocalForceMarch(problem)
    K = unit_pseudo_force_responses(march).K
    for j in range(1, problem.n_steps + 1):
        np.testing.assert_allclose(K[j - 1, :, j - 1, :], march.G[j].T, rtol=0, atol=1e-12 * np.abs(K).max())


def test_reduced_monte_carlo_of_a_train_equals_brute_force_sample_by_sample():
    problem = two_cars()
    outs = ["span1_midspan", "car2.body_bounce_acc", "contact_force"]
    kw = dict(n_samples=12, rng=4, outputs=outs, batch_size=5, keep_samples=True, tol=1e-11)
    bf = vbi.monte_carlo(problem, progress=False, **kw)
    rd = vbi.reduced_monte_carlo(problem, **kw)
    assert rd.info["pseudo_forces_per_step"] == 4  # two secondary suspensions per car
    # Both solve the same discrete equations with Newton to tol = 1e-11 (scaled residual);
    # Newton's last, quadratic update leaves each far below that, so the gap is rounding:
    # measured 4e-14 (body acceleration) … 1.1e-13 (contact force) of each sample's peak,
    # 1.3e-14 … 8.6e-14 of the std's peak. 1e-10 of the peak (10 tol) still holds if one
    # run stops an iteration earlier than the other, and is a thousand times the measurement.
    for name in outs:
        scale = np.max(np.abs(bf.samples[name]))
        assert np.max(np.abs(rd.samples[name] - bf.samples[name])) < 1e-10 * scale, name
        assert np.max(np.abs(rd.std[name] - bf.std[name])) < 1e-10 * np.max(bf.std[name]), name


def test_reduced_monte_carlo_is_reproducible_from_its_seed():
    problem = CASES["secondary"]()
    kw = dict(n_samples=6, outputs=["body_bounce_acc"], batch_size=4, keep_samples=True)
    a = vbi.reduced_monte_carlo(problem, rng=7, **kw)
    b = vbi.reduced_monte_carlo(problem, rng=np.random.SeedSequence(7), **kw)
    c = vbi.reduced_monte_carlo(problem, rng=8, **kw)
    assert np.array_equal(a.samples["body_bounce_acc"], b.samples["body_bounce_acc"])
    assert np.array_equal(a.std["body_bounce_acc"], b.std["body_bounce_acc"])
    assert not np.allclose(a.samples["body_bounce_acc"], c.samples["body_bounce_acc"])


def test_values_at_t1_to_tn_and_the_input_left_alone():
    problem = CASES["secondary"]()
    r = vbi.Irregularity().sample(3, rng=2)(problem.axle_positions)
    keep = r.copy()
    rc = ReducedCrossing(problem, ["bridge_midspan"])
    full = rc.simulate(r)
    short = rc.simulate(r[:, 1:])
    assert np.array_equal(r, keep)
    np.testing.assert_array_equal(full["bridge_midspan"], short["bridge_midspan"])


def test_bad_input_is_refused_before_any_work():
    problem = CASES["secondary"]()
    with pytest.raises(ValueError, match="max_memory"):
        ReducedCrossing(problem, max_memory=0.0)
    with pytest.raises(ValueError, match="max_memory"):
        ReducedCrossing(problem, max_memory=1e3).maps()
    with pytest.raises(ValueError, match="problem must be a vbi.Problem"):
        ReducedCrossing("problem")
    with pytest.raises(ValueError, match="tol"):
        ReducedCrossing(problem).simulate(None, tol=0.0)
    with pytest.raises(ValueError, match="shape"):
        ReducedCrossing(problem).simulate(np.zeros((2, 5, 4)))
    damped = vbi.paper_problem("simplified", dt=0.05).replace(contact_damping=1e4)
    with pytest.raises(ValueError, match="contact_damping"):
        ReducedCrossing(damped)
    static = vbi.paper_problem("simplified", dt=0.05).replace(start="static")
    with pytest.raises(NotImplementedError, match="start='static'"):
        ReducedCrossing(static)


@pytest.mark.parametrize("bad, match", [(dict(tol=-1.0), "tol"), (dict(max_iterations=0), "max_iterations"),
                                        (dict(n_samples=1), "n_samples"), (dict(batch_size=0), "batch_size")])
def test_reduced_monte_carlo_checks_its_arguments_before_drawing(bad, match, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("a sample was drawn")

    monkeypatch.setattr(vbi.stochastic.reduced, "batch_irregularity", never)
    with pytest.raises(ValueError, match=match):
        vbi.reduced_monte_carlo(CASES["secondary"](), **({"n_samples": 4} | bad))


@pytest.mark.parametrize("contact", ["hertz", "linear"])
def test_reduced_crossing_without_hysteretic_elements_equals_the_direct_solvers(contact):
    """m = n_axles pseudo-forces (contact corrections alone) or none (a linear problem)."""
    base = vbi.Irregularity().sample(2, rng=1)
    p = vbi.paper_problem("simplified", dt=0.005, speed=30.0, taper=10.0, contact=contact)
    p = p.replace(duration=2.0)
    outs = ["bridge_midspan", "body_bounce_acc", "contact_force"]
    a = vbi.simulate(p, lambda x: 0.2 * base(x), outputs=outs,
                     **({"tol": 1e-11} if p.is_nonlinear else {"solver": "direct"}))
    rc = ReducedCrossing(p, outs)
    b = rc.simulate(lambda x: 0.2 * base(x), tol=1e-11)
    assert rc.m == (4 if contact == "hertz" else 0)
    for name in outs:
        assert np.max(np.abs(b[name] - a[name])) < 1e-10 * np.max(np.abs(a[name])), name


def test_newton_solver_series_and_lapack_solve_the_same_systems(monkeypatch):
    """(I − diag(d) 𝒦_jj) x = b: the Neumann series of ceil(−17/log10 ρ) terms where that
    is at most 12 (ρ ≤ 10^(−17/12) ≈ 0.038), LAPACK beyond; which one ran is counted."""
    problem = CASES["generalized_alpha"]()
    march = LocalForceMarch(problem)
    j = problem.n_steps // 2
    Kjj = march.G[j].T
    rows = np.abs(Kjj).sum(axis=1)
    rng = np.random.default_rng(0)
    b = rng.normal(size=(5, march.m))
    solve = march.newton_solver(j)
    lapack = np.linalg.solve
    calls = []
    monkeypatch.setattr(np.linalg, "solve", lambda *a: calls.append(1) or lapack(*a))
    # ρ: 0 (no term), 1e-3 (6 terms), 0.035 (12 terms), 0.05 (13 > 12: LAPACK), 0.5, 3 (LAPACK)
    for rho, by_lapack in ((0.0, False), (1e-3, False), (0.035, False), (0.05, True), (0.5, True),
                           (3.0, True)):
        d = rng.uniform(-1, 1, (5, march.m))
        d *= rho / np.max(np.abs(d) * rows) if rho else 0.0  # ρ exactly
        ref = lapack(np.eye(march.m) - d[:, :, None] * Kjj[None], b[..., None])[..., 0]
        calls.clear()
        x = solve(d, b)
        assert len(calls) == (1 if by_lapack else 0), rho
        np.testing.assert_allclose(x, ref, rtol=0, atol=1e-14 * np.abs(ref).max())
