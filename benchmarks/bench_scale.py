"""Benchmark: ETDM at the scale of real trains — marching ETDM, Monte Carlo and PEM.

The case (fixed so that everyone measures the same thing):
    a train of 8 of the paper's conventional coaches, first axles 30 m apart (32 axles,
    80 DOFs); five simply supported 32 m spans, EI = 2.8e11 N·m², 30 000 kg/m, 20
    elements per span (200 modes), undamped; v = 300 km/h; Δt = 0.0025 s; German
    low-interference vertical spectrum, wavelengths 1–120 m; approach 100 m, taper 20 m;
    outputs: each span's mid-span deflection and acceleration, every car's body bounce
    acceleration, every axle's contact force. N = n_steps × n_axles ≈ 76 000 unknown
    contact forces: a dense ETDM would need ≈ 46 GB per N × N matrix.

Table A — the case by marching ETDM with the full quadrature factor (the default) and
    with the compressed factor (``compression_rtol``, the nonzero contact blocks), batched
    Monte Carlo (direct solver, N = 1000, seed 0) and PEM with the frequency count that
    ``rtol = 1e-2`` chooses (worst output, worst instant where ETDM's std exceeds 5 % of
    its peak), with its own error estimate. Agreement of the compressed ETDM: max over
    outputs and instants of |Δstd| / peak std of that output. Of Monte Carlo: max and RMS
    of |std_MC/std_ETDM − 1| over those instants, beside the standard error of a sample
    std, 1/√(2(N − 1)) = 2.2 %.
Table B — scaling of the compressed marching ETDM against the number of steps (Δt = 0.01,
    0.005, 0.0025 s) and the number of cars (1, 2, 4, 8, 16 at Δt = 0.005 s): steps n,
    factor columns q, time, time per step, peak memory and time / (n·q).

Table C — the reduced Monte Carlo of a nonlinear train (issue 22): 4 of the paper's
    conventional coaches with Bouc–Wen secondary suspensions (first axles 30 m apart, 16
    axles, E = 8 elements), three continuous 32 m spans (EI = 2.658e12 N·m², 6067 kg/m, 16
    elements per span, 94 modes), 20 m/s, Δt = 0.02 s (531 steps); outputs span 2's
    mid-span deflection, car 1's body bounce acceleration, every contact force; N = 1000,
    seed 0, batches of 250, Newton tolerance 1e-10, every sample kept. Brute force
    (:func:`vbi.monte_carlo`, Newton crossing) against :func:`vbi.reduced_monte_carlo`,
    each in its own interpreter: time, ratio, peak memory, and the largest difference of
    any sample of any output over that output's largest magnitude. Besides, the time of
    the reduced maps 𝒦 by marching unit pseudo-forces (:meth:`vbi.stochastic.ReducedCrossing.maps`),
    which the reduced Monte Carlo does not need. Aim printed, not asserted: ≥ 3× faster,
    samples equal to 1e-8.

Every run is a fresh interpreter (``--case``), so its peak resident memory (ru_maxrss,
including the interpreter, NumPy and SciPy, about 100 MiB) is its own. Aims printed,
not asserted: compressed ETDM ≤ 10 s and ≥ 3× faster than Monte Carlo, ≤ 1 GiB.

Usage: python benchmarks/bench_scale.py [--quick] [--markdown] [--out FILE] [--compression RTOL]
       [--tables ABC]
"""

from __future__ import annotations

import json
import subprocess
import sys

import _benchutil as bu

CASE = dict(n_cars=8, dt=0.0025)
#: compression_rtol of the compressed marching ETDM (its std within 1e-3 of the full
#: factor's peak on the scale case, see benchmarks/results.md)
COMPRESSION = 1e-4


def build(n_cars: int = 8, dt: float = 0.0025):
    import vbi

    coach = vbi.vehicle_model("conventional")
    train = vbi.Train.repeat(coach, n_cars, car_length=30.0)
    bridge = vbi.MultiSpanBeam(spans=[32.0] * 5, EI=2.8e11, mass_per_length=3.0e4, continuous=False,
                               n_elements_per_span=20)
    problem = vbi.Problem(train, bridge, speed=300 / 3.6, contact_stiffness=vbi.PAPER["k"].value, dt=dt,
                          approach=100.0, taper=20.0)
    outputs = ([f"span{i}_midspan" for i in range(1, 6)] + [f"span{i}_midspan_acc" for i in range(1, 6)]
               + [f"car{c}.body_bounce_acc" for c in range(1, n_cars + 1)] + ["contact_force"])
    return problem, vbi.German("low", wavelengths=(1.0, 120.0)), outputs


