"""The static equilibrium of a coupled crossing at t = 0 (``Problem(..., start="static")``).

Under the vehicles' weight alone (no irregularity) the structure — the bridge's modes,
or track and bridge (:mod:`vbi.solvers.track_structure`) — carries the axle loads G and
the static contact forces F₀ at the contact points, and the vehicle rests on its contact
springs over the deflected rail or deck:

* structure: ``K_s z = Nᵀ(−G − F)``, N the interpolation rows at the contact points at
  t_0 (the mode shapes there without a track; zero for axles off the deck), so the
  contact-point deflections are ``u = N z = −D (G + F)`` with ``D = N K_s⁻¹ Nᵀ``;
* vehicle: ``K_v y = L_v F``, its DOFs measured, as always, from its static equilibrium
  on rigid ground (gravity is in G);
* contact (Eq. 18 with r = 0): ``F = k (u − L_vᵀ y)``.

Eliminating z leaves the small system ``[[K_v, −L_v], [L_vᵀ, k⁻¹ + D]] [y; F] = [0; −D G]``,
solved here in the least-squares sense: a vehicle DOF without any static stiffness
(the simplified model's body pitch) is left at zero. The run then starts from
``(y, z)`` with zero velocity; the loads at t_0 are G and F₀ (so the equation of motion
holds with zero acceleration, and generalised-α sees them as the loads of t_0). The
response to the irregularity is unchanged: by linearity it is the zero-start response,
added to the static state.

Contact laws: ``contact="rigid"`` drops k⁻¹ (the wheel rests on the deflected rail or
deck exactly); "loss" is the linear state as long as every wheel carries load; "hertz"
replaces the spring's compression F/k in the contact rows by the law's,
``((G + F)/C_H)^(2/3) − δ0`` (:mod:`vbi.elements.contact`), solved by Newton's method
from the linear state (a few iterations: F₀ is small against G).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._lazy import LazyModule
from .._validation import integer_at_least, positive
from ..elements.contact import ContactLaw
from ..vehicles.moving_loads import MovingLoads

spla = LazyModule("scipy.sparse.linalg")  # imported on first use: import vbi stays light

__all__ = ["StaticState", "static_state", "static_initial_states"]


@dataclass(frozen=True, eq=False)
class StaticState:
    """The coupled static equilibrium at t_0.

    Attributes
    ----------
    vehicle : (n_vehicle_dof,) ndarray
        Vehicle DOFs (from their rigid-ground equilibrium), m or rad; empty for moving loads.
    contact_force : (n_axles,) ndarray, N
        Static contact forces F₀ (positive in compression; zero for a rigid vehicle on
        equal deflections, and for moving loads).
    structure : ndarray
        ``(n_modes,)`` modal coordinates without a track, or the ``(n_dof,)`` state of the
        track structure.
    residual : float
        Relative residual of the vehicle's equations (0 when the equilibrium exists).
    """

    vehicle: np.ndarray
    contact_force: np.ndarray
    structure: np.ndarray
    residual: float = 0.0


def _structure_flexibility(problem):
    """``(X, N)``: the structure's static response to unit upward contact loads at t_0,
    ``X = K_s⁻¹ Nᵀ`` (n_s × n_axles), and N as a function z ↦ contact deflections."""
    if problem.track is not None:
        structure = problem.track_structure
        B = structure.contact_columns(0)  # (n_s, na)
        X = spla.splu(structure.K.tocsc()).solve(np.asarray(B.todense()))
        return X, (lambda z: B.T @ z)
    phi = problem.contact_modes[0]  # (na, n_modes)
    omega, _ = problem.modal
    X = phi.T / (omega**2)[:, None]
    return X, (lambda z: phi @ z)


def static_state(problem, tol: float = 1e-12, max_iterations: int = 50) -> StaticState:
    """The static equilibrium of ``problem`` at t_0 under the axle loads (see the module notes).

    Parameters
    ----------
    problem : Problem
        The crossing (any contact law; with or without a track).
    tol : float
        ``contact="hertz"`` only: Newton's method stops when its update of every contact
        force is below ``tol`` times the axle load, ``max abs(ΔF)/G < tol``.
    max_iterations : int
        ``contact="hertz"`` only: Newton updates allowed.

    Returns
    -------
    StaticState

    Raises
    ------
    ValueError
        Under ``contact="loss"`` or ``"hertz"``, if a wheel carries no load in the
        equilibrium; under ``"hertz"``, if Newton's method has not reached ``tol`` after
        ``max_iterations`` updates (the message names the problem and the last update).
    """
    tol = positive("tol", tol)
    max_iterations = integer_at_least("max_iterations", max_iterations, 1)
    G = np.asarray(problem.vehicle.axle_loads, dtype=float)
    X, contact = _structure_flexibility(problem)
    D = np.column_stack([contact(X[:, b]) for b in range(X.shape[1])])  # (na, na)
    if isinstance(problem.vehicle, MovingLoads):
        F = np.zeros_like(G)
        return StaticState(vehicle=np.zeros(0), contact_force=F, structure=-X @ G)
    vehicle = problem.vehicle
    n = vehicle.n_dof
    A = np.block([[vehicle.K, -vehicle.L], [vehicle.L.T, np.diag(problem.contact_compliance) + D]])
    b = np.concatenate([np.zeros(n), -D @ G])
    try:
        sol = np.linalg.solve(A, b)
    except np.linalg.LinAlgError:  # a DOF without static stiffness: least squares
        sol = np.linalg.lstsq(A, b, rcond=None)[0]
    residual = float(np.linalg.norm(A @ sol - b) / max(np.linalg.norm(b), 1e-300))
    if not np.all(np.isfinite(sol)) or residual > 1e-8:
        sol = np.linalg.lstsq(A, b, rcond=None)[0]
        residual = float(np.linalg.norm(A @ sol - b) / max(np.linalg.norm(b), 1e-300))
    if problem.contact in ("loss", "hertz"):
        sol, residual = _nonlinear_contact(problem, A, b, sol, n, G, tol, max_iterations)
    y, F = sol[:n], sol[n:]
    return StaticState(vehicle=y, contact_force=F, structure=X @ (-G - F), residual=residual)


def _nonlinear_contact(problem, A, b, sol, n, G, tol=1e-12, max_iterations=50):
    """The static equilibrium under ``contact="loss"`` or ``"hertz"`` from the linear one.

    The contact rows of the linear system, ``L_vᵀ y + (k⁻¹ + D) F = −D G``, hold the
    spring's compression ``F/k``; the law's own compression ``δ(F)`` replaces it: for
    "loss" it is F/k while every wheel carries load (G + F > 0), for "hertz"
    ``δ = ((G + F)/C_H)^(2/3) − δ0`` (CL2). Newton's method on [y; F] with that row.
    """
    k = problem.axle_stiffness
    F = sol[n:]
    if np.any(G + F <= 0):
        raise ValueError(f"contact={problem.contact!r}: in the static equilibrium a wheel carries no load "
                         f"(G + F = {G + F} N): no static start exists")
    if problem.contact == "loss":
        return sol, float(np.linalg.norm(A @ sol - b) / max(np.linalg.norm(b), 1e-300))
    law = ContactLaw("hertz", k, G)
    delta0, C_H = law.delta0, law.C_H
    linear_rows = A[n:, n:] - np.diag(1.0 / k)  # L_vᵀ y + D F: the rest of the contact rows
    sol = sol.copy()
    converged, change = False, np.inf
    for _ in range(max_iterations):
        F = sol[n:]
        if np.any(G + F <= 0):
            break
        delta = (np.maximum(G + F, 0.0) / C_H) ** (2.0 / 3.0) - delta0
        R = A @ sol - b
        R[n:] += delta - F / k  # the law's compression instead of the spring's
        J = A.copy()
        J[n:, n:] = linear_rows + np.diag((2.0 / 3.0) * (G + F) ** (-1.0 / 3.0) / C_H ** (2.0 / 3.0))
        step = np.linalg.lstsq(J, -R, rcond=None)[0]
        sol += step
        change = float(np.max(np.abs(step[n:]) / G))
        if change < tol:
            converged = True
            break
    F = sol[n:]
    if np.any(G + F <= 0):
        raise ValueError("contact='hertz': the static Newton iteration left a wheel without load; no static "
                         "start found")
    if not converged:
        raise ValueError(f"contact='hertz', start='static': the static Newton iteration did not converge "
                         f"for the problem of {problem.vehicle.name!r} on {problem.bridge!r}"
                         f"{' with a track' if problem.track is not None else ''}: after {max_iterations} "
                         f"updates the last changed a contact force by {change:.3g} of its axle load, "
                         f"above tol = {tol:g}; no static start found (start='zero' runs)")
    delta = (np.maximum(G + F, 0.0) / C_H) ** (2.0 / 3.0) - delta0
    R = A @ sol - b
    R[n:] += delta - F / k
    return sol, float(np.linalg.norm(R) / max(np.linalg.norm(b), 1e-300))


def static_initial_states(problem, n_batch: int):
    """States of a problem *without* a track at the static equilibrium, for a batch.

    Returns ``(y, q, F, f_vehicle, f_bridge)``: vehicle DOFs ``(S, n_dof)``, modal
    coordinates ``(S, n_modes)``, contact forces ``(S, n_axles)``, and the loads at t_0 on
    the vehicle (``L_v F₀``) and on the modes (``(−G − F₀) Φ_c(t_0)``), which a
    generalised-α step 1 needs.
    """
    s = static_state(problem)
    S = n_batch
    y = np.tile(s.vehicle, (S, 1))
    q = np.tile(s.structure, (S, 1))
    F = np.tile(s.contact_force, (S, 1))
    f_vehicle = np.zeros_like(y)
    if y.shape[1]:
        f_vehicle[:, list(problem.vehicle.wheel_dofs)] = F
    f_bridge = np.tile((-problem.vehicle.axle_loads - s.contact_force) @ problem.contact_modes[0], (S, 1))
    return y, q, F, f_vehicle, f_bridge
