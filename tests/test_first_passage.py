"""Lag-one covariances from ETDM, discrete upcrossing rates and first-passage bounds.

Checked against the bivariate normal of SciPy, between dense and marching ETDM, and
against seeded Monte Carlo of the same discrete system: the expected number of discrete
upcrossings E[N⁺] = Σ_j P[X(t_{j−1}) ≤ b < X(t_j)] is exact for the Gaussian linear
system, so ETDM and the Monte Carlo mean count must agree within sampling error.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy.stats import multivariate_normal

import vbi
from vbi.stochastic.statistics import bivariate_normal_upper

OUTS = ["body_bounce_acc", "bridge_midspan", "wheel_unloading"]


@pytest.fixture(scope="module")
def crossing():
    """Simplified vehicle, 40 m approach and 20 m taper, Δt = 0.01 s (the band is not
    resolved for the wheels, which does not matter for the identities tested here)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", vbi.ResolutionWarning)
        p = vbi.paper_problem("simplified", approach=40.0, taper=20.0, dt=0.01)
        dense = vbi.etdm(p, outputs=OUTS, method="dense")
        marching = vbi.etdm(p, outputs=OUTS, method="marching")
        mc = vbi.monte_carlo(p, n_samples=1000, seed=4, outputs=OUTS, keep_samples=True, progress=False,
                             solver="direct")
    return p, dense, marching, mc


def test_bivariate_upper_orthant_equals_scipy():
    rng = np.random.default_rng(0)
    cases = [(0.0, 0.0, 0.5), (0.0, 0.0, -0.7), (0.0, 1.0, 0.3), (1.0, 0.0, -0.3), (0.0, -1.0, 0.9),
             (-2.0, 0.0, 0.99), (3.0, 3.0, 0.9999), (2.5, 2.6, 0.999999), (-1.0, 2.0, 0.0)]
    random = np.c_[rng.normal(0, 2, 100), rng.normal(0, 2, 100), rng.uniform(-0.999, 0.999, 100)]
    cases += [tuple(v) for v in random]
    h, k, rho = map(np.array, zip(*cases))
    got = bivariate_normal_upper(h, k, rho)
    ref = [multivariate_normal(mean=[0, 0], cov=[[1, r], [r, 1]]).cdf([-a, -b]) for a, b, r in cases]
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12)


def test_lag_covariance_dense_equals_marching(crossing):
    """To the accuracy of the two factors: the dense pivoted Cholesky truncates at a rank
    whose variance error for the (unresolved) contact outputs is 1e-6; the bound is that
    of the variances themselves."""
    _, dense, marching, _ = crossing
    for name in OUTS:
        scale = np.max(dense.std[name]) ** 2
        var_diff = np.max(np.abs(dense.std[name] ** 2 - marching.std[name] ** 2)) / scale
        lag_diff = np.max(np.abs(dense.lag_covariance[name] - marching.lag_covariance[name])) / scale
        assert lag_diff <= 2.0 * var_diff + 1e-10, name
        assert dense.lag_covariance[name].shape == dense.std[name].shape
        assert np.all(dense.lag_covariance[name][:1] == 0)
    body = "body_bounce_acc"
    assert np.max(np.abs(dense.lag_covariance[body] - marching.lag_covariance[body])) \
        < 1e-9 * np.max(dense.std[body]) ** 2
    # Cauchy–Schwarz: |cov(X_{j−1}, X_j)| <= σ_{j−1} σ_j
    sd, lag = dense.std["bridge_midspan"], dense.lag_covariance["bridge_midspan"]
    assert np.all(np.abs(lag[1:]) <= sd[:-1] * sd[1:] * (1 + 1e-12) + 1e-300)


def test_lag_covariance_agrees_with_monte_carlo(crossing):
    _, dense, _, mc = crossing
    N = mc.n_samples
    for name in ("body_bounce_acc", "bridge_midspan"):
        x = mc.samples[name]
        d = x - x.mean(axis=0)
        prod = d[:, :-1] * d[:, 1:]
        lag_mc = prod.sum(axis=0) / (N - 1)
        se = prod.std(axis=0, ddof=1) / np.sqrt(N)
        lag = dense.lag_covariance[name][1:]
        live = dense.std[name][1:] > 0.05 * np.max(dense.std[name])
        z = np.abs(lag_mc - lag)[live] / se[live]
        assert np.sqrt(np.mean(z**2)) < 1.5 and np.max(z) < 5.0, name


@pytest.mark.parametrize("name, sigmas", [("body_bounce_acc", 2.0), ("bridge_midspan", 2.0),
                                          ("wheel_unloading", 1.0)])
def test_expected_upcrossings_equal_the_monte_carlo_count(crossing, name, sigmas):
    _, dense, _, mc = crossing
    level = float(np.max(dense.mean[name] + sigmas * dense.std[name]))
    fp = dense.first_passage(name, level)
    x = mc.samples[name]
    N = x.shape[0]
    count = (((x[:, :-1] <= level) & (x[:, 1:] > level)).reshape(N, -1).sum(axis=1)
             + (x[:, 0] > level).reshape(N, -1).sum(axis=1))
    se = count.std(ddof=1) / np.sqrt(N)
    assert abs(count.mean() - (fp.initial + fp.expected_upcrossings)) < 4.0 * se, (count.mean(), fp)
    # the bound holds for the Monte Carlo probability of exceeding at some step
    exceeded = np.mean(np.any((x > level).reshape(N, -1), axis=1))
    assert exceeded <= fp.upper_bound + 3.0 * np.sqrt(exceeded * (1 - exceeded) / N) + 1e-12
    assert 0.0 <= fp.poisson <= fp.upper_bound <= 1.0
    assert fp.rate.shape == dense.mean[name].shape and not fp.rate.flags.writeable


def test_upcrossings_of_deterministic_stretches_and_bad_input(crossing):
    p, dense, _, mc = crossing
    # on the approach, before the taper starts, the response is deterministic (σ = 0)
    rate = dense.upcrossings("body_bounce_acc", 1e-6)
    assert np.all(rate[dense.std["body_bounce_acc"] == 0] == 0)
    assert np.all((rate >= 0) & (rate <= 1))
    with pytest.raises(ValueError, match="lag-one covariance"):
        mc.upcrossings("body_bounce_acc", 0.1)
    with pytest.raises(KeyError, match="no statistics"):
        dense.first_passage("nope", 0.1)
    with pytest.raises(ValueError, match="finite"):
        dense.upcrossings("body_bounce_acc", np.nan)
