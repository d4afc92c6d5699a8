"""Benchmark: crossings with a ballasted track against the same crossings without one.

The cases (fixed so that everyone measures the same thing): the paper's conventional
coach, one car or a train of 8 (first axles 30 m apart), over one simply supported 32 m
span (EI = 2.8e11 N·m², 30 000 kg/m, 20 elements, 40 modes) or over five of them (the
scale case of ``bench_scale.py``, 200 modes); 300 km/h, Δt = 0.0025 s, approach 100 m,
taper 20 m, German low spectrum (1–120 m); ``vbi.Track.ballasted()`` with
``start="static"`` against no track (the wheel on the deck, rigid ground off it).

Measured, each in a fresh interpreter (``--case``) so that its peak resident memory
(ru_maxrss, about 100 MiB of it the interpreter, NumPy and SciPy) is its own:

* build: the problem's track structure (assembly, coupling to the modes, the banded and
  Schur Cholesky factors of K̂);
* one crossing by ``vbi.simulate(..., solver="direct")`` (a sample of the spectrum,
  evaluated along the axle tracks beforehand, as Monte Carlo does, and not timed);
* Monte Carlo, N samples in one batch (``vbi.monte_carlo(..., solver="direct")``);
* marching ETDM (``vbi.etdm(..., variant="marching", compression_rtol=1e-4)``, 2 threads),
  with and without the track. With a track every column of the covariance factor marches
  the whole structure (thousands of track DOFs), so the time grows as
  n_steps × columns × structure DOFs. Measured on reduced trains (1 and 2 cars over one
  span, 1 car over five); the 8-car cases are **extrapolated** from the largest measured
  train of the same bridge by that law (their steps, columns and DOFs computed, not
  marched), unless ``--measure-8`` marches them too. With ``--full-factor`` the compressed
  factor's error is measured on the 1-car, 1-span case against the full factor (max abs
  Δstd over the peak std).

Printed: the structure's size (DOFs: track, modes), the time per step, and the slowdown
against the crossing without a track. A second table: one crossing of the coach over one
span with each contact law (``contact="linear"``, ``"rigid"``, ``"loss"``, ``"hertz"``), with
the track against without (the Newton crossing for "loss" and "hertz"), the Newton updates
summed over the steps and the steps at which some wheel is off the rail; its last row,
"bouc-wen", is the coach with Bouc–Wen secondary suspensions (``vbi.BoucWen()``) on the
linear contact spring, Newton on the element and contact forces, from the zero start
with the track (the static start is refused for hysteretic elements). Nothing is
asserted.

Usage: python benchmarks/bench_track.py [--quick] [--markdown] [--out FILE] [--contact-only] [--etdm-only]
       [--full-factor] [--measure-8]
"""

from __future__ import annotations

import json
import subprocess
import sys

import _benchutil as bu

#: compression_rtol of marching ETDM (as in bench_scale.py)
COMPRESSION = 1e-4


def build(n_cars: int, n_spans: int, track: bool, contact: str = "linear"):
    import vbi

    hysteretic = contact == "bouc-wen"  # Bouc–Wen secondary suspensions, the linear contact spring
    coach = vbi.vehicle_model("conventional", secondary=vbi.BoucWen() if hysteretic else None)
    contact = "linear" if hysteretic else contact
    vehicle = coach if n_cars == 1 else vbi.Train.repeat(coach, n_cars, car_length=30.0)
    bridge = (vbi.Beam(32.0, 2.8e11, 3.0e4, n_elements=20) if n_spans == 1 else
              vbi.MultiSpanBeam(spans=[32.0] * n_spans, EI=2.8e11, mass_per_length=3.0e4,
                                continuous=False, n_elements_per_span=20))
    # Bouc–Wen elements on a track start from zero (the static start is refused for them)
    extra = dict(track=vbi.Track.ballasted(), start="zero" if hysteretic else "static") if track else {}
    if contact == "rigid":  # a rigid tie rings at 2Δt without numerical dissipation (ResolutionWarning)
        extra["rho_inf"] = 0.8
    problem = vbi.Problem(vehicle, bridge, speed=300 / 3.6, contact_stiffness=vbi.PAPER["k"].value,
                          dt=0.0025, approach=100.0, taper=20.0, contact=contact, **extra)
    point = "bridge_midspan" if n_spans == 1 else "span3_midspan"
    outputs = [point, point + "_acc", "contact_force"]
    return problem, vbi.German("low", wavelengths=(1.0, 120.0)), outputs


