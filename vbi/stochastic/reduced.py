"""Explicit dimension-reduced Monte Carlo of a nonlinear crossing.

The linear part of the coupled system (the vehicle with its linear stiffness K_lin of
(NV1), the bridge modes and the linear contact springs k) stays explicit; what is
nonlinear enters as a few local *pseudo-forces* p_j at each step t_j:

* h_e = (1 − α_e)·k_e·z_e, the hysteretic part of each Bouc–Wen element (E of them),
  acting on the vehicle as −a_e·h_e;
* for a nonlinear contact law, c_i = F_i − k_i·δ_i, the contact-force correction of each
  axle (n_axles of them): the linear spring carries k δ, the correction the rest; by the
  compatibility condition of the README (ETDM signs) it enters exactly like an extra
  irregularity c/k.

The local kinematic variables s = (Δ, δ) are linear in the irregularity and the
pseudo-forces,

    s = s_r + 𝒦 p,                                                                     (RD1)

with 𝒦 (n·m × n·m, m = E [+ n_axles]) block lower triangular (causality), so each sample
solves, step by step, only the m-dimensional nonlinear system

    p_j = 𝒩(s_j),   s_j = s_r,j + Σ_{p<j} 𝒦_{jp} p_p + 𝒦_{jj} p_j,                       (RD2)

𝒩 = (Bouc–Wen flow, contact correction), by the same Newton iteration and residual
scaling as the brute-force crossing (:mod:`vbi.solvers.crossing`), whose residual it
is: R_c = c − (F_law(δ) − kδ) = F − F_law(δ).

The columns of 𝒦 are the linear part's responses to unit pseudo-forces, and that is how
they are built (:meth:`ReducedCrossing.maps`, :func:`vbi.solvers.local_forces.unit_pseudo_force_responses`):
by marching unit pseudo-forces with the direct solver, one batch column per (step,
pseudo-force), never an N × N matrix. The recursion (RD2) needs them only through
``s_r,j + Σ_{p<j} 𝒦_{jp} p_p`` and 𝒦_{jj}: the first is exactly what the direct solver
predicts at t_j for the sample's own irregularity and pseudo-forces up to t_{j−1} (that
is the definition of the marched columns), and 𝒦_{jj} (m × m) has a closed form per step
(:class:`~vbi.solvers.local_forces.LocalForceMarch`, (LF1)). So :meth:`ReducedCrossing.simulate`
marches each batch once — predict, solve the m-dimensional (RD2) by Newton, finish the
step — at O(n) work and memory per sample, instead of the O(n²) history products with a
dense 𝒦 and the O((n·n_axles)²) explicit map of earlier releases. It is the same discrete
system as the brute-force Newton crossing, so the two agree sample by sample to the
Newton tolerance; the gain is the smaller Newton system (m = E unknowns per sample
instead of E + n_axles with the linear contact spring).
"""

from __future__ import annotations

import time
from collections.abc import Iterable

import numpy as np
from threadpoolctl import threadpool_limits

from .._deprecation import legacy_call
from .._progress import format_bytes, progress_bar, show_progress
from .._validation import integer_at_least, positive
from ..solvers.crossing import CrossingModel
from ..solvers.excitation import evaluate_profile
from ..solvers.local_forces import LocalForceMarch, UnitResponses, unit_pseudo_force_responses
from ..solvers.newton import NewtonConvergenceError, newton, raise_not_converged
from ..solvers.outputs import parse_outputs
from ..solvers.problem import Problem
from ..solvers.taps import OutputTaps
from ..track.registry import as_spectrum
from ..track.spectra import band_max
from .memory import available_memory
from .montecarlo import batch_irregularity, batch_seeds, batch_sums, combine_batches
from .statistics import Statistics

__all__ = ["ReducedCrossing", "ReducedResult", "reduced_monte_carlo"]


class ReducedResult(dict):
    """Histories from :meth:`ReducedCrossing.simulate`: name → ``(S, n + 1[, n_axles])``,
    plus ``element_deflection``, ``element_z``, ``element_force`` ``(S, n + 1, E)`` and
    ``newton_iterations`` (n + 1,) as attributes."""


