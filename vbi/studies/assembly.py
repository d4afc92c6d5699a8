"""Assembly of a sweep's per-point Datasets into one labelled xarray Dataset (``xr.concat``
along the grid's dimensions, after each point is put on the common time axis)."""

from __future__ import annotations

import numbers

import numpy as np

from ..solvers.outputs import output_attributes
from .grid import SweepGrid, build_label, canonical, to_json

__all__ = ["assemble", "TIME_AXES"]

_TIME_AXIS_TEXT = {
    "instants": "common time axis from the start of each crossing, the union of the points' instants "
                "j*dt; NaN after a crossing ends or where a point has no instant",
    "resample": "common time axis from the start of each crossing at the finest dt of the points; "
                "points with a coarser dt are linearly interpolated between their instants (see "
                "coordinate time_step); NaN after a crossing ends",
}

#: Time axes of a sweep Dataset (:func:`vbi.sweep`'s ``time_axis``).
TIME_AXES = ("auto", "union", "resample")


def _time_axis(points, time_axis: str):
    """The common time axis and, per point, how its instants map onto it.

    Returns ``(t_axis, placement)`` with ``placement[p]`` either an index array (the
    point's instants are instants of the axis, to 1 ns) or None (the point is interpolated).
    """
    times = [np.asarray(p["time"].values, dtype=np.float64) for p in points]
    dts = np.array([float(p["time_step"]) for p in points])
    same_dt = np.all(np.abs(dts - dts[0]) <= 1e-12 * dts[0])
    if time_axis == "union" or (time_axis == "auto" and same_dt):
        # the union of every point's instants (1 ns resolution)
        flat = np.concatenate(times)
        ns = np.round(flat * 1e9).astype(np.int64)
        unique_ns, first = np.unique(ns, return_index=True)
        where = [np.searchsorted(unique_ns, np.round(t * 1e9).astype(np.int64)) for t in times]
        return flat[first], where
    # one grid at the finest step to the longest crossing; coarser points are interpolated
    dt = float(dts.min())
    end = max(t[-1] for t in times)
    t_axis = dt * np.arange(int(np.floor(end / dt * (1 + 1e-12))) + 1)
    placement = [np.arange(t.size) if abs(d - dt) <= 1e-12 * dt else None for t, d in zip(times, dts)]
    return t_axis, placement


def _peaks(point, outputs, n_sigma):
    """The peaks over time of one point's statistics, at its own instants."""
    peaks = {}
    for name in outputs:
        mean, std = point.variables[f"{name}_mean"], point.variables[f"{name}_std"]
        if std.dims[0] != "time":
            std, mean = std.transpose("time", ...), mean.transpose("time", ...)
        mu, sd = mean.values, std.values
        edims = std.dims[1:]
        what = output_attributes(name)["long_name"]
        u = std.attrs["units"]
        peaks[f"{name}_peak_std"] = (edims, sd.max(axis=0), {
            "units": u, "long_name": f"peak over time of the standard deviation of {what}"})
        peaks[f"{name}_peak_mean"] = (edims, np.abs(mu).max(axis=0), {
            "units": u, "long_name": f"peak over time of |mean| of {what}"})
        peaks[f"{name}_peak"] = (edims, (np.abs(mu) + n_sigma * sd).max(axis=0), {
            "units": u, "long_name": f"peak over time of |mean| + {n_sigma:g} std of {what}"})
    return peaks