def run_case(kind: str, n_cars: int, n_spans: int, track: bool, n: int, contact: str = "linear") -> dict:
    """One analysis in this process; prints a JSON line (times, peak memory, sizes).

    ``kind``: "simulate", "monte_carlo", "etdm" (compressed factor), "etdm_full" (the
    full quadrature factor, its std saved for the comparison) or "size" (the sizes of a
    marching ETDM, steps, columns and DOFs, without marching).
    """
    import resource
    import time
    import warnings

    import vbi

    warnings.simplefilter("ignore", vbi.ResolutionWarning)
    t0 = time.perf_counter()
    problem, spectrum, outputs = build(n_cars, n_spans, track, contact)
    structure = problem.track_structure
    sizes = {"n_track": 0, "n_modes": problem.n_modes}
    if structure is not None:
        _ = structure.integrator  # the factorisation
        sizes = {"n_track": structure.n_track, "n_modes": structure.n_modes}
    t_build = time.perf_counter() - t0
    if kind == "size":
        from vbi.stochastic.covariance import covariance_columns

        _, info = covariance_columns(problem, spectrum, 1e-8, COMPRESSION)
        out = {"build": t_build, "n_steps": problem.n_steps, "columns": info["factor_columns"],
               "n_axles": problem.vehicle.n_axles, **sizes}
        print(json.dumps(out))
        return out
    if kind == "simulate":  # the sample along the axle tracks (chirp-z), not timed
        from vbi.stochastic.montecarlo import batch_irregularity, batch_seeds

        r, _ = batch_irregularity(problem, spectrum, batch_seeds(0, 1)[0][0], 1)
    t0 = time.perf_counter()
    extra = {}
    columns = 0
    if kind == "simulate":
        res = vbi.simulate(problem, r[0], solver="newton" if problem.is_nonlinear else "direct",
                           outputs=outputs)
        iterations = getattr(res, "newton_iterations", None)
        extra = {"newton": 0 if iterations is None else int(iterations.sum()),
                 "off": int(((res["contact_force"] + problem.vehicle.axle_loads) <= 0).any(axis=1).sum())}
    elif kind in ("etdm", "etdm_full"):
        stats = vbi.etdm(problem, spectrum, outputs=outputs, variant="marching",
                         compression_rtol=COMPRESSION if kind == "etdm" else None)
        columns = stats.info["factor_columns"]
    else:
        vbi.monte_carlo(problem, spectrum, n_samples=n, rng=0, solver="direct", outputs=outputs,
                        batch_size=n, progress=False)
    elapsed = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024
    out = {"build": t_build, "elapsed": elapsed, "peak": peak, "n_steps": problem.n_steps,
           "n_axles": problem.vehicle.n_axles, "columns": columns, **sizes, **extra}
    if kind in ("etdm", "etdm_full"):
        out["std"] = {k: v.ravel().tolist() for k, v in stats.std.items()}
    print(json.dumps(out))
    return out


def fresh(kind: str, n_cars: int, n_spans: int, track: bool, n: int, contact: str = "linear") -> dict:
    out = subprocess.run([sys.executable, __file__, "--case", kind, str(n_cars), str(n_spans),
                          str(int(track)), str(n), contact], capture_output=True, text=True, check=True)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    brief = {k: v for k, v in res.items() if k != "std"}
    print(f"  [{kind}, {n_cars} cars, {n_spans} spans, track={track}] {json.dumps(brief)}", file=sys.stderr,
          flush=True)
    return res


def main() -> None:
    p = bu.parser(__doc__.splitlines()[0])
    p.add_argument("--case", nargs=6, help=argparse_help())
    p.add_argument("--contact-only", action="store_true", help="only the table of contact laws")
    p.add_argument("--etdm-only", action="store_true", help="only the marching-ETDM table")
    p.add_argument("--full-factor", action="store_true",
                   help="also march the full factor (1 car, 1 span): the compression's error")
    p.add_argument("--measure-8", action="store_true",
                   help="also march the 8-car cases by ETDM with the track (long: tens of minutes)")
    args = p.parse_args()
    if args.case:
        kind, n_cars, n_spans, track, n, contact = args.case
        run_case(kind, int(n_cars), int(n_spans), bool(int(track)), int(n), contact)
        return
    report = bu.Report(args.markdown)
    report.line(bu.machine_line())
    if args.etdm_only:
        etdm_table(report, args)
        report.write(args.out)
        return
    n_mc = 50 if args.quick else 100
    cases = [] if args.contact_only else [(1, 1), (8, 1)] + ([] if args.quick else [(8, 5)])
    rows = []
    for n_cars, n_spans in cases:
        for kind, n in (("simulate", 1), ("monte_carlo", n_mc if n_spans == 1 else 20)):
            res = {track: fresh(kind, n_cars, n_spans, track, n) for track in (False, True)}
            with_track, without = res[True], res[False]
            label = f"{n_cars} car{'s' if n_cars > 1 else ''}, {n_spans} × 32 m"
            what = "simulate" if kind == "simulate" else f"Monte Carlo N = {n}"
            rows.append([label, what, with_track["n_steps"],
                         f"{with_track['n_track']} + {with_track['n_modes']}",
                         bu.fmt_s(with_track["build"]), bu.fmt_s(without["elapsed"]),
                         bu.fmt_s(with_track["elapsed"]),
                         f"{with_track['elapsed'] / with_track['n_steps'] * 1e3:.3g} ms",
                         f"{with_track['elapsed'] / without['elapsed']:.1f}",
                         bu.fmt_mib(without["peak"]), bu.fmt_mib(with_track["peak"])])
    if rows:
        report.heading("Crossings with and without a ballasted track (300 km/h, Δt = 0.0025 s)")
        report.table(["case", "analysis", "steps", "DOFs (track + modes)", "build", "no track", "track",
                      "per step", "slowdown", "peak mem, no track", "peak mem, track"], rows)
    rows = []
    linear = None
    for contact in ("linear", "rigid", "loss", "hertz", "bouc-wen"):
        res = {track: fresh("simulate", 1, 1, track, 1, contact) for track in (False, True)}
        linear = res[True]["elapsed"] if linear is None else linear
        rows.append([contact, res[True]["n_steps"], bu.fmt_s(res[False]["elapsed"]),
                     bu.fmt_s(res[True]["elapsed"]), f"{res[True]['elapsed'] / linear:.2f}",
                     res[False]["newton"], res[True]["newton"], res[False]["off"], res[True]["off"]])
    report.heading("One coach over one 32 m span: each contact law, with and without the track")
    report.table(["contact", "steps", "no track", "track", "track / linear track", "Newton, no track",
                  "Newton, track", "steps off, no track", "steps off, track"], rows)
    report.line(f"load(1 min) at the end = {bu.load_average():.2f}")
    if not args.contact_only:
        etdm_table(report, args)
    report.write(args.out)


