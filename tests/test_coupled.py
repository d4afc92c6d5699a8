"""Coupled deterministic analysis: published checks, solver agreement, bad input."""

import numpy as np
import pytest

import vbi
from vbi import PAPER, Beam, Problem, VehicleModel, paper_problem, simulate


def random_profile(seed=0, n=300):
    """A smooth random profile built here, independent of vbi's irregularity module."""
    rng = np.random.default_rng(seed)
    k = rng.uniform(0.02, 2.0, n)
    phase = rng.uniform(0, 2 * np.pi, n)
    amp = np.sqrt(2 * 6e-5 / n) / (1 + k)
    return lambda x: (amp * np.cos(k * np.asarray(x)[..., None] + phase)).sum(-1)


def sprung_mass_problem(n_elements=50, n_steps=2000):
    """Yang & Yau (1997): a 5750 kg sprung mass at 100 km/h over a 25 m beam."""
    Mv, kv, v = 5750.0, 1595e3, 100 / 3.6
    veh = VehicleModel([[Mv]], [[0.0]], [[0.0]], wheel_dofs=["z"], axle_offsets=[0.0],
                       axle_loads=[Mv * 9.81], dof_names=["z"])
    beam = Beam(25.0, 2.87e9 * 2.90, 2303.0, n_elements=n_elements)
    return Problem(veh, beam, speed=v, contact_stiffness=kv, dt=25.0 / v / n_steps)


def test_yang_yau_sprung_mass():
    res = simulate(sprung_mass_problem(), solver="direct", outputs=["bridge_midspan", "z_acc"])
    assert -res["bridge_midspan"].min() == pytest.approx(2.407e-3, rel=0.01)
    assert np.abs(res["z_acc"]).max() == pytest.approx(0.148, rel=0.01)


@pytest.mark.parametrize("model", ["simplified", "conventional"])
def test_iteration_and_direct_agree_on_the_paper_example(model):
    p = paper_problem(model)
    prof = random_profile()
    direct = simulate(p, prof, solver="direct")
    iteration = simulate(p, prof, solver="iteration")
    assert 3 <= iteration.sweeps <= 30
    for name in direct.names:
        a, b = direct[name], iteration[name]
        assert np.abs(a - b).max() <= 1e-8 * np.abs(a).max(), name


def test_smooth_deck_mean_is_downward_and_near_static():
    p = paper_problem("simplified")
    res = simulate(p, None, solver="direct", outputs=["bridge_midspan", "contact_force"])
    G = p.vehicle.axle_loads
    # the whole vehicle at mid-span: static deflection by superposition of four loads
    static = p.bridge.static_deflection(50.0 - p.vehicle.axle_offsets + p.vehicle.length / 2, G, 50.0)
    assert res["bridge_midspan"].min() < 0
    assert res["bridge_midspan"].min() == pytest.approx(static[0], rel=0.1)
    assert res["contact_force"].shape == (p.n_steps + 1, 4)
    assert np.all(res["contact_force"][0] == 0)  # F_0 = 0 by convention


def test_history_names_and_bridge_points():
    p = paper_problem("conventional")
    res = simulate(p, random_profile(1), solver="direct")
    for name in ("bridge_midspan", "body_bounce", "body_bounce_acc", "body_pitch",
                 "body_pitch_acc", "contact_force", "Zt1", "Zw4_acc"):
        assert res[name].shape[0] == p.n_steps + 1
    np.testing.assert_array_equal(res["body_bounce"], res["Zc"])
    np.testing.assert_allclose(res.bridge_displacement(50.0), res["bridge_midspan"], atol=1e-15)
    quarter = simulate(p, random_profile(1), solver="direct", outputs=["bridge@25"])
    np.testing.assert_allclose(quarter["bridge@25"], res.bridge_displacement(25.0), atol=1e-15)


def test_a_batch_of_profiles_equals_single_runs():
    p = paper_problem("simplified", dt=0.04)
    profiles = [random_profile(s) for s in range(3)]
    batch = lambda x: np.stack([f(x) for f in profiles])  # noqa: E731
    res = simulate(p, batch, solver="direct", outputs=["body_bounce_acc"])
    assert res["body_bounce_acc"].shape == (3, p.n_steps + 1)
    single = simulate(p, profiles[2], solver="iteration", outputs=["body_bounce_acc"])
    np.testing.assert_allclose(res["body_bounce_acc"][2], single["body_bounce_acc"],
                               rtol=0, atol=1e-8 * np.abs(single["body_bounce_acc"]).max())


def test_relaxation_still_converges_to_the_same_answer():
    p = paper_problem("simplified", dt=0.04)
    prof = random_profile(3)
    a = simulate(p, prof, solver="iteration", relaxation=0.7, outputs=["bridge_midspan"])
    b = simulate(p, prof, solver="direct", outputs=["bridge_midspan"])
    np.testing.assert_allclose(a["bridge_midspan"], b["bridge_midspan"], atol=1e-8 * 4e-3)


