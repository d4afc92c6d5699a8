"""The Dataset of one sweep point: what :func:`vbi.sweep` stores and assembles.

It is the statistics' own :meth:`vbi.Statistics.to_dataset` (the single source of the
variables' names, units, CF long names, deck positions, the ``time``, ``axle`` and
``car`` coordinates and the analysis's provenance), narrowed to the sweep's
``<output>_mean`` and ``<output>_std``, with

* scalar coordinates ``vehicle_speed`` (m/s), ``duration`` (s), ``n_steps`` and
  ``time_step`` (s), which become per-point coordinates when the points are assembled;
* attributes ``spectrum`` (its repr), ``resolved_dt`` (s, the largest Δt that resolves
  the irregularity band at this speed) and ``provenance`` (every input of the problem,
  :meth:`vbi.Problem.provenance`, as JSON).
"""

from __future__ import annotations

from collections.abc import Sequence

from ..track.spectra import band_max
from .grid import canonical, to_json

__all__ = ["point_dataset", "POINT_COORDINATES"]

#: The scalar coordinates of a point's Dataset: name → (attribute of the problem, attrs).
POINT_COORDINATES = {
    "vehicle_speed": ("speed", {"units": "m s-1", "long_name": "vehicle speed"}),
    "duration": ("duration", {"units": "s", "long_name": "duration of the crossing"}),
    "n_steps": ("n_steps", {"long_name": "time steps of the crossing"}),
    "time_step": ("dt", {"units": "s", "long_name": "time step"}),
}


def point_dataset(stats, problem, spectrum, outputs: Sequence[str]):
    """The Dataset of one sweep point (see the module docstring); nothing passed is modified.

    Parameters
    ----------
    stats : vbi.Statistics
        The point's statistics (ETDM, PEM or Monte Carlo), holding every output.
    problem : vbi.Problem
        The point's problem.
    spectrum : object
        The irregularity spectrum analysed (a spectrum object, as resolved by
        :func:`vbi.track.registry.as_spectrum`).
    outputs : sequence of str
        The sweep's outputs.

    Returns
    -------
    xarray.Dataset
        Variables ``<output>_mean`` and ``<output>_std`` over ``time`` (s) and, per axle,
        ``axle``.

    Raises
    ------
    ImportError
        Without xarray (the optional extra ``vbi[studies]``).
    """
    names = [f"{o}_{k}" for o in outputs for k in ("mean", "std")]
    coords = {}
    for name, (attribute, attrs) in POINT_COORDINATES.items():
        value = getattr(problem, attribute)
        coords[name] = ((), int(value) if name == "n_steps" else float(value), dict(attrs))
    ds = stats.to_dataset()[names].assign_coords(coords)
    ds.attrs = {**ds.attrs, "spectrum": repr(spectrum),
                "resolved_dt": float(problem.resolved_dt(band_max(spectrum))),
                "provenance": to_json(canonical(problem.provenance()))}
    return ds
