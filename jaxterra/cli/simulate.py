"""``jaxterra simulate``: run the planar vehicle over a slope and write its trajectory (CSV).

The vehicle is the M151A1-like truck of Miszklevitz (1973) or one read from ``--vehicle FILE``
(JSON; ``--vehicle-example FILE`` writes the format). The soil is the seed's validation soil,
a catalogue entry (``--soil NAME``; ``--K`` where the entry publishes none), and any of
``--c --phi-deg --k-c --k-phi --n --K --k-unload`` overrides single values (SI units).

Output rate: the state is written every ``--save-every`` steps, by default every 5 ms (200 Hz:
``--output-rate``), above twice the highest frequency of the motion (the wheel hop is near
13.5 Hz, its harmonics lower than 100 Hz), so the written trajectory is not aliased.

Output CSV (headers ``name [unit]``): time [s], x [m], z [m], speed [m/s], pitch [rad],
sinkage_front [m], sinkage_rear [m], slip_front [-], gear [index] (0 = first).

Example::

    jaxterra simulate --duration 0.5 --out traj.csv
    jaxterra simulate --soil sandy_loam_11 --K 0.02 --grade 0.1 --duration 0.5 --out traj.csv
"""

from __future__ import annotations

import argparse
import math
import sys
import time

from ..soil import INCH, POUND_FORCE
from ..vehicle.params import SEED_K_C, SEED_K_UNLOAD
from ._common import (
    add_soil_options,
    bounded,
    csv_text,
    finite_float,
    input_file,
    output_file,
    write_text,
)

_KPHI = POUND_FORCE / INCH**3
_KC = POUND_FORCE / INCH**2
#: the seed's validation soil (Miszklevitz 1973), SI
SEED_SOIL = {"c": 0.0, "phi": math.atan(0.28), "k_c": SEED_K_C * _KC, "k_phi": 40 * _KPHI,
             "n": 1.0, "K": 0.2 * INCH}
MAX_DURATION = 600.0
MAX_STEPS = 2_000_000
DEFAULT_OUTPUT_RATE = 200.0
_COLUMNS = ("time [s]", "x [m]", "z [m]", "speed [m/s]", "pitch [rad]", "sinkage_front [m]",
            "sinkage_rear [m]", "slip_front [-]", "gear [index]")


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate", help="simulate a vehicle climbing a slope of deformable soil (CSV)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--grade", type=bounded(float, -1.0, 1.0), default=0.15,
                   help="slope, rise/run [-] in [-1, 1] (default 0.15)")
    p.add_argument("--soil", help="catalogue soil (jaxterra soils); default the seed's soil")
    add_soil_options(p)
    p.add_argument("--k-unload", type=finite_float, default=SEED_K_UNLOAD,
                   help="rebound modulus [N/m^3]")
    p.add_argument("--vehicle", metavar="FILE", help="vehicle JSON (default the M151A1-like)")
    p.add_argument("--vehicle-example", metavar="FILE",
                   help="write the default vehicle as JSON to FILE and exit")
    p.add_argument("--speed", type=bounded(float, 0.0, 50.0), default=60 * INCH,
                   help="initial speed [m/s], 0 to 50 (default 1.524)")
    p.add_argument("--duration", type=bounded(float, 0.0, MAX_DURATION, lo_open=True),
                   default=3.0, help=f"simulated time [s], up to {MAX_DURATION:g} (default 3)")
    p.add_argument("--dt", type=bounded(float, 0.0, 0.01, lo_open=True), default=1e-3,
                   help="time step [s], up to 0.01 (default 0.001)")
    p.add_argument("--output-rate", type=bounded(float, 0.0, 1e6, lo_open=True),
                   default=DEFAULT_OUTPUT_RATE,
                   help=f"rows per simulated second [Hz] (default {DEFAULT_OUTPUT_RATE:g})")
    p.add_argument("--save-every", type=bounded(int, 1, MAX_STEPS), default=None,
                   help="save every k-th step (overrides --output-rate)")
    p.add_argument("--method", choices=("rk4", "hamming"), default="hamming")
    p.add_argument("--fixed-gear", type=bounded(int, 0, 16), default=None,
                   help="hold this gear (0 = first)")
    p.add_argument("--flexible", action="store_true", help="flexible tires")
    p.add_argument("--out", default="-", help="CSV file ('-' for standard output)")
    p.add_argument("--plot", default=None, help="also save the velocity/sinkage/pitch figure")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def _soil(args):
    from .. import catalogue
    from ..soil import Soil

    if args.soil:
        base = catalogue.soil(args.soil, K=args.K, width=0.18)
        values = {f: float(getattr(base, f)) for f in SEED_SOIL}
    else:
        values = dict(SEED_SOIL)
    explicit = {"c": args.c, "phi": None if args.phi_deg is None else math.radians(args.phi_deg),
                "k_c": args.k_c, "k_phi": args.k_phi, "n": args.n, "K": args.K}
    values.update({k: v for k, v in explicit.items() if v is not None})
    return Soil(**values, k_unload=args.k_unload)


