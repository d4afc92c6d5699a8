"""Plotting helpers for the workbook: time histories, statistics, tables, timings.

Every function takes ``ax=None`` (a new figure is made when None) and returns the Axes;
nothing here calls ``plt.show()`` or selects a backend. :func:`save_figure` writes PNGs
without a software tag, so rerunning a notebook on the same machine gives the same bytes.
Curve styles follow the paper: ETDM as lines, Monte Carlo as markers.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from contextlib import contextmanager
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from .._deprecation import legacy_call
from ..solvers.outputs import OUTPUT_LABELS, output_label
from ..solvers.plot import MODEL_STYLE, PAPER_RC

__all__ = [
    "OUTPUT_LABELS", "MODEL_STYLE", "style", "save_figure", "plot_histories",
    "plot_statistic", "plot_irregularity", "plot_parameter_table", "plot_timings",
    "plot_speed_sweep", "plot_mc_convergence", "output_label", "apply_style", "FigureFolder",
    "plot_time_step_study", "plot_unloading", "plot_spectra", "plot_profiles",
    "plot_peak_vs_speed", "plot_deck_end",
    "METHOD_STYLE", "plot_hysteresis", "plot_method_std", "plot_contact_loss", "plot_drive_by",
    "TRACK_STYLE", "plot_receptance", "plot_track_comparison", "plot_deck_end_comparison",
]


# the paper's style and the models' colours live with the results' own plots (one place)
_RC = PAPER_RC


@contextmanager
def style():
    """The workbook's matplotlib style, as a context manager."""
    with plt.rc_context(_RC):
        yield


def _axes(ax, figsize=None):
    if ax is None:
        _, ax = plt.subplots(figsize=figsize or _RC["figure.figsize"], layout="constrained")
    return ax


def save_figure(fig_or_ax, path: str | Path, dpi: int = 150) -> Path:
    """Save a figure as PNG without metadata that changes from run to run; return the path."""
    fig = fig_or_ax if hasattr(fig_or_ax, "savefig") else fig_or_ax.figure  # a Figure or an Axes
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=dpi, metadata={"Software": None}, bbox_inches="tight", pad_inches=0.05)
    return path


def plot_histories(t, curves: Mapping[str, np.ndarray], name: str, ax=None,
                   magnify: Mapping[str, float] | None = None, title: str | None = None):
    """Time histories of one output for several models.

    Parameters
    ----------
    t : (n + 1,) array
        Time, s.
    curves : mapping label → (n + 1,) array
        Histories in SI units; labels "conventional"/"simplified" get the models' styles.
    name : str
        Output name (sets the axis label and unit).
    ax : matplotlib.axes.Axes, optional
        Where to draw; default a new figure.
    magnify : mapping label → factor, optional
        Multiply a curve for display, as the paper does for the conventional pitch (× 100).
    title : str, optional
        Axes title.

    Returns
    -------
    matplotlib.axes.Axes

    Examples
    --------
    >>> from vbi.workbook import plotting
    >>> t = np.linspace(0.0, 1.0, 5)
    >>> ax = plotting.plot_histories(t, {"simplified": -0.003 * t}, "bridge_midspan")
    >>> ax.get_xlabel(), ax.get_ylabel()          # plotted in mm, as the paper does
    ('Time (s)', 'Mid-span deflection (mm)')
    """

    ax = _axes(ax)
    lab = output_label(name)
    for label, y in curves.items():
        k = (magnify or {}).get(label, 1.0)
        text = label if k == 1 else f"{label} (× {k:g})"
        ax.plot(t, np.asarray(y) * lab.scale * k, label=text, **MODEL_STYLE.get(label, {}))
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(f"{lab.title} ({lab.unit})")
    ax.set_xlim(t[0], t[-1])
    ax.set_title(title or lab.title)
    ax.legend(loc="best")
    return ax


def plot_statistic(stats: Mapping[str, object], name: str, which: str = "std", ax=None,
                   absolute: bool = True, marker_every: int = 6, title: str | None = None):
    """Mean or standard deviation of an output from several analyses.

    Parameters
    ----------
    stats : mapping label → vbi.Statistics
        Labels like "ETDM, conventional", "ETDM, simplified", "MCS, simplified"; a
        Monte Carlo result (``method == "monte_carlo"``) is drawn with markers.
    which : {"mean", "std"}
    absolute : bool
        Plot abs(mean) as the paper does (the bridge deflects downward).
    """
    if which not in ("mean", "std"):
        raise ValueError(f"which must be 'mean' or 'std', got {which!r}")
    ax = _axes(ax)
    lab = output_label(name)
    for label, s in stats.items():
        y = getattr(s, which)[name] * lab.scale
        if which == "mean" and absolute:
            y = np.abs(y)
        if s.method == "monte_carlo":
            st = MODEL_STYLE["monte_carlo"]
            ax.plot(s.t[::marker_every], y[::marker_every], label=label, **st)
        else:
            model = "conventional" if "conventional" in label else "simplified"
            ax.plot(s.t, y, label=label, **MODEL_STYLE[model])
    kind = "Absolute mean" if (which == "mean" and absolute) else ("Mean" if which == "mean"
                                                                   else "Standard deviation")
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(f"{kind} ({lab.unit})")
    first = next(iter(stats.values()))
    ax.set_xlim(first.t[0], first.t[-1])
    ax.set_title(title or f"{kind} of the {lab.title.lower()}")
    ax.legend(loc="best")
    return ax


