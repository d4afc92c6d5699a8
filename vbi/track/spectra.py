"""Irregularity spectra: one interface (:class:`Spectrum`) for every method.

Conventions (SI inside, sidedness explicit in every name):

* :math:`\\Omega` is the spatial angular frequency (rad/m), :math:`f = \\Omega/2\\pi` the
  spatial frequency (1/m, cycles/m), :math:`\\lambda = 1/f` the wavelength (m).
* :meth:`Spectrum.one_sided_psd` is the ONE-sided density :math:`G(\\Omega)` in
  m^2/(rad/m), zero outside the band :math:`[\\Omega_{min}, \\Omega_{max}]`
  (:attr:`Spectrum.band`), so that the variance of the band-limited field is
  :math:`\\sigma^2 = \\int_{\\Omega_{min}}^{\\Omega_{max}} G(\\Omega)\\,d\\Omega`
  (:attr:`Spectrum.variance`).  A two-sided density :math:`S` has :math:`G = 2S`.
* The correlation of the band-limited field (:meth:`Spectrum.correlation`) is
  :math:`R_W(\\tau) = \\int_{\\Omega_{min}}^{\\Omega_{max}} G(\\Omega)\\cos\\Omega\\tau\\,d\\Omega`.
* Samples (:meth:`Spectrum.sample`) follow the same band: ETDM (through
  :meth:`~Spectrum.correlation`) and Monte Carlo (through :meth:`~Spectrum.sample`)
  describe one random field.

Implementations: :class:`vbi.Irregularity` (the paper's Eq. 56), :class:`German`
(ORE/ERRI B176), :class:`FRA` (US track classes 1-6), :class:`ChineseHSR`
(TB/T 3352-2014), :class:`ISO8608` (roads) and :class:`TabulatedSpectrum` (measured).
:func:`spectrum_from_name` builds one from a short name (``"german-low"``, ``"fra-6"``...).

Correlation engine
------------------
:math:`R_W` is computed for every spectrum by one engine with a stated error bound:

1. *Composite Gauss-Legendre quadrature* over the band, 12 nodes per panel.  The panels
   split the band at the knots of :math:`G` (band ends, segment breakpoints) and are
   graded so that each panel is at most 0.4 times as wide as the distance from its left
   end to the nearest complex singularity of :math:`G` (poles, or the branch point 0 of a
   power law), and at most :math:`8/|\\tau|_{max}` wide (at most 8 rad of
   :math:`\\Omega\\tau` per panel, about 1.5 nodes per radian).  Then
   :math:`G(\\Omega)e^{i\\Omega\\tau}` is analytic in the Bernstein ellipse
   :math:`\\rho = 5` of every panel (the nearest singularity lies outside
   :math:`\\rho \\ge 7.9`), where :math:`|e^{i\\Omega\\tau}| \\le e^{9.6}`; the classical
   bound :math:`\\tfrac{64}{15}\\,h\\,M\\rho^{-2n}/(\\rho^2-1)` (:math:`h` the half-width,
   :math:`M` the maximum modulus on the ellipse) gives a relative error of order 1e-12 of
   the variance, in practice 1e-15 (tests: against QUADPACK's QAWO to 1e-10 of the
   variance at many lags, for every spectrum).
2. For many lags, the quadrature is evaluated once on a uniform table
   :math:`\\tau_m = m\\delta`, :math:`\\delta = 0.125/\\Omega_{max}` (two BLAS products,
   no per-lag trigonometry) and interpolated by 10-point Lagrange polynomials.  Since
   :math:`R_W` is band limited, :math:`|R_W^{(10)}| \\le \\Omega_{max}^{10}\\sigma^2`
   and the interpolation error is at most
   :math:`\\sigma^2 (\\Omega_{max}\\delta)^{10} \\max_u|\\prod_r (u-r)|/10!`
   = 2.2e-13 :math:`\\sigma^2` (proven; :data:`INTERPOLATION_BOUND`).  1e6 lags take
   a fraction of a second; the table is cached on the object.
"""

from __future__ import annotations

