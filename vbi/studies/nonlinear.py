"""Studies of nonlinear crossings: every method against brute-force Monte Carlo, contact loss.

* :func:`nonlinear_pair` — the paper's example twice, with linear and with Bouc–Wen
  secondary suspensions, otherwise identical;
* :func:`compare_methods` — standard deviations of the same outputs by linear ETDM and
  Monte Carlo of the linear vehicle, and by Gaussian-linearised ETDM, brute-force and
  dimension-reduced Monte Carlo of the hysteretic one (same seed, same samples);
* :func:`std_errors` / :func:`format_std_errors` — the errors of the ETDM curves against a
  Monte Carlo reference, as a table;
* :func:`contact_loss_study` — the probability that some wheel leaves the rail during the
  crossing, against speed: the Monte Carlo fraction of crossings with ``contact="loss"``
  (binomial standard error, Clopper–Pearson interval) beside the Gaussian point-in-time
  estimate max over t and axles of P[−F/G > 1] from linear ETDM.

SI units inside (m, s, N); probabilities are fractions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._deprecation import legacy_call
from .._validation import integer_at_least, positive
from ..elements.bouc_wen import BoucWen
from ..solvers.coupled import simulate
from ..solvers.problem import Problem, paper_problem
from ..stochastic.explicit import etdm
from ..stochastic.montecarlo import draw_samples, monte_carlo, seed_root
from ..stochastic.reduced import reduced_monte_carlo
from ..stochastic.statistics import Statistics
from ..track.registry import as_spectrum
from ..track.spectra import band_max
from .fidelity import resolving_dt

__all__ = ["COMPARISON_OUTPUTS", "METHOD_LABELS", "nonlinear_pair", "compare_methods", "std_errors",
           "format_std_errors", "ContactLossStudy", "contact_loss_study"]

#: Outputs of :func:`compare_methods` by default: ride comfort and wheel–rail force.
COMPARISON_OUTPUTS = ("body_bounce_acc", "contact_force")

#: Keys of the mapping :func:`compare_methods` returns, in drawing order.
METHOD_LABELS = ("linear ETDM", "linear MCS", "Gaussian-linearised ETDM", "brute-force MCS",
                 "dimension-reduced MCS")


def nonlinear_pair(model: str = "conventional", secondary: BoucWen | None = None, **problem_kwargs
                   ) -> tuple[Problem, Problem]:
    """The paper's example with linear and with Bouc–Wen secondary suspensions.

    Parameters
    ----------
    model : {"simplified", "conventional"}
    secondary : vbi.BoucWen, optional
        The hysteretic element of both secondary suspensions (default ``vbi.BoucWen()``:
        α = 0.5, Δ_y = 7.5 mm, n = 1); its stiffness is set to K_sz.
    **problem_kwargs
        Passed to :func:`vbi.paper_problem` (``speed`` m/s, ``dt`` s, ``approach`` and
        ``taper`` m, ...), the same for both.

    Returns
    -------
    (linear, nonlinear) : tuple of Problem
        ``nonlinear`` differs from ``linear`` only in its vehicle.

    Raises
    ------
    ValueError
        If ``secondary`` is not a :class:`vbi.BoucWen`, or ``problem_kwargs`` make the
        linear problem nonlinear (a contact law other than "linear").
    """
    secondary = BoucWen() if secondary is None else secondary
    if not isinstance(secondary, BoucWen):
        raise ValueError(f"secondary must be a vbi.BoucWen, got {type(secondary).__name__}")
    linear = paper_problem(model, **problem_kwargs)
    if linear.is_nonlinear:
        raise ValueError(f"the linear problem must be linear; got contact={linear.contact!r} "
                         f"(compare_methods needs contact='linear')")
    return linear, paper_problem(model, secondary=secondary, **problem_kwargs)


@legacy_call(renamed={"seed": "rng"}, name="compare_methods")
def compare_methods(linear: Problem, nonlinear: Problem, spectrum=None, n_samples: int = 200,
                    rng=0, outputs: Sequence[str] = COMPARISON_OUTPUTS,
                    batch_size: int = 500) -> dict[str, Statistics]:
    """Statistics of ``outputs`` by every method, linear vehicle against hysteretic one.

    Parameters
    ----------
    linear, nonlinear : Problem
        E.g. from :func:`nonlinear_pair`; ``nonlinear`` has Bouc–Wen elements and the linear
        contact law (the Gaussian linearisation does not linearise contact loss).
    spectrum : vbi spectrum or spectrum name, optional
        The irregularity (default Eq. 56).
    n_samples : int >= 2
        Monte Carlo sample size N of each Monte Carlo run.
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        The same seed for every Monte Carlo run: the three use the same N samples.
    outputs : sequence of str
    batch_size : int >= 1
        Samples per vectorised batch of the Monte Carlo runs.

    Returns
    -------
    dict label → Statistics, labels :data:`METHOD_LABELS`:
    ``"linear ETDM"`` and ``"linear MCS"`` (direct solver) of ``linear``;
    ``"Gaussian-linearised ETDM"`` (``etdm(..., linearization="gaussian")``),
    ``"brute-force MCS"`` (Newton in every step) and ``"dimension-reduced MCS"``
    (:func:`vbi.reduced_monte_carlo`) of ``nonlinear``. Each carries its
    wall-clock time in ``elapsed`` (s).

    Raises
    ------
    ValueError
        If ``linear`` is not linear, ``nonlinear`` has no Bouc–Wen elements or a nonlinear
        contact law, either is not a Problem, ``n_samples`` < 2 or ``batch_size`` < 1.
    """
    for name, p in (("linear", linear), ("nonlinear", nonlinear)):
        if not isinstance(p, Problem):
            raise ValueError(f"{name} must be a vbi.Problem, got {type(p).__name__}")
    if linear.is_nonlinear:
        raise ValueError("linear must be a linear problem (no Bouc–Wen elements, contact='linear')")
    if not nonlinear.is_nonlinear or nonlinear.contact != "linear":
        raise ValueError(f"nonlinear must have Bouc–Wen elements and contact='linear' "
                         f"(got is_nonlinear={nonlinear.is_nonlinear}, contact={nonlinear.contact!r})")
    n_samples = integer_at_least("n_samples", n_samples, 2)
    batch_size = integer_at_least("batch_size", batch_size, 1)
    spectrum = as_spectrum(spectrum)
    outputs = list(outputs)
    rng = seed_root(rng)  # one root for every run: the same samples, a Generator advanced once
    mc = dict(n_samples=n_samples, rng=rng, outputs=outputs, batch_size=batch_size)
    return {
        "linear ETDM": etdm(linear, spectrum, outputs=outputs),
        "linear MCS": monte_carlo(linear, spectrum, solver="direct", progress=False, **mc),
        "Gaussian-linearised ETDM": etdm(nonlinear, spectrum, outputs=outputs, linearization="gaussian"),
        "brute-force MCS": monte_carlo(nonlinear, spectrum, progress=False, **mc),
        "dimension-reduced MCS": reduced_monte_carlo(nonlinear, spectrum, **mc),
    }


def _curve(stats: Statistics, name: str, axle: int) -> np.ndarray:
    s = np.asarray(stats.std[name])
    return s[:, axle] if s.ndim == 2 else s


def std_errors(stats: Mapping[str, Statistics],
               pairs: Sequence[tuple[str, str]] = (("Gaussian-linearised ETDM", "brute-force MCS"),
                                                   ("linear ETDM", "brute-force MCS"),
                                                   ("linear ETDM", "linear MCS")),
               outputs: Sequence[str] | None = None, axle: int = 0, live: float = 0.05) -> list[dict]:
    """Errors of standard-deviation curves against a reference, one row per (output, pair).

    For curves σ(t_j) and σ_ref(t_j) (contact forces: axle ``axle``, 0 = the leading one):

    * ``rms``: rms_j σ / rms_j σ_ref − 1, the error of the r.m.s. over the run;
    * ``peak``: max_j σ / max_j σ_ref − 1, the error of the peak;
    * ``pointwise``: √(mean_j (σ/σ_ref − 1)²) over the instants where σ_ref exceeds
      ``live`` × its peak (the taper's start excluded).

    Parameters
    ----------
    stats : mapping label → Statistics (e.g. from :func:`compare_methods`)
    pairs : sequence of (label, reference label)
    outputs : sequence of str, optional
        Default: every output of the first reference.
    axle : int
    live : float in (0, 1)

    Returns
    -------
    list of dict with keys ``output``, ``method``, ``reference``, ``rms``, ``peak``,
    ``pointwise`` (fractions) and ``reference_rms`` (the reference's r.m.s. std, SI).

    Raises
    ------
    ValueError
        If ``live`` is not in (0, 1), or a label is missing from ``stats``.
    """
    for label, ref in pairs:
        for key in (label, ref):
            if key not in stats:
                raise ValueError(f"no statistics labelled {key!r}; available: {sorted(stats)}")
    live = positive("live", live)
    if live >= 1:
        raise ValueError(f"live must be in (0, 1), got {live!r}")
    outputs = list(stats[pairs[0][1]].std) if outputs is None else list(outputs)
    rows = []
    for name in outputs:
        for label, ref in pairs:
            s, r = _curve(stats[label], name, axle), _curve(stats[ref], name, axle)
            mask = r > live * r.max()
            rows.append(dict(
                output=name, method=label, reference=ref,
                rms=float(np.sqrt(np.mean(s**2)) / np.sqrt(np.mean(r**2)) - 1.0),
                peak=float(s.max() / r.max() - 1.0),
                pointwise=float(np.sqrt(np.mean((s[mask] / r[mask] - 1.0) ** 2))),
                reference_rms=float(np.sqrt(np.mean(r**2)))))
    return rows


def format_std_errors(rows: Sequence[Mapping]) -> str:
    """The rows of :func:`std_errors` as a fixed-width text table (percentages).

    Parameters
    ----------
    rows : sequence of mapping
        From :func:`std_errors`.

    Returns
    -------
    str
    """
    head = f"{'output':<17} {'method':<26} {'against':<17} {'r.m.s. std':>10} {'peak':>8} {'pointwise':>10}"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(f"{r['output']:<17} {r['method']:<26} {r['reference']:<17} {r['rms']:>+10.1%} "
                     f"{r['peak']:>+8.1%} {r['pointwise']:>10.1%}")
    return "\n".join(lines)


@dataclass(frozen=True)
class ContactLossStudy:
    """Probability of contact loss against speed (see :func:`contact_loss_study`).

    Made by :func:`contact_loss_study`; its fields are its constructor's parameters.

    Parameters
    ----------
    speeds, dt : (n_speeds,) ndarray
        Speed (m/s) and the time step used at it (s).
    n_samples : int
        Monte Carlo sample size N at every speed.
    lost : (n_speeds,) int ndarray
        Crossings (of N) in which some wheel left the rail (total contact force zero).
    probability, standard_error : (n_speeds,) ndarray
        p̂ = lost/N and its binomial standard error √(p̂(1 − p̂)/N).
    lower_95, upper_95 : (n_speeds,) ndarray
        Clopper–Pearson 95 % interval of p (upper_95 = 1 − 0.025^(1/N) when lost = 0).
    gaussian : (n_speeds,) ndarray
        Linear ETDM: max over t and axles of P[−F/G > 1] (a point-in-time probability).
    poisson, upcrossing_bound : (n_speeds,) ndarray
        Linear ETDM, first passage of −F/G above 1 at some step and axle
        (:meth:`vbi.Statistics.first_passage`): the Poisson estimate 1 − exp(−E[N⁺]) and the
        rigorous upper bound min(1, E[N⁺]), E[N⁺] the expected number of discrete
        upcrossings (by the lag-one covariances of ETDM).
    linear_lost : (n_speeds,) int ndarray or None
        Crossings of the linear-contact system with G + F < 0 somewhere (the same samples):
        equal to ``lost``, since the two systems coincide until the first lift-off.
    elapsed_mc, elapsed_etdm : (n_speeds,) ndarray
        Wall-clock times, s.
    """

    speeds: np.ndarray
    dt: np.ndarray
    n_samples: int
    lost: np.ndarray
    probability: np.ndarray
    standard_error: np.ndarray
    lower_95: np.ndarray
    upper_95: np.ndarray
    gaussian: np.ndarray
    poisson: np.ndarray
    upcrossing_bound: np.ndarray
    linear_lost: np.ndarray | None
    elapsed_mc: np.ndarray
    elapsed_etdm: np.ndarray

    def rows(self) -> list[str]:
        """A text table, one line per speed.

        Returns
        -------
        list of str
            A header, a rule, and one line per speed.
        """
        head = (f"{'v (m/s)':>8} {'dt (ms)':>8} {'MCS lost':>9} {'p_MCS':>7} {'SE':>7} "
                f"{'95 % interval':>17} {'ETDM Poisson':>13} {'ETDM bound':>11} "
                f"{'Gaussian max_t P[-F/G>1]':>25}")
        out = [head, "-" * len(head)]
        for i, v in enumerate(self.speeds):
            out.append(f"{v:8.1f} {1e3 * self.dt[i]:8.3f} {self.lost[i]:>4d}/{self.n_samples:<4d} "
                       f"{self.probability[i]:7.3f} {self.standard_error[i]:7.3f} "
                       f"[{self.lower_95[i]:6.3f}, {self.upper_95[i]:6.3f}] {self.poisson[i]:13.3g} "
                       f"{self.upcrossing_bound[i]:11.3g} {self.gaussian[i]:25.2e}")
        return out


@legacy_call(renamed={"seed": "rng"}, name="contact_loss_study")
def contact_loss_study(speeds: Sequence[float], model: str = "conventional", spectrum=None,
                       n_samples: int = 200, rng=0, approach: float = 60.0, taper: float = 20.0,
                       margin: float = 0.9, batch_size: int = 250, check_linear: bool = True,
                       tol: float = 1e-10) -> ContactLossStudy:
    """Probability that some wheel leaves the rail during a crossing, at each speed.

    At every speed v the paper's example (linear vehicle) is run with Δt = ``margin`` ×
    π/(2 v Ω_max), which resolves the band (model specification, "Time step and band"),
    on ``approach`` m of rigid track with the irregularity ``taper``-ed in (a clean start).

    * Monte Carlo: N crossings with ``contact="loss"`` (Eq. CL1, Newton in every step), the
      same seeded samples at every speed; a crossing counts as lost when some wheel's total
      force G + F reaches zero at some step (F ≤ −G·(1 − 1e-9)). Binomial standard error
      and Clopper–Pearson interval.
    * Gaussian: linear ETDM of the wheel unloading ratio −F/G, the largest over time and
      axles of P[−F/G > 1] (:meth:`vbi.Statistics.exceedance`). A point-in-time
      probability: it bounds the probability of losing contact at least once from below.
    * First passage from the same ETDM run (:meth:`vbi.Statistics.first_passage`): the
      expected number E[N⁺] of discrete upcrossings of −F/G through 1 over all steps and
      axles, from the means, standard deviations and lag-one covariances; min(1, E[N⁺])
      bounds the probability from above, 1 − exp(−E[N⁺]) is the Poisson estimate.

    Parameters
    ----------
    speeds : sequence of float > 0
        m/s.
    model : {"simplified", "conventional"}
    spectrum : vbi spectrum or spectrum name, optional
        Default Eq. 56 (Ω_max = 10 rad/m).
    n_samples : int >= 2
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        Seed of the samples, the same at every speed (a Generator is advanced once).
    approach, taper : float >= 0
        m.
    margin : float in (0, 1]
        Fraction of the largest resolving Δt.
    batch_size : int >= 1
    check_linear : bool
        Also run the linear-contact crossings and count G + F < 0 (``linear_lost``).
    tol : float > 0
        Newton tolerance of the contact-loss crossings.

    Returns
    -------
    ContactLossStudy

    Raises
    ------
    ValueError
        For no speeds or a speed not > 0, ``margin`` not in (0, 1], ``n_samples`` < 2 or
        ``batch_size`` < 1.
    """
    import time

    speeds = np.array([positive(f"speeds[{i}]", v, "m/s") for i, v in enumerate(speeds)])
    if speeds.size == 0:
        raise ValueError("speeds must list at least one speed (m/s)")
    margin = positive("margin", margin)
    if margin > 1:
        raise ValueError(f"margin must be in (0, 1] (a fraction of the resolving dt), got {margin!r}")
    n_samples = integer_at_least("n_samples", n_samples, 2)
    batch_size = integer_at_least("batch_size", batch_size, 1)
    spectrum = as_spectrum(spectrum)
    k = len(speeds)
    dts, lost, lin_lost = np.empty(k), np.zeros(k, dtype=int), np.zeros(k, dtype=int)
    gaussian, t_mc, t_etdm = np.empty(k), np.empty(k), np.empty(k)
    poisson, bound = np.empty(k), np.empty(k)
    rng = seed_root(rng)  # one root for every speed: the same samples, a Generator advanced once
    for i, v in enumerate(speeds):
        p = paper_problem(model, speed=float(v), dt=resolving_dt(float(v), band_max(spectrum), margin),
                          approach=approach, taper=taper)
        dts[i] = p.dt
        t0 = time.perf_counter()
        lin = etdm(p, spectrum, outputs=["wheel_unloading"])
        gaussian[i] = float(np.max(lin.exceedance("wheel_unloading", 1.0)))
        passage = lin.first_passage("wheel_unloading", 1.0)
        poisson[i], bound[i] = passage.poisson, passage.upper_bound
        t_etdm[i] = time.perf_counter() - t0
        t0 = time.perf_counter()
        loss = p.replace(contact="loss")
        G = p.vehicle.axle_loads
        samples = draw_samples(p, spectrum, n_samples, rng)
        x0 = p.axle_positions[0]
        for start in range(0, n_samples, batch_size):
            r = samples[start:start + batch_size].on_tracks(x0, p.speed * p.dt, p.n_steps + 1)
            F = simulate(loss, r, outputs=["contact_force"], tol=tol)["contact_force"]
            lost[i] += int(np.count_nonzero(np.any(F <= -G * (1.0 - 1e-9), axis=(1, 2))))
            if check_linear:
                F = simulate(p, r, solver="direct", outputs=["contact_force"])["contact_force"]
                lin_lost[i] += int(np.count_nonzero(np.any(F < -G, axis=(1, 2))))
        t_mc[i] = time.perf_counter() - t0
    prob = lost / n_samples
    se = np.sqrt(prob * (1.0 - prob) / n_samples)
    with np.errstate(invalid="ignore"):
        from scipy.stats import beta as beta_distribution  # here: scipy.stats is slow to import

        lower = np.where(lost > 0, beta_distribution.ppf(0.025, lost, n_samples - lost + 1), 0.0)
        upper = np.where(lost < n_samples, beta_distribution.ppf(0.975, lost + 1, n_samples - lost), 1.0)
    arrays = [speeds, dts, lost, prob, se, lower, upper, gaussian, poisson, bound, t_mc, t_etdm]
    if check_linear:
        arrays.append(lin_lost)
    for a in arrays:
        a.setflags(write=False)
    return ContactLossStudy(speeds=speeds, dt=dts, n_samples=n_samples, lost=lost, probability=prob,
                            standard_error=se, lower_95=lower, upper_95=upper, gaussian=gaussian,
                            poisson=poisson, upcrossing_bound=bound,
                            linear_lost=lin_lost if check_linear else None, elapsed_mc=t_mc,
                            elapsed_etdm=t_etdm)
