"""Crossings with a track: the coupled structure, the static start, outputs, limits."""

import numpy as np
import pytest
import scipy.sparse as sp
from threadpoolctl import threadpool_limits

import vbi
from vbi.solvers.sparse_newmark import SparseNewmark
from vbi.solvers.static_start import static_state
from vbi.stochastic.montecarlo import batch_irregularity, batch_seeds

TRACK = vbi.Track.ballasted()


def small_problem(vehicle=None, bridge=None, track=TRACK, **kw):
    vehicle = vbi.vehicle_model("conventional") if vehicle is None else vehicle
    bridge = vbi.Beam(16.0, 2.0e10, 1.2e4, n_elements=16, damping=0.02) if bridge is None else bridge
    options = dict(speed=40.0, contact_stiffness=2e9, dt=0.002, approach=4.0, taper=4.0, track=track,
                   start="static") | kw
    return vbi.Problem(vehicle, bridge, **options)


def full_fe_crossing(problem):
    """The same crossing of moving loads on the track, with the bridge as its own FE model
    (not modes): the track's deck links through the beam's shape functions, its ballast
    mass lumped at the sleepers, one sparse generalised-α run over the whole load history."""
    structure = problem.track_structure
    model, beam = structure.model, problem.bridge
    nt, nb = model.n_dof, beam.n_dof
    k_d, c_d = problem.track.deck_link()
    m_d = problem.track.deck_mass_per_sleeper
    L = sp.csr_matrix(beam.shape_matrix(model.sleeper_x[model.on_deck]))  # (n_deck, nb)
    E = sp.csr_matrix((np.ones(L.shape[0]), (model.sleeper_dofs[model.on_deck], np.arange(L.shape[0]))),
                      shape=(nt, L.shape[0]))

    def full(track_part, beam_part, link):
        return sp.bmat([[track_part, -link * E @ L], [-link * L.T @ E.T, beam_part + link * L.T @ L]],
                       format="csr")

    M = sp.bmat([[model.M, None], [None, beam.M + m_d * (L.T @ L).toarray()]], format="csr")
    K = full(model.K, beam.K, k_d)
    C = full(model.C, beam.C, c_d)
    integrator = SparseNewmark(M, C, K, problem.dt, **problem.scheme)
    n1 = problem.n_steps + 1
    f = np.zeros((n1, nt + nb))
    G = problem.vehicle.axle_loads
    x = problem.axle_positions
    for j in range(1, n1):  # the zero start: every load at t_0 is zero
        f[j, :nt] = model.rail_shape_matrix(x[j]).T @ (-G)
    Y, _, A = integrator.run(f, a0=np.zeros(nt + nb))
    return Y, A, model, beam


@pytest.mark.parametrize("rho_inf", [1.0, 0.8])
def test_modal_coupling_equals_the_full_finite_element_model(rho_inf):
    loads = vbi.MovingLoads(axle_offsets=[0.0, 2.5, 15.0], axle_loads=[1.5e5, 1.5e5, 1.0e5])
    beam = vbi.Beam(12.0, 2.8e10, 1.0e4, n_elements=20, damping=vbi.Rayleigh(0.5, 1e-4))
    problem = vbi.Problem(loads, beam, speed=60.0, contact_stiffness=2e9, dt=1e-3, track=TRACK,
                          rho_inf=rho_inf)
    outputs = ["bridge_midspan", "bridge@3.1_acc", "rail@6.05", "rail@-3.3_acc", "sleeper@6.0",
               "ballast@6.0", "ballast@-6.0"]
    res = vbi.simulate(problem, solver="direct", outputs=outputs)
    Y, A, model, beam = full_fe_crossing(problem)
    nt = model.n_dof
    ref = {
        "bridge_midspan": Y[:, nt:] @ beam.shape_matrix(np.array([6.0]))[0],
        "bridge@3.1_acc": A[:, nt:] @ beam.shape_matrix(np.array([3.1]))[0],
        "rail@6.05": (model.rail_shape_matrix([6.05]) @ Y[:, :nt].T)[0],
        "rail@-3.3_acc": (model.rail_shape_matrix([-3.3]) @ A[:, :nt].T)[0],
        "sleeper@6.0": Y[:, model.sleeper_dofs[np.argmin(abs(model.sleeper_x - 6.0))]],
        # on the ballasted deck the ballast rides with the deck at its sleeper
        "ballast@6.0": Y[:, nt:] @ beam.shape_matrix(np.array([6.0]))[0],
        "ballast@-6.0": Y[:, model.ballast_dofs[np.argmin(abs(model.sleeper_x + 6.0))]],
    }
    for name in outputs:
        assert np.max(np.abs(res[name] - ref[name])) < 1e-9 * np.max(np.abs(ref[name])), name
    # the deck sags under the loads, and the rail above it sags more (pads, ballast)
    assert res["bridge_midspan"].min() < 0 and res["rail@6.05"].min() < res["bridge_midspan"].min()


