"""Benchmark: a 55-speed ETDM sweep's store and assembly (serial, one process).

The sweep of ``bench_sweep.py`` (the paper's example, simplified model, 150, 155, …,
420 km/h, Δt = 0.02 s, ETDM, three outputs), serially:

* ``no store``: compute every point and assemble;
* ``store, fresh``: the same, writing every point's file (store format 3: the point's
  Dataset) into an empty store;
* ``store, resumed``: a rerun on the full store: every point read back from its file and
  the sweep assembled (no point computed) — the cost of the store and of the assembly;
* ``assembly only``: the assembly of the 55 points' Datasets already in memory
  (``vbi.studies.assembly.assemble``; skipped for a store of records, before store
  format 3).

Each is repeated 3 times (1 with ``--quick``): median and min; the Datasets of the
three sweeps are checked identical. Store size on disk is printed. The load average is
printed: the machine is shared.

Usage: python benchmarks/bench_sweep_store.py [--quick] [--markdown] [--out FILE]
"""

from __future__ import annotations

import shutil
import tempfile
import warnings
from pathlib import Path

import _benchutil as bu

import vbi
from vbi.studies.builds import SpeedBuild

SPEEDS = [150.0 + 5.0 * i for i in range(55)]  # km/h
OUTPUTS = ["bridge_midspan", "bridge_midspan_acc", "body_bounce_acc"]


def main() -> None:
    args = bu.parser(__doc__.splitlines()[0]).parse_args()
    warnings.simplefilter("ignore", vbi.ResolutionWarning)  # Δt = 0.02 s: the paper's, documented
    report = bu.Report(args.markdown)
    report.heading("Sweep store and assembly (55 speeds, ETDM, paper example, dt = 0.02 s, serial)")
    report.line(f"Machine: {bu.machine_line()}")
    load0 = bu.load_average()
    build = SpeedBuild("simplified", "km/h", "eq56", {"dt": 0.02})
    grid = {"speed": SPEEDS}
    n_rep = 1 if args.quick else 3

    def run(store=None):
        return vbi.sweep(build, grid, outputs=OUTPUTS, store=store, progress=False, units={"speed": "km/h"})

    vbi.sweep(build, {"speed": SPEEDS[:2]}, outputs=OUTPUTS, progress=False)  # warm-up
    root = Path(tempfile.mkdtemp(prefix="vbi-bench-store-"))
    try:
        plain_times, plain = bu.repeat(run, n_rep)
        fresh_times = []
        for i in range(n_rep):
            store = root / f"fresh{i}"
            times, fresh = bu.repeat(lambda: run(store), 1)
            fresh_times += times
        size = sum(p.stat().st_size for p in store.glob("*.nc"))
        resumed_times, resumed = bu.repeat(lambda: run(store), n_rep)
        points = _points_in_memory(store)
    finally:
        shutil.rmtree(root)
    rows = [["no store", bu.fmt_s(bu.median(plain_times)), bu.fmt_s(min(plain_times))],
            ["store, fresh (writes 55 files)", bu.fmt_s(bu.median(fresh_times)), bu.fmt_s(min(fresh_times))],
            ["store, resumed (reads 55 files, assembles)", bu.fmt_s(bu.median(resumed_times)),
             bu.fmt_s(min(resumed_times))]]
    if points is not None:
        from vbi.studies import assembly
        from vbi.studies.grid import SweepGrid

        g = SweepGrid(grid)
        xr = __import__("xarray")
        assembly_times, _ = bu.repeat(lambda: assembly.assemble(
            xr, g, points, "etdm", OUTPUTS, {}, 3.0, build, {"speed": "km/h"}), max(3, n_rep))
        rows.append(["assembly only (55 Datasets in memory)", bu.fmt_s(bu.median(assembly_times)),
                     bu.fmt_s(min(assembly_times))])
    report.table(["run", "median", "min"], rows)
    report.line(f"Store: {bu.fmt_mib(size)} in 55 files. Datasets identical (xarray .identical): no store = "
                f"fresh store: {plain.identical(fresh)}, = resumed: {plain.identical(resumed)}. "
                f"Load (1 min) at the start: {load0:.2f}, at the end: {bu.load_average():.2f}.")
    report.write(args.out)


def _points_in_memory(store: Path):
    """The store's point Datasets in speed order, as the sweep reads them; None for a store
    of records (before store format 3)."""
    import xarray as xr

    points = [xr.load_dataset(p, engine="h5netcdf") for p in store.glob("*.nc")]
    if not points or int(points[0].attrs.get("store_format", 0)) < 3:
        return None
    for p in points:
        for name in ("key", "point", "store_format"):
            del p.attrs[name]
    return sorted(points, key=lambda p: float(p["vehicle_speed"]))


if __name__ == "__main__":
    main()
