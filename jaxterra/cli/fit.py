"""``jaxterra fit FILE``: fit soil parameters to a measured traction test (CSV or JSON).

Input CSV (one test per file, one row per reading; ``#`` lines are comments; header names
case-insensitive; UTF-8 with or without a byte-order mark, or Latin-1; LF or CRLF):

  slip [-] (or slip_pct [%])          slip i = 1 - v/(omega r)               required
  drawbar_pull [N]                    drawbar pull DP (or drawbar_pull_coefficient [-], DP/W)
  load [N]                            vertical load of the row (or give --load)
  sinkage [m], torque [N m]           optional further measured quantities
  trial                               optional run id (repeats of one run)

An empty cell means "not measured". Headers may carry their unit as ``name [unit]`` (the
``jaxterra curve`` table reads back directly) when it is the unit above. A ``.json`` file holds
the same columns as arrays (see jaxterra.fit.load_json). At most 100,000 rows. In a ``jaxterra
curve`` table, rows whose ``status`` is not ``converged`` are left out and ``vertical_force [N]``
is the load when there is no load column and no ``--load``.

Start and fixed parameters come from a catalogue soil (``--start``, default
yolo_loam_dry_tilled: Upadhyaya & Wulfsohn 1993 Table 2, the catalogue entry that publishes
every parameter including K = 10 mm, with k = k1 + k2 b at the wheel's width). Where the entry
publishes no K and K is fitted, the fit starts from K = 0.01 m (that entry's value; the fitted
K does not depend on it) and says so; where K is fixed, give --K.

Output: a table on stdout; ``--json-out`` writes the fit in SI with units and phi also in deg:
every fitted parameter (value, std_error, ci95, unit, at_bound), the fixed parameters, the gear,
the correlation matrix, R^2 per quantity, status. Exit 0 converged, 1 not converged, 2 error.

Example (a curve made by ``jaxterra curve``, fitted back with the defaults)::

    jaxterra curve --soil yolo_loam_dry_tilled --radius 0.3 --width 0.15 --load 1500 \\
        --slip-min 0.05 --slip-max 0.6 --slip-steps 6 --quiet --out curve.csv
    jaxterra fit curve.csv --wheel 0.3 0.15 --json-out fit.json
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import tempfile

from ._common import bounded, finite_float, headless_matplotlib, input_file, output_file

DEFAULT_START = "yolo_loam_dry_tilled"
#: start of a fitted K where the start entry publishes none [m] (the default entry's K)
DEFAULT_K_START = 0.01
MAX_ROWS = 100_000
_SOIL_UNITS = {"c": "Pa", "phi": "rad", "k_c": "N/m^(n+1)", "k_phi": "N/m^(n+2)", "n": "-",
               "K": "m"}
# "name [unit]" headers the loader's plain names stand for (the units it documents)
_UNIT_HEADERS = {"slip [-]": "slip", "slip [%]": "slip_pct", "drawbar_pull [n]": "drawbar_pull",
                 "drawbar_pull_coefficient [-]": "drawbar_pull_coefficient",
                 "sinkage [m]": "sinkage", "torque [n m]": "torque", "load [n]": "load",
                 "lateral_force [n]": "lateral_force", "slip_angle [rad]": "slip_angle",
                 "slip_angle [deg]": "slip_angle_deg"}


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "fit", help="fit soil parameters to a measured traction test (CSV or JSON)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("file", help="measured test (.csv or .json)")
    g = p.add_mutually_exclusive_group(required=True)
    g.add_argument("--wheel", nargs=2, type=finite_float, metavar=("RADIUS", "WIDTH"),
                   help="rigid wheel radius and width [m]")
    g.add_argument("--tire", nargs=4, type=finite_float,
                   metavar=("RADIUS", "WIDTH", "INFLATION", "CARCASS"),
                   help="flexible tire radius, width [m], inflation and carcass pressure [Pa]")
    p.add_argument("--start", default=DEFAULT_START,
                   help=f"catalogue soil for the start and the fixed parameters "
                        f"(default {DEFAULT_START}; list: jaxterra soils)")
    p.add_argument("--K", type=bounded(float, 0.0, lo_open=True), default=None,
                   help="K [m]: start (or fixed value) where the catalogue has none")
    p.add_argument("--free", default="c,phi,K",
                   help="comma-separated fitted parameters (default c,phi,K)")
    p.add_argument("--load", type=bounded(float, 0.0, lo_open=True), default=None,
                   help="vertical load [N] if the file has no load column")
    p.add_argument("--max-iter", type=bounded(int, 1, 100_000), default=100,
                   help="iteration limit, >= 1 (default 100)")
    p.add_argument("--starts", type=bounded(int, 1, 1024), default=1,
                   help="number of (vmapped) starts, 1 to 1024 (default 1)")
    p.add_argument("--soil-type", default="",
                   help="declared soil type for the plausibility report (e.g. 'dry sand', "
                        "'sand', 'loam', 'clay'; see jaxterra.fit.plausibility.SOIL_TYPES)")
    p.add_argument("--bound", action="append", default=[], metavar="NAME=LO,HI",
                   type=_pair_option("--bound"),
                   help="bounds of a fitted parameter in SI (phi in rad), repeatable: "
                        "--bound phi=0.44,0.79 --bound c=0,1000")
    p.add_argument("--prior", action="append", default=[], metavar="NAME=MEAN,SD",
                   type=_pair_option("--prior"),
                   help="Gaussian prior of a fitted parameter in SI (from a plate test or a "
                        "catalogue soil), repeatable: --prior phi=0.51,0.05")
    p.add_argument("--progress", action="store_true", help="print progress every 10 iterations")
    p.add_argument("--json-out", default=None, help="also write the result as JSON to this path")
    p.add_argument("--plot", default=None, help="save measured vs fitted curves to this image")
    p.set_defaults(func=run)


def _pair_option(flag: str):
    """argparse type of ``NAME=A,B`` with two finite floats."""
    def parse(text: str):
        name, sep, rest = text.partition("=")
        parts = rest.split(",")
        try:
            a, b = (float(x) for x in parts) if sep and len(parts) == 2 else (None, None)
        except ValueError:
            a = b = None
        if not name.strip() or a is None or not (math.isfinite(a) and math.isfinite(b)):
            raise argparse.ArgumentTypeError(f"{flag} {text!r}: expected NAME=A,B with two "
                                             "finite numbers")
        return name.strip(), (a, b)
    return parse


def _count_rows(path: str) -> int:
    with open(path, "rb") as fh:
        return sum(1 for _ in fh)


def _normalised_copy(path: str, load_column: bool = True) -> str | None:
    """A temporary copy of a CSV whose ``name [unit]`` headers are the loader's plain names
    (columns the loader does not read dropped), or None if the header has no units.
    ``load_column=False``: the load is given as an argument, not read from the table."""
    import csv

    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        return None
    lines = text.splitlines()
    k = next((i for i, s in enumerate(lines) if s.strip() and not s.lstrip().startswith("#")),
             None)
    if k is None:
        return None
    header = [h.strip().lower() for h in next(csv.reader([lines[k]]))]
    if not any("[" in h for h in header):
        return None
    keep, names = _kept_columns(header, load_column)
    status = header.index("status") if "status" in header else None
    rows, dropped = [names], 0
    for s in lines[k + 1:]:
        if not s.strip() or s.lstrip().startswith("#"):
            continue
        cells = next(csv.reader([s]))
        if status is not None and status < len(cells) and cells[status].strip() != "converged":
            dropped += 1  # a point of a computed table that did not converge is no reading
            continue
        rows.append([cells[j] if j < len(cells) else "" for j in keep])
    if dropped:
        print(f"jaxterra fit: note: {path}: {dropped} row(s) whose status is not 'converged' "
              "left out", file=sys.stderr)
    fd, tmp = tempfile.mkstemp(suffix=".csv", prefix="jaxterra-fit-")
    with os.fdopen(fd, "w", newline="") as fh:
        csv.writer(fh, lineterminator="\n").writerows(rows)
    return tmp


def _kept_columns(header: list[str], load_column: bool) -> tuple[list[int], list[str]]:
    """Indices and loader names of the columns of a ``name [unit]`` header that the loader
    reads. A ``jaxterra curve`` table reads back: its ``status`` column selects rows (see
    :func:`_normalised_copy`), and its ``vertical_force [N]``, the load the wheel carries at
    equilibrium, is the load where the table has no load column (and ``load_column``)."""
    keep = [j for j, h in enumerate(header)
            if (h in _UNIT_HEADERS or "[" not in h) and h != "status"]
    names = [_UNIT_HEADERS.get(header[j], header[j]) for j in keep]
    if load_column and "load" not in names and "vertical_force [n]" in header:
        keep.append(header.index("vertical_force [n]"))
        names.append("load")
    if "drawbar_pull" in names and "drawbar_pull_coefficient" in names:
        keep.pop(names.index("drawbar_pull_coefficient"))
        names.remove("drawbar_pull_coefficient")
    return keep, names


def _load(args, gear):
    from ..fit import load_csv, load_json

    path = input_file(args.file, "FILE")
    if _count_rows(path) > MAX_ROWS + 100:
        raise ValueError(f"{path}: more than {MAX_ROWS} rows; a traction test has far fewer "
                         "(split the file, one test per file)")
    name = os.path.basename(path)
    if path.lower().endswith(".json"):
        try:
            return load_json(path, gear=gear, load=args.load, name=name)
        except RecursionError:
            raise ValueError(f"{path}: JSON nested too deeply") from None
    tmp = _normalised_copy(path, load_column=args.load is None)
    try:
        return load_csv(tmp or path, gear=gear, load=args.load, name=name)
    except ValueError as exc:
        raise ValueError(str(exc).replace(tmp, path) if tmp else str(exc)) from None
    finally:
        if tmp:
            os.unlink(tmp)


def _start(args, gear, free):
    from .. import catalogue

    e = catalogue.entry(args.start)
    K = args.K
    if K is None and e["K"] is None and "K" in free:
        K = DEFAULT_K_START
        print(f"jaxterra fit: note: {args.start} publishes no K; K is fitted from a start of "
              f"{K:g} m", file=sys.stderr)
    return catalogue.soil(args.start, K=K, width=float(gear.width))


def _gear_json(gear) -> dict:
    out = {"type": type(gear).__name__}
    for f, unit in (("radius", "m"), ("width", "m"), ("inflation_pressure", "Pa"),
                    ("carcass_pressure", "Pa")):
        if hasattr(gear, f):
            out[f"{f}_{unit}"] = float(getattr(gear, f))
    return out


def _fin(x):
    return float(x) if math.isfinite(float(x)) else None


def _deg(x):
    return None if x is None else math.degrees(x)


def result_json(res, test, gear, path: str) -> dict:
    """The fit as a JSON-able dict: SI values with units, phi also in degrees."""
    import numpy as np

    params = {}
    for n, v, s, lo, hi, b in zip(res.names, np.asarray(res.values), np.asarray(res.std_errors),
                                  np.asarray(res.ci_low), np.asarray(res.ci_high),
                                  np.asarray(res.at_bound)):
        unit = _SOIL_UNITS.get(n, "")
        d = {"value": None if bool(b) else float(v), "unit": unit,
             "std_error": None if bool(b) else _fin(s), "ci95": [_fin(lo), _fin(hi)],
             "at_bound": bool(b)}
        if n == "phi":
            d["deg"] = {"value": _deg(d["value"]), "std_error": _deg(d["std_error"]),
                        "ci95": [_deg(x) for x in d["ci95"]], "unit": "deg"}
        params[n] = d
    soil = res.params["soil"] if isinstance(res.params, dict) else res.params
    fixed = {}
    for f, unit in _SOIL_UNITS.items():
        if f not in res.names and hasattr(soil, f):
            fixed[f] = {"value": float(getattr(soil, f)), "unit": unit}
            if f == "phi":
                fixed[f]["deg"] = math.degrees(fixed[f]["value"])
    corr = np.asarray(res.correlation, float)
    return {
        "file": path, "status": res.status_text, "iterations": int(res.iterations),
        "n_points": int(res.n_points), "cost_-": float(res.cost),
        "condition_number_-": float(res.condition_number),
        "gear": _gear_json(gear),
        "load_N": float(np.mean(np.asarray(test.load))),
        "r_squared_-": {q: float(v) for q, v in zip(res.quantities, np.asarray(res.r_squared))},
        "parameters": params, "fixed_parameters": fixed,
        "correlation_-": {"names": list(res.names),
                          "matrix": [[None if not math.isfinite(x) else float(x) for x in row]
                                     for row in corr]},
        "identifiability": res.identifiability(),
    }


def run(args) -> int:
    import jax

    jax.config.update("jax_enable_x64", True)
    from ..fit import fit_soil
    from ..gear import FlexibleTire, RigidWheel

    output_file(args.json_out, "--json-out")
    output_file(args.plot, "--plot")
    if args.wheel is not None:
        gear = RigidWheel(radius=args.wheel[0], width=args.wheel[1])
    else:
        r, b, pi, pc = args.tire
        gear = FlexibleTire(radius=r, width=b, inflation_pressure=pi, carcass_pressure=pc)
    test = _load(args, gear)
    free = tuple(f.strip() for f in args.free.split(",") if f.strip())
    if not free:
        raise ValueError("--free: give at least one parameter, e.g. --free c,phi,K")
    start = _start(args, gear, free)
    for flag, pairs in (("--bound", args.bound), ("--prior", args.prior)):
        for name, _ in pairs:
            if name not in free:
                raise ValueError(f"{flag} {name}: not a fitted parameter (--free {args.free})")
    res = fit_soil(test, free, start=start, max_iter=args.max_iter, n_starts=args.starts,
                   progress=args.progress, soil_type=args.soil_type,
                   bounds=dict(args.bound) or None, priors=dict(args.prior) or None)
    print(res.summary())
    if "phi" in res.names:
        k = list(res.names).index("phi")
        if not bool(res.at_bound[k]):
            print(f"phi = {math.degrees(float(res.values[k])):.4g} deg "
                  f"(std error {math.degrees(float(res.std_errors[k])):.3g} deg)")
    if args.json_out:
        with open(args.json_out, "w") as fh:
            json.dump(result_json(res, test, gear, str(args.file)), fh, indent=1)
    if args.plot:
        headless_matplotlib()
        from ..plot.fit import plot_fit
        plot_fit(res, test).savefig(args.plot, dpi=100)
    return 0 if res.status_text == "converged" else 1
