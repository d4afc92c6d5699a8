"""Random vibration with a track: marching ETDM against the covariance of the definition,
Monte Carlo and PEM."""

import numpy as np
import pytest
from definition import std_by_definition

import vbi

SPECTRUM = vbi.German("low", wavelengths=(1.0, 120.0))
OUTPUTS = ["bridge_midspan", "contact_force", "rail@3.3_acc", "sleeper@-0.6", "z_s_acc"]


@pytest.fixture(scope="module")
def problem():
    """A quarter car over a 6 m span on the ballasted track, from the static equilibrium."""
    beam = vbi.Beam(6.0, 3e9, 6e3, n_elements=6, damping=0.02)
    return vbi.Problem(vbi.quarter_car(), beam, speed=30.0, contact_stiffness=2.0e8, dt=0.004,
                       approach=1.5, taper=1.5, track=vbi.Track.ballasted(), start="static")


@pytest.fixture(scope="module")
def etdm(problem):
    return vbi.etdm(problem, SPECTRUM, outputs=OUTPUTS)


def test_marching_etdm_with_a_track_equals_the_covariance_of_the_definition(problem, etdm):
    """cov(r̃) assembled from R_W (pivoted Cholesky) pushed through the explicit map of the
    track crossing, built column by column from unit irregularities at every (t_j, axle)."""
    assert etdm.info["method"] == "marching"
    reference = std_by_definition(problem, SPECTRUM, OUTPUTS)
    for name in OUTPUTS:
        std = reference[name]
        err = np.max(np.abs(std - etdm.std[name])) / np.max(etdm.std[name])
        assert err < 1e-8, name  # measured 2e-12 … 6e-10


def test_etdm_means_are_the_smooth_crossing(problem, etdm):
    smooth = vbi.simulate(problem, solver="direct", outputs=OUTPUTS)
    for name in OUTPUTS:
        assert np.max(np.abs(etdm.mean[name] - smooth[name])) <= 1e-12 * np.max(np.abs(smooth[name])), name


def test_monte_carlo_agrees_with_etdm_within_sampling_error(problem, etdm):
    """N = 400: max 9.2 % (2.6 standard errors), RMS 0.7 … 3.5 % over the outputs."""
    n = 400
    mc = vbi.monte_carlo(problem, SPECTRUM, n_samples=n, rng=3, solver="direct", outputs=OUTPUTS,
                         batch_size=200, progress=False)
    se = 1 / np.sqrt(2 * (n - 1))  # standard error of a sample standard deviation, 3.5 %
    for name in OUTPUTS:
        ref = etdm.std[name]
        sel = ref > 0.05 * ref.max()
        ratio = mc.std[name][sel] / ref[sel] - 1
        assert np.max(np.abs(ratio)) < 4.5 * se, name
        assert np.sqrt(np.mean(ratio**2)) < 2 * se, name


def test_pem_converges_to_etdm(problem, etdm):
    """Worst output and instant: 8.3 % of the peak std with 64 frequencies, 0.76 % with 256."""
    errors = []
    for k in (64, 256):
        pem = vbi.pem(problem, SPECTRUM, outputs=OUTPUTS, n_frequencies=k)
        errors.append(max(np.max(np.abs(pem.std[s] - etdm.std[s])) / np.max(etdm.std[s]) for s in OUTPUTS))
    assert errors[1] < errors[0] / 4 and errors[1] < 2e-2
