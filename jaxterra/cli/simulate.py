"""``jaxterra simulate``: run the planar vehicle over a slope and write its trajectory (CSV)."""

from __future__ import annotations

import csv
import math
import sys

from ..soil import INCH, POUND_FORCE
from ..vehicle.params import SEED_K_C, SEED_K_UNLOAD

_KPHI = POUND_FORCE / INCH**3
_KC = POUND_FORCE / INCH**2


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="simulate the M151A1-like vehicle climbing a slope (Miszklevitz 1973)",
        description="Simulate the planar vehicle on a uniform slope of deformable soil and "
                    "write time, speed, position, pitch, sinkage and gear as CSV. Soil values "
                    "default to the seed's validation soil (SI units).",
    )
    p.add_argument("--grade", type=float, default=0.15, help="slope, rise/run [-] (0.15)")
    p.add_argument("--c", type=float, default=0.0, help="cohesion [Pa]")
    p.add_argument("--phi-deg", type=float, default=math.degrees(math.atan(0.28)),
                   help="friction angle [deg]")
    p.add_argument("--k-c", type=float, default=SEED_K_C * _KC, help="k_c [N/m^(n+1)]")
    p.add_argument("--k-phi", type=float, default=40 * _KPHI, help="k_phi [N/m^(n+2)]")
    p.add_argument("--n", type=float, default=1.0, help="sinkage exponent [-]")
    p.add_argument("--K", type=float, default=0.2 * INCH, help="shear modulus K [m]")
    p.add_argument("--k-unload", type=float, default=SEED_K_UNLOAD, help="rebound modulus [N/m^3]")
    p.add_argument("--speed", type=float, default=60 * INCH, help="initial speed [m/s]")
    p.add_argument("--duration", type=float, default=3.0, help="simulated time [s]")
    p.add_argument("--dt", type=float, default=1e-3, help="time step [s]")
    p.add_argument("--save-every", type=int, default=50, help="save every k-th step")
    p.add_argument("--method", choices=("rk4", "hamming"), default="hamming")
    p.add_argument("--fixed-gear", type=int, default=None, help="hold this gear (0 = first)")
    p.add_argument("--flexible", action="store_true", help="flexible tires")
    p.add_argument("--out", default="-", help="CSV file ('-' for standard output)")
    p.add_argument("--plot", default=None, help="also save the velocity/sinkage/pitch figure")
    p.set_defaults(func=run)


def run(args) -> int:
    import jax.numpy as jnp
    import numpy as np

    from .. import vehicle as jv
    from ..soil import Soil, check_range

    check_range("simulate", "duration", args.duration, lo=0.0, lo_open=True, unit="[s]")
    check_range("simulate", "dt", args.dt, lo=0.0, lo_open=True, unit="[s]")
    check_range("simulate", "grade", args.grade, lo=-1.0, hi=1.0, unit="[-]")
    n_steps = int(round(args.duration / args.dt))
    if n_steps < 1:
        raise ValueError(f"simulate duration = {args.duration} is shorter than dt = {args.dt}")
    save_every = max(1, min(args.save_every, n_steps))
    n_steps -= n_steps % save_every
    soil = Soil(c=args.c, phi=math.radians(args.phi_deg), k_c=args.k_c, k_phi=args.k_phi,
                n=args.n, K=args.K, k_unload=args.k_unload)
    vehicle = jv.m151a1(flexible=args.flexible)
    length = max(12.0, args.speed * args.duration * 4 + 8.0)
    terrain = jv.Terrain.slope(soil, args.grade, length=length, spacing=0.02, start=-3.0)
    s0 = jv.rest_state(vehicle, terrain, x=0.0, speed=args.speed)
    tr = jv.simulate(vehicle, terrain, s0, args.dt, n_steps, save_every=save_every,
                     method=args.method, fixed_gear=args.fixed_gear)
    if int(tr.status) != 0:
        print("jaxterra simulate: warning: non-finite values in the trajectory",
              file=sys.stderr)
    cols = {
        "time_s": tr.time, "x_m": tr.state.x, "z_m": tr.state.z, "speed_m_s": tr.speed,
        "pitch_rad": tr.state.pitch, "sinkage_front_m": tr.diagnostics.sinkage[:, 0],
        "sinkage_rear_m": tr.diagnostics.sinkage[:, 1], "slip_front": tr.diagnostics.slip[:, 0],
        "gear": tr.gear,
    }
    cols = {k: np.asarray(v) for k, v in cols.items()}
    fh = sys.stdout if args.out == "-" else open(args.out, "w", newline="")
    try:
        w = csv.writer(fh)
        w.writerow(list(cols))
        for i in range(len(cols["time_s"])):
            w.writerow([f"{cols[k][i]:.6g}" for k in cols])
    finally:
        if fh is not sys.stdout:
            fh.close()
    if args.plot:
        from ..plot.vehicle import plot_trajectory
        plot_trajectory(tr, label=f"grade {args.grade:g}").savefig(args.plot)
    print(f"jaxterra simulate: {n_steps} steps, speed {float(cols['speed_m_s'][0]):.3f} -> "
          f"{float(cols['speed_m_s'][-1]):.3f} m/s, distance {float(jnp.asarray(tr.distance)):.3f}"
          " m", file=sys.stderr)
    return 0
