"""Bouc–Wen vehicle elements with a track: Newton on the element and contact forces together.

Tolerances, as measured (one coach over a 16 m span at 40 m/s, Δt = 0.004 s):

* elastic elements (β = 0, γ = 1e-12: dz/dΔ = 1 − 1e-12·abs(z)/Δ_y, so z = Δ to about
  1e-12 relative, z_u = 7.5e9 m) against the linear vehicle: measured 5e-15 (wheel) …
  2.6e-12 (body acceleration, small next to the wheel's) of each history's peak, asserted
  1e-10. A literal Δ_y = 1e9 m does not serve: the residual scale of the elements is
  k·Δ_y (1.8e14 N), so Newton would accept its start h_{j−1} at tol = 1e-10;
* α = 1 (the exact-linear path, one update from zero) against the linear vehicle: measured
  3e-15 … 1.4e-12, asserted 1e-10;
* Monte Carlo (batches of 2) against per-sample runs: measured 2e-14 … 1.3e-12 of each
  history's peak, the largest for the body acceleration; the linear vehicle on the same
  track (solver="direct", no Newton) shows the same 1.3e-12: a batch's linear algebra
  (several right-hand sides in one solve) rounds differently from one sample's. Asserted 1e-11.
"""

import warnings

import numpy as np
import pytest

import vbi

DECK = vbi.Beam(16.0, 2.0e10, 1.2e4, n_elements=16, damping=0.02)
PROFILE = vbi.Irregularity().sample(1, rng=3)[0]
OUTPUTS = ["bridge_midspan", "contact_force", "body_bounce_acc", "Zw1", "rail@8.0"]
OPTIONS = dict(speed=40.0, contact_stiffness=2e9, dt=0.004, approach=4.0, taper=4.0, rho_inf=0.8)


@pytest.fixture(autouse=True)
def _quiet():
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        yield


def coach(secondary=None, primary=None):
    return vbi.vehicle_model("conventional", secondary=secondary, primary=primary)


def problem(vehicle, track=None, **kw):
    track = vbi.Track.ballasted() if track is None else track
    return vbi.Problem(vehicle, DECK, track=track, **(OPTIONS | kw))


def relative(a, b):
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def stiff_track(scale):
    """Supports ``scale`` times stiffer, track masses ``scale`` times lighter than the default."""
    return vbi.Track.ballasted(pad_stiffness=6.5e7 * scale, ballast_stiffness=1.3775e8 * scale,
                               subballast_stiffness=7.75e7 * scale, rail_mass_per_length=121.28 / scale,
                               sleeper_mass=251.0 / scale, ballast_mass=531.4 / scale)


@pytest.mark.parametrize("element", [vbi.BoucWen(beta=0.0, gamma=1e-12), vbi.BoucWen(alpha=1.0)],
                         ids=["elastic", "alpha-one"])
def test_elastic_elements_on_the_track_are_the_linear_vehicle(element):
    linear = vbi.simulate(problem(coach()), PROFILE, outputs=OUTPUTS)
    p = problem(coach(secondary=element, primary=element))
    res = vbi.simulate(p, PROFILE, outputs=OUTPUTS)
    assert res.solver == "newton" and res.element_names[0] == "secondary_front"
    assert res.newton_iterations[1:].min() >= 1  # Newton ran at every step
    for name in OUTPUTS:
        assert relative(res[name], linear[name]) < 1e-10, name
    ds = res.to_dataset()
    assert list(ds["element"].values) == list(res.element_names)
    np.testing.assert_array_equal(ds["element_z"].values, res.element_z)
    assert ds["newton_iterations"].dims == ("time",)
    # the elements' records: the force of (BW1) with each element's own stiffness
    for e, el in enumerate(p.vehicle.elements):
        np.testing.assert_allclose(res.element_force[:, e],
                                   el.element.force(res.element_deflection[:, e], res.element_z[:, e]))