import abc
import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._deprecation import legacy_call
from .._display import html_table
from .._memo import ArrayMemo
from .._validation import integer_at_least, positive, readonly
from .correlation import (
    CORRELATION_RTOL,
    GL_NODES,
    GL_OSCILLATION,
    GL_SINGULARITY,
    INTERPOLATION_BOUND,
    STENCIL,
    TABLE_STEP,
    cos_sum,
    cos_sum_uniform,
    interpolate_table,
    leggauss_nodes,
)
from .samples import IrregularitySamples

__all__ = ["Spectrum", "band_max", "band_from_wavelengths", "INTERPOLATION_BOUND", "CORRELATION_RTOL",
           "DEFAULT_N_FREQUENCIES", "COMPONENTS"]

#: the correlation tables (:func:`cos_sum_uniform`) of the last spectra seen, keyed on their
#: quadrature: a spectrum built again (every call of a random method with the default or a
#: named spectrum builds one) reuses its table, bit for bit
_uniform_table = ArrayMemo(cos_sum_uniform, maxsize=16)

#: Default number of frequencies of a sample when no path length is given.
DEFAULT_N_FREQUENCIES = 4096
#: Smallest number of frequencies of a sample.
MIN_N_FREQUENCIES = 16
#: Smallest number of frequencies chosen automatically (resolution of the band).
MIN_RESOLVED_FREQUENCIES = 1024
#: Automatic grids have a spacing of at most omega_min / CELLS_PER_OMEGA_MIN.
CELLS_PER_OMEGA_MIN = 8
#: Every grid used over a path has a period 2 pi / d_omega of at least this times the
#: path length (an explicit n_frequencies below it is refused).
MIN_PERIOD_TO_LENGTH = 2.0
#: Automatic grids have a period of at least this times the path length: the sample
#: covariance then follows R_W within about 0.4 % of the variance for lags up to the
#: path length (measured for paths of 100-500 m and every spectrum of vbi; 1.5-2 % with
#: a period of twice the path, the error falls as the square of the ratio).
PERIOD_TO_LENGTH = 4.0
#: Automatic grids over a path also keep the first-order cell error of the sample
#: covariance, tau d_omega^2 max(G) / 6 at tau = length, below this times the variance.
COVARIANCE_RTOL = 1e-3

COMPONENTS = ("vertical", "alignment")

def band_from_wavelengths(wavelengths) -> tuple[float, float]:
    """Validated (lambda_min, lambda_max) in metres, as a tuple of floats."""
    msg = (
        "wavelengths must be (lambda_min, lambda_max) in metres with "
        f"0 < lambda_min < lambda_max < inf, got {wavelengths!r}"
    )
    try:
        lo, hi = wavelengths
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise ValueError(msg) from None
    if isinstance(wavelengths, (str, bytes)) or not (
        math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi
    ):
        raise ValueError(msg)
    return lo, hi


