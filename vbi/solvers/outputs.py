"""Names of the responses that :func:`vbi.simulate`, :func:`vbi.etdm` and
:func:`vbi.monte_carlo` can return.

* a vehicle DOF by name (``"Zc"``, ``"Zw1"``, ``"z"`` …) or alias (``"body_bounce"`` for
  ``Zc``, ``"body_pitch"`` for ``beta_c``), with ``"_vel"`` or ``"_acc"`` appended for
  velocity or acceleration: m, m/s, m/s² (rad, rad/s, rad/s² for rotations);
* a named deck point of the bridge (:meth:`vbi.Bridge.named_points`: ``"bridge_midspan"``
  on every bridge, ``"span1_midspan"``, ``"span2_midspan"`` … on a
  :class:`vbi.MultiSpanBeam`) or ``"bridge@X"`` (deflection at X metres), with the same
  suffixes: m, upward positive;
* the internal forces there, ``"bridge@X_moment"`` / ``"bridge_midspan_moment"`` (bending
  moment M = EI·w″, N·m, sagging positive) and ``"_shear"`` (V = dM/dx = EI·w‴, N), from
  each element's Hermite interpolation of the solution, at a node the mean of the two
  adjacent elements (:meth:`vbi.Bridge.modal_values`); the part due to the vehicles'
  weight is included the way deflections include it;
* ``"contact_force"``: the dynamic wheel–deck forces F_i, N, positive in compression,
  one column per axle;
* with a track (:class:`vbi.Problem` ``track=``): ``"rail@X"`` (rail deflection at X m,
  negative on the approach), ``"sleeper@X"`` (the sleeper nearest to X),
  ``"ballast@X"`` (its ballast mass; on a ballasted deck the deck under that sleeper,
  which the ballast rides with), with the same suffixes; ``"contact_force"`` is then
  the wheel–rail force;
* ``"wheel_unloading"``: the wheel unloading ratio ``−F_i/G_i`` per axle (dimensionless;
  1 means the wheel has lost all its static load; EN 14363 and many codes limit it to
  0.6), one column per axle.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from types import MappingProxyType

from .output_spec import OutputSpec
from .track_structure import parse_track_output

__all__ = ["OutputSpec", "parse_outputs", "parse_output", "default_outputs", "output_names", "split_suffix",
           "OUTPUT_SUFFIXES",
           "OutputLabel", "OUTPUT_LABELS", "output_label", "output_attributes"]

#: Suffixes of an output name and the time derivative each asks for.
OUTPUT_SUFFIXES = MappingProxyType({"": 0, "_vel": 1, "_acc": 2})


def split_suffix(name: str) -> tuple[str, int]:
    """``(base, order)`` of an output name: ``"Zc_acc"`` → ``("Zc", 2)``."""
    for suffix in ("_vel", "_acc"):
        if name.endswith(suffix):
            return name[: -len(suffix)], OUTPUT_SUFFIXES[suffix]
    return name, 0


def parse_output(problem, name: str) -> OutputSpec:
    """Interpret one output name for ``problem``; ValueError lists what is allowed."""
    if not isinstance(name, str):
        raise ValueError(f"output names must be strings, got {name!r}")
    if name == "contact_force":
        return OutputSpec(name, "contact")
    if name == "wheel_unloading":
        if problem.vehicle.axle_loads.min() <= 0:
            raise ValueError("output 'wheel_unloading' needs every axle load G_i > 0")
        return OutputSpec(name, "unloading")
    base, order = split_suffix(name)
    quantity = "deflection"
    for force in INTERNAL_FORCES:
        if order == 0 and base.endswith("_" + force):
            base, quantity = base[: -len(force) - 1], force
    points = problem.bridge.named_points()
    if base in points:
        return OutputSpec(name, "bridge", order, x=float(points[base]),
                          quantity=_check_quantity(problem, name, quantity))
    if quantity == "deflection":
        track_spec = parse_track_output(problem, name, base, order)
        if track_spec is not None:  # "rail@X", "sleeper@X", "ballast@X"
            return track_spec
    if base.startswith("bridge@"):
        try:
            x = float(base[len("bridge@"):])
        except ValueError:
            x = float("nan")
        if not 0 <= x <= problem.bridge.length:
            raise ValueError(f"output {name!r}: bridge position must be a number in "
                             f"[0, {problem.bridge.length:g}] m")
        return OutputSpec(name, "bridge", order, x=x, quantity=_check_quantity(problem, name, quantity))
    vehicle = problem.vehicle
    if base in vehicle.dof_names or base in vehicle.aliases:
        return OutputSpec(name, "vehicle", order, index=vehicle.dof_index(base))
    allowed = sorted(set(vehicle.dof_names) | set(vehicle.aliases))
    named = ", ".join(repr(p) for p in points)
    on_track = ", 'rail@X', 'sleeper@X', 'ballast@X'" if getattr(problem, "track", None) else ""
    raise ValueError(
        f"unknown output {name!r}; allowed: 'contact_force', 'wheel_unloading', a bridge point ({named}), "
        f"'bridge@X' (X in m){on_track}, or a vehicle DOF {allowed}, each optionally with '_vel' or '_acc'")


#: Internal forces a deck point offers as outputs (``"bridge@X_moment"``, ``"…_shear"``).
INTERNAL_FORCES = ("moment", "shear")


def _check_quantity(problem, name: str, quantity: str) -> str:
    offered = getattr(problem.bridge, "quantities", ("deflection",))
    if quantity not in offered:
        raise ValueError(f"output {name!r}: this bridge ({type(problem.bridge).__name__}) gives no "
                         f"{quantity}; it offers {list(offered)} (a vbi.ModalBridge needs quantity_shapes)")
    return quantity


def parse_outputs(problem, names: Iterable[str] | None) -> tuple[OutputSpec, ...]:
    """Interpret several output names.

    Parameters
    ----------
    problem : Problem
        The problem the names refer to.
    names : iterable of str or None
        Output names; None: :func:`default_outputs`.

    Returns
    -------
    tuple of OutputSpec

    Raises
    ------
    ValueError
        For an unknown name (what is allowed is listed) or no names at all.
    """
    if names is None:
        names = default_outputs(problem)
    elif isinstance(names, str):
        names = (names,)
    specs = tuple(parse_output(problem, n) for n in names)
    if not specs:
        raise ValueError("outputs must name at least one response")
    seen = set()
    unique = []
    for s in specs:
        if s.name not in seen:
            seen.add(s.name)
            unique.append(s)
    return tuple(unique)


def output_names(problem) -> tuple[str, ...]:
    """Every output name ``problem`` accepts, in a fixed order (``"bridge@X"`` aside).

    The contact forces and (with static axle loads) the wheel unloading; each named deck
    point (:meth:`vbi.Bridge.named_points`), each vehicle alias and each vehicle DOF, each
    with its ``"_vel"`` and ``"_acc"`` variants. ``"bridge@X"`` (X in metres on the deck)
    is accepted too but cannot be listed.
    """
    vehicle = problem.vehicle
    names = ["contact_force"]
    if vehicle.axle_loads.min() > 0:
        names.append("wheel_unloading")
    bases = [*problem.bridge.named_points(), *vehicle.aliases, *vehicle.dof_names]
    names += [base + suffix for base in bases for suffix in OUTPUT_SUFFIXES]
    return tuple(names)


def default_outputs(problem) -> tuple[str, ...]:
    """The outputs computed when none are requested.

    Parameters
    ----------
    problem : Problem
        The problem (its vehicle's aliases and DOFs).

    Returns
    -------
    tuple of str
        Mid-span deflection and acceleration, contact forces, the aliases and every DOF,
        each with its acceleration.

    Examples
    --------
    >>> vbi.solvers.default_outputs(vbi.paper_problem())[:4]
    ('bridge_midspan', 'bridge_midspan_acc', 'contact_force', 'body_bounce')
    """
    vehicle = problem.vehicle
    names = ["bridge_midspan", "bridge_midspan_acc", "contact_force"]
    for alias in vehicle.aliases:
        names += [alias, alias + "_acc"]
    for dof in vehicle.dof_names:
        names += [dof, dof + "_acc"]
    return tuple(names)


# ---------------------------------------------------------------- units and labels
# The one registry of what an output means (SI units, CF attributes) and how it is shown
# (title, display unit, scale): used by results, sweeps, plots and the command line.
@dataclass(frozen=True)
class OutputLabel:
    """How an output is shown: a title, the display unit and the factor from SI to it."""

    title: str
    unit: str
    scale: float  # multiply SI values by this for display


#: Display name, unit and scale of the standard outputs.
OUTPUT_LABELS = {
    "bridge_midspan": OutputLabel("Mid-span deflection", "mm", 1e3),
    "bridge_midspan_acc": OutputLabel("Mid-span acceleration", "m/s²", 1.0),
    "body_bounce": OutputLabel("Car-body vertical displacement", "mm", 1e3),
    "body_bounce_acc": OutputLabel("Car-body vertical acceleration", "m/s²", 1.0),
    "body_pitch": OutputLabel("Car-body angular displacement", "mrad", 1e3),
    "body_pitch_acc": OutputLabel("Car-body angular acceleration", "rad/s²", 1.0),
    "contact_force": OutputLabel("Contact force", "kN", 1e-3),
}


def output_label(name: str) -> OutputLabel:
    """Display name, unit and scale of an output (SI and unscaled if unknown)."""
    return OUTPUT_LABELS.get(name, OutputLabel(name, "SI", 1.0))


_ORDER_UNITS = {0: "", 1: " s-1", 2: " s-2"}


def output_attributes(name: str) -> dict:
    """CF-style ``units`` and a ``long_name`` of an output (values in SI).

    Vehicle DOFs whose names start with ``beta``, ``theta`` or ``phi`` (and ``body_pitch``)
    are rotations (rad); other vehicle DOFs are translations (m).
    """
    if name == "contact_force":
        return {"units": "N", "long_name": "wheel-deck contact force (positive in compression)"}
    if name == "wheel_unloading":
        return {"units": "1", "long_name": "wheel unloading ratio -F/G"}
    for force, unit, what in (("moment", "N m", "bending moment (sagging positive)"),
                              ("shear", "N", "shear force V = dM/dx")):
        if name.endswith("_" + force) and (name.startswith("bridge@") or "midspan" in name):
            point = name[: -len(force) - 1]
            where = f"x = {point[7:]} m" if point.startswith("bridge@") else point.replace("_", " ")
            return {"units": unit, "long_name": f"deck {what} at {where}"}
    base, order = split_suffix(name)
    rotation = base == "body_pitch" or base.lower().startswith(("beta", "theta", "phi"))
    quantity = {0: "rotation" if rotation else "displacement",
                1: "angular velocity" if rotation else "velocity",
                2: "angular acceleration" if rotation else "acceleration"}[order]
    if base == "bridge_midspan" or base.startswith("bridge@"):
        where = "mid-span" if base == "bridge_midspan" else f"x = {base[7:]} m"
        what = f"deck {'deflection' if order == 0 else quantity} at {where} (upward positive)"
    elif base == "body_bounce":
        what = f"car-body vertical {quantity}"
    elif base == "body_pitch":
        what = f"car-body pitch {quantity}"
    else:
        what = f"vehicle DOF {base}: {quantity}"
    return {"units": ("rad" if rotation else "m") + _ORDER_UNITS[order], "long_name": what}
