"""Trains, moving loads, road vehicles and multi-span bridges through every method."""

import numpy as np
import pytest

import vbi
from vbi import simulate


def _close(a, b, rtol):
    np.testing.assert_allclose(a, b, atol=rtol * max(np.abs(b).max(), 1e-300))


def test_moving_load_matches_frybas_closed_form_and_has_no_randomness():
    EI, m, L, v, P = 8.323e9, 2303.0, 25.0, 27.78, 1e5
    beam = vbi.Beam(L, EI, m, n_elements=20)
    p = vbi.Problem(vbi.MovingLoads([0.0], [P]), beam, speed=v, contact_stiffness=1e9, dt=0.002)
    res = simulate(p, None, outputs=["bridge_midspan", "contact_force"])
    t = p.t[p.t <= L / v]
    om, om1 = np.pi * v / L, np.pi**2 / L**2 * np.sqrt(EI / m)
    alpha, v0 = om / om1, 2 * P * L**3 / (np.pi**4 * EI)
    j = np.arange(1, 60)[:, None]
    w = (v0 * (np.sin(j * om * t) - alpha / j * np.sin(j**2 * om1 * t)) * np.sin(j * np.pi / 2)
         / (j**2 * (j**2 - alpha**2))).sum(axis=0)
    peak = w.max()
    np.testing.assert_allclose(-res["bridge_midspan"][: t.size], w, atol=0.01 * peak)
    assert np.all(res["contact_force"] == 0)
    stats = vbi.etdm(p, outputs=["bridge_midspan"])
    np.testing.assert_array_equal(stats.mean["bridge_midspan"], res["bridge_midspan"])
    assert np.all(stats.std["bridge_midspan"] == 0)


def test_hslm_a1_on_a_chain_of_spans_runs_and_superposes():
    """Moving loads are linear: the HSLM-A1 response is the sum of its axles' responses."""
    bridge = vbi.MultiSpanBeam(spans=[20.0, 20.0], EI=1e10, mass_per_length=1.5e4, n_elements_per_span=8)
    train = vbi.hslm(1)
    p = vbi.Problem(train, bridge, speed=60.0, contact_stiffness=1e9, dt=0.01)
    total = simulate(p, None, outputs=["span1_midspan"])["span1_midspan"]
    parts = 0.0
    for d, g in zip(train.axle_offsets[:6], train.axle_loads[:6]):
        single = vbi.Problem(vbi.MovingLoads([d], [g]), bridge, speed=60.0, contact_stiffness=1e9,
                             dt=0.01, duration=p.duration)
        parts = parts + simulate(single, None, outputs=["span1_midspan"])["span1_midspan"]
    # until the 7th axle reaches the bridge only the first six have acted
    reached = p.speed * p.t < train.axle_offsets[6]
    _close(total[reached], parts[reached], 1e-12)


def test_truck_with_its_own_tyre_stiffnesses():
    from vbi.vehicles.road import tyre_stiffness

    truck = vbi.two_axle_truck()
    k = tyre_stiffness("two_axle_truck")
    beam = vbi.Beam(30.0, 5e10, 1.2e4, n_elements=12)
    p = vbi.Problem(truck, beam, speed=20.0, contact_stiffness=k, dt=0.005, approach=10.0, taper=5.0)
    np.testing.assert_array_equal(p.axle_stiffness, k)
    spectrum = vbi.Irregularity()
    sample = spectrum.sample(1, rng=4)[0]
    outs = ["bridge_midspan", "z_b_acc", "contact_force"]
    direct = simulate(p, sample, solver="direct", outputs=outs)
    iterated = simulate(p, sample, solver="iteration", outputs=outs)
    emap = vbi.explicit_map(p, outs)
    for name in outs:
        _close(iterated[name], direct[name], 1e-8)
        _close(emap.response(name, sample), direct[name], 1e-8)
    with pytest.raises(ValueError, match=r"contact_stiffness must have shape \(2,\)"):
        vbi.Problem(truck, beam, speed=20.0, contact_stiffness=[1e6, 1e6, 1e6], dt=0.005)


def test_one_car_train_crosses_like_the_car():
    coach = vbi.vehicle_model("conventional")
    p1 = vbi.paper_problem("conventional", dt=0.04)
    p2 = p1.replace(vehicle=vbi.Train([coach]))
    sample = vbi.Irregularity().sample(1, rng=2)[0]
    a = simulate(p1, sample, solver="direct", outputs=["Zc_acc", "bridge_midspan", "contact_force"])
    b = simulate(p2, sample, solver="direct", outputs=["car1.Zc_acc", "bridge_midspan", "contact_force"])
    np.testing.assert_array_equal(a["Zc_acc"], b["car1.Zc_acc"])
    np.testing.assert_array_equal(a["bridge_midspan"], b["bridge_midspan"])


def test_two_car_train_on_two_continuous_spans_dense_equals_marching():
    coach = vbi.vehicle_model("conventional")
    train = vbi.Train.repeat(coach, 2, car_length=30.0)
    bridge = vbi.MultiSpanBeam(spans=[24.0, 24.0], EI=2.658e11, mass_per_length=1.2e4, continuous=True,
                               n_elements_per_span=8, damping=vbi.ModalDamping(0.02))
    p = vbi.Problem(train, bridge, speed=25.0, contact_stiffness=2.00554e9, dt=0.02,
                    approach=10.0, taper=10.0)
    outs = ["span1_midspan", "span2_midspan_acc", "car1.body_bounce_acc", "car2.body_bounce", "contact_force"]
    dense = vbi.etdm(p, outputs=outs, variant="dense")
    marching = vbi.etdm(p, outputs=outs, variant="marching")
    for name in outs:
        _close(marching.std[name], dense.std[name], 1e-8)
        _close(marching.mean[name], dense.mean[name], 1e-8)
