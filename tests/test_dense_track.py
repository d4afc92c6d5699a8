"""Dense ETDM (the explicit map) with a track and from the static start: against the
covariance of the definition, marching ETDM, the smooth crossing and Monte Carlo."""

import numpy as np
import pytest
from definition import map_by_definition

import vbi
from vbi.stochastic.covariance import irregularity_covariance_factor

SPECTRUM = vbi.German("low", wavelengths=(4.0, 120.0))  # v·Ω_max·Δt = 1.26 < π/2
OUTPUTS = ["bridge_midspan", "bridge@3.0_acc", "contact_force", "rail@4.0", "sleeper@-1.2",
           "body_bounce", "body_bounce_acc"]


def coach_on_track(start="static", **kw):
    """One coach (10 DOF, 4 axles) on the ballasted track over an 8 m span, 3 modes, Δt = 16 ms."""
    beam = vbi.Beam(8.0, 1.0e10, 1.0e4, n_elements=4, damping=0.02)
    options = dict(speed=50.0, contact_stiffness=2e9, dt=0.016, approach=1.0, taper=1.0,
                   track=vbi.Track.ballasted(), start=start, n_modes=3) | kw
    return vbi.Problem(vbi.vehicle_model("conventional"), beam, **options)


@pytest.fixture(scope="module")
def problem():
    return coach_on_track()


@pytest.fixture(scope="module")
def dense(problem):
    # rank_rtol 1e-14: the default 1e-12 drops pivots of cov(r) that move the contact-force
    # std by up to ~3e-8 of its peak (measured on a quarter car on this track)
    return vbi.etdm(problem, SPECTRUM, outputs=OUTPUTS, variant="dense", rank_rtol=1e-14)


def test_dense_with_a_track_equals_the_covariance_of_the_definition(problem, dense):
    """std² = diag(M cov(r̃) Mᵀ), M built by the engine from unit irregularities and cov(r̃)
    from R_W (its pivoted Cholesky factor to 1e-14): measured ≤ 1.3e-12 of each peak (2e-11 for
    the contact force with the default rank_rtol = 1e-12)."""
    assert dense.info["method"] == "dense"
    U = irregularity_covariance_factor(problem, SPECTRUM, rtol=1e-14)
    for name, M in map_by_definition(problem, OUTPUTS).items():
        std = np.sqrt(((M @ U) ** 2).sum(axis=-1))
        assert np.max(np.abs(dense.std[name] - std)) <= 1e-8 * np.max(std), name


def test_dense_with_a_track_equals_marching(problem, dense):
    """Two engines: the explicit map (impulse responses of the structure, triangular solve)
    and the coupled solver marching the spectrum's quadrature columns; measured ≤ 1.3e-12 of
    each peak (std), ≤ 1e-16 (means: both are the smooth crossing)."""
    marching = vbi.etdm(problem, SPECTRUM, outputs=OUTPUTS, variant="marching", factor_rtol=1e-10)
    for name in OUTPUTS:
        ref = marching.std[name]
        assert np.max(np.abs(dense.std[name] - ref)) <= 1e-8 * np.max(ref), name
        assert np.max(np.abs(dense.mean[name] - marching.mean[name])) <= 1e-10 * np.max(
            np.abs(marching.mean[name])), name


def test_dense_means_are_the_smooth_crossing_from_the_static_state(problem, dense):
    """The static start shifts the mean only: it is the smooth crossing, t_0 included (the
    static state; there the std is zero)."""
    smooth = vbi.simulate(problem, solver="direct", outputs=OUTPUTS)
    for name in OUTPUTS:
        ref = smooth[name]
        assert np.max(np.abs(dense.mean[name] - ref)) <= 1e-10 * np.max(np.abs(ref)), name
        assert np.all(dense.std[name][0] == 0.0)
    assert dense.mean["sleeper@-1.2"][0] < 0  # the static state: the sleeper under the coach is down


def test_monte_carlo_agrees_with_dense_etdm_within_sampling_error(problem, dense):
    """N = 200 samples: a sample std's standard error is SE = 1/√(2(N − 1)) = 5.0 % (Gaussian
    response); bound: every instant where std > 5 % of its peak within 4.5 SE, the RMS over
    those instants within 2 SE (measured: max 2.2 SE, RMS ≤ 1.3 SE)."""
    n = 200
    mc = vbi.monte_carlo(problem, SPECTRUM, n_samples=n, rng=5, solver="direct", outputs=OUTPUTS,
                         progress=False)
    se = 1 / np.sqrt(2 * (n - 1))
    for name in OUTPUTS:
        ref = dense.std[name]
        sel = ref > 0.05 * ref.max()
        ratio = mc.std[name][sel] / ref[sel] - 1
        assert np.max(np.abs(ratio)) < 4.5 * se, name
        assert np.sqrt(np.mean(ratio**2)) < 2 * se, name


