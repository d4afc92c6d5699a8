"""What every bridge model gives the solvers: its modes, and their values at any point.

The coupled solvers (:func:`vbi.simulate`), ETDM (:func:`vbi.etdm`) and Monte Carlo
(:func:`vbi.monte_carlo`) integrate the bridge in modal coordinates: with classical
damping the deck equation (Eq. 17) projected on mass-normalised modes φ_m becomes one
scalar equation per mode,

    q̈_m + 2 ζ_m ω_m q̇_m + ω_m² q_m = Σ_i φ_m(x_i(t)) f_i(t),
    w(x, t) = Σ_m φ_m(x) q_m(t),

with f_i = −(G_i + F_i) the downward wheel load of axle i (N) and w the deck deflection
(m, upward positive). A bridge is therefore fully described to them by

* ``length`` — the deck length L, m. Contact points off ``[0, L]`` ride on rigid ground.
* ``modes`` — a :class:`ModalBasis`: circular frequencies ω_m (rad/s, ascending, >= 0)
  and damping ratios ζ_m (>= 0) of all modes the model has.
* ``modal_values(x, n_modes=None)`` — the mode shapes φ_m(x) of the ``n_modes`` lowest
  modes (all when None) at deck points x (m, any array shape): ``(*x.shape, n_modes)``,
  mass-normalised and zero off the deck (the paper's L_b(x) times the modes).

A bridge may offer more than deflections (:attr:`Bridge.quantities`): with
``quantity="slope"``, ``"moment"`` or ``"shear"``, ``modal_values(x, n_modes, quantity)``
gives the modal values of the slope θ = w′ (rad), the bending moment M = EI w″ (N·m,
sagging positive) or the shear force V = dM/dx = EI w‴ (N), so that for a deck point x

    Q(x, t) = modal_values(x, n_modes, quantity) · q(t)        (one (n_modes,) row)

exactly as ``w(x, t) = modal_values(x, n_modes) · q(t)``. The vehicles' weight enters q
like every other load, so its static part is in Q the way it is in w. With w upward
positive, w″ > 0 where the deck sags (a simply supported span under a downward load), so
M = +EI w″ is sagging positive (tension in the bottom fibre); V = dM/dx is then positive
where the sagging moment grows with x (+P/2 left of a central point load P, −P/2 right
of it). The solvers ask ``modal_values(x, n_modes)`` for deflections and pass
``quantity=`` only for a quantity in :attr:`Bridge.quantities`.

"Mass-normalised" means unit modal mass, ``∫₀ᴸ μ(x) φ_m(x) φ_n(x) dx = δ_mn`` for a deck
of mass μ kg/m (``Φᵀ M Φ = I`` for a finite-element model), so φ_m is in 1/√kg and the
modal coordinate q_m in m·√kg; a unit load at x excites mode m by φ_m(x).

From these the base class derives ``n_modes``, ``frequencies`` (Hz),
:meth:`Bridge.modes_up_to` (how many modes lie at or below a cut-off frequency, e.g. the
EN 1991-2 one of :func:`en1991_max_frequency`) and :meth:`Bridge.named_points` (the
output names a bridge offers, see :mod:`vbi.solvers.outputs`). Nothing else of a bridge
is used by the solvers, so any model plugs in by subclassing :class:`Bridge`:
:class:`vbi.Beam`, :class:`vbi.MultiSpanBeam`, or modes computed elsewhere in
:class:`vbi.ModalBridge`.
"""

from __future__ import annotations

import math
from abc import abstractmethod
from dataclasses import dataclass
from numbers import Real

import numpy as np

from .._frozen import Immutable
from .._validation import integer_at_least

__all__ = ["Bridge", "ModalBasis", "QUANTITIES", "check_quantity", "en1991_max_frequency",
           "MAX_FREQUENCY_RULES"]

#: what ``modal_values(x, n_modes, quantity)`` may give, with its unit (per unit modal coordinate
#: times q in m·√kg): the deflection w, the slope θ = w′, the bending moment M = EI w″ (sagging
#: positive) and the shear force V = dM/dx = EI w‴.
QUANTITIES = {"deflection": "m", "slope": "rad", "moment": "N*m", "shear": "N"}

