"""Benchmark: dense ETDM with a track against marching ETDM (issue 20).

The cases (small, as dense is for short runs): the paper's conventional coach on
``vbi.Track.ballasted()`` over an 8 m span (EI = 1e10 N·m², 10 000 kg/m, 4 elements,
3 modes), 50 m/s, approach and taper 1 m, from the static equilibrium, German low
spectrum (4–120 m), at Δt = 16 ms and 8 ms — the first is the case of
``tests/test_dense_track.py``. Both variants run on the same problem (the track structure
built beforehand, untimed), dense with ``rank_rtol=1e-14``, marching with
``factor_rtol=1e-10``; seven outputs (deck deflection and acceleration, contact forces,
rail, sleeper, body bounce and its acceleration).

Printed: steps, unknowns N, the structure's DOFs, wall time (min of 3, 1 with
``--quick``) and CPU time of each variant, and max over outputs and instants of
``abs(std_dense − std_marching)`` over the peak std. Nothing is asserted.

Usage: python benchmarks/bench_dense_track.py [--quick] [--markdown] [--out FILE]
"""

from __future__ import annotations

import time
import warnings

import _benchutil as bu
import numpy as np

import vbi

SPECTRUM = vbi.German("low", wavelengths=(4.0, 120.0))
OUTPUTS = ["bridge_midspan", "bridge@3.0_acc", "contact_force", "rail@4.0", "sleeper@-1.2",
           "body_bounce", "body_bounce_acc"]


def problem(dt: float) -> vbi.Problem:
    beam = vbi.Beam(8.0, 1.0e10, 1.0e4, n_elements=4, damping=0.02)
    return vbi.Problem(vbi.vehicle_model("conventional"), beam, speed=50.0, contact_stiffness=2e9, dt=dt,
                       approach=1.0, taper=1.0, track=vbi.Track.ballasted(), start="static", n_modes=3)


def timed(fn, n: int):
    """(least wall time, least CPU time, last result) of n calls."""
    walls, cpus, out = [], [], None
    for _ in range(n):
        w, c = time.perf_counter(), time.process_time()
        out = fn()
        walls.append(time.perf_counter() - w)
        cpus.append(time.process_time() - c)
    return min(walls), min(cpus), out


def main() -> None:
    args = bu.parser(__doc__.splitlines()[0]).parse_args()
    rep = bu.Report(args.markdown)
    n_rep = 1 if args.quick else 3
    rep.heading("Dense ETDM with a track against marching ETDM")
    rep.line(f"Machine: {bu.machine_line()}")
    rows = []
    for dt in (0.016, 0.008):
        p = problem(dt)
        _ = p.track_structure.integrator  # built beforehand, untimed
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            wd, cd, dense = timed(lambda: vbi.etdm(p, SPECTRUM, outputs=OUTPUTS, variant="dense",
                                                   rank_rtol=1e-14), n_rep)
            wm, cm, marching = timed(lambda: vbi.etdm(p, SPECTRUM, outputs=OUTPUTS, variant="marching",
                                                      factor_rtol=1e-10), n_rep)
        worst = max(float(np.max(np.abs(dense.std[o] - marching.std[o])) / np.max(marching.std[o]))
                    for o in OUTPUTS)
        rows.append([f"{dt:g}", p.n_steps, dense.info["n_unknowns"], p.track_structure.n_dof,
                     bu.fmt_s(wd), bu.fmt_s(cd), bu.fmt_s(wm), bu.fmt_s(cm), f"{worst:.1e}"])
    rep.table(["Δt (s)", "steps", "N", "structure DOFs", "dense wall", "dense CPU", "marching wall",
               "marching CPU", "max std difference / peak"], rows)
    rep.line(f"Load average (1 min) at the end: {bu.load_average():.2f}.")
    rep.write(args.out)


if __name__ == "__main__":
    main()
