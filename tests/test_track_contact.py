"""Contact laws with a track (and the rigid contact without one): "rigid", "loss", "hertz"."""

import warnings

import numpy as np
import pytest
from definition import std_by_definition
from threadpoolctl import threadpool_limits

import vbi
from vbi.solvers.crossing import CrossingModel
from vbi.solvers.linear import march
from vbi.stochastic.montecarlo import batch_irregularity, batch_seeds

TRACK = vbi.Track.ballasted()
COACH = vbi.vehicle_model("conventional")
DECK = vbi.Beam(16.0, 2.0e10, 1.2e4, n_elements=16, damping=0.02)
PROFILE = vbi.Irregularity().sample(1, rng=3)[0]
OUTPUTS = ["bridge_midspan", "contact_force", "body_bounce_acc", "Zw1"]


def outputs_for(track):
    return OUTPUTS + (["rail@8.0"] if track is not None else [])


def coach_problem(track=TRACK, **kw):
    options = dict(speed=40.0, contact_stiffness=2e9, dt=0.002, approach=4.0, taper=4.0, track=track,
                   start="static", rho_inf=0.8) | kw
    return vbi.Problem(COACH, DECK, **options)


def relative(a, b, ref):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(ref)))


# ------------------------------------------------------------------ rigid contact
@pytest.mark.parametrize("with_track, start", [(True, "static"), (True, "zero"), (False, "zero"),
                                               (False, "static")])
def test_rigid_wheel_follows_rail_plus_irregularity_exactly(with_track, start):
    problem = coach_problem(track=TRACK if with_track else None, contact="rigid", start=start)
    res = vbi.simulate(problem, PROFILE, outputs=OUTPUTS)
    assert res.solver == "direct"
    x = problem.axle_positions
    r = PROFILE(x) * problem.irregularity_window[:, None]
    if with_track:
        structure = problem.track_structure
        B = structure.model.rail_shape_matrix(x[:, 0])
        under = np.einsum("jd,jd->j", np.asarray(B.todense()), res.structure_history[:, :structure.n_track])
    else:
        on = (x[:, 0] >= 0) & (x[:, 0] <= DECK.length)
        under = np.zeros(len(x))
        deck = res.bridge_displacement(x[on, 0])  # (n_on, n_on): the deck at every wheel position
        under[on] = deck[np.flatnonzero(on), np.arange(on.sum())]
    wheel = res["Zw1"]
    # the wheel DOF is measured from its rigid-ground equilibrium, the rail and deck from rest
    assert np.max(np.abs(wheel - under - r[:, 0])) < 1e-12 * np.max(np.abs(wheel))  # measured 1e-15


@pytest.mark.parametrize("with_track", [True, False])
def test_a_stiff_contact_spring_tends_to_the_rigid_contact_like_one_over_k(with_track):
    """The gap between a spring k·s and the rigid tie, relative to the response's peak with
    the default spring (k = 2e9 N/m), for s = 1e3 … 1e6. Measured with a track: mid-span
    1.44e-6 … 1.44e-9, contact force 3.2e-4 … 3.2e-7, the rail under a wheel 2.6e-5 …
    2.6e-8; without: mid-span 6.7e-7 … 7.0e-10, contact force 9.6e-2 … 1.0e-4 (the
    wheel on the deck is stiffer, so the spring's compliance matters more). Each decade
    of k divides every gap by 9.3 … 10.0: the error is O(1/k)."""
    track = TRACK if with_track else None
    start = "static" if with_track else "zero"
    outputs = outputs_for(track)
    rigid = vbi.simulate(coach_problem(track=track, start=start, contact="rigid"), PROFILE, solver="direct",
                         outputs=outputs)
    linear = vbi.simulate(coach_problem(track=track, start=start), PROFILE, solver="direct", outputs=outputs)
    gaps = []
    for scale in (1e3, 1e4, 1e5, 1e6):
        stiff = vbi.simulate(coach_problem(track=track, start=start, contact_stiffness=2e9 * scale), PROFILE,
                             solver="direct", outputs=outputs)
        gaps.append({n: relative(stiff[n], rigid[n], linear[n]) for n in outputs})
    for name in outputs:
        g = np.array([gap[name] for gap in gaps])
        assert np.all((8.5 < g[:-1] / g[1:]) & (g[:-1] / g[1:] < 11.5)), (name, g)
    assert gaps[-1]["bridge_midspan"] < 1e-8 and gaps[-1]["contact_force"] < 2e-4
    # and the rigid tie differs from the default spring by far more than that
    assert relative(rigid["contact_force"], linear["contact_force"], linear["contact_force"]) > 0.1