@pytest.mark.parametrize("start, rho_inf", [("zero", 0.8), ("static", 1.0)])
def test_the_map_with_a_track_reproduces_a_simulated_crossing(start, rho_inf):
    """``explicit_map(...).response`` on one sample profile = ``vbi.simulate`` on it: the
    zero start with generalised-α (the loads at t_{j−1} enter through α_f) and the static
    start with Newmark. Measured ≤ 2.2e-13 of each peak."""
    problem = coach_on_track(start, rho_inf=rho_inf, approach=0.5, taper=0.5)
    names = ["bridge_midspan", "rail@1.0_acc", "contact_force", "body_pitch"]
    emap = vbi.explicit_map(problem, outputs=names)
    sample = SPECTRUM.sample(1, rng=2, length=60.0)
    sim = vbi.simulate(problem, sample, solver="direct", outputs=names)
    for name in names:
        got, ref = emap.response(name, sample), sim[name]  # (1, n + 1) or (1, n + 1, n_axles)
        assert got.shape == ref.shape
        assert np.max(np.abs(got - ref)) <= 1e-10 * np.max(np.abs(ref)), name


def test_a_structure_output_the_map_was_not_built_with_is_refused(problem):
    emap = vbi.explicit_map(coach_on_track("zero", approach=0.5, taper=0.5),
                            outputs=["bridge_midspan"])
    with pytest.raises(ValueError, match="rail@2.0"):
        emap.response("rail@2.0", lambda x: 0.0 * x)
    assert emap.response("body_bounce", lambda x: 0.0 * x).shape == (emap.n_steps + 1,)


def test_dense_from_the_static_start_without_a_track_equals_marching():
    """The paper's vehicle and beam from the static equilibrium (coarse Δt): dense = marching
    to 1e-8 of each peak (marching's quadrature to 1e-10; measured ≤ 5.6e-12), means = the
    smooth crossing (measured: equal)."""
    problem = vbi.paper_problem("simplified", dt=0.05, n_elements=10).replace(start="static")
    names = ["bridge_midspan", "body_bounce_acc", "contact_force"]
    with pytest.warns(vbi.ResolutionWarning):
        dense = vbi.etdm(problem, outputs=names, variant="dense", rank_rtol=1e-14)
        marching = vbi.etdm(problem, outputs=names, variant="marching", factor_rtol=1e-10)
    smooth = vbi.simulate(problem, solver="direct", outputs=names)
    for name in names:
        assert np.max(np.abs(dense.std[name] - marching.std[name])) <= 1e-8 * np.max(marching.std[name])
        assert np.max(np.abs(dense.mean[name] - smooth[name])) <= 1e-10 * np.max(np.abs(smooth[name]))


@pytest.mark.parametrize("with_track", [False, True])
def test_dense_with_rigid_contact_equals_marching(with_track):
    """contact="rigid": the explicit map without the 1/k term (Problem.contact_compliance = 0),
    with and without a track, against marching ETDM. Measured: std within 3.1e-11 (no
    track) and 2.5e-12 (track) of each output's peak, means within 6.3e-12 (the body
    acceleration, the output most sensitive to the factors' truncation at 1e-14 and 1e-10)."""
    kw = dict(contact="rigid", rho_inf=0.8, start="zero")
    problem = coach_on_track(**kw) if with_track else coach_on_track(**kw).replace(track=None)
    names = ["bridge_midspan", "contact_force", "body_bounce_acc"]
    d = vbi.etdm(problem, SPECTRUM, outputs=names, variant="dense", rank_rtol=1e-14)
    m = vbi.etdm(problem, SPECTRUM, outputs=names, variant="marching", factor_rtol=1e-10)
    for name in names:
        peak = m.std[name].max()
        assert np.max(np.abs(d.std[name] - m.std[name])) <= 1e-8 * peak, name
        scale = np.abs(m.mean[name]).max()
        np.testing.assert_allclose(d.mean[name], m.mean[name], rtol=0, atol=1e-10 * scale)


def test_the_explicit_map_refuses_a_nonlinear_problem():
    """A map F = A r + B exists for linear problems only: a nonlinear contact law (with or
    without a track) or Bouc–Wen elements are refused before anything is built."""
    with pytest.raises(ValueError, match="contact='loss'"):
        vbi.explicit_map(coach_on_track(contact="loss"))
    with pytest.raises(ValueError, match="Bouc–Wen"):
        vbi.explicit_map(vbi.paper_problem("simplified", dt=0.1, secondary=vbi.BoucWen()))
