"""The linear structure under the wheels of a :class:`vbi.Problem` with a track.

The track (:class:`vbi.Track`) and the bridge become one linear, time-invariant system
``M_s z̈ + C_s ż + K_s z = f(t)`` with ``z = [track DOFs; bridge modal coordinates]``:

* the rail is one continuous beam from the approach over the bridge to an exit length,
  on one support per sleeper, the sleepers at ``x = i·l`` (a sleeper at the bridge
  entrance x = 0); it spans every axle's path during the run plus
  :func:`vbi.track.assembly.end_length` (20 decay lengths) at each end, so its free ends
  do not matter;
* sleepers with ``0 <= x <= L`` rest on the deck: their last link (ballast, or the
  under-sleeper pad of a ballastless track) joins the sleeper DOF u_s to the deck
  deflection ``w(x_s) = Σ_m φ_m(x_s) q_m`` through the bridge's own modal values, so
  every bridge type works. With Φ_d the modal values at the deck sleepers
  (n_deck × n_modes) and (k_d, c_d) that link, the link adds ``−k_d Φ_d`` between the
  sleepers and the modes and ``k_d Φ_dᵀ Φ_d`` to the modal stiffness (the same with c_d);
* on a ballasted deck the ballast mass m_BA of each deck sleeper moves with the deck at
  that sleeper: it adds ``m_BA Φ_dᵀ Φ_d`` to the modal mass (identity for unit modal
  masses). The bridge keeps its own modal damping ``2 ζ_m ω_m``;
* on the embankment (the approach and the exit) each sleeper sits on ballast, ballast
  mass and sub-ballast down to rigid ground (:func:`vbi.track.assembly.assemble_track`).

The damping of pads, ballast and sub-ballast is discrete: C_s is not proportional to
M_s or K_s and is kept as it is (no modal damping approximation). M_s, C_s, K_s are
sparse apart from the (n_modes × n_modes) modal block; the integrator
(:class:`vbi.solvers.sparse_newmark.SparseNewmark`) factorises K̂ once.

The wheels act on the rail between nodes through the rail's Hermite shape functions,
exactly as they act on a finite-element deck without a track.
"""

from __future__ import annotations

import math
from functools import cached_property

import numpy as np

from .._lazy import LazyModule
from ..track.assembly import TrackModel, assemble_track, end_length
from ..track.structure import Track
from .output_spec import OutputSpec
from .sparse_newmark import SparseNewmark

sp = LazyModule("scipy.sparse")  # imported on first use: import vbi stays light

__all__ = ["Track", "TrackStructure", "TRACK_OUTPUT_KINDS", "STRUCTURE_KINDS", "parse_track_output",
           "check_track"]

#: output kinds on the track: ``"rail@X"``, ``"sleeper@X"``, ``"ballast@X"`` (m, upward)
TRACK_OUTPUT_KINDS = ("rail", "sleeper", "ballast")
#: output kinds read from the structure's states (the bridge's and the track's)
STRUCTURE_KINDS = ("bridge",) + TRACK_OUTPUT_KINDS


