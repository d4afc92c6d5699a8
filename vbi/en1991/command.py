"""``vbi en1991``: the EN 1991-2 dynamic check of a simply supported span from the shell.

Example::

    vbi en1991 --span 20 --f1 4.5 --v-max 350 --out check.nc

runs HSLM-A1 … A10 by moving forces over a 20 m prestressed-concrete span with
f₁ = 4.5 Hz (μ = 20 t/m unless ``--mass`` is given; EI follows from f₁), writes the
Dataset to ``check.nc`` (netCDF-4, read it with ``vbi.load_sweep`` or
``xarray.load_dataset``) and prints a pass/fail table. Needs ``vbi[studies]``.
"""

from __future__ import annotations

import math
import time


def add_parser(sub) -> None:
    """Register the ``en1991`` subcommand on an argparse subparsers object."""
    from .limits import DECK_TYPES
    from .structural_damping import MATERIALS

    p = sub.add_parser(
        "en1991",
        help="EN 1991-2 dynamic check of a simply supported span (HSLM-A1 ... A10)",
        description=__doc__.split("\n\n")[1].strip() if __doc__ else None,
    )
    p.add_argument("--span", type=float, required=True, help="span L, m")
    p.add_argument("--f1", type=float, required=True, help="first natural frequency, Hz (sets EI)")
    p.add_argument(
        "--v-max", type=float, required=True, help="maximum line speed, km/h (speeds to 1.2 times it)"
    )
    p.add_argument("--mass", type=float, default=2.0e4, help="mass per length, kg/m (default 20000)")
    p.add_argument(
        "--material",
        default="prestressed_concrete",
        choices=MATERIALS,
        help="EN 1991-2 Table 6.6 bridge type (default prestressed_concrete)",
    )
    p.add_argument("--damping", type=float, help="modal damping ratio (default: Table 6.6 for --material)")
    p.add_argument("--deck", default="ballasted", choices=DECK_TYPES, help="track form (default ballasted)")
    p.add_argument("--no-added-damping", action="store_true", help="no delta zeta of EN 1991-2 eq. (6.13)")
    p.add_argument(
        "--train",
        help="a catalogue vehicle (vbi.vehicle_catalogue(), or ice3, shinkansen) run "
        "as a train of --cars instead of HSLM-A1 ... A10",
    )
    p.add_argument("--cars", type=int, default=8, help="cars of --train (default 8)")
    p.add_argument("--relative-step", type=float, default=0.0025, help="speed step dv/v (default 0.0025)")
    p.add_argument("--alpha", type=float, default=1.0,
                   help="LM71 classification factor alpha, EN 1991-2 6.3.2(3) (default 1.0)")
    p.add_argument("--out", help="netCDF file to write (e.g. check.nc)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing --out")
    p.add_argument("--workers", type=int, help="run on a local Dask cluster with this many worker processes")


def run(args, parser) -> int:
    """Run ``vbi en1991`` from parsed arguments; errors go through ``parser.error``."""
    from pathlib import Path

    from .._parallel import local_cluster, require_studies
    from ..bridges import Beam, ModalDamping
    from ..vehicles import catalogue_train
    from .check import check_summary, dynamic_check
    from .speeds import check_speeds
    from .structural_damping import damping as table_6_6

    client = cluster = None
    try:
        if args.out is not None:
            require_studies("h5netcdf", "vbi en1991 --out")
            if Path(args.out).exists() and not args.overwrite:
                raise ValueError(f"--out {args.out!r} exists; pass --overwrite to replace it")
        for name, what in (
            ("span", "the span, m"),
            ("f1", "the first natural frequency, Hz"),
            ("v_max", "the maximum line speed, km/h (EN 1991-2 6.4.6.2(1))"),
            ("mass", "the mass per length, kg/m"),
        ):
            value = getattr(args, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"--{name.replace('_', '-')} must be {what} > 0, got {value:g}")
        zeta = table_6_6(args.span, args.material) if args.damping is None else args.damping
        EI = (2 * args.span**2 * args.f1 / math.pi) ** 2 * args.mass
        # the moving forces use the span's exact modes; the elements only carry the damping ratios
        bridge = Beam(args.span, EI, args.mass, n_elements=10, damping=ModalDamping(zeta))
        trains = None if args.train is None else [catalogue_train(args.train, args.cars)]
        v_max = args.v_max / 3.6
        if args.workers is not None:
            distributed = require_studies("distributed", "vbi en1991 --workers")
            if args.workers < 1:
                raise ValueError(f"--workers must be an integer >= 1, got {args.workers}")
            cluster = local_cluster(args.workers)
            client = distributed.Client(cluster)
        start = time.perf_counter()
        ds = dynamic_check(
            bridge,
            trains=trains,
            speeds=check_speeds(v_max, args.relative_step),
            v_max=v_max,
            deck=args.deck,
            added_damping=not args.no_added_damping,
            material=args.material,
            alpha=args.alpha,
            client=client,
        )
        elapsed = time.perf_counter() - start
        if args.out is not None:
            ds.to_netcdf(args.out, engine="h5netcdf")  # what vbi.load_sweep reads
    except (ValueError, ImportError) as exc:
        parser.error(str(exc))
    finally:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    print(
        f"L = {args.span:g} m, f1 = {args.f1:g} Hz, mu = {args.mass:g} kg/m, EI = {EI:.4g} N m^2, "
        f"zeta = {zeta:.4g} ({args.material}); {ds.sizes['train']} trains x {ds.sizes['speed']} speeds "
        f"(40 m/s to {1.2 * args.v_max:g} km/h) in {elapsed:.1f} s"
    )
    print(check_summary(ds))
    if args.out is not None:
        print(f"wrote {args.out}")
    return 0
