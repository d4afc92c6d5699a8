"""Multi-span Euler–Bernoulli beams: a chain of simply supported spans or a continuous beam.

Spans are laid end to end from x = 0 (the start of the first span) to the total length
L = Σ L_k; off ``[0, L]`` the wheels ride on rigid ground. Both layouts use the plane
Hermite elements of :class:`vbi.Beam` (consistent mass, DOFs w and θ per node):

* ``continuous=False`` — a **chain**: every span is its own simply supported
  :class:`vbi.Beam`, spans share nothing (a viaduct of simply supported decks). The
  modes of the chain are the union of the spans' modes, sorted by frequency, each zero on
  every other span; the FE matrices are block diagonal.
* ``continuous=True`` — one beam over all spans with the deflection fixed at every
  support (the ends and each intermediate pier) and every rotation free, so slope and
  moment are continuous over the piers: the machinery of :class:`vbi.Beam`
  (:mod:`vbi.bridges.finite_element`) with a rigid pin on each pier, every span meshed on
  its own. Elastic piers, fixed ends or any other bearings: :class:`vbi.Beam` with
  ``supports=[...]``.

Slopes, bending moments and shear forces (``modal_values(x, n, quantity)``) are those of
:mod:`vbi.bridges.finite_element`: at a node the mean of the two adjacent elements, which
over a pier of a chain are the ends of two different spans.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import cached_property
from numbers import Integral, Real

import numpy as np

from .._lazy import LazyModule
from .._validation import finite_array, integer_at_least, positive
from .base import check_quantity
from .beam import Beam
from .damping import ModalDamping, Rayleigh, damping_spec
from .finite_element import FiniteElementBeam

sla = LazyModule("scipy.linalg")  # imported on first use: import vbi stays light

__all__ = ["MultiSpanBeam"]


def _per_span(name: str, value, n_spans: int, unit: str) -> np.ndarray:
    """A positive scalar broadcast to every span, or one positive value per span."""
    if isinstance(value, Real) and not isinstance(value, bool):
        arr = np.full(n_spans, positive(name, value, unit))
    else:
        arr = finite_array(name, value, ndim=1)
        if arr.size != n_spans:
            raise ValueError(f"{name} must be one number ({unit}) or one per span "
                             f"({n_spans} values), got {arr.size} values")
    if np.any(arr <= 0):
        raise ValueError(f"{name} must be > 0 ({unit}) on every span, got {arr.tolist()}")
    arr.setflags(write=False)
    return arr


class MultiSpanBeam(FiniteElementBeam):
    """Euler–Bernoulli beam over several spans (see the module docstring).

    Parameters
    ----------
    spans : sequence of float
        Span lengths L_1 … L_s in running order, m, each > 0 (at least one).
    EI : float or (s,) array_like
        Bending stiffness, N·m², one for all spans or one per span.
    mass_per_length : float or (s,) array_like
        ρA, kg/m, one for all spans or one per span.
    continuous : bool
        False: a chain of simply supported spans; True: a continuous beam over
        intermediate supports.
    n_elements_per_span : int or (s,) sequence of int
        Hermite elements per span, >= 2 (20 resolves the first five modes of each span's
        frequencies to about 1e-6 relative).
    damping : None, float, Rayleigh or ModalDamping
        None: undamped. A float ζ: Rayleigh damping ``C = αM + βK`` with ratio ζ at the
        two lowest distinct natural frequencies of the model (for one span: f1 and f2 of
        the FE model, as :class:`vbi.Beam` does with its closed form). A
        :class:`Rayleigh`: those coefficients on every span. A :class:`ModalDamping`:
        those ratios, one for all modes or one per mode of the whole model (ascending).

    Attributes
    ----------
    spans : (s,) ndarray, m
    span_starts : (s,) ndarray, m — x of the start of each span
    supports : (s + 1,) ndarray, m — x of every support (0, …, L)
    length : float, m — total deck length
    EI, mass_per_length : (s,) ndarray — per-span properties

    Raises
    ------
    ValueError
        For no spans, a non-positive span, EI or mass per length, per-span values of the
        wrong length, ``continuous`` not a bool, fewer than 2 elements per span, or an
        invalid damping.
    """

    def __init__(self, spans: Sequence[float], EI, mass_per_length, continuous: bool = False,
                 n_elements_per_span=20, damping=None):
        if isinstance(spans, (str, bytes)) or not hasattr(spans, "__len__"):
            raise ValueError(f"spans must be a sequence of span lengths in m, got {spans!r}")
        spans = finite_array("spans", spans)
        if spans.ndim != 1 or spans.size == 0:
            raise ValueError(f"spans must be a non-empty 1-D sequence of span lengths (m), "
                             f"got shape {spans.shape}")
        if np.any(spans <= 0):
            k = int(np.flatnonzero(spans <= 0)[0])
            raise ValueError(f"spans must all be > 0 m; span {k + 1} has length {spans[k]:g}")
        self.spans = spans
        s = spans.size
        self.n_spans = s
        self.EI = _per_span("EI", EI, s, "N*m^2")
        self.mass_per_length = _per_span("mass_per_length", mass_per_length, s, "kg/m")
        if not isinstance(continuous, (bool, np.bool_)):
            raise ValueError(f"continuous must be True or False, got {continuous!r}")
        self.continuous = bool(continuous)
        if isinstance(n_elements_per_span, Integral) and not isinstance(n_elements_per_span, bool):
            n_el = (integer_at_least("n_elements_per_span", n_elements_per_span, 2),) * s
        else:
            n_el = tuple(n_elements_per_span) if hasattr(n_elements_per_span, "__len__") else ()
            if len(n_el) != s:
                raise ValueError(f"n_elements_per_span must be an integer >= 2 or one per span "
                                 f"({s} integers), got {n_elements_per_span!r}")
            n_el = tuple(integer_at_least("n_elements_per_span", n, 2) for n in n_el)
        self.n_elements_per_span = n_el
        self._damping_spec = damping_spec(damping)
        supports = np.concatenate([[0.0], np.cumsum(spans)])
        supports.setflags(write=False)
        self.supports = supports
        self.span_starts = supports[:-1]
        self.length = float(supports[-1])
        if self.continuous:
            self.nodes = np.concatenate([[0.0]] + [
                np.linspace(supports[k], supports[k + 1], n_el[k] + 1)[1:] for k in range(s)])
            self.nodes[np.cumsum((0,) + n_el)] = supports  # supports exactly on their nodes
            self.nodes.setflags(write=False)
            span_of = np.repeat(np.arange(s), n_el)
            self.element_EI, self.element_mass = self.EI[span_of], self.mass_per_length[span_of]
            self.element_EI.setflags(write=False)
            self.element_mass.setflags(write=False)
            n_full = 2 * self.nodes.size
            fixed = set(2 * np.cumsum((0,) + n_el))
            self.free_dofs = np.array([d for d in range(n_full) if d not in fixed])
            self._full_to_free = -np.ones(n_full, dtype=int)
            self._full_to_free[self.free_dofs] = np.arange(self.free_dofs.size)
            self.span_beams = None
        else:
            self.span_beams = tuple(Beam(float(spans[k]), float(self.EI[k]),
                                         float(self.mass_per_length[k]), n_elements=n_el[k])
                                    for k in range(s))
        if isinstance(self._damping_spec, ModalDamping):
            self._damping_spec.ratios(self.n_dof)  # ValueError unless it covers every mode

    # ------------------------------------------------------------------ matrices
    @property
    def n_dof(self) -> int:
        """Number of free DOFs (= number of modes)."""
        if self.continuous:
            return self.free_dofs.size
        return sum(b.n_dof for b in self.span_beams)

    @cached_property
    def _assembled(self):
        if self.continuous:
            return self._assemble_elements(self._element_list())
        M = sla.block_diag(*(b.M for b in self.span_beams))
        K = sla.block_diag(*(b.K for b in self.span_beams))
        M.setflags(write=False)
        K.setflags(write=False)
        return M, K

    @cached_property
    def _undamped(self):
        """Undamped modes: omega (rad/s, ascending), shapes (n_dof, n_modes), span of each."""
        if self.continuous:
            lam, phi = sla.eigh(self.K, self.M)
            omega = np.sqrt(np.clip(lam, 0.0, None))
            span = None
        else:  # each span on its own, so that every mode lives on one span only
            omegas, blocks, spans = [], [], []
            for k, b in enumerate(self.span_beams):
                lam, phi_k = sla.eigh(b.K, b.M)
                omegas.append(np.sqrt(np.clip(lam, 0.0, None)))
                blocks.append(phi_k)
                spans.append(np.full(lam.size, k))
            order = np.argsort(np.concatenate(omegas), kind="stable")
            omega = np.concatenate(omegas)[order]
            phi = sla.block_diag(*blocks)[:, order]
            span = np.concatenate(spans)[order]
            span.setflags(write=False)
        return omega, phi, span

    @cached_property
    def rayleigh(self) -> Rayleigh | None:
        """The Rayleigh coefficients in use, or None when undamped or modally damped."""
        spec = self._damping_spec
        if isinstance(spec, ModalDamping):
            return None
        if spec is None or isinstance(spec, Rayleigh):
            return spec
        return self._rayleigh_at_lowest_modes(spec, self._undamped[0])

    # ------------------------------------------------------------------ modes
    def _undamped_modes(self):
        omega, phi, _ = self._undamped
        return omega.copy(), phi.copy()

    @property
    def mode_spans(self) -> np.ndarray | None:
        """(n_modes,) index (0-based) of the span each mode of a chain lives on; None if continuous."""
        return self._undamped[2]

    def closed_form_frequencies(self, n: int) -> np.ndarray:
        """Each span's first ``n`` simply supported frequencies ``j²π/(2L_k²)√(EI_k/m_k)``.

        Parameters
        ----------
        n : int
            How many frequencies per span (>= 1).

        Returns
        -------
        (n_spans, n) ndarray
            Hz: the exact modes of a chain of simple spans (not of a continuous beam).

        Raises
        ------
        ValueError
            If ``n`` is not an integer >= 1.
        """
        j = np.arange(1, integer_at_least("n", n, 1) + 1)
        c = np.pi / (2 * self.spans**2) * np.sqrt(self.EI / self.mass_per_length)
        return c[:, None] * j[None, :] ** 2

    # ------------------------------------------------------------------ contact points
    def shape_matrix(self, x, quantity: str = "deflection") -> np.ndarray:
        """Interpolation rows: ``quantity`` at points ``x`` (m) from the free DOFs.

        ``quantity`` as for :meth:`vbi.Beam.shape_matrix` (deflection, slope, moment,
        shear). Returns ``(*x.shape, n_dof)``; zero rows off ``[0, length]``. On a chain, a
        point on an inner pier (within 1e-9 of the shorter adjacent element length) has the
        deflection 0 of both span ends and, for the other quantities, the mean of the two
        span ends.

        Parameters
        ----------
        x : array_like
            Deck positions, m, any shape.
        quantity : {"deflection", "slope", "moment", "shear"}
            What the rows give.

        Returns
        -------
        ndarray of shape ``(*x.shape, n_dof)``
        """
        check_quantity(self, quantity)
        if self.continuous:
            return super().shape_matrix(x, quantity)
        x = np.asarray(x, dtype=float)
        if quantity == "deflection":
            parts = [b.shape_matrix(x - x0) for b, x0 in zip(self.span_beams, self.span_starts)]
            return np.concatenate(parts, axis=-1)
        parts = []
        for k, (b, x0) in enumerate(zip(self.span_beams, self.span_starts)):
            local = x - x0
            weight = np.ones_like(local)
            for end, neighbour in ((0.0, k - 1), (b.length, k + 1)):
                if 0 <= neighbour < self.n_spans:  # an inner pier
                    tol = 1e-9 * min(b.element_length, self.span_beams[neighbour].element_length)
                    on_pier = np.abs(local - end) <= tol
                    local = np.where(on_pier, end, local)
                    weight = np.where(on_pier, 0.5, weight)
            parts.append(b.shape_matrix(local, quantity) * weight[..., None])
        return np.concatenate(parts, axis=-1)

    def named_points(self) -> dict[str, float]:
        """Deck points with a name, usable as output names.

        Returns
        -------
        dict of str to float
            ``"bridge_midspan"`` (x = L/2 of the whole deck) and ``"span<k>_midspan"`` for
            k = 1 … n_spans → position, m.
        """
        points = super().named_points()
        for k in range(self.n_spans):
            points[f"span{k + 1}_midspan"] = float(self.span_starts[k] + self.spans[k] / 2)
        return points

    def __repr__(self) -> str:
        return (f"MultiSpanBeam(spans={self.spans.tolist()}, EI={self.EI.tolist()}, "
                f"mass_per_length={self.mass_per_length.tolist()}, continuous={self.continuous}, "
                f"n_elements_per_span={list(self.n_elements_per_span)}, "
                f"damping={self._damping_spec!r})")