def test_every_bridge_type_carries_the_track():
    beam = vbi.Beam(16.0, 2.0e10, 1.2e4, n_elements=16, damping=0.02)
    base = small_problem(bridge=beam, dt=0.004)
    same = small_problem(bridge=vbi.ModalBridge.from_bridge(beam), dt=0.004)
    profile = vbi.Irregularity().sample(1, rng=5)[0]
    outputs = ["bridge_midspan", "contact_force", "body_bounce_acc", "rail@8.3", "ballast@8.4"]
    a = vbi.simulate(base, profile, solver="direct", outputs=outputs)
    b = vbi.simulate(same, profile, solver="direct", outputs=outputs)
    for name in outputs:
        assert np.max(np.abs(a[name] - b[name])) < 1e-9 * np.max(np.abs(a[name])), name
    spans = vbi.MultiSpanBeam(spans=[8.0, 8.0], EI=2.0e10, mass_per_length=1.2e4, continuous=True,
                              n_elements_per_span=8, damping=0.02)
    c = vbi.simulate(small_problem(bridge=spans, dt=0.004), profile, solver="direct",
                     outputs=["span1_midspan", "span2_midspan", "rail@4.0"])
    assert np.all(np.isfinite(c["span1_midspan"])) and c["span1_midspan"].min() < 0
    # over a pier of the continuous beam the deck barely moves; the rail still rests on pads
    assert np.max(np.abs(c.bridge_displacement([8.0]))) < 1e-3 * np.max(np.abs(c["span1_midspan"]))


def test_static_start_is_the_coupled_equilibrium_and_removes_the_start_transient():
    problem = small_problem(approach=20.0, taper=10.0)
    s = static_state(problem)
    structure = problem.track_structure
    G = problem.vehicle.axle_loads
    B = structure.contact_columns(0)
    # structure: K z = Nᵀ(−G − F); vehicle: K_v y = L F; contact: F = k (N z − Lᵀ y)
    np.testing.assert_allclose(structure.K @ s.structure, B @ (-G - s.contact_force), atol=1e-6 * G.max())
    np.testing.assert_allclose(problem.vehicle.K @ s.vehicle, problem.vehicle.L @ s.contact_force,
                               atol=1e-6 * G.max())
    u = B.T @ s.structure
    wheels = s.vehicle[list(problem.vehicle.wheel_dofs)]
    np.testing.assert_allclose(s.contact_force, problem.axle_stiffness * (u - wheels), atol=1e-6 * G.max())
    assert s.residual < 1e-8  # round-off of a system mixing N and m rows
    # on the embankment under one coach the rail sinks by about G/(track stiffness): 1.1 mm
    assert -1.4e-3 < u.min() < -0.9e-3
    smooth_static = vbi.simulate(problem, solver="direct", outputs=["contact_force", "body_bounce_acc"])
    smooth_zero = vbi.simulate(problem.replace(start="zero"), solver="direct", outputs=["contact_force"])
    x = problem.axle_positions[:, 0]
    settled = (x > -18.0) & (x < -2.0)  # on the approach, after 2 m of travel
    F_static = np.abs(smooth_static["contact_force"][settled]).max()
    F_zero = np.abs(smooth_zero["contact_force"][settled]).max()
    # dropped on the undeflected track the wheels still ring with a good part of their load …
    assert F_zero > 0.1 * G.min()
    # … started in equilibrium they feel only the sleepers passing under them (v/l = 67 Hz,
    # ±0.5 kN); over the first metre (25 ms) a small transient (±4 kN) remains: the
    # equilibrium is static, while under a moving load the rail has a slope and a velocity
    assert F_static < 0.012 * G.min()
    assert np.abs(smooth_static["contact_force"][x <= -18.0]).max() < 0.04 * G.min()
    assert abs(smooth_static["body_bounce_acc"][:5]).max() < 1e-4