def test_user_vehicles_quarter_car_and_two_axles():
    quarter = VehicleModel(
        M=np.diag([400.0, 40.0]), C=[[1e3, -1e3], [-1e3, 1e3]], K=[[2e4, -2e4], [-2e4, 2e4]],
        wheel_dofs=["wheel"], axle_offsets=[0.0], axle_loads=[440 * 9.81],
        dof_names=["body", "wheel"])
    p = Problem(quarter, Beam(30.0, 1e10, 3000.0, n_elements=10), speed=15.0,
                contact_stiffness=2e5, dt=0.01)
    res = simulate(p, random_profile(4), solver="iteration")
    assert np.isfinite(res["body_acc"]).all()
    assert res["contact_force"].shape == (p.n_steps + 1, 1)


@pytest.fixture(scope="module")
def small_problem():
    return paper_problem("simplified", dt=0.05)


@pytest.mark.parametrize("bad, match", [
    (dict(model="bogus"), "model must be one of"),
    (dict(speed=0.0), "speed must be a finite number > 0"),
    (dict(speed=np.inf), "speed must be a finite number > 0"),
    (dict(dt=-0.01), "dt must be a finite number > 0"),
    (dict(n_elements=1), "n_elements must be an integer >= 2"),
    (dict(M_c=-5.0), "M_c must be a finite number > 0"),
    (dict(K_sz=np.nan), "K_sz must be a finite number > 0"),
    (dict(l_c=0.0), "l_c must be a finite number > 0"),
])
def test_bad_paper_problem_input(bad, match):
    with pytest.raises(ValueError, match=match):
        paper_problem(**bad)


def test_bad_problem_input():
    veh = vbi.vehicle_model("simplified")
    beam = Beam(100.0, 2.658069e12, 6067.0)
    with pytest.raises(ValueError, match="contact_stiffness must be a finite number > 0"):
        Problem(veh, beam, speed=20.0, contact_stiffness=-1.0, dt=0.02)
    with pytest.raises(ValueError, match="vehicle must be a vbi.VehicleModel"):
        Problem("car", beam, speed=20.0, contact_stiffness=1.0, dt=0.02)
    with pytest.raises(ValueError, match="M must have a positive diagonal"):
        VehicleModel([[-1.0]], [[0.0]], [[0.0]], [0], [0.0], [1.0], ["z"])
    with pytest.raises(ValueError, match="M must contain only finite numbers"):
        VehicleModel([[np.nan]], [[0.0]], [[0.0]], [0], [0.0], [1.0], ["z"])
    with pytest.raises(ValueError, match=r"axle_offsets\[0\] must be a finite number >= 0"):
        VehicleModel([[1.0]], [[0.0]], [[0.0]], [0], [-2.0], [1.0], ["z"])
    with pytest.raises(ValueError, match="wheel_dofs: unknown DOF name"):
        VehicleModel([[1.0]], [[0.0]], [[0.0]], ["w"], [0.0], [1.0], ["z"])


def test_bad_profile_and_solver_options(small_problem):
    p = small_problem
    with pytest.raises(ValueError, match="profile must give r\\(x\\) with the shape of x"):
        simulate(p, lambda x: np.zeros(3))
    with pytest.raises(ValueError, match="profile returned NaN"):
        simulate(p, lambda x: np.full(x.shape, np.nan))
    with pytest.raises(ValueError, match="profile\\(x\\) raised"):
        simulate(p, lambda x: 1 / 0)
    with pytest.raises(ValueError, match="solver must be one of"):
        simulate(p, None, solver="magic")
    with pytest.raises(ValueError, match="unknown output 'body_roll'"):
        simulate(p, None, outputs=["body_roll"])
    with pytest.raises(ValueError, match="relaxation must be in"):
        simulate(p, None, relaxation=1.5)


def test_inputs_are_not_mutated():
    M = np.diag([400.0, 40.0])
    M_copy = M.copy()
    params = {"M_c": 30000.0}
    VehicleModel(M, np.zeros((2, 2)), np.zeros((2, 2)), [1], [0.0], [1.0], ["a", "b"])
    vbi.vehicle_model("simplified", params)
    np.testing.assert_array_equal(M, M_copy)
    assert params == {"M_c": 30000.0}
    x_seen = []
    p = paper_problem("simplified", dt=0.1)
    simulate(p, lambda x: x_seen.append(x) or np.zeros_like(x), solver="direct")
    np.testing.assert_array_equal(x_seen[0], p.axle_positions)


def test_paper_parameters_are_shipped_with_printed_values():
    assert PAPER["k"].printed == pytest.approx(2005.540) and PAPER["k"].value == 2.00554e9
    assert PAPER["EI"].printed_unit == "kN/m" and PAPER["EI"].value == 2.658069e12
    assert PAPER["gamma"].value == 1e-4 and PAPER["gamma"].printed_unit == "cm^2*m/rad"
    assert PAPER.group("vehicle")["M_c"] == 34231.0
    v = vbi.vehicle_model("simplified")
    assert v.axle_loads[0] == pytest.approx((34231 + 2 * 2760 + 4 * 1583) * 9.81 / 4)
    np.testing.assert_allclose(v.axle_offsets, [0, 2.5, 23.9, 26.4])