def _on_common_axes(xr, point, variables, where, t_axis, axle):
    """One point's Dataset on the sweep's ``time`` (and ``axle``) axis: at its instants
    (relabelled by the axis's values, within 1 ns) or linearly interpolated between them;
    NaN where it has no value. ``variables``: name → (dims, values, attrs) of the point.
    The values at its instants are its own, bit for bit; its variables' attributes and
    its scalar coordinates are kept."""
    rec_t = point["time"].values
    if where is None:
        where = np.flatnonzero(t_axis <= rec_t[-1] * (1 + 1e-12))
        interpolate = True
    else:
        interpolate = False
    data = {}
    for name, (var_dims, values, attrs) in variables.items():
        dims = ("time",) * ("time" in var_dims) + ("axle",) * ("axle" in var_dims)
        values = np.transpose(values, [var_dims.index(d) for d in dims])
        if "axle" in dims:  # a point with fewer axles: NaN on the others
            padded = np.full(values.shape[:-1] + (axle.size,), np.nan)
            padded[..., :values.shape[-1]] = values
            values = padded
        if "time" in dims:
            placed = np.full((t_axis.size,) + values.shape[1:], np.nan)
            if interpolate:
                flat = values.reshape(rec_t.size, -1)
                new_t = t_axis[where]
                placed[where] = np.stack([np.interp(new_t, rec_t, flat[:, j]) for j in range(flat.shape[1])],
                                         axis=1).reshape((where.size,) + values.shape[1:])
            else:
                placed[where] = values
            values = placed
        data[name] = (dims, values, dict(attrs))
    coords = {"time": ("time", t_axis, dict(point["time"].attrs))}
    if axle is not None:
        attrs = dict(point["axle"].attrs) if "axle" in point.coords else {"long_name": "axle (1 leads)"}
        coords["axle"] = ("axle", axle, attrs)
    for name in point.coords:
        c = point.variables[name]
        if c.ndim == 0:
            coords[name] = ((), c.values, dict(c.attrs))
    return xr.Dataset(data, coords=coords)


def _concat(xr, blocks, dims, shape):
    """The points' Datasets (in grid order) concatenated along the grid's dimensions."""
    if len(dims) > 1:
        size = len(blocks) // shape[0]
        blocks = [_concat(xr, blocks[i * size:(i + 1) * size], dims[1:], shape[1:]) for i in range(shape[0])]
    return xr.concat(blocks, dim=dims[0], data_vars="all", coords="all", compat="equals", join="exact",
                     combine_attrs="drop_conflicts")


def _car_coordinate(points, gdims, shape, n_axle):
    """The ``car`` of every axle: one coordinate along ``axle`` when the points agree,
    else a per-point one (0 where a point has no such axle); None without trains."""
    cars = [p["car"].values if "car" in p.coords else None for p in points]
    if all(c is None for c in cars):
        return None
    attrs = {"long_name": "car of the axle (1 first)"}
    if all(c is not None and c.shape == cars[0].shape and np.array_equal(c, cars[0]) for c in cars):
        return ("axle", np.pad(cars[0], (0, n_axle - cars[0].size)), attrs)
    table = np.zeros((len(points), n_axle), dtype=np.int64)
    for i, c in enumerate(cars):
        if c is not None:
            table[i, :c.size] = c
    return (gdims + ("axle",), table.reshape(shape + (n_axle,)),
            {"long_name": "car of the axle (1 first; 0: the point has no such axle or no cars)"})


def _problem_attributes(points, gdims, shape):
    """The problems' inputs: a Dataset attribute each when every point has the same value,
    else ``"varies: see coordinate problem_<name>"`` and a per-point coordinate (JSON)."""
    import json

    described = [json.loads(p.attrs.get("provenance", "{}")) for p in points]
    keys = sorted(set().union(*described)) if described else []
    attrs, coords = {}, {}
    for key in keys:
        if key in ("speed", "dt", "duration"):  # per-point coordinates already
            continue
        values = [to_json(d.get(key)) for d in described]
        name = f"problem_{key}"
        if len(set(values)) == 1:
            value = described[0].get(key)
            attrs[name] = value if isinstance(value, (str, int, float)) and not isinstance(value, bool) \
                else values[0]
        else:
            attrs[name] = f"varies: see coordinate {name}"
            coords[name] = (gdims, np.array(values, dtype=str).reshape(shape),
                            {"long_name": f"problem {key} (JSON)"})
    return attrs, coords


