"""Deterministic nonlinear crossings: the direct solver with Newton's method in every step.

The linear parts are those of :func:`vbi.solvers.linear.march` — Newmark (or generalised-α)
for the vehicle with its linear stiffness K_lin of (NV1) and for the bridge modes. What
is nonlinear is local: the hysteretic forces h_e = (1 − α_e)·k_e·z_e of the Bouc–Wen
elements and the contact forces F_i (:mod:`vbi.elements.contact`). Given those at t_j,
everything is linear in them:

    y_j = ŷ_j + K̂_v⁻¹ (L_v F_j − A_h h_j),     q_j = q̂_j + K̂_b⁻¹ Φ_jᵀ (−G − F_j),
    Δ_j = Bᵀ y_j,     δ_j = Φ_j q_j + r_j − W y_j,                                   (NC1)

(ŷ, q̂ the predictors of Eq. 27, which hold the generalised-α share of the loads at
t_{j−1}; A_h = [a_e], B = [b_e] of :mod:`vbi.vehicles.hysteretic`; W picks the wheels). The
hysteretic states follow the element's exact (n = 1) or Runge–Kutta flow along the
deflection step, z_j = Z(z_{j−1}; Δ_{j−1} → Δ_j) (:meth:`vbi.BoucWen.increment`: the
deflection is taken linear in time over the step, consistent with the trapezoidal
displacement update of average-acceleration Newmark; the flow is rate independent, so
only the end values matter). Each step therefore solves the small system in
x = (h_j, F_j), E + n_axles unknowns per sample,

    R_h = h − (1 − α)·k·Z(z_{j−1}; Δ_{j−1} → Δ_j(x)) = 0,
    R_F = F − F_law(δ_j(x)) = 0,                                                      (NC2)

by Newton's method with the exact (algorithmic) Jacobian, vectorised over the batch,
with a backtracking line search on the scaled max-norm residual (the laws have kinks:
load reversal, z = 0, contact loss). Converged when every residual is below
``tol`` × its scale: k_e·Δ_y,e for R_h (the element force at the yield displacement) and
G_i for R_F. A step that does not converge in ``max_iterations`` raises
:class:`NewtonConvergenceError` naming the step, the time and the samples.

With α_e = 1 and the linear contact law (NC2) is linear: one Newton update solves it
exactly and the crossing equals the linear direct solver to round-off.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from .._validation import integer_at_least, positive
from ..elements.contact import ContactLaw
from .excitation import evaluate_profile
from .newton import raise_not_converged
from .outputs import parse_outputs
from .problem import Problem
from .results import NonlinearSimulationResult
from .taps import OutputTaps
from .vehicle_elements import VehicleElements, solve_elements_and_contact

__all__ = ["CrossingModel", "CrossingState", "Predicted", "newton_crossing"]


@dataclass
class CrossingState:
    """States of a batch at one step (S samples): vehicle (y, ẏ, ÿ) (S, n_dof), bridge modal
    (q, q̇, q̈) (S, n_modes), contact forces F (S, n_axles), hysteretic forces h, states z and
    deflections Δ (S, E), and the previous loads for generalised-α."""

    y: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    F: np.ndarray
    h: np.ndarray
    z: np.ndarray
    D: np.ndarray
    fv_prev: np.ndarray | None = None
    fb_prev: np.ndarray | None = None

    @property
    def veh(self):
        return self.y, self.v, self.a

    @property
    def bri(self):
        return self.q, self.qd, self.qdd


class Predicted(NamedTuple):
    """:meth:`CrossingModel.predict`: vehicle and bridge predictors ŷ (S, n_dof), q̂ (S, n_modes),
    element deflections D̂ (S, E) and contact deflections d̂ (S, n_axles) for zero local
    forces, and the axle loads G (n_axles,) of the step (zero without gravity)."""

    y_pred: np.ndarray
    q_pred: np.ndarray
    D_hat: np.ndarray
    d_hat: np.ndarray
    G: np.ndarray


class CrossingModel:
    """The per-problem matrices of (NC1)–(NC2) and one Newton time step for a batch.

    Parameters
    ----------
    problem : Problem
        Any problem (linear or not); its vehicle's hysteretic ``elements`` and its
        contact law make up the nonlinear part.

    Raises
    ------
    ValueError
        For a problem of moving loads (a nonlinear crossing needs wheels), with a track
        (its wheels act on the rail: :func:`vbi.simulate` runs the track engine), or with
        ``contact="rigid"`` (no spring: ``solver="direct"`` solves it).
    """

    def __init__(self, problem: Problem):
        if problem.contact == "rigid":
            raise ValueError("contact='rigid' has no contact spring for this Newton crossing to solve: "
                             "a rigid contact is linear, solved by vbi.simulate and vbi.monte_carlo with "
                             "solver='direct' (their default for it) and by vbi.etdm and vbi.pem")
        if problem.moving_loads:
            raise ValueError("a nonlinear crossing needs a vehicle with wheels, not moving loads")
        if problem.track is not None:
            raise ValueError("this Newton crossing puts the wheels on the deck; a problem with a track is "
                             "solved by vbi.simulate and vbi.monte_carlo (the track engine, "
                             "vbi.solvers.track_crossing)")
        self.problem = problem
        vehicle = problem.vehicle
        veh, bri = problem.vehicle_integrator, problem.bridge_integrator
        self.veh, self.bri = veh, bri
        #: the vehicle's hysteretic part (:class:`vbi.solvers.vehicle_elements.VehicleElements`)
        part = VehicleElements(vehicle, veh)
        self.vehicle_part = part
        self.elements = part.elements
        E, na = part.n_elements, part.n_axles
        self.n_elements, self.n_axles = E, na
        self.Ah, self.Bd, self.groups = part.Ah, part.Bd, part.groups
        self.alpha, self.k_el = part.alpha, part.k_el
        wheel = part.wheel
        self.wheel = wheel
        self.gain_F, self.gain_h = part.gain_F, part.gain_h
        self.GvF, self.Gvh, self.Wvh = part.GvF, part.Gvh, part.Wvh
        self.contact = ContactLaw(problem.contact, problem.axle_stiffness, vehicle.axle_loads)
        phi = problem.contact_modes
        self.phi = phi
        Db = np.einsum("jam,m,jbm->jab", phi, bri.Khat_inv, phi)
        self.Dtot = Db + part.Dv[None]  # (n+1, na, na): −∂δ/∂F
        self.G = vehicle.axle_loads
        self.gravity_u = np.einsum("jab,b->ja", Db, self.G)
        k = problem.axle_stiffness
        #: (n+1, na, na): (I + k·D_tot)⁻ᵀ, the linear-contact solve of the Newton start
        self.contact_inv_T = np.linalg.inv(np.eye(na)[None] + k[None, :, None] * self.Dtot).transpose(0, 2, 1)
        contact_scale = np.where(self.G > 0, self.G, problem.axle_stiffness * 1e-3)
        self.scale = np.concatenate([part.yield_force, contact_scale])
        self.generalized = veh.alpha_f != 0.0
        self.law = part.law

    @property
    def is_linear(self) -> bool:
        """True when (NC2) is linear: every α = 1 and the linear contact law."""
        return bool(np.all(self.alpha == 1.0)) and self.contact.is_linear

    def initial_state(self, n_batch: int) -> CrossingState:
        """The zero state of the paper's scenario for a batch.

        Parameters
        ----------
        n_batch : int
            Samples S in the batch.

        Returns
        -------
        CrossingState
            Every state zero (rest, F_0 = 0).
        """
        S, nd, m = n_batch, self.problem.vehicle.n_dof, self.problem.n_modes
        E, na = self.n_elements, self.n_axles
        z = np.zeros
        return CrossingState(z((S, nd)), z((S, nd)), z((S, nd)), z((S, m)), z((S, m)), z((S, m)),
                             z((S, na)), z((S, E)), z((S, E)), z((S, E)))

    def step(self, j: int, st: CrossingState, r_j, law: Callable | None = None, gravity: bool = True,
             tol: float = 1e-10, max_iterations: int = 50, exact_linear: bool = False,
             uniform: bool = False):
        """Advance the batch from t_{j−1} to t_j; returns (new state, Newton updates, residual).

        ``law`` (z0, Δ0, Δ1) → (h1, ∂h1/∂Δ1, z1) replaces the Bouc–Wen flow (the
        equivalent linearisation passes a linear one); ``exact_linear``: (NC2) is linear
        (linear law and linear contact), one update solves it and no residual is checked;
        ``uniform``: besides, the law's derivative is the same for every sample, so one
        (m × m) Jacobian serves the whole batch. :meth:`predict`, :meth:`solve` and
        :meth:`advance` are the three parts.

        Parameters
        ----------
        j : int
            The step, 1 … n.
        st : CrossingState
            The states at t_{j−1}.
        r_j : (S, n_axles) ndarray
            Irregularity at the contact points at t_j, m.
        law : callable, optional
            ``(z0, Δ0, Δ1) → (h1, ∂h1/∂Δ1, z1)``; default the Bouc–Wen flow.
        gravity : bool
            Include the axle loads G.
        tol : float
            Scaled residual tolerance of (NC2).
        max_iterations : int
            Newton updates allowed.
        exact_linear, uniform : bool
            See above.

        Returns
        -------
        state : CrossingState
            The states at t_j.
        iterations : int
            Newton updates used.
        residual : float
            Largest scaled residual accepted.

        Raises
        ------
        NewtonConvergenceError
            If Newton's method does not converge in ``max_iterations``.
        """
        pre = self.predict(j, st, r_j, gravity)
        x, z, iterations, worst = self.solve(j, st, pre, law, tol, max_iterations, exact_linear, uniform)
        return self.advance(j, st, pre, x, z), iterations, worst

    def predict(self, j: int, st: CrossingState, r_j, gravity: bool = True) -> Predicted:
        """The predictors of (NC1) at t_j for zero local forces.

        Parameters
        ----------
        j : int
            The step, 1 … n.
        st : CrossingState
            The states at t_{j−1}.
        r_j : (S, n_axles) ndarray
            Irregularity at the contact points at t_j, m.
        gravity : bool
            Include the axle loads G.

        Returns
        -------
        Predicted
            ŷ, q̂ and the element deflections D̂ and contact deflections d̂ they give.
        """
        G = self.G if gravity else np.zeros(self.n_axles)
        y_pred = self.veh.predict(st.y, st.v, st.a, st.fv_prev)
        q_pred = self.bri.predict(st.q, st.qd, st.qdd, st.fb_prev)
        D_hat = y_pred @ self.Bd.T
        d_hat = (q_pred @ self.phi[j].T - (self.gravity_u[j] if gravity else 0.0) + r_j
                 - y_pred[:, self.wheel])
        return Predicted(y_pred, q_pred, D_hat, d_hat, G)

    def deflection(self, pre: Predicted, x) -> np.ndarray:
        """Element deflections Δ_j of (NC1) for given local forces.

        Parameters
        ----------
        pre : Predicted
            The step's predictors.
        x : (S, E + n_axles) ndarray
            Local forces x = (h, F), N.

        Returns
        -------
        (S, E) ndarray
            Δ_j, m.
        """
        E = self.n_elements
        return pre.D_hat + x[:, E:] @ self.GvF.T - x[:, :E] @ self.Gvh.T

    def solve(self, j: int, st: CrossingState, pre: Predicted, law: Callable | None = None,
              tol: float = 1e-10, max_iterations: int = 50, exact_linear: bool = False,
              uniform: bool = False):
        """Solve (NC2) at t_j by Newton's method.

        Parameters
        ----------
        j : int
            The step.
        st : CrossingState
            The states at t_{j−1}.
        pre : Predicted
            The step's predictors.
        law, tol, max_iterations, exact_linear, uniform
            As for :meth:`step`.

        Returns
        -------
        x : (S, E + n_axles) ndarray
            Local forces (h, F), N.
        z : (S, E) ndarray
            Hysteretic states, m.
        iterations : int
            Newton updates used.
        residual : float
            Largest scaled residual accepted.

        Raises
        ------
        NewtonConvergenceError
            If Newton's method does not converge in ``max_iterations``.
        """
        law = self.law if law is None else law
        G, d_hat = pre.G, pre.d_hat
        x = None
        if not exact_linear:
            # start: h of the last step; F of the linear contact spring for that h (the exact
            # solution while every wheel is in contact; otherwise on the right side of the kink)
            F0 = self.contact.k * (d_hat + st.h @ self.Wvh.T)
            F0 = F0 @ self.contact_inv_T[j]
            if self.contact.mode != "linear":
                F0 = np.maximum(F0, -G)
            x = np.concatenate([st.h, F0], axis=1)
        return solve_elements_and_contact(
            self.vehicle_part, self.contact, law, st.z, st.D, pre.D_hat, d_hat, self.Dtot[j], x, self.scale,
            tol, max_iterations, lambda active, err, it: self._fail(j, active, err, tol, max_iterations, it),
            exact_linear, uniform)

    def advance(self, j: int, st: CrossingState, pre: Predicted, x, z) -> CrossingState:
        """The state at t_j from the predictors and the solved local forces.

        Parameters
        ----------
        j : int
            The step.
        st : CrossingState
            The states at t_{j−1}.
        pre : Predicted
            The step's predictors.
        x : (S, E + n_axles) ndarray
            Local forces (h, F), N.
        z : (S, E) ndarray
            Hysteretic states, m.

        Returns
        -------
        CrossingState
        """
        E = self.n_elements
        h, F = x[:, :E], x[:, E:]
        D = self.deflection(pre, x)
        y_new = pre.y_pred + F @ self.gain_F - h @ self.gain_h
        fb = (-pre.G - F) @ self.phi[j]
        q_new = pre.q_pred + fb * self.bri.Khat_inv
        v, a = self.veh.finish(y_new, st.y, st.v, st.a)
        qd, qdd = self.bri.finish(q_new, st.q, st.qd, st.qdd)
        fv_prev = fb_prev = None
        if self.generalized:
            fv_prev = -h @ self.Ah.T
            fv_prev[:, self.wheel] += F
            fb_prev = fb
        return CrossingState(y_new, v, a, q_new, qd, qdd, F, h, z, D, fv_prev, fb_prev)

    def _fail(self, j, active, err, tol, max_iterations, iterations):
        raise_not_converged(j, j * self.problem.dt, active, err, tol, max_iterations, iterations)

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
        return self.vehicle_part.element_force(D, z)



def newton_crossing(problem: Problem, profile=None, outputs: Iterable[str] | None = None,
                    tol: float = 1e-10, max_iterations: int = 50) -> NonlinearSimulationResult:
    """One nonlinear crossing (or a batch), Newton within each step of the direct solver.

    The engine of ``vbi.simulate(..., solver="newton")``, the solver a problem with
    :attr:`~vbi.Problem.is_nonlinear` gets by default.

    Parameters
    ----------
    problem : Problem
    profile : callable r(x), array or None
        As for :func:`vbi.simulate` (a batch of samples runs vectorised).
    outputs : iterable of str, optional
        Response names (:mod:`vbi.solvers.outputs`).
    tol : float > 0
        Newton tolerance on the scaled residuals of (NC2) (see the module).
    max_iterations : int >= 1
        Newton updates allowed per step; beyond, :class:`NewtonConvergenceError`.

    Returns
    -------
    NonlinearSimulationResult
        ``solver`` is ``"direct-newton"``.

    Raises
    ------
    ValueError
        If ``problem`` is not a Problem, ``tol`` is not > 0 or ``max_iterations`` < 1.
    NewtonConvergenceError
        If Newton's method does not converge at some step.
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    tol = positive("tol", tol)
    max_iterations = integer_at_least("max_iterations", max_iterations, 1)
    specs = parse_outputs(problem, outputs)
    r = evaluate_profile(problem, profile)
    squeeze = r.ndim == 2
    r3 = r[None] if squeeze else r
    S, n1, na = r3.shape
    model = CrossingModel(problem)
    taps = OutputTaps(problem, specs)
    store = {s.name: np.zeros((S, n1, na) if s.kind in ("contact", "unloading") else (S, n1)) for s in specs}
    E = model.n_elements
    Dh, zh = np.zeros((S, n1, E)), np.zeros((S, n1, E))
    iters = np.zeros(n1, dtype=int)
    st = model.initial_state(S)

    def record(j, st):
        for name, value in taps(st.veh, st.bri, st.F).items():
            store[name][:, j] = value
        Dh[:, j], zh[:, j] = st.D, st.z

    record(0, st)
    worst = 0.0
    exact = model.is_linear
    for j in range(1, n1):
        st, iters[j], res = model.step(j, st, r3[:, j], tol=tol, max_iterations=max_iterations,
                                       exact_linear=exact)
        worst = max(worst, res)
        record(j, st)
    fh = model.element_force(Dh, zh)
    if squeeze:
        store = {k: v[0] for k, v in store.items()}
        Dh, zh, fh = Dh[0], zh[0], fh[0]
    for arr in (Dh, zh, fh, iters):
        arr.setflags(write=False)
    return NonlinearSimulationResult(
        t=problem.t, histories=store, solver="direct-newton", sweeps=1, residual=0.0,
        problem=problem, newton_tol=tol, newton_iterations=iters, newton_residual=worst,
        element_names=tuple(e.name for e in model.elements), element_deflection=Dh,
        element_z=zh, element_force=fh)