def test_rigid_contact_random_methods_agree():
    """Marching ETDM with a rigid contact against the covariance of its definition (the map
    built from unit irregularities), PEM converging to it, and Monte Carlo the sample
    statistics of the direct solver's runs."""
    beam = vbi.Beam(6.0, 3e9, 6e3, n_elements=6, damping=0.02)
    problem = vbi.Problem(vbi.quarter_car(), beam, speed=30.0, contact_stiffness=2.0e8, dt=0.004,
                          approach=1.5, taper=1.5, track=TRACK, start="static", contact="rigid", rho_inf=0.8)
    spectrum = vbi.German("low", wavelengths=(1.0, 120.0))
    outputs = ["bridge_midspan", "contact_force", "rail@3.3_acc", "z_s_acc"]
    etdm = vbi.etdm(problem, spectrum, outputs=outputs)
    assert etdm.info["method"] == "marching"
    reference = std_by_definition(problem, spectrum, outputs)
    for name in outputs:
        std = reference[name]
        assert np.max(np.abs(std - etdm.std[name])) < 1e-8 * np.max(etdm.std[name]), name
    pem = vbi.pem(problem, spectrum, outputs=outputs, n_frequencies=256)
    for name in outputs:
        assert np.max(np.abs(pem.std[name] - etdm.std[name])) < 2e-2 * np.max(etdm.std[name]), name
    mc = vbi.monte_carlo(problem, spectrum, n_samples=5, rng=4, outputs=outputs, batch_size=5, progress=False)
    assert mc.info["solver"] == "direct"  # the default for a rigid contact
    r, _ = batch_irregularity(problem, spectrum, batch_seeds(4, 1)[0][0], 5)
    runs = vbi.simulate(problem, r, outputs=outputs)
    for name in outputs:
        np.testing.assert_allclose(mc.std[name], runs[name].std(axis=0, ddof=1), rtol=1e-9, atol=1e-15)


def test_what_the_rigid_contact_refuses():
    no_track = coach_problem(track=None, start="zero", contact="rigid")
    with pytest.raises(ValueError, match="solver='direct'"):
        vbi.simulate(no_track, PROFILE, solver="iteration")
    with pytest.raises(NotImplementedError, match="rigid"):  # dense ETDM runs it: test_dense_track
        vbi.stationary_std(no_track, vbi.German("low"), outputs=["body_bounce"])
    with pytest.raises(ValueError, match="contact_damping"):
        no_track.replace(contact_damping=1e4)
    loads = vbi.MovingLoads(axle_offsets=[0.0], axle_loads=[1e5])
    with pytest.raises(ValueError, match="moving loads"):
        vbi.Problem(loads, DECK, speed=40.0, dt=0.002, contact="rigid")
    with pytest.raises(ValueError, match="contact must be one of"):
        no_track.replace(contact="glued")
    with pytest.raises(NotImplementedError, match="Bouc–Wen"):
        vbi.paper_problem(dt=0.01, contact="rigid", rho_inf=0.8, secondary=vbi.BoucWen())
    # without numerical dissipation the rigid tie's force rings at 2 dt: a warning says so
    with pytest.warns(vbi.ResolutionWarning, match="rho_inf <= 0.9"):
        no_track.replace(rho_inf=1.0)
    with warnings.catch_warnings():
        warnings.simplefilter("error", vbi.ResolutionWarning)
        no_track.replace(rho_inf=0.9)
    # the engines that need a contact spring refuse it before any work, naming solver='direct'
    # (before: deep in ContactLaw, "contact must be one of ('linear', 'loss', 'hertz')",
    # for Monte Carlo after the first batch was drawn)
    for solver in ("iteration", "newton"):
        with pytest.raises(ValueError, match=f"simulate: contact='rigid' is solved by solver='direct'.*"
                                             f"{solver}"):
            vbi.simulate(no_track, PROFILE, solver=solver)
        with pytest.raises(ValueError, match="monte_carlo: contact='rigid' is solved by solver='direct'"):
            vbi.monte_carlo(no_track, vbi.German("low"), n_samples=2, solver=solver, rng=0)
    with pytest.raises(ValueError, match="contact='rigid' has no contact spring.*solver='direct'"):
        vbi.reduced_monte_carlo(no_track, vbi.German("low"), n_samples=2, rng=0)
    with pytest.raises(ValueError, match="contact='rigid' has no contact spring"):
        CrossingModel(no_track)