class Spectrum(abc.ABC):
    """One-sided spectrum of a band-limited, zero-mean Gaussian irregularity field.

    Every method of vbi (ETDM, Monte Carlo, sampling for :func:`vbi.simulate`) accepts a
    :class:`Spectrum`.  Subclasses provide the band, the one-sided density inside it and
    its closed-form cumulative integral; everything else (variance, correlation of the
    band-limited field, samples, quadrature factors) is derived here.

    Units: frequencies in rad/m, densities in m^2/(rad/m) (one-sided), lags and lengths
    in m, variances in m^2.
    """

    # ------------------------------------------------------------ to implement
    @property
    @abc.abstractmethod
    def band(self) -> tuple[float, float]:
        """(omega_min, omega_max), rad/m: the frequencies the field contains."""

    @property
    @abc.abstractmethod
    def name(self) -> str:
        """Short name (as accepted by :func:`spectrum_from_name` where applicable)."""

    @abc.abstractmethod
    def _density(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        """One-sided density G (m^2/(rad/m)) at 1-D points inside the band."""

    @abc.abstractmethod
    def _cumulative(self, omega: NDArray[np.float64]) -> NDArray[np.float64]:
        """int_{omega_min}^{omega} G (m^2) at 1-D points inside the band (closed form)."""

    def _knots(self) -> NDArray[np.float64]:
        """Band ends and the points inside where G is not analytic (sorted)."""
        return np.array(self.band, dtype=np.float64)

    def _singularities(self) -> NDArray[np.complex128]:
        """Complex singularities of the analytic continuation of G (default: 0)."""
        return np.array([0j])

    # ------------------------------------------------------------ basic quantities
    @property
    def wavelengths(self) -> tuple[float, float]:
        """(lambda_min, lambda_max) = (2 pi / omega_max, 2 pi / omega_min), m."""
        a, b = self.band
        return (2.0 * math.pi / b, 2.0 * math.pi / a if a > 0.0 else math.inf)

    def _repr_html_(self) -> str:
        """Jupyter's view: the band, its wavelengths and the variance."""
        lo, hi = self.band
        rows = [("band Ω", f"{lo:.4g} – {hi:.4g} rad/m"),
                ("wavelengths", " – ".join(f"{w:.4g}" for w in self.wavelengths) + " m"),
                ("variance", f"{self.variance:.4g} m²"), ("std", f"{1e3 * self.std:.4g} mm")]
        return html_table(repr(self), rows, header=("", "value"))

    def one_sided_psd(self, omega: ArrayLike) -> NDArray[np.float64]:
        """One-sided power spectral density :math:`G(\\Omega)`, m^2/(rad/m).

        Parameters
        ----------
        omega : array_like, any shape
            Spatial angular frequency (rad/m); not modified.

        Returns
        -------
        ndarray, same shape as ``omega``
            :math:`G(\\Omega)` inside the band (ends included), 0 outside (also for
            :math:`\\Omega < 0`: the density is one-sided).

        Raises
        ------
        ValueError
            If ``omega`` contains NaN or infinite values.
        """
        w = np.asarray(omega, dtype=np.float64)
        if not np.all(np.isfinite(w)):
            raise ValueError("omega must contain only finite numbers (rad/m)")
        out = np.zeros(w.shape, dtype=np.float64)
        a, b = self.band
        inside = (w >= a) & (w <= b)
        if np.any(inside):
            out[inside] = self._density(w[inside])
        return out

    @property
    def variance(self) -> float:
        """Variance of the band-limited field, :math:`\\int_{band} G\\,d\\Omega` (m^2).

        Closed form (each subclass documents its own).
        """
        value = self.__dict__.get("_variance_cache")
        if value is None:
            value = float(self._cumulative(np.array([self.band[1]]))[0])
            object.__setattr__(self, "_variance_cache", value)
        return value

    @property
    def std(self) -> float:
        """Standard deviation of the band-limited field, :math:`\\sqrt{\\sigma^2}` (m)."""
        return math.sqrt(self.variance)

    # ------------------------------------------------------------ correlation
    def _resolution_edges(self, ratio: float = GL_SINGULARITY) -> NDArray[np.float64]:
        """Panel edges resolving G: knots, graded towards the complex singularities.

        Each panel [x, x + h] has h = ratio * (distance from x to the nearest
        singularity), so its half-width is at most ratio/2 / (1 - ratio/2) of the
        distance from its centre to any singularity (1/4 for ratio 0.4).
        """
        cache = self.__dict__.get("_edges_cache")
        if cache is None:
            cache = {}
            object.__setattr__(self, "_edges_cache", cache)
        if ratio not in cache:
            knots = self._knots()
            sing = self._singularities()
            edges = [float(knots[0])]
            for u, v in zip(knots[:-1], knots[1:]):
                x = float(u)
                while True:
                    d = float(np.min(np.abs(x - sing))) if sing.size else math.inf
                    if not d > 0.0:  # pragma: no cover - a singularity on a knot
                        raise RuntimeError(f"{self.name}: density singular at {x} rad/m")
                    h = ratio * d
                    if x + h >= v * (1.0 - 1e-12):
                        edges.append(float(v))
                        break
                    x += h
                    edges.append(x)
            cache[ratio] = np.array(edges)
        return cache[ratio]

    def _panels(self, tau_max: float, osc: float, ratio: float) -> tuple[NDArray, NDArray]:
        """(midpoints, half-widths) of the panels for lags up to ``tau_max``."""
        edges = self._resolution_edges(ratio)
        widths = np.diff(edges)
        m = np.maximum(1, np.ceil(widths * tau_max / osc)).astype(np.int64)
        sub = np.repeat(widths / m, m)
        start = np.repeat(edges[:-1], m)
        offset = np.arange(m.sum()) - np.repeat(np.cumsum(m) - m, m)
        return start + (offset + 0.5) * sub, 0.5 * sub

    def _gauss_rule(
        self, tau_max: float, n: int = GL_NODES, osc: float = GL_OSCILLATION, ratio: float = GL_SINGULARITY
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Composite Gauss-Legendre nodes (rad/m) and weights G * dw (m^2)."""
        mid, half = self._panels(tau_max, osc, ratio)
        x, w = leggauss_nodes(n)
        nodes = (mid[:, None] + half[:, None] * x[None, :]).reshape(-1)
        nodes = np.clip(nodes, *self.band)
        weights = (half[:, None] * w[None, :]).reshape(-1) * self._density(nodes)
        return nodes, weights

    def _rule_size(self, tau_max: float) -> int:
        edges = self._resolution_edges()
        m = np.maximum(1, np.ceil(np.diff(edges) * tau_max / GL_OSCILLATION))
        return int(GL_NODES * m.sum())

    def _table(self, tau_max: float) -> tuple[float, float, NDArray]:
        """(tau covered, step, values) of the cached correlation table, grown if needed."""
        cached = self.__dict__.get("_table_cache")
        if cached is not None and cached[0] >= tau_max:
            return cached
        step = TABLE_STEP / self.band[1]
        if cached is not None:
            tau_max = max(tau_max, 1.5 * cached[0])
        tau_max = max(tau_max, 64.0 * step)
        n_points = int(math.ceil(tau_max / step)) + STENCIL[-1] + 2
        nodes, weights = self._gauss_rule(n_points * step)
        values = _uniform_table(nodes, weights, step, n_points)  # shared by equal spectra
        cached = (tau_max, step, values)
        object.__setattr__(self, "_table_cache", cached)
        return cached

    def correlation(self, tau: ArrayLike) -> NDArray[np.float64]:
        """Correlation of the band-limited field,
        :math:`R_W(\\tau) = \\int_{band} G(\\Omega)\\cos\\Omega\\tau\\,d\\Omega` (m^2).

        Computed by the engine described in the module docstring (error below
        1e-12 of the variance); :math:`R_W(0)` is :attr:`variance` exactly.

        Parameters
        ----------
        tau : array_like, any shape
            Lag (m); not modified.

        Returns
        -------
        ndarray, same shape as ``tau``

        Raises
        ------
        ValueError
            If ``tau`` contains NaN or infinite values.
        """
        t = np.abs(np.asarray(tau, dtype=np.float64))
        if not np.all(np.isfinite(t)):
            raise ValueError("tau must contain only finite numbers (m)")
        flat = t.reshape(-1)
        if flat.size == 0:
            return np.zeros(t.shape)
        tau_max = float(flat.max())
        cached = self.__dict__.get("_table_cache")
        if cached is not None and cached[0] >= tau_max:
            out = interpolate_table(cached[2], cached[1], flat)
        else:
            step = TABLE_STEP / self.band[1]
            n_table = tau_max / step + 12.0
            direct_cost = 10.0 * flat.size * self._rule_size(tau_max)
            table_cost = 2.0 * n_table * self._rule_size(n_table * step) + 40.0 * flat.size
            if direct_cost <= table_cost:
                nodes, weights = self._gauss_rule(max(tau_max, 1e-300))
                out = cos_sum(nodes, weights, flat)
            else:
                _, step, values = self._table(tau_max)
                out = interpolate_table(values, step, flat)
        out[flat == 0.0] = self.variance
        return out.reshape(t.shape)

    def covariance(self, x1: ArrayLike, x2: ArrayLike | None = None) -> NDArray[np.float64]:
        """Covariance matrix :math:`R_W(x_{1,i} - x_{2,j})` (m^2).

        Parameters
        ----------
        x1 : array_like, shape (n1,)
            Positions (m); a scalar counts as one position.
        x2 : array_like, shape (n2,), optional
            Positions (m); defaults to ``x1``.

        Returns
        -------
        ndarray, shape (n1, n2)

        Raises
        ------
        ValueError
            If ``x1`` or ``x2`` is not one-dimensional.
        """
        a = np.atleast_1d(np.asarray(x1, dtype=np.float64))
        b = a if x2 is None else np.atleast_1d(np.asarray(x2, dtype=np.float64))
        if a.ndim != 1 or b.ndim != 1:
            raise ValueError("covariance expects one-dimensional position arrays x1, x2")
        return self.correlation(a[:, None] - b[None, :])

    def quadrature(
        self, length: float, rtol: float = 1e-10
    ) -> tuple[NDArray[np.float64], NDArray[np.float64], float]:
        """Nodes and weights with :math:`\\sum_k w_k\\cos\\Omega_k\\tau \\approx R_W(\\tau)`.

        For a covariance factor of the field at positions :math:`x_p` with
        :math:`|x_p - x_q| \\le` ``length``: the columns
        :math:`\\sqrt{w_k}\\cos\\Omega_k x_p` and :math:`\\sqrt{w_k}\\sin\\Omega_k x_p`
        (2K columns) give :math:`\\sum_k w_k\\cos\\Omega_k(x_p - x_q)`.

        Composite Gauss-Legendre rules of decreasing coarseness are tried, fewest nodes
        first; the first whose error is at most ``rtol * variance`` is returned.  The
        error is measured against :meth:`correlation` on the lags
        :math:`\\tau_s = s\\,\\delta`, :math:`\\delta = 0.5/\\Omega_{max}`, covering
        [0, length]: the difference of two band-limited functions is band limited, so by
        Bernstein's inequality its supremum is at most the largest sampled value divided
        by :math:`1 - \\delta\\Omega_{max}/2 = 3/4`; :data:`CORRELATION_RTOL` times the
        variance is added for the error of :meth:`correlation` itself.

        Parameters
        ----------
        length : float
            Largest lag (m), > 0: e.g. the path length of the axles.
        rtol : float, default 1e-10
            Target error relative to :attr:`variance`, >= 1e-11.

        Returns
        -------
        omega : ndarray, shape (K,)
            Nodes (rad/m), inside the band.
        weight : ndarray, shape (K,)
            Weights (m^2), >= 0.
        max_error : float
            Bound on :math:`\\max_{|\\tau|\\le length}|\\sum_k w_k\\cos\\Omega_k\\tau
            - R_W(\\tau)|` (m^2).  If no rule meets ``rtol`` (it always does for
            rtol >= 1e-11 in the spectra of vbi), the most accurate one is returned.

        Raises
        ------
        ValueError
            If ``length`` is not > 0 or ``rtol`` is below 1e-11.
        """
        length = positive("length", length, "m")
        rtol = positive("rtol", rtol)
        if rtol < 1e-11:
            raise ValueError(f"rtol must be a number >= 1e-11 (the accuracy of correlation), got {rtol!r}")
        # (nodes per panel, rad of Omega*length per panel, width / singularity distance)
        candidates = [(12, 24.0, 1.5), (16, 36.0, 1.5), (32, 72.0, 1.5), (24, 50.0, 1.2),
                      (24, 44.0, 1.0), (16, 28.0, 1.0), (GL_NODES, GL_OSCILLATION, GL_SINGULARITY)]
        rules = [self._gauss_rule(length, n, osc, ratio) for n, osc, ratio in candidates]
        step = 0.5 / self.band[1]
        n_lags = int(math.ceil(length / step)) + 1
        reference = self.correlation(step * np.arange(n_lags))
        variance = self.variance
        best = None
        for nodes, weights in sorted(rules, key=lambda r: r[0].size):
            approx = cos_sum_uniform(nodes, weights, step, n_lags)
            err = float(np.max(np.abs(approx - reference))) / 0.75 + CORRELATION_RTOL * variance
            if best is None or err < best[2]:
                best = (nodes, weights, err)
            if err <= rtol * variance:
                return nodes, weights, err
        return best

    # ------------------------------------------------------------ sampling
    def frequency_grid(
        self, length: float | None = None, *, n_frequencies: int | None = None
    ) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Frequencies and cell variances of the spectral representation.

        The band is cut into K cells of width :math:`\\Delta\\Omega = (\\Omega_{max} -
        \\Omega_{min})/K`; :math:`\\Omega_k` is the midpoint of cell k and
        :math:`w_k = \\int_{cell\\,k} G\\,d\\Omega` (closed form, :math:`\\to
        G(\\Omega_k)\\Delta\\Omega`), so :math:`\\sum_k w_k` is :attr:`variance` exactly.

        Choice of K (when ``n_frequencies`` is not given), the largest of three rules:
        the band is resolved,
        :math:`K \\ge 1024` and :math:`\\Delta\\Omega \\le \\Omega_{min}/8`; with a path
        ``length`` L the period of the samples is at least four times the path,
        :math:`2\\pi/\\Delta\\Omega \\ge 4L` (:data:`PERIOD_TO_LENGTH`); without
        ``length``, :math:`K \\ge 4096`.  Why: the sample covariance
        :math:`\\sum_k w_k\\cos\\Omega_k\\tau` is a midpoint rule for :math:`R_W`; by
        Poisson summation it is :math:`\\sum_m (-1)^m R_W(\\tau + 2\\pi m/\\Delta\\Omega)`
        up to the cell-resolution error, so a period P adds an artefact of size
        :math:`|R_W(P - \\tau)|` at lag :math:`\\tau`; with :math:`P \\ge 2L` it never
        reaches a lag within the path as a repeat of :math:`R_W(0)`, and with
        :math:`P \\ge 4L` the repeats are far away.  The remaining error is the cell
        resolution: its first-order term is at most
        :math:`\\tau\\,\\Delta\\Omega^2\\max G/6` (expand :math:`\\cos\\Omega\\tau` about
        the midpoint; :math:`\\int|G'| \\le 2\\max G` for a unimodal G), so with a path
        K is also large enough that this is at most :data:`COVARIANCE_RTOL` (1e-3) of
        the variance at :math:`\\tau = L`.  Measured: the sample covariance is within
        2e-4 to 4e-4 of the variance of :math:`R_W` for all lags up to L (paths of
        50-1000 m, every spectrum of vbi; K from 1700 to 28000).

        Parameters
        ----------
        length : float, optional
            Path length (m) the samples will be used over, > 0.
        n_frequencies : int, optional, keyword-only
            K (>= 16); with ``length``, it must give a period of at least 2L
            (:data:`MIN_PERIOD_TO_LENGTH`).

        Returns
        -------
        omega : ndarray, shape (K,)
            :math:`\\Omega_k` (rad/m), an arithmetic progression.
        weight : ndarray, shape (K,)
            :math:`w_k` (m^2).

        Raises
        ------
        ValueError
            If ``length`` is not > 0 or ``n_frequencies`` is below the minimum.
        """
        a, b = self.band
        width = b - a
        if length is not None:
            length = positive("length", length, "m")
            k_min = int(math.ceil(MIN_PERIOD_TO_LENGTH * length * width / (2.0 * math.pi)))
            k_auto = int(math.ceil(PERIOD_TO_LENGTH * length * width / (2.0 * math.pi)))
        if n_frequencies is not None:
            k = integer_at_least("n_frequencies", n_frequencies, MIN_N_FREQUENCIES)
            if length is not None and k < k_min:
                raise ValueError(
                    f"n_frequencies must be >= {k_min} for length = {length:g} m (period "
                    f"2 pi / d_omega >= {MIN_PERIOD_TO_LENGTH:g} x length), got {k}"
                )
        else:
            k = MIN_RESOLVED_FREQUENCIES
            if a > 0.0:
                k = max(k, int(math.ceil(CELLS_PER_OMEGA_MIN * width / a)))
            if length is None:
                k = max(k, DEFAULT_N_FREQUENCIES)
            else:
                # first-order cell error tau d_omega^2 G_max / 6 <= COVARIANCE_RTOL var at L
                d_max = math.sqrt(6.0 * COVARIANCE_RTOL * self.variance / (length * self._peak()))
                k = max(k, k_auto, int(math.ceil(width / d_max)))
        d = width / k
        omega = (a + 0.5 * d) + d * np.arange(k, dtype=np.float64)
        edges = a + d * np.arange(k + 1, dtype=np.float64)
        edges[0], edges[-1] = a, b
        weight = np.maximum(np.diff(self._cumulative(edges)), 0.0)
        return readonly(omega), readonly(weight)

    def _peak(self) -> float:
        """Largest one-sided density on the band (m^2/(rad/m)), from the GL nodes."""
        value = self.__dict__.get("_peak_cache")
        if value is None:
            nodes, _ = self._gauss_rule(0.0)
            value = float(max(np.max(self._density(nodes)), np.max(self._density(self._knots()))))
            object.__setattr__(self, "_peak_cache", value)
        return value

    @legacy_call(renamed={"seed": "rng"}, name="Spectrum.sample")
    def sample(
        self,
        n_samples: int,
        rng: int | np.random.Generator | np.random.SeedSequence | None,
        *,
        length: float | None = None,
        n_frequencies: int | None = None,
    ) -> IrregularitySamples:
        """Seeded sample functions by the spectral representation (Shinozuka-Deodatis).

        :math:`r(x) = \\sum_{k=1}^{K} a_k\\cos(\\Omega_k x + \\varphi_k)`,
        :math:`a_k = \\sqrt{2 w_k}` (one-sided: :math:`a_k \\approx
        \\sqrt{2 G(\\Omega_k)\\Delta\\Omega}`), phases :math:`\\varphi_k \\sim U[0, 2\\pi)`
        independent; grid and weights from :meth:`frequency_grid`.  The ensemble variance
        :math:`\\sum_k a_k^2/2` equals :attr:`variance`.

        Parameters
        ----------
        n_samples : int
            Number of sample functions S (>= 1).
        rng : int, Generator, SeedSequence or None
            For :func:`numpy.random.default_rng` (SPEC 7); the same value gives the same
            samples (a Generator is advanced). Before this release ``seed=``, still
            accepted with a DeprecationWarning.
        length : float, optional, keyword-only
            Path length (m): the period is at least four times this (twice with an
            explicit ``n_frequencies``).
        n_frequencies : int, optional, keyword-only
            K (see :meth:`frequency_grid`).

        Returns
        -------
        IrregularitySamples
            ``omega`` (K,), ``amplitude`` (K,), ``phase`` (S, K).

        Examples
        --------
        >>> import vbi
        >>> samples = vbi.German("low").sample(3, rng=0, length=500.0)
        >>> samples.phase.shape[0]
        3
        """
        n_samples = integer_at_least("n_samples", n_samples, 1)
        omega, weight = self.frequency_grid(length, n_frequencies=n_frequencies)
        rng = np.random.default_rng(rng)
        phase = rng.uniform(0.0, 2.0 * math.pi, size=(n_samples, omega.size))
        return IrregularitySamples(omega=omega, amplitude=np.sqrt(2.0 * weight), phase=phase)


def band_max(spectrum) -> float:
    """Upper end Ω_max of a spectrum's band.

    Parameters
    ----------
    spectrum : Spectrum
        Any spectrum (``band``), or an object with ``omega_max``.

    Returns
    -------
    float
        Ω_max, rad/m.

    Examples
    --------
    >>> vbi.track.band_max(vbi.Irregularity())
    10.0
    """
    band = getattr(spectrum, "band", None)
    return float(band[1]) if band is not None else float(spectrum.omega_max)