def test_elastic_elements_with_newmark_on_a_train_and_in_traffic_are_the_linear_ones():
    """Newmark (no generalised-α share of the loads), two cars and two coaches meeting
    (one braking) with α = 1 elements; measured 7e-15 … 2.8e-12, 3e-14 … 6.9e-13 and 2e-14."""
    elastic = vbi.BoucWen(beta=0.0, gamma=1e-12)
    outs = ["bridge_midspan", "contact_force", "body_bounce_acc", "Zw1"]
    linear = vbi.simulate(problem(coach(), rho_inf=1.0), PROFILE, outputs=outs)
    res = vbi.simulate(problem(coach(secondary=elastic), rho_inf=1.0), PROFILE, outputs=outs)
    for name in outs:
        assert relative(res[name], linear[name]) < 1e-10, name
    cars = [vbi.Train.repeat(c, 2, 30.0) for c in (coach(), coach(secondary=vbi.BoucWen(alpha=1.0)))]
    outs = ["bridge_midspan", "car2.Zc_acc", "contact_force"]
    linear, res = (vbi.simulate(problem(train), PROFILE, outputs=outs) for train in cars)
    assert res.element_names[2] == "car2.secondary_front"
    for name in outs:
        assert relative(res[name], linear[name]) < 1e-10, name
    outs = ["bridge_midspan", "contact_force"]
    runs = []
    for car in (coach(), coach(secondary=vbi.BoucWen(alpha=1.0))):
        traffic = [vbi.Moving(car, 40.0, start=0.0),
                   vbi.Moving(car, 30.0, start=20.0, direction=-1, acceleration=-2.0)]
        p = vbi.Problem(traffic, DECK, contact_stiffness=2e9, dt=0.004, track=vbi.Track.ballasted(),
                        rho_inf=0.8, duration=0.8)
        runs.append(vbi.simulate(p, PROFILE, outputs=outs))
    assert runs[1].element_names[2] == "veh2.secondary_front"
    for name in outs:
        assert relative(runs[1][name], runs[0][name]) < 1e-10, name


def test_contact_loss_with_bouc_wen_on_the_track():
    """Untriggered, "loss" takes the linear spring's path exactly (the same Newton start and
    updates); a large irregularity lifts wheels off the rail, and the total wheel force
    G + F never falls below zero."""
    base = problem(coach(secondary=vbi.BoucWen()))
    outs = ["bridge_midspan", "contact_force", "body_bounce_acc"]
    r = lambda x: 2.0 * PROFILE(x)  # noqa: E731
    linear = vbi.simulate(base, r, outputs=outs)
    loss = vbi.simulate(base.replace(contact="loss"), r, outputs=outs)
    G = base.vehicle.axle_loads
    assert np.min(loss["contact_force"] + G) > 0.1 * G.min()
    for name in outs:
        np.testing.assert_array_equal(loss[name], linear[name])
    lifted = vbi.simulate(base.replace(contact="loss"), lambda x: 12.0 * PROFILE(x), outputs=outs)
    total = lifted["contact_force"] + G
    assert np.min(total) >= 0.0 and np.sum(np.any(total <= 0.0, axis=1)) > 10


