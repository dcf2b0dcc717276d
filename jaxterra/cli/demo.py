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
import math
import os
import sys
import time

from ._common import headless_matplotlib, output_dir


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
    ax1.plot(slips * 100, measured, "k--",
             label=f"paper's fitted equation to test {row['test']} (Table 4), not measurements")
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
              "dpw_paper_fit_table4": float(f)}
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
                              "paper_fit_table4": float(np.interp(0.2, slips, measured))},
        "status": status.count(np.concatenate([np.ravel(flex.status), np.ravel(rigid.status)])),
    }
    summary["_tire_test"] = (test, soil)


def _fit(out: str, summary: dict) -> None:
    headless_matplotlib()
    import numpy as np

    from ..fit import fit_soil

    test, soil = summary.pop("_tire_test")
    res = fit_soil(test, ("c", "phi", "K"), start=soil.replace(c=2e3, phi=0.5, K=0.01),
                   n_starts=4, max_iter=60, soil_type="loam")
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
        # "converged" is not "describes the data": what the fit cannot claim, in words
        "plausibility": res.plausibility(),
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
    if not 1 <= args.samples <= 10**7:
        raise ValueError(f"--samples = {args.samples} must be in [1, 10000000]")
    out = output_dir(args.out, "--out")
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
    report = _report(summary)
    with open(os.path.join(out, "report.txt"), "w") as fh:
        fh.write(report)
    sys.stdout.write(report)
    return 0


def _report(summary: dict) -> str:
    """A short plain-text report: what the demo found, how each model matches its reference."""
    lines = ["jaxterra demo: what was found", ""]
    m = summary.get("m113", {})
    cases = m.get("per_case", [])
    lines.append("1. M113 track, Detroit loam (Chang & Baker 1973): eqs. 1-4 against the "
                 "authors' predicted")
    lines.append("   tables (the paper's predictions, not measurements):")
    for c in cases:
        err = c.get("DP_over_W_max_abs_error")
        txt = f", DP/W within {err:.3f} of the authors' table" if isinstance(err, float) else ""
        lines.append(f"   {c.get('condition', '?')}, {c.get('device', '?')}: fitted K = "
                     f"{c.get('K_in', float('nan')):.2f} in{txt}")
    verdict = "yes" if m.get("penetro_shear_predicts_less_drawbar_pull") else "no"
    lines.append(f"   Penetro-Shear values predict less drawbar pull than Bevameter values "
                 f"(the paper's finding): {verdict}")
    t = summary.get("tire", {})
    d = t.get("dpw_at_20pct_slip", {})
    if d:
        ref = d.get("paper_fit_table4")
        flex = d.get("flexible")
        gap = 100 * (flex - ref) / ref if ref else float("nan")
        lines += ["", "2. 18.4R38 tire, Yolo loam (Upadhyaya & Wulfsohn 1993), DP/W at 20 % slip:",
                  f"   flexible tire model {flex:.3f}, rigid wheel {d.get('rigid', 0):.3f}; "
                  f"the paper's fitted equation to measured test 1: {ref:.3f}",
                  f"   (model {gap:+.0f} %). The model's soil values come from plate and shear "
                  "tests, not from",
                  "   this traction test; section 3 fits c, phi, K to the test itself."]
    f = summary.get("fit", {})
    if f:
        vals = f.get("values", {})
        parts = []
        for n, v in vals.items():
            if v is None:
                parts.append(f"{n} at bound")
            elif n == "phi":
                parts.append(f"phi = {math.degrees(v):.1f} deg")
            elif n == "c":
                parts.append(f"c = {v / 1e3:.2f} kPa")
            elif n == "K":
                parts.append(f"K = {v * 1e3:.1f} mm")
        r2 = f.get("r_squared", {})
        lines += ["", "3. Soil fitted to that traction test (measured drawbar pull and torque):",
                  f"   {', '.join(parts)}; status {f.get('status')}; R^2 "
                  + ", ".join(f"{q} {v:.3f}" for q, v in r2.items())]
        notes = f.get("plausibility") or []
        lines += [f"   not plausible as a loam: {n}" for n in notes] or [
            "   plausible for a loam (no parameter at a bound or outside the loam ranges)"]
    sw = (summary.get("sweep") or {}).get("summary") or {}
    go = (sw.get("metrics") or {}).get("go")
    if go:
        lines += ["", f"4. Monte-Carlo go/no-go ({sw.get('n_used')} of {sw.get('n_samples')} "
                  "samples converged):",
                  f"   P(go) = {go['probability']:.3f}, 95 % interval "
                  f"[{go['ci_low']:.3f}, {go['ci_high']:.3f}]"]
    lines += ["", f"Figures, tables and summary.json in {summary.get('output_folder')}", ""]
    return "\n".join(lines)