class TrackStructure:
    """Track and bridge of ``problem`` as one linear system (see the module notes).

    Attributes
    ----------
    model : TrackModel
        The track's finite-element model (its sleepers on a rigid deck; the coupling to
        the bridge is added here).
    n_track : int
        Track DOFs; the bridge's modal coordinates follow them in ``z``.
    M, C, K : (n_dof, n_dof) scipy.sparse.csr_matrix
    """

    def __init__(self, problem):
        track, bridge = problem.track, problem.bridge
        l = track.sleeper_spacing
        x = problem.axle_positions
        end = end_length(track, "ground")
        i_lo = math.floor((float(x.min()) - end) / l + 1e-9)
        i_hi = math.ceil((float(x.max()) + end) / l - 1e-9)
        self.problem = problem
        self.model: TrackModel = assemble_track(track, i_hi - i_lo, x_start=i_lo * l,
                                                deck=(0.0, bridge.length))
        m = self.model
        self.n_track = m.n_dof
        self.n_modes = problem.n_modes
        deck = np.flatnonzero(m.on_deck)
        self.deck_sleepers = deck
        phi = problem.bridge_modal_values(m.sleeper_x[deck])  # (n_deck, n_modes)
        omega, zeta = problem.modal
        k_d, c_d = track.deck_link()
        m_d = track.deck_mass_per_sleeper
        E = sp.csr_matrix((np.ones(deck.size), (m.sleeper_dofs[deck], np.arange(deck.size))),
                          shape=(m.n_dof, deck.size))
        coupling = sp.csr_matrix(E @ phi)  # (n_track, n_modes): sleeper rows
        gram = phi.T @ phi

        def block(track_part, diagonal, link):
            qq = np.diag(diagonal) + link * gram
            tq = -link * coupling
            return sp.bmat([[track_part, tq], [tq.T, sp.csr_matrix(qq)]], format="csr")

        # the ballast on a ballasted deck rides with the deck at its sleeper
        self.M = sp.bmat([[m.M, None], [None, sp.csr_matrix(np.eye(omega.size) + m_d * gram)]],
                         format="csr")
        self.K = block(m.K, omega**2, k_d)
        self.C = block(m.C, 2 * zeta * omega, c_d)
        self.n_dof = self.M.shape[0]

    # ---------------------------------------------------------------- integration
    @cached_property
    def integrator(self) -> SparseNewmark:
        """The problem's scheme (generalised-α or Newmark) on M, C, K, factorised once."""
        return SparseNewmark(self.M, self.C, self.K, self.problem.dt, banded=self.n_track,
                             **self.problem.scheme)

    @cached_property
    def contact(self) -> tuple[np.ndarray, np.ndarray]:
        """Rail interpolation at every contact point and step: ``(dofs, N)``, each
        ``(n + 1, n_axles, 4)``: the rail deflection under axle a at t_j is
        ``N[j, a] @ z[dofs[j, a]]``."""
        x = self.problem.axle_positions
        dofs, N = self.model.rail_interpolation(x.ravel())
        shape = x.shape + (4,)
        dofs, N = dofs.reshape(shape), N.reshape(shape)
        dofs.setflags(write=False)
        N.setflags(write=False)
        return dofs, N

    @cached_property
    def contact_slopes(self) -> np.ndarray:
        """``(n + 1, n_axles, 4)``: the rail's slope under axle a at t_j is
        ``contact_slopes[j, a] @ z[dofs[j, a]]`` (the DOFs of :attr:`contact`), 1/m."""
        x = self.problem.axle_positions
        _, S = self.model.rail_interpolation(x.ravel(), derivative=1)
        S = S.reshape(x.shape + (4,))
        S.setflags(write=False)
        return S

    def contact_columns(self, j: int) -> sp.csr_matrix:
        """``(n_dof, n_axles)`` sparse: the load vectors of unit upward forces on the rail
        under each axle at t_j (the transposed interpolation rows)."""
        dofs, N = self.contact
        na = dofs.shape[1]
        cols = np.repeat(np.arange(na), 4)
        return sp.csr_matrix((N[j].ravel(), (dofs[j].ravel(), cols)), shape=(self.n_dof, na))

    # ---------------------------------------------------------------- outputs
    @property
    def x_range(self) -> tuple[float, float]:
        """The rail's extent (first and last sleeper), m."""
        return float(self.model.x_start), float(self.model.x_end)

    def nearest_sleeper(self, x: float) -> int:
        """Index of the sleeper nearest to ``x`` (m)."""
        l = self.problem.track.sleeper_spacing
        return int(np.clip(round((x - self.model.x_start) / l), 0, self.model.n_bays))

    def output_column(self, spec: OutputSpec) -> np.ndarray:
        """``(n_dof,)`` row giving the response ``spec`` (of its order) from ``z``."""
        h = np.zeros(self.n_dof)
        m = self.model
        if spec.kind == "bridge":
            h[self.n_track:] = self.problem.bridge_modal_values(np.array([spec.x]))[0]
        elif spec.kind == "rail":
            dofs, N = m.rail_interpolation([spec.x])
            h[dofs[0]] = N[0]
        elif spec.kind == "sleeper":
            h[m.sleeper_dofs[self.nearest_sleeper(spec.x)]] = 1.0
        elif spec.kind == "ballast":
            i = self.nearest_sleeper(spec.x)
            if m.ballast_dofs[i] >= 0:
                h[m.ballast_dofs[i]] = 1.0
            else:  # on a ballasted deck the ballast moves with the deck at the sleeper
                h[self.n_track:] = self.problem.bridge_modal_values(m.sleeper_x[i:i + 1])[0]
        else:
            raise ValueError(f"not a structure output: {spec.name!r}")
        return h

    def output_matrix(self, specs) -> sp.csr_matrix:
        """``(n_dof, len(specs))``: the structure outputs of ``specs`` from ``z``."""
        if not specs:
            return sp.csr_matrix((self.n_dof, 0))
        return sp.csr_matrix(np.column_stack([self.output_column(s) for s in specs]))

    def modal(self, z: np.ndarray) -> np.ndarray:
        """The bridge's modal coordinates in the structure state(s) ``z`` (…, n_dof)."""
        return z[..., self.n_track:]