#: the reduced-Monte-Carlo train case of Table C
TRAIN_MC = dict(n_cars=4, dt=0.02)
TRAIN_MC_OUTPUTS = ["span2_midspan", "car1.body_bounce_acc", "contact_force"]


def build_train_mc(n_cars: int = 4, dt: float = 0.02):
    """The nonlinear train over three continuous spans of Table C."""
    import vbi

    car = vbi.vehicle_model("conventional", secondary=vbi.BoucWen())
    train = vbi.Train.repeat(car, n_cars, car_length=30.0)
    spans = vbi.MultiSpanBeam([32.0] * 3, 2.658069e12, 6067.0, continuous=True, n_elements_per_span=16)
    return vbi.Problem(train, spans, 20.0, vbi.PAPER["k"].value, dt)


def run_train_mc(kind: str, n_cars: int, dt: float, extra: dict) -> dict:
    """One Monte Carlo of Table C in this process (``kind`` "brute" or "reduced"); prints a
    JSON line and saves every sample to ``extra["save"]``."""
    import resource
    import time
    import warnings

    import numpy as np
    from threadpoolctl import threadpool_limits

    import vbi

    warnings.simplefilter("ignore", vbi.ResolutionWarning)
    problem = build_train_mc(n_cars, dt)
    kw = dict(n_samples=extra["n"], rng=0, outputs=TRAIN_MC_OUTPUTS, batch_size=250, keep_samples=True,
              tol=1e-10)
    t0, c0 = time.perf_counter(), time.process_time()
    with threadpool_limits(limits=1 if extra.get("blas1") else None, user_api="blas"):
        if kind == "brute":
            stats = vbi.monte_carlo(problem, progress=False, **kw)
        else:
            stats = vbi.reduced_monte_carlo(problem, progress=False, **kw)
    elapsed, cpu = time.perf_counter() - t0, time.process_time() - c0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out = {"elapsed": elapsed, "cpu": cpu, "peak": peak, "n_steps": problem.n_steps,
           "n_modes": problem.n_modes, "n_axles": problem.vehicle.n_axles}
    if kind == "reduced":
        out["m"] = stats.info["pseudo_forces_per_step"]
        out["build"] = stats.info["build_time"]
        rc = vbi.stochastic.ReducedCrossing(problem, TRAIN_MC_OUTPUTS)
        t0 = time.perf_counter()
        rc.maps()
        out["maps"] = time.perf_counter() - t0
    np.savez(extra["save"], **stats.samples)
    print(json.dumps(out))
    return out


def run_case(kind: str, n_cars: int, dt: float, extra: dict) -> dict:
    """One analysis in this process; prints a JSON line (time, peak memory, results)."""
    import resource
    import time
    import warnings

    import numpy as np

    import vbi

    warnings.simplefilter("ignore", vbi.ResolutionWarning)
    problem, spectrum, outputs = build(n_cars, dt)
    t0 = time.perf_counter()
    if kind in ("brute", "reduced"):
        return run_train_mc(kind, n_cars, dt, extra)
    if kind == "etdm":
        stats = vbi.etdm(problem, spectrum, outputs=outputs, variant="marching",
                         compression_rtol=extra.get("compression"))
    elif kind == "mcs":
        stats = vbi.monte_carlo(problem, spectrum, n_samples=extra["n"], rng=0, solver="direct",
                                outputs=outputs, progress=False)
    else:
        stats = vbi.pem(problem, spectrum, outputs=outputs, rtol=extra["rtol"])
    elapsed = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out = {"elapsed": elapsed, "peak": peak, "n_steps": problem.n_steps,
           "columns": stats.info.get("factor_columns", 0),
           "n_frequencies": stats.info.get("n_frequencies", 0),
           "error_estimate": stats.info.get("error_estimate", 0.0)}
    if extra.get("save"):
        np.savez(extra["save"], **{f"{k}__std": v for k, v in stats.std.items()})
    print(json.dumps(out))
    return out


def subprocess_case(kind: str, n_cars: int, dt: float, **extra) -> dict:
    cmd = [sys.executable, __file__, "--case", json.dumps([kind, n_cars, dt, extra])]
    line = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout.strip().splitlines()[-1]
    return json.loads(line)