def test_a_rigid_contact_without_a_taper_warns_and_why():
    """Without a taper the rigid tie imposes r(x) on the wheel at once: a velocity jump.

    Measured (the paper's simplified vehicle, Δt = 0.01 s, rho_inf = 0.8, a track-quality
    profile): max abs(F) over the first 5 steps 6.0e6 N with taper = 0, 2.3e6 N with an
    approach of 20 m alone (the field continues over it), 94 N with approach = taper = 20 m.
    """
    def first_steps(**kw):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", vbi.ResolutionWarning)
            problem = vbi.paper_problem("simplified", dt=0.01, contact="rigid", rho_inf=0.8, **kw)
        named = [w for w in caught
                 if issubclass(w.category, vbi.ResolutionWarning) and "taper=" in str(w.message)]
        F = vbi.simulate(problem, PROFILE, outputs=["contact_force"])["contact_force"]
        return len(named), float(np.max(np.abs(F[:6])))

    warned, jump = first_steps()
    assert warned == 1 and jump > 1e6
    warned, jump = first_steps(approach=20.0)
    assert warned == 1 and jump > 1e6  # an approach alone does not help
    warned, smooth = first_steps(approach=20.0, taper=20.0)
    assert warned == 0 and smooth < 1e3
    # Monte Carlo's unwindowed mean (an internal problem without the taper) does not warn
    tapered = vbi.paper_problem("simplified", dt=0.01, contact="rigid", rho_inf=0.8, approach=20.0,
                                taper=20.0)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", vbi.ResolutionWarning)
        vbi.monte_carlo(tapered, n_samples=2, rng=0, outputs=["contact_force"], progress=False,
                        mean_profile=lambda x: 1e-3 * np.sin(x))
    assert not [w for w in caught if "taper=" in str(w.message)]
    # the spring contact warns for no taper only through the start's ringing (unresolved_outputs)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", vbi.ResolutionWarning)
        vbi.paper_problem("simplified", dt=0.01, rho_inf=0.8)
    assert not [w for w in caught if "taper=" in str(w.message)]


# ------------------------------------------------------------------ "loss" and "hertz" with a track
def test_loss_without_a_lift_off_is_the_linear_crossing_bit_for_bit():
    outputs = outputs_for(TRACK)
    linear = vbi.simulate(coach_problem(), PROFILE, outputs=outputs)
    loss = vbi.simulate(coach_problem(contact="loss"), PROFILE, outputs=outputs)
    assert loss.solver == "newton" and np.all(loss.newton_iterations == 0)  # the linear start holds
    assert np.min(loss["contact_force"] + COACH.axle_loads) > 0
    for name in outputs:
        np.testing.assert_array_equal(loss[name], linear[name], err_msg=name)
    np.testing.assert_array_equal(loss.structure_history, linear.structure_history)


