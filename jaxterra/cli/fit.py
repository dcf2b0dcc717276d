"""``jaxterra fit CSV``: fit soil parameters to a measured drawbar-pull curve.

Example::

    jaxterra fit test.csv --wheel 0.3 0.1 --start dry_sand --K 0.02 --free c,phi,K

The CSV columns are those of :func:`jaxterra.fit.load_csv` (slip or slip_pct, drawbar_pull or
drawbar_pull_coefficient, optional sinkage, torque, load). A ``.json`` file is read with
:func:`jaxterra.fit.load_json`.
"""

from __future__ import annotations

import json
import math

from ._common import headless_matplotlib


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "fit", help="fit soil parameters to a measured traction test (CSV or JSON)",
        description="Fit any subset of c, phi, k_c, k_phi, n, K to a measured test and print "
                    "values, standard errors, R^2 and an identifiability report.")
    p.add_argument("file", help="measured test (.csv or .json; columns as jaxterra.fit.load_csv)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--wheel", nargs=2, type=float, metavar=("RADIUS", "WIDTH"),
                   help="rigid wheel radius and width [m]")
    g.add_argument("--tire", nargs=4, type=float,
                   metavar=("RADIUS", "WIDTH", "INFLATION", "CARCASS"),
                   help="flexible tire radius, width [m], inflation and carcass pressure [Pa]")
    p.add_argument("--start", default="dry_sand",
                   help="catalogue soil used as start and for the fixed parameters "
                        "(default dry_sand)")
    p.add_argument("--K", type=float, default=None, help="K [m] where the catalogue has none")
    p.add_argument("--free", default="c,phi,K",
                   help="comma-separated fitted parameters (default c,phi,K)")
    p.add_argument("--load", type=float, default=None,
                   help="vertical load [N] if the file has no load column")
    p.add_argument("--max-iter", type=int, default=100, help="iteration limit (default 100)")
    p.add_argument("--starts", type=int, default=1, help="number of (vmapped) starts")
    p.add_argument("--progress", action="store_true", help="print progress every 10 iterations")
    p.add_argument("--json-out", default=None, help="also write the result as JSON to this path")
    p.add_argument("--plot", default=None, help="save measured vs fitted curves to this image")
    p.set_defaults(func=run)


def run(args) -> int:
    import jax

    jax.config.update("jax_enable_x64", True)
    from .. import catalogue
    from ..fit import fit_soil, load_csv, load_json
    from ..gear import FlexibleTire, RigidWheel

    if args.wheel is not None:
        gear = RigidWheel(radius=args.wheel[0], width=args.wheel[1])
    else:
        r, b, pi, pc = args.tire
        gear = FlexibleTire(radius=r, width=b, inflation_pressure=pi, carcass_pressure=pc)
    loader = load_json if str(args.file).lower().endswith(".json") else load_csv
    test = loader(args.file, gear=gear, load=args.load)
    try:
        start = catalogue.soil(args.start, K=args.K, width=gear.width)
    except KeyError as exc:
        raise ValueError(str(exc)) from None
    res = fit_soil(test, args.free, start=start, max_iter=args.max_iter, n_starts=args.starts,
                   progress=args.progress)
    print(res.summary())
    if args.json_out:
        out = {
            "file": str(args.file), "status": res.status_text,
            "iterations": int(res.iterations), "cost": float(res.cost),
            "condition_number": float(res.condition_number),
            "r_squared": {q: float(v) for q, v in zip(res.quantities, res.r_squared)},
            "parameters": {
                n: {"value": None if bool(b) else float(v),
                    "std_error": None if not math.isfinite(float(s)) else float(s),
                    "ci95": [float(lo), float(hi)], "at_bound": bool(b)}
                for n, v, s, lo, hi, b in zip(res.names, res.values, res.std_errors,
                                              res.ci_low, res.ci_high, res.at_bound)},
            "identifiability": res.identifiability(),
        }
        with open(args.json_out, "w") as fh:
            json.dump(out, fh, indent=1)
    if args.plot:
        headless_matplotlib()
        from ..plot.fit import plot_fit
        plot_fit(res, test).savefig(args.plot, dpi=100)
    return 0 if res.status_text == "converged" else 1
