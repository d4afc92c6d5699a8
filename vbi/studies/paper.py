"""Studies built on the solvers: what the workbook's notebooks call.

* :func:`compare_models` — the deterministic comparison of Figs. 8–12;
* :func:`speed_sweep` — peak standard deviations against speed by ETDM;
* :func:`mc_convergence` — the Monte Carlo error against N, with ETDM as reference;
* :func:`table1_rows` — Table 1 from the shipped parameters.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from .._deprecation import legacy_call
from .._progress import tqdm
from .._validation import integer_at_least
from ..parameters import PAPER, VEHICLE_PARAMETER_NAMES
from ..solvers.coupled import SimulationResult, simulate
from ..solvers.problem import Problem, paper_problem
from ..stochastic.explicit import etdm
from ..stochastic.montecarlo import monte_carlo
from ..stochastic.statistics import Statistics
from ..track.irregularity import Irregularity

__all__ = ["compare_models", "speed_sweep", "mc_convergence", "table1_rows"]


def compare_models(profile, models: Sequence[str] = ("conventional", "simplified"),
                   solver: str = "iteration", **problem_kwargs) -> dict[str, SimulationResult]:
    """Run the paper example once per vehicle model on the same profile r(x).

    Parameters
    ----------
    profile : callable or IrregularitySamples
        The irregularity r(x), m (e.g. ``vbi.Irregularity().sample(1, rng=7)[0]``).
    models : sequence of {"conventional", "simplified"}
        The vehicle models.
    solver : str
        The engine of :func:`vbi.simulate`.
    **problem_kwargs
        Passed to :func:`vbi.paper_problem` (``speed`` m/s, ``dt`` s, …).

    Returns
    -------
    dict of str to SimulationResult
        Model → its crossing.
    """
    return {m: simulate(paper_problem(m, **problem_kwargs), profile, solver=solver)
            for m in models}


def speed_sweep(speeds: Iterable[float], models: Sequence[str] = ("conventional", "simplified"),
                outputs: Sequence[str] = ("bridge_midspan", "body_bounce", "body_bounce_acc"),
                irregularity: Irregularity | None = None, progress: bool = False,
                **problem_kwargs) -> dict[str, dict[str, np.ndarray]]:
    """Peak (over time) ETDM standard deviation of each output at each speed.

    Parameters
    ----------
    speeds : iterable of float
        Speeds, m/s.
    models : sequence of {"conventional", "simplified"}
        The vehicle models.
    outputs : sequence of str
        Output names.
    irregularity : Spectrum, optional
        Default Eq. 56.
    progress : bool
        Show a progress bar.
    **problem_kwargs
        Passed to :func:`vbi.paper_problem` (``dt`` s, ``approach`` m, …).

    Returns
    -------
    dict model → dict output → (n_speeds,) array
        Peak standard deviations, SI units.
    """
    speeds = [float(v) for v in speeds]
    out = {m: {name: np.empty(len(speeds)) for name in outputs} for m in models}
    jobs = [(m, i, v) for m in models for i, v in enumerate(speeds)]
    for m, i, v in tqdm(jobs, disable=not progress, desc="ETDM speed sweep", leave=False):
        stats = etdm(paper_problem(m, speed=v, **problem_kwargs), irregularity, outputs=outputs)
        for name in outputs:
            out[m][name][i] = stats.peak_std(name)
    return out


@legacy_call(renamed={"seed": "rng"}, name="mc_convergence")
def mc_convergence(problem: Problem, reference: Statistics, n_values: Sequence[int],
                   n_total: int = 4000, rng=0, solver: str = "direct",
                   outputs: Sequence[str] = ("bridge_midspan", "body_bounce", "body_bounce_acc"),
                   irregularity: Irregularity | None = None) -> dict[str, np.ndarray]:
    """RMS relative error of the Monte Carlo standard deviation against sample size N.

    ``n_total`` samples are run once; for each N they are split into
    ``n_total // N`` disjoint groups, and the error ``σ_MCS/σ_ETDM − 1`` is averaged in
    the RMS sense over the groups and over the instants where the reference standard
    deviation exceeds 5 % of its peak.

    Parameters
    ----------
    problem : Problem
        The problem.
    reference : Statistics
        ETDM statistics of the same problem.
    n_values : sequence of int
        Sample sizes N.
    n_total : int
        Samples run in all.
    rng : int, numpy.random.SeedSequence or numpy.random.Generator
        Seed of the samples.
    solver : str
        The engine of :func:`vbi.monte_carlo`.
    outputs : sequence of str
        Output names.
    irregularity : Spectrum, optional
        Default Eq. 56.

    Returns
    -------
    dict output → (len(n_values),) array
        RMS relative errors, dimensionless.

    Raises
    ------
    ValueError
        If ``n_total`` < 4, or an entry of ``n_values`` is < 2 or exceeds ``n_total``.
    """
    n_total = integer_at_least("n_total", n_total, 4)
    for n in n_values:
        if integer_at_least("n_values entries", n, 2) > n_total:
            raise ValueError(f"n_values entries must be <= n_total = {n_total}, got {n}")
    mc = monte_carlo(problem, irregularity, n_samples=n_total, rng=rng, solver=solver,
                     outputs=outputs, keep_samples=True, progress=False)
    errors = {}
    for name in outputs:
        ref = reference.std[name]
        live = ref > 0.05 * ref.max()
        h = mc.samples[name]
        err = []
        for n in n_values:
            groups = h[: (n_total // n) * n].reshape(n_total // n, n, -1)
            sd = groups.std(axis=1, ddof=1)[:, live]
            err.append(np.sqrt(np.mean((sd / ref[live] - 1.0) ** 2)))
        errors[name] = np.array(err)
    return errors


def table1_rows() -> list[list[str]]:
    """Table 1 (vehicle) and the other parameters of Section 6, as rows of strings.

    Returns
    -------
    list of list of str
        A header row, then one row per parameter: name, description, printed value,
        value used (SI), note.
    """
    rows = [["parameter", "description", "printed", "used (SI)", "note"]]
    names = list(VEHICLE_PARAMETER_NAMES) + ["k", "L", "EI", "rho_A", "n_elements", "beta",
                                             "chi", "gamma", "omega_max", "speed", "dt"]
    for name in names:
        p = PAPER[name]
        printed = "—" if p.printed is None else f"{p.printed:g} {p.printed_unit}".strip()
        note = p.note if len(p.note) < 60 else p.note[:57].rsplit(" ", 1)[0] + " …"
        rows.append([name, p.description, printed, f"{p.value:g} {p.unit}", note])
    return rows