def assemble(xr, grid: SweepGrid, points, method, outputs, options, n_sigma, build, units,
             time_axis: str = "auto"):
    """The sweep's per-point Datasets as one labelled Dataset (see :mod:`vbi.studies.sweeps`).

    Each point's Dataset (:func:`vbi.studies.points.point_dataset`) is put on the common
    ``time`` axis (at its instants, or interpolated), given its peaks over time, and the
    points are concatenated along the grid's dimensions (``xr.concat``, exact joins): its
    values, variables' attributes (where the points agree) and scalar coordinates (per-point
    coordinates then) are the points' own; the Dataset's attributes are the sweep's.

    Parameters
    ----------
    xr : module
        xarray.
    grid : SweepGrid
        The grid.
    points : sequence of xarray.Dataset
        The points' Datasets, in the grid's order; not modified.
    method : str
        The analysis ("etdm", "pem", "mcs").
    outputs : sequence of str
        The outputs.
    options : mapping
        The analysis's options under their stored names.
    n_sigma : float
        k of the ``<output>_peak`` variables.
    build : callable
        The build, for its label.
    units : mapping name → str
        ``units`` of the grid coordinates.
    time_axis : {"auto", "union", "resample"}
        "auto" (the points' common instants when every point has the same Δt, else
        "resample"), "union" (the union of every point's instants j·Δt, NaN where a point
        has none) or "resample" (one grid at the finest Δt; coarser points linearly
        interpolated between their instants).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    ValueError
        A grid name that collides with a result variable.
    """
    from .._version import __version__

    t_axis, where = _time_axis(points, time_axis)
    n_axle = max((p.sizes.get("axle", 0) for p in points), default=0)
    axle = np.arange(1, n_axle + 1, dtype=np.int64) if n_axle else None
    shape = grid.shape
    gdims = tuple(grid.dims)
    names = [f"{name}_{kind}" for name in outputs
             for kind in ("mean", "std", "peak_std", "peak_mean", "peak")]
    for name in names:
        if name in grid.dims or (grid.kind == "points" and name in grid.point_coords):
            raise ValueError(f"grid name {name!r} collides with a result variable")
    blocks = []
    for point, w in zip(points, where):
        variables = {n: (v.dims, v.values, v.attrs) for n, v in point.variables.items() if n in names}
        variables |= _peaks(point, outputs, n_sigma)
        blocks.append(_on_common_axes(xr, point, {n: variables[n] for n in names}, w, t_axis, axle))
    ds = _concat(xr, blocks, gdims, shape)
    coords = {}
    for d in grid.dims:
        coords[d] = (d, grid.coords[d], {"units": units[d]} if d in units else {})
    if grid.kind == "points":
        for name, c in grid.point_coords.items():
            coords[name] = ("point", c, {"units": units[name]} if name in units else {})
    car = _car_coordinate(points, gdims, shape, n_axle)
    if car is not None:
        coords["car"] = car
    approach = np.array([p.attrs.get("approach", np.nan) for p in points], dtype=np.float64)
    speed = ds["vehicle_speed"].values.reshape(-1)
    position = speed[:, None] * t_axis[None, :] - approach[:, None]
    coords["front_axle_position"] = (gdims + ("time",), position.reshape(shape + (t_axis.size,)),
                                     {"units": "m", "long_name": "position of the front axle "
                                      "(0: the bridge entrance), vehicle_speed * time - approach"})
    problem_attrs, problem_coords = _problem_attributes(points, gdims, shape)
    coords |= problem_coords
    spectra = [str(p.attrs["spectrum"]) for p in points]
    dts = sorted({float(p["time_step"]) for p in points})
    if len(set(spectra)) > 1:
        coords["spectrum_repr"] = (gdims, np.array(spectra, dtype=str).reshape(shape),
                                   {"long_name": "irregularity spectrum"})
    attrs = {
        "title": f"vbi sweep ({method})",
        "vbi_version": __version__,
        "method": method,
        "outputs": to_json(list(outputs)),
        "options": to_json(canonical(options)),
        "n_sigma": float(n_sigma),
        "dt": dts[0] if len(dts) == 1 else "varies: see coordinate time_step",
        "spectrum": spectra[0] if len(set(spectra)) == 1 else "varies: see coordinate spectrum_repr",
        "grid": grid.kind,
        "build": build_label(build),
        "time_axis": _TIME_AXIS_TEXT["resample" if any(w is None for w in where) else "instants"],
    }
    attrs |= problem_attrs
    if method == "mcs":
        seed = options.get("seed")
        attrs["seed"] = int(seed) if isinstance(seed, numbers.Integral) else str(seed)
        attrs["n_samples"] = int(options["n_samples"])
    ds = ds.assign_coords(coords)
    ds.attrs = attrs
    return ds