def deviations(test: dict, ref: dict) -> tuple[float, float]:
    """(max, rms) of |test/ref − 1| over every output where ref > 5 % of its peak."""
    import numpy as np

    devs = []
    for name, r in ref.items():
        live = r > 0.05 * r.max()
        devs.append(np.abs(test[name][live] / r[live] - 1).ravel())
    d = np.concatenate(devs)
    return float(d.max()), float(np.sqrt(np.mean(d**2)))


def main() -> None:
    import os
    import tempfile

    import numpy as np

    p = bu.parser(__doc__.splitlines()[0])
    p.add_argument("--case", help=argparse_hidden())
    p.add_argument("--compression", type=float, default=COMPRESSION, help="compression_rtol of ETDM")
    p.add_argument("--tables", default="ABC", help="the tables to run, e.g. C (default ABC)")
    args = p.parse_args()
    if args.case:
        kind, n_cars, dt, extra = json.loads(args.case)
        run_case(kind, n_cars, dt, extra)
        return
    rep = bu.Report(args.markdown)
    rep.line(bu.machine_line())
    load_start = bu.load_average()
    tmp = tempfile.mkdtemp()

    def load(path):
        with np.load(path) as f:
            return {k.split("__")[0]: f[k] for k in f.files}

    if "A" in args.tables:
        rep.heading("A. 8 coaches over five 32 m spans at 300 km/h, Δt = 0.0025 s, German low")
        e = subprocess_case("etdm", **CASE, save=os.path.join(tmp, "etdm.npz"))
        ref = load(os.path.join(tmp, "etdm.npz"))
        c = subprocess_case("etdm", **CASE, compression=args.compression, save=os.path.join(tmp, "etdmc.npz"))
        comp = load(os.path.join(tmp, "etdmc.npz"))
        diff = max(float(np.abs(comp[k] - ref[k]).max() / ref[k].max()) for k in ref)
        n_mc = 200 if args.quick else 1000
        m = subprocess_case("mcs", **CASE, n=n_mc, save=os.path.join(tmp, "mcs.npz"))
        rows = [["marching ETDM, full factor (default)", f"{e['n_steps']} × 32", f"{e['columns']} columns",
                 bu.fmt_s(e["elapsed"]), bu.fmt_mib(e["peak"]), "—", f"{m['elapsed'] / e['elapsed']:.2f}×",
                 ""],
                [f"marching ETDM, compression_rtol = {args.compression:g}", f"{c['n_steps']} × 32",
                 f"{c['columns']} columns", bu.fmt_s(c["elapsed"]), bu.fmt_mib(c["peak"]),
                 f"max abs Δstd = {diff:.1e} of the peak", f"{m['elapsed'] / c['elapsed']:.2f}×",
                 f"{bu.aim(c['elapsed'], 10.0)}; "
                 f"≥ 3× {'met' if m['elapsed'] >= 3 * c['elapsed'] else 'MISSED'}"]]
        dmax, drms = deviations(load(os.path.join(tmp, "mcs.npz")), ref)
        rows.append([f"Monte Carlo, N = {n_mc}, direct", f"{m['n_steps']} × 32", f"{n_mc} samples",
                     bu.fmt_s(m["elapsed"]), bu.fmt_mib(m["peak"]),
                     f"max {dmax:.1%}, RMS {drms:.1%} (1 SE = {1 / np.sqrt(2 * (n_mc - 1)):.1%})", "1×", ""])
        q = subprocess_case("pem", **CASE, rtol=1e-2, save=os.path.join(tmp, "pem.npz"))
        pem_std = load(os.path.join(tmp, "pem.npz"))
        pmax, prms = deviations(pem_std, ref)
        pdiff = max(float(np.abs(pem_std[k] - ref[k]).max() / ref[k].max()) for k in ref)
        rows.append([f"PEM, rtol = 1e-2 (chose {q['n_frequencies']} frequencies)", f"{q['n_steps']} × 32",
                     f"{2 * q['n_frequencies']} columns", bu.fmt_s(q["elapsed"]), bu.fmt_mib(q["peak"]),
                     f"max {pmax:.2%}, RMS {prms:.2%}; max abs Δstd = {pdiff:.1e} of the peak "
                     f"(estimate {q['error_estimate']:.1e})", f"{m['elapsed'] / q['elapsed']:.2f}×", ""])
        rep.table(["analysis", "steps × axles", "size", "time", "peak memory", "std against ETDM",
                   "Monte Carlo time / this", "aim"], rows)

    if "B" in args.tables:
        rep.heading(f"B. Scaling of marching ETDM (compression_rtol = {args.compression:g})")
        rows = []
        dts = (0.01, 0.005) if args.quick else (0.01, 0.005, 0.0025)
        for dt in dts:
            r = subprocess_case("etdm", 8, dt, compression=args.compression)
            rows.append(["8 cars", f"{dt:g}", r["n_steps"], r["columns"], bu.fmt_s(r["elapsed"]),
                         f"{r['elapsed'] / r['n_steps'] * 1e3:.3g}", bu.fmt_mib(r["peak"]),
                         f"{r['elapsed'] / (r['n_steps'] * r['columns']) * 1e6:.3g}"])
        cars = (1, 2, 4, 8) if args.quick else (1, 2, 4, 8, 16)
        for n_cars in cars:
            r = subprocess_case("etdm", n_cars, 0.005, compression=args.compression)
            rows.append([f"{n_cars} cars", "0.005", r["n_steps"], r["columns"], bu.fmt_s(r["elapsed"]),
                         f"{r['elapsed'] / r['n_steps'] * 1e3:.3g}", bu.fmt_mib(r["peak"]),
                         f"{r['elapsed'] / (r['n_steps'] * r['columns']) * 1e6:.3g}"])
        rep.table(["train", "Δt (s)", "steps n", "columns q", "time", "time per step (ms)", "peak memory",
                   "time/(n·q) (µs)"], rows)
    if "C" in args.tables:
        train_mc(rep, tmp, load, 200 if args.quick else 1000)
    rep.line(f"Load average (1 min) at the start: {load_start:.2f}, at the end: {bu.load_average():.2f}.")
    rep.write(args.out)