def test_hertz_tends_to_its_linearised_spring_for_a_small_irregularity():
    """A quarter car (G = 2.8 kN, k = 2e8 N/m, δ0 = 21 µm) on the track at 10 m/s: the
    dynamic response to ε·r (the smooth crossing subtracted) under Hertz against the linear
    spring k = dF/dδ at the static load. The gap is second order: relative to the linear
    response it falls with ε (measured 1.2e-4 → 1.1e-5 contact force, 4.1e-6 → 4.5e-7
    mid-span, 4.3e-6 → 5.0e-7 body acceleration from ε = 10 to 1, the dynamic force
    376 N → 38 N)."""
    beam = vbi.Beam(6.0, 3e9, 6e3, n_elements=6, damping=0.02)
    outputs = ["bridge_midspan", "contact_force", "z_s_acc"]
    profile = vbi.German("low", wavelengths=(1.0, 120.0)).sample(1, rng=2)[0]

    def run(contact, eps):
        problem = vbi.Problem(vbi.quarter_car(), beam, speed=10.0, contact_stiffness=2e8, dt=0.004,
                              approach=3.0, taper=3.0, track=TRACK, start="static", rho_inf=0.8,
                              contact=contact)
        return vbi.simulate(problem, lambda x: eps * profile(x), outputs=outputs)

    smooth = {c: run(c, 0.0) for c in ("linear", "hertz")}
    gaps = []
    for eps in (10.0, 1.0):
        lin, hz = run("linear", eps), run("hertz", eps)
        assert hz.newton_iterations.max() >= 1
        gaps.append({n: relative(hz[n] - smooth["hertz"][n], lin[n] - smooth["linear"][n],
                                 lin[n] - smooth["linear"][n]) for n in outputs})
    for name in outputs:
        assert gaps[0][name] < 3e-4 and 7.0 < gaps[0][name] / gaps[1][name] < 13.0, (name, gaps)


def stiff_track(spacing, scale):
    """Supports ``scale`` times stiffer per metre, track masses ``scale`` times lighter, one
    rail element per bay."""
    f = spacing / 0.6
    return vbi.Track.ballasted(sleeper_spacing=spacing, rail_elements_per_bay=1,
                               pad_stiffness=6.5e7 * scale * f, ballast_stiffness=1.3775e8 * scale * f,
                               subballast_stiffness=7.75e7 * scale * f, rail_mass_per_length=121.28 / scale,
                               sleeper_mass=251.0 / scale * f, ballast_mass=531.4 / scale * f)


def dip(x, depth=0.002, length=1.0, at=-5.0):
    """A 2 mm cosine dip 1 m long on the approach: at 40 m/s the wheel leaves the rail."""
    s = (np.asarray(x, dtype=float) - at) / length
    return np.where((s > 0) & (s < 1), -depth * 0.5 * (1 - np.cos(2 * np.pi * s)), 0.0)


@pytest.mark.parametrize("contact, cases, last", [
    ("loss", ((0.1, 1e4), (0.1, 1e6), (0.05, 1e8)), 2e-3),
    ("hertz", ((0.1, 1e6), (0.05, 1e8)), 1.5e-2)])
def test_a_wheel_leaving_a_very_stiff_track_is_the_wheel_leaving_rigid_ground(contact, cases, last):
    """The first flight of the front wheel over the dip (3 m of travel, the approach, the
    embankment under the track), with the track ever stiffer and denser, against the Newton
    crossing without a track. Measured, contact force (wheel displacement) relative to
    its peak: "loss" 11 % (1.9 %), 0.66 % (0.12 %), 0.08 % (0.015 %); "hertz" 7.2 % (0.70 %),
    0.74 % (0.07 %) — Hertz's landing impacts are sharper, so the rail's remaining
    compliance matters more."""
    base = coach_problem(track=None, start="zero", contact=contact, approach=10.0, duration=0.3)
    x = base.axle_positions[:, 0]
    window = (x > -5.0) & (x < -2.0)
    ref = vbi.simulate(base, dip, outputs=["contact_force", "Zw1"])
    G = COACH.axle_loads[0]
    F = ref["contact_force"][window, 0]
    off = np.count_nonzero(F + G <= 0)
    assert off >= 10  # the wheel flies (23 steps for "loss", 14 for "hertz")
    errors = []
    for spacing, scale in cases:
        res = vbi.simulate(base.replace(track=stiff_track(spacing, scale), start="static"), dip,
                           outputs=["contact_force", "Zw1"])
        Ft = res["contact_force"][window, 0]
        assert abs(np.count_nonzero(Ft + G <= 0) - off) <= 4
        errors.append((np.abs(Ft - F).max() / np.abs(F).max(),
                       np.abs(res["Zw1"] - ref["Zw1"])[window].max() / np.abs(ref["Zw1"][window]).max()))
    errors = np.array(errors)
    assert np.all(np.diff(errors, axis=0) < 0), errors
    assert errors[-1, 0] < last and errors[-1, 1] < last / 5, errors