def etdm_table(report, args) -> None:
    """Marching ETDM with the track: measured on reduced trains, extrapolated to 8 cars."""
    import numpy as np

    rows, per_unit, measured = [], {}, {}
    full = fresh("etdm_full", 1, 1, True, 0) if args.full_factor else None
    # measured: the largest reduced train of each bridge is the base of its extrapolation
    plan = {1: (1, 2, 8)} if args.quick else {1: (1, 2, 8), 5: (1, 8)}
    for n_spans, trains in plan.items():
        for n_cars in trains:
            label = f"{n_cars} car{'s' if n_cars > 1 else ''}, {n_spans} × 32 m"
            if n_cars == 8 and not args.measure_8:
                size = fresh("size", n_cars, n_spans, True, 0)
                dofs = size["n_track"] + size["n_modes"]
                work = size["n_steps"] * size["columns"] * dofs
                base_cars = max(c for c, s in measured if s == n_spans)
                predicted = per_unit[n_spans] * work
                rows.append([label, size["n_steps"], size["columns"],
                             f"{size['n_track']} + {size['n_modes']}",
                             "—", f"≈ {predicted / 60:.0f} min (extrapolated)", "—", "not measured",
                             f"{per_unit[n_spans] * 1e9:.3g} (of the {base_cars}-car case)"])
                continue
            base = fresh("etdm", n_cars, n_spans, False, 0)
            res = measured[n_cars, n_spans] = fresh("etdm", n_cars, n_spans, True, 0)
            dofs = res["n_track"] + res["n_modes"]
            unit = res["elapsed"] / (res["n_steps"] * res["columns"] * dofs)
            per_unit[n_spans] = unit  # the last (largest) measured train of this bridge
            rows.append([label, res["n_steps"], res["columns"], f"{res['n_track']} + {res['n_modes']}",
                         bu.fmt_s(base["elapsed"]), bu.fmt_s(res["elapsed"]),
                         f"{res['elapsed'] / base['elapsed']:.0f}", bu.fmt_mib(res["peak"]),
                         f"{unit * 1e9:.3g}"])
    comp = measured[1, 1]
    report.heading(f"Marching ETDM with the ballasted track (compression_rtol = {COMPRESSION:g}, 2 threads)")
    report.table(["case", "steps", "columns", "DOFs (track + modes)", "no track", "track", "slowdown",
                  "peak mem, track", "time / (steps · columns · DOFs) (ns)"], rows)
    if full is not None:
        err = max(float(np.max(np.abs(np.array(comp["std"][k]) - np.array(v))) / np.max(v))
                  for k, v in full["std"].items())
        report.line(f"1 car, 1 × 32 m: the full quadrature factor ({full['columns']} columns) took "
                    f"{bu.fmt_s(full['elapsed'])}; the compressed one ({comp['columns']} columns) "
                    f"{bu.fmt_s(comp['elapsed'])}, its std within {err:.1e} of the peak std (worst output).")
    report.line(f"load(1 min) at the end = {bu.load_average():.2f}")


def argparse_help() -> str:
    return "internal: KIND N_CARS N_SPANS TRACK N CONTACT (one case in this process)"


if __name__ == "__main__":
    main()
