"""Physically right crossings: the integrator, the start, the time step, the safety outputs.

Each check is against a closed form or another method on the same discrete equations.
"""

import math
import warnings

import numpy as np
import pytest
from scipy.stats import norm

import vbi
from vbi import Newmark, amplification_matrices, generalized_alpha, paper_problem, simulate
from vbi.stochastic.stationary import stationary_std


# ---------------------------------------------------------------------- generalised-α
def test_rho_inf_one_is_average_acceleration_newmark():
    assert generalized_alpha(1.0) == dict(gamma=0.5, beta=0.25, alpha_m=0.0, alpha_f=0.0)
    p = generalized_alpha(0.8)
    am, af = (2 * 0.8 - 1) / 1.8, 0.8 / 1.8
    assert p["alpha_m"] == pytest.approx(am) and p["alpha_f"] == pytest.approx(af)
    assert p["gamma"] == pytest.approx(0.5 - am + af)
    assert p["beta"] == pytest.approx((1 - am + af) ** 2 / 4)


@pytest.mark.parametrize("rho_inf", [0.0, 0.5, 0.8, 1.0])
def test_spectral_radius_tends_to_rho_inf(rho_inf):
    """Undamped oscillator: the largest |eigenvalue| of one step falls monotonically to ρ∞
    as ωΔt → ∞ (slowly: the limit is a multiple root, the error falls about as
    (ωΔt)^(-2/3)), and the scheme neither grows nor damps much at ωΔt = 0.1."""
    def radius(omega_dt):
        it = Newmark.generalized_alpha(np.array([1.0]), np.array([0.0]), np.array([omega_dt**2]), 1.0,
                                       rho_inf=rho_inf)
        T, _, _ = amplification_matrices(it)
        return np.abs(np.linalg.eigvals(T)).max()

    radii = np.array([radius(w) for w in (1e2, 1e3, 1e4, 1e5, 1e6)])
    assert np.all(np.diff(radii) <= 1e-12) and np.all(radii >= rho_inf - 1e-12)
    assert radii[-1] == pytest.approx(rho_inf, abs=2e-4)
    assert 1 - 1e-3 < radius(0.1) <= 1 + 1e-12
    # at the contact mode of the paper (ωΔt = 22.5) ρ∞ = 0.8 damps to 0.886 per step (spec)
    if rho_inf == 0.8:
        assert radius(22.5) == pytest.approx(0.886, abs=1e-3)


@pytest.mark.parametrize("rho_inf", [0.6, 0.9])
def test_generalized_alpha_is_second_order(rho_inf):
    w, wf, zeta = 2 * np.pi, 3.0, 0.05
    wd = w * np.sqrt(1 - zeta**2)
    X, Y = np.linalg.solve([[w**2 - wf**2, -2 * zeta * w * wf], [2 * zeta * w * wf, w**2 - wf**2]],
                           [1.0, 0.0])
    c1, c2 = -Y, (zeta * w * -Y - X * wf) / wd

    def exact(t):
        return X * np.sin(wf * t) + Y * np.cos(wf * t) + np.exp(-zeta * w * t) * (
            c1 * np.cos(wd * t) + c2 * np.sin(wd * t))

    errors = []
    for n in (200, 400, 800, 1600):
        dt = 2.0 / n
        t = dt * np.arange(n + 1)
        it = Newmark.generalized_alpha(np.array([1.0]), np.array([2 * zeta * w]), np.array([w**2]), dt,
                                       rho_inf=rho_inf)
        Yh, _, _ = it.run(np.sin(wf * t)[:, None])
        errors.append(np.abs(Yh[:, 0] - exact(t)).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.1)


def test_unstable_schemes_are_refused():
    p = paper_problem("simplified", dt=0.05)
    with pytest.raises(ValueError, match=r"rho_inf must be a number in \[0, 1\]"):
        paper_problem(rho_inf=1.5)
    with pytest.raises(ValueError, match=r"gamma must be >= 1/2"):
        vbi.Problem(p.vehicle, p.bridge, 20.0, 2e9, 0.05, gamma=0.4, beta=0.3)
    with pytest.raises(ValueError, match=r"beta must be >= 0.3"):
        vbi.Problem(p.vehicle, p.bridge, 20.0, 2e9, 0.05, gamma=0.6, beta=0.2)
    with pytest.raises(ValueError, match="either rho_inf"):
        vbi.Problem(p.vehicle, p.bridge, 20.0, 2e9, 0.05, gamma=0.6, beta=0.3025, rho_inf=0.9)


