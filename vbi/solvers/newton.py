"""A batched, semismooth Newton's method for the small local systems of a time step.

Every nonlinear engine of vbi (the Newton crossing of :mod:`vbi.solvers.crossing` and the
reduced Monte Carlo of :mod:`vbi.stochastic.reduced`) solves, at each step and for each
sample of a batch, a system of a few unknowns (the hysteretic and contact forces). This
module holds that solver and its convergence error; it knows nothing of vehicles or bridges.
"""

from __future__ import annotations

import numpy as np

__all__ = ["NewtonConvergenceError", "newton", "raise_not_converged"]


class NewtonConvergenceError(RuntimeError):
    """Newton's method did not converge in a time step of a nonlinear crossing.

    Parameters
    ----------
    message : str
        What did not converge, at which step and time, and what to try.
    """

    def __init__(self, message: str) -> None:
        """``message``: what did not converge, where, and what to try."""
        super().__init__(message)


def raise_not_converged(j, t, active, err, tol, max_iterations, iterations):
    """Raise the :class:`NewtonConvergenceError` of step j (time t, s)."""
    finite = np.all(np.isfinite(err[active]))
    what = (f"scaled residual {np.max(err[active]):.3g} > tol {tol:g}" if finite
            else "a non-finite residual")
    raise NewtonConvergenceError(
        f"Newton iteration did not converge at step {j} (t = {t:.6g} s) after {iterations} "
        f"iterations (max_iterations = {max_iterations}): {what} for {active.size} sample(s), "
        f"first {active[:5].tolist()}; try a smaller dt, a larger max_iterations or tol")


def row_max_scaled(X, scale):
    """max_i |X_i|/scale_i per row of X (s, m), 0 for m = 0; NaN propagates.

    Column by column: for the few columns of a Newton unknown this is several times
    faster than a reduction along the short last axis."""
    if X.shape[1] == 0:
        return np.zeros(X.shape[0])
    e = np.abs(X) / scale
    out = e[:, 0].copy()
    for i in range(1, e.shape[1]):
        np.maximum(out, e[:, i], out=out)
    return out


def _scaled_error(R, scale):
    with np.errstate(invalid="ignore"):
        e = row_max_scaled(R, scale)
    return np.where(np.isfinite(e), e, np.inf)


def _solve_small(J, b):
    """Solve J x = b for a batch, J (S, m, m), b (S, m); Cramer's rule for m <= 2."""
    m = b.shape[1]
    if m == 1:
        return b / J[:, 0]
    if m == 2:
        a, bb, c, d = J[:, 0, 0], J[:, 0, 1], J[:, 1, 0], J[:, 1, 1]
        det = a * d - bb * c
        return np.stack([(d * b[:, 0] - bb * b[:, 1]) / det, (a * b[:, 1] - c * b[:, 0]) / det], axis=1)
    return np.linalg.solve(J, b[..., None])[..., 0]


def newton(evaluate, x, scale, tol, max_iterations, fail, full_steps: int = 8, solve=None):
    """Batched (semismooth) Newton's method, with backtracking after ``full_steps`` updates.

    ``evaluate(x, sel)`` → (R (s, m), J (s, m, m), extra (s, …)) for the samples ``sel``
    (a slice or index array); converged where max_i |R_i|/scale_i <= tol. The first
    ``full_steps`` updates are full Newton steps: on the piecewise-linear contact-loss law
    these are the steps of an active-set method, which may raise the residual on the way
    (a wheel wrongly taken off the rail is put back at the next update). After them, a
    step that does not decrease the scaled residual is halved (up to 30 times, then
    taken anyway). ``fail(active, err, iterations)`` is called (and must raise) when samples
    are still unconverged after ``max_iterations`` updates or their residual is not
    finite. ``solve(J, b)`` solves J x = b for the batch (default: LAPACK, Cramer's rule
    for m <= 2); with it, ``J`` may be any per-sample array the solver understands.
    Returns (x, extra, updates used, largest accepted scaled residual).
    """
    solve = _solve_small if solve is None else solve
    x = np.array(x, dtype=float)
    R, J, extra = evaluate(x, slice(None))
    err = _scaled_error(R, scale)
    active = np.flatnonzero(err > tol)
    iterations = 0
    while active.size:
        if iterations == max_iterations or not np.all(np.isfinite(err[active])):
            fail(active, err, iterations)
        iterations += 1
        whole = active.size == x.shape[0]
        dx = solve(J if whole else J[active], -(R if whole else R[active]))
        small = row_max_scaled(dx, scale) <= tol  # (active,)
        full_taken = np.zeros(x.shape[0], dtype=bool)
        pending, lam = active, np.ones(active.size)
        for halving in range(31):
            full = pending.size == x.shape[0]
            sel = slice(None) if full else pending
            xt = x[sel] + lam[:, None] * dx
            Rt, Jt, et_extra = evaluate(xt, sel)
            et = _scaled_error(Rt, scale)
            ok = (et < err[sel]) | (et <= tol) | (halving == 30) | (iterations <= full_steps)
            if full and ok.all():  # the usual case: every sample takes the full step
                x, R, J, extra, err = xt, Rt, Jt, et_extra, et
                full_taken[:] = halving == 0
                break
            acc = pending[ok]
            x[acc], R[acc], J[acc], extra[acc], err[acc] = xt[ok], Rt[ok], Jt[ok], et_extra[ok], et[ok]
            full_taken[acc] = halving == 0
            pending, dx, lam = pending[~ok], dx[~ok], 0.5 * lam[~ok]
            if not pending.size:
                break
        # converged: residual below tol, or a full update below tol (the residual has
        # reached its round-off floor; quadratic convergence puts x within ~tol²·scale)
        active = active[(err[active] > tol) & ~(small & full_taken[active])]
    return x, extra, iterations, float(np.max(err, initial=0.0))


