"""The hysteretic (Bouc–Wen) part of a vehicle in a step-by-step crossing, and its local solve.

Shared by the Newton crossing with the wheels on the deck (:mod:`vbi.solvers.crossing`)
and the one with the wheels on a track (:mod:`vbi.solvers.track_crossing`). In both the
vehicle is integrated with its linear stiffness K_lin of (NV1) by the problem's scheme,
so at t_j, with ŷ_j its predictor for zero local forces and K̂_v its effective stiffness,

    y_j = ŷ_j + K̂_v⁻¹ (L_v F_j − A_h h_j),     Δ_j = Bᵀ y_j,                       (VE1)

h_e = (1 − α_e)·k_e·z_e the hysteretic forces (A_h = [a_e], B = [b_e] of
:mod:`vbi.vehicles.hysteretic`) and F the contact forces on the wheels. Whatever carries
the wheels (the deck's modes, or track and bridge) enters only through its flexibility at
the contact points for the step, D_s, and the contact compression for zero local forces,
d̂_j: with D_tot = W K̂_v⁻¹ L_v + D_s,

    δ_j = d̂_j − D_tot F_j + W K̂_v⁻¹ A_h h_j.                                       (VE2)

The step's unknowns x = (h_j, F_j) (E + n_axles per sample) solve

    R_h = h − (1 − α)·k·Z(z_{j−1}; Δ_{j−1} → Δ_j(x)) = 0,
    R_F = F − F_law(δ_j(x)) = 0,                                                    (VE3)

by the batched Newton's method of :mod:`vbi.solvers.newton` with the exact (algorithmic)
Jacobian (:func:`solve_elements_and_contact`); Z is the element's exact (n = 1) or
Runge–Kutta flow along the deflection step (:meth:`vbi.BoucWen.increment`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..elements.bouc_wen import flow_n1
from .newton import newton

__all__ = ["VehicleElements", "bouc_wen_law", "solve_elements_and_contact"]


def bouc_wen_law(groups) -> Callable:
    """The elements' flow ``(z0, Δ0, Δ1) → (h1, ∂h1/∂Δ1, z1)``, grouped by identical elements.

    Parameters
    ----------
    groups : list of (BoucWen, (k,) int ndarray)
        Each distinct element law and the element indices that carry it.

    Returns
    -------
    callable
        ``law(z0, d0, d1)`` on ``(S, E)`` arrays of states z (m) and deflections (m) at
        the step's start and end: the hysteretic forces h1 (N), their derivatives with
        respect to the end deflections (N/m) and the states z1 (m), each ``(S, E)``.
    """
    if len(groups) == 1 and groups[0][0].n == 1.0:
        # the usual case: every element alike (one group holds them all, in order), n = 1
        bw = groups[0][0]
        scale = (1.0 - bw.alpha) * bw.stiffness

        def law_alike(z0, d0, d1):
            z1, dz = flow_n1(bw, z0, d0, d1)
            return scale * z1, scale * dz, z1

        return law_alike

    def law(z0, d0, d1):
        h = np.empty_like(d1)
        dh = np.empty_like(d1)
        z = np.empty_like(d1)
        for bw, idx in groups:
            if bw.n == 1.0:
                z1, dz = flow_n1(bw, z0[:, idx], d0[:, idx], d1[:, idx])
            else:
                z1, dz = bw.increment(z0[:, idx], d0[:, idx], d1[:, idx])
            s = (1.0 - bw.alpha) * bw.stiffness
            h[:, idx], dh[:, idx], z[:, idx] = s * z1, s * dz, z1
        return h, dh, z

    return law


class VehicleElements:
    """The matrices of (VE1)–(VE2) for a vehicle's Bouc–Wen elements and its integrator.

    Parameters
    ----------
    vehicle : VehicleModel or Train
        A vehicle with wheels; its ``elements`` (possibly none) are the hysteretic part.
    integrator : Newmark
        The vehicle's integrator (:attr:`vbi.Problem.vehicle_integrator`), whose
        ``Khat_inv`` is K̂_v⁻¹ (n_dof, n_dof).

    Attributes
    ----------
    elements : tuple of HystereticElement
    n_elements, n_axles : int
    Ah, Bd : ndarray
        A_h (n_dof, E) and Bᵀ (E, n_dof).
    gain_F, gain_h : ndarray
        (n_axles, n_dof) and (E, n_dof): ``F @ gain_F = K̂⁻¹ L F``, ``h @ gain_h = K̂⁻¹ A_h h``.
    GvF, Gvh, Wvh : ndarray
        ∂Δ/∂F (E, n_axles), −∂Δ/∂h (E, E) and ∂δ/∂h (n_axles, E).
    Dv : (n_axles, n_axles) ndarray
        W K̂_v⁻¹ L_v, the vehicle's share of D_tot, m/N.
    yield_force : (E,) ndarray
        k_e·Δ_y,e, the residual scale of R_h, N.
    law : callable
        :func:`bouc_wen_law` of the elements.
    """

    def __init__(self, vehicle, integrator):
        self.elements = tuple(vehicle.elements)
        E, na, nd = len(self.elements), vehicle.n_axles, vehicle.n_dof
        self.n_elements, self.n_axles = E, na
        Ah = np.zeros((nd, E))
        Bd = np.zeros((E, nd))
        for e, el in enumerate(self.elements):
            Ah[:, e], Bd[e] = el.force_direction, el.deflection
        self.Ah, self.Bd = Ah, Bd
        groups = {}
        for e, el in enumerate(self.elements):
            groups.setdefault(el.element, []).append(e)
        self.groups = [(bw, np.array(idx)) for bw, idx in groups.items()]
        self.alpha = np.array([el.element.alpha for el in self.elements])
        self.k_el = np.array([el.element.stiffness for el in self.elements])
        Kv = integrator.Khat_inv
        wheel = list(vehicle.wheel_dofs)
        self.wheel = wheel
        self.gain_F = Kv[:, wheel].T.copy()  # (na, nd): F @ gain_F = K̂⁻¹ L F
        self.gain_h = (Kv @ Ah).T.copy()  # (E, nd): h @ gain_h = K̂⁻¹ A_h h
        self.GvF = Bd @ Kv[:, wheel]  # (E, na): ∂Δ/∂F
        self.Gvh = Bd @ Kv @ Ah  # (E, E): −∂Δ/∂h
        self.Wvh = Kv[wheel] @ Ah  # (na, E): ∂δ/∂h
        self.Dv = Kv[np.ix_(wheel, wheel)]
        self.yield_force = np.array([el.element.stiffness * el.element.yield_displacement
                                     for el in self.elements])
        self.law = bouc_wen_law(self.groups)

    @property
    def all_elastic(self) -> bool:
        """True when every element has α = 1 (its hysteretic force is zero)."""
        return bool(np.all(self.alpha == 1.0))

    def element_force(self, D, z):
        """Spring force α·k·Δ + (1 − α)·k·z of every element.

        Parameters
        ----------
        D : (..., E) ndarray
            Element deflections, m.
        z : (..., E) ndarray
            Hysteretic states, m.

        Returns
        -------
        (..., E) ndarray
            N.
        """
        return self.alpha * self.k_el * D + (1.0 - self.alpha) * self.k_el * z


def solve_elements_and_contact(part: VehicleElements, contact, law: Callable, z0, D0, D_hat, d_hat, Dtot,
                               x0, scale, tol: float, max_iterations: int, fail: Callable,
                               exact_linear: bool = False, uniform: bool = False):
    """Solve (VE3) of one step for a batch by Newton's method.

    Parameters
    ----------
    part : VehicleElements
        The vehicle's matrices.
    contact : ContactLaw
        The contact law F_law (:class:`vbi.elements.contact.ContactLaw`).
    law : callable
        ``(z0, Δ0, Δ1) → (h1, ∂h1/∂Δ1, z1)`` (:func:`bouc_wen_law`, or a linear stand-in).
    z0, D0 : (S, E) ndarray
        States z (m) and deflections Δ (m) at t_{j−1}.
    D_hat : (S, E) ndarray
        Element deflections for zero local forces, B ŷ_j, m.
    d_hat : (S, n_axles) ndarray
        Contact compressions for zero local forces, d̂_j of (VE2), m.
    Dtot : (n_axles, n_axles) ndarray
        W K̂_v⁻¹ L_v + D_s of the step, m/N.
    x0 : (S, E + n_axles) ndarray or None
        Newton's start (h, F), N; unused with ``exact_linear``.
    scale : (E + n_axles,) ndarray
        Residual scales, N.
    tol : float
        Scaled residual tolerance.
    max_iterations : int
        Newton updates allowed.
    fail : callable
        ``fail(active, err, iterations)``, which raises (see :func:`vbi.solvers.newton.newton`).
    exact_linear : bool
        (VE3) is linear (linear law and linear contact): one update from x = 0 solves it,
        no residual is checked.
    uniform : bool
        With ``exact_linear``: besides, the law's derivative is the same for every sample,
        so one Jacobian serves the batch.

    Returns
    -------
    x : (S, E + n_axles) ndarray
        Local forces (h, F), N.
    z : (S, E) ndarray
        Hysteretic states at t_j, m.
    iterations : int
        Newton updates used.
    residual : float
        Largest scaled residual accepted.

    Raises
    ------
    NewtonConvergenceError
        Through ``fail``, if Newton's method does not converge in ``max_iterations``.
    """
    E = part.n_elements
    m = E + part.n_axles
    eye = np.eye(m)

    def evaluate(x, sel, jacobian=True):
        h, F = x[:, :E], x[:, E:]
        D = D_hat[sel] + F @ part.GvF.T - h @ part.Gvh.T
        d = d_hat[sel] - F @ Dtot.T + h @ part.Wvh.T
        hl, dh, z = law(z0[sel], D0[sel], D)
        Fl, dF = contact.force(d)
        R = np.concatenate([h - hl, F - Fl], axis=1)
        if not jacobian:
            return R, None, z
        J = np.broadcast_to(eye, (x.shape[0], m, m)).copy()
        J[:, :E, :E] += dh[:, :, None] * part.Gvh[None]
        J[:, :E, E:] -= dh[:, :, None] * part.GvF[None]
        J[:, E:, :E] -= dF[:, :, None] * part.Wvh[None]
        J[:, E:, E:] += dF[:, :, None] * Dtot[None]
        return R, J, z

    everything = slice(None)
    if exact_linear:  # one update from x = 0 (fewer cancellations than from x_{j−1})
        zero = np.zeros((D_hat.shape[0], m))
        if uniform:
            R = evaluate(zero, everything, jacobian=False)[0]
            J = evaluate(zero[:1], slice(0, 1))[1][0]
            x = np.linalg.solve(J, -R.T).T
        else:
            R, J, _ = evaluate(zero, everything)
            x = np.linalg.solve(J, -R[..., None])[..., 0]
        z = evaluate(x, everything, jacobian=False)[2]
        return x, z, 1, 0.0
    return newton(evaluate, x0, scale, tol, max_iterations, fail)
