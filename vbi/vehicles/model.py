"""Numeric vehicle models: the lambdified 10-DOF rail vehicle, or any user vehicle.

A :class:`VehicleModel` is the data the coupled solvers need and nothing more:
``M, C, K`` (Eq. 13), which DOF each axle's contact force acts on (the columns of the
position matrix L_v), where the axles are and what static load each puts on the deck.
:func:`vehicle_model` lambdifies the SymPy derivation of :mod:`vbi.vehicles.symbolic` once per
model and evaluates it for a parameter set.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from functools import lru_cache
from types import MappingProxyType

import numpy as np

from .._frozen import Immutable
from .._lazy import LazyModule
from .._validation import finite_array, nonnegative, positive
from ..parameters import PAPER, VEHICLE_PARAMETER_NAMES
from .hysteretic import HystereticElement, rail_vehicle_elements
from .symbolic import MODELS, derive_vehicle

sm = LazyModule("sympy")  # SymPy loads on the first derivation

__all__ = ["VehicleModel", "vehicle_model", "RAIL_VEHICLE_ALIASES"]

#: Readable output names of the rail vehicle's car body DOFs.
RAIL_VEHICLE_ALIASES = MappingProxyType({"body_bounce": "Zc", "body_pitch": "beta_c"})


class VehicleModel(Immutable):
    """A linear vehicle: ``M ÿ + C ẏ + K y = L_v F`` (Eq. 13), ``F`` upward on the wheels.

    Parameters
    ----------
    M, C, K : (n, n) array_like
        Mass, damping and stiffness matrices in SI units. M must be invertible; C and K
        need not be symmetric (the simplified model's are not).
    wheel_dofs : sequence of int or str, length n_axles
        The DOF (index or name) that carries each axle's contact force.
    axle_offsets : (n_axles,) array_like, m
        Distance of each axle behind the front of the vehicle (>= 0); axle i is at
        ``x_i = v t − axle_offsets[i]``.
    axle_loads : (n_axles,) array_like, N
        Static load each axle puts on the deck (G of Eq. 17), >= 0.
    dof_names : sequence of str, length n
        Names of the DOFs; outputs are named after them.
    aliases : mapping str → str, optional
        Extra output names for DOFs, e.g. ``{"body_bounce": "Zc"}``.
    name : str
        A label for plots and reports.
    elements : sequence of HystereticElement, optional
        Bouc–Wen suspension elements (:mod:`vbi.vehicles.hysteretic`), DOF vectors of
        length n. ``K`` is then the stiffness with every element as a linear spring of its
        stiffness k_e; the model integrates K_lin of (NV1), the part that stays linear, and
        stores it as ``K`` (the given matrix is ``linear_K``). A problem built on a vehicle
        with elements is nonlinear (:attr:`vbi.Problem.is_nonlinear`).
    contact_stiffness : (n_axles,) array_like, N/m, optional
        The vehicle's own contact spring of each axle (a road vehicle's tyres, Eq. 18's k),
        > 0; :class:`vbi.Problem` takes it when its ``contact_stiffness`` is None. None
        (default): the vehicle has none, and every problem must give one.

    All arrays are copied and stored read-only: nothing passed in is mutated. The model
    is immutable; derive a variant with ``vehicle.replace(axle_loads=...)``.

    Raises
    ------
    ValueError
        For matrices that are not square, finite and of one size, wheel DOFs out of range,
        axle offsets or loads of the wrong length or sign, or unknown alias targets.
    """

    def __init__(
        self,
        M,
        C,
        K,
        wheel_dofs: Sequence[int | str],
        axle_offsets,
        axle_loads,
        dof_names: Sequence[str],
        aliases: Mapping[str, str] | None = None,
        name: str = "vehicle",
        elements: Sequence[HystereticElement] = (),
        contact_stiffness=None,
    ):
        M = finite_array("M", M, ndim=2)
        n = M.shape[0]
        if M.shape != (n, n) or n == 0:
            raise ValueError(f"M must be a non-empty square matrix, got shape {M.shape}")
        self.M = M
        self.C = finite_array("C", C, shape=(n, n))
        self.linear_K = finite_array("K", K, shape=(n, n))  #: K with every element linear
        if np.any(np.diag(M) <= 0):
            raise ValueError("M must have a positive diagonal (every DOF needs mass or inertia)")
        if np.linalg.cond(M) > 1e12:
            raise ValueError("M must be invertible (condition number below 1e12)")
        names = tuple(str(s) for s in dof_names)
        if len(names) != n or len(set(names)) != n:
            raise ValueError(f"dof_names must be {n} distinct names, got {names!r}")
        self.dof_names = names
        wheel_idx = []
        for w in wheel_dofs:
            if isinstance(w, str):
                if w not in names:
                    raise ValueError(f"wheel_dofs: unknown DOF name {w!r}; DOFs are {names}")
                wheel_idx.append(names.index(w))
            elif isinstance(w, (int, np.integer)) and not isinstance(w, bool) and 0 <= w < n:
                wheel_idx.append(int(w))
            else:
                raise ValueError(f"wheel_dofs entries must be DOF names or indices in [0, {n}), got {w!r}")
        if not wheel_idx or len(set(wheel_idx)) != len(wheel_idx):
            raise ValueError("wheel_dofs must name at least one DOF, each at most once")
        self.wheel_dofs = tuple(wheel_idx)
        n_axles = len(wheel_idx)
        self.axle_offsets = finite_array("axle_offsets", axle_offsets, shape=(n_axles,))
        for i, d in enumerate(self.axle_offsets):
            nonnegative(f"axle_offsets[{i}]", float(d), "m")
        self.axle_loads = finite_array("axle_loads", axle_loads, shape=(n_axles,))
        for i, g in enumerate(self.axle_loads):
            nonnegative(f"axle_loads[{i}]", float(g), "N")
        aliases = dict(aliases or {})
        for alias, target in aliases.items():
            if target not in names:
                raise ValueError(f"aliases: {alias!r} points to unknown DOF {target!r}")
        self.aliases = MappingProxyType(aliases)
        self.name = str(name)
        L = np.zeros((n, n_axles))
        L[list(self.wheel_dofs), np.arange(n_axles)] = 1.0
        L.setflags(write=False)
        self.L = L  #: (n, n_axles) position matrix L_v of Eq. 13
        self.elements = _check_elements(elements, n)  #: hysteretic elements (NV1)
        #: (n_axles,) the vehicle's own contact stiffness, N/m, or None
        self.contact_stiffness = None
        if contact_stiffness is not None:
            k = finite_array("contact_stiffness", contact_stiffness, shape=(n_axles,))
            if np.any(k <= 0):
                raise ValueError(f"contact_stiffness must be > 0 N/m for every axle, got {k}")
            self.contact_stiffness = k
        K_lin = self.linear_K
        if self.elements:
            K_lin = np.array(K_lin)
            for e in self.elements:
                bw = e.element
                K_lin -= (1.0 - bw.alpha) * bw.stiffness * np.outer(e.force_direction, e.deflection)
            K_lin.setflags(write=False)
        self.K = K_lin  #: (n, n) stiffness the solvers integrate: K_lin of (NV1)

    def with_elements(self, elements: Sequence[HystereticElement]) -> VehicleModel:
        """This vehicle with Bouc–Wen elements in place of some of its linear springs.

        Parameters
        ----------
        elements : sequence of HystereticElement
            DOF vectors of length ``n_dof``; this vehicle's K holds each element as a
            linear spring of stiffness ``element.stiffness``.

        Returns
        -------
        VehicleModel
            Named ``"<name> (hysteretic)"``, with ``K`` = K_lin of (NV1) and
            :attr:`linear_vehicle` = this vehicle.

        Raises
        ------
        ValueError
            For no elements, or an element whose DOF vectors do not have length ``n_dof``.
        """
        if isinstance(elements, HystereticElement):
            elements = (elements,)
        elements = tuple(elements)
        if not elements:
            raise ValueError("elements must list at least one HystereticElement")
        return self.replace(elements=self.elements + elements, name=self.name + " (hysteretic)")

    @property
    def linear_vehicle(self) -> VehicleModel:
        """The vehicle with every element a linear spring of its stiffness k_e (no elements)."""
        if not self.elements:
            return self
        name = self.name.removesuffix(" (hysteretic)")
        return self.replace(elements=(), name=name)

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom."""
        return self.M.shape[0]

    @property
    def n_axles(self) -> int:
        """Number of axles (wheels in contact)."""
        return len(self.wheel_dofs)

    @property
    def length(self) -> float:
        """Distance from the front to the rear axle, m."""
        return float(self.axle_offsets.max())

    def dof_index(self, name: str) -> int:
        """Index of a DOF given its name or an alias.

        Parameters
        ----------
        name : str
            A DOF name (``"Zc"``) or an alias (``"body_bounce"``).

        Returns
        -------
        int
            Its position in the DOF vector.

        Raises
        ------
        ValueError
            For an unknown name (the known names and aliases are listed).
        """
        name = self.aliases.get(name, name)
        try:
            return self.dof_names.index(name)
        except ValueError:
            known = list(self.dof_names) + list(self.aliases)
            raise ValueError(f"unknown vehicle DOF {name!r}; known: {known}") from None

    def frequencies(self) -> np.ndarray:
        """Undamped natural frequencies of the free vehicle (no contact springs).

        Returns
        -------
        (n_dof,) ndarray
            Hz, ascending; a free vehicle has rigid-body modes, returned as (near) 0.
        """

        lam = np.linalg.eigvals(np.linalg.solve(self.M, self.K))
        lam = np.sort(np.abs(lam.real))
        return np.sqrt(lam) / (2 * np.pi)

    def __repr__(self) -> str:
        els = ""
        if self.elements:
            els = ", elements=[" + ", ".join(f"{e.name}: α={e.element.alpha:g}" for e in self.elements) + "]"
        return (f"VehicleModel(name={self.name!r}, n_dof={self.n_dof}, n_axles={self.n_axles}, "
                f"dofs={self.dof_names}{els})")


def _check_elements(elements, n_dof: int) -> tuple[HystereticElement, ...]:
    if isinstance(elements, HystereticElement):
        elements = (elements,)
    try:
        elements = tuple(elements)
    except TypeError:
        raise ValueError(f"elements must be a sequence of HystereticElement, "
                         f"got {type(elements).__name__}") from None
    for i, e in enumerate(elements):
        if not isinstance(e, HystereticElement):
            raise ValueError(f"elements[{i}] must be a HystereticElement, got {type(e).__name__}")
        if e.deflection.shape != (n_dof,):
            raise ValueError(f"elements[{i}] ({e.name!r}): DOF vectors must have length "
                             f"{n_dof} (the vehicle's DOFs), got {e.deflection.size}")
    names = [e.name for e in elements]
    if len(set(names)) != len(names):
        raise ValueError(f"element names must be distinct, got {names}")
    return elements


@lru_cache(maxsize=None)
def _lambdified(model: str):
    """Lambdify M, C, K of one model once (cached); arguments ordered by parameter name."""
    d = derive_vehicle(model)
    args = [d.symbols[name] for name in VEHICLE_PARAMETER_NAMES]
    return sm.lambdify(args, (d.M, d.C, d.K), modules="numpy", cse=True)


def vehicle_model(
    model: str = "simplified",
    params: Mapping[str, float] | None = None,
    g: float | None = None,
    secondary=None,
    primary=None,
) -> VehicleModel:
    """The 10-DOF rail vehicle of the paper as a numeric :class:`VehicleModel`.

    Parameters
    ----------
    model : {"simplified", "conventional"}
        Vehicle variant, see :func:`vbi.derive_vehicle`.
    params : mapping, optional
        Values (SI) for M_c, J_c, l_c, K_sz, C_sz, M_t, J_t, l_t, K_pz, C_pz, M_w; missing
        keys take Table 1's values (``PAPER.group("vehicle")``). The mapping is not mutated.
    g : float, optional
        Gravitational acceleration, m/s² (default ``PAPER["g"]``, 9.81).
    secondary, primary : vbi.BoucWen, optional
        Make the two secondary (four primary) suspension springs Bouc–Wen elements; their
        stiffness is set to K_sz (K_pz). The result then has ``elements``
        (:meth:`VehicleModel.with_elements`, :mod:`vbi.vehicles.hysteretic`).

    Returns
    -------
    VehicleModel
        With ``axle_offsets = (0, 2 l_t, 2 l_c, 2 l_c + 2 l_t)`` (wheelset 1 leads) and every
        axle load ``G = (M_c + 2 M_t + 4 M_w) g / 4`` (Eq. 17).

    Raises
    ------
    ValueError
        For an unknown ``model`` or parameter name, a non-positive parameter or ``g``, or
        a ``secondary``/``primary`` that is not a :class:`vbi.BoucWen`.
    """
    if model not in MODELS:
        raise ValueError(f"model must be one of {MODELS}, got {model!r}")
    values = PAPER.group("vehicle")
    if params is not None:
        unknown = set(params) - set(VEHICLE_PARAMETER_NAMES)
        if unknown:
            raise ValueError(f"params: unknown vehicle parameter(s) {sorted(unknown)}; "
                             f"allowed: {VEHICLE_PARAMETER_NAMES}")
        values.update(params)
    args = [positive(name, values[name]) for name in VEHICLE_PARAMETER_NAMES]
    g = positive("g", PAPER["g"].value if g is None else g, "m/s^2")
    M, C, K = (np.array(m, dtype=float) for m in _lambdified(model)(*args))
    v = dict(zip(VEHICLE_PARAMETER_NAMES, args))
    lc, lt = v["l_c"], v["l_t"]
    G = (v["M_c"] + 2 * v["M_t"] + 4 * v["M_w"]) * g / 4
    vehicle = VehicleModel(
        M, C, K,
        wheel_dofs=("Zw1", "Zw2", "Zw3", "Zw4"),
        axle_offsets=(0.0, 2 * lt, 2 * lc, 2 * lc + 2 * lt),
        axle_loads=(G, G, G, G),
        dof_names=derive_vehicle(model).dofs,
        aliases=RAIL_VEHICLE_ALIASES,
        name=f"{model} rail vehicle",
    )
    if secondary is None and primary is None:
        return vehicle
    return vehicle.with_elements(rail_vehicle_elements(model, v, secondary, primary))
