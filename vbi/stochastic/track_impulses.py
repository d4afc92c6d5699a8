"""Unit impulse responses of the track structure at the moving contact points (dense ETDM
with a track, Steps 4–6 of Section 5.4).

Without a track the bridge's part of the explicit map, A_b,w, comes from one scalar
impulse response per mode (:mod:`vbi.stochastic.dense`). With a track the structure
under the wheels — track DOFs and the bridge's modal coordinates,
:class:`vbi.solvers.track_structure.TrackStructure` — is still linear and time invariant,
but it is not modal and the load point moves over the rail, so the response at the
contact point of axle a at t_j to a unit upward force on the rail under axle b at t_p,

    A_s,w[(j, a), (p, b)] = N_{j,a} z^{(p,b)}(t_j),

needs one impulse per unknown force (p, b): N = n · n_axles of them. They are marched
together as one batch by the structure's own integrator (the problem's scheme on the
sparse M_s, C_s, K_s with K̂_s factorised once, as the track engine of
:mod:`vbi.solvers.track_crossing` steps it): impulse (p, b) is the load vector
``N_{p,b}ᵀ`` at t_p and zero at every other step (for generalised-α the load at t_p also
enters step p + 1 through α_f, exactly as in the engine). Impulse (p, b) is zero before
t_p, so step j advances only the first j · n_axles batch entries (half the work).

The same runs give the rows of every structure output (deck, rail, sleeper, ballast,
:meth:`~vbi.solvers.track_structure.TrackStructure.output_column`) per unit contact
force; the structure carries ``−(G + F)``, so the rows of the map ``y = Ã F (+ c)`` are
the negated responses.
"""

from __future__ import annotations

import numpy as np
from threadpoolctl import threadpool_limits

from ..solvers.outputs import OutputSpec
from ..solvers.problem import Problem
from ..solvers.track_structure import STRUCTURE_KINDS

__all__ = ["structure_impulse_responses"]


def structure_impulse_responses(problem: Problem, specs: tuple[OutputSpec, ...]
                                ) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """A_s,w and the structure-output rows of a problem with a track (see the module).

    Parameters
    ----------
    problem : Problem
        A linear problem with a track (``problem.track`` set).
    specs : tuple of OutputSpec
        Outputs; rows are made for those of a structure kind (bridge, rail, sleeper,
        ballast) and the others ignored.

    Returns
    -------
    A_sw : (N, N) ndarray
        Upward structure displacement under axle a at t_j per unit upward force on the
        rail under axle b at t_p, m/N, rows (j, a) and columns (p, b), j, p = 1 … n;
        block lower triangular (zero for p > j).
    rows : dict name → (n, N) ndarray
        For each structure output, its response at t_1 … t_n per unit contact force F
        (positive in compression, so the structure carries −F), in the output's SI unit
        per N.

    Raises
    ------
    ValueError
        If ``problem`` has no track.
    """
    if getattr(problem, "track", None) is None:
        raise ValueError("structure_impulse_responses needs a problem with a track (track=vbi.Track...)")
    with threadpool_limits(limits=1, user_api="blas"):  # many small banded solves: as the engine
        return _march_impulses(problem, specs)


def _march_impulses(problem, specs):
    structure = problem.track_structure
    st = structure.integrator
    n, na = problem.n_steps, problem.vehicle.n_axles
    N, nd = n * na, structure.n_dof
    dofs, weights = structure.contact  # (n + 1, na, 4)
    kept = [s for s in specs if s.kind in STRUCTURE_KINDS]
    H = {o: structure.output_matrix([s for s in kept if s.order == o]).toarray() for o in range(3)}
    names = {o: [s.name for s in kept if s.order == o] for o in range(3)}
    rows = {s.name: np.zeros((n, N)) for s in kept}
    A_sw = np.zeros((n, na, N))
    z, zd, zdd = (np.zeros((N, nd)) for _ in range(3))
    f_prev = np.zeros((N, nd)) if st.alpha_f != 0.0 else None
    for j in range(1, n + 1):
        active = slice(0, j * na)  # impulses applied at t_1 … t_j
        new = slice((j - 1) * na, j * na)  # the ones applied now, (j, b) for every axle b
        unit = np.asarray(structure.contact_columns(j).T.todense())  # (na, nd): N_{j,b}ᵀ
        prev = None if f_prev is None else f_prev[active]
        z_new = st.predict(z[active], zd[active], zdd[active], prev)
        z_new[new] += st.solve(unit)
        zd_new, zdd_new = st.finish(z_new, z[active], zd[active], zdd[active])
        z[active], zd[active], zdd[active] = z_new, zd_new, zdd_new
        if f_prev is not None:  # the loads at t_j, for step j + 1: only the new impulses have one
            f_prev[active] = 0.0
            f_prev[new] = unit
        # displacement under each axle: the rail's Hermite interpolation at t_j
        A_sw[j - 1, :, active] = np.einsum("sak,ak->as", z_new[:, dofs[j]], weights[j])
        states = (z_new, zd_new, zdd_new)
        for o in range(3):
            if names[o]:
                values = states[o] @ H[o]  # (active, n_outputs)
                for c, name in enumerate(names[o]):
                    rows[name][j - 1, active] = -values[:, c]  # the structure carries −F
    return A_sw.reshape(N, N), rows