def plot_irregularity(x, r, ax=None, bridge_length: float | None = None):
    """An irregularity sample r(x) (m) over the path, in mm, with the span shaded."""
    ax = _axes(ax, (6.4, 3.0))
    ax.plot(x, np.asarray(r) * 1e3, color="#3d5a80", lw=1.0)
    if bridge_length is not None:
        ax.axvspan(0, bridge_length, color="#d9d4c7", alpha=0.35, lw=0, label="bridge span")
        ax.legend(loc="upper right")
    ax.set_xlabel("Position x (m)")
    ax.set_ylabel("Irregularity r(x) (mm)")
    ax.set_xlim(x[0], x[-1])
    ax.set_title("An irregularity sample (Eq. 56)")
    return ax


def plot_parameter_table(rows: Sequence[Sequence[str]], ax=None, title: str = "Table 1"):
    """Render a table of strings (first row: header) as a figure."""
    ax = _axes(ax, (8.6, 0.32 * len(rows) + 0.6))
    ax.axis("off")
    table = ax.table(cellText=[list(r) for r in rows[1:]], colLabels=list(rows[0]),
                     loc="center", cellLoc="left", colLoc="left")
    table.auto_set_font_size(False)
    table.set_fontsize(8.5)
    table.scale(1.0, 1.3)
    for (row, _), cell in table.get_celld().items():
        cell.set_edgecolor("#c8c8c8")
        if row == 0:
            cell.set_facecolor("#e6ecf2")
            cell.set_text_props(weight="bold")
    table.auto_set_column_width(list(range(len(rows[0]))))
    ax.set_title(title, loc="left", fontsize=10.5)
    return ax


def plot_timings(measured: Mapping[str, float], paper: Mapping[str, float], ax=None):
    """Horizontal bars of run times (log scale): this run beside the paper's."""
    ax = _axes(ax, (6.8, 0.55 * (len(measured) + len(paper)) + 1.0))
    labels = [f"{k} (paper)" for k in paper] + [f"{k} (vbi, this run)" for k in measured]
    values = list(paper.values()) + list(measured.values())
    colors = ["#b9c6d3"] * len(paper) + ["#1f5a99"] * len(measured)
    y = np.arange(len(values))[::-1]
    ax.barh(y, values, color=colors, height=0.6)
    for yi, v in zip(y, values):
        ax.text(v * 1.15, yi, f"{v:.0f} s" if v >= 100 else f"{v:.3g} s", va="center", fontsize=9)
    ax.set_yticks(y, labels)
    ax.set_xscale("log")
    ax.set_xlim(min(values) / 3, max(values) * 12)
    ax.set_xlabel("Wall-clock time (s, log scale)")
    ax.set_title("Run time: ETDM and Monte Carlo (N = 1000)")
    ax.grid(axis="y", visible=False)
    return ax


def plot_speed_sweep(speeds, peak_std: Mapping[str, Mapping[str, np.ndarray]], name: str, ax=None):
    """Peak standard deviation of an output against speed, one curve per model."""
    ax = _axes(ax, (4.6, 3.4))
    lab = output_label(name)
    for model, values in peak_std.items():
        st = dict(MODEL_STYLE[model])
        ax.plot(speeds, np.asarray(values[name]) * lab.scale, marker="o", ms=3.5, label=model, **st)
    ax.set_xlabel("Speed v (m/s)")
    ax.set_ylabel(f"Peak std ({lab.unit})")
    ax.set_title(lab.title)
    ax.legend(loc="best")
    return ax


def plot_mc_convergence(n_values, errors: Mapping[str, np.ndarray], ax=None):
    """Relative error of the Monte Carlo standard deviation against N (log–log)."""
    ax = _axes(ax, (5.6, 3.8))
    n_values = np.asarray(n_values, dtype=float)
    markers = "osd^v"
    for (name, err), mk in zip(errors.items(), markers):
        ax.loglog(n_values, err, marker=mk, ms=4, lw=1.2, label=output_label(name).title)
    ref = 1 / np.sqrt(2 * (n_values - 1))
    ax.loglog(n_values, ref, color="#777777", ls=":", lw=1.4, label=r"$1/\sqrt{2(N-1)}$")
    ax.set_xlabel("Monte Carlo sample size N")
    ax.set_ylabel(r"RMS of $\sigma_{MCS}/\sigma_{ETDM} - 1$")
    ax.set_title("Monte Carlo error against N, ETDM as reference")
    ax.legend(loc="best", fontsize=8.5)
    return ax