def test_monte_carlo_with_a_track_and_contact_loss():
    """Monte Carlo routes contact="loss" with a track to the Newton track engine; its
    statistics are those of the direct runs on the same samples."""
    problem = coach_problem(contact="loss", dt=0.004)
    spectrum = vbi.German("high")
    outputs = ["bridge_midspan", "contact_force", "rail@8.3_acc"]
    stats = vbi.monte_carlo(problem, spectrum, n_samples=4, rng=5, outputs=outputs, batch_size=4,
                            progress=False)
    assert stats.info["solver"] == "newton"
    r, _ = batch_irregularity(problem, spectrum, batch_seeds(5, 1)[0][0], 4)
    runs = vbi.simulate(problem, r, outputs=outputs)
    for name in outputs:
        np.testing.assert_allclose(stats.mean[name], runs[name].mean(axis=0), rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(stats.std[name], runs[name].std(axis=0, ddof=1), rtol=1e-9, atol=1e-12)


def test_static_start_under_hertz_is_the_hertzian_equilibrium():
    """The static start under "hertz": the wheels' total load G + F₀ equals C_H·(δ0 + δ)^(3/2)
    for the compression left by the static state (rail under the wheel minus the wheel)."""
    from vbi.elements.contact import ContactLaw
    from vbi.solvers.static_start import static_state

    problem = coach_problem(contact="hertz")
    s = static_state(problem)
    structure = problem.track_structure
    u = structure.contact_columns(0).T @ s.structure
    delta = u - s.vehicle[list(COACH.wheel_dofs)]
    law = ContactLaw("hertz", problem.axle_stiffness, COACH.axle_loads)
    np.testing.assert_allclose(law.force(delta)[0], s.contact_force, rtol=0,
                               atol=1e-6 * COACH.axle_loads.min())
    linear = static_state(coach_problem())
    assert s.residual < 1e-8 and linear.residual < 1e-8  # round-off (measured 1.4e-10, 2.0e-10)
    assert 0 < np.max(np.abs(s.contact_force - linear.contact_force)) < 1e-2 * COACH.axle_loads.min()


def test_the_hertzian_static_start_reports_non_convergence():
    """A three-axle truck (statically indeterminate: F₀ ≠ 0, 105 N on 1e5 N axles) needs two
    Newton updates (the first changes F by 7e-9 of G, the second by round-off); stopped
    after one, the static start refuses instead of returning the unconverged state."""
    from vbi.solvers.static_start import static_state

    problem = vbi.Problem(vbi.three_axle_truck(), DECK, speed=20.0, dt=0.004, approach=4.0, taper=4.0,
                          track=TRACK, start="static", contact="hertz")
    s = static_state(problem)
    assert np.max(np.abs(s.contact_force)) > 10.0  # a real redistribution, not round-off
    with pytest.raises(ValueError, match=r"did not converge for the problem of 'three axle truck'.*after 1 "
                                         r"updates.*above tol = 1e-12"):
        static_state(problem, max_iterations=1)
    assert np.array_equal(static_state(problem, max_iterations=2).contact_force, s.contact_force)
    with pytest.raises(ValueError, match="max_iterations"):
        static_state(problem, max_iterations=0)


# ------------------------------------------------------------------ traffic on the track
def two_way_traffic(**kw):
    """Two quarter cars meeting over a 4 m span on the track, the second braking."""
    beam = vbi.Beam(4.0, 2.0e9, 5.0e3, n_elements=4, damping=0.02)
    qc = vbi.quarter_car()
    traffic = [vbi.Moving(qc, 30.0, start=-1.0),
               vbi.Moving(qc, 25.0, start=5.0, direction=-1, acceleration=-3.0)]
    options = dict(contact_stiffness=2.0e8, dt=0.004, taper=1.0, track=TRACK, duration=0.2) | kw
    return vbi.Problem(traffic, beam, **options)


@pytest.mark.parametrize("rho_inf", [1.0, 0.8])
def test_two_way_traffic_on_the_track_is_the_monolithic_time_varying_system(rho_inf):
    """Several vehicles (one toward −x, braking) on the track: the direct solver against
    the whole coupled system solved at once (measured 1.8e-13 and 4.2e-13 of the peak over
    the full crossing; the first 0.2 s here)."""
    from test_track_crossing import monolithic_crossing

    from vbi.solvers.excitation import evaluate_profile

    problem = two_way_traffic(rho_inf=rho_inf)
    profile = vbi.Irregularity().sample(1, rng=1)[0]
    res = vbi.simulate(problem, profile, outputs=["bridge_midspan", "contact_force"])
    with threadpool_limits(limits=1):  # 500 × 500 dense solves: threads only contend
        X = monolithic_crossing(problem, evaluate_profile(problem, profile))
    Z = res.structure_history
    assert np.max(np.abs(X[:, problem.vehicle.n_dof:] - Z)) < 1e-11 * np.max(np.abs(Z))


def test_traffic_on_the_track_takes_every_contact_and_the_random_methods():
    profile = vbi.Irregularity().sample(1, rng=1)[0]
    problem = two_way_traffic(rho_inf=0.8, start="static")
    linear = vbi.simulate(problem, profile, outputs=["contact_force", "veh2.z_u"])
    rigid_problem = problem.replace(contact="rigid")
    rigid = vbi.simulate(rigid_problem, profile, outputs=["contact_force", "veh2.z_u"])
    x = rigid_problem.axle_positions[:, 1]  # the second car's wheel, toward −x
    structure = rigid_problem.track_structure
    B = np.asarray(structure.model.rail_shape_matrix(x).todense())
    under = np.einsum("jd,jd->j", B, rigid.structure_history[:, :structure.n_track])
    r = evaluate(rigid_problem, profile)[:, 1]
    assert np.max(np.abs(rigid["veh2.z_u"] - under - r)) < 1e-12 * np.max(np.abs(rigid["veh2.z_u"]))
    loss = vbi.simulate(problem.replace(contact="loss"), profile, outputs=["contact_force", "veh2.z_u"])
    np.testing.assert_array_equal(loss["contact_force"], linear["contact_force"])  # no lift-off here
    stats = vbi.etdm(problem, vbi.German("low"), outputs=["bridge_midspan", "contact_force"])
    assert stats.info["method"] == "marching"
    smooth = vbi.simulate(problem, outputs=["bridge_midspan"])
    assert np.max(np.abs(stats.mean["bridge_midspan"] - smooth["bridge_midspan"])) <= 1e-12 * np.max(
        np.abs(smooth["bridge_midspan"]))


def evaluate(problem, profile):
    from vbi.solvers.excitation import evaluate_profile

    return evaluate_profile(problem, profile)


# ------------------------------------------------------------------ tyre damping on the track
def damped_monolithic_crossing(problem, r, rdot):
    """The crossing with contact dashpots as one time-varying system X = [vehicle; structure],
    integrated by the generalised-α equation itself with dense matrices (the form of
    ``monolithic_crossing`` in test_track_crossing.py). With d_a = e_w,a − n_a(t) and n′_a the
    rail's slope under axle a, δ_a = r_a − d_aᵀX and δ̇_a = ṙ_a − d_aᵀẊ + ẋ_a n′_aᵀX, so the
    contacts add ``c d dᵀ`` to the damping, ``k d dᵀ − c ẋ_a d n′ᵀ`` to the stiffness and
    ``d (k r + c ṙ) − G n`` to the load. Zero start."""
    vehicle, structure = problem.vehicle, problem.track_structure
    nv, ns = vehicle.n_dof, structure.n_dof
    M = np.zeros((nv + ns, nv + ns))
    C0, K0 = np.zeros_like(M), np.zeros_like(M)
    M[:nv, :nv], C0[:nv, :nv], K0[:nv, :nv] = vehicle.M, vehicle.C, vehicle.K
    M[nv:, nv:], C0[nv:, nv:], K0[nv:, nv:] = (X.toarray() for X in (structure.M, structure.C, structure.K))
    k, c, G = problem.axle_stiffness, problem.axle_damping, vehicle.axle_loads
    dofs, _ = structure.contact
    slopes = structure.contact_slopes
    xdot = problem.axle_velocities
    s = problem.scheme
    am, af, gamma, beta, dt = s["alpha_m"], s["alpha_f"], s["gamma"], s["beta"], problem.dt

    def system(j):
        C, K, b = C0.copy(), K0.copy(), np.zeros(nv + ns)
        B = structure.contact_columns(j).toarray()
        for a in range(vehicle.n_axles):
            d = np.zeros(nv + ns)
            d[vehicle.wheel_dofs[a]] = 1.0
            d[nv:] = -B[:, a]
            n_slope = np.zeros(nv + ns)
            np.add.at(n_slope, nv + dofs[j, a], slopes[j, a])
            C += c[a] * np.outer(d, d)
            K += k[a] * np.outer(d, d) - c[a] * xdot[j, a] * np.outer(d, n_slope)
            b += d * (k[a] * r[j, a] + c[a] * rdot[j, a])
            b[nv:] -= G[a] * B[:, a]
        return C, K, b

    x, v, a = (np.zeros(nv + ns) for _ in range(3))
    C_prev, K_prev, _ = system(0)
    b_prev = np.zeros(nv + ns)
    X = [x]
    for j in range(1, problem.n_steps + 1):
        C, K, b = system(j)
        x_tilde = x + dt * v + dt**2 * (0.5 - beta) * a
        v_tilde = v + dt * (1 - gamma) * a
        lhs = (1 - am) * M + (1 - af) * (gamma * dt * C + beta * dt**2 * K)
        rhs = ((1 - af) * b + af * b_prev - am * M @ a - (1 - af) * (C @ v_tilde + K @ x_tilde)
               - af * (C_prev @ v + K_prev @ x))
        a_new = np.linalg.solve(lhs, rhs)
        x, v, a = x_tilde + beta * dt**2 * a_new, v_tilde + gamma * dt * a_new, a_new
        C_prev, K_prev, b_prev = C, K, b
        X.append(x)
    return np.array(X)


@pytest.mark.parametrize("rho_inf", [1.0, 0.8])
def test_tyre_damping_on_the_track_is_the_monolithic_time_varying_system(rho_inf):
    """A quarter car with a tyre dashpot (c = 5e4 N·s/m) on the track: the direct solver
    (the damped compatibility system of :func:`_damped_forces`, with the convective term
    of the wheel moving over the deflected rail) against the whole system at once:
    measured 1.1e-12 (Newmark) and 6.5e-13 (ρ∞ = 0.8) of the peak; leaving out the
    convective term c·ẋ·w′ would give 6e-5, the undamped crossing 2.2e-2 and 9.5e-3."""
    from test_track_crossing import monolithic_crossing

    from vbi.solvers.excitation import evaluate_profile_rate

    beam = vbi.Beam(4.0, 2.0e9, 5.0e3, n_elements=4, damping=0.02)
    problem = vbi.Problem(vbi.quarter_car(), beam, speed=30.0, contact_stiffness=2.0e8, dt=0.004,
                          approach=1.0, taper=1.0, track=TRACK, rho_inf=rho_inf, contact_damping=5e4,
                          duration=0.25)
    profile = vbi.Irregularity().sample(1, rng=6)[0]
    res = vbi.simulate(problem, profile, outputs=["contact_force"])
    assert res.solver == "direct"
    r, rdot = evaluate(problem, profile), evaluate_profile_rate(problem, profile)
    with threadpool_limits(limits=1):
        X = damped_monolithic_crossing(problem, r, rdot)
        undamped = monolithic_crossing(problem.replace(contact_damping=0.0), r)
    nv = problem.vehicle.n_dof
    Z = res.structure_history
    assert np.max(np.abs(X[:, nv:] - Z)) < 1e-11 * np.max(np.abs(Z))
    # the dashpot matters: the undamped crossing is another one
    assert np.max(np.abs(undamped[:, nv:] - Z)) > 1e-3 * np.max(np.abs(Z))


def test_tyre_damping_on_the_track_in_the_random_methods():
    """Marching ETDM, PEM and Monte Carlo with a tyre dashpot on the track.

    * PEM (256 frequencies) within 1.5 % of ETDM's peak std (measured 0.13 … 0.76 %);
    * the dashpot matters: it changes the contact force std by more than 10 % (measured 31 %);
    * Monte Carlo with 4 samples is the std of direct runs over the same samples (drawn
      with their slopes, which the dashpot needs) to 1e-9: the engine, not the statistics;
    * Monte Carlo with N = 400 samples (0.8 s) against ETDM: a sample std's standard error
      is SE = 1/√(2(N − 1)) = 3.5 %; every instant where std > 5 % of its peak within 4.5 SE,
      the RMS over them within 2 SE (measured with rng=8: max 3.1 SE, RMS 1.0 … 1.4 SE).
    """
    beam = vbi.Beam(6.0, 3e9, 6e3, n_elements=6, damping=0.02)
    problem = vbi.Problem(vbi.quarter_car(), beam, speed=30.0, contact_stiffness=2.0e8, dt=0.004,
                          approach=1.5, taper=1.5, track=TRACK, contact_damping=5e4, rho_inf=0.8)
    spectrum = vbi.German("low", wavelengths=(1.0, 120.0))
    outputs = ["bridge_midspan", "contact_force", "z_s_acc"]
    etdm = vbi.etdm(problem, spectrum, outputs=outputs)
    pem = vbi.pem(problem, spectrum, outputs=outputs, n_frequencies=256)
    for name in outputs:
        assert np.max(np.abs(pem.std[name] - etdm.std[name])) < 1.5e-2 * np.max(etdm.std[name]), name
    undamped = vbi.etdm(problem.replace(contact_damping=0.0), spectrum, outputs=["contact_force"])
    assert np.max(np.abs(undamped.std["contact_force"] - etdm.std["contact_force"])) > 0.1 * np.max(
        etdm.std["contact_force"])
    mc = vbi.monte_carlo(problem, spectrum, n_samples=4, rng=8, outputs=outputs, batch_size=4, progress=False)
    assert mc.info["solver"] == "direct"
    r, _, slope = batch_irregularity(problem, spectrum, batch_seeds(8, 1)[0][0], 4, slope=True)
    runs = vbi.simulate(problem, r, outputs=outputs, profile_slope=slope)
    for name in outputs:
        np.testing.assert_allclose(mc.std[name], runs[name].std(axis=0, ddof=1), rtol=1e-9, atol=1e-15)
    n = 400
    mc = vbi.monte_carlo(problem, spectrum, n_samples=n, rng=8, outputs=outputs, progress=False)
    se = 1 / np.sqrt(2 * (n - 1))
    for name in outputs:
        ref = etdm.std[name]
        sel = ref > 0.05 * ref.max()
        ratio = mc.std[name][sel] / ref[sel] - 1
        assert np.max(np.abs(ratio)) < 4.5 * se, name
        assert np.sqrt(np.mean(ratio**2)) < 2 * se, name


def test_engines_that_put_the_wheels_on_the_deck_refuse_a_track():
    from vbi.solvers.crossing import newton_crossing

    problem = coach_problem(contact="loss", dt=0.004)
    for call in (lambda: newton_crossing(problem, PROFILE),
                 lambda: vbi.reduced_monte_carlo(problem, vbi.German("low"), n_samples=2, rng=0),
                 lambda: vbi.etdm(problem, vbi.German("low"), linearization="gaussian")):
        with pytest.raises((ValueError, NotImplementedError), match="track|linearise"):
            call()
    with pytest.raises(ValueError, match="solver='newton'"):
        vbi.simulate(problem, PROFILE, solver="direct")
    with pytest.raises(ValueError, match="needs the axle loads"):
        march(problem, lambda j: np.zeros((1, 4)), 1, lambda *a: None, gravity=False)