def test_without_a_track_the_static_start_is_the_zero_start():
    problem = vbi.paper_problem("conventional", approach=5.0)
    s = static_state(problem.replace(start="static"))
    assert np.all(s.structure == 0) and np.all(s.contact_force == 0) and np.all(s.vehicle == 0)
    profile = vbi.Irregularity().sample(1, rng=2)[0]
    for solver in ("direct", "iteration"):
        a = vbi.simulate(problem, profile, solver=solver, outputs=["bridge_midspan", "contact_force"])
        b = vbi.simulate(problem.replace(start="static"), profile, solver=solver,
                         outputs=["bridge_midspan", "contact_force"])
        for name in ("bridge_midspan", "contact_force"):
            np.testing.assert_array_equal(a[name], b[name])


def test_track_outputs_velocities_and_accelerations_are_consistent():
    problem = small_problem()
    profile = vbi.Irregularity().sample(1, rng=1)[0]
    res = vbi.simulate(problem, profile, solver="direct",
                       outputs=["rail@-2.5", "rail@-2.5_vel", "rail@-2.5_acc", "sleeper@9.0_vel",
                                "sleeper@9.0"])
    dt = problem.dt
    # average-acceleration Newmark: v_j = v_{j−1} + dt/2 (a_{j−1} + a_j), y likewise from v
    np.testing.assert_allclose(np.diff(res["rail@-2.5"]),
                               dt / 2 * (res["rail@-2.5_vel"][1:] + res["rail@-2.5_vel"][:-1]),
                               atol=1e-12)
    np.testing.assert_allclose(np.diff(res["rail@-2.5_vel"]),
                               dt / 2 * (res["rail@-2.5_acc"][1:] + res["rail@-2.5_acc"][:-1]),
                               atol=1e-9)
    np.testing.assert_allclose(res.rail_displacement([-2.5])[:, 0], res["rail@-2.5"], rtol=1e-12, atol=1e-15)


def test_output_errors_name_the_allowed_range():
    problem = small_problem()
    lo, hi = problem.track_structure.x_range
    for bad in (f"rail@{hi + 1:g}", f"sleeper@{lo - 1:g}", "rail@abc", "ballast@nan"):
        with pytest.raises(ValueError, match="on the model's rail"):
            vbi.simulate(problem, outputs=[bad], solver="direct")
    with pytest.raises(ValueError, match="needs a track"):
        vbi.simulate(problem.replace(track=None), outputs=["rail@1.0"], solver="direct")
    slab = small_problem(track=vbi.Track.ballastless())
    with pytest.raises(ValueError, match="ballastless deck has no ballast"):
        vbi.simulate(slab, outputs=["ballast@8.4"], solver="direct")
    assert vbi.simulate(slab, outputs=["ballast@-3.0"], solver="direct")["ballast@-3.0"].min() < 0
    with pytest.raises(ValueError, match="'rail@X'"):
        vbi.simulate(problem, outputs=["track_midspan"], solver="direct")


def test_what_a_track_does_not_support_yet_says_so():
    problem = small_problem()
    with pytest.raises(ValueError, match="solver='direct'"):
        vbi.simulate(problem, solver="iteration")  # the whole-process iteration cannot converge
    with pytest.raises(NotImplementedError, match="with a track: the rail rests on discrete sleepers"):
        vbi.stationary_std(problem, vbi.German("low"), outputs=["body_bounce"])  # cyclostationary
    with pytest.raises(NotImplementedError, match="start=.static. with contact_damping"):
        problem.replace(contact_damping=1e4)
    with pytest.raises(NotImplementedError, match="start='static' with Bouc–Wen elements and a track"):
        problem.replace(vehicle=vbi.vehicle_model("conventional", secondary=vbi.BoucWen()))
    with pytest.raises(TypeError, match="vbi.Track"):
        problem.replace(track="ballasted")
    with pytest.raises(ValueError, match="start must be one of"):
        problem.replace(start="rest")


def test_problem_stays_immutable_and_prints_its_track():
    problem = small_problem()
    with pytest.raises(AttributeError):
        problem.track = None
    assert "track=Track(" in repr(problem) and "start='static'" in repr(problem)
    assert problem.replace(speed=30.0).track is problem.track


