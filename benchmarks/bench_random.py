"""Benchmark: random vibration by ETDM and by Monte Carlo, and how ETDM scales.

Table A — ETDM vs Monte Carlo on the paper example (v = 20 m/s, Δt = 0.02 s, 50 elements)
    ETDM for the simplified and the conventional model, and Monte Carlo with N = 1000
    samples (simplified model, seed 0) with the direct and the iteration solver, all for
    the figures' outputs ``bridge_midspan``, ``body_bounce``, ``body_bounce_acc``. Every
    timed call builds its problem (``paper_problem``) and runs the analysis; the SymPy
    lambdify is paid once by an untimed warm-up. ETDM: median of 3 (1 with ``--quick``);
    Monte Carlo: median of 2 (1 with ``--quick``). The paper's times (ETDM 20 s,
    MCS 1720 s, ``vbi.PAPER``) and the speed-up over them are printed beside.
    Agreement: max and rms over t of |std_MC/std_ETDM − 1| where std_ETDM > 5 % of its
    peak; the standard error of a sample std at N = 1000 is about 1/√(2(N − 1)) ≈ 2.2 %.

Table B — ETDM scaling (simplified model)
    Δt ∈ {0.02, 0.01, 0.005} s × n_elements ∈ {50, 100, 200}: steps n, unknowns
    N = n·n_axles, covariance rank, wall time (median of 3, 1 with ``--quick``; runs
    without tracemalloc) and peak memory (a separate run under ``tracemalloc``, which
    sees every NumPy allocation but not BLAS/LAPACK-internal buffers), beside
    ``vbi.etdm_memory_estimate``. ``--quick`` skips 200 elements × 0.005 s.

Table W — the paper example dense ETDM, warm
    ``vbi.etdm(vbi.paper_problem(), None, variant="dense")`` (the paper's spectrum, Eq. 56,
    and the default outputs) exactly as a user calls it a second time: a new Problem and a
    new spectrum every call, after two untimed calls (SymPy lambdify, and whatever the
    package keeps for equal inputs, :mod:`vbi._memo`). Median and minimum of 15 (5 with
    ``--quick``), and the least CPU (process) time of a call; the minimum is the one to
    compare on a shared machine. Printed twice: with the machine's BLAS threads and with
    one (``threadpoolctl``), since the two cores may be shared.

Aims printed (not asserted): ETDM ≤ 0.5 s per model at the paper example, ≤ 10 s at
Δt = 0.005 s; the warm dense call ≤ 0.12 s (issue 22).

Usage: python benchmarks/bench_random.py [--quick] [--markdown] [--out FILE] [--warm-only]
"""

from __future__ import annotations

import time
import tracemalloc

import _benchutil as bu
import numpy as np

import vbi

OUTPUTS = ("bridge_midspan", "body_bounce", "body_bounce_acc")


