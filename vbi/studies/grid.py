"""The grid of a sweep, and the stable labels and keys of its points."""

from __future__ import annotations

import hashlib
import itertools
import json
import numbers
from collections.abc import Mapping, Sequence

import numpy as np

__all__ = ["SweepGrid", "point_key", "label_of", "canonical", "build_label", "to_json", "describe",
           "STORE_FORMAT", "RESERVED_NAMES"]

#: Version of the per-point store files: 3 keeps each point's own Dataset (the
#: statistics' ``to_dataset()``), 2 (before it) kept records of arrays and attributes.
STORE_FORMAT = 3
#: Names a grid axis may not take (they are the Dataset's own dimensions and coordinates).
RESERVED_NAMES = {"time", "axle", "car", "point", "vehicle_speed", "duration", "n_steps", "time_step",
                  "spectrum_repr", "front_axle_position"}


def label_of(value) -> str:
    """A stable text label for a non-scalar grid value: its ``name`` or its repr."""
    name = getattr(value, "name", None)
    if isinstance(name, str) and name:
        return name
    if callable(value) and hasattr(value, "__qualname__"):
        return f"{getattr(value, '__module__', '')}.{value.__qualname__}"
    text = repr(value)
    if " at 0x" in text:
        raise ValueError(f"grid value {text} has no stable label: give it a `name` attribute, a repr "
                         f"without a memory address, or pass the axis as a mapping label → value")
    return text


def canonical(value):
    """A JSON-able description of a value: equal values give equal descriptions."""
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, numbers.Integral):
        return int(value)
    if isinstance(value, numbers.Real):
        return float(value)
    if isinstance(value, Mapping):
        return {str(k): canonical(v) for k, v in sorted(value.items(), key=lambda kv: str(kv[0]))}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [canonical(v) for v in value]
    return {"object": f"{type(value).__module__}.{type(value).__qualname__}", "label": label_of(value)}


def build_label(build) -> str:
    try:
        return label_of(build)
    except ValueError:
        return f"{type(build).__module__}.{type(build).__qualname__}"


def to_json(value) -> str:
    return json.dumps(value, sort_keys=True, separators=(",", ":"), ensure_ascii=False)


def point_key(point: Mapping, method: str, outputs: Sequence[str], options: Mapping, *,
              store_format: int = STORE_FORMAT) -> str:
    """Stable hash naming a grid point in a store: its parameters (numbers, strings, or the
    labels of objects), the method, the outputs and the method's options (defaults filled
    in). Labels must identify their values.

    The ``build`` function is not part of the key: use a new store when it changes.

    Parameters
    ----------
    point : mapping
        The grid point's parameters.
    method : str
        The analysis (``"etdm"``, ``"pem"``, ``"mcs"``).
    outputs : sequence of str
        Output names.
    options : mapping
        The method's options, defaults filled in.
    store_format : int
        The store format the key is for (default :data:`STORE_FORMAT`; an older one finds
        the files an older release wrote for the same point).

    Returns
    -------
    str
        24 hexadecimal digits.
    """

    payload = {"format": int(store_format), "point": canonical(dict(point)), "method": method,
               "outputs": list(outputs), "options": canonical(dict(options))}
    return hashlib.sha256(to_json(payload).encode()).hexdigest()[:24]


def describe(identity: Mapping) -> str:
    return "grid point {" + ", ".join(f"{k}={v!r}" for k, v in identity.items()) + "}"


class SweepGrid:
    """Points of a sweep, and how they map onto Dataset dimensions."""

    def __init__(self, grid):
        if isinstance(grid, Mapping):
            self._product(grid)
        elif isinstance(grid, Sequence) and not isinstance(grid, (str, bytes)):
            self._explicit(grid)
        else:
            raise ValueError("grid must be a mapping name → values (the full product) or a list of "
                             f"point dicts, got {type(grid).__name__}")

    @staticmethod
    def _check_name(name):
        if not isinstance(name, str) or not name.isidentifier():
            raise ValueError(f"grid names must be identifiers (build's keyword arguments), got {name!r}")
        if name in RESERVED_NAMES:
            raise ValueError(f"grid name {name!r} is reserved; reserved: {sorted(RESERVED_NAMES)}")

    @staticmethod
    def _coordinate(name, values, labels=None):
        """Coordinate values of an axis: numbers, strings, or labels of objects."""
        if labels is not None:
            coord = list(labels)
        elif all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in values):
            ints = all(isinstance(v, numbers.Integral) for v in values)
            coord = np.array(values, dtype=np.int64 if ints else np.float64)
            if not np.all(np.isfinite(coord)):
                raise ValueError(f"grid[{name!r}] must hold finite numbers")
            return coord
        elif all(isinstance(v, str) for v in values):
            coord = list(values)
        else:
            coord = [v if isinstance(v, str) else label_of(v) for v in values]
        if not all(isinstance(c, (str, numbers.Real)) for c in coord):
            raise ValueError(f"grid[{name!r}]: labels must be strings or numbers")
        if all(isinstance(c, str) for c in coord):
            return np.array(coord, dtype=str)
        return np.array(coord)

    def _product(self, grid):
        if not grid:
            raise ValueError("grid is empty: give at least one axis, e.g. {'speed': [20.0, 30.0]}")
        self.kind = "product"
        self.dims, self.coords, values = [], {}, []
        for name, axis in grid.items():
            self._check_name(name)
            if isinstance(axis, Mapping):
                labels, vals = list(axis.keys()), list(axis.values())
            elif isinstance(axis, (str, bytes)) or not hasattr(axis, "__iter__"):
                raise ValueError(f"grid[{name!r}] must be a sequence of values or a mapping label → value, "
                                 f"got {axis!r}")
            else:
                labels, vals = None, list(axis)
            if not vals:
                raise ValueError(f"grid[{name!r}] is empty: the grid has no points")
            coord = self._coordinate(name, vals, labels)
            if len(set(coord.tolist())) != len(coord):
                raise ValueError(f"grid[{name!r}] has repeated values or labels: {coord.tolist()}")
            self.dims.append(name)
            self.coords[name] = coord
            values.append(vals)
        self.shape = tuple(len(v) for v in values)
        self.points = [dict(zip(self.dims, combo)) for combo in itertools.product(*values)]
        labels = [self.coords[d].tolist() for d in self.dims]
        self.identities = [dict(zip(self.dims, combo)) for combo in itertools.product(*labels)]

    def _explicit(self, points):
        if len(points) == 0:
            raise ValueError("grid is empty: give at least one point")
        self.kind = "points"
        for i, p in enumerate(points):
            if not isinstance(p, Mapping) or not p:
                raise ValueError(f"grid[{i}] must be a non-empty dict of build's keyword arguments, "
                                 f"got {p!r}")
        names = list(points[0])
        for i, p in enumerate(points):
            if set(p) != set(names):
                raise ValueError(f"every grid point must have the same names {names}; "
                                 f"grid[{i}] has {list(p)}")
        for name in names:
            self._check_name(name)
        self.dims = ["point"]
        self.shape = (len(points),)
        self.points = [{k: p[k] for k in names} for p in points]
        self.coords = {"point": np.arange(len(points), dtype=np.int64)}
        self.point_coords = {name: self._coordinate(name, [p[name] for p in self.points]) for name in names}
        self.identities = [{name: self.point_coords[name][i].item() for name in names}
                           for i in range(len(points))]
        seen = {}
        for i, ident in enumerate(self.identities):
            c = to_json(canonical(ident))
            if c in seen:
                raise ValueError(f"grid[{seen[c]}] and grid[{i}] are the same point")
            seen[c] = i