def plot_peak_vs_speed(x, y=None, *, name: str | None = None, variable: str = "peak", dim: str = "speed",
                       resonance=None, limits=None, ax=None, label: str | None = None,
                       xlabel: str | None = None, ylabel: str | None = None, title: str | None = None):
    """Peak response against speed, with resonance speeds and limit lines marked.

    Parameters
    ----------
    x : xarray.Dataset or (n,) array
        A :func:`vbi.sweep` Dataset (then ``name`` selects the output and ``variable`` the
        statistic: the variable ``f"{name}_{variable}"`` is plotted against ``dim``; a
        second dimension gives one curve per label), or the speeds.
    y : (n,) array or mapping label → (n,) array, optional
        With array speeds: the peak values, one curve per label.
    name, variable, dim : str
        Dataset selection; ``variable`` one of "peak" (max abs(μ) + kσ), "peak_std", "peak_mean".
    resonance : sequence of float, optional
        Resonance speeds v_i in the units of the speed axis (e.g. from
        :func:`vbi.resonance_speeds`), drawn as dotted vertical lines labelled v₁, v₂, …
    limits : True or mapping label → value, optional
        Horizontal limit lines in the units of the values; True draws the deck acceleration
        limits of EN 1990 Annex A2 (3.5 m/s² ballasted, 5 m/s² ballastless track).
    label, xlabel, ylabel, title : str, optional

    Returns
    -------
    matplotlib Axes
    """
    ax = _axes(ax, (6.4, 3.8))
    if hasattr(x, "data_vars"):
        if name is None:
            raise ValueError("name must give the output to plot from a sweep Dataset")
        key = f"{name}_{variable}"
        if key not in x.data_vars:
            raise ValueError(f"the Dataset has no variable {key!r}; it has {sorted(x.data_vars)}")
        da = x[key]
        if dim not in da.dims:
            raise ValueError(f"{key!r} has no dimension {dim!r}; its dimensions are {da.dims}")
        others = [d for d in da.dims if d != dim]
        if len(others) > 1:
            raise ValueError(f"select all but one other dimension first (e.g. .sel / .max), got {da.dims}")
        speeds = np.asarray(x[dim].values, dtype=float)
        if others:
            o = others[0]
            curves = {f"{o} = {v}": da.sel({o: v}).values for v in da[o].values}
        else:
            curves = {label or da.attrs.get("long_name", key): da.values}
        unit = da.attrs.get("units", "")
        xunit = x[dim].attrs.get("units", "")
        xlabel = xlabel or (f"{dim} ({xunit})" if xunit else dim)
        ylabel = ylabel or (f"{key} ({unit})" if unit else key)
        title = title or da.attrs.get("long_name")
    else:
        speeds = np.asarray(x, dtype=float)
        if y is None:
            raise ValueError("y must give the peak values when x is an array of speeds")
        curves = dict(y) if isinstance(y, Mapping) else {label or "peak": y}
    markers = "osd^v<>"
    for (text, values), mk in zip(curves.items(), itertools.cycle(markers)):
        values = np.asarray(values, dtype=float)
        if values.shape != speeds.shape:
            raise ValueError(f"curve {text!r} has shape {values.shape}, the speeds {speeds.shape}")
        ax.plot(speeds, values, marker=mk, ms=3.2, lw=1.3, label=text)
    if resonance is not None:
        lo, hi = np.nanmin(speeds), np.nanmax(speeds)
        for i, v in enumerate(np.atleast_1d(np.asarray(resonance, dtype=float)), start=1):
            if lo <= v <= hi:
                ax.axvline(v, color="#777777", ls=":", lw=1.1)
                ax.annotate(f"$v_{{{i}}}$", (v, 1.0), xycoords=("data", "axes fraction"),
                            xytext=(2, -12), textcoords="offset points", fontsize=9, color="#555555")
    if limits is True:
        limits = {"EN 1990 A2, ballasted (3.5 m/s²)": 3.5, "EN 1990 A2, ballastless (5 m/s²)": 5.0}
    if limits:
        for (text, value), ls in zip(limits.items(), itertools.cycle(["--", "-.", ":"])):
            ax.axhline(float(value), color="#b23a48", ls=ls, lw=1.2, label=text)
    ax.set_xlabel(xlabel or "Speed")
    ax.set_ylabel(ylabel or "Peak response")
    if title:
        ax.set_title(title)
    ax.set_xlim(np.nanmin(speeds), np.nanmax(speeds))
    ax.set_ylim(bottom=0)
    ax.legend(loc="best", fontsize=8.5)
    return ax


def apply_style() -> None:
    """Make the workbook's style the default for the rest of the session (notebooks)."""
    plt.rcParams.update(_RC)


