"""Deterministic crossings with a track: the wheels on the rail, the rail on the bridge.

The engine behind :func:`vbi.simulate` for a :class:`vbi.Problem` with ``track=``. The
structure under the wheels is track and bridge together, one linear time-invariant
system (:class:`vbi.solvers.track_structure.TrackStructure`) integrated by the problem's
scheme (generalised-α or Newmark) in sparse form, K̂ factorised once. The vehicle is
integrated as without a track, and the two are coupled by the contact springs between
wheel and rail, ``F_i = k_i (u_r(x_i) + r(x_i) − y_w,i)`` (Eq. 18 with the rail's
deflection ``u_r`` under the wheel, its Hermite interpolation) — the wheel gets ``+F_i``,
the rail ``−(G_i + F_i)`` at ``x_i``. The two solvers of :mod:`vbi.solvers.coupled` are
solved by the direct solver (the monolithic, time-varying one of
:mod:`vbi.solvers.coupled`): at every step the vehicle's and the structure's predictors
are formed (the structure's with one banded solve for the whole batch), the structure's
flexibility at the contact points ``D_s(t_j) = N_j K̂_s⁻¹ N_jᵀ`` (n_axles solves, shared
by the batch; each column K̂⁻¹ e_d at a rail DOF d is computed once per crossing and
cached while axles pass it), the contact forces from the (n_axles × n_axles) compatibility system
``(k⁻¹ + W K̂_v⁻¹ L_v + D_s) F_j = N_j ẑ_j − D_s G + r_j − ŷ_w,j``, and both steps are
finished. (Zhang & Xia's whole-process iteration is not offered with a track: it
converges only when the structure is much stiffer than the contact springs.)

Contact laws (:class:`vbi.Problem` ``contact=``), the same as without a track:

* ``"linear"``: the compatibility system above;
* ``"rigid"``: the same system without ``k⁻¹``, ``(W K̂_v⁻¹ L_v + D_s) F_j = rhs``: the
  wheel's displacement is the rail's under it plus r at every t_j (the wheel's mass joins
  the rail's discrete equations; the convective terms of a moving contact are those the
  time-varying interpolation N_j gives);
* ``"loss"`` and ``"hertz"`` (:class:`vbi.elements.contact.ContactLaw`): the compression
  is linear in the forces, ``δ_j = rhs − A F_j`` with ``A = W K̂_v⁻¹ L_v + D_s``, and
  ``F_j = F_law(δ_j)`` is solved by the batched Newton's method of
  :mod:`vbi.solvers.newton` (n_axles unknowns per sample, Jacobian ``I + diag(F′) A``),
  started from the linear solution clipped at −G: where no wheel leaves the rail under
  "loss" that start is the answer, and the crossing equals "linear" bit for bit.

Bouc–Wen vehicle elements (:meth:`vbi.VehicleModel.with_elements`, ``solver="newton"``):
the vehicle is integrated with its linear stiffness K_lin and the hysteretic forces h
join the contact forces as unknowns of the step, (VE3) of
:mod:`vbi.solvers.vehicle_elements` — the no-track crossing's element law, residual and
Jacobian — with ``D_tot = W K̂_v⁻¹ L_v + D_s`` and ``d̂ = rhs`` above: the structure
enters through its linear flexibility at the contact points only. Newton starts from
h of the last step and the linear contact's F for it (clipped at −G for "loss" and
"hertz"); with every α = 1 and the linear contact one update from zero solves it. Not
with ``start="static"`` (the elements' static state depends on their loading path).

Tyre damping (``contact_damping``) adds ``c δ̇`` to the linear spring, δ̇ holding the
rail's velocity and the convective term ẋ·w′ of the wheel moving over the deflected rail
(:func:`_damped_forces`). Several vehicles (:class:`vbi.Moving`) and accelerations need
nothing more than their contact positions x_i(t_j); the cache of K̂⁻¹ columns follows
each axle in its own direction.

Starts: zero (the paper's: every load at t_0 zero) or ``start="static"``, the static
equilibrium of the coupled system (:mod:`vbi.solvers.static_start`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from threadpoolctl import threadpool_limits

from .._lazy import LazyModule
from ..elements.contact import ContactLaw
from .excitation import evaluate_profile
from .newton import newton, raise_not_converged
from .outputs import parse_outputs
from .results import SimulationResult, with_element_histories
from .static_start import static_state
from .taps import Recorder
from .vehicle_elements import VehicleElements, solve_elements_and_contact

sp = LazyModule("scipy.sparse")  # imported on first use: import vbi stays light

__all__ = ["march_track", "simulate_track", "TrackSimulationResult"]


@dataclass(frozen=True)
class TrackSimulationResult(SimulationResult):
    """A :class:`vbi.SimulationResult` of a crossing with a track; single (unbatched)
    runs keep the structure's states, for :meth:`rail_displacement` and
    :meth:`bridge_displacement` at any point.

    Parameters
    ----------
    t, histories, solver, sweeps, residual, problem
        As for :class:`vbi.SimulationResult`.
    structure_history : (n + 1, n_dof) ndarray, optional
        The structure's states z (track DOFs, then the bridge's modal coordinates) of a
        single run; None for a batch.
    newton_iterations : (n + 1,) int ndarray, optional
        With ``contact="loss"`` or ``"hertz"``, or Bouc–Wen vehicle elements: Newton updates
        used at each step (the most any sample needed; 0 where the linear start was the
        answer). None otherwise.
    element_names : tuple of str
        Names of the vehicle's hysteretic elements (empty without).
    element_deflection, element_z, element_force : ndarray, ``([S,] n + 1, E)``, optional
        With Bouc–Wen elements: Δ_e (m), z_e (m) and the spring force
        α·k·Δ + (1 − α)·k·z (N) of each element. None without.
    """

    structure_history: np.ndarray | None = None
    newton_iterations: np.ndarray | None = None
    element_names: tuple = ()
    element_deflection: np.ndarray | None = None
    element_z: np.ndarray | None = None
    element_force: np.ndarray | None = None

    def to_dataset(self):
        """:meth:`vbi.SimulationResult.to_dataset`; with Bouc–Wen elements, besides, their
        histories and the Newton record (as
        :meth:`vbi.solvers.results.NonlinearSimulationResult.to_dataset`).

        Returns
        -------
        xarray.Dataset

        Raises
        ------
        ImportError
            Without xarray (the optional extra ``vbi[studies]``).
        """
        ds = super().to_dataset()
        return with_element_histories(ds, self) if self.element_names else ds

    def _history(self) -> np.ndarray:
        if self.structure_history is None:
            raise ValueError("this needs the structure's history, which batched runs do not keep; "
                             "request 'rail@X' or 'bridge@X' outputs instead")
        return self.structure_history

    def bridge_displacement(self, x) -> np.ndarray:
        """Bridge deflection at positions ``x`` (m) over time: ``(n + 1, *x.shape)``, m."""
        x = np.asarray(x, dtype=float)
        if np.any((x < 0) | (x > self.problem.bridge.length)):
            raise ValueError(f"x must lie on the span [0, {self.problem.bridge.length:g}] m")
        structure = self.problem.track_structure
        q = structure.modal(self._history())
        return np.tensordot(q, self.problem.bridge_modal_values(x), axes=([1], [-1]))

    def rail_displacement(self, x) -> np.ndarray:
        """Rail deflection at positions ``x`` (m, 1-D, on the model's rail) over time:
        ``(n + 1, len(x))``, m."""
        B = self.problem.track_structure.model.rail_shape_matrix(np.atleast_1d(x))
        z = self._history()[:, : self.problem.track_structure.n_track]
        return (B @ z.T).T


class _RailColumns:
    """Columns ``K̂⁻¹ e_d`` of the structure's effective stiffness at rail DOFs d, cached.

    Each column is computed once, in blocks (the missing DOFs under the axles and the
    next ``prefetch`` rail nodes ahead of each in its direction of travel), kept in the
    rows of one buffer, and its row is freed once no axle will need its node again (for
    one vehicle toward +x: once every axle has passed it); so a crossing costs about two
    solves per rail node of the path instead of n_axles solves per step.
    """

    def __init__(self, structure, prefetch: int = 16):
        problem = structure.problem
        dofs = structure.contact[0]  # (n + 1, na, 4)
        #: one vehicle toward +x: the nodes behind the last axle are done with
        self.monotone = problem.uniform_motion
        self.ahead = np.where(problem.axle_velocities >= 0, 1, -1)  # (n + 1, na)
        #: the last step at which some axle needs each DOF (−1: never)
        self.last_use = np.full(structure.n_dof, -1)
        steps = np.broadcast_to(np.arange(dofs.shape[0])[:, None, None], dofs.shape)
        np.maximum.at(self.last_use, dofs.ravel(), steps.ravel())
        self.n = structure.n_dof
        self.solve = structure.integrator.solve
        self.rail_w = structure.model.rail_w
        self.node_of = np.full(self.n, -1)
        self.node_of[self.rail_w] = np.arange(self.rail_w.size)
        self.node_of[self.rail_w + 1] = np.arange(self.rail_w.size)
        self.prefetch = prefetch
        self.slot: dict[int, int] = {}
        self.free: list[int] = []
        self.buffer = np.empty((0, self.n))

    def _fill(self, needed: np.ndarray, j: int) -> None:
        last_node = self.rail_w.size - 1
        wanted = set()
        if self.monotone:
            starts = np.unique(self.node_of[needed])
            ranges = [(node, min(node + self.prefetch, last_node)) for node in starts]
        else:  # each axle's nodes and those ahead of it in its own direction
            na = self.ahead.shape[1]
            nodes = self.node_of[needed].reshape(na, -1)
            ranges = set()
            for a in range(na):
                lo, hi = int(nodes[a].min()), int(nodes[a].max())
                ranges.add((lo, min(hi + self.prefetch, last_node)) if self.ahead[j, a] > 0
                           else (max(lo - self.prefetch, 0), hi))
        for lo, hi in ranges:
            ahead = self.rail_w[lo:hi + 1]
            wanted.update(int(d) for d in np.concatenate([ahead, ahead + 1]))
        block = sorted(d for d in wanted if d not in self.slot)
        unit = np.zeros((len(block), self.n))
        unit[np.arange(len(block)), block] = 1.0
        columns = self.solve(unit)
        while len(self.free) < len(block):  # grow the buffer
            old = self.buffer.shape[0]
            grown = np.empty((max(2 * old, old + len(block), 64), self.n))
            grown[:old] = self.buffer
            self.free.extend(range(old, grown.shape[0]))
            self.buffer = grown
        for d, column in zip(block, columns):
            row = self.free.pop()
            self.buffer[row] = column
            self.slot[d] = row
        if self.monotone:
            behind = self.node_of[needed].min()  # every axle has passed the nodes before it
            done = [d for d in self.slot if self.node_of[d] < behind]
        else:
            done = [d for d in self.slot if self.last_use[d] < j]
        for d in done:
            self.free.append(self.slot.pop(d))

    def matrix(self, dj: np.ndarray, Nj: np.ndarray, j: int) -> np.ndarray:
        """``(n_axles, n_dof)``: K̂⁻¹ Nᵀ for the interpolation ``(dj, Nj)`` of step j."""
        flat = dj.ravel()
        if any(int(d) not in self.slot for d in flat):
            self._fill(flat, j)
        rows = np.repeat(np.arange(dj.shape[0]), dj.shape[1])
        cols = np.fromiter((self.slot[int(d)] for d in flat), dtype=int, count=flat.size)
        weights = sp.csr_matrix((Nj.ravel(), (rows, cols)), shape=(dj.shape[0], self.buffer.shape[0]))
        return weights @ self.buffer


def _initial_states(problem, n_batch: int, gravity: bool):
    """Vehicle and structure states, contact forces and the loads at t_0 (for α_f)."""
    structure = problem.track_structure
    nv = 0 if problem.moving_loads else problem.vehicle.n_dof
    na = problem.vehicle.n_axles
    y = np.zeros((n_batch, nv))
    z = np.zeros((n_batch, structure.n_dof))
    F = np.zeros((n_batch, na))
    fs0 = np.zeros_like(z)
    if gravity and problem.start == "static":
        s = static_state(problem)
        y[:] = s.vehicle
        z[:] = s.structure
        F[:] = s.contact_force
        G = problem.vehicle.axle_loads
        fs0[:] = structure.contact_columns(0) @ (-G - s.contact_force)
    return y, z, F, fs0


def march_track(problem, excitation: Callable[[int], np.ndarray], n_batch: int, observe: Callable,
                gravity: bool = True, tol: float = 1e-10, max_iterations: int = 50,
                rate: Callable[[int], np.ndarray] | None = None,
                elements_out: dict | None = None) -> np.ndarray:
    """The direct solver with a track, marching a batch step by step.

    Same interface as :func:`vbi.solvers.linear.march`; the wheels act on the rail, and
    the structure's states z are the track DOFs, then the bridge's modal coordinates.

    Parameters
    ----------
    problem : Problem
        A problem with a track (``problem.track`` not None).
    excitation : callable j → (n_batch, n_axles) array
        The (windowed) irregularity at the contact points at t_j, m, j = 1 … n.
    n_batch : int
        Number of independent excitations advanced together (samples, or the columns of
        a covariance factor), >= 1.
    observe : callable (j, (y, ẏ, ÿ), (z, ż, z̈), F) → None
        Called at j = 0 … n with the batch's states: vehicle DOFs ``(n_batch, n_dof)``,
        structure states ``(n_batch, n_structure)``, contact forces ``(n_batch, n_axles)`` N.
    gravity : bool
        Include the axle loads G (False: the response to r alone, as ETDM's random part
        needs; refused for a nonlinear contact law).
    tol : float
        ``contact="loss"`` and ``"hertz"``: Newton's tolerance on the scaled residual
        ``max abs(F − F_law(δ))/G``, as in :mod:`vbi.solvers.crossing`.
    max_iterations : int
        ``contact="loss"`` and ``"hertz"``: Newton updates allowed per step.
    rate : callable j → (n_batch, n_axles) array, optional
        With contact damping: the rate of the windowed irregularity at the contact
        points, d r̃/dt, m/s (see :func:`_damped_forces`).
    elements_out : dict, optional
        With Bouc–Wen vehicle elements, receives their histories ``"deflection"`` and
        ``"z"``, ``(n_batch, n + 1, E)`` m, and ``"part"``, the
        :class:`vbi.solvers.vehicle_elements.VehicleElements`.

    Returns
    -------
    (n + 1,) ndarray of int
        The Newton updates used at each step (zeros for the linear and rigid contacts).

    Raises
    ------
    ValueError
        For a nonlinear contact law without gravity (its laws are defined about the
        static axle loads), and for contact damping without ``rate``.
    vbi.NewtonConvergenceError
        If Newton's method does not reach ``tol`` within ``max_iterations`` at some step.
    """
    if problem.has_contact_damping and rate is None:
        raise ValueError("contact damping needs the rate of the irregularity at the contact points")
    if problem.is_nonlinear and not gravity:
        raise ValueError(f"contact={problem.contact!r} needs the axle loads (gravity=True): its law is "
                         f"defined about the static load G")
    with threadpool_limits(limits=1, user_api="blas"):
        return _march(problem, excitation, n_batch, observe, gravity, tol, max_iterations, rate,
                      elements_out)


def _damped_forces(problem, j, r, rdot, rhs, A, X, dj, states, G):
    """Contact forces with tyre damping, ``F = k δ + c δ̇``, at step j (column vectors per sample).

    With δ = rhs − A F (as for the linear spring) and the Newmark velocities
    ``ż_j = a3 z_j + h_z``, ``ẏ_j = a3 y_j + h_y`` (h from the states at t_{j−1}), the
    compression rate at a contact moving at ẋ_a over the rail, with N′ the slopes of the
    rail's shape functions under it, is

        δ̇ = a3 (δ − r̃) + N h_z − h_w + dr̃/dt + ẋ ∘ (N′ ẑ − E (G + F)),   E = N′ K̂_s⁻¹ Nᵀ,

    so ``(I + diag(κ) A + diag(c ẋ) E) F = κ ∘ rhs + c ∘ e`` with κ = k + c·a3 and
    ``e = −a3 r̃ + N h_z − h_w + dr̃/dt + ẋ ∘ (N′ ẑ − E G)`` — the track's form of
    :func:`vbi.solvers.linear._march_damped`'s system (there N = Φ, N′ = Ψ).
    """
    structure = problem.track_structure
    st = structure.integrator
    a3, a4, a5 = (st.coefficients.a[i] for i in (3, 4, 5))
    (y, yd, ydd), (z, zd, zdd), z_pred = states
    wheel = list(problem.vehicle.wheel_dofs)
    k, c = problem.axle_stiffness, problem.axle_damping
    xdot = problem.axle_velocities[j]
    Nj, Sj = structure.contact[1][j], structure.contact_slopes[j]
    h_w = -a3 * y[:, wheel] - a4 * yd[:, wheel] - (a5 * ydd[:, wheel] if a5 else 0.0)
    h_z = -a3 * z[:, dj] - a4 * zd[:, dj] - (a5 * zdd[:, dj] if a5 else 0.0)  # (S, na, 4)
    E = np.einsum("bak,ak->ab", X[:, dj], Sj)  # rail slope under a per unit load at b
    e = (-a3 * r + np.einsum("sak,ak->sa", h_z, Nj) - h_w + rdot
         + xdot * (np.einsum("sak,ak->sa", z_pred[:, dj], Sj) - E @ G))
    kappa = k + c * a3
    system = np.eye(k.size) + kappa[:, None] * A + (c * xdot)[:, None] * E
    return np.linalg.solve(system, (kappa * rhs + c * e).T).T


def _contact_newton(j, t, law, rhs, A, system, G, tol, max_iterations):
    """Contact forces ``F = F_law(rhs − F Aᵀ)`` of a batch at step j (module notes), by Newton."""
    na = A.shape[0]
    eye = np.eye(na)
    F0 = np.maximum(np.linalg.solve(system, rhs.T).T, -G)  # the linear solution, clipped

    def evaluate(x, sel, jacobian=True):
        Fl, dF = law.force(rhs[sel] - x @ A.T)
        return x - Fl, eye[None] + dF[:, :, None] * A[None], np.zeros((x.shape[0], 0))

    def fail(active, err, iterations):
        raise_not_converged(j, t, active, err, tol, max_iterations, iterations)

    F, _, iterations, _ = newton(evaluate, F0, G, tol, max_iterations, fail)
    return F, iterations


class _ElementWalk:
    """The Bouc–Wen elements of a batch's vehicle on the track: their states and the step's
    Newton solve of (VE3) (:mod:`vbi.solvers.vehicle_elements`) with the structure's
    flexibility D_s under the wheels."""

    def __init__(self, problem, n_batch: int, G: np.ndarray):
        vehicle = problem.vehicle
        self.part = VehicleElements(vehicle, problem.vehicle_integrator)
        E = self.part.n_elements
        self.contact = ContactLaw(problem.contact, problem.axle_stiffness, vehicle.axle_loads)
        self.G = G
        loads = vehicle.axle_loads
        self.scale = np.concatenate([self.part.yield_force,
                                     np.where(loads > 0, loads, problem.axle_stiffness * 1e-3)])
        self.exact_linear = self.part.all_elastic and self.contact.is_linear
        self.h, self.z, self.D = (np.zeros((n_batch, E)) for _ in range(3))
        self.t = problem.t

    def step(self, j, rhs, y_pred, Dtot, system, tol, max_iterations):
        """Contact and hysteretic forces at t_j, (F, h), and the Newton updates used; the
        element states move on to t_j."""
        part, E = self.part, self.part.n_elements
        D_hat = y_pred @ part.Bd.T
        x0 = None
        if not self.exact_linear:
            # start: h of the last step, F of the linear contact spring for that h
            F0 = np.linalg.solve(system, (rhs + self.h @ part.Wvh.T).T).T
            if not self.contact.is_linear:
                F0 = np.maximum(F0, -self.G)
            x0 = np.concatenate([self.h, F0], axis=1)

        def fail(active, err, iterations):
            raise_not_converged(j, self.t[j], active, err, tol, max_iterations, iterations)

        x, z, iterations, _ = solve_elements_and_contact(
            part, self.contact, part.law, self.z, self.D, D_hat, rhs, Dtot, x0, self.scale, tol,
            max_iterations, fail, self.exact_linear)
        h, F = x[:, :E], x[:, E:]
        self.D = D_hat + F @ part.GvF.T - h @ part.Gvh.T
        self.h, self.z = h, z
        return F, h, iterations


def _march(problem, excitation, n_batch, observe, gravity, tol=1e-10, max_iterations=50, rate=None,
           elements_out=None):
    structure = problem.track_structure
    st = structure.integrator
    vehicle = problem.vehicle
    moving = problem.moving_loads
    G = vehicle.axle_loads if gravity else np.zeros(vehicle.n_axles)
    na, n1 = vehicle.n_axles, problem.n_steps + 1
    dofs, N = structure.contact  # (n + 1, na, 4)
    columns = _RailColumns(structure)
    y, z, F, fs_prev = _initial_states(problem, n_batch, gravity)
    yd, ydd = np.zeros_like(y), np.zeros_like(y)
    zd, zdd = np.zeros_like(z), np.zeros_like(z)
    generalized = st.alpha_f != 0.0
    iterations = np.zeros(n1, dtype=int)
    damped = problem.has_contact_damping
    if not moving:
        veh = problem.vehicle_integrator
        wheel = list(vehicle.wheel_dofs)
        compliance = np.diag(problem.contact_compliance)  # 1/k; 0 for the rigid contact
        law = (ContactLaw(problem.contact, problem.axle_stiffness, vehicle.axle_loads)
               if problem.is_nonlinear else None)
        Dv = veh.Khat_inv[np.ix_(wheel, wheel)]
        veh_gain = veh.Khat_inv[:, wheel].T
        fv_prev = None
        if generalized and np.any(F):
            fv_prev = np.zeros_like(y)
            fv_prev[:, wheel] = F
        hysteretic = bool(getattr(vehicle, "elements", ()))
        if hysteretic:
            part, ew = _ElementWalk(problem, n_batch, G), None
            if elements_out is not None:
                ew = np.zeros((2, n_batch, n1, part.part.n_elements))
                elements_out["deflection"], elements_out["z"] = ew
                elements_out["part"] = part.part
    observe(0, (y, yd, ydd), (z, zd, zdd), F)
    for j in range(1, n1):
        dj, Nj = dofs[j], N[j]
        X = columns.matrix(dj, Nj, j)  # (na, ns): K̂⁻¹ Nᵀ, shared by the batch
        z_pred = st.predict(z, zd, zdd, fs_prev if generalized else None)
        if moving:
            load = np.broadcast_to(-G, (n_batch, na))
        else:
            y_pred = veh.predict(y, yd, ydd, fv_prev)
            Ds = np.einsum("bak,ak->ab", X[:, dj], Nj)  # rail deflection under a per unit load at b
            u_pred = np.einsum("sak,ak->sa", z_pred[:, dj], Nj)
            r_j = excitation(j)
            rhs = u_pred - Ds @ G + r_j - y_pred[:, wheel]
            if hysteretic:
                F, h, iterations[j] = part.step(j, rhs, y_pred, Dv + Ds, compliance + Dv + Ds, tol,
                                                max_iterations)
                if ew is not None:
                    ew[0][:, j], ew[1][:, j] = part.D, part.z
            elif damped:
                F = _damped_forces(problem, j, r_j, rate(j), rhs, Dv + Ds, X, dj,
                                   ((y, yd, ydd), (z, zd, zdd), z_pred), G)
            elif law is None:
                F = np.linalg.solve(compliance + Dv + Ds, rhs.T).T
            else:
                F, iterations[j] = _contact_newton(j, problem.t[j], law, rhs, Dv + Ds, compliance + Dv + Ds,
                                                   G, tol, max_iterations)
            y_new = y_pred + F @ veh_gain
            if hysteretic:
                y_new = y_new - h @ part.part.gain_h
            yd, ydd = veh.finish(y_new, y, yd, ydd)
            y = y_new
            if generalized:
                if hysteretic:
                    fv_prev = -h @ part.part.Ah.T
                    fv_prev[:, wheel] += F
                else:
                    fv_prev = np.zeros_like(y)
                    fv_prev[:, wheel] = F
            load = -G - F
        z_new = z_pred + load @ X
        zd, zdd = st.finish(z_new, z, zd, zdd)
        z = z_new
        if generalized:
            fs_prev = np.zeros_like(z)
            for c in range(4):  # the rail loads at t_j, for step j + 1
                np.add.at(fs_prev, (slice(None), dj[:, c]), load * Nj[:, c])
        observe(j, (y, yd, ydd), (z, zd, zdd), F)
    return iterations


def simulate_track(problem, profile=None, solver: str = "direct", outputs=None, tol: float = 1e-10,
                   max_iterations: int = 50, rate_values: np.ndarray | None = None) -> TrackSimulationResult:
    """:func:`vbi.simulate` for a problem with a track, by the direct solver.

    The whole-process iteration is refused: it converges only when the structure under
    the wheels is much stiffer than the contact springs, and a track (1e8 N/m under an
    axle against a 2e9 N/m contact spring) is twenty times softer.

    Parameters
    ----------
    problem : Problem
        A problem with a track.
    profile : None, callable or array_like
        The irregularity, as for :func:`vbi.solvers.excitation.evaluate_profile`: None
        (smooth), ``r(x)`` in m of x in m (a leading sample axis runs a batch), or its
        values at the contact points, ``([S,] n + 1, n_axles)`` m.
    solver : {"direct", "newton"}
        "direct" for the linear and rigid contacts; "newton" (the same direct solver,
        with Newton's method on the contact forces in every step) for "loss" and
        "hertz", and for a vehicle with Bouc–Wen elements (Newton on the element and
        contact forces together); "newton" on a linear problem is the direct solver.
    outputs : iterable of str, optional
        Response names (:mod:`vbi.solvers.outputs`); default
        :func:`vbi.solvers.default_outputs`.
    tol : float
        Newton's tolerance on the scaled residuals (``solver="newton"``).
    max_iterations : int
        Newton updates allowed per step (``solver="newton"``).
    rate_values : ndarray, optional
        With contact damping: the rate of the windowed irregularity at the contact
        points, ``([S,] n + 1, n_axles)`` m/s, as :func:`vbi.simulate` computes it.

    Returns
    -------
    TrackSimulationResult
        The histories; for a single (unbatched) run also the structure's states;
        ``newton_iterations`` per step for a nonlinear contact (else None).

    Raises
    ------
    ValueError
        For ``solver`` other than "direct" and "newton", a nonlinear contact law with
        ``solver="direct"``, an unknown output or a wrongly shaped profile.
    vbi.NewtonConvergenceError
        If Newton's method does not converge at some step.
    """
    if solver not in ("direct", "newton"):
        raise ValueError(f"solver={solver!r}: with a track only solver='direct' runs (or 'newton' for "
                         f"contact='loss' or 'hertz'; the whole-process iteration diverges: the contact "
                         f"springs are much stiffer than the track)")
    if problem.is_nonlinear and solver != "newton":
        why = "Bouc–Wen vehicle elements" if problem.vehicle.elements else f"contact={problem.contact!r}"
        raise ValueError(f"a track problem with {why} is solved by solver='newton' (the default for it), "
                         f"not {solver!r}")
    specs = parse_outputs(problem, outputs)
    r = evaluate_profile(problem, profile)
    squeeze = r.ndim == 2
    r3 = r[None] if squeeze else r
    rec = Recorder(problem, specs, r3.shape[0], keep_modal=squeeze)
    rate = None
    if rate_values is not None:
        rate3 = rate_values[None] if rate_values.ndim == 2 else rate_values
        rate = lambda j: rate3[:, j]  # noqa: E731
    elements = {} if getattr(problem.vehicle, "elements", ()) else None
    iterations = march_track(problem, lambda j: r3[:, j], r3.shape[0], rec.record, tol=tol,
                             max_iterations=max_iterations, rate=rate, elements_out=elements)
    iterations.setflags(write=False)
    extra = {}
    if elements:
        D, z = elements["deflection"], elements["z"]
        f = elements["part"].element_force(D, z)
        if squeeze:
            D, z, f = D[0], z[0], f[0]
        for arr in (D, z, f):
            arr.setflags(write=False)
        extra = dict(element_names=tuple(e.name for e in problem.vehicle.elements), element_deflection=D,
                     element_z=z, element_force=f)
    return TrackSimulationResult(t=problem.t, histories=rec.histories(squeeze), solver=solver, sweeps=1,
                                 residual=0.0, problem=problem, structure_history=rec.modal,
                                 newton_iterations=iterations if problem.is_nonlinear else None, **extra)