class ReducedCrossing:
    """The dimension-reduced nonlinear crossing (RD1)–(RD2) of a problem.

    Parameters
    ----------
    problem : Problem
        A nonlinear (or linear) problem with wheels, zero start, no track, no tyre damping.
    outputs : iterable of str, optional
        Response names (:mod:`vbi.solvers.outputs`).
    max_memory : float, optional
        Bytes allowed for :meth:`maps` (default 70 % of the available memory); larger
        maps are refused with a ValueError.

    Raises
    ------
    ValueError
        If ``problem`` is not a Problem, is a problem of moving loads, has tyre damping or
        ``contact="rigid"`` (no spring for the Newton crossing), an output is unknown, or
        ``max_memory`` is not > 0.
    NotImplementedError
        For a problem with a track or with ``start="static"``.
    """

    def __init__(self, problem: Problem, outputs: Iterable[str] | None = None,
                 max_memory: float | None = None):
        if not isinstance(problem, Problem):
            raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
        self.max_memory = (0.7 * available_memory() if max_memory is None
                           else positive("max_memory", max_memory, "bytes"))
        specs = parse_outputs(problem, outputs)
        model = CrossingModel(problem)
        self.march = LocalForceMarch(problem, model)
        self.problem, self.specs, self.model = problem, specs, model
        self.n_steps, self.n_axles, self.n_elements = problem.n_steps, model.n_axles, model.n_elements
        self.m = self.march.m
        self.nonlinear_contact = self.march.nonlinear_contact
        self._taps = OutputTaps(problem, specs)

    # ------------------------------------------------------------------ the maps
    def maps(self, forces: bool = False) -> UnitResponses:
        """The reduced maps 𝒦 (and ∂F/∂p) of (RD1), by marching unit pseudo-forces.

        Not needed by :meth:`simulate` (which marches each sample instead); for inspection
        and for checking the reduction against the explicit map.

        Parameters
        ----------
        forces : bool
            Also the contact forces' responses ``(n, n_axles, n, m)``.

        Returns
        -------
        UnitResponses
            ``K`` (n, m, n, m): ∂s(t_j)/∂p(t_p) at ``K[j − 1, :, p − 1, :]``, s = (Δ, δ) in m
            per N; ``F`` in N per N, or None.

        Raises
        ------
        ValueError
            If the maps would need more than ``max_memory`` bytes.
        """
        nm = self.n_steps * self.m
        need = 8 * nm * (nm + (self.n_steps * self.n_axles if forces else 0)) + 16 * nm * (
            self.problem.vehicle.n_dof + self.problem.n_modes)
        if need > self.max_memory:
            raise ValueError(f"the reduced maps need about {need / 2**30:.1f} GiB for this problem "
                             f"(n = {self.n_steps} steps, {self.m} pseudo-forces per step), more than "
                             f"max_memory = {self.max_memory / 2**30:.1f} GiB")
        return unit_pseudo_force_responses(self.march, forces)

    # ------------------------------------------------------------------ one batch
    def simulate(self, profile, tol: float = 1e-10, max_iterations: int = 50) -> ReducedResult:
        """Histories of every output for a batch of irregularities.

        Parameters
        ----------
        profile : callable or array_like
            A callable r(x) (e.g. :class:`vbi.IrregularitySamples`) or values at the
            contact points ``(S, n + 1, n_axles)`` (or ``(S, n, n_axles)`` at t_1 … t_n), m;
            the taper window is applied as in :func:`vbi.simulate`.
        tol : float
            Newton's scaled residual tolerance, as for ``vbi.simulate(..., solver="newton")``.
        max_iterations : int
            Newton updates allowed per step.

        Returns
        -------
        ReducedResult
            The histories of every output, ``(S, n + 1[, n_axles])``.

        Raises
        ------
        ValueError
            If ``tol`` is not > 0, ``max_iterations`` < 1 or ``profile`` has the wrong shape.
        NewtonConvergenceError
            If Newton's method does not converge at some step.
        """
        tol = positive("tol", tol)
        max_iterations = integer_at_least("max_iterations", max_iterations, 1)
        problem, model, march = self.problem, self.model, self.march
        n, na, E, m = self.n_steps, self.n_axles, self.n_elements, self.m
        if (not callable(profile) and profile is not None and np.ndim(profile) >= 2
                and np.shape(profile)[-2:] == (n, na)):  # values at t_1 … t_n: r(t_0) never enters
            values = np.asarray(profile, dtype=float)
            profile = np.concatenate([np.zeros(values.shape[:-2] + (1, na)), values], axis=-2)
        r = evaluate_profile(problem, profile)
        if r.ndim == 2:
            r = r[None]
        S = r.shape[0]
        store = {s.name: np.zeros((S, n + 1, na) if s.kind in ("contact", "unloading") else (S, n + 1))
                 for s in self.specs}
        Dh, zh = np.zeros((S, n + 1, E)), np.zeros((S, n + 1, E))
        iters = np.zeros(n + 1, dtype=int)
        scale = model.scale if self.nonlinear_contact else model.scale[:E]
        law, contact = model.law, model.contact
        st = model.initial_state(S)
        taps = self._taps

        def record(j):
            for name, value in taps(st.veh, st.bri, st.F).items():
                store[name][:, j] = value

        record(0)
        p = np.zeros((S, m))
        with threadpool_limits(limits=1, user_api="blas"):  # small matrices, many steps
            for j in range(1, n + 1):
                pred = march.predict(j, st, r[:, j])
                known, Gj = pred.s_hat, march.G[j]  # s_j = known + p_j @ Gj

                def evaluate(x, sel, known=known, Gj=Gj, st=st):
                    s = known[sel] + x @ Gj
                    hl, dh, z = law(st.z[sel], st.D[sel], s[:, :E])
                    if self.nonlinear_contact:
                        cl, dc = contact.correction(s[:, E:])
                        N_, dN = np.concatenate([hl, cl], axis=1), np.concatenate([dh, dc], axis=1)
                    else:
                        N_, dN = hl, dh
                    return x - N_, dN, z  # the "Jacobian" I − diag(dN) 𝒦_jj, solved by march.newton_solver

                if self.nonlinear_contact:  # start from the linear contact spring (c = 0)
                    p[:, E:] = 0.0
                p, z, iters[j], _ = newton(
                    evaluate, p, scale, tol, max_iterations,
                    lambda active, err, it, j=j: raise_not_converged(j, j * problem.dt, active, err, tol,
                                                                     max_iterations, it),
                    solve=march.newton_solver(j))
                st = march.advance(j, st, pred, p, z)
                record(j)
                zh[:, j], Dh[:, j] = st.z, st.D
        out = ReducedResult(store)
        out.element_deflection, out.element_z = Dh, zh
        out.element_force = model.element_force(Dh, zh)
        out.newton_iterations = iters
        return out

    def bytes_per_sample(self) -> int:
        """Bytes one sample holds in :meth:`simulate`: the contact values, the output and
        element histories, the states and the Newton temporaries, about
        8·(n + 1)·(n_axles + 3·E + outputs·n_axles) + 8·(12·(DOFs + modes) + 4·m²).

        Returns
        -------
        int
            Bytes.
        """
        problem = self.problem
        return 8 * ((self.n_steps + 1) * (self.n_axles + 3 * self.n_elements + len(self.specs) * self.n_axles)
                    + 12 * (problem.vehicle.n_dof + problem.n_modes) + 4 * self.m * self.m)

    def samples_per_pass(self, budget: float = 2.0**28) -> int:
        """Samples one :meth:`simulate` call holds in ``budget`` bytes.

        Parameters
        ----------
        budget : float
            Bytes (default 256 MiB); each sample holds :meth:`bytes_per_sample`.

        Returns
        -------
        int
            >= 1.
        """
        return max(1, int(budget // self.bytes_per_sample()))


@legacy_call(positional=("n_samples", "seed", "outputs", "batch_size", "keep_samples", "tol",
                         "max_iterations"), renamed={"seed": "rng"}, name="reduced_monte_carlo")
def reduced_monte_carlo(problem: Problem, irregularity=None, *, n_samples: int = 1000, rng=0,
                        outputs: Iterable[str] | None = None, batch_size: int = 250,
                        keep_samples: bool = False, tol: float = 1e-10,
                        max_iterations: int = 50, progress: bool | None = None) -> Statistics:
    """Monte Carlo of a nonlinear crossing by the dimension-reduced recursion (RD1)–(RD2).

    The same samples as :func:`vbi.monte_carlo` for the same ``rng``, ``n_samples`` and
    ``batch_size`` (batch b from ``SeedSequence(rng).spawn(n_batches)[b]``), the same
    statistics (ddof = 1, batches combined in order); the crossing of every sample equals
    the brute-force Newton crossing to the Newton tolerance. The recursion's cost per
    step is mostly a fixed number of small array operations, so consecutive batches run
    as one pass of up to :meth:`ReducedCrossing.samples_per_pass` samples (256 MiB); each
    sample's Newton iteration is its own, so the grouping changes the results only by the
    rounding of the BLAS products (measured 1e-16 of the contact force).

    Parameters
    ----------
    problem : Problem
        The crossing, linear or nonlinear (Bouc–Wen vehicle elements, contact laws).
    irregularity : spectrum or str, optional
        Default Eq. 56 with the paper's parameters; a vbi spectrum or its name.
    n_samples : int
        Sample size N >= 2.
    rng : int, numpy.random.SeedSequence, numpy.random.Generator or None
        Root of the batches' streams, as in :func:`vbi.monte_carlo` (default 0). Before
        this release ``seed=``, still accepted with a DeprecationWarning.
    outputs : iterable of str, optional
        Response names (:mod:`vbi.solvers.outputs`).
    batch_size : int
        Samples per random stream (part of the definition of the sample set).
    keep_samples : bool
        Keep every sample's histories in ``Statistics.samples``.
    tol : float
        Newton's tolerance on the scaled residuals (see ``vbi.simulate(..., solver="newton")``).
    max_iterations : int
        Newton updates allowed per step.
    progress : bool, optional
        A progress bar over the samples, advanced per pass (``tqdm.auto``), its
        description the pass size and the memory a pass holds (at most 256 MiB, or one
        batch; :meth:`ReducedCrossing.bytes_per_sample`); default
        on in a terminal or a Jupyter kernel.

    Returns
    -------
    Statistics
        ``method = "reduced_monte_carlo"``; ``info`` holds the seed, the pseudo-forces
        per step, the Newton iterations and the set-up time (``build_time``: the step
        gains (LF1); no map of the whole history is built).

    Raises
    ------
    ValueError
        If ``problem`` is not a Problem, ``n_samples`` < 2, ``batch_size`` < 1, ``tol`` is
        not > 0, ``max_iterations`` < 1, an output is unknown, or the problem is one the
        reduced crossing refuses (:class:`ReducedCrossing`; among them ``contact="rigid"``,
        which :func:`vbi.monte_carlo` solves with ``solver="direct"``); all before any
        sample is drawn.
    NotImplementedError
        For a problem with a track or with ``start="static"``.
    NewtonConvergenceError
        If Newton's method does not converge at some step (naming the samples of the run).
    """
    start = time.perf_counter()
    if not isinstance(problem, Problem):
        raise ValueError(f"problem must be a vbi.Problem, got {type(problem).__name__}")
    irregularity = as_spectrum(irregularity)
    n_samples = integer_at_least("n_samples", n_samples, 2)
    batch_size = integer_at_least("batch_size", batch_size, 1)
    tol = positive("tol", tol)
    max_iterations = integer_at_least("max_iterations", max_iterations, 1)
    show_progress(progress)  # checks the value before any work
    problem.check_resolution(band_max(irregularity), stacklevel=4)  # the user, past legacy_call
    reduced = ReducedCrossing(problem, outputs)
    built = time.perf_counter() - start
    names = [s.name for s in reduced.specs]
    sizes = [min(batch_size, n_samples - i) for i in range(0, n_samples, batch_size)]
    seeds, entropy = batch_seeds(rng, len(sizes))
    # consecutive batches in one pass; each keeps its seed, samples and sums
    pass_size = max(batch_size, reduced.samples_per_pass())
    batches, max_iters, b = [], 0, 0
    per_pass = min(pass_size, n_samples)
    held = per_pass * reduced.bytes_per_sample()
    desc = f"reduced Monte Carlo, passes of {per_pass} samples (≈ {format_bytes(held)} per pass)"
    bar = progress_bar(n_samples, desc, progress, unit="sample")
    try:
        while b < len(sizes):
            end, total = b + 1, sizes[b]
            while end < len(sizes) and total + sizes[end] <= pass_size:
                total, end = total + sizes[end], end + 1
            group = range(b, end)
            drawn = [batch_irregularity(problem, irregularity, seeds[i], sizes[i]) for i in group]
            try:
                res = reduced.simulate(np.concatenate([r for r, _ in drawn]), tol, max_iterations)
            except NewtonConvergenceError as error:  # name the samples of the whole run
                raise NewtonConvergenceError(f"{error} (sample numbers count from sample {sum(sizes[:b])} "
                                             f"of the run, the first of batch {b})") from error
            max_iters = max(max_iters, int(res.newton_iterations.max()))
            start_row = 0
            for i, (_, n_frequencies) in zip(group, drawn):
                rows = slice(start_row, start_row + sizes[i])
                start_row += sizes[i]
                part = {name: res[name][rows] for name in names}
                batches.append(batch_sums(i, part, names, keep_samples, n_frequencies=n_frequencies))
            bar.update(total)
            b = end
    finally:
        bar.close()
    mean, std = combine_batches(batches)
    return Statistics(
        problem=problem, t=problem.t, mean=mean, std=std, method="reduced_monte_carlo", n_samples=n_samples,
        elapsed=time.perf_counter() - start,
        info={"seed": rng if isinstance(rng, (int, np.integer)) else None, "seed_entropy": entropy,
              "batch_size": batch_size, "pseudo_forces_per_step": reduced.m,
              "newton_tol": tol, "max_newton_iterations": max_iters, "build_time": built},
        samples=None if not keep_samples else {k: np.concatenate([b.samples[k] for b in batches])
                                               for k in names},
    )