#: Named cut-off rules accepted wherever a ``max_frequency`` is: ``"en1991"`` is
#: EN 1991-2:2003, 6.4.6.5: for deck accelerations consider the modes up to
#: max(30 Hz, 1.5 f₁, f₃).
MAX_FREQUENCY_RULES = ("en1991",)


def en1991_max_frequency(frequencies) -> float:
    """The EN 1991-2 cut-off for deck accelerations, max(30 Hz, 1.5 f₁, f₃), in Hz.

    EN 1991-2:2003, 6.4.6.5 asks a dynamic analysis to include the modes up to the
    greatest of 30 Hz, 1.5 times the first frequency f₁ and the third frequency f₃.

    Parameters
    ----------
    frequencies : (n_modes,) array_like, Hz, ascending
        The bridge's natural frequencies (:attr:`Bridge.frequencies`). With fewer than
        three modes f₃ is taken as the highest one (every mode is kept anyway).

    Returns
    -------
    float
        The cut-off frequency, Hz.

    Examples
    --------
    >>> en1991_max_frequency([3.29, 13.2, 29.6, 52.6])
    30.0
    >>> en1991_max_frequency([25.0, 60.0, 110.0])
    110.0
    """
    f = np.asarray(frequencies, dtype=float)
    if f.ndim != 1 or f.size == 0 or not np.all(np.isfinite(f)):
        raise ValueError(f"frequencies must be a non-empty 1-D array of finite Hz, got {frequencies!r}")
    return float(max(30.0, 1.5 * f[0], f[min(2, f.size - 1)]))


@dataclass(frozen=True)
class ModalBasis:
    """Mass-normalised modes of a bridge.

    Parameters
    ----------
    omega : (n_modes,) ndarray
        Natural circular frequencies, rad/s, ascending.
    zeta : (n_modes,) ndarray
        Modal damping ratios (>= 0), dimensionless.
    shapes : (n_dof, n_modes) ndarray or None
        ``shapesᵀ M shapes = I`` for a finite-element model; None for a bridge known by
        its modes alone (:class:`vbi.ModalBridge`).
    """

    omega: np.ndarray
    zeta: np.ndarray
    shapes: np.ndarray | None = None

    @property
    def n_modes(self) -> int:
        """Number of modes."""
        return self.omega.size

    def __repr__(self) -> str:
        f = self.omega / (2 * np.pi)
        shapes = "none" if self.shapes is None else "×".join(map(str, np.shape(self.shapes)))
        return (f"ModalBasis(n_modes={self.n_modes}, f={f.min():.4g}–{f.max():.4g} Hz, "
                f"zeta={np.min(self.zeta):.3g}–{np.max(self.zeta):.3g}, shapes={shapes})")


