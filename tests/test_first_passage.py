"""Lag-one covariances from ETDM, discrete upcrossing rates and first-passage bounds.

Checked against the bivariate normal of SciPy, between dense and marching ETDM, and
against seeded Monte Carlo of the same discrete system: the expected number of discrete
upcrossings E[N⁺] = Σ_j P[X(t_{j−1}) ≤ b < X(t_j)] is exact for the Gaussian linear
system, so ETDM and the Monte Carlo mean count must agree within sampling error.
"""

from __future__ import annotations

import math
import warnings

import mpmath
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
        dense = vbi.etdm(p, outputs=OUTS, variant="dense")
        marching = vbi.etdm(p, outputs=OUTS, variant="marching")
        mc = vbi.monte_carlo(p, n_samples=1000, rng=4, outputs=OUTS, keep_samples=True, progress=False,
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
    # ρ = ±1 in closed form
    assert bivariate_normal_upper(1.0, 1.5, 1.0) == pytest.approx(0.5 * math.erfc(1.5 / math.sqrt(2)),
                                                                  rel=1e-15)
    # V = −U: P[U > −1.5, −U > −1] = P[−1.5 < U < 1]; and P[U > −1, −U > 1.5] = 0
    assert bivariate_normal_upper(-1.5, -1.0, -1.0) == pytest.approx(
        0.5 * math.erfc(-1.5 / math.sqrt(2)) + 0.5 * math.erfc(-1.0 / math.sqrt(2)) - 1.0, rel=1e-14)
    assert bivariate_normal_upper(-1.0, 1.5, -1.0) == 0.0
    inf = np.inf
    np.testing.assert_array_equal(bivariate_normal_upper([inf, 0.3, -inf, -inf], [0.3, inf, -inf, 0.0], 0.5),
                                  [0.0, 0.0, 1.0, 0.5])
    for bad in ((0.0, 0.0, 1.2), (np.nan, 0.0, 0.5)):
        with pytest.raises(ValueError, match="rho must lie|NaN"):
            bivariate_normal_upper(*bad)


def _orthant_by_quadrature(h, k, rho):
    """P[U > h, V > k] = ∫_h^∞ φ(u) Q((k − ρu)/√(1 − ρ²)) du to 40 digits (mpmath)."""
    with mpmath.workdps(40):
        h, k, rho = mpmath.mpf(h), mpmath.mpf(k), mpmath.mpf(rho)
        s = mpmath.sqrt(1 - rho**2)
        step = (k * rho if rho > 0 else h)  # where the conditional tail turns on
        points = sorted({h, max(h, step), max(h, step) + 1, max(h, step) + 6})
        return float(mpmath.quad(lambda u: mpmath.npdf(u) * mpmath.ncdf(-(k - rho * u) / s),
                                 points + [mpmath.inf]))


def test_bivariate_upper_orthant_keeps_relative_accuracy_in_the_far_tail():
    """Both levels in the same tail (an upcrossing far above the mean): relative accuracy;
    one moderate and one far out: Owen's terms of size Φ(−1) cancel to ~1e-17 absolute."""
    same_tail = [(6.0, 6.0, 0.5), (8.0, 8.0, 0.9), (9.0, 9.0, 0.999), (7.0, 7.2, 0.99), (5.0, 5.0, 0.9999),
                 (8.0, -8.0, 0.5), (-8.0, 8.0, -0.5)]
    for h, k, r in same_tail:
        assert float(bivariate_normal_upper(h, k, r)) == pytest.approx(_orthant_by_quadrature(h, k, r),
                                                                       rel=1e-10), (h, k, r)
    for h, k, r in [(-1.0, 8.0, 0.3), (8.0, -1.0, 0.3), (0.0, 8.0, 0.9), (8.0, 0.0, 0.2)]:
        assert abs(float(bivariate_normal_upper(h, k, r)) - _orthant_by_quadrature(h, k, r)) < 1e-16


def test_expected_upcrossings_of_a_stationary_process_far_above_the_mean():
    """A stationary Gaussian sequence with lag-one correlation ρ: E[N⁺] = n·P[X0 <= b < X1],
    relative to 40-digit quadrature also 8σ above the mean."""
    n, rho = 2000, 0.999
    for level in (3.0, 8.0):
        stats = vbi.Statistics(t=np.arange(n + 1.0), mean={"x": np.zeros(n + 1)}, std={"x": np.ones(n + 1)},
                               method="etdm", lag_covariance={"x": np.r_[0.0, np.full(n, rho)]})
        fp = stats.first_passage("x", level)
        tail = 0.5 * math.erfc(level / math.sqrt(2))
        expected = n * (tail - _orthant_by_quadrature(level, level, rho))
        assert fp.expected_upcrossings == pytest.approx(expected, rel=1e-8), level
        assert fp.initial == pytest.approx(tail, rel=1e-14)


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
