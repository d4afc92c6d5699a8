"""Finite-element model of a finite length of track on rigid ground or on a rigid deck.

The rail is one continuous Euler–Bernoulli beam of 2-node Hermite elements with
consistent mass (:func:`vbi.bridges.beam.hermite_element_matrices`, the bridge's own
element), ``rail_elements_per_bay`` elements per bay, a node on every sleeper (the first
and last rail nodes carry one). Each sleeper is one vertical DOF; on the embankment the
ballast mass under it is another. Supports (spring and dashpot in parallel, see
:mod:`vbi.track.structure`):

* embankment sleeper: rail node ─ pad ─ sleeper ─ ballast ─ ballast mass ─ sub-ballast ─ ground;
* deck sleeper: rail node ─ pad ─ sleeper ─ ballast (or under-sleeper pad) ─ deck, the deck
  rigid here; a flexible bridge adds its coupling to these links (the link's stiffness
  on the sleeper's diagonal is the same either way).

DOFs are numbered along the track (``w, θ`` of rail node j, then the sleeper and ballast
at that node, if any), so M, C, K are banded. Displacements upward positive, SI units.

The rail's ends are free. Their condition does not matter when they lie far enough from
every load: :func:`end_length` gives the rule (a multiple of the decay length 1/β of the
equivalent Winkler beam, β = (k/4EI)^¼), and the tests check that doubling it changes
neither the static nor the moving-load response.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._lazy import LazyModule
from .._validation import choice, finite_array, integer_at_least
from ..bridges.hermite import hermite_element_matrices, hermite_shape_functions

sp = LazyModule("scipy.sparse")  # imported on first use: import vbi stays light

__all__ = ["TrackModel", "assemble_track", "decay_length", "end_length", "END_DECAY_LENGTHS"]

#: decay lengths 1/β between a load and a free rail end (:func:`end_length`): the static
#: influence e^(−βx) of a point load has fallen to 2e-9 there
END_DECAY_LENGTHS = 20.0


#: Where a track's sleepers rest: on the embankment ("ground") or on a rigid deck ("deck").
SUPPORT_KINDS = ("ground", "deck")


def check_is_track(track) -> None:
    """TypeError unless ``track`` is a :class:`vbi.Track` (read by its attributes: this module
    sits below :mod:`vbi.track.structure`, which builds on it)."""
    if not all(hasattr(track, name) for name in ("rail_EI", "sleeper_spacing", "support_stiffness")):
        raise TypeError(f"track must be a vbi.Track, got {type(track).__name__}")


def decay_length(track, on: str = "ground") -> float:
    """1/β (m) of the equivalent Winkler beam, ``β = (k/4EI)^¼``, ``k`` the static support
    stiffness per metre (:meth:`Track.support_stiffness` / spacing)."""
    k = track.support_stiffness(on) / track.sleeper_spacing
    return (4 * track.rail_EI / k) ** 0.25


def end_length(track, on: str = "ground") -> float:
    """Rail length (m) to keep beyond the outermost load: ``END_DECAY_LENGTHS / β``,
    rounded up to whole bays (21 m, 35 bays, for the default track on the embankment)."""
    l = track.sleeper_spacing
    return math.ceil(END_DECAY_LENGTHS * decay_length(track, on) / l - 1e-9) * l


@dataclass(frozen=True, eq=False)
class TrackModel:
    """Assembled matrices of a track of ``n_bays`` bays starting at ``x_start``.

    Parameters
    ----------
    track : Track
    x_start : float
        Position of the first sleeper (and rail node), m.
    n_bays : int
        Bays; sleepers at ``x_start + i l``, i = 0 … n_bays.
    M, C, K : (n_dof, n_dof) scipy.sparse.csr_matrix
        kg, N·s/m, N/m (kg·m², N·m·s/rad, N·m/rad on rotations).
    rail_x : (n_nodes,) ndarray
        Rail node positions, m.
    rail_w : (n_nodes,) ndarray of int
        DOF index of each rail node's deflection (its rotation is ``rail_w + 1``).
    sleeper_x : (n_bays + 1,) ndarray
        Sleeper positions, m.
    sleeper_dofs : (n_bays + 1,) ndarray of int
    ballast_dofs : (n_bays + 1,) ndarray of int
        DOF of the ballast mass under each sleeper, −1 for sleepers on the deck.
    on_deck : (n_bays + 1,) ndarray of bool
        Sleepers resting on the deck.
    """

    track: object  # the vbi.Track it models
    x_start: float
    n_bays: int
    M: sp.csr_matrix
    C: sp.csr_matrix
    K: sp.csr_matrix
    rail_x: np.ndarray
    rail_w: np.ndarray
    sleeper_x: np.ndarray
    sleeper_dofs: np.ndarray
    ballast_dofs: np.ndarray
    on_deck: np.ndarray

    @property
    def n_dof(self) -> int:
        """Number of DOFs (rail, sleepers, ballast masses)."""
        return self.M.shape[0]

    @property
    def x_end(self) -> float:
        """Position of the last sleeper and rail node, m."""
        return float(self.rail_x[-1])

    def rail_interpolation(self, x, derivative: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Hermite interpolation of the rail at points ``x`` (m, 1-D).

        Returns ``(dofs, N)``, each ``(n_points, 4)``: the deflection at ``x[p]`` is
        ``N[p] @ u[dofs[p]]``, and a unit upward force there loads those DOFs by ``N[p]``.
        ValueError for points off the rail.

        Parameters
        ----------
        x : array_like
            m, 1-D, on the model's rail.
        derivative : {0, 1}
            0: the deflection (default); 1: the slope dw/dx (N then holds the shape
            functions' x-derivatives, 1/m for the deflection DOFs).

        Returns
        -------
        (ndarray, ndarray)
            ``dofs`` and ``N``, each ``(n_points, 4)``.
        """
        x = finite_array("x", np.atleast_1d(x), ndim=1)
        tol = 1e-9 * max(1.0, abs(self.x_end))
        if np.any(x < self.x_start - tol) or np.any(x > self.x_end + tol):
            raise ValueError(f"rail points must lie on the model's rail [{self.x_start:g}, "
                             f"{self.x_end:g}] m, got {x.min():g} … {x.max():g} m")
        le = self.track.rail_element_length
        n_el = self.rail_x.size - 1
        s = (x - self.x_start) / le
        e = np.clip(np.floor(s).astype(int), 0, n_el - 1)
        if derivative not in (0, 1):
            raise ValueError(f"derivative must be 0 (deflection) or 1 (slope), got {derivative!r}")
        N = hermite_shape_functions(np.clip(s - e, 0.0, 1.0), le, derivative)
        w0, w1 = self.rail_w[e], self.rail_w[e + 1]
        return np.stack([w0, w0 + 1, w1, w1 + 1], axis=-1), N

    def rail_shape_matrix(self, x) -> sp.csr_matrix:
        """``(n_points, n_dof)`` sparse rows: rail deflection at ``x`` (m) from the DOFs.

        Parameters
        ----------
        x : array_like
            m, 1-D.

        Returns
        -------
        scipy.sparse.csr_matrix
        """
        dofs, N = self.rail_interpolation(x)
        rows = np.repeat(np.arange(dofs.shape[0]), 4)
        return sp.csr_matrix((N.ravel(), (rows, dofs.ravel())), shape=(dofs.shape[0], self.n_dof))

    def static_response(self, forces, x) -> np.ndarray:
        """DOF displacements (m) under upward point forces ``forces`` (N) on the rail at ``x`` (m).

        Parameters
        ----------
        forces : array_like
            N, upward, one per point.
        x : array_like
            m, on the rail.

        Returns
        -------
        (n_dof,) ndarray
            m.
        """
        from scipy.sparse.linalg import spsolve

        f = self.rail_shape_matrix(x).T @ finite_array("forces", np.atleast_1d(forces), ndim=1)
        return spsolve(self.K.tocsc(), f)


