"""Benchmark: one deterministic crossing of the paper example.

What is measured
    ``vbi.simulate(problem, r, solver)`` for solver ∈ {"direct", "iteration"} and model ∈
    {"simplified", "conventional"}: ``problem = vbi.paper_problem(model)`` (v = 20 m/s,
    Δt = 0.02 s, 50 beam elements), ``r = vbi.Irregularity().sample(1, rng=0)[0]``,
    default outputs (every DOF, accelerations, mid-span, contact forces).

How
    * cold start: a fresh ``python`` subprocess per (model, solver) times ``import vbi``
      and then ``paper_problem(model)`` + the first ``simulate`` (which pay the SymPy
      lambdify, the beam eigen-solve and the problem's cached contact-point modes);
    * warm: in this process, one warm-up call, then the median and min of 7 repeats
      (3 with ``--quick``) with ``time.perf_counter`` on the same problem;
    * the iteration solver's sweep count, and the largest difference between the two
      solvers' ``bridge_midspan`` and ``body_bounce_acc`` relative to the peak |value|.

The aims (direct ≤ 0.1 s, iteration ≤ 0.5 s, warm) are printed beside the numbers;
nothing is asserted.

Usage: python benchmarks/bench_deterministic.py [--quick] [--markdown] [--out FILE]
"""

from __future__ import annotations

import json
import subprocess
import sys

import _benchutil as bu
import numpy as np

import vbi

MODELS = ("simplified", "conventional")
SOLVERS = ("direct", "iteration")
AIMS = {"direct": 0.1, "iteration": 0.5}
COMPARED = ("bridge_midspan", "body_bounce_acc")

_COLD_CODE = """
import json, sys, time
t0 = time.perf_counter()
import vbi
t1 = time.perf_counter()
p = vbi.paper_problem(sys.argv[1])
r = vbi.Irregularity().sample(1, rng=0)[0]
vbi.simulate(p, r, solver=sys.argv[2])
t2 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "first": t2 - t1}))
"""


def cold_start(model: str, solver: str) -> dict[str, float]:
    """Import time and construction + first simulate, in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", _COLD_CODE, model, solver],
                         capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def warm_times(problem, profile, solver: str, n_repeat: int):
    """One warm-up call, then n_repeat timed calls; (times, last result)."""
    vbi.simulate(problem, profile, solver=solver)
    return bu.repeat(lambda: vbi.simulate(problem, profile, solver=solver), n_repeat)


def max_rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    """max_t |a − b| / max_t |b|."""
    return float(np.max(np.abs(a - b)) / np.max(np.abs(b)))


def main() -> None:
    args = bu.parser(__doc__.splitlines()[0]).parse_args()
    n_repeat = 3 if args.quick else 7
    rep = bu.Report(args.markdown)
    rep.heading("Deterministic crossing (paper example: v = 20 m/s, Δt = 0.02 s, 50 elements)")
    rep.line(f"Machine: {bu.machine_line()}")

    profile = vbi.Irregularity().sample(1, rng=0)[0]
    rows, agreement = [], []
    for model in MODELS:
        problem = vbi.paper_problem(model)
        results = {}
        for solver in SOLVERS:
            cold = cold_start(model, solver)
            times, res = warm_times(problem, profile, solver, n_repeat)
            results[solver] = res
            med = bu.median(times)
            rows.append([model, solver, problem.n_steps, res.sweeps,
                         bu.fmt_s(cold["import"]), bu.fmt_s(cold["first"]),
                         bu.fmt_s(med), bu.fmt_s(min(times)), bu.aim(med, AIMS[solver])])
        agreement.append([model] + [f"{max_rel_diff(results['iteration'][k], results['direct'][k]):.1e}"
                                    for k in COMPARED])

    rep.line(f"Warm: median and min of {n_repeat} repeats after one warm-up call. "
             "Cold: fresh interpreter, `import vbi`, then `paper_problem(model)` + first "
             "`simulate` (SymPy lambdify, beam eigen-solve, contact-point mode shapes).")
    rep.table(["model", "solver", "steps", "sweeps", "cold: import vbi",
               "cold: problem + 1st simulate", "warm median", "warm min", "aim (warm median)"],
              rows)
    rep.line("Solver agreement, max_t |iteration − direct| / max_t |direct| "
             "(iteration tol = 1e-10):")
    rep.table(["model"] + [f"`{k}`" for k in COMPARED], agreement)
    rep.line(f"Load average (1 min) at the end: {bu.load_average():.2f}.")
    rep.write(args.out)


if __name__ == "__main__":
    main()
