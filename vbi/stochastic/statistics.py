"""The common result of :func:`vbi.etdm` and :func:`vbi.monte_carlo`."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from .._display import html_table, name_list, value_range
from .._lazy import LazyModule
from ..solvers.labelled import labelled_dataset
from ..solvers.outputs import output_attributes
from ..solvers.plot import plot_band

special = LazyModule("scipy.special")  # imported on first use: import vbi stays light

__all__ = ["Statistics", "FirstPassage", "bivariate_normal_upper"]


def squared_units(units: str) -> str:
    """The square of a CF (udunits) unit string: ``"m s-2"`` → ``"m2 s-4"``, ``"1"`` → ``"1"``."""
    terms = []
    for term in units.split():
        base = term.rstrip("-0123456789")
        power = int(term[len(base):] or 1)
        terms.append(f"{base}{2 * power}")
    return "1" if units.strip() == "1" else " ".join(terms)


def _upper_tail(x):
    """P[U > x] for a standard normal U."""
    return 0.5 * special.erfc(x / np.sqrt(2.0))


def _lower_orthant(x, y, rho):
    """Φ₂(x, y; ρ) by Owen's T function (Owen 1956, Eq. 3.1), for |ρ| < 1.

    Φ₂ = ½Φ(x) + ½Φ(y) − T(x, a_x) − T(y, a_y) − δ, a_x = (y − ρx)/(x√(1 − ρ²)),
    a_y = (x − ρy)/(y√(1 − ρ²)), δ = ½ where xy < 0 or (xy = 0 and x + y < 0). At x = 0,
    T(0, ±∞) = ±¼ is the limit taken with the sign of y − ρx; at x = y = 0, Sheppard's
    ¼ + arcsin(ρ)/(2π). Accurate to rounding relative to Φ₂ where x, y <= 0 (no term near
    ½ cancels); :func:`bivariate_normal_upper` reflects the other quadrants onto that one.
    """
    c = np.sqrt(1.0 - rho**2)

    def owen(u, v):  # T(u, (v − ρu)/(u c)), with its limit at u = 0
        num = v - rho * u
        with np.errstate(divide="ignore", invalid="ignore"):
            a = num / (u * c)
        return np.where(u == 0.0, 0.25 * np.sign(num), special.owens_t(u, np.where(u == 0.0, 0.0, a)))

    delta = np.where((x * y < 0) | ((x * y == 0) & (x + y < 0)), 0.5, 0.0)
    out = 0.5 * special.ndtr(x) + 0.5 * special.ndtr(y) - owen(x, y) - owen(y, x) - delta
    return np.where((x == 0.0) & (y == 0.0), 0.25 + np.arcsin(rho) / (2.0 * np.pi), out)


def bivariate_normal_upper(h, k, rho):
    """P[U > h, V > k] for standard normal U, V with correlation ρ, elementwise.

    Φ₂(−h, −k; ρ) by Owen's T function (:func:`_lower_orthant`), each quadrant reflected
    onto the one where both arguments are <= 0, so that far tails keep their relative
    accuracy: Φ₂(x, y; ρ) = Φ(x) − Φ₂(x, −y; −ρ) for x <= 0 < y (and symmetrically), and
    1 − Φ(−x) − Φ(−y) + Φ₂(−x, −y; ρ) for x, y > 0. ρ = ±1 in closed form
    (min(Q(h), Q(k)) and max(Q(h) + Q(k) − 1, 0), Q the upper tail).

    Accuracy (against 40-digit quadrature): relative 1e-11 or better where h and k lie
    in the same tail — the case of an upcrossing, both levels far above the means
    (h = k = 9, ρ = 0.999: 2e-14) — and about 1e-17 absolute when one argument is
    moderate and the other far out (h = −1, k = 8: a result of 6e-16 to 1 %), where
    Owen's terms of size Φ(−1) cancel.

    Raises
    ------
    ValueError
        If ρ is outside [−1, 1] or any argument is NaN.
    """
    h, k, rho = np.broadcast_arrays(np.asarray(h, dtype=float), np.asarray(k, dtype=float),
                                    np.asarray(rho, dtype=float))
    if np.any(np.isnan(h)) or np.any(np.isnan(k)) or np.any(np.isnan(rho)):
        raise ValueError("h, k and rho must not be NaN")
    if np.any(np.abs(rho) > 1.0):
        raise ValueError(f"rho must lie in [-1, 1], got values up to {float(np.max(np.abs(rho))):g} in size")
    h_inf, k_inf = np.isinf(h), np.isinf(k)
    h_in, k_in = h, k
    h, k = np.where(h_inf, 0.0, h), np.where(k_inf, 0.0, k)  # placeholders (set below)
    x, y = -h, -k
    one = np.abs(rho) == 1.0
    r = np.where(one, 0.0, rho)  # placeholder where ρ = ±1 (closed form below)
    both_low = _lower_orthant(np.minimum(x, 0.0), np.minimum(y, 0.0), r)
    x_low = special.ndtr(np.minimum(x, 0.0)) - _lower_orthant(np.minimum(x, 0.0), -np.maximum(y, 0.0), -r)
    y_low = special.ndtr(np.minimum(y, 0.0)) - _lower_orthant(-np.maximum(x, 0.0), np.minimum(y, 0.0), -r)
    both_high = (1.0 - special.ndtr(-np.maximum(x, 0.0)) - special.ndtr(-np.maximum(y, 0.0))
                 + _lower_orthant(-np.maximum(x, 0.0), -np.maximum(y, 0.0), r))
    out = np.where((x <= 0) & (y <= 0), both_low,
                   np.where(x <= 0, x_low, np.where(y <= 0, y_low, both_high)))
    qh, qk = special.ndtr(-h), special.ndtr(-k)
    out = np.where(one & (rho > 0), np.minimum(qh, qk), out)
    out = np.where(one & (rho < 0), np.maximum(qh + qk - 1.0, 0.0), out)
    # infinite levels: P[U > −∞, V > k] = Q(k), P[U > +∞, …] = 0
    out = np.where(h_inf & (h_in < 0), special.ndtr(-k_in), out)
    out = np.where(k_inf & (k_in < 0), special.ndtr(-h_in), out)
    out = np.where((h_inf & (h_in > 0)) | (k_inf & (k_in > 0)), 0.0, out)
    return np.clip(out, 0.0, 1.0)


@dataclass(frozen=True)
class FirstPassage:
    """:meth:`Statistics.first_passage`: exceedance of a level at some step of a crossing.

    Attributes
    ----------
    level : float
    initial : float
        P[X(t_0) > b] summed over the components (axles).
    expected_upcrossings : float
        E[N⁺] = Σ_j Σ_a P[X_a(t_{j−1}) ≤ b < X_a(t_j)] of the discrete process (exact for a
        Gaussian process with the given mean, std and lag-one covariance).
    upper_bound : float
        min(1, initial + E[N⁺]): a rigorous bound on P[X_a(t_j) > b for some j, a]
        (exceeding at some step means exceeding at t_0 or upcrossing at least once;
        Markov's inequality and the union bound).
    poisson : float
        1 − exp(−(initial + E[N⁺])): the Poisson estimate (independent upcrossings), the
        classical first-passage approximation; close to the bound when both are small.
    rate : ndarray
        P[X(t_{j−1}) ≤ b < X(t_j)] per step (and axle), the shape of the output; entry 0 is
        P[X(t_0) > b].
    """

    level: float
    initial: float
    expected_upcrossings: float
    upper_bound: float
    poisson: float
    rate: np.ndarray = field(repr=False)


@dataclass(frozen=True, repr=False)
class Statistics:
    """Evolutionary mean and standard deviation of responses.

    :meth:`to_dataset` gives them as an xarray Dataset, :meth:`plot` draws mean ± k·std
    of one output; the ``repr`` names the method, the steps and the outputs (Jupyter
    shows a table of outputs, units, mean ranges and peak standard deviations).

    Parameters
    ----------
    t : (n + 1,) ndarray
        Time, s.
    mean, std : mapping name → ndarray
        ``(n + 1,)`` per response, ``(n + 1, n_axles)`` for ``"contact_force"``; units
        of the response (see :mod:`vbi.solvers.outputs`).
    method : str
        "etdm", "pem" or "monte_carlo".
    n_samples : int or None
        Monte Carlo sample size (None for ETDM).
    elapsed : float
        Wall-clock time of the analysis, s.
    info : mapping
        Method details (ETDM: the covariance rank; Monte Carlo: solver, seed, sweeps).
    samples : mapping name → ndarray, optional
        Monte Carlo only, when asked for: every sample's history, ``(S, n + 1, …)``.
    contact_force_factor : ndarray, optional
        ETDM only: ``Z`` (n·n_axles × q) with ``cov(F_{1−n}) = Z Zᵀ`` (Eq. 48).
    explicit_map : ExplicitMap, optional
        Dense ETDM only: the map ``F = A r + B``.
    lag_covariance : mapping name → ndarray, optional
        ETDM (dense and marching): cov(y(t_{j−1}), y(t_j)), the shape of ``std[name]``, 0 at
        j = 0; used by :meth:`upcrossings` and :meth:`first_passage`.
    evolutionary_psd : mapping name → ndarray, optional
        PEM only: the one-sided evolutionary PSD ``S_y(t_j, Ω_k)`` of each output,
        ``(n + 1, K)`` (``(n + 1, n_axles, K)`` for contact outputs), in (unit)²/(rad/m).
    omega : ndarray, optional
        PEM only: the spatial frequencies Ω_k (rad/m) of ``evolutionary_psd``.
    problem : Problem, optional
        The problem analysed (set by the front doors): deck positions, car labels and
        provenance of :meth:`to_dataset`.

    Raises
    ------
    KeyError
        The methods, for a response that was not requested (the available ones are listed).
    """

    t: np.ndarray
    mean: Mapping[str, np.ndarray]
    std: Mapping[str, np.ndarray]
    method: str
    n_samples: int | None = None
    elapsed: float = 0.0
    info: Mapping[str, object] = field(default_factory=dict)
    samples: Mapping[str, np.ndarray] | None = field(default=None, repr=False)
    contact_force_factor: np.ndarray | None = field(default=None, repr=False)
    explicit_map: object | None = field(default=None, repr=False)
    evolutionary_psd: Mapping[str, np.ndarray] | None = field(default=None, repr=False)
    omega: np.ndarray | None = field(default=None, repr=False)
    lag_covariance: Mapping[str, np.ndarray] | None = field(default=None, repr=False)
    problem: object | None = field(default=None, repr=False, compare=False)

    # ------------------------------------------------------------ display and conversion
    def __repr__(self) -> str:
        n = f", n_samples={self.n_samples}" if self.n_samples else ""
        variant = f", variant={self.info['method']!r}" if "method" in self.info else ""
        end = float(self.t[-1]) if len(self.t) else 0.0
        return (f"Statistics(method={self.method!r}{variant}{n}, time=0–{end:.4g} s in {len(self.t) - 1} "
                f"steps, elapsed={self.elapsed:.3g} s, {len(self.mean)} outputs: {name_list(self.names)})")

    def _repr_html_(self) -> str:
        rows = [(name, output_attributes(name)["units"], "×".join(map(str, np.shape(self.mean[name]))),
                 value_range(self.mean[name]), f"{float(np.max(self.std[name])):.4g}")
                for name in self.names]
        n = f", N = {self.n_samples}" if self.n_samples else ""
        title = f"Statistics — {self.method}{n}, {len(self.t) - 1} steps, {self.elapsed:.3g} s"
        return html_table(title, rows, header=("output", "units", "shape", "mean range (SI)", "peak std"))

    def to_dataset(self):
        """The statistics as an ``xarray.Dataset`` (dims ``time``, ``axle``, ``sample``).

        Variables ``<output>_mean`` and ``<output>_std`` as in :func:`vbi.sweep`, with CF
        ``units`` and ``long_name`` (:func:`vbi.solvers.outputs.output_attributes`) and,
        for deck outputs, the ``deck_position`` (m); ``<output>_samples`` (dim
        ``sample``) when Monte Carlo kept its samples; ``<output>_lag_covariance`` from
        ETDM; ``<output>_evolutionary_psd`` over ``omega`` (rad/m) from PEM. Coordinates
        ``time`` (s), ``axle`` (1 leads) and, for a train, ``car``.
        Provenance in ``ds.attrs``: vbi version, method, sample size, elapsed time, the
        method's ``info`` (as JSON where not a number or a string) and the problem.

        Returns
        -------
        xarray.Dataset

        Raises
        ------
        ImportError
            Without xarray (the optional extra ``vbi[studies]``).
        """
        variables = {}
        for name in self.names:
            variables[f"{name}_mean"] = (name, "mean", self.mean[name])
            variables[f"{name}_std"] = (name, "standard deviation", self.std[name])
            if self.lag_covariance is not None and name in self.lag_covariance:
                variables[f"{name}_lag_covariance"] = (name, "lag-one covariance", self.lag_covariance[name])
        attrs = {"title": f"vbi statistics ({self.method})", "analysis": self.method,
                 "n_samples": self.n_samples, "elapsed": float(self.elapsed)}
        attrs.update({f"info_{k}": v for k, v in self.info.items()})
        ds = labelled_dataset(self.t, variables, self.problem, attrs)
        if self.samples is not None:
            kept = {f"{name}_samples": (name, "samples", v) for name, v in self.samples.items()}
            ds = ds.merge(labelled_dataset(self.t, kept, self.problem, {}, sample_axis=True),
                          join="exact", compat="override", combine_attrs="drop_conflicts")
        for var in [v for v in ds.data_vars if v.endswith("_lag_covariance")]:
            ds[var].attrs["units"] = squared_units(ds[var].attrs["units"])
        if self.evolutionary_psd is not None and self.omega is not None:  # PEM
            ds = ds.assign_coords(omega=("omega", np.asarray(self.omega),
                                         {"units": "rad m-1", "long_name": "spatial frequency Ω_k"}))
            for name, psd in self.evolutionary_psd.items():
                cf = output_attributes(name)
                dims = ("time",) + (("axle",) if np.ndim(psd) == 3 else ()) + ("omega",)
                ds[f"{name}_evolutionary_psd"] = (dims, np.asarray(psd), {
                    "units": f"{squared_units(cf['units'])} m rad-1", "output": name,
                    "long_name": f"one-sided evolutionary PSD of {cf['long_name']}"})
        return ds

    def plot(self, name: str, *, k: float = 3.0, axle: int | None = None, ax=None,
             label: str | None = None, color: str | None = None):
        """Plot the mean and the band mean ± k·std of output ``name`` (paper's style).

        Parameters
        ----------
        name : str
            An output of these statistics (:attr:`names`).
        k : float
            Half-width of the band in standard deviations (default 3).
        axle : int, optional
            0-based axle of a per-axle output (default 0, the leading axle).
        ax : matplotlib Axes, optional
            Draw here; default a new figure.
        label : str, optional
            Legend entry of the mean (default ``"mean (<method>)"``).
        color : str, optional
            Colour of the line and band.

        Returns
        -------
        matplotlib Axes
        """
        if name not in self.mean:
            raise KeyError(f"no statistics of {name!r}; available: {sorted(self.mean)}")
        return plot_band(self.t, self.mean[name], self.std[name], name, k=k, ax=ax, axle=axle,
                         label=label or f"mean ({self.method})", color=color)

    @property
    def names(self) -> tuple[str, ...]:
        """The response names, in the order requested."""
        return tuple(self.mean)

    def contact_force_covariance(self) -> np.ndarray:
        """``cov(F_{1−n}, F_{1−n})`` of Eq. 48.

        Ordered as ``F_{1−n} = [F(t_1); F(t_2); …; F(t_n)]``. ETDM forms it from its
        factor; Monte Carlo from the kept samples (``keep_samples=True``).

        Returns
        -------
        (n · n_axles, n · n_axles) ndarray
            N².

        Raises
        ------
        ValueError
            For statistics that carry neither the factor nor contact-force samples.
        """
        if self.contact_force_factor is not None:
            Z = self.contact_force_factor
            return Z @ Z.T
        if self.samples is not None and "contact_force" in self.samples:
            F = self.samples["contact_force"][:, 1:, :]
            F = F.reshape(F.shape[0], -1)
            return np.cov(F, rowvar=False)
        raise ValueError("no contact-force covariance: use etdm(), or monte_carlo(..., "
                         "outputs including 'contact_force', keep_samples=True)")

    def peak_std(self, name: str) -> float:
        """Largest standard deviation of a response over time (and axles).

        Parameters
        ----------
        name : str
            A requested response.

        Returns
        -------
        float
            In the response's SI unit.
        """
        return float(np.max(self.std[name]))

    def exceedance(self, name: str, level: float) -> np.ndarray:
        """Gaussian probability that output ``name`` exceeds ``level`` at each instant.

        ``P[X(t_j) > level] = ½ erfc((level − μ_j)/(σ_j √2))`` with the evolutionary mean
        μ and standard deviation σ (exact for the linear system under a Gaussian field;
        for Monte Carlo statistics, the Gaussian fit). Where σ_j = 0 the probability is 1
        if μ_j > level, else 0.

        Parameters
        ----------
        name : str
            A requested response.
        level : float
            The level, in the response's SI unit (``"wheel_unloading"``: a fraction of G).

        Returns
        -------
        ndarray
            Probabilities, the shape of ``mean[name]``; e.g.
            ``stats.exceedance("wheel_unloading", 0.6)`` per step and axle.

        Raises
        ------
        KeyError
            For a response that was not requested.
        ValueError
            For a level that is not finite.
        """
        if name not in self.mean:
            raise KeyError(f"no statistics for {name!r}; available: {sorted(self.mean)}")
        level = float(level)
        if not np.isfinite(level):
            raise ValueError(f"level must be a finite number, got {level!r}")
        mu, sd = np.asarray(self.mean[name]), np.asarray(self.std[name])
        with np.errstate(divide="ignore", invalid="ignore"):
            p = 0.5 * special.erfc((level - mu) / (sd * np.sqrt(2.0)))
        return np.where(sd > 0, p, (mu > level).astype(float))

    def upcrossings(self, name: str, level: float) -> np.ndarray:
        """Probability of an upcrossing of ``level`` in each step, P[X(t_{j−1}) ≤ b < X(t_j)].

        For the Gaussian process of ETDM with means μ, standard deviations σ and lag-one
        covariances c_j = cov(X(t_{j−1}), X(t_j)) (``lag_covariance``): with β = (b − μ)/σ
        and ρ_j = c_j/(σ_{j−1}σ_j), ``P[X_j > b] − P[X_{j−1} > b, X_j > b]``, the second
        term the bivariate normal upper orthant (:func:`bivariate_normal_upper`); a
        deterministic X (σ = 0) enters as an indicator. Entry 0 is P[X(t_0) > b]. Shape of
        ``mean[name]``. The sum over j is the expected number of upcrossings of the sampled
        process (its discrete-time Rice formula).

        Parameters
        ----------
        name : str
            A requested response.
        level : float
            The level b, in the response's SI unit.

        Returns
        -------
        ndarray
            Probabilities per step, the shape of ``mean[name]``.

        Raises
        ------
        KeyError
            For a response that was not requested.
        ValueError
            For statistics without lag-one covariances (PEM, Monte Carlo) or a level that
            is not finite.
        """
        if name not in self.mean:
            raise KeyError(f"no statistics for {name!r}; available: {sorted(self.mean)}")
        if self.lag_covariance is None or name not in self.lag_covariance:
            raise ValueError(f"upcrossings need the lag-one covariance of {name!r}, which "
                             f"{self.method!r} statistics do not carry; use vbi.etdm")
        level = float(level)
        if not np.isfinite(level):
            raise ValueError(f"level must be a finite number, got {level!r}")
        mu, sd = np.asarray(self.mean[name]), np.asarray(self.std[name])
        lag = np.asarray(self.lag_covariance[name])
        p_above = self.exceedance(name, level)
        m0, m1, s0, s1, c = mu[:-1], mu[1:], sd[:-1], sd[1:], lag[1:]
        both_random = (s0 > 0) & (s1 > 0)
        with np.errstate(divide="ignore", invalid="ignore"):
            rho = np.clip(c / (s0 * s1), -1.0, 1.0)
            b0, b1 = (level - m0) / s0, (level - m1) / s1
            # ρ = ±1 to rounding (a step much shorter than the correlation time) is taken
            # as ±1: the orthant of two equal (or opposite) variables, in closed form
            rho = np.where(np.abs(rho) > 1.0 - 1e-14, np.sign(rho), rho)
            joint = bivariate_normal_upper(np.where(both_random, b0, 0.0), np.where(both_random, b1, 0.0),
                                           np.where(both_random, rho, 0.0))
        # a deterministic X(t_{j−1}) or X(t_j): the joint probability is a product
        joint = np.where(both_random, joint, p_above[:-1] * p_above[1:])
        rate = np.empty_like(p_above)
        rate[0] = p_above[0]
        rate[1:] = np.maximum(p_above[1:] - joint, 0.0)
        return rate

    def first_passage(self, name: str, level: float) -> FirstPassage:
        """Probability that ``name`` exceeds ``level`` at some step (and some axle).

        From :meth:`upcrossings`: a rigorous upper bound initial + E[N⁺] (capped at 1) and
        the Poisson estimate 1 − exp(−(initial + E[N⁺])), with the components (axles)
        counted together. For contact loss, ``first_passage("wheel_unloading", 1.0)``:
        G + F < 0 at some step of the linear-contact crossing, which is exactly when the
        wheel would leave the rail (the two crossings coincide until then).

        Parameters
        ----------
        name : str
            A requested response.
        level : float
            The level, in the response's SI unit.

        Returns
        -------
        FirstPassage
            ``upper_bound``, ``poisson``, ``initial``, ``expected_upcrossings`` and the
            per-step ``rate``.

        Raises
        ------
        KeyError
            For a response that was not requested.
        ValueError
            For statistics without lag-one covariances (use ETDM).
        """

        rate = self.upcrossings(name, level)
        initial = float(np.sum(rate[0]))
        expected = float(np.sum(rate[1:]))
        total = initial + expected
        rate.setflags(write=False)
        return FirstPassage(level=float(level), initial=initial, expected_upcrossings=expected,
                            upper_bound=min(1.0, total), poisson=float(-np.expm1(-total)), rate=rate)

