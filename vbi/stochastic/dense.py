"""Dense ETDM: the explicit map of the coupled system with its N × N matrices (Sections 5.1–5.4).

The nine steps of Section 5.4, and how each is done here:

1–3. Unit impulses on each wheelset give the vehicle's coefficient matrices (Eqs. 37–38)
     and from them A_v,w (Eq. 43). The vehicle is time invariant, so one impulse per
     wheel at ``t_1`` suffices: ``A_v(j, p) = h_v[j − p]`` and A_v,w is block Toeplitz.
4–6. Unit impulses at the contact points give the bridge's coefficient matrices (Eq. 39)
     and A_b,w (Eq. 44). In modal coordinates the impulse response of every mode is
     one scalar sequence ``g_m[k]``; only the load's position changes with ``p``:
     ``A_b,w[(j, a), (p, b)] = Σ_m φ_m(x_a(t_j)) g_m[j − p] φ_m(x_b(t_p))``.
     With a track the structure under the wheels (track and modes) is not modal: its
     A_s,w takes one unit impulse per unknown force, marched as one batch
     (:mod:`vbi.stochastic.track_impulses`), which also gives the structure outputs' rows.
7.   Compatibility (Eq. 42) gives ``F = A r + B`` (Eqs. 45–46) with
     ``A = D⁻¹``, ``D = A_v,w + A_b,w + I/k``, ``B = −A A_b,w G`` (signs: the bridge carries
     ``−(G + F)``, see the README). D is block lower triangular (causality); scaling each
     block row by its diagonal block's inverse makes it unit lower triangular, so A is
     applied by one triangular solve, never formed.
8.   ``E(F) = A E(r) + B`` (Eq. 47) and ``cov(F) = A cov(r) Aᵀ`` (Eq. 48), with cov(r) of
     Eqs. 49–51 from the correlation R_W(τ) of the band-limited field (the field Monte
     Carlo samples: one random field for every method) at the axle-position differences,
     times the problem's taper window ``w_j w_p``.
     cov(r) has low numerical rank (the field is smooth); a rank-revealing pivoted
     Cholesky factor ``cov(r) ≈ U Uᵀ`` (LAPACK ``dpstrf``,
     :func:`~vbi.stochastic.covariance.irregularity_covariance_factor`) gives
     ``cov(F) = Z Zᵀ``, ``Z = A U``.
9.   Only the requested responses are formed (Eqs. 52–55): each is a row matrix Ã
     (n × n·n_axles) acting on F, so its mean is ``Ã E(F)`` (+ gravity for the bridge)
     and its standard deviation the row norms of ``Ã Z``.
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np

from .._lazy import LazyModule
from ..solvers.excitation import evaluate_profile, evaluate_profile_rate
from ..solvers.outputs import OutputSpec, parse_outputs
from ..solvers.problem import Problem
from ..solvers.track_structure import STRUCTURE_KINDS
from .covariance import QuadratureColumns, irregularity_covariance_factor, path_length
from .memory import check_memory
from .smooth_run import SmoothRun
from .statistics import Statistics
from .track_impulses import structure_impulse_responses

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = ["ExplicitMap", "explicit_map", "dense_etdm", "impulse_responses", "block_toeplitz", "lag_diagonal"]


def impulse_responses(integrator, n_inputs_to_dofs: np.ndarray, n_steps: int):
    """Responses (y, ẏ, ÿ) at t_1 … t_n to unit loads at t_1, one batch entry per input.

    ``n_inputs_to_dofs`` (n_inputs, n_dof) maps each unit input to a load vector.
    Returns three arrays (n_steps, n_inputs, n_dof): index k is the lag j − p.
    """
    n_in, n_dof = n_inputs_to_dofs.shape
    f = np.zeros((n_in, n_steps + 1, n_dof))
    f[:, 1, :] = n_inputs_to_dofs
    zero = np.zeros((n_in, n_dof))
    Y, V, A = integrator.run(f, y0=zero, v0=zero, a0=zero)
    return tuple(np.ascontiguousarray(X[:, 1:, :].transpose(1, 0, 2)) for X in (Y, V, A))


def block_toeplitz(blocks: np.ndarray) -> np.ndarray:
    """Causal block-Toeplitz matrix: block (j, p) is ``blocks[j − p]`` for j ≥ p, else 0.

    Parameters
    ----------
    blocks : (n, a, b) ndarray
        Block k is the one at lag j − p = k.

    Returns
    -------
    (n·a, n·b) ndarray
        In row-major (j, a, p, b) order.
    """
    n, na, nb = blocks.shape
    padded = np.zeros((2 * n - 1, na, nb))  # lags −(n − 1) … n − 1, zero below 0
    padded[n - 1:] = blocks
    s0, s1, s2 = padded.strides
    # view[j, a, p, b] = padded[n − 1 + j − p, a, b]: one strided gather, copied once
    view = np.lib.stride_tricks.as_strided(padded[n - 1:], shape=(n, na, n, nb), strides=(s0, s1, -s0, s2),
                                           writeable=False)
    return view.copy().reshape(n * na, n * nb)  # C order, writeable


def lag_diagonal(D4: np.ndarray, k: int) -> np.ndarray:
    """The blocks (k + i, :, i, :), i = 0 … n − k − 1, of a (n, a, n, b) array, as a view.

    A strided view (no copy, writeable when ``D4`` is): ``view[i] is D4[k + i, :, i, :]``,
    so adding to it adds to the k-th block sub-diagonal in place.

    Parameters
    ----------
    D4 : (n, a, n, b) ndarray
        A block matrix split into its (step, row, step, column) indices.
    k : int
        The lag j − p, 0 <= k < n.

    Returns
    -------
    (n − k, a, b) ndarray view
    """
    n, na, _, nb = D4.shape
    s0, s1, s2, s3 = D4.strides
    if D4.flags.c_contiguous:  # the ndarray constructor: a view at a small fraction of as_strided's cost
        return np.ndarray((n - k, na, nb), D4.dtype, buffer=D4, offset=k * s0, strides=(s0 + s2, s1, s3))
    return np.lib.stride_tricks.as_strided(D4[k:], shape=(n - k, na, nb), strides=(s0 + s2, s1, s3))


class ExplicitMap:
    """The explicit map of the coupled system, ``F = A r + B`` (Eqs. 45–46), and output rows.

    Built by :func:`explicit_map`; apply it to any irregularity sample with
    :meth:`forces` and :meth:`response`.

    Parameters
    ----------
    problem : Problem
        A linear problem, with or without a track, from the zero or the static start
        (see :func:`explicit_map`).
    specs : tuple of OutputSpec
        The parsed outputs whose rows are kept (:func:`vbi.solvers.parse_outputs`); with a
        track the structure outputs' rows are made only for these.

    Attributes
    ----------
    B : (n, n_axles) ndarray
        The deterministic part of the contact forces, N (Eq. 46; from the static start the
        smooth crossing's forces, :mod:`vbi.stochastic.smooth_run`).
    n_steps, n_axles, N : int
        Steps n, axles, and the number of unknown forces N = n · n_axles.
    """

    def __repr__(self) -> str:
        return (f"ExplicitMap(N={self.N} unknown contact forces = {self.n_steps} steps × "
                f"{self.n_axles} axles, outputs: {', '.join(s.name for s in self.specs)})")

    def __init__(self, problem: Problem, specs: tuple[OutputSpec, ...]):
        self.problem = problem
        self.specs = specs
        vehicle, n = problem.vehicle, problem.n_steps
        na = vehicle.n_axles
        self.n_steps, self.n_axles, self.N = n, na, n * na
        # Steps 1–3: vehicle impulse responses, A_v,w (Eq. 43)
        self._hv = impulse_responses(problem.vehicle_integrator, vehicle.L.T, n)
        hw = self._hv[0][:, :, list(vehicle.wheel_dofs)]  # (lag, source b, wheel a)
        D = block_toeplitz(hw.transpose(0, 2, 1))  # A_v,w: (N, N), block (j, p) = hw[j − p]ᵀ
        D4 = D.reshape(n, na, n, na)
        G = vehicle.axle_loads
        self._rows: dict[str, np.ndarray] = {}
        if problem.track is None:
            self._add_modal_bridge(D4, G)
        else:  # Steps 4–6 with a track: the structure's impulse responses at the contact points
            A_sw, self._rows = structure_impulse_responses(problem, specs)
            D += A_sw
            self.A_bw_G = (A_sw @ np.tile(G, n)).reshape(n, na)
        D[np.diag_indices(self.N)] += np.tile(problem.contact_compliance, n)  # 1/k; 0 when rigid
        # Step 7: D block lower triangular → unit lower triangular after block scaling
        self._diag_inv = np.linalg.inv(D4[np.arange(n), :, np.arange(n), :])  # (n, na, na)
        for j in range(n):  # scale block row j by Δ_j⁻¹
            D4[j] = np.tensordot(self._diag_inv[j], D4[j], axes=(1, 0))
        self._L = D
        self._start = None
        if problem.start == "static":
            # the fluctuating part is the same linear map (zero initial state); the mean is the
            # crossing of the smooth deck from the static equilibrium, by the direct solver
            self._start = SmoothRun(problem, specs)
            self.B = self._start.forces[1:]
        else:
            self.B = self.forces_from_rhs(-self.A_bw_G)  # Eq. 46, (n, na)

    def _add_modal_bridge(self, D4: np.ndarray, G: np.ndarray) -> None:
        """Steps 4–6 without a track: the bridge's modal impulse responses, A_b,w (Eq. 44),
        added to ``D4`` (and, with tyre damping, its rate terms)."""
        problem = self.problem
        n, na, m = self.n_steps, self.n_axles, problem.n_modes
        # modes are uncoupled: one batch entry loading every mode at once gives all g_m
        self._gb = tuple(g[:, 0, :] for g in
                         impulse_responses(problem.bridge_integrator, np.ones((1, m)), n))
        phi = problem.contact_modes[1:]  # (n, na, m) at t_1 … t_n
        self._phi = phi
        g0 = self._gb[0]
        self.A_bw_G = np.zeros((n, na))  # contact-point response to the axle loads, A_b,w G
        for k in range(n):
            blocks = (phi[k:] * g0[k]) @ phi[: n - k].transpose(0, 2, 1)  # (n−k, a, b)
            lag_diagonal(D4, k)[...] += blocks
            self.A_bw_G[k:] += blocks @ G
        if problem.has_contact_damping:
            self._add_contact_damping(D4, G)

    def _add_contact_damping(self, D4: np.ndarray, G: np.ndarray) -> None:
        """Tyre damping, ``F = k δ + c δ̇``: with δ̇ = dr̃/dt − (Ȧ_v,w + Ȧ_b,w) F − Ȧ_b,w G,

            (I/k + A_v,w + A_b,w + (c/k)(Ȧ_v,w + Ȧ_b,w)) F = r̃ + (c/k) dr̃/dt − (A_b,w + (c/k) Ȧ_b,w) G,

        where Ȧ holds the velocity impulse responses (the wheels' and the modes') and, for the
        deck, the convective part ẋ_a ψ(x_a) g[j − p] φ(x_b) of its slope ψ under a moving
        contact. Rows (j, a) of the rate terms carry c_a/k_a; the right-hand side is then
        :meth:`excitation`.
        """
        problem = self.problem
        n, na = self.n_steps, self.n_axles
        ck = problem.axle_damping / problem.axle_stiffness  # (na,), s
        self._damping_ratio = ck
        wheel = list(problem.vehicle.wheel_dofs)
        hw_rate = self._hv[1][:, :, wheel]
        D4 += ck[None, :, None, None] * block_toeplitz(hw_rate.transpose(0, 2, 1)).reshape(n, na, n, na)
        phi, psi = self._phi, problem.contact_slopes[1:]
        xdot = problem.axle_velocities[1:]  # (n, na)
        g0, g1 = self._gb[0], self._gb[1]
        for k in range(n):
            rows = phi[k:] * g1[k] + xdot[k:, :, None] * psi[k:] * g0[k]  # (n−k, a, m)
            blocks = ck[None, :, None] * (rows @ phi[: n - k].transpose(0, 2, 1))
            lag_diagonal(D4, k)[...] += blocks
            self.A_bw_G[k:] += blocks @ G

    def excitation(self, r) -> np.ndarray:
        """The right-hand side the map acts on, (…, n, n_axles): the windowed irregularity
        r̃ at t_1 … t_n, plus (c/k)·dr̃/dt with tyre damping (``r`` must then be a callable
        profile, whose slope :func:`~vbi.solvers.excitation.evaluate_profile_rate` takes).

        Parameters
        ----------
        r : callable or array
            A profile r(x) (m), or its values at the contact points (without damping).

        Returns
        -------
        (…, n, n_axles) ndarray
        """
        values = self._contact_values(r)
        if not self.problem.has_contact_damping:
            return values
        if not (callable(r) or r is None):
            raise ValueError("with contact damping the explicit map needs the profile's slope: give r as "
                             "a callable profile (e.g. vbi.IrregularitySamples), not as values")
        return values + self._damping_ratio * evaluate_profile_rate(self.problem, r)[..., 1:, :]

    # ------------------------------------------------------------------ the map
    def forces_from_rhs(self, rhs: np.ndarray) -> np.ndarray:
        """Solve the compatibility equations ``D F = rhs`` (the explicit map without B).

        Parameters
        ----------
        rhs : (…, n, n_axles) or (N, q) array_like
            Right-hand sides, m: per sample, or as q columns of length N.

        Returns
        -------
        ndarray, same shape as ``rhs``
            The forces, N.
        """
        rhs = np.asarray(rhs, dtype=float)
        if rhs.ndim >= 2 and rhs.shape[-2:] == (self.n_steps, self.n_axles):
            lead = rhs.shape[:-2]
            cols = rhs.reshape(-1, self.N).T
            out = self._solve(cols)
            return out.T.reshape(lead + (self.n_steps, self.n_axles))
        return self._solve(rhs)

    def _solve(self, cols: np.ndarray) -> np.ndarray:
        n, na = self.n_steps, self.n_axles
        scaled = np.einsum("jab,jbq->jaq", self._diag_inv, cols.reshape(n, na, -1))
        return sla.solve_triangular(self._L, scaled.reshape(self.N, -1), lower=True,
                                    unit_diagonal=True, check_finite=False)

    def forces(self, r) -> np.ndarray:
        """Contact forces F(t_1 … t_n) = A r + B for irregularity values or a profile.

        Parameters
        ----------
        r : callable, (…, n + 1, n_axles) or (…, n, n_axles) array
            A profile r(x) (m), or its values at the contact points.

        Returns
        -------
        (…, n + 1, n_axles) ndarray
            Contact forces, N, positive in compression, with F_0 = 0 (the static contact
            forces for ``start="static"``).

        Raises
        ------
        ValueError
            If an array ``r`` has the wrong shape.
        """
        F = self.forces_from_rhs(self.excitation(r)) + self.B
        F0 = np.broadcast_to(self.initial_forces, F.shape[:-2] + (1, self.n_axles))
        return np.concatenate([F0, F], axis=-2)

    @property
    def initial_forces(self) -> np.ndarray:
        """Contact forces at t_0, (n_axles,) N: zero, or the static ones for ``start="static"``."""
        if self._start is None:
            return np.zeros(self.n_axles)
        return self._start.forces[0]

    def initial_value(self, spec: OutputSpec) -> float:
        """An output at t_0 (deterministic): 0, or its static value for ``start="static"``.

        Parameters
        ----------
        spec : OutputSpec
            A vehicle or structure output.

        Returns
        -------
        float
            In the output's SI unit.
        """
        if self._start is None:
            return 0.0
        return float(self._start.value(spec)[0])

    def _contact_values(self, r) -> np.ndarray:
        """Windowed irregularity at the contact points at t_1 … t_n, (…, n, n_axles)."""
        if callable(r) or r is None:
            return evaluate_profile(self.problem, r)[..., 1:, :]  # windowed there
        r = np.asarray(r, dtype=float)
        if r.ndim < 2 or r.shape[-2:] not in ((self.n_steps + 1, self.n_axles), (self.n_steps, self.n_axles)):
            raise ValueError(f"r must have shape (..., {self.n_steps + 1}, {self.n_axles}), got {r.shape}")
        if r.shape[-2] == self.n_steps + 1:
            r = r[..., 1:, :]
        if self.problem.taper > 0:
            r = r * self.problem.axle_window[1:]
        return r

    # ------------------------------------------------------------------ output rows
    def rows(self, spec: OutputSpec) -> np.ndarray:
        """Ã of Eqs. 52–53 for one output, so that ``y(t_1 … t_n) = Ã F (+ c)``.

        Parameters
        ----------
        spec : OutputSpec
            The output (kept after the first call).

        Returns
        -------
        (n, n · n_axles) ndarray
            Response per unit contact force (SI units of the output per N).

        Raises
        ------
        ValueError
            For contact forces and wheel unloading, which are F itself and have no rows;
            with a track, for a structure output the map was not built with (its rows
            come from the impulse runs of :mod:`vbi.stochastic.track_impulses`).
        """
        if spec.name in self._rows:
            return self._rows[spec.name]
        n, na = self.n_steps, self.n_axles
        if spec.kind in STRUCTURE_KINDS and self.problem.track is not None:
            raise ValueError(f"output {spec.name!r}: with a track the explicit map keeps the rows of the "
                             f"outputs it was built with; build it with outputs=[..., {spec.name!r}]")
        if spec.kind == "vehicle":
            kernel = self._hv[spec.order][:, :, spec.index]  # (lag, source b)
            rows = block_toeplitz(kernel[:, None, :])  # (n, n·n_axles)
        elif spec.kind == "bridge":
            phi_x = self.problem.bridge_modal_values(np.array(spec.x), spec.quantity)  # (m,)
            weights = self._gb[spec.order] * phi_x  # (lag, m)
            P = self._phi.reshape(n * na, -1) @ weights.T  # ((p, b), lag)
            P = P.reshape(n, na, n)
            lag = np.arange(n)[:, None] - np.arange(n)[None, :]
            rows = P[np.arange(n)[None, :], :, np.clip(lag, 0, None)]  # (j, p, b)
            rows[lag < 0] = 0.0
            rows = -rows.reshape(n, n * na)  # the bridge carries −F
        else:
            raise ValueError("contact forces (and wheel unloading) have no output rows; they are F itself")
        self._rows[spec.name] = rows
        return rows

    def gravity_part(self, spec: OutputSpec) -> np.ndarray:
        """The deterministic part c of an output, ``y = Ã F + c``: the structure's response to
        the axle loads G (zero start), or with ``start="static"`` the smooth crossing from
        the static state less ``Ã B`` (so that ``Ã B + c`` is that crossing).

        Parameters
        ----------
        spec : OutputSpec
            The output.

        Returns
        -------
        (n,) ndarray
            At t_1 … t_n in the output's SI unit; zeros for vehicle outputs from the zero start.
        """
        if self._start is not None:
            return self._start.value(spec)[1:] - self.rows(spec) @ self.B.reshape(-1)
        if spec.kind not in STRUCTURE_KINDS:
            return np.zeros(self.n_steps)
        G = np.broadcast_to(self.problem.vehicle.axle_loads, (self.n_steps, self.n_axles))
        return self.rows(spec) @ G.reshape(-1)

    def response(self, name: str, r) -> np.ndarray:
        """History of one output for an irregularity sample.

        Parameters
        ----------
        name : str
            An output name (see :mod:`vbi.solvers.outputs`).
        r : callable or array
            The irregularity, as for :meth:`forces`.

        Returns
        -------
        (…, n + 1) ndarray, or (…, n + 1, n_axles) for contact forces and wheel unloading
            In the output's SI unit; at t_0 zero, or the static value for ``start="static"``.

        Raises
        ------
        ValueError
            For an unknown output name or a wrongly shaped ``r``.
        """
        spec = next((s for s in self.specs if s.name == name), None)
        if spec is None:
            spec = parse_outputs(self.problem, [name])[0]
        F = self.forces(r)
        if spec.kind == "contact":
            return F
        if spec.kind == "unloading":
            return -F / self.problem.vehicle.axle_loads
        flat = F[..., 1:, :].reshape(F.shape[:-2] + (self.N,))
        y = flat @ self.rows(spec).T + self.gravity_part(spec)
        return np.concatenate([np.full(y.shape[:-1] + (1,), self.initial_value(spec)), y], axis=-1)


def explicit_map(problem: Problem, outputs: Iterable[str] | None = None,
                 max_memory: float | None = None) -> ExplicitMap:
    """Build the explicit map ``F = A r + B`` (Steps 1–7 of Section 5.4) for ``problem``.

    Parameters
    ----------
    problem : Problem
        A linear problem: with or without a track (with one, the structure's impulse
        responses at the contact points, :mod:`vbi.stochastic.track_impulses`), from the
        zero or the static start (``start="static"``: the same map, B and the
        deterministic parts from the smooth crossing from the static state,
        :mod:`vbi.stochastic.smooth_run`).
    outputs : iterable of str, optional
        Output names whose rows the map keeps; default :func:`vbi.solvers.default_outputs`.
        With a track the rows of structure outputs are made while the map is built:
        name here every structure output the map will be asked for.
    max_memory : float, optional
        Bytes the map may take; default 70 % of the available memory
        (:func:`etdm_memory_estimate`).

    Returns
    -------
    ExplicitMap

    Raises
    ------
    ValueError
        If ``problem`` is not a Problem or is nonlinear (Bouc–Wen elements, contact "loss"
        or "hertz"), an output is unknown, or the map would need more memory than allowed.

    Examples
    --------
    >>> problem = vbi.paper_problem("simplified", dt=0.1)
    >>> emap = vbi.explicit_map(problem, outputs=["bridge_midspan"])
    >>> forces = emap.forces(lambda x: 0.0 * x)        # a smooth track: only gravity
    >>> forces.shape == (problem.n_steps + 1, 4)
    True
    """
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    if problem.is_nonlinear:
        what = "Bouc–Wen elements" if problem.vehicle.elements else f"contact={problem.contact!r}"
        raise ValueError(f"explicit_map is the map of a linear problem; this one has {what}: "
                         f"use contact='linear' or 'rigid' and a linear vehicle (vbi.linear_vehicle), or "
                         f"vbi.etdm(..., linearization='gaussian') for the equivalent linearisation")
    specs = parse_outputs(problem, outputs)
    check_memory(problem, len(specs), max_memory)
    return ExplicitMap(problem, specs)


def damped_input_factor(problem: Problem, irregularity, rtol: float, ratio: np.ndarray) -> np.ndarray:
    """U (N × q) with ``cov(r̃ + (c/k) dr̃/dt) ≈ U Uᵀ`` at t_1 … t_n: the cos/sin columns of the
    spectrum's quadrature (to ``rtol`` of the variance over the path, at least 1e-11, the
    correlation engine's accuracy) and their rates."""
    nodes, weights, _ = irregularity.quadrature(path_length(problem), rtol=max(rtol, 1e-11))
    source = QuadratureColumns(problem, nodes, weights)
    every = slice(None)
    U = np.stack([source.columns(j, every) + ratio * source.rates(j, every)
                  for j in range(1, problem.n_steps + 1)])  # (n, q, na)
    return U.transpose(0, 2, 1).reshape(problem.n_steps * problem.vehicle.n_axles, -1)


def causal_product(rows: np.ndarray, Z: np.ndarray, n_axles: int, n_blocks: int = 8) -> np.ndarray:
    """``rows @ Z`` for causal output rows: row j is zero beyond the forces at t_1 … t_j.

    The rows are split into ``n_blocks`` bands of steps; band [j0, j1) multiplies only the
    first ``j1 · n_axles`` columns, so about (n_blocks + 1) / (2 n_blocks) of the full
    product's flops (56 % for 8) are spent; the exact zeros skipped change nothing but the
    order of the BLAS sums (rounding).

    Parameters
    ----------
    rows : (n, n · n_axles) ndarray
        Ã of one output, zero where the column's step is after the row's.
    Z : (n · n_axles, q) ndarray
        Force columns, rows (step, axle).
    n_axles : int
        Axles.
    n_blocks : int
        Bands of steps.

    Returns
    -------
    (n, q) ndarray
    """
    n = rows.shape[0]
    out = np.empty((n, Z.shape[1]))
    edges = np.linspace(0, n, min(n_blocks, n) + 1).round().astype(int)
    for j0, j1 in zip(edges[:-1], edges[1:]):
        out[j0:j1] = rows[j0:j1, : j1 * n_axles] @ Z[: j1 * n_axles]
    return out


def dense_etdm(problem: Problem, irregularity, specs: tuple[OutputSpec, ...], mean_profile=None,
               max_memory: float | None = None, rank_rtol: float = 1e-12,
               start: float | None = None) -> Statistics:
    """The dense ETDM engine of :func:`vbi.etdm` (``variant="dense"``, Sections 5.1–5.4).

    The explicit map (Steps 1–7), the pivoted-Cholesky factor ``cov(r) ≈ U Uᵀ`` with pivots
    below ``rank_rtol · R(0)`` dropped, ``Z = A U`` and the output rows (Eqs. 47–55).
    ``start`` is the ``time.perf_counter()`` of the call (for ``Statistics.elapsed``).
    """
    start = time.perf_counter() if start is None else start
    emap = explicit_map(problem, [s.name for s in specs], max_memory)
    if problem.has_contact_damping:  # the input is r̃ + (c/k) dr̃/dt: the quadrature's columns and rates
        U = damped_input_factor(problem, irregularity, rank_rtol, emap._damping_ratio)
    else:
        U = irregularity_covariance_factor(problem, irregularity, rank_rtol)
    Z = emap.forces_from_rhs(U)  # (N, q): cov(F) = Z Zᵀ, Eq. 48
    EF = emap.B  # Eq. 47 with E(r) = 0: (n, na)
    if mean_profile is not None:
        EF = EF + emap.forces_from_rhs(emap.excitation(mean_profile))  # Eq. 47: A E(r) + B
    n, na = emap.n_steps, emap.n_axles
    zero = np.zeros(1)
    mean, std, lag = {}, {}, {}
    force_sd = force_lag = None
    formed = {}
    for spec in emap.specs:
        if spec.kind in ("contact", "unloading"):
            if force_sd is None:
                Z3 = Z.reshape(n, na, -1)
                force_sd = np.sqrt(np.einsum("jaq,jaq->ja", Z3, Z3))
                # cov(F(t_{j−1}), F(t_j)); F(t_0) = 0 is deterministic
                force_lag = np.vstack([np.zeros((1, na)), np.einsum("jaq,jaq->ja", Z3[:-1], Z3[1:])])
            scale = 1.0 if spec.kind == "contact" else -1.0 / problem.vehicle.axle_loads
            mean[spec.name] = np.vstack([emap.initial_forces[None, :] * scale, EF * scale])
            std[spec.name] = np.vstack([np.zeros((1, na)), force_sd * np.abs(scale)])
            lag[spec.name] = np.vstack([np.zeros((1, na)), force_lag * scale**2])
            continue
        same = (spec.kind, spec.order, spec.index, spec.x, spec.quantity)  # aliases: body_bounce is Zc
        if same not in formed:
            rows = emap.rows(spec)  # Ã of Eqs. 52–53
            mu = rows @ EF.reshape(-1) + emap.gravity_part(spec)  # Eqs. 54–55, mean
            formed[same] = mu, causal_product(rows, Z, na)
        mu, Y = formed[same]
        sd = np.sqrt(np.einsum("jq,jq->j", Y, Y))  # Eqs. 54–55, variance
        mean[spec.name] = np.concatenate([[emap.initial_value(spec)], mu])
        std[spec.name] = np.concatenate([zero, sd])
        lag[spec.name] = np.concatenate([zero, zero, np.einsum("jq,jq->j", Y[:-1], Y[1:])])
    return Statistics(
        problem=problem, t=problem.t, mean=mean, std=std, method="etdm", elapsed=time.perf_counter() - start,
        info={"method": "dense", "covariance_rank": Z.shape[1], "n_unknowns": emap.N},
        contact_force_factor=Z, explicit_map=emap, lag_covariance=lag,
    )