def plot_time_step_study(study, axes=None):
    """Contact-force (axle 1) and mid-span std against time on the bridge, one line per Δt;
    columns: the paper's start, and an approach with a taper (see
    :func:`vbi.studies.time_step_study`). Returns the (2, 2) axes."""
    if axes is None:
        _, axes = plt.subplots(2, 2, figsize=(11, 6.4), sharex="col", sharey="row", layout="constrained")
    starts = ["paper start", "approach + taper"]
    dts = sorted({dt for dt, _ in study}, reverse=True)
    colors = plt.cm.viridis(np.linspace(0.0, 0.85, len(dts)))
    for col, start in enumerate(starts):
        for dt, color in zip(dts, colors):
            s = study[(dt, start)]
            t = s.t - s.info["bridge_entry_time"]
            axes[0, col].semilogy(t, np.maximum(s.std["contact_force"][:, 0] * 1e-3, 1e-3), color=color,
                                  lw=1.0, label=f"Δt = {dt:g} s")
            axes[1, col].plot(t, s.std["bridge_midspan"] * 1e3, color=color, lw=1.2)
        axes[0, col].set_title(start)
        axes[1, col].set_xlabel("time since the front axle entered the bridge (s)")
    axes[0, 0].set_ylabel("std of contact force, axle 1 (kN)")
    axes[1, 0].set_ylabel("std of mid-span deflection (mm)")
    axes[0, 0].legend(fontsize=8)
    return axes


def plot_unloading(study, limit: float = 0.6, ax=None):
    """Mean + 3 std of the wheel unloading ratio (worst axle) against time on the bridge,
    one line per speed, with the ``limit`` drawn (see :func:`vbi.studies.unloading_study`)."""
    ax = _axes(ax)
    colors = plt.cm.plasma(np.linspace(0.0, 0.8, len(study)))
    for (v, (s, prob)), color in zip(study.items(), colors):
        t = s.t - s.info["bridge_entry_time"]
        upper = (s.mean["wheel_unloading"] + 3 * s.std["wheel_unloading"]).max(axis=1)
        ax.plot(t, upper, color=color, lw=1.2,
                label=f"v = {v:g} m/s (Δt = {s.t[1]:.2g} s), max P = {prob.max():.1e}")
    ax.axhline(limit, color="#b00020", lw=1.0, ls="--", label=f"limit {limit:g}")
    ax.set_xlabel("time since the front axle entered the bridge (s)")
    ax.set_ylabel("mean + 3 std of −F/G (worst axle)")
    ax.legend(fontsize=8)
    return ax


def plot_deck_end(study, ax=None, window: tuple[float, float] = (-3.0, 3.0)):
    """Mean wheel unloading of each axle against its distance from the bridge end (m),
    with the single-oscillator estimate of the step onto rigid ground marked (see
    :func:`vbi.studies.deck_end_study`). Returns the Axes."""
    ax = _axes(ax)
    d = study.distance
    for a in range(d.shape[1]):
        inside = (d[:, a] >= window[0]) & (d[:, a] <= window[1])
        (line,) = ax.plot(d[inside, a], study.unloading[inside, a], lw=1.2, label=f"axle {a + 1}")
        ax.plot([study.estimate_distance[a]], [study.estimate[a]], "o", mfc="none", color=line.get_color())
    ax.axvline(0.0, color="0.3", lw=0.8, ls=":")
    ax.text(0.05, 0.97, "bridge end", transform=ax.get_xaxis_transform(), fontsize=8, va="top")
    ax.plot([], [], "o", mfc="none", color="0.3", label="estimate v θ √(k m_w)/G at v π/(2 ω_c)")
    ax.set_xlabel("distance of the axle past the bridge end (m)")
    ax.set_ylabel("mean wheel unloading −F/G")
    ax.legend(fontsize=8)
    return ax


def plot_spectra(spectra: Mapping[str, object], ax=None, n_points: int = 400):
    """One-sided PSDs G(Ω) in m²/(rad/m) on log-log axes, each over its own band (marked by
    its end points). ``spectra``: label → vbi spectrum."""
    ax = _axes(ax)
    for label, spectrum in spectra.items():
        lo, hi = spectrum.band
        lo = max(lo, 1e-3 * hi)  # Eq. 56's band starts at 0
        omega = np.geomspace(lo, hi, n_points)
        (line,) = ax.loglog(omega, spectrum.one_sided_psd(omega), lw=1.2, label=label)
        ax.plot([omega[0], omega[-1]], spectrum.one_sided_psd(np.array([omega[0], omega[-1]])), "|",
                color=line.get_color(), ms=8)
    ax.set_xlabel("spatial frequency Ω (rad/m)")
    ax.set_ylabel("one-sided PSD G(Ω) (m²/(rad/m))")
    ax.legend(fontsize=7, ncol=2, loc="lower left")
    return ax