@pytest.mark.parametrize("model", ["simplified", "conventional"])
def test_etdm_equals_explicit_map_equals_simulate_with_numerical_damping(model):
    p = paper_problem(model, dt=0.04, rho_inf=0.8)
    sample = vbi.Irregularity().sample(1, rng=11)[0]
    outs = ["bridge_midspan", "body_bounce_acc", "contact_force"]
    stats = vbi.etdm(p, outputs=outs, variant="dense")
    smooth = simulate(p, None, solver="direct", outputs=outs)
    direct = simulate(p, sample, solver="direct", outputs=outs)
    iterated = simulate(p, sample, solver="iteration", outputs=outs)
    for name in outs:
        scale = np.abs(direct[name]).max()
        np.testing.assert_allclose(stats.mean[name], smooth[name],
                                   atol=1e-9 * np.abs(smooth[name]).max() + 1e-300)
        np.testing.assert_allclose(stats.explicit_map.response(name, sample), direct[name], atol=1e-8 * scale)
        np.testing.assert_allclose(iterated[name], direct[name], atol=1e-8 * scale)


# ---------------------------------------------------------------------- approach and taper
def test_paper_scenario_is_the_default():
    p = paper_problem("simplified")
    assert p.approach == 0 and p.taper == 0 and p.rho_inf == 1
    assert np.all(p.irregularity_window == 1)
    np.testing.assert_array_equal(p.axle_positions[0], -p.vehicle.axle_offsets)
    assert p.duration == pytest.approx((p.bridge.length + p.vehicle.length) / p.speed)


def test_approach_and_taper_geometry():
    p = paper_problem("simplified", approach=120.0, taper=30.0)
    np.testing.assert_allclose(p.axle_positions[0], -120.0 - p.vehicle.axle_offsets)
    assert p.duration == pytest.approx((120.0 + p.bridge.length + p.vehicle.length) / p.speed)
    s = p.speed * p.t
    w = p.irregularity_window
    assert w[0] == 0.0 and np.all(w[s >= 30.0] == 1.0)
    np.testing.assert_allclose(w[s < 30.0], 0.5 * (1 - np.cos(np.pi * s[s < 30.0] / 30.0)))
    assert np.all(np.diff(w) >= 0)
    with pytest.raises(ValueError, match="approach must be a finite number >= 0"):
        paper_problem(approach=-1.0)
    with pytest.raises(ValueError, match="taper must be a finite number >= 0"):
        paper_problem(taper=float("nan"))


def test_every_method_sees_the_same_tapered_irregularity():
    """ETDM mean with a mean profile = simulate on it; the explicit map = simulate, with a
    taper and an approach; Monte Carlo and simulate window the same samples."""
    p = paper_problem("conventional", dt=0.04, approach=40.0, taper=25.0)

    def bump(x):
        return 0.004 * np.exp(-(((x - 10.0) / 3.0) ** 2)) + 0.002 * np.sin(0.2 * x)

    outs = ["bridge_midspan", "body_bounce", "contact_force", "wheel_unloading"]
    stats = vbi.etdm(p, outputs=outs, mean_profile=bump, variant="dense")
    ref = simulate(p, bump, solver="direct", outputs=outs)
    for name in outs:
        np.testing.assert_allclose(stats.mean[name], ref[name], atol=1e-9 * np.abs(ref[name]).max())
    sample = vbi.Irregularity().sample(1, rng=5)[0]
    direct = simulate(p, sample, solver="direct", outputs=outs)
    for name in outs:
        np.testing.assert_allclose(stats.explicit_map.response(name, sample), direct[name],
                                   atol=1e-8 * np.abs(direct[name]).max())
    # the taper is applied once: pre-windowed values are not the same as the profile
    raw = sample(p.axle_positions)
    np.testing.assert_allclose(vbi.solvers.evaluate_profile(p, sample), raw * p.irregularity_window[:, None])


def test_marching_equals_dense_with_approach_taper_and_mean():
    p = paper_problem("simplified", dt=0.04, approach=30.0, taper=20.0, rho_inf=0.9)
    outs = ["bridge_midspan_acc", "body_bounce_acc", "contact_force", "Zt1"]

    def ramp(x):
        return 1e-3 * np.cos(0.7 * x)

    dense = vbi.etdm(p, outputs=outs, variant="dense", mean_profile=ramp)
    marching = vbi.etdm(p, outputs=outs, variant="marching", mean_profile=ramp)
    assert marching.info["method"] == "marching" and dense.info["method"] == "dense"
    for name in outs:
        np.testing.assert_allclose(marching.std[name], dense.std[name], atol=1e-8 * dense.std[name].max())
        np.testing.assert_allclose(marching.mean[name], dense.mean[name],
                                   atol=1e-8 * np.abs(dense.mean[name]).max())


