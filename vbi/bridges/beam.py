"""Finite-element model of an Euler–Bernoulli beam on supports (the bridge, Eq. 17).

Plane beam elements with Hermite-cubic shape functions and consistent mass
(:mod:`vbi.bridges.hermite`); each node has a deflection w (m, upward positive) and a
rotation θ (rad). By default the beam is the paper's: uniform, simply supported (the
deflections of the two end nodes fixed, every rotation free), ``n_elements`` equal
elements. Any other bearing layout is a list of :class:`vbi.Support` (vertical and
rotational stiffness, rigid or elastic): fixed ends, cantilevers with a propped end,
elastic bearings, continuous beams over rigid or elastic piers. The bending stiffness and
the mass may vary along the deck (a callable of x, evaluated at each element's midpoint),
e.g. a local loss of stiffness (:class:`vbi.StiffnessLoss`).

A contact point between nodes is mapped onto the nodal DOFs by the element's shape
functions (the paper's position matrix L_b(x)); off the span (x < 0 or x > L) the wheel
rides on rigid ground and the mapping is zero. Bending moments and shear forces come from
the same interpolation (:mod:`vbi.bridges.finite_element`).

The bridge is integrated in modal coordinates with *all* modes by default: with
classical (e.g. Rayleigh) damping, Newmark-β applied mode by mode is algebraically the
same as Newmark-β on the full FE system, and each mode is a scalar recursion.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from functools import cached_property

import numpy as np

from .._lazy import LazyModule
from .._memo import ArrayMemo
from .._validation import integer_at_least, positive
from .damping import ModalDamping, Rayleigh, damping_spec
from .finite_element import FiniteElementBeam, section_values
from .hermite import hermite_element_matrices, hermite_shape_functions
from .supports import Support, check_supports

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = ["Beam", "Rayleigh"]

#: ``scipy.linalg.eigh(K, M)`` kept for the last beams seen: a beam built again with the same
#: matrices (a new Problem of the same bridge) reuses its eigenvectors, bit for bit
def _eigh(*args, **kwargs):
    """``scipy.linalg.eigh`` (SciPy's linear algebra imported here, on first use)."""
    return sla.eigh(*args, **kwargs)


_generalized_eigh = ArrayMemo(_eigh, maxsize=16)

_ON_GRID = 1e-9  # a support this many element lengths from a node of the uniform mesh is on it


def _mesh(length: float, n_elements: int, points: Sequence[float]) -> tuple[np.ndarray, np.ndarray, bool]:
    """Nodes for ``n_elements`` elements with a node on each of ``points`` (m).

    Returns ``(nodes, node_of_point, uniform)``. If every point lies on a node of the
    uniform mesh ``linspace(0, L, n + 1)`` (within 1e-9 element lengths) that mesh is
    kept. Otherwise the points cut the beam into segments, each meshed with equal
    elements; the ``n_elements`` elements go one by one to the segment whose elements
    are longest (so every segment has at least one and the longest element is as short
    as it can be).
    """
    le = length / n_elements
    uniform = np.linspace(0.0, length, n_elements + 1)
    ratio = np.asarray(points, dtype=float) / le
    if np.all(np.abs(ratio - np.round(ratio)) <= _ON_GRID):
        return uniform, np.round(ratio).astype(int), True
    snapped = [0.0 if x <= _ON_GRID * le else length if x >= length - _ON_GRID * le else x
               for x in points]
    breaks = np.unique(np.concatenate([[0.0, length], snapped]))
    seg = np.diff(breaks)
    if n_elements < seg.size:
        raise ValueError(f"n_elements must be >= {seg.size} to put a node on every support (the "
                         f"supports cut the beam into {seg.size} segments), got {n_elements}")
    counts = np.ones(seg.size, dtype=int)
    for _ in range(n_elements - seg.size):
        counts[np.argmax(seg / counts)] += 1
    nodes = np.concatenate([[0.0]] + [np.linspace(breaks[k], breaks[k + 1], counts[k] + 1)[1:]
                                      for k in range(seg.size)])
    first = np.concatenate([[0], np.cumsum(counts)])
    nodes[first] = breaks  # the supports exactly on their nodes
    node_of_break = dict(zip(breaks.tolist(), first.tolist()))
    return nodes, np.array([node_of_break[x] for x in snapped]), False


class Beam(FiniteElementBeam):
    """Euler–Bernoulli beam of ``n_elements`` Hermite elements on supports.

    Parameters
    ----------
    length : float
        Deck length L, m.
    EI : float or callable
        Bending stiffness, N·m²: a number, or a function ``EI(x)`` of the position x (m)
        for a non-uniform or damaged beam (e.g. :class:`vbi.StiffnessLoss`). A function is
        called once per element with the element's midpoint (a float) and must return a
        finite value > 0 (ValueError naming the element and x otherwise); the element
        takes that value, so a change of section is represented to the nearest element
        (put nodes where it changes, or refine).
    mass_per_length : float or callable
        ρA, kg/m: a number or ``m(x)``, evaluated like ``EI``.
    n_elements : int
        Number of plane beam elements, >= 2 (paper: 50).
    damping : None, float, Rayleigh or ModalDamping
        None: undamped (the paper). A float ζ: Rayleigh damping with ratio ζ at modes 1
        and 2 (the two lowest distinct natural frequencies, a double mode skipped). For a
        uniform beam pinned at both ends these are the closed-form f1, f2
        (:meth:`closed_form_frequencies`, the exact frequencies the FE model converges to;
        the paper's 50 elements give f1, f2 within 1e-6 of them); for every other beam
        they are the FE model's own f1, f2, with its supports and springs. A
        :class:`Rayleigh`: those coefficients. A :class:`ModalDamping`: those modal ratios
        (one for all modes, or one for each of the ``n_dof`` modes).
    supports : sequence of Support, optional
        The bearings, each at a position in [0, L] (keyword only). Default: a rigid pin at
        each end, ``[Support(0), Support(L)]`` — the paper's beam, bit for bit. Each
        support sits on a node: when every support lies on the uniform mesh of
        ``n_elements`` equal elements that mesh is used, otherwise the supports cut the
        beam into segments meshed with equal elements each (the ``n_elements`` shared out
        so that the longest element is as short as possible; :attr:`nodes`). A rigid
        restraint removes its DOF, a finite stiffness is added to K. The supports must
        hold the beam against rigid-body motion (ValueError otherwise).

    Attributes
    ----------
    nodes : (n_elements + 1,) ndarray, m
    element_length : float or None
        L / n_elements on a uniform mesh, None otherwise.
    element_EI, element_mass : (n_elements,) ndarray
        The section values of every element (N·m², kg/m).
    supports : tuple of Support, sorted by x
    support_nodes : (n_supports,) ndarray of int — the node of each support

    Examples
    --------
    A propped cantilever (clamped at x = 0, pinned at L) and a beam on elastic bearings:

    >>> import math
    >>> propped = Beam(30.0, 5e10, 2e4, n_elements=20,
    ...                supports=[Support(0.0, rotational=math.inf), Support(30.0)])
    >>> elastic = Beam(30.0, 5e10, 2e4, n_elements=20,
    ...                supports=[Support(0.0, vertical=1e9), Support(30.0, vertical=1e9)])
    """

    def __init__(self, length: float, EI: float | Callable, mass_per_length: float | Callable,
                 n_elements: int = 50, damping: float | Rayleigh | ModalDamping | None = None, *,
                 supports: Sequence[Support] | None = None):
        self.length = positive("length", length, "m")
        self.EI = EI if callable(EI) else positive("EI", EI, "N*m^2")
        self.mass_per_length = (mass_per_length if callable(mass_per_length)
                                else positive("mass_per_length", mass_per_length, "kg/m"))
        self.n_elements = integer_at_least("n_elements", n_elements, 2)
        self._damping_spec = damping_spec(damping)
        pins = (Support(0.0), Support(self.length))
        self.supports = pins if supports is None else check_supports(supports, self.length)
        self._pinned_ends = self.supports == pins
        nodes, support_nodes, self._uniform_mesh = _mesh(
            self.length, self.n_elements, [s.x for s in self.supports])
        nodes.setflags(write=False)
        support_nodes.setflags(write=False)
        self.nodes, self.support_nodes = nodes, support_nodes
        self.element_length = self.length / self.n_elements if self._uniform_mesh else None
        midpoints = (nodes[:-1] + nodes[1:]) / 2
        self.element_EI = section_values("EI", EI, midpoints, "N*m^2")
        self.element_mass = section_values("mass_per_length", mass_per_length, midpoints, "kg/m")
        n_full = 2 * (self.n_elements + 1)
        fixed, springs = set(), []
        for s, j in zip(self.supports, support_nodes.tolist()):
            for dof, k in ((2 * j, s.vertical), (2 * j + 1, s.rotational)):
                if k == math.inf:
                    fixed.add(dof)
                elif k > 0:
                    springs.append((dof, k))
        self.free_dofs = np.array([d for d in range(n_full) if d not in fixed])
        self._full_to_free = -np.ones(n_full, dtype=int)
        self._full_to_free[self.free_dofs] = np.arange(self.free_dofs.size)
        self._springs = tuple(springs)
        if isinstance(damping, ModalDamping):
            damping.ratios(self.n_dof)  # ValueError unless it covers every mode

    @property
    def _is_uniform_simply_supported(self) -> bool:
        """The paper's kind of beam: constant section, rigid pins at both ends only."""
        return (self._pinned_ends and not callable(self.EI)
                and not callable(self.mass_per_length))

    # ------------------------------------------------------------------ matrices
    @property
    def n_dof(self) -> int:
        """Number of free DOFs (2 n_elements for the default pinned beam)."""
        return self.free_dofs.size

    def _element_matrices(self):
        return hermite_element_matrices(self.element_length, self.EI, self.mass_per_length)

    @cached_property
    def _assembled(self):
        if self._uniform_mesh and not callable(self.EI) and not callable(self.mass_per_length):
            return self._assemble_elements([self._element_matrices()] * self.n_elements)
        return self._assemble_elements(self._element_list())

    @cached_property
    def rayleigh(self) -> Rayleigh | None:
        """The Rayleigh coefficients in use, or None when undamped or modally damped."""
        spec = self._damping_spec
        if isinstance(spec, ModalDamping):
            return None
        if spec is None or isinstance(spec, Rayleigh):
            return spec
        if self._is_uniform_simply_supported:
            f = self.closed_form_frequencies(2)
            return Rayleigh.from_ratio(spec, f[0], f[1])
        return self._rayleigh_at_lowest_modes(spec, self._undamped_modes()[0])

    # ------------------------------------------------------------------ modes
    def _undamped_modes(self):
        lam, phi = _generalized_eigh(self.K, self.M)  # shared by equal beams (vbi._memo)
        return np.sqrt(np.clip(lam, 0.0, None)), phi

    def closed_form_frequencies(self, n: int) -> np.ndarray:
        """First ``n`` exact frequencies of the Euler–Bernoulli beam, ``f_j = j²π/(2L²) √(EI/ρA)``.

        Parameters
        ----------
        n : int
            How many frequencies (>= 1).

        Returns
        -------
        (n,) ndarray
            f_1 … f_n, Hz.

        Raises
        ------
        ValueError
            If ``n`` is not an integer >= 1, or the beam is not uniform and pinned at
            both ends (the formula holds for that beam only).
        """
        if not self._is_uniform_simply_supported:
            raise ValueError("closed_form_frequencies: f_j = j²π/(2L²)√(EI/ρA) holds for a "
                             "uniform beam pinned at both ends only; this beam has other "
                             "supports or a varying section")
        j = np.arange(1, integer_at_least("n", n, 1) + 1)
        return j**2 * np.pi / (2 * self.length**2) * np.sqrt(self.EI / self.mass_per_length)

    # ------------------------------------------------------------------ contact points
    def _deflection_rows(self, x) -> np.ndarray:
        if not self._uniform_mesh:
            return super()._deflection_rows(x)
        x = np.asarray(x, dtype=float)
        flat = x.ravel()
        out = np.zeros((flat.size, self.n_dof))
        on = (flat >= 0.0) & (flat <= self.length)
        xs = flat[on]
        le = self.element_length
        e = np.minimum((xs / le).astype(int), self.n_elements - 1)
        xi = xs / le - e
        N = hermite_shape_functions(xi, le)
        rows = np.flatnonzero(on)
        for local in range(4):
            cols = self._full_to_free[2 * e + local]
            keep = cols >= 0  # drop the fixed support DOFs
            out[rows[keep], cols[keep]] = N[keep, local]
        return out.reshape(x.shape + (self.n_dof,))

    def __repr__(self) -> str:
        def show(value):
            return repr(value) if callable(value) else format(value, "g")

        text = (f"Beam(length={self.length:g}, EI={show(self.EI)}, mass_per_length="
                f"{show(self.mass_per_length)}, n_elements={self.n_elements}, "
                f"damping={self._damping_spec!r}")
        if not self._pinned_ends:
            text += f", supports={list(self.supports)!r}"
        return text + ")"

