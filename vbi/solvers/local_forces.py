"""The linear coupled system driven by local pseudo-forces, marched step by step.

The linear part of a nonlinear crossing (:mod:`vbi.solvers.crossing`, (NC1)) is the
vehicle with its linear stiffness K_lin, the bridge modes and the *linear* contact springs
k. What the nonlinear laws add are m local pseudo-forces per step, p_j = (h_j[, c_j]):

* h_e, the hysteretic force of each Bouc–Wen element (E of them), a load −a_e·h_e on the
  vehicle;
* for a nonlinear contact law, c_i = F_i − k_i·δ_i, the contact-force correction of each
  axle (n_axles of them).

Within step j, with the predictors of the states at t_{j−1} fixed, the contact forces of
the linear springs, ``F = k ∘ (d̂ − F D_totᵀ + h W_vhᵀ) + c``, and the local kinematic
variables s_j = (Δ_j[, δ_j]) are affine in p_j (row vectors):

    F_j = F̂_j + p_j H_j,     s_j = ŝ_j + p_j G_j,                                      (LF1)

``H_j = [W_vhᵀ diag(k) C_j; C_j]`` (m × n_axles), ``C_j = (I + diag(k) D_tot,j)⁻ᵀ``,
``G_j = [H_j^h G_vFᵀ − G_vhᵀ, H_j^h / k; C_j G_vFᵀ, (C_j − I) / k]`` (m × m), and ŝ_j, F̂_j
the values for p_j = 0 (which hold every earlier pseudo-force through the predictors).
So a step is: predict (:meth:`LocalForceMarch.predict`), find p_j from ŝ_j and G_j (a
Newton iteration for the nonlinear laws, or a unit input), finish
(:meth:`LocalForceMarch.advance`) with :meth:`CrossingModel.advance` — the same arithmetic
as the Newton crossing, whose unknowns (h, F) are (p, F_j(p)).

:func:`unit_pseudo_force_responses` marches unit pseudo-forces, one batch column per
(step, pseudo-force), to get the reduced maps of (RD1)–(RD2) of
:mod:`vbi.stochastic.reduced` — the block lower triangular 𝒦 (∂s/∂p) and ∂F/∂p — without
any N × N matrix: causality makes column (p, ·) zero before t_p, so the batch grows by m
columns a step, and the work is about (n²/2)·m column-steps of the direct solver.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from threadpoolctl import threadpool_limits

from .crossing import CrossingModel, CrossingState, Predicted
from .problem import Problem

__all__ = ["LocalForceMarch", "LocalPrediction", "UnitResponses", "unit_pseudo_force_responses"]


class LocalPrediction(NamedTuple):
    """:meth:`LocalForceMarch.predict`: the crossing's predictors ``pre``, the contact forces
    F̂ (S, n_axles) and local variables ŝ (S, m) for zero pseudo-forces at the step."""

    pre: Predicted
    F_hat: np.ndarray
    s_hat: np.ndarray


class LocalForceMarch:
    """The step gains (LF1) of a problem and the predict / advance of one step.

    Parameters
    ----------
    problem : Problem
        A problem with wheels (linear or nonlinear), zero start, no track, no tyre damping.
    model : CrossingModel, optional
        The problem's crossing model (made here if not given).

    Attributes
    ----------
    m : int
        Pseudo-forces per step: E, plus n_axles with a nonlinear contact law.
    G : (n + 1, m, m) ndarray
        ∂s_j/∂p_j of (LF1) (row convention ``s = ŝ + p G``), index j = 0 … n (row 0 unused).
    H : (n + 1, m, n_axles) ndarray
        ∂F_j/∂p_j of (LF1), N per unit pseudo-force.

    Raises
    ------
    ValueError
        For a problem of moving loads or with tyre damping (the Newton crossing has none).
    NotImplementedError
        For a problem with a track or with ``start="static"``.
    """

    def __init__(self, problem: Problem, model: CrossingModel | None = None):
        if problem.track is not None:
            raise NotImplementedError("the reduced crossing with a track model is not supported yet "
                                      "(problem.track must be None)")
        if problem.start == "static":
            raise NotImplementedError("the reduced crossing with start='static' is not supported yet")
        if problem.has_contact_damping:
            raise ValueError("contact_damping must be 0 for the reduced crossing (the Newton crossing "
                             "it reduces has no tyre damping)")
        model = CrossingModel(problem) if model is None else model
        self.problem, self.model = problem, model
        E, na = model.n_elements, model.n_axles
        self.nonlinear_contact = not model.contact.is_linear
        self.n_elements, self.n_axles = E, na
        self.m = m = E + (na if self.nonlinear_contact else 0)
        k = problem.axle_stiffness
        self.k = k
        C = model.contact_inv_T  # (n+1, na, na): F = rhs @ C[j]
        n1 = C.shape[0]
        Hh = np.einsum("ea,jab->jeb", model.Wvh.T * k[None, :], C)  # (n+1, E, na)
        H = np.zeros((n1, m, na))
        G = np.zeros((n1, m, m))
        H[:, :E] = Hh
        G[:, :E, :E] = Hh @ model.GvF.T - model.Gvh.T[None]
        if self.nonlinear_contact:
            H[:, E:] = C
            G[:, :E, E:] = Hh / k
            G[:, E:, :E] = C @ model.GvF.T
            G[:, E:, E:] = (C - np.eye(na)[None]) / k
        self.G, self.H = G, H

    def newton_solver(self, j: int, max_terms: int = 12):
        """The solver of Newton's linear systems at step j: ``(I − diag(d) 𝒦_jj) x = b`` per
        sample, where d = ∂𝒩/∂s (S, m) is what the Newton iteration carries as its
        "Jacobian" (see :func:`vbi.solvers.newton.newton`'s ``solve``).

        𝒦_jj is the step's gain (the Newmark compliance of the elements, m per N) and d the
        laws' tangent stiffness, so their product is usually far below 1: the Neumann series
        ``x = Σ_k (diag(d) 𝒦_jj)^k b`` is then summed with as many terms as bring its bound
        ρ^k (ρ = max over samples and rows of ``abs(d_a)·Σ_b abs(𝒦_jj[a, b])``) below 1e-17,
        ``k = ceil(−17/log10 ρ)``, if that is at most ``max_terms``: that is for
        ρ ≤ 10^(−17/max_terms), with the default 12 terms ρ ≤ 10^(−17/12) ≈ 0.038 (6 terms at
        ρ = 1e-3, 12 from ρ ≈ 0.028 on); beyond, the systems are solved by LAPACK
        (``numpy.linalg.solve``).

        Parameters
        ----------
        j : int
            The step, 1 … n.
        max_terms : int
            Most terms of the series; LAPACK is used where ρ > 10^(−17/max_terms).

        Returns
        -------
        callable (d (S, m), b (S, m)) → x (S, m)
        """
        G = self.G[j]  # x @ G = (𝒦_jj x) for row vectors
        rows = np.abs(G).sum(axis=0)  # Σ_b abs(𝒦_jj[a, b])
        Kjj = G.T
        eye = np.eye(self.m)

        def solve(d, b):
            if b.shape[1] == 0:
                return b.copy()
            rho = float(np.max(np.abs(d) * rows))
            terms = 0 if rho == 0.0 else int(np.ceil(-17.0 / np.log10(rho))) if rho < 0.1 else max_terms + 1
            if terms > max_terms:
                return np.linalg.solve(eye - d[:, :, None] * Kjj[None], b[..., None])[..., 0]
            x = b.copy()
            t = b
            for _ in range(terms):
                t = (t @ G) * d
                x += t
            return x

        return solve

    def predict(self, j: int, st: CrossingState, r_j, gravity: bool = True) -> LocalPrediction:
        """The step's predictors and ŝ_j, F̂_j of (LF1) (zero pseudo-forces at t_j).

        Parameters
        ----------
        j : int
            The step, 1 … n.
        st : CrossingState
            The states at t_{j−1} of a batch of S entries.
        r_j : (S, n_axles) ndarray or float
            Irregularity at the contact points at t_j, m.
        gravity : bool
            Include the axle loads G.

        Returns
        -------
        LocalPrediction
        """
        model = self.model
        pre = model.predict(j, st, r_j, gravity)
        F_hat = (self.k * pre.d_hat) @ model.contact_inv_T[j]
        D_hat = pre.D_hat + F_hat @ model.GvF.T
        s_hat = np.concatenate([D_hat, F_hat / self.k], axis=1) if self.nonlinear_contact else D_hat
        return LocalPrediction(pre, F_hat, s_hat)

    def advance(self, j: int, st: CrossingState, pred: LocalPrediction, p, z) -> CrossingState:
        """The states at t_j for the pseudo-forces ``p`` (:meth:`CrossingModel.advance`).

        Parameters
        ----------
        j : int
            The step, 1 … n.
        st : CrossingState
            The states at t_{j−1}.
        pred : LocalPrediction
            From :meth:`predict`.
        p : (S, m) ndarray
            The pseudo-forces at t_j, N.
        z : (S, E) ndarray
            The hysteretic states at t_j (recorded in the state), m.

        Returns
        -------
        CrossingState
        """
        F = pred.F_hat + p @ self.H[j]
        x = np.concatenate([p[:, : self.n_elements], F], axis=1)
        return self.model.advance(j, st, pred.pre, x, z)


class UnitResponses(NamedTuple):
    """:func:`unit_pseudo_force_responses`: ``K`` (n, m, n, m), ∂s(t_j)[a]/∂p(t_p)[b] at
    ``K[j−1, a, p−1, b]`` (block lower triangular, the 𝒦 of (RD2)), and ``F`` (n, n_axles,
    n, m), ∂F(t_j)[i]/∂p(t_p)[b] in N per unit pseudo-force (None unless asked for)."""

    K: np.ndarray
    F: np.ndarray | None


def unit_pseudo_force_responses(march: LocalForceMarch, forces: bool = False) -> UnitResponses:
    """The reduced maps by marching unit pseudo-forces (see the module docstring).

    One batch column per (step p, pseudo-force b): a unit p_b at t_p and zero at every
    other step, no gravity, no irregularity. Column (p, b) is zero before t_p, so at step j
    only the j·m columns with p <= j are marched (the batch grows by m columns a step);
    the work is about (n²/2)·m column-steps, the memory n·m·(n·m) numbers for 𝒦 (plus
    n·n_axles·n·m for the forces).

    Parameters
    ----------
    march : LocalForceMarch
        The problem's step gains.
    forces : bool
        Also record the contact forces' responses.

    Returns
    -------
    UnitResponses
    """
    model, m, na, E = march.model, march.m, march.n_axles, march.n_elements
    problem = march.problem
    n = problem.n_steps
    K = np.zeros((n, m, n, m))
    Fr = np.zeros((n, na, n, m)) if forces else None
    st = model.initial_state(0)
    unit = np.eye(m)
    fields = ("y", "v", "a", "q", "qd", "qdd", "F", "h", "z", "D", "fv_prev", "fb_prev")
    with threadpool_limits(limits=1, user_api="blas"):
        for j in range(1, n + 1):
            width = (j - 1) * m  # columns already marching
            grown = {}
            for name in fields:  # m new columns at rest (None: no previous loads yet)
                x = getattr(st, name)
                grown[name] = None if x is None else np.concatenate([x, np.zeros((m,) + x.shape[1:])])
            st = CrossingState(**grown)
            pred = march.predict(j, st, 0.0, gravity=False)
            p = np.zeros((j * m, m))
            p[width:] = unit
            s = pred.s_hat + p @ march.G[j]
            K[j - 1, :, :j, :] = s.T.reshape(m, j, m)
            st = march.advance(j, st, pred, p, np.zeros((j * m, E)))
            if forces:
                Fr[j - 1, :, :j, :] = st.F.T.reshape(na, j, m)
    return UnitResponses(K, Fr)