def _max_relative_difference(a: np.ndarray, b: np.ndarray) -> float:
    """max |a − b| / max |b|."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))
N_MC = 1000
DTS = (0.02, 0.01, 0.005)
ELEMENTS = (50, 100, 200)
AIM_PAPER, AIM_FINE = 0.5, 10.0
AIM_WARM = 0.12


# ------------------------------------------------------------------ the timed analyses
def run_etdm(model: str = "simplified", dt=None, n_elements=None):
    # the dense explicit map (Sections 5.1–5.4), which "auto" picks for the paper's example;
    # marching ETDM is measured by bench_scale.py
    return vbi.etdm(vbi.paper_problem(model, dt=dt, n_elements=n_elements), outputs=OUTPUTS, variant="dense")


def run_mc(solver: str):
    return vbi.monte_carlo(vbi.paper_problem("simplified"), n_samples=N_MC, rng=0,
                           solver=solver, outputs=OUTPUTS, progress=False)


def peak_memory(fn) -> int:
    """Peak bytes traced by tracemalloc while ``fn()`` runs (a separate, untimed run)."""
    tracemalloc.start()
    try:
        fn()
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


def std_disagreement(mc, ref, name: str, floor: float = 0.05) -> tuple[float, float]:
    """max_t and rms_t of |std_MC/std_ETDM − 1| where std_ETDM > floor·peak."""
    s_ref, s_mc = ref.std[name], mc.std[name]
    mask = s_ref > floor * s_ref.max()
    dev = s_mc[mask] / s_ref[mask] - 1.0
    return float(np.max(np.abs(dev))), float(np.sqrt(np.mean(dev**2)))


def fmt_agreement(mc, ref, name: str) -> str:
    worst, rms = std_disagreement(mc, ref, name)
    return f"{100 * worst:.1f} % / {100 * rms:.1f} %"


# ------------------------------------------------------------------ tables
def table_a(rep: bu.Report, quick: bool) -> None:
    n_etdm, n_mc = (1, 1) if quick else (3, 2)
    paper_etdm, paper_mcs = vbi.PAPER["etdm_time"].value, vbi.PAPER["mcs_time"].value
    run_etdm("simplified")  # warm-up: SymPy lambdify of both models
    run_etdm("conventional")
    rows, ref = [], {}
    for model in ("simplified", "conventional"):
        times, stats = bu.repeat(lambda: run_etdm(model), n_etdm)
        ref[model] = stats
        t = bu.median(times)
        rows.append([f"ETDM, {model}", f"median of {n_etdm}", bu.fmt_s(t), f"{paper_etdm:g} s",
                     f"{paper_etdm / t:.0f}×", bu.aim(t, AIM_PAPER)])
    mc = {}
    for solver in ("direct", "iteration"):
        times, stats = bu.repeat(lambda: run_mc(solver), n_mc)
        mc[solver] = stats
        t = bu.median(times)
        sweeps = f", ≤ {stats.info['max_sweeps_used']} sweeps" if solver == "iteration" else ""
        rows.append([f"Monte Carlo N = {N_MC}, {solver}{sweeps}", f"median of {n_mc}",
                     bu.fmt_s(t), f"{paper_mcs:g} s", f"{paper_mcs / t:.0f}×", "—"])

    rep.heading("Table A — ETDM vs Monte Carlo on the paper example "
                "(v = 20 m/s, Δt = 0.02 s, 50 elements)")
    rep.line(f"Outputs {', '.join(f'`{o}`' for o in OUTPUTS)}; each timed call includes "
             "`paper_problem` construction (SymPy lambdify warmed up beforehand). "
             "Monte Carlo: simplified model, seed 0.")
    rep.table(["analysis", "repeats", "wall time", "paper", "speed-up vs paper", "aim"], rows)

    se = 1 / np.sqrt(2 * (N_MC - 1))
    rep.line(f"Agreement with ETDM (simplified): max_t / rms_t of |std_MC/std_ETDM − 1| over "
             f"the instants where std_ETDM > 5 % of its peak; one standard error of a sample "
             f"std at N = {N_MC} is {100 * se:.1f} %. Last row: the two Monte Carlo solvers' "
             "std, max_t |difference| / peak.")
    agree = [[f"Monte Carlo, {s}"] + [fmt_agreement(mc[s], ref["simplified"], o) for o in OUTPUTS]
             for s in mc]
    agree.append(["Monte Carlo direct vs iteration"] +
                  [f"{_max_relative_difference(mc['direct'].std[o], mc['iteration'].std[o]):.1e}"
                   for o in OUTPUTS])
    rep.table(["comparison"] + [f"`{o}`" for o in OUTPUTS], agree)


def table_b(rep: bu.Report, quick: bool) -> None:
    n_rep = 1 if quick else 3
    rows = []
    for dt in DTS:
        for ne in ELEMENTS:
            if quick and dt == DTS[-1] and ne == ELEMENTS[-1]:
                continue
            times, stats = bu.repeat(lambda: run_etdm(dt=dt, n_elements=ne), n_rep)
            peak = peak_memory(lambda: run_etdm(dt=dt, n_elements=ne))
            problem = vbi.paper_problem("simplified", dt=dt, n_elements=ne)
            t = bu.median(times)
            rows.append([f"{dt:g}", ne, problem.n_steps, stats.info["n_unknowns"],
                         stats.info["covariance_rank"], bu.fmt_s(t), bu.fmt_mib(peak),
                         bu.fmt_mib(vbi.etdm_memory_estimate(problem, len(OUTPUTS))),
                         bu.aim(t, AIM_FINE) if dt == DTS[-1] else
                         (bu.aim(t, AIM_PAPER) if dt == DTS[0] and ne == 50 else "—")])
    rep.heading("Table B — ETDM scaling (simplified model)")
    rep.line(f"Wall time: median of {n_rep} run(s) without tracemalloc, problem construction "
             "included; peak memory: a separate run under `tracemalloc` (NumPy allocations; "
             "BLAS/LAPACK work buffers not seen).")
    rep.table(["Δt (s)", "elements", "n_steps", "N unknowns", "cov. rank", "wall time",
               "peak memory", "vbi estimate", "aim"], rows)


def run_warm_dense():
    """The paper example's dense ETDM as a user calls it: new Problem, the paper's spectrum."""
    return vbi.etdm(vbi.paper_problem(), None, variant="dense")


def table_w(rep: bu.Report, quick: bool) -> None:
    from threadpoolctl import threadpool_limits

    n_rep = 5 if quick else 15
    run_warm_dense()  # SymPy lambdify; the kept eigen-solve, correlation table and factor
    run_warm_dense()
    rows = []
    for label, limit in (("machine's BLAS threads", None), ("1 BLAS thread", 1)):
        cpu = []

        def timed():
            c0 = time.process_time()
            out = run_warm_dense()
            cpu.append(time.process_time() - c0)
            return out

        with threadpool_limits(limits=limit, user_api="blas"):
            times, stats = bu.repeat(timed, n_rep)
        t_min, t_med = min(times), bu.median(times)
        rows.append([f"paper example dense ETDM, warm ({label})", f"{n_rep}", bu.fmt_s(t_med),
                     bu.fmt_s(t_min), bu.fmt_s(min(cpu)), stats.info["n_unknowns"],
                     stats.info["covariance_rank"], bu.aim(t_min, AIM_WARM)])
    rep.heading("Table W — the paper example dense ETDM, warm")
    rep.line("`vbi.etdm(vbi.paper_problem(), None, variant=\"dense\")`, default outputs, a new "
             "Problem and spectrum per call, after two untimed calls.")
    rep.line("CPU: the least process time of one call (all threads); on a loaded machine the wall time "
             "of one BLAS thread approaches it only when a core is free.")
    rep.table(["analysis", "repeats", "median", "min", "CPU (min)", "N unknowns", "cov. rank", "aim (min)"],
              rows)


def main() -> None:
    p = bu.parser(__doc__.splitlines()[0])
    p.add_argument("--warm-only", action="store_true", help="only Table W (the warm dense call)")
    args = p.parse_args()
    rep = bu.Report(args.markdown)
    rep.heading("Random vibration: ETDM and Monte Carlo")
    rep.line(f"Machine: {bu.machine_line()}")
    table_w(rep, args.quick)
    if not args.warm_only:
        table_a(rep, args.quick)
        table_b(rep, args.quick)
    rep.line(f"Load average (1 min) at the end: {bu.load_average():.2f}.")
    rep.write(args.out)


if __name__ == "__main__":
    main()