def test_yielding_elements_on_a_stiff_light_track_tend_to_the_crossing_on_the_deck():
    """The gap to the no-track Newton crossing falls with the track's stiffness until the
    track model's own floor: the continuous rail's bending restraint at the deck ends and
    between sleepers (the linear vehicle has the same floor, compared below)."""
    bw = vbi.BoucWen()
    outs = ["bridge_midspan", "body_bounce_acc", "Zw1"]
    base = vbi.Problem(coach(secondary=bw), DECK, **OPTIONS)
    r = lambda x: 4.0 * PROFILE(x)  # noqa: E731 - the secondary suspensions yield
    ref = vbi.simulate(base, r, outputs=outs)
    assert np.max(np.abs(ref.element_z)) > 0.9 * bw.ultimate_z
    lin_base = base.replace(vehicle=coach())
    lin_ref = vbi.simulate(lin_base, r, solver="direct", outputs=outs)
    gaps, lin_gaps = [], []
    for scale in (1.0, 1e2, 1e4):
        res = vbi.simulate(base.replace(track=stiff_track(scale)), r, outputs=outs)
        gap = {n: relative(res[n], ref[n]) for n in outs}
        gap["z"] = relative(res.element_z, ref.element_z)
        gaps.append(gap)
        lin = vbi.simulate(lin_base.replace(track=stiff_track(scale)), r, solver="direct", outputs=outs)
        lin_gaps.append({n: relative(lin[n], lin_ref[n]) for n in outs})
    # measured (scale 1, 1e2, 1e4): body acceleration 1.9e-2, 6.8e-4, 2.1e-4; wheel 3.7e-2,
    # 1.5e-3, 6.2e-4; element z 5.0e-2, 1.9e-3, 5.0e-4 (1e6 adds nothing: 2.1e-4, 6.1e-4, 4.9e-4)
    for name in ("body_bounce_acc", "Zw1", "z"):
        assert gaps[0][name] > 10 * gaps[1][name] and gaps[1][name] > 2 * gaps[2][name], (name, gaps)
    assert gaps[2]["z"] < 1e-3 and gaps[2]["body_bounce_acc"] < 1e-3
    # the deck's floor (1.2 % from 1e2 on: the rail's bending restraint across the deck ends,
    # which the deck without a track lacks) is the track model's, not the elements': the
    # linear vehicle's is the same to three digits
    assert gaps[0]["bridge_midspan"] > 5 * gaps[2]["bridge_midspan"]
    assert 0.5 < gaps[2]["bridge_midspan"] / lin_gaps[2]["bridge_midspan"] < 2


def test_monte_carlo_with_a_track_and_bouc_wen_is_the_per_sample_crossing():
    p = problem(coach(secondary=vbi.BoucWen()), dt=0.008)
    spectrum = vbi.German("high")
    outs = ["bridge_midspan", "body_bounce_acc", "contact_force"]
    mc = vbi.monte_carlo(p, spectrum, n_samples=4, rng=7, outputs=outs, batch_size=2, keep_samples=True,
                         progress=False)
    assert mc.info["solver"] == "newton"
    from vbi.stochastic.montecarlo import batch_irregularity, batch_seeds
    seeds, _ = batch_seeds(7, 2)
    r = np.concatenate([batch_irregularity(p, spectrum, s, 2)[0] for s in seeds])
    for i in range(4):
        one = vbi.simulate(p, r[i], outputs=outs)
        for name in outs:
            assert relative(mc.samples[name][i], one[name]) < 1e-11, (i, name)
    for name in outs:
        np.testing.assert_allclose(mc.std[name], mc.samples[name].std(axis=0, ddof=1), rtol=1e-9, atol=1e-15)
    # the same seed draws the same statistics (on Dask's scheduler too), another seed others
    again = vbi.monte_carlo(p, spectrum, n_samples=4, rng=7, outputs=outs, batch_size=2, progress=False,
                            client="synchronous")
    other = vbi.monte_carlo(p, spectrum, n_samples=4, rng=8, outputs=outs, batch_size=2, progress=False)
    for name in outs:
        np.testing.assert_array_equal(again.std[name], mc.std[name])
        assert relative(other.std[name][1:], mc.std[name][1:]) > 1e-3


def test_what_bouc_wen_on_a_track_refuses():
    vehicle = coach(secondary=vbi.BoucWen())
    with pytest.raises(NotImplementedError, match="start='static' with Bouc–Wen elements and a track"):
        problem(vehicle, start="static")
    p = problem(vehicle)
    with pytest.raises(ValueError, match="solver='newton'"):
        vbi.simulate(p, PROFILE, solver="direct")
    with pytest.raises(vbi.NewtonConvergenceError, match=r"step 1 \(t = 0.004 s\)"):
        vbi.simulate(p, lambda x: 4.0 * PROFILE(x), max_iterations=1, tol=1e-15)