@legacy_call(renamed={"seed": "rng"}, name="plot_profiles")
def plot_profiles(spectra: Mapping[str, object], length: float = 200.0, rng=0, axes=None,
                  n_points: int = 2001):
    """One seeded sample profile r(x) (mm) of each spectrum over ``length`` metres.

    Parameters
    ----------
    spectra : mapping label → vbi spectrum
        The spectra, one panel each.
    length : float
        m of track drawn.
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        Seed of the samples (before this release ``seed=``, still accepted with a
        DeprecationWarning).
    axes : sequence of matplotlib Axes, optional
        One per spectrum; new ones by default.
    n_points : int
        Points of each drawn profile.

    Returns
    -------
    matplotlib Axes or ndarray of Axes
        The panels.
    """
    if axes is None:
        _, axes = plt.subplots(len(spectra), 1, figsize=(7.0, 1.25 * len(spectra) + 0.6), sharex=True,
                               layout="constrained")
    x = np.linspace(0.0, length, n_points)
    for ax, (label, spectrum) in zip(np.atleast_1d(axes), spectra.items()):
        r = spectrum.sample(1, rng, length=length)[0](x)
        ax.plot(x, 1e3 * r, lw=0.8)
        ax.set_ylabel("mm")
        ax.set_title(f"{label}: σ = {1e3 * spectrum.std:.2f} mm", fontsize=9, loc="left")
    np.atleast_1d(axes)[-1].set_xlabel("x (m)")
    return axes


class FigureFolder:
    """Where a notebook's figures go: applies the workbook style, creates the folder, and
    remembers every PNG it saves (the one setup line of every notebook).

    Parameters
    ----------
    path : path-like
        The folder (created if missing).


    >>> figures = FigureFolder("../build/figures")      # doctest: +SKIP
    >>> figures.save(ax, "fig08_midspan_displacement.png")  # doctest: +SKIP
    """

    def __init__(self, path: str | Path):
        apply_style()
        self.path = Path(path)
        self.path.mkdir(parents=True, exist_ok=True)
        self.saved: list[Path] = []

    def save(self, fig_or_ax, name: str) -> Path:
        """Save a Figure (or an Axes' figure) as a PNG in the folder.

        Parameters
        ----------
        fig_or_ax : matplotlib.figure.Figure or matplotlib.axes.Axes
            What to save.
        name : str
            File name, e.g. ``"fig08_midspan_displacement.png"``.

        Returns
        -------
        pathlib.Path
            The file written.
        """
        path = save_figure(fig_or_ax, self.path / name)
        self.saved.append(path)
        return path

    def report(self) -> str:
        """The figures written so far, one per line.

        Returns
        -------
        str
        """
        lines = [f"{len(self.saved)} figures written to {self.path.resolve()}:"]
        return "\n".join(lines + [f"  {p.name}" for p in self.saved])


#: Line and marker styles of the methods of :func:`vbi.studies.compare_methods`.
METHOD_STYLE = {
    "linear ETDM": dict(color="#8a8a8a", lw=1.5, ls="-"),
    "linear MCS": dict(color="#8a8a8a", marker="s", ms=3.4, mfc="none", mew=0.8, ls="none"),
    "Gaussian-linearised ETDM": dict(color="#1f5a99", lw=1.6, ls="-"),
    "brute-force MCS": dict(color="#222222", marker="o", ms=4.6, mfc="none", mew=0.9, ls="none"),
    "dimension-reduced MCS": dict(color="#d1495b", marker="+", ms=5.0, mew=1.0, ls="none"),
}


def plot_hysteresis(result, element: str, ax=None, colorbar: bool = True):
    """Force against deflection of one Bouc–Wen element over a crossing, coloured by time.

    Parameters
    ----------
    result : vbi.solvers.NonlinearSimulationResult
        One crossing (no sample axis), from :func:`vbi.simulate` of a nonlinear problem.
    element : str
        One of ``result.element_names``, e.g. ``"secondary_front"``.

    Draws f = α·k·Δ + (1 − α)·k·z (kN) against Δ (mm), with the linear spring k·Δ and
    the two asymptotes α·k·Δ ± (1 − α)·k·z_u that bound every loop (|z| < z_u) for
    reference. Returns the Axes.
    """
    from matplotlib.collections import LineCollection

    names = tuple(result.element_names)
    if element not in names:
        raise ValueError(f"element must be one of {names}, got {element!r}")
    if np.ndim(result.element_deflection) != 2:
        raise ValueError("result must be a single crossing (element histories of shape (n + 1, E))")
    e = names.index(element)
    d = 1e3 * np.asarray(result.element_deflection)[:, e]
    f = 1e-3 * np.asarray(result.element_force)[:, e]
    t = np.asarray(result.t)
    ax = _axes(ax, (5.6, 4.2))
    points = np.column_stack([d, f])
    segments = np.stack([points[:-1], points[1:]], axis=1)
    lc = LineCollection(segments, cmap="viridis", linewidths=1.0)
    lc.set_array(0.5 * (t[:-1] + t[1:]))
    ax.add_collection(lc)
    bw = next(el.element for el in result.problem.vehicle.elements if el.name == element)
    span = np.array([d.min(), d.max()]) * 1.05
    ax.plot(span, bw.stiffness * span * 1e-6, color="#b00020", lw=0.9, ls="--", label="linear spring k·Δ")
    offset = (1.0 - bw.alpha) * bw.stiffness * bw.ultimate_z * 1e-3  # kN
    for sign, label in ((1.0, "bounds α·k·Δ ± (1 − α)·k·z_u"), (-1.0, None)):
        ax.plot(span, bw.alpha * bw.stiffness * span * 1e-6 + sign * offset, color="#555555", lw=0.9,
                ls=":", label=label)
    ax.set_xlim(*span)
    pad = 0.08 * (f.max() - f.min())
    ax.set_ylim(f.min() - pad, f.max() + pad)
    ax.set_xlabel("deflection Δ (mm)")
    ax.set_ylabel("element force (kN)")
    ax.set_title(f"{element}: α = {bw.alpha:g}, Δ_y = {1e3 * bw.yield_displacement:g} mm")
    ax.legend(loc="upper left", fontsize=8)
    if colorbar:
        ax.figure.colorbar(lc, ax=ax, label="t (s)")
    return ax