def test_monte_carlo_runs_through_the_track():
    problem = small_problem(dt=0.004)
    spectrum = vbi.German("low")
    outputs = ["bridge_midspan", "contact_force", "rail@8.3_acc"]
    stats = vbi.monte_carlo(problem, spectrum, n_samples=6, rng=11, solver="direct", outputs=outputs,
                            batch_size=6)
    seeds, _ = batch_seeds(11, 1)
    r, _ = batch_irregularity(problem, spectrum, seeds[0], 6)
    runs = vbi.simulate(problem, r, solver="direct", outputs=outputs)
    for name in outputs:
        np.testing.assert_allclose(stats.mean[name], runs[name].mean(axis=0), rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(stats.std[name], runs[name].std(axis=0, ddof=1), rtol=1e-9, atol=1e-15)


def stiff_track(spacing=0.6, elements=2, scale=1e6, rail_EI_factor=1.0):
    """Supports `scale` times stiffer per metre, track masses `scale` times lighter."""
    f = spacing / 0.6
    return vbi.Track.ballasted(sleeper_spacing=spacing, rail_elements_per_bay=elements,
                               pad_stiffness=6.5e7 * scale * f, ballast_stiffness=1.3775e8 * scale * f,
                               subballast_stiffness=7.75e7 * scale * f, rail_mass_per_length=121.28 / scale,
                               sleeper_mass=251.0 / scale * f, ballast_mass=531.4 / scale * f,
                               rail_EI=1.3247606e7 * rail_EI_factor)


@pytest.mark.slow
def test_a_very_stiff_track_gives_back_the_crossing_without_a_track():
    """Truth 4 of the track specification, and why it holds only so far.

    One coach over a 32 m span at 50 m/s on Eq. 56, supports 1e6 times stiffer and the
    track 1e6 times lighter than the default. The deck and the car body come back
    (mid-span deflection 0.45 % of its peak, body acceleration 0.04 %); what remains is
    the continuous rail's bending restraint across the deck ends, which the model
    without a track (a wheel stepping from the deck onto rigid ground) lacks: ten times
    the rail's EI gives ten times the difference. The contact force does not come back
    at the default 0.6 m spacing: between rigid sleepers the rail still bends under the
    wheel (about 1/3 of the contact spring's compliance at mid-bay), so the wheel is
    excited at the sleeper-passing frequency v/l; with sleepers every 0.1 m (216 times less
    bending) it is within 1 %, and the deck end restraint (∝ EI/l) grows to 4 %.
    """
    vehicle = vbi.vehicle_model("conventional")
    beam = vbi.Beam(32.0, 2.8e11, 3.0e4, n_elements=32)
    profile = vbi.Irregularity().sample(1, rng=3)[0]
    base = vbi.Problem(vehicle, beam, speed=50.0, contact_stiffness=2e9, dt=0.002, approach=10.0, taper=10.0)
    outputs = ["bridge_midspan", "contact_force", "body_bounce_acc"]
    ref = vbi.simulate(base, profile, solver="direct", outputs=outputs)

    def difference(track):
        res = vbi.simulate(base.replace(track=track, start="static"), profile, solver="direct",
                           outputs=outputs)
        return {n: np.max(np.abs(res[n] - ref[n])) / np.max(np.abs(ref[n])) for n in outputs}

    stiff = difference(stiff_track())
    assert stiff["bridge_midspan"] < 6e-3 and stiff["body_bounce_acc"] < 1e-3
    assert stiff["contact_force"] > 0.3  # the sleeper-passing excitation, below
    restrained = difference(stiff_track(rail_EI_factor=10.0))
    assert 7 < restrained["bridge_midspan"] / stiff["bridge_midspan"] < 14
    dense = difference(stiff_track(spacing=0.1, elements=1))
    assert dense["contact_force"] < 0.01 and dense["body_bounce_acc"] < 2e-3
    assert 0.02 < dense["bridge_midspan"] < 0.06
    # on the smooth approach the wheel on the stiff track at 0.6 m rides over the rail's
    # bending between sleepers (±20 kN at v/l = 83 Hz and the 130 Hz wheel–rail mode it
    # excites); with sleepers every 0.1 m that excitation is gone
    G = vehicle.axle_loads.min()
    on_approach = base.axle_positions[:, 0] < -1.0
    cases = ((stiff_track(), 0.05 * G, np.inf), (stiff_track(spacing=0.1, elements=1), 0, 0.01 * G))
    for track, low, high in cases:
        smooth = vbi.simulate(base.replace(track=track, start="static"), solver="direct",
                              outputs=["contact_force"])
        assert low < np.abs(smooth["contact_force"][on_approach]).max() < high


def monolithic_crossing(problem, r):
    """The crossing as one time-varying system X = [vehicle; structure], integrated by the
    generalised-α equation itself (Chung & Hulbert, the form of vbi.Newmark) with dense
    matrices: the contact springs k (e_w − n_a(t))(e_w − n_a(t))ᵀ in the stiffness, the load
    k (e_w − n_a) r_a − n_a G. Zero start: every load at t_0 zero."""
    vehicle, structure = problem.vehicle, problem.track_structure
    nv, ns = vehicle.n_dof, structure.n_dof
    M = np.zeros((nv + ns, nv + ns))
    C, K0 = np.zeros_like(M), np.zeros_like(M)
    M[:nv, :nv], C[:nv, :nv], K0[:nv, :nv] = vehicle.M, vehicle.C, vehicle.K
    M[nv:, nv:], C[nv:, nv:], K0[nv:, nv:] = (X.toarray() for X in (structure.M, structure.C, structure.K))
    k, G = problem.axle_stiffness, vehicle.axle_loads
    s = problem.scheme
    am, af, gamma, beta, dt = s["alpha_m"], s["alpha_f"], s["gamma"], s["beta"], problem.dt

    def system(j):
        K, b = K0.copy(), np.zeros(nv + ns)
        B = structure.contact_columns(j).toarray()  # (ns, na)
        for a in range(vehicle.n_axles):
            d = np.zeros(nv + ns)
            d[vehicle.wheel_dofs[a]] = 1.0
            d[nv:] = -B[:, a]
            K += k[a] * np.outer(d, d)
            b += k[a] * d * r[j, a] - G[a] * np.concatenate([np.zeros(nv), B[:, a]])
        return K, b

    n1 = problem.n_steps + 1
    x, v, a = (np.zeros(nv + ns) for _ in range(3))
    K_prev, _ = system(0)
    b_prev = np.zeros(nv + ns)
    X = [x]
    for j in range(1, n1):
        K, b = system(j)
        x_tilde = x + dt * v + dt**2 * (0.5 - beta) * a
        v_tilde = v + dt * (1 - gamma) * a
        lhs = (1 - am) * M + (1 - af) * (gamma * dt * C + beta * dt**2 * K)
        rhs = ((1 - af) * b + af * b_prev - am * M @ a - (1 - af) * (C @ v_tilde + K @ x_tilde)
               - af * (C @ v + K_prev @ x))
        a_new = np.linalg.solve(lhs, rhs)
        x, v, a = x_tilde + beta * dt**2 * a_new, v_tilde + gamma * dt * a_new, a_new
        K_prev, b_prev = K, b
        X.append(x)
    return np.array(X)


@pytest.mark.slow
@pytest.mark.parametrize("rho_inf", [1.0, 0.8])
def test_direct_solver_with_a_track_is_the_monolithic_time_varying_system(rho_inf):
    """The direct solver (predictors, an n_axles compatibility system, the cached K̂⁻¹
    columns) against the whole system solved at once: equal to round-off (measured
    1e-13 for Newmark and generalised-α)."""
    beam = vbi.Beam(4.0, 2.0e9, 5.0e3, n_elements=4, damping=0.02)
    problem = vbi.Problem(vbi.quarter_car(), beam, speed=30.0, contact_stiffness=2.0e8, dt=0.004,
                          approach=1.0, taper=1.0, track=TRACK, rho_inf=rho_inf)
    profile = vbi.Irregularity().sample(1, rng=4)[0]
    res = vbi.simulate(problem, profile, solver="direct", outputs=["contact_force", "z_s_acc", "rail@2.1"])
    r = problem.irregularity_window[:, None] * profile(problem.axle_positions)
    with threadpool_limits(limits=1):  # dense solves of a few hundred unknowns: threads only contend
        X = monolithic_crossing(problem, r)
    nv = problem.vehicle.n_dof
    structure = problem.track_structure
    B = structure.contact_columns
    F = np.array([problem.axle_stiffness * (B(j).T @ X[j, nv:] + r[j] - X[j, 1]) for j in range(len(X))])
    F[0] = 0.0  # the zero start: F_0 = 0
    assert np.max(np.abs(res["contact_force"] - F)) < 1e-10 * np.max(np.abs(F))
    rail = (structure.model.rail_shape_matrix([2.1]) @ X[:, nv:nv + structure.n_track].T)[0]
    assert np.max(np.abs(res["rail@2.1"] - rail)) < 1e-10 * np.max(np.abs(rail))