def check_track(track, problem):
    """``track`` checked for ``problem`` (a :class:`vbi.Problem` whose vehicle and contact
    are set): None, or a :class:`vbi.Track`.

    The track engine (:mod:`vbi.solvers.track_crossing`) takes every contact
    (``"linear"``, ``"rigid"``, ``"loss"``, ``"hertz"``) and ``contact_damping`` (with the
    linear spring), one vehicle or several (:class:`vbi.Moving`), at constant speed or
    accelerating, and vehicles with hysteretic (Bouc–Wen) elements (``solver="newton"``;
    :class:`vbi.Problem` refuses them with ``start="static"``).

    Parameters
    ----------
    track : vbi.Track or None
        The track given to the problem.
    problem : vbi.Problem
        The problem being built (its vehicle, contact, traffic and damping set).

    Returns
    -------
    vbi.Track or None
        ``track``.

    Raises
    ------
    TypeError
        ``track`` is neither None nor a :class:`vbi.Track`.
    """
    if track is None:
        return None
    if not isinstance(track, Track):
        raise TypeError(f"track must be None or a vbi.Track (e.g. vbi.Track.ballasted()), got "
                        f"{type(track).__name__}")
    return track


def parse_track_output(problem, name: str, base: str, order: int) -> OutputSpec | None:
    """An output on the track (``"rail@X"``, ``"sleeper@X"``, ``"ballast@X"``), or None.

    ValueError when the problem has no track, when X is not a number on the model's
    rail, or for ``"ballast@X"`` on a ballastless deck.
    """
    kind, sep, rest = base.partition("@")
    if not sep or kind not in TRACK_OUTPUT_KINDS:
        return None
    if getattr(problem, "track", None) is None:
        raise ValueError(f"output {name!r} needs a track: give Problem(..., track=vbi.Track.ballasted())")
    try:
        x = float(rest)
    except ValueError:
        x = float("nan")
    lo, hi = problem.track_structure.x_range
    if not lo <= x <= hi:
        raise ValueError(f"output {name!r}: the position must be a number on the model's rail "
                         f"[{lo:g}, {hi:g}] m (negative on the approach)")
    structure = problem.track_structure
    if kind == "ballast" and problem.track.ballastless_deck:
        i = structure.nearest_sleeper(x)
        if structure.model.on_deck[i]:
            raise ValueError(f"output {name!r}: the sleeper nearest to x = {x:g} m rests on the deck "
                             f"on under-sleeper pads: a ballastless deck has no ballast")
    return OutputSpec(name, kind, order, x=x)
