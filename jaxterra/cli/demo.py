"""``jaxterra demo``: the main job, on the embedded data of the three source papers.

1. The M113 track in Detroit loam: drawbar pull against slip from Chang & Baker's (1973)
   Bevameter and Penetro-Shear soil values, beside the authors' own predictions.
2. The 18.4R38 tire on Yolo loam (Upadhyaya & Wulfsohn 1993): flexible tire vs rigid wheel
   performance curves from the plate-test soil values, beside a measured traction test.
3. A soil fit to one of that paper's traction tests (c, phi, K free; k and n from the plate
   tests) with standard errors and an identifiability report.
4. A small Monte-Carlo go/no-go sweep of a wheel on uncertain soil and slope.

Everything goes into one output folder: PNG figures, ``summary.json`` and CSV tables.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import sys
import time

from ._common import headless_matplotlib


def add_parser(sub) -> None:
    p = sub.add_parser(
        "demo",
        help="run the main job on the embedded seed data (figures + summary)",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--out", default="jaxterra-out", help="output folder (default: jaxterra-out)")
    p.add_argument("--samples", type=int, default=4096,
                   help="Monte-Carlo samples in the sweep section (default 4096)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")
    p.set_defaults(func=run)


class _Progress:
    def __init__(self, quiet: bool, total: int):
        self.quiet, self.total, self.t0, self.k = quiet, total, time.perf_counter(), 0

    def step(self, what: str) -> None:
        self.k += 1
        if not self.quiet:
            dt = time.perf_counter() - self.t0
            print(f"[{self.k}/{self.total}] {what} (t = {dt:5.1f} s)", file=sys.stderr, flush=True)

    def done(self, out: str) -> float:
        dt = time.perf_counter() - self.t0
        if not self.quiet:
            print(f"done in {dt:.1f} s; results in {out}/", file=sys.stderr, flush=True)
        return dt


def _write_csv(path: str, rows: list[dict]) -> None:
    if not rows:
        return
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def _m113(out: str, summary: dict) -> None:
    headless_matplotlib()
    from ..plot.track import m113_drawbar_pull
    from ..seeds import chang_baker

    rows = chang_baker.m113_comparison()
    lines = chang_baker.m113_summary(rows)
    _write_csv(os.path.join(out, "m113_drawbar_pull.csv"), rows)
    fig = m113_drawbar_pull(rows)
    fig.savefig(os.path.join(out, "m113_dpw.png"), dpi=120)
    summary["m113"] = {
        "what": "M113 track, Detroit loam, Chang & Baker (1973) eqs. 1-4 vs the authors' "
                "predicted tables",
        "per_case": lines,
        "penetro_shear_predicts_less_drawbar_pull": all(
            ln["psa_below_bevameter"] for ln in lines),
    }


def _tire(out: str, summary: dict) -> None:
    headless_matplotlib()
    import matplotlib.pyplot as plt
    import numpy as np

    from .. import catalogue, empirical, status
    from ..gear import FlexibleTire, RigidWheel
    from ..seeds.upadhyaya import upadhyaya_tests
    from ..steady import performance_curve

    tests, rows = upadhyaya_tests(select=[0])
    test, row = tests[0], rows[0]
    tire = test.gear
    soil_name = f"yolo_loam_{row['soil'].strip()}"
    if soil_name not in catalogue.names():
        raise ValueError(f"Table 4 soil {row['soil']!r} has no catalogue entry {soil_name!r}")
    soil = catalogue.soil(soil_name, width=float(tire.width))
    slips = np.linspace(0.0, 0.6, 31)
    load = float(np.ravel(test.load)[0])
    flex = performance_curve(soil, tire, load, slips)
    rigid = performance_curve(soil, RigidWheel(radius=tire.radius, width=tire.width), load, slips)
    soft = performance_curve(
        soil, FlexibleTire(radius=tire.radius, width=tire.width,
                           inflation_pressure=0.5 * float(tire.inflation_pressure),
                           carcass_pressure=tire.carcass_pressure), load, slips)
    measured = np.asarray(empirical.net_traction_coefficient(slips * 100.0, float(row["a"]),
                                                             float(row["c"])))

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    p_kpa = float(tire.inflation_pressure) / 1e3
    for op, lab in ((flex, f"flexible tire, {p_kpa:.0f} kPa"),
                    (soft, f"flexible tire, {p_kpa / 2:.0f} kPa"), (rigid, "rigid wheel")):
        ax1.plot(slips * 100, np.asarray(op.drawbar_pull) / load, label=lab)
        ax2.plot(slips * 100, np.asarray(op.sinkage) * 1e3, label=lab)
    ax1.plot(slips * 100, measured, "k--", label=f"measured, test {row['test']} (Table 4 fit)")
    ax1.set(xlabel="slip [%]", ylabel="DP / W [-]",
            title=f"18.4R38 on {soil_name.replace('_', ' ')}, W = {load / 1e3:.1f} kN")
    ax2.set(xlabel="slip [%]", ylabel="sinkage [mm]", title="sinkage")
    ax1.legend(fontsize=8)
    ax1.grid(alpha=0.3)
    ax2.grid(alpha=0.3)
    fig.savefig(os.path.join(out, "tire_yolo_loam.png"), dpi=120)
    plt.close(fig)
    table = [{"slip": float(s), "dpw_flexible": float(a), "dpw_flexible_half_pressure": float(b),
              "dpw_rigid": float(c), "sinkage_flexible_m": float(d), "sinkage_rigid_m": float(e),
              "dpw_measured": float(f)}
             for s, a, b, c, d, e, f in zip(slips, flex.drawbar_pull / load,
                                            soft.drawbar_pull / load, rigid.drawbar_pull / load,
                                            flex.sinkage, rigid.sinkage, measured)]
    _write_csv(os.path.join(out, "tire_yolo_loam.csv"), table)
    summary["tire"] = {
        "what": "18.4R38 tire on Yolo loam (Upadhyaya & Wulfsohn 1993 Tables 2-3 soil values)",
        "soil": soil_name, "load_N": load, "inflation_Pa": float(tire.inflation_pressure),
        "sinkage_at_20pct_slip_m": {"flexible": float(np.interp(0.2, slips, flex.sinkage)),
                                    "rigid": float(np.interp(0.2, slips, rigid.sinkage))},
        "dpw_at_20pct_slip": {"flexible": float(np.interp(0.2, slips, flex.drawbar_pull / load)),
                              "rigid": float(np.interp(0.2, slips, rigid.drawbar_pull / load)),
                              "measured": float(np.interp(0.2, slips, measured))},
        "status": status.count(np.concatenate([np.ravel(flex.status), np.ravel(rigid.status)])),
    }
    summary["_tire_test"] = (test, soil)


def _fit(out: str, summary: dict) -> None:
    headless_matplotlib()
    import numpy as np

    from ..fit import fit_soil

    test, soil = summary.pop("_tire_test")
    res = fit_soil(test, ("c", "phi", "K"), start=soil.replace(c=2e3, phi=0.5, K=0.01),
                   n_starts=4, max_iter=60)
    from ..plot.fit import plot_fit

    plot_fit(res, test).savefig(os.path.join(out, "fit_test1.png"), dpi=120)
    names = list(res.names)
    summary["fit"] = {
        "what": f"c, phi, K fitted to {test.name} of Upadhyaya & Wulfsohn (1993) Table 4 "
                "(drawbar pull and torque; k, n from the plate tests)",
        # a parameter that ran onto a bound is reported as such, not as a fitted value
        "at_bound": {n: bool(b) for n, b in zip(names, np.asarray(res.at_bound))},
        "values": {n: (None if b else float(v))
                   for n, v, b in zip(names, np.asarray(res.values), np.asarray(res.at_bound))},
        "std_errors": {n: (None if b else float(v)) for n, v, b in
                       zip(names, np.asarray(res.std_errors), np.asarray(res.at_bound))},
        "r_squared": {q: float(v) for q, v in zip(res.quantities, np.asarray(res.r_squared))},
        "status": res.status_text,
        "identifiability": res.identifiability(),
        "report": res.summary(),
    }


def _sweep(out: str, summary: dict, samples: int) -> None:
    headless_matplotlib()
    from ..plot.sweep import go_probability_map
    from ..sweep import run_sweep
    from ..sweep.config import example_config, spec_from_config

    cfg = example_config()
    cfg["n_samples"] = int(samples)
    cfg["chunk_size"] = min(int(samples), 4096)
    spec = spec_from_config(cfg)
    res = run_sweep(spec, os.path.join(out, "sweep"), progress=False, overwrite=True)
    go_probability_map(res).savefig(os.path.join(out, "sweep_go_probability.png"), dpi=120)
    summary["sweep"] = {
        "what": f"{samples} Monte-Carlo samples: {cfg.get('description', '')}",
        "summary": res.summary() if callable(getattr(res, "summary", None)) else None,
    }


def _jsonable(x):
    import numpy as np

    if isinstance(x, dict):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_jsonable(v) for v in x]
    if isinstance(x, (np.generic,)):
        return x.item()
    if isinstance(x, np.ndarray):
        return x.tolist()
    if isinstance(x, (str, int, float, bool)) or x is None:
        return x
    return str(x)


def run(args) -> int:
    if args.samples < 1:
        raise ValueError(f"--samples = {args.samples} must be >= 1")
    out = args.out
    os.makedirs(out, exist_ok=True)
    prog = _Progress(args.quiet, 5)
    summary: dict = {"output_folder": os.path.abspath(out)}
    prog.step("M113 track in Detroit loam: Bevameter vs Penetro-Shear")
    _m113(out, summary)
    prog.step("18.4R38 tire on Yolo loam: flexible vs rigid")
    _tire(out, summary)
    prog.step("fitting c, phi, K to a measured traction test")
    _fit(out, summary)
    prog.step(f"Monte-Carlo go/no-go sweep ({args.samples} samples)")
    _sweep(out, summary, args.samples)
    prog.step("writing summary.json")
    summary["seconds"] = round(time.perf_counter() - prog.t0, 2)
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(_jsonable(summary), fh, indent=1)
    prog.done(out)
    return 0
