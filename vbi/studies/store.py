"""The per-point store of a sweep: one netCDF file per point, written atomically.

Store format 3 (:data:`vbi.studies.grid.STORE_FORMAT`): each file is the point's own
Dataset, as :func:`vbi.sweep` assembles it (the statistics' ``to_dataset()`` means and
standard deviations with their units, long names, coordinates and provenance, the
point's scalar coordinates ``vehicle_speed``, ``duration``, ``n_steps``, ``time_step``),
with the attributes ``key``, ``point`` (the grid point, JSON) and ``store_format``.

A store holding points of this sweep in format 2 (records of arrays, before format 3) is
refused with a ValueError naming the files (:func:`check_no_legacy_points`): those points
cannot be turned into format-3 Datasets without their problems, and silently recomputing
them beside the old files would leave the store holding both.
"""

from __future__ import annotations

import os
import uuid
import warnings
from collections.abc import Sequence
from pathlib import Path

from .grid import STORE_FORMAT, canonical, to_json

__all__ = ["ENGINE", "LEGACY_STORE_FORMATS", "atomic_netcdf", "save_point", "load_point",
           "check_no_legacy_points"]

#: netCDF engine of :func:`vbi.save_sweep`, :func:`vbi.load_sweep` and the store (netCDF-4 / HDF5).
ENGINE = "h5netcdf"
#: Older store formats whose files :func:`check_no_legacy_points` looks for.
LEGACY_STORE_FORMATS = (2,)


def atomic_netcdf(ds, path: Path) -> None:
    """Write ``ds`` to ``path`` through a temporary file in the same folder (never half a file).

    Parameters
    ----------
    ds : xarray.Dataset
        What to write.
    path : pathlib.Path
        The netCDF file (engine :data:`ENGINE`).
    """
    tmp = path.with_name(f".{path.name}.{uuid.uuid4().hex[:8]}.tmp")
    try:
        ds.to_netcdf(tmp, engine=ENGINE)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def save_point(ds, path: Path, key: str, identity) -> None:
    """Store one finished point's Dataset (format 3), atomically; ``ds`` is not modified.

    Parameters
    ----------
    ds : xarray.Dataset
        The point's Dataset.
    path : pathlib.Path
        Its file in the store, ``<key>.nc``.
    key : str
        The point's key (:func:`vbi.studies.grid.point_key`).
    identity : mapping
        The grid point (labels of its values), recorded as JSON.
    """
    stored = ds.copy(deep=False)
    stored.attrs = {**ds.attrs, "key": key, "point": to_json(canonical(dict(identity))),
                    "store_format": STORE_FORMAT}
    atomic_netcdf(stored, path)


def load_point(xr, path: Path, key: str, outputs: Sequence[str]):
    """A stored point's Dataset (fully loaded, file closed, store attributes removed), or
    None (with a warning) when the file is unreadable or not this point's: it is recomputed.

    Parameters
    ----------
    xr : module
        xarray.
    path : pathlib.Path
        The point's file.
    key : str
        The key it must carry.
    outputs : sequence of str
        The outputs it must hold (``<output>_mean`` and ``<output>_std``).

    Returns
    -------
    xarray.Dataset or None
    """
    try:
        with xr.open_dataset(path, engine=ENGINE) as ds:
            ds = ds.load()
        if ds.attrs.get("key") != key:
            raise ValueError("key mismatch")
        if int(ds.attrs.get("store_format", 0)) != STORE_FORMAT:
            raise ValueError(f"store format {ds.attrs.get('store_format')}, not {STORE_FORMAT}")
        missing = [f"{o}_{k}" for o in outputs for k in ("mean", "std") if f"{o}_{k}" not in ds]
        if missing:
            raise ValueError(f"variables {missing} missing")
    except Exception as exc:  # noqa: BLE001 - an unreadable point file is recomputed
        warnings.warn(f"store file {path} is unreadable ({exc}); the point is recomputed", stacklevel=3)
        return None
    for name in ("key", "point", "store_format"):
        ds.attrs.pop(name, None)
    ds.encoding = {}
    for var in ds.variables.values():  # what netCDF decoding put in the encodings: not the point's
        var.encoding = {}
    return ds


def check_no_legacy_points(store: Path, legacy_keys: Sequence[Sequence[str]]) -> None:
    """Refuse a store that holds points of this sweep in an older format.

    Parameters
    ----------
    store : pathlib.Path
        The store directory.
    legacy_keys : sequence of sequence of str
        Per format of :data:`LEGACY_STORE_FORMATS`, the keys this sweep's points had in it.

    Raises
    ------
    ValueError
        Naming the format, how many points and the first file, with what to do.
    """
    for fmt, keys in zip(LEGACY_STORE_FORMATS, legacy_keys):
        found = [store / f"{k}.nc" for k in keys if (store / f"{k}.nc").exists()]
        if found:
            raise ValueError(
                f"store={str(store)!r} holds {len(found)} point(s) of this sweep in store format {fmt} "
                f"(e.g. {found[0].name}), written by an older vbi; this vbi stores format "
                f"{STORE_FORMAT} (each point's Dataset) and does not read format {fmt}: pass a new "
                f"store directory, or delete those files to recompute the points")