class Bridge(Immutable):
    """A linear bridge known to the solvers by its modes (see the module docstring).

    Subclasses set ``length`` (m) and implement :attr:`modes` and :meth:`modal_values`;
    they may extend :meth:`named_points`. Bridges are immutable (their modes are cached);
    derive variants with ``bridge.replace(n_elements=100)``.
    """

    length: float  #: deck length L, m

    @property
    @abstractmethod
    def modes(self) -> ModalBasis:
        """All modes the model has, ascending in frequency."""

    @abstractmethod
    def modal_values(self, x, n_modes: int | None = None,
                     quantity: str = "deflection") -> np.ndarray:
        """Mass-normalised mode shapes (or a quantity derived from them) at deck points ``x`` (m).

        Parameters
        ----------
        x : array_like, m
            Positions along the deck, any shape; points off ``[0, length]`` give zeros.
        n_modes : int, optional
            The lowest ``n_modes`` modes; default all.
        quantity : str
            ``"deflection"`` (default): φ_m(x). Other entries of :attr:`quantities`:
            ``"slope"`` φ_m′, ``"moment"`` EI φ_m″, ``"shear"`` EI φ_m‴ (module docstring).

        Returns
        -------
        ndarray of shape ``(*x.shape, n_modes)``
            1/√kg for deflections; times q (m·√kg) each gives its quantity's unit
            (:data:`QUANTITIES`).
        """

    @property
    def quantities(self) -> tuple[str, ...]:
        """The ``quantity`` values :meth:`modal_values` accepts; a bare bridge: deflection only."""
        return ("deflection",)

    @property
    def n_modes(self) -> int:
        """Number of modes the model has."""
        return self.modes.n_modes

    @property
    def frequencies(self) -> np.ndarray:
        """Natural frequencies, Hz, ascending."""
        return self.modes.omega / (2 * np.pi)

    def cutoff_frequency(self, max_frequency: float | str) -> float:
        """A cut-off frequency in Hz: ``max_frequency`` itself, or the named rule evaluated
        on this bridge (``"en1991"``: :func:`en1991_max_frequency` of its frequencies).

        Raises ValueError for anything but a finite number > 0 or a name of
        :data:`MAX_FREQUENCY_RULES`.

        Parameters
        ----------
        max_frequency : float or str
            Hz, or a rule of :data:`MAX_FREQUENCY_RULES` (``"en1991"``).

        Returns
        -------
        float
            The cut-off, Hz.
        """
        if isinstance(max_frequency, str):
            if max_frequency not in MAX_FREQUENCY_RULES:
                raise ValueError(f"max_frequency must be a number > 0 (Hz) or one of "
                                 f"{MAX_FREQUENCY_RULES}, got {max_frequency!r}")
            return en1991_max_frequency(self.frequencies)
        if (isinstance(max_frequency, bool) or not isinstance(max_frequency, Real)
                or not math.isfinite(max_frequency) or max_frequency <= 0):
            raise ValueError(f"max_frequency must be a finite number > 0 (Hz) or one of "
                             f"{MAX_FREQUENCY_RULES}, got {max_frequency!r}")
        return float(max_frequency)

    def modes_up_to(self, max_frequency: float | str) -> int:
        """How many of the bridge's modes have a frequency at or below ``max_frequency``.

        Parameters
        ----------
        max_frequency : float or {"en1991"}
            Cut-off, Hz, or the name of a rule (:meth:`cutoff_frequency`): ``"en1991"``
            is EN 1991-2's max(30 Hz, 1.5 f₁, f₃) for deck accelerations.

        Returns
        -------
        int
            The count, to pass as ``n_modes`` (the modes are ascending); 0 when even the
            first mode is above the cut-off.

        Examples
        --------
        >>> import vbi
        >>> beam = vbi.paper_problem().bridge  # the paper's beam, f_j ≈ 3.29 j² Hz
        >>> beam.modes_up_to(30.0), beam.modes_up_to("en1991"), beam.modes_up_to(1.0)
        (3, 3, 0)
        """
        f_max = self.cutoff_frequency(max_frequency)
        # a relative margin keeps a cut-off typed as a mode's own frequency inclusive
        return int(np.count_nonzero(self.frequencies <= f_max * (1 + 1e-12)))

    def named_points(self) -> dict[str, float]:
        """Deck points with a name, ``{name: x in m}``, usable as output names.

        Every bridge has ``"bridge_midspan"`` (x = L/2); multi-span beams add
        ``"span1_midspan"``, ``"span2_midspan"``, … Each name also accepts the
        ``"_vel"`` and ``"_acc"`` suffixes (:func:`vbi.solvers.outputs.parse_output`).

        Returns
        -------
        dict of str to float
            Point name → position along the deck, m.
        """

        return {"bridge_midspan": self.length / 2}


def check_n_modes(n_modes, available: int) -> int:
    """``n_modes`` of :meth:`Bridge.modal_values` checked against the modes a bridge has."""
    if n_modes is None:
        return available
    n = integer_at_least("n_modes", n_modes, 1)
    if n > available:
        raise ValueError(f"n_modes must be <= {available} (the bridge's modes), got {n_modes}")
    return n


def check_quantity(bridge: Bridge, quantity) -> str:
    """``quantity`` of :meth:`Bridge.modal_values` checked against what ``bridge`` offers."""
    if quantity not in QUANTITIES:
        raise ValueError(f"quantity must be one of {tuple(QUANTITIES)}, got {quantity!r}")
    if quantity not in bridge.quantities:
        raise ValueError(f"quantity={quantity!r}: {type(bridge).__name__} gives only "
                         f"{bridge.quantities}")
    return quantity