def _steps(args) -> tuple[int, int]:
    n_steps = int(round(args.duration / args.dt))
    if n_steps < 1:
        raise ValueError(f"--duration {args.duration:g} s is shorter than --dt {args.dt:g} s")
    if n_steps > MAX_STEPS:
        raise ValueError(f"--duration {args.duration:g} s / --dt {args.dt:g} s = {n_steps} "
                         f"steps; at most {MAX_STEPS}")
    every = args.save_every or max(1, int(round(1.0 / (args.output_rate * args.dt))))
    every = min(every, n_steps)
    return n_steps - n_steps % every, every


def run(args) -> int:
    import jax.numpy as jnp
    import numpy as np

    from .. import vehicle as jv
    from ._vehicle_json import vehicle_from_json, vehicle_json

    if args.vehicle_example:
        output_file(args.vehicle_example, "--vehicle-example")
        write_text(args.vehicle_example, vehicle_json(args.flexible) + "\n")
        return 0
    output_file(args.out, "--out")
    output_file(args.plot, "--plot")
    n_steps, save_every = _steps(args)
    soil = _soil(args)
    if args.vehicle:
        vehicle = vehicle_from_json(input_file(args.vehicle, "--vehicle"))
    else:
        vehicle = jv.m151a1(flexible=args.flexible)
    length = max(12.0, args.speed * args.duration * 4 + 8.0)
    terrain = jv.Terrain.slope(soil, args.grade, length=length, spacing=0.02, start=-3.0)
    s0 = jv.rest_state(vehicle, terrain, x=0.0, speed=args.speed)
    t0 = time.perf_counter()
    if not args.quiet:
        print(f"jaxterra simulate: {n_steps} steps of {args.dt:g} s ({args.duration:g} s), "
              f"a row every {save_every * args.dt * 1e3:g} ms; compiling and running ...",
              file=sys.stderr, flush=True)
    tr = jv.simulate(vehicle, terrain, s0, args.dt, n_steps, save_every=save_every,
                     method=args.method, fixed_gear=args.fixed_gear)
    speed = np.asarray(tr.speed)
    if int(tr.status) != 0 or not np.all(np.isfinite(speed)):
        print("jaxterra simulate: warning: non-finite values in the trajectory (rows after "
              "them are not meaningful)", file=sys.stderr)
    cols = [tr.time, tr.state.x, tr.state.z, tr.speed, tr.state.pitch,
            tr.diagnostics.sinkage[:, 0], tr.diagnostics.sinkage[:, 1], tr.diagnostics.slip[:, 0],
            tr.gear]
    cols = [np.asarray(c) for c in cols]
    rows = [[c[i] for c in cols[:-1]] + [int(cols[-1][i])] for i in range(len(cols[0]))]
    write_text(args.out, csv_text(list(_COLUMNS), rows))
    if args.plot:
        from ..plot.vehicle import plot_trajectory
        plot_trajectory(tr, label=f"grade {args.grade:g}").savefig(args.plot)
    print(f"jaxterra simulate: {n_steps} steps in {time.perf_counter() - t0:.1f} s; speed "
          f"{float(speed[0]):.3f} -> {float(speed[-1]):.3f} m/s, distance "
          f"{float(jnp.asarray(tr.distance)):.3f} m", file=sys.stderr)
    return 0