def assemble_track(track, n_bays: int, x_start: float = 0.0, on: str = "ground",
                   deck: tuple[float, float] | None = None) -> TrackModel:
    """Assemble the finite-element model of ``n_bays`` bays of ``track``.

    Parameters
    ----------
    track : Track
    n_bays : int
        Number of bays (sleeper spacings), >= 1.
    x_start : float
        Position of the first sleeper, m.
    on : {"ground", "deck"}
        Where the sleepers rest when ``deck`` is None: all on the embankment chain
        (``"ground"``), or all on a rigid deck (``"deck"``).
    deck : (x_a, x_b), optional
        Sleepers with ``x_a <= x <= x_b`` rest on the (rigid) deck, the others on the
        embankment; overrides ``on``.

    Returns
    -------
    TrackModel
    """
    check_is_track(track)
    n_bays = integer_at_least("n_bays", n_bays, 1)
    x_start = float(finite_array("x_start", x_start))
    choice("on", on, SUPPORT_KINDS)
    ne, l = track.rail_elements_per_bay, track.sleeper_spacing
    n_nodes = n_bays * ne + 1
    sleeper_x = x_start + l * np.arange(n_bays + 1)
    if deck is None:
        on_deck = np.full(n_bays + 1, on == "deck")
    else:
        xa, xb = (float(v) for v in finite_array("deck", deck, shape=(2,)))
        if xb < xa:
            raise ValueError(f"deck must be (x_a, x_b) with x_a <= x_b, got {deck!r}")
        tol = 1e-9 * max(1.0, abs(xa), abs(xb))
        on_deck = (sleeper_x >= xa - tol) & (sleeper_x <= xb + tol)
    # numbering along the track: w, θ of node j, then sleeper, then ballast (embankment)
    rail_w = np.empty(n_nodes, dtype=int)
    sleeper_dofs = np.empty(n_bays + 1, dtype=int)
    ballast_dofs = np.full(n_bays + 1, -1, dtype=int)
    d = 0
    for j in range(n_nodes):
        rail_w[j] = d
        d += 2
        if j % ne == 0:
            i = j // ne
            sleeper_dofs[i] = d
            d += 1
            if not on_deck[i]:
                ballast_dofs[i] = d
                d += 1
    n_dof = d
    rows, cols, vm, vk = [], [], [], []
    ke, me = hermite_element_matrices(track.rail_element_length, track.rail_EI,
                                      track.rail_mass_per_length)
    for e in range(n_nodes - 1):
        idx = np.array([rail_w[e], rail_w[e] + 1, rail_w[e + 1], rail_w[e + 1] + 1])
        rows.append(np.repeat(idx, 4))
        cols.append(np.tile(idx, 4))
        vm.append(me.ravel())
        vk.append(ke.ravel())
    r_rail, c_rail = np.concatenate(rows), np.concatenate(cols)
    M_rail = sp.coo_matrix((np.concatenate(vm), (r_rail, c_rail)), shape=(n_dof, n_dof))
    K_rail = sp.coo_matrix((np.concatenate(vk), (r_rail, c_rail)), shape=(n_dof, n_dof))
    C = sp.coo_matrix((n_dof, n_dof))
    if track.rail_damping is not None:
        C = track.rail_damping.alpha * M_rail + track.rail_damping.beta * K_rail
    # discrete supports: links (a, b, k, c), b = -1 for ground or rigid deck
    links = []
    masses = []
    k_deck, c_deck = track.deck_link()
    for i in range(n_bays + 1):
        s, w = sleeper_dofs[i], rail_w[i * ne]
        links.append((w, s, track.pad_stiffness, track.pad_damping))
        masses.append((s, track.sleeper_mass))
        if on_deck[i]:
            links.append((s, -1, k_deck, c_deck))
        else:
            b = ballast_dofs[i]
            links.append((s, b, track.ballast_stiffness, track.ballast_damping))
            links.append((b, -1, track.subballast_stiffness, track.subballast_damping))
            masses.append((b, track.ballast_mass))
    K_sup = _link_matrix(links, 2, n_dof)
    C_sup = _link_matrix(links, 3, n_dof)
    mi, mv = np.array([m[0] for m in masses]), np.array([m[1] for m in masses])
    M_sup = sp.coo_matrix((mv, (mi, mi)), shape=(n_dof, n_dof))
    M = (M_rail + M_sup).tocsr()
    K = (K_rail + K_sup).tocsr()
    C = (sp.csr_matrix(C) + C_sup).tocsr()
    rail_x = x_start + track.rail_element_length * np.arange(n_nodes)
    for a in (rail_x, rail_w, sleeper_x, sleeper_dofs, ballast_dofs, on_deck):
        a.setflags(write=False)
    return TrackModel(track=track, x_start=x_start, n_bays=n_bays, M=M, C=C, K=K, rail_x=rail_x,
                      rail_w=rail_w, sleeper_x=sleeper_x, sleeper_dofs=sleeper_dofs,
                      ballast_dofs=ballast_dofs, on_deck=on_deck)


def _link_matrix(links, which: int, n_dof: int) -> sp.coo_matrix:
    """Stiffness (which=2) or damping (which=3) matrix of two-node links (b = −1: ground)."""
    rows, cols, vals = [], [], []
    for link in links:
        a, b, value = link[0], link[1], link[which]
        if value == 0.0:
            continue
        rows.append(a)
        cols.append(a)
        vals.append(value)
        if b >= 0:
            rows += [b, a, b]
            cols += [b, b, a]
            vals += [value, -value, -value]
    return sp.coo_matrix((vals, (rows, cols)), shape=(n_dof, n_dof))
