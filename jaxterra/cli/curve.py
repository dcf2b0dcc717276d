"""``jaxterra curve``: drawbar pull, torque and efficiency of a wheel or tire against slip.

The soil is a catalogue entry (``--soil NAME``, see ``jaxterra.catalogue.names()``) or explicit
SI values (``--c --phi-deg --k-c --k-phi --n --K``; explicit values also override single fields
of a catalogue entry). A rigid wheel by default; ``--inflation`` (and ``--carcass``) make it a
flexible tire. The table is printed as CSV (and written with ``--out``); ``--plot`` saves DP/W
against slip as a PNG.

Example::

    jaxterra curve --c 1000 --phi-deg 30 --k-c 5000 --k-phi 8e5 --n 1.0 --K 0.02 \\
        --radius 0.4 --width 0.3 --load 3000 --slip-min 0 --slip-max 0.8 --slip-steps 9
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys

_COLUMNS = ("slip", "sinkage_m", "entry_angle_deg", "vertical_force_N", "drawbar_pull_N",
            "dp_over_load", "torque_Nm", "thrust_N", "tractive_efficiency", "status")
_SOIL_FIELDS = ("c", "phi", "k_c", "k_phi", "n", "K")


def add_parser(sub) -> None:
    p = sub.add_parser("curve", help="wheel/tire performance curve against slip (CSV)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    s = p.add_argument_group("soil")
    s.add_argument("--soil", help="catalogue entry name")
    s.add_argument("--c", type=float, help="cohesion [Pa]")
    s.add_argument("--phi-deg", type=float, help="friction angle [deg]")
    s.add_argument("--k-c", type=float, help="cohesive modulus k_c [N/m^(n+1)]")
    s.add_argument("--k-phi", type=float, help="frictional modulus k_phi [N/m^(n+2)]")
    s.add_argument("--n", type=float, help="sinkage exponent [-]")
    s.add_argument("--K", type=float, help="shear deformation modulus [m]")
    g = p.add_argument_group("running gear")
    g.add_argument("--radius", type=float, required=True, help="wheel radius [m]")
    g.add_argument("--width", type=float, required=True, help="wheel width [m]")
    g.add_argument("--inflation", type=float, help="tire inflation pressure [Pa] (flexible tire)")
    g.add_argument("--carcass", type=float, default=0.0, help="carcass pressure [Pa] (default 0)")
    o = p.add_argument_group("operating points")
    o.add_argument("--load", type=float, required=True, help="vertical load [N]")
    o.add_argument("--slip-min", type=float, default=-0.2, help="first slip [-] (default -0.2)")
    o.add_argument("--slip-max", type=float, default=0.8, help="last slip [-] (default 0.8)")
    o.add_argument("--slip-steps", type=int, default=21, help="number of slips (default 21)")
    p.add_argument("--out", help="write the table to this CSV file")
    p.add_argument("--plot", help="save DP/W against slip to this PNG file")
    p.add_argument("--quiet", action="store_true", help="do not print the table")
    p.set_defaults(func=run)


def _soil(args):
    from ..soil import Soil

    values = {}
    if args.soil:
        from .. import catalogue

        base = catalogue.soil(args.soil, K=args.K, width=args.width)
        values = {f: float(getattr(base, f)) for f in _SOIL_FIELDS}
    explicit = {"c": args.c, "phi": None if args.phi_deg is None else math.radians(args.phi_deg),
                "k_c": args.k_c, "k_phi": args.k_phi, "n": args.n, "K": args.K}
    values.update({k: v for k, v in explicit.items() if v is not None})
    missing = [f for f in _SOIL_FIELDS if f not in values]
    if missing:
        flags = {"c": "--c", "phi": "--phi-deg", "k_c": "--k-c", "k_phi": "--k-phi", "n": "--n",
                 "K": "--K"}
        raise ValueError("soil incomplete: give --soil NAME or all of --c --phi-deg --k-c "
                         f"--k-phi --n --K (missing: {' '.join(flags[f] for f in missing)})")
    return Soil(**values)


def run(args) -> int:
    import jax.numpy as jnp
    import numpy as np

    from ..gear import FlexibleTire, RigidWheel
    from ..soil import check_range
    from ..status import describe
    from ..steady import performance_curve

    soil = _soil(args)
    if args.inflation is None:
        gear = RigidWheel(args.radius, args.width)
    else:
        gear = FlexibleTire(args.radius, args.width, args.inflation, args.carcass)
    check_range("curve", "slip_steps", args.slip_steps, lo=1, unit="[-]")
    check_range("curve", "slip_min", args.slip_min, lo=-1.0, hi=1.0, unit="[-]")
    check_range("curve", "slip_max", args.slip_max, lo=-1.0, hi=1.0, unit="[-]")
    slips = np.linspace(args.slip_min, args.slip_max, args.slip_steps)
    op = performance_curve(soil, gear, args.load, jnp.asarray(slips))

    rows = []
    for k in range(slips.size):
        rows.append({
            "slip": f"{float(op.slip[k]):.6g}",
            "sinkage_m": f"{float(op.sinkage[k]):.6g}",
            "entry_angle_deg": f"{math.degrees(float(op.entry_angle[k])):.6g}",
            "vertical_force_N": f"{float(op.vertical_force[k]):.6g}",
            "drawbar_pull_N": f"{float(op.drawbar_pull[k]):.6g}",
            "dp_over_load": f"{float(op.drawbar_pull[k]) / args.load:.6g}",
            "torque_Nm": f"{float(op.torque[k]):.6g}",
            "thrust_N": f"{float(op.thrust[k]):.6g}",
            "tractive_efficiency": f"{float(op.tractive_efficiency[k]):.6g}",
            "status": describe(int(op.status[k])),
        })
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=_COLUMNS, lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    if not args.quiet:
        sys.stdout.write(buf.getvalue())
    if args.out:
        with open(args.out, "w", newline="") as fh:
            fh.write(buf.getvalue())
    if args.plot:
        from ..plot.wheel import drawbar_pull_curve

        fig = drawbar_pull_curve(op, efficiency=True)
        fig.savefig(args.plot, dpi=120)
    return 0