@pytest.mark.parametrize("model", ["conventional", "simplified"])
def test_stationary_std_on_the_approach(model):
    """A long approach and a taper: the vehicle reaches the stationary std of the same
    discrete system, derived in the frequency domain (bilinear transform for Newmark)."""
    approach = 300.0
    p = paper_problem(model, approach=approach, taper=20.0)
    p = p.replace(duration=approach / p.speed)  # the front axle reaches the bridge at the end
    outs = ["body_bounce", "body_bounce_acc"]
    reference = stationary_std(p, vbi.Irregularity(), outputs=outs)
    stats = vbi.etdm(p, outputs=outs)
    for name in outs:
        # the start's transient has decayed by e^-10 of the variance; 1e-4 covers it
        assert stats.std[name][-1] == pytest.approx(reference[name], rel=1e-4)


# ---------------------------------------------------------------------- time step and band
def test_resolution_warning_names_the_largest_resolving_dt():
    p = paper_problem("simplified", dt=0.02)
    with pytest.warns(vbi.ResolutionWarning, match=r"Use dt <= 0.007854 s"):
        vbi.etdm(p, outputs=["body_bounce"])
    with pytest.warns(vbi.ResolutionWarning):
        vbi.monte_carlo(p, n_samples=2, outputs=["body_bounce"], solver="direct", progress=False)
    resolved = paper_problem("simplified", dt=0.0075, approach=40.0, taper=20.0)
    assert resolved.resolved_dt(10.0) == pytest.approx(math.pi / (2 * 20 * 10))
    with warnings.catch_warnings():
        warnings.simplefilter("error", vbi.ResolutionWarning)
        assert resolved.check_resolution(10.0)
    # a resolving dt with the paper's start: the start's ringing is named instead
    with pytest.warns(vbi.ResolutionWarning, match="paper's start"):
        assert not resolved.replace(approach=0.0, taper=0.0).check_resolution(10.0)


# ---------------------------------------------------------------------- safety outputs
def test_wheel_unloading_and_its_exceedance():
    p = paper_problem("conventional", dt=0.04)
    sample = vbi.Irregularity().sample(1, rng=3)[0]
    res = simulate(p, sample, solver="direct", outputs=["contact_force", "wheel_unloading"])
    np.testing.assert_allclose(res["wheel_unloading"], -res["contact_force"] / p.vehicle.axle_loads)
    stats = vbi.etdm(p, outputs=["contact_force", "wheel_unloading"])
    G = p.vehicle.axle_loads
    np.testing.assert_allclose(stats.std["wheel_unloading"], stats.std["contact_force"] / G)
    np.testing.assert_allclose(stats.mean["wheel_unloading"], -stats.mean["contact_force"] / G)
    P = stats.exceedance("wheel_unloading", 0.6)
    mu, sd = stats.mean["wheel_unloading"], stats.std["wheel_unloading"]
    live = sd > 0
    np.testing.assert_allclose(P[live], norm.sf(0.6, loc=mu[live], scale=sd[live]), rtol=1e-12)
    assert np.all(P[~live] == 0.0) and P.shape == mu.shape
    with pytest.raises(KeyError, match="no statistics for 'Zc'"):
        stats.exceedance("Zc", 0.1)


# ---------------------------------------------------------------------- immutability
def test_models_are_immutable_and_derive_variants():
    p = paper_problem("simplified", dt=0.05)
    x0 = p.axle_positions.copy()
    with pytest.raises(AttributeError, match=r"Problem is immutable .* \.replace\(speed=\.\.\.\)"):
        p.speed = 40.0
    with pytest.raises(AttributeError, match="Beam is immutable"):
        p.bridge.EI = 1.0
    with pytest.raises(AttributeError, match="VehicleModel is immutable"):
        p.vehicle.M = np.eye(10)
    faster = p.replace(speed=40.0)
    assert faster.speed == 40.0 and p.speed == 20.0
    np.testing.assert_array_equal(p.axle_positions, x0)
    assert faster.n_steps < p.n_steps
    finer = p.bridge.replace(n_elements=20)
    assert finer.n_elements == 20 and p.bridge.n_elements == 50
    with pytest.raises(ValueError, match=r"replace: unknown argument\(s\) \['sped'\]"):
        p.replace(sped=3.0)


def test_memory_guard_reads_available_memory():
    from vbi.stochastic.memory import available_memory

    info = {}
    with open("/proc/meminfo") as f:
        for line in f:
            key, value = line.split(":")
            info[key] = int(value.split()[0]) * 1024
    assert available_memory() == pytest.approx(info["MemAvailable"], rel=0.05)
