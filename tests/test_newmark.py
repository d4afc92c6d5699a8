"""Newmark-β against a textbook example, its order of accuracy, and Eq. 34's recursion."""

import numpy as np
import pytest

from vbi import Newmark, NewmarkCoefficients, recursion_matrices


def test_bathe_example_9_4():
    """Bathe, *Finite Element Procedures*, Ex. 9.4 (trapezoidal rule, Δt = 0.28 s)."""
    M, K = np.diag([2.0, 1.0]), np.array([[6.0, -2.0], [-2.0, 4.0]])
    f = np.tile([0.0, 10.0], (13, 1))
    Y, _, _ = Newmark(M, np.zeros((2, 2)), K, 0.28).run(f)
    bathe = np.array([  # the book's table, 3 significant digits
        [0.00673, 0.364], [0.0505, 1.35], [0.189, 2.68], [0.485, 4.00], [0.961, 4.95],
        [1.58, 5.34], [2.23, 5.13], [2.76, 4.48], [3.00, 3.64], [2.85, 2.90],
        [2.28, 2.44], [1.40, 2.31]])
    np.testing.assert_allclose(Y[1:], bathe, rtol=6e-3)


@pytest.mark.parametrize("zeta", [0.0, 0.05])
def test_second_order_convergence(zeta):
    """Halving Δt divides the error of a damped forced oscillator by 4."""
    w, wf = 2 * np.pi, 3.0
    wd = w * np.sqrt(1 - zeta**2)

    def exact(t):  # u'' + 2ζω u' + ω² u = sin(wf t), u(0) = u'(0) = 0
        X, Y = np.linalg.solve([[w**2 - wf**2, -2 * zeta * w * wf],
                                [2 * zeta * w * wf, w**2 - wf**2]], [1.0, 0.0])
        c1 = -Y
        c2 = (zeta * w * c1 - X * wf) / wd
        return (X * np.sin(wf * t) + Y * np.cos(wf * t)
                + np.exp(-zeta * w * t) * (c1 * np.cos(wd * t) + c2 * np.sin(wd * t)))

    errors = []
    for n in (100, 200, 400, 800):
        dt = 2.0 / n
        t = dt * np.arange(n + 1)
        Y, _, _ = Newmark(np.array([1.0]), np.array([2 * zeta * w]), np.array([w**2]), dt).run(
            np.sin(wf * t)[:, None])
        errors.append(np.abs(Y[:, 0] - exact(t)).max())
    orders = np.log2(np.array(errors[:-1]) / np.array(errors[1:]))
    np.testing.assert_allclose(orders, 2.0, atol=0.05)


def test_recursion_form_equals_step_form():
    """Eq. 34 with T, Q1, Q2 of Eqs. 30–36 reproduces the predictor–corrector steps."""
    rng = np.random.default_rng(1)
    n = 4
    A = rng.normal(size=(n, n))
    M = np.diag(rng.uniform(1, 2, n))
    K = A @ A.T + n * np.eye(n)
    C = 0.1 * K + 0.3 * rng.normal(size=(n, n))  # not symmetric, like the simplified model
    f = rng.normal(size=(30, n))
    f[0] = 0.0
    dt = 0.05
    Y, V, _ = Newmark(M, C, K, dt).run(f)
    T, Q1, Q2 = recursion_matrices(M, C, K, dt)
    state = np.zeros(2 * n)
    for j in range(1, 30):
        state = T @ state + Q1 @ f[j - 1] + Q2 @ f[j]
        np.testing.assert_allclose(state, np.r_[Y[j], V[j]], rtol=1e-11, atol=1e-13)


def test_modal_diagonal_path_equals_dense_path():
    w = np.array([1.0, 5.0, 20.0])
    c = 2 * 0.02 * w
    f = np.random.default_rng(2).normal(size=(3, 50, 3))  # a batch of 3 load histories
    dense = Newmark(np.eye(3), np.diag(c), np.diag(w**2), 0.01).run(f)
    diag = Newmark(np.ones(3), c, w**2, 0.01).run(f)
    for a, b in zip(dense, diag):
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14)


def test_coefficients_of_eq_23():
    a0, a1, a2, a3, a4, a5 = NewmarkCoefficients(0.02).a
    assert (a0, a1, a2, a3, a4, a5) == pytest.approx((1e4, 200.0, 1.0, 100.0, 1.0, 0.0))
    with pytest.raises(ValueError, match="dt must be a finite number > 0"):
        NewmarkCoefficients(-0.1)