def plot_method_std(stats: Mapping[str, object], name: str, axle: int = 0, ax=None,
                    n_markers: int = 60, title: str | None = None, span: tuple | None = None):
    """Standard deviation of one output against time by several methods.

    ``stats``: label → vbi.Statistics (labels of :data:`METHOD_STYLE` get their styles:
    ETDM as lines, Monte Carlo as markers, about ``n_markers`` of them). Contact outputs
    show axle ``axle`` (0 = leading). ``span``: (t_in, t_out) in s, shaded (e.g. while the
    front axle is on the bridge). Returns the Axes.
    """
    ax = _axes(ax)
    if span is not None:
        ax.axvspan(*span, color="#d9d4c7", alpha=0.35, lw=0)
    lab = output_label(name)
    first = next(iter(stats.values()))
    every = max(1, len(first.t) // n_markers)
    for label, s in stats.items():
        y = np.asarray(s.std[name])
        y = (y[:, axle] if y.ndim == 2 else y) * lab.scale
        st = METHOD_STYLE.get(label, {})
        if st.get("ls") == "none":
            n = f"{label}, N = {s.n_samples}" if s.n_samples else label
            ax.plot(s.t[::every], y[::every], label=n, **st)
        else:
            ax.plot(s.t, y, label=label, **st)
    ax.set_xlabel("Time (s)")
    ax.set_ylabel(f"Standard deviation ({lab.unit})")
    ax.set_xlim(first.t[0], first.t[-1])
    suffix = f", axle {axle + 1}" if np.ndim(first.std[name]) == 2 else ""
    ax.set_title(title or f"{lab.title}{suffix}")
    return ax


def plot_contact_loss(study, ax=None, log: bool = True):
    """Probability of contact loss against speed (see :func:`vbi.studies.contact_loss_study`).

    Monte Carlo fractions with ± one binomial standard error (markers with caps) and the
    Clopper–Pearson 95 % interval (thin grey bars); on the log axis a speed without any
    lift-off is drawn at its 95 % upper bound (a downward triangle). Linear ETDM as lines:
    the first-passage Poisson estimate and upper bound (discrete upcrossings) and the
    Gaussian point-in-time probability. ``log``: logarithmic probability
    axis (else linear, 0 to 1). Speed in m/s below, km/h above. Returns the Axes.
    """
    ax = _axes(ax, (6.0, 3.9))
    v = np.asarray(study.speeds)
    p, se = np.asarray(study.probability), np.asarray(study.standard_error)
    lo, hi = np.asarray(study.lower_95), np.asarray(study.upper_95)
    gauss = np.asarray(study.gaussian)
    hit = np.asarray(study.lost) > 0 if log else np.ones(v.size, dtype=bool)
    floor = 0.3 / study.n_samples if log else 0.0
    plot = ax.semilogy if log else ax.plot
    poisson, bound = np.asarray(study.poisson), np.asarray(study.upcrossing_bound)
    plot(v, np.maximum(poisson, 1e-300) if log else poisson, color="#b5402a", lw=1.6, marker=".",
         label="ETDM first passage: Poisson 1 − exp(−E[N⁺])")
    plot(v, np.maximum(bound, 1e-300) if log else bound, color="#b5402a", lw=1.0, ls="--",
         label="ETDM first passage: bound min(1, E[N⁺])")
    plot(v, np.maximum(gauss, 1e-300) if log else gauss, color="#1f5a99", lw=1.5, marker=".",
         label="ETDM point in time: max P[−F/G > 1]")
    ax.vlines(v[hit], np.maximum(lo[hit], floor), hi[hit], color="#999999", lw=3.0, alpha=0.6,
              label="Monte Carlo 95 % interval")
    ax.errorbar(v[hit], p[hit], yerr=[np.minimum(se[hit], p[hit] - 0.999 * floor), se[hit]], fmt="o",
                color="#222222", ms=5, capsize=3, lw=1.1, label=f"Monte Carlo, N = {study.n_samples} (± SE)")
    if log and np.any(~hit):
        ax.plot(v[~hit], hi[~hit], "v", color="#222222", mfc="none", ms=6,
                label="no lift-off in N: 95 % upper bound")
    if log:  # room below the curves for the legend
        shown = np.concatenate([gauss, poisson])
        low = min(np.min(shown[shown > 0], initial=1.0), floor)
        ax.set_ylim(max(low / 50, 1e-12), 1.6)
        ax.legend(loc="lower right", fontsize=7.5)
    else:
        ax.set_ylim(-0.03, 1.05)
        ax.legend(loc="lower right", bbox_to_anchor=(1.0, 0.22), fontsize=7.5)
    ax.set_xlabel("Speed v (m/s)")
    ax.set_ylabel("probability")
    top = ax.secondary_xaxis("top", functions=(lambda x: 3.6 * x, lambda x: x / 3.6))
    top.set_xlabel("km/h")
    return ax


DRIVE_BY_STYLE = {"intact": dict(color="#1f5a99", lw=1.3), "damaged": dict(color="#d1495b", lw=1.3, ls="--")}


def plot_drive_by(study, axes=None):
    """The drive-by study (:func:`vbi.studies.drive_by_study`) in two panels.

    Left: the front axle's acceleration against its position, the mean (the response to the
    vehicle's weight, intact and damaged) inside the ±σ band of the roughness (ETDM), with
    Monte Carlo's σ as markers. Right: amplitude spectra over the crossing of the span of
    the means and of the roughness noise (Monte Carlo), the bridges' f₁ marked.

    Parameters
    ----------
    study : vbi.studies.DriveByStudy
    axes : pair of matplotlib Axes, optional

    Returns
    -------
    pair of Axes
    """
    from ..studies.drive_by import DRIVE_BY_OUTPUT as name

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(10.5, 3.8), layout="constrained")
    ax, bx = axes
    x = study.position
    every = max(1, x.size // 60)
    for label, s in study.stats.items():
        style = DRIVE_BY_STYLE[label]
        mu, sd = s.mean[name], s.std[name]
        ax.plot(x, mu, label=f"mean, {label}", **style)
        if label == "intact":
            ax.fill_between(x, mu - sd, mu + sd, color="#8a8a8a", alpha=0.25, lw=0,
                            label="mean ± σ (ETDM)")
            ax.plot(x[::every], mu[::every] + study.monte_carlo[label].std[name][::every], "o", ms=2.6,
                    mfc="none", color="#222222", mew=0.7, label="mean + σ (Monte Carlo)")
    span = x[study.on_span]
    for edge in (span.min(), span.max()):
        ax.axvline(edge, color="#444444", lw=0.6, ls=":")
    ax.set_xlabel("front-axle position (m)")
    ax.set_ylabel("front axle acceleration (m/s²)")
    ax.legend(fontsize=7.5, loc="lower left")
    f = study.spectrum_frequency
    for label in study.stats:
        bx.semilogy(f, study.mean_spectrum[label], label=f"mean, {label}", **DRIVE_BY_STYLE[label])
        bx.axvline(study.frequencies[label][0], lw=0.7, ls=":", color=DRIVE_BY_STYLE[label]["color"])
    bx.semilogy(f, study.noise_spectrum["intact"], color="#8a8a8a", lw=1.0, label="roughness noise (MCS RMS)")
    bx.set_xlim(0.0, min(f.max(), 4 * study.frequencies["intact"][0]))
    top = max(float(np.max(v)) for v in (*study.mean_spectrum.values(), study.noise_spectrum["intact"]))
    bx.set_ylim(1e-5 * top, 2 * top)
    bx.set_xlabel("frequency (Hz)")
    bx.set_ylabel("amplitude over the span (m/s²)")
    bx.legend(fontsize=7.5)
    return axes


#: line styles of the two cases of the track comparison (:data:`vbi.studies.track.CASES`)
TRACK_STYLE = {"without track": dict(color="#222222", lw=1.2),
               "with track": dict(color="#d1495b", lw=1.2)}


def plot_receptance(study, ax=None):
    """Point receptance magnitude of each track (:func:`vbi.studies.track.receptance_study`)
    against frequency, on the embankment and on a rigid deck, above a sleeper (solid) and at
    mid-bay (dashed), with each track's pinned–pinned frequency marked.

    Parameters
    ----------
    study : vbi.studies.track.ReceptanceStudy
    ax : matplotlib Axes, optional

    Returns
    -------
    Axes
    """
    ax = _axes(ax, figsize=(8.2, 4.6))
    colors = itertools.cycle(["#1f5f8b", "#d1495b", "#2e933c", "#edae49"])
    f = study.frequency
    labels = list(study.pinned_pinned_frequency)
    drawn = []  # (curve, line): a curve equal to one drawn already only adds to its label
    for label in labels:
        for on in ("ground", "deck"):
            color = None
            for at, ls in (("sleeper", "-"), ("midspan", "--")):
                curve = np.abs(study.receptance[label, on, at])
                where = f"on {'the embankment' if on == 'ground' else 'a rigid deck'}, " \
                        f"{'above a sleeper' if at == 'sleeper' else 'mid-bay'}"
                same = [line for c, line in drawn if np.allclose(c, curve, rtol=1e-9, atol=0)]
                if same:
                    same[0].set_label(same[0].get_label().replace(",", f" = {label},", 1))
                    continue
                color = color or next(colors)
                (line,) = ax.loglog(f, curve, color=color, ls=ls, lw=1.1, label=f"{label}, {where}")
                drawn.append((curve, line))
    for label in labels:
        fpp = study.pinned_pinned_frequency[label]
        ax.axvline(fpp, color="0.35", lw=0.8, ls=":")
    fpp = study.pinned_pinned_frequency[labels[0]]
    ax.text(fpp, 0.97, f" pinned–pinned {fpp:.0f} Hz", transform=ax.get_xaxis_transform(), fontsize=8,
            va="top", ha="left")
    ax.set_xlabel("frequency (Hz)")
    ax.set_ylabel("point receptance abs(u/F) (m/N)")
    ax.legend(fontsize=7, loc="lower left")
    return ax


def plot_track_comparison(comparison, axes=None, title: str | None = None):
    """The crossing with and without a track (:func:`vbi.studies.track.track_comparison`)
    in three panels against the front axle's position: the deck acceleration (mean and
    mean ± k std), the std of the leading axle's contact force, and the wheel unloading
    (mean and mean + k std, worst axle).

    Parameters
    ----------
    comparison : vbi.studies.track.TrackComparison
    axes : three matplotlib Axes, optional
    title : str, optional
        Title of the first panel.

    Returns
    -------
    three Axes
    """
    from ..studies.track import CASES

    if axes is None:
        _, axes = plt.subplots(3, 1, figsize=(8.2, 8.4), layout="constrained", sharex=True)
    ax, bx, cx = axes
    k = comparison.k_sigma
    acc = comparison.acceleration_output
    for case in CASES:
        s, st = comparison.stats[case], TRACK_STYLE[case]
        x = comparison.position(case)[:, 0]
        mu, sd = s.mean[acc], s.std[acc]
        ax.plot(x, mu, label=f"mean, {case}", **st)
        ax.fill_between(x, mu - k * sd, mu + k * sd, color=st["color"], alpha=0.18, lw=0,
                        label=f"mean ± {k:g} std, {case}")
        bx.plot(x, s.std["contact_force"][:, 0] / 1e3, label=case, **st)
        u_mean = s.mean["wheel_unloading"].max(axis=1)
        u_up = (s.mean["wheel_unloading"] + k * s.std["wheel_unloading"]).max(axis=1)
        cx.plot(x, u_up, label=f"mean + {k:g} std, {case}", **st)
        cx.plot(x, u_mean, ls=":", color=st["color"], lw=0.9, label=f"mean, {case}")
    L = comparison.problems[CASES[0]].bridge.length
    for axis in axes:
        for edge in (0.0, L):
            axis.axvline(edge, color="0.45", lw=0.6, ls=":")
    ax.set_ylabel(f"deck acceleration,\n{comparison.deck_output.replace('_', ' ')} (m/s²)")
    bx.set_ylabel("std of the leading axle's\ncontact force (kN)")
    cx.set_ylabel("wheel unloading −F/G\n(worst axle)")
    cx.set_xlabel("front-axle position (m from the bridge entrance)")
    for axis in axes:
        axis.legend(fontsize=7, loc="upper left", ncol=2)
    if title:
        ax.set_title(title, fontsize=10)
    return axes


def plot_deck_end_comparison(comparison, axle: int = 0, ax=None, window: tuple[float, float] = (-3.0, 4.0)):
    """Mean wheel unloading of one axle around the bridge end with and without a
    continuous rail (:func:`vbi.studies.track.deck_end_comparison`), the estimate of the
    step onto rigid ground marked.

    Parameters
    ----------
    comparison : vbi.studies.track.DeckEndComparison
    axle : int
        0 leads.
    ax : matplotlib Axes, optional
    window : (float, float)
        m relative to the bridge end shown.

    Returns
    -------
    Axes
    """
    from ..studies.track import CASES

    ax = _axes(ax, figsize=(8.2, 4.0))
    for case in CASES:
        st = comparison.studies[case]
        d, u = st.distance[:, axle], st.unloading[:, axle]
        inside = (d >= window[0]) & (d <= window[1])
        ax.plot(d[inside], u[inside], label=f"{case}" + (" (continuous rail)" if case == "with track" else
                                                         " (wheel on the deck, then rigid ground)"),
                **TRACK_STYLE[case])
    base = comparison.studies[CASES[0]]
    ax.plot([base.estimate_distance[axle]], [base.estimate[axle]], "o", mfc="none", color="0.3",
            label="estimate of the step onto rigid ground, v θ √(k m_w)/G")
    ax.axvline(0.0, color="0.3", lw=0.8, ls=":")
    ax.set_xlabel(f"distance of axle {axle + 1} past the bridge end (m; the end dotted at 0)")
    ax.set_ylabel("mean wheel unloading −F/G")
    lo, hi = ax.get_ylim()
    ax.set_ylim(lo, hi + 0.4 * (hi - lo))  # room for the legend above the curves
    ax.legend(fontsize=8, loc="upper left")
    return ax
