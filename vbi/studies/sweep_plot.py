"""One point of a sweep Dataset drawn as :meth:`vbi.Statistics.plot` draws statistics: the
mean and the band mean ± k·std over the crossing, in the paper's style."""

from __future__ import annotations

import numpy as np

from ..solvers.plot import plot_band

__all__ = ["plot_sweep_point"]


def plot_sweep_point(ds, name: str, *, k: float = 3.0, axle: int | None = None, ax=None,
                     label: str | None = None, title: str | None = None, color: str | None = None, **point):
    """Plot the mean and the band mean ± k·std of output ``name`` at one point of a sweep.

    The same drawing as :meth:`vbi.Statistics.plot` (:func:`vbi.solvers.plot.plot_band`),
    over the point's own crossing: the instants where the common ``time`` axis holds values
    for it (the NaN padding after a shorter crossing ends is left out).

    Parameters
    ----------
    ds : xarray.Dataset
        A Dataset of :func:`vbi.sweep`; not modified.
    name : str
        An output of the sweep (its ``<name>_mean`` and ``<name>_std`` variables).
    k : float
        Half-width of the band in standard deviations, >= 0 (default 3).
    axle : int, optional
        0-based axle of a per-axle output (default 0, the leading axle).
    ax : matplotlib Axes, optional
        Draw here; default a new figure.
    label, title : str, optional
        Legend entry of the mean (default ``"mean"``) and the title (default the output's).
    color : str, optional
        Colour of the line and the band.
    **point
        The point: one value per grid dimension (``speed=300.0``; ``point=2`` for a list
        of points), selected exactly; none when the grid has one point per dimension left.

    Returns
    -------
    matplotlib Axes

    Raises
    ------
    KeyError
        ``name`` is not an output of the sweep (the outputs are listed).
    ValueError
        A ``point`` name that is not a grid dimension, a value that is not on the grid (the
        grid's values are listed), or a selection that leaves more than one point (the
        remaining dimensions are named); ``k`` not a number >= 0.
    """
    mean, std = f"{name}_mean", f"{name}_std"
    if mean not in ds.data_vars or std not in ds.data_vars:
        outputs = sorted(v[:-5] for v in ds.data_vars if v.endswith("_mean") and f"{v[:-5]}_std" in ds)
        raise KeyError(f"no output {name!r} in the sweep; outputs: {outputs}")
    grid_dims = [d for d in ds[mean].dims if d not in ("time", "axle")]
    unknown = sorted(set(point) - set(grid_dims))
    if unknown:
        raise ValueError(f"{unknown} are not grid dimensions of the sweep; grid dimensions: {grid_dims}")
    for d, value in point.items():
        grid = ds[d].values.tolist()
        missing = [v for v in np.atleast_1d(value).tolist() if not any(v == g for g in grid)]
        if missing:
            raise ValueError(f"{d}={value!r} is not a point of the sweep's grid (selected exactly); "
                             f"{d} takes the values {grid}")
    left = [d for d in grid_dims if d not in point and ds.sizes[d] > 1]
    if left:
        raise ValueError(f"select one point: give a value for {left} (e.g. {left[0]}="
                         f"{ds[left[0]].values[0]!r})")
    sel = ds[[mean, std]].sel(point).squeeze([d for d in grid_dims if d not in point])
    mu, sd = sel[mean].values, sel[std].values
    inside = np.isfinite(mu) if mu.ndim == 1 else np.isfinite(mu).any(axis=1)
    return plot_band(sel["time"].values[inside], mu[inside], sd[inside], name, k=k, ax=ax, axle=axle,
                     label=label, title=title, color=color)
