"""``jaxterra curve``: drawbar pull, torque and efficiency of a wheel or tire against slip.

The soil is a catalogue entry (``--soil NAME``, see ``jaxterra.catalogue.names()``) or explicit
SI values (``--c --phi-deg --k-c --k-phi --n --K``; explicit values also override single fields
of a catalogue entry). A rigid wheel by default; ``--inflation`` (and ``--carcass``) make it a
flexible tire. The table is printed as CSV (and written with ``--out``); ``--plot`` saves DP/W
and the tractive efficiency against slip as a PNG.

Output CSV: one row per slip; every header carries its unit, ``name [unit]`` ([-]
dimensionless): slip [-], sinkage [m], entry_angle [deg], vertical_force [N], drawbar_pull [N],
drawbar_pull_coefficient [-] (DP/W), torque [N m], thrust [N], tractive_efficiency [-]
(DP v / (T omega), in [0, 1]; empty where DP <= 0, where it is not defined), status (words of
jaxterra.status). Points that did not converge keep their row and status and are counted on
stderr; they are left out of the plot.

Example::

    jaxterra curve --c 1000 --phi-deg 30 --k-c 5000 --k-phi 8e5 --n 1.0 --K 0.02 \\
        --radius 0.4 --width 0.3 --load 3000 --slip-min 0 --slip-max 0.8 --slip-steps 9
    jaxterra curve --soil lete_sand --K 0.01 --radius 0.3 --width 0.15 --load 1500 --quiet \\
        --out curve.csv
"""

from __future__ import annotations

import argparse
import math
import sys

from ._common import (
    SOIL_OPTIONS,
    add_soil_options,
    bounded,
    csv_text,
    finite_float,
    output_file,
    write_text,
)

_COLUMNS = ("slip [-]", "sinkage [m]", "entry_angle [deg]", "vertical_force [N]",
            "drawbar_pull [N]", "drawbar_pull_coefficient [-]", "torque [N m]", "thrust [N]",
            "tractive_efficiency [-]", "status")
#: most slips in one curve (each is one steady-state solve)
MAX_SLIP_STEPS = 10_000
_SOIL_FIELDS = ("c", "phi", "k_c", "k_phi", "n", "K")


def add_parser(sub) -> None:
    p = sub.add_parser("curve", help="wheel/tire performance curve against slip (CSV)",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    s = p.add_argument_group("soil")
    s.add_argument("--soil", help="catalogue entry name")
    add_soil_options(s)
    g = p.add_argument_group("running gear")
    g.add_argument("--radius", type=finite_float, required=True, help="wheel radius [m]")
    g.add_argument("--width", type=finite_float, required=True, help="wheel width [m]")
    g.add_argument("--inflation", type=finite_float,
                   help="tire inflation pressure [Pa] (flexible tire)")
    g.add_argument("--carcass", type=finite_float, default=0.0,
                   help="carcass pressure [Pa] (default 0)")
    o = p.add_argument_group("operating points")
    o.add_argument("--load", type=finite_float, required=True, help="vertical load [N]")
    o.add_argument("--slip-min", type=bounded(float, -1.0, 1.0), default=-0.2,
                   help="first slip [-] in [-1, 1] (default -0.2)")
    o.add_argument("--slip-max", type=bounded(float, -1.0, 1.0), default=0.8,
                   help="last slip [-] in [-1, 1] (default 0.8)")
    o.add_argument("--slip-steps", type=bounded(int, 1, MAX_SLIP_STEPS), default=21,
                   help=f"number of slips, 1 to {MAX_SLIP_STEPS} (default 21)")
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
        flags = {field: flag for flag, field, _ in SOIL_OPTIONS}
        raise ValueError("soil incomplete: give --soil NAME or all of --c --phi-deg --k-c "
                         f"--k-phi --n --K (missing: {' '.join(flags[f] for f in missing)})")
    return Soil(**values)


def run(args) -> int:
    import jax.numpy as jnp
    import numpy as np

    from ..gear import FlexibleTire, RigidWheel
    from ..plot._units import defined_efficiency, failed_note
    from ..status import describe
    from ..steady import performance_curve

    output_file(args.out, "--out")
    output_file(args.plot, "--plot")
    soil = _soil(args)
    if args.inflation is None:
        gear = RigidWheel(args.radius, args.width)
    else:
        gear = FlexibleTire(args.radius, args.width, args.inflation, args.carcass)
    slips = np.linspace(args.slip_min, args.slip_max, args.slip_steps)
    op = performance_curve(soil, gear, args.load, jnp.asarray(slips))

    eta = defined_efficiency(op.tractive_efficiency, op.drawbar_pull)
    rows = [[op.slip[k], op.sinkage[k], math.degrees(float(op.entry_angle[k])),
             op.vertical_force[k], op.drawbar_pull[k], float(op.drawbar_pull[k]) / args.load,
             op.torque[k], op.thrust[k], eta[k], describe(int(op.status[k]))]
            for k in range(slips.size)]
    text = csv_text(list(_COLUMNS), rows)
    if not args.quiet:
        sys.stdout.write(text)
    if args.out:
        write_text(args.out, text)
    note = failed_note(op.status)
    if note:
        print(f"jaxterra curve: warning: {note}; their rows carry the status", file=sys.stderr)
    if args.plot:
        from ..plot.wheel import drawbar_pull_curve

        fig = drawbar_pull_curve(op, efficiency=True)
        fig.savefig(args.plot, dpi=120)
    return 0