def train_mc(rep, tmp: str, load, n: int) -> None:
    """Table C: brute-force against reduced Monte Carlo of the nonlinear train."""
    import os

    import numpy as np

    rep.heading(f"C. Reduced Monte Carlo of 4 nonlinear coaches over three continuous 32 m spans (N = {n})")
    b = subprocess_case("brute", **TRAIN_MC, n=n, save=os.path.join(tmp, "brute.npz"))
    b1 = subprocess_case("brute", **TRAIN_MC, n=n, blas1=True, save=os.path.join(tmp, "brute1.npz"))
    r = subprocess_case("reduced", **TRAIN_MC, n=n, save=os.path.join(tmp, "reduced.npz"))
    bs, rs = load(os.path.join(tmp, "brute.npz")), load(os.path.join(tmp, "reduced.npz"))
    diff = max(float(np.max(np.abs(rs[k] - bs[k])) / np.max(np.abs(bs[k]))) for k in bs)
    size = f"{b['n_steps']} steps, {b['n_modes']} modes, {b['n_axles']} axles"
    rows = []
    for label, x in (("brute force (vbi.monte_carlo, Newton crossing)", b),
                     ("brute force, BLAS on 1 thread", b1)):
        ratio, cratio = x["elapsed"] / r["elapsed"], x["cpu"] / r["cpu"]
        rows.append([label, size, bu.fmt_s(x["elapsed"]), bu.fmt_s(x["cpu"]), bu.fmt_mib(x["peak"]),
                     f"{ratio:.2f}× (CPU {cratio:.2f}×)", "—",
                     f"≥ 3× {'met' if ratio >= 3 else 'MISSED'}"])
    rows.append([f"reduced (vbi.reduced_monte_carlo, m = {r['m']} pseudo-forces per step; "
                 f"set-up {bu.fmt_s(r['build'])} of it)", size, bu.fmt_s(r["elapsed"]), bu.fmt_s(r["cpu"]),
                 bu.fmt_mib(r["peak"]), "1×", f"{diff:.1e}", f"1e-8 {'met' if diff <= 1e-8 else 'MISSED'}"])
    rep.table(["Monte Carlo", "size", "time", "CPU time", "peak memory", "brute / reduced",
               "max sample difference / peak", "aim"], rows)
    rep.line(f"Peak memory is the interpreter's (ru_maxrss) with every sample kept. The reduced maps "
             f"𝒦 ({r['n_steps'] * r['m']} × {r['n_steps'] * r['m']}) by marching unit pseudo-forces, "
             f"not needed by the reduced Monte Carlo: {bu.fmt_s(r['maps'])}.")


def argparse_hidden():
    import argparse

    return argparse.SUPPRESS


if __name__ == "__main__":
    main()
