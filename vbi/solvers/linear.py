"""The linear engines: the direct (monolithic) solver and the whole-process iteration.

Both subsystems are advanced with Newmark-β (Eqs. 19–36) and coupled through the linear
contact springs of Eq. 18, ``F_i = k (y_b(x_i) + r(x_i) − y_w,i)``: the wheel gets
``+F_i``, the bridge ``−(G + F_i)`` at the contact point. Two solvers give the same
discrete solution:

* ``"direct"`` (:func:`march`): at every step the vehicle's and the bridge's Newmark
  predictors are formed, the contact forces at ``t_j`` are found from a small
  (n_axles × n_axles) compatibility system, and both steps are finished (a monolithic,
  time-varying solve);
* ``"iteration"`` (:func:`iterate`): the whole-process inter-system iteration of Zhang &
  Xia (2013): the vehicle runs over the whole history on ``rail = bridge deflection + r``,
  then the bridge runs over the whole history under the resulting forces, until the
  relative change of the contact-point deflections is below ``tol`` (optionally relaxed).

Both are vectorised over a batch of irregularity samples.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from threadpoolctl import threadpool_limits

from .problem import Problem
from .static_start import static_initial_states
from .taps import Recorder
from .track_crossing import march_track

__all__ = ["march", "iterate", "contact_blocks"]


def march(problem: Problem, excitation: Callable[[int], np.ndarray], n_batch: int,
          observe: Callable, gravity: bool = True,
          rate: Callable[[int], np.ndarray] | None = None, contact_blocks: bool = False) -> None:
    """The direct (monolithic, time-varying) solver, marching a batch step by step.

    At every step ``t_j`` both Newmark (or generalised-α) predictors are formed, the
    contact forces follow from the (n_axles × n_axles) compatibility system
    ``(I/k + W K̂_v⁻¹ L_v + Φ_c K̂_b⁻¹ Φ_cᵀ) F_j = Φ_c q̂_j − Φ_c K̂_b⁻¹ Φ_cᵀ G + r_j − ŷ_w,j``
    (Eq. 18 at t_j) and both steps are finished.

    Parameters
    ----------
    excitation : callable j → (n_batch, n_axles) array
        Irregularity at the contact points at t_j, m (already windowed), j = 1 … n.
    n_batch : int
        Number of independent excitations advanced together (samples, or the columns
        of a covariance factor).
    observe : callable (j, (y, ẏ, ÿ), (q, q̇, q̈), F) → None
        Called at j = 0 … n with the batch's states.
    gravity : bool
        Include the axle loads G on the bridge (False: the response to r alone, as
        ETDM's random part needs).
    rate : callable j → (n_batch, n_axles) array, optional
        With contact damping (:attr:`Problem.has_contact_damping`): the rate of the
        windowed irregularity at the contact points, d r̃/dt (m/s); see :func:`_march_damped`.
    contact_blocks : bool
        Form the contact-point mode products ``q Φcᵀ`` and ``F Φc`` from the nonzero
        blocks of Φc only (:func:`contact_blocks`): the axles on the deck and, on a chain
        of simple spans, each span's own modes. The same sums without their exact zero
        terms: equal to rounding (not bit for bit, the BLAS kernels differ), and cheaper
        when the train is long or the chain has many spans.
    """
    # small matrices, many steps: multi-threaded BLAS only adds overhead (and contends with
    # the threads that march column chunks or sample batches in parallel)
    with threadpool_limits(limits=1, user_api="blas"):
        if problem.track is not None:  # the wheels on the rail: (q, q̇, q̈) are the structure's states
            return march_track(problem, excitation, n_batch, observe, gravity, rate=rate)
        if problem.moving_loads:
            return _march_moving_loads(problem, n_batch, observe, gravity)
        if problem.has_contact_damping:
            if rate is None:
                raise ValueError("contact damping needs the rate of the irregularity at the contact points")
            return _march_damped(problem, excitation, rate, n_batch, observe, gravity)
        return _march(problem, excitation, n_batch, observe, gravity, contact_blocks)


class _ModalState:
    """The bridge's modal states of a batch, advanced in place (two buffers swapped every
    step, so an observer's arrays stay valid until the next step returns).

    The operations and their order are those of :meth:`Newmark.predict` and
    :meth:`Newmark.finish`, so the results are the same to the last bit; only the
    temporaries are gone (on a long batch they cost more than the arithmetic).
    """

    def __init__(self, integrator, shape: tuple[int, int]):
        self.it = integrator
        self.Py, self.Pv, self.Pa, self.f_prev_gain = integrator.predictor_gains
        self.a = integrator.coefficients.a
        self.q, self.qd, self.qdd = (np.zeros(shape) for _ in range(3))
        self._next = tuple(np.zeros(shape) for _ in range(3))
        self.pred, self._dy, self._tmp = (np.empty(shape) for _ in range(3))

    def predict(self, f_prev=None) -> np.ndarray:
        """Fills and returns ``self.pred`` (Newmark.predict)."""
        out, tmp = self.pred, self._tmp
        np.multiply(self.Py, self.q, out=out)
        np.multiply(self.Pv, self.qd, out=tmp)
        out += tmp
        np.multiply(self.Pa, self.qdd, out=tmp)
        out += tmp
        if self.f_prev_gain and f_prev is not None:
            np.add(out, self.f_prev_gain * self.it.load_response(f_prev), out=out)
        return out

    def advance(self, fb: np.ndarray) -> None:
        """q_j = pred + K̂⁻¹ fb, then Newmark.finish; the new states become current."""
        a0, a1, a2, a3, a4, a5 = self.a
        qn, qdn, qddn = self._next
        dy, tmp = self._dy, self._tmp
        np.multiply(fb, self.it.Khat_inv, out=tmp)
        np.add(self.pred, tmp, out=qn)
        np.subtract(qn, self.q, out=dy)
        np.multiply(a3, dy, out=qdn)
        np.multiply(a4, self.qd, out=tmp)
        qdn -= tmp
        if a5:
            np.multiply(a5, self.qdd, out=tmp)
            qdn -= tmp
        np.multiply(a0, dy, out=qddn)
        np.multiply(a1, self.qd, out=tmp)
        qddn -= tmp
        np.multiply(a2, self.qdd, out=tmp)
        qddn -= tmp
        self._next = (self.q, self.qd, self.qdd)
        self.q, self.qd, self.qdd = qn, qdn, qddn

    @property
    def states(self):
        return self.q, self.qd, self.qdd


def contact_blocks(problem: Problem) -> list[list[tuple[np.ndarray, np.ndarray, np.ndarray]]]:
    """The nonzero blocks of the contact-point mode shapes, step by step.

    Returns, for every step j = 0 … n, a list of ``(axles, modes, Φc[j][axles, modes])``
    whose blocks hold every nonzero of ``Φc[j]`` (n_axles × n_modes): one block per
    loaded span of a chain of simple spans (an axle on span s moves only the modes of
    span s, :attr:`vbi.MultiSpanBeam.mode_spans`), else one block of the axles on the
    deck and every mode. Axles off the deck appear in none.
    """
    phi = problem.contact_modes
    spans = getattr(problem.bridge, "mode_spans", None)
    on_deck = np.any(phi != 0.0, axis=2)
    every = np.arange(problem.n_modes)
    if spans is not None:
        spans = np.asarray(spans)[: problem.n_modes]
        modes_of = [np.flatnonzero(spans == s) for s in range(int(spans.max()) + 1)]
    out = []
    for j in range(phi.shape[0]):
        rows = np.flatnonzero(on_deck[j])
        if spans is None or rows.size == 0:
            out.append([(rows, every, phi[j][rows])] if rows.size else [])
            continue
        span_of = spans[np.argmax(np.abs(phi[j][rows]), axis=1)]
        if np.any((phi[j][rows] != 0.0) & (spans[None, :] != span_of[:, None])):
            out.append([(rows, every, phi[j][rows])])  # an axle moves another span's modes
            continue
        blocks = []
        for s in np.unique(span_of):
            r, m = rows[span_of == s], modes_of[s]
            blocks.append((r, m, phi[j][np.ix_(r, m)]))
        out.append(blocks)
    return out


def _march(problem, excitation, n_batch, observe, gravity, use_blocks=False):
    veh, bri = problem.vehicle_integrator, problem.bridge_integrator
    vehicle = problem.vehicle
    phi = problem.contact_modes  # (n+1, na, m)
    G = vehicle.axle_loads if gravity else np.zeros(vehicle.n_axles)
    wheel = list(vehicle.wheel_dofs)
    n1, na, S = problem.n_steps + 1, vehicle.n_axles, n_batch
    # wheel displacement per unit contact force: W K̂_v⁻¹ L_v; bridge: Φc K̂_b⁻¹ Φcᵀ
    Dv = veh.Khat_inv[np.ix_(wheel, wheel)]
    Db = np.einsum("jam,m,jbm->jab", phi, bri.Khat_inv, phi)
    system = np.diag(problem.contact_compliance) + Dv[None] + Db  # (n+1, na, na); 1/k = 0: rigid
    system_inv_T = np.linalg.inv(system).transpose(0, 2, 1)
    gravity_u = np.einsum("jab,b->ja", Db, G)  # deflection response to G at t_j
    veh_gain = veh.Khat_inv[:, wheel].T  # (na, n_dof): F @ veh_gain = K̂⁻¹ L F
    y = np.zeros((S, vehicle.n_dof))
    v, a = np.zeros_like(y), np.zeros_like(y)
    bridge = _ModalState(bri, (S, problem.n_modes))
    F = np.zeros((S, na))  # F_0 = 0, and every load at t_0 is zero (zero start)
    generalized = veh.alpha_f != 0.0  # loads at t_{j−1} enter step j (generalised-α)
    fv_prev = fb_prev = None
    if gravity and problem.start == "static":  # the coupled static equilibrium at t_0, at rest
        y, q0, F, fv0, fb0 = static_initial_states(problem, S)
        bridge.q[...] = q0
        if generalized:
            fv_prev, fb_prev = fv0, fb0
    observe(0, (y, v, a), bridge.states, F)
    # until the first axle reaches the deck the bridge carries nothing and stays at rest:
    # skip its (exactly zero) update on the approach
    on_deck = np.flatnonzero(np.any(phi != 0.0, axis=(1, 2)))
    first_on_deck = on_deck[0] if on_deck.size else n1
    blocks = contact_blocks(problem) if use_blocks else None
    for j in range(1, n1):
        y_pred = veh.predict(y, v, a, fv_prev)
        if j < first_on_deck:
            F = (excitation(j) - y_pred[:, wheel]) @ system_inv_T[j]
            y_new = y_pred + F @ veh_gain
            v, a = veh.finish(y_new, y, v, a)
            y = y_new
            if generalized:
                fv_prev = np.zeros_like(y)
                fv_prev[:, wheel] = F
            observe(j, (y, v, a), bridge.states, F)
            continue
        q_pred = bridge.predict(fb_prev)
        if use_blocks:
            rhs = np.zeros((S, na))
            for rows, modes, block in blocks[j]:
                rhs[:, rows] = q_pred[:, modes] @ block.T
            rhs -= gravity_u[j]
            rhs += excitation(j)
            rhs -= y_pred[:, wheel]
            F = rhs @ system_inv_T[j]
            fb = np.zeros((S, problem.n_modes))
            for rows, modes, block in blocks[j]:
                fb[:, modes] = (-G[rows] - F[:, rows]) @ block
        else:
            rhs = q_pred @ phi[j].T - gravity_u[j] + excitation(j) - y_pred[:, wheel]
            F = rhs @ system_inv_T[j]
            fb = (-G - F) @ phi[j]
        y_new = y_pred + F @ veh_gain
        bridge.advance(fb)
        v, a = veh.finish(y_new, y, v, a)
        y = y_new
        if generalized:
            fv_prev = np.zeros_like(y)
            fv_prev[:, wheel] = F
            fb_prev = fb
        observe(j, (y, v, a), bridge.states, F)


def _march_damped(problem, excitation, rate, n_batch, observe, gravity):
    """:func:`march` with tyre damping: ``F = k δ + c δ̇`` at every contact (row vectors).

    With the Newmark (generalised-α) velocity update ``ẏ_j = a3 y_j + h_y`` for vehicle and
    bridge alike (``h`` from the states at t_{j−1}), and ``q_j = q̂_j − (G + F) P``,
    ``P = Φ_j K̂_b⁻¹``, ``y_j = ŷ_j + F Kᵥ`` (wheels: ``F Dᵥ``),

        δ = ρ − F Dᵀ,   ρ = q̂ Φᵀ − G D_b + r̃ − ŷ_w,   D = Dᵥ + D_b,
        δ̇ = a3 (δ − r̃) + h_q Φᵀ − h_w + ẋ ∘ (q_j Ψᵀ) + dr̃/dt,

    (Ψ the mode slopes at the contacts, ẋ the axle speeds), so the forces solve one
    (n_axles × n_axles) system per step, ``F M_j = κ ∘ ρ + c ∘ e``, with κ = k + c·a3,
    ``M_j = I + Dᵀ diag(κ) + E diag(c ẋ)``, ``E = P Ψᵀ`` and
    ``e = −a3 r̃ + h_q Φᵀ − h_w + dr̃/dt + ẋ ∘ (q̂ Ψᵀ − G E)``.
    """
    veh, bri = problem.vehicle_integrator, problem.bridge_integrator
    vehicle, k, c = problem.vehicle, problem.axle_stiffness, problem.axle_damping
    phi, psi = problem.contact_modes, problem.contact_slopes  # (n+1, na, m)
    xdot = problem.axle_velocities  # (n+1, na)
    G = vehicle.axle_loads if gravity else np.zeros(vehicle.n_axles)
    wheel = list(vehicle.wheel_dofs)
    n1, na, S = problem.n_steps + 1, vehicle.n_axles, n_batch
    a3, a4, a5 = (veh.coefficients.a[i] for i in (3, 4, 5))
    Dv = veh.Khat_inv[np.ix_(wheel, wheel)]
    P = phi * bri.Khat_inv  # (n+1, na, m)
    Db = np.einsum("jam,jbm->jab", P, phi)
    E = np.einsum("jam,jbm->jab", P, psi)
    kappa = k + c * a3
    cx = c[None, :] * xdot  # (n+1, na)
    M = np.eye(na)[None] + (Dv[None] + Db).transpose(0, 2, 1) * kappa[None, None, :] + E * cx[:, None, :]
    M_inv = np.linalg.inv(M)
    gravity_u = np.einsum("jab,b->ja", Db, G)
    gravity_E = np.einsum("a,jab->jb", G, E)
    veh_gain = veh.Khat_inv[:, wheel].T
    y = np.zeros((S, vehicle.n_dof))
    v, a = np.zeros_like(y), np.zeros_like(y)
    q = np.zeros((S, problem.n_modes))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    F = np.zeros((S, na))
    observe(0, (y, v, a), (q, qd, qdd), F)
    generalized = veh.alpha_f != 0.0
    fv_prev = fb_prev = None
    for j in range(1, n1):
        y_pred = veh.predict(y, v, a, fv_prev)
        q_pred = bri.predict(q, qd, qdd, fb_prev)
        r, rdot = excitation(j), rate(j)
        h_w = -a3 * y[:, wheel] - a4 * v[:, wheel] - (a5 * a[:, wheel] if a5 else 0.0)
        h_q = -a3 * q - a4 * qd - (a5 * qdd if a5 else 0.0)
        rho = q_pred @ phi[j].T - gravity_u[j] + r - y_pred[:, wheel]
        e = -a3 * r + h_q @ phi[j].T - h_w + rdot + xdot[j] * (q_pred @ psi[j].T - gravity_E[j])
        F = (kappa * rho + c * e) @ M_inv[j]
        y_new = y_pred + F @ veh_gain
        fb = (-G - F) @ phi[j]
        q_new = q_pred + fb * bri.Khat_inv
        v, a = veh.finish(y_new, y, v, a)
        qd, qdd = bri.finish(q_new, q, qd, qdd)
        y, q = y_new, q_new
        if generalized:
            fv_prev = np.zeros_like(y)
            fv_prev[:, wheel] = F
            fb_prev = fb
        observe(j, (y, v, a), (q, qd, qdd), F)


def _march_moving_loads(problem: Problem, n_batch: int, observe: Callable, gravity: bool) -> None:
    """Constant axle loads without dynamics: the bridge under −G alone, F ≡ 0."""
    bri = problem.bridge_integrator
    phi = problem.contact_modes
    G = problem.vehicle.axle_loads if gravity else np.zeros(problem.vehicle.n_axles)
    q = np.zeros((n_batch, problem.n_modes))
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    none = np.zeros((n_batch, 0))
    F = np.zeros((n_batch, problem.vehicle.n_axles))
    fb_prev = np.zeros_like(q)
    if gravity and problem.start == "static":
        _, q, _, _, fb_prev = static_initial_states(problem, n_batch)
    observe(0, (none, none, none), (q, qd, qdd), F)
    for j in range(1, problem.n_steps + 1):
        fb = np.broadcast_to(-G @ phi[j], q.shape)
        q, qd, qdd = bri.step(q, qd, qdd, fb, fb_prev)
        fb_prev = fb
        observe(j, (none, none, none), (q, qd, qdd), F)


def iterate(problem: Problem, r: np.ndarray, rec: Recorder,
               tol: float, relaxation: float, max_sweeps: int):
    """Whole-process inter-system iteration (Zhang & Xia 2013); returns (sweeps, residual).

    ValueError for ``contact="rigid"``: the vehicle's sweep rides on its contact springs."""
    if problem.contact == "rigid":
        raise ValueError("contact='rigid' is not solved by the whole-process iteration (its vehicle sweep "
                         "rides on contact springs): use solver='direct'")
    vehicle, k = problem.vehicle, problem.axle_stiffness
    wheel = list(vehicle.wheel_dofs)
    # the vehicle on its contact springs over a prescribed rail: K + L k Lᵀ, load L k rail
    veh = problem.integrator(vehicle.M, vehicle.C, vehicle.K + (vehicle.L * k) @ vehicle.L.T)
    bri = problem.bridge_integrator
    phi = problem.contact_modes
    G = vehicle.axle_loads
    S, n1, na = r.shape
    u = np.zeros_like(r)  # contact-point deflections; first sweep on a rigid bridge
    F = np.zeros_like(r)
    y0, q0, F0, _, fb0 = static_initial_states(problem, S) if problem.start == "static" else (
        np.zeros((S, vehicle.n_dof)), np.zeros((S, problem.n_modes)), None, None, None)
    if F0 is not None:  # static start: u, F, loads at t_0 from the static equilibrium
        u[:, 0], F[:, 0] = q0 @ phi[0].T, F0
    residual = np.inf
    for sweep in range(1, max_sweeps + 1):
        rail = u + r
        y = y0.copy()
        v, a = np.zeros_like(y), np.zeros_like(y)
        rec.record_vehicle(0, (y, v, a))  # every sweep overwrites the last one's record
        load_prev = np.zeros_like(y)
        if F0 is not None:
            load_prev[:, wheel] = k * u[:, 0]
        for j in range(1, n1):
            load = np.zeros_like(y)
            load[:, wheel] = k * rail[:, j]
            y, v, a = veh.step(y, v, a, load, load_prev)
            load_prev = load
            F[:, j] = k * (rail[:, j] - y[:, wheel])
            rec.record_vehicle(j, (y, v, a))
        q = q0.copy()
        qd, qdd = np.zeros_like(q), np.zeros_like(q)
        u_new = np.zeros_like(u)
        u_new[:, 0] = u[:, 0]
        rec.record_bridge(0, (q, qd, qdd))
        fb_prev = np.zeros_like(q) if fb0 is None else fb0
        for j in range(1, n1):
            fb = (-G - F[:, j]) @ phi[j]
            q, qd, qdd = bri.step(q, qd, qdd, fb, fb_prev)
            fb_prev = fb
            u_new[:, j] = q @ phi[j].T
            rec.record_bridge(j, (q, qd, qdd))
        change = np.sqrt(((u_new - u) ** 2).sum(axis=(1, 2)))
        scale = np.sqrt((u_new**2).sum(axis=(1, 2)))
        residual = float(np.max(change / np.where(scale > 0, scale, 1.0)))
        u = u + relaxation * (u_new - u)
        if residual < tol:
            break
    else:
        raise RuntimeError(f"whole-process iteration did not converge in {max_sweeps} sweeps "
                           f"(relative change {residual:.2e} > tol {tol:.1e}); try a "
                           f"relaxation factor < 1 or solver='direct'")
    for j in range(n1):
        rec.record_contact(j, F[:, j])
    return sweep, residual


