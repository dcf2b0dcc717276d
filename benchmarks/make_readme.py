"""Regenerate the README's generated sections from the project's own measurements.

- ``benchmarks/results/<name>.json``: the one JSON line each ``benchmarks/<name>.py`` prints,
  saved by ``python benchmarks/make_readme.py --run`` (which runs every benchmark).
- ``benchmarks/results/validation.json``: numbers recorded by the test suite against the source
  papers, written by ``JAXTERRA_RECORD=benchmarks/results/validation.json python -m pytest``.

``python benchmarks/make_readme.py`` rewrites the README blocks between
``<!-- BEGIN GENERATED: x -->`` and ``<!-- END GENERATED: x -->``; ``--check`` only reports whether
they are current (the test suite runs this check, so the README cannot drift from the data).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import statistics
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
README = ROOT / "README.md"
BENCHMARKS = ("steady_state", "vehicle", "fit", "sweep", "steering")


def _load(name: str) -> dict | None:
    path = RESULTS / f"{name}.json"
    if not path.exists():
        return None
    return json.loads(path.read_text())


def _fmt(x, digits=3) -> str:
    if x is None:
        return "—"
    if isinstance(x, str):
        return x
    x = float(x)
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 1e-3:
        return f"{x:.{digits - 1}e}"
    if abs(x) >= 100:
        return f"{x:,.0f}"
    return f"{x:.{digits}g}"


def _get(d: dict, *path, default=None):
    for p in path:
        if not isinstance(d, dict) or p not in d:
            return default
        d = d[p]
    return d


def _rows_steady_state(d: dict) -> list[dict]:
    rows = []
    ref = d.get("scipy_points_per_s")
    for key, label in (("default", "default rule"), ("compact", "graded 6-point rule, 3 steps"),
                       ("compact_chunked", "compact, chunks of 8192"),
                       ("compact_chunked_all_cores", "compact, chunked, sharded over all cores")):
        cfg = d.get(key)
        if not cfg:
            continue
        rows.append({"what": f"steady state, 1e5 points, {label} [points/s]",
                     "jaxterra": cfg["points_per_s"], "reference": ref,
                     "ratio": cfg["ratio_vs_scipy"]})
        big = cfg.get("points_per_s_by_batch", {}).get("1000000")
        if big and key.startswith("compact_chunked"):
            rows.append({"what": f"steady state, 1e6 points, {label} [points/s]",
                         "jaxterra": big, "reference": ref, "ratio": big / ref})
    cpu_ref = d.get("scipy_points_per_cpu_s")
    default = d.get("default")
    if default:
        rows.append({"what": "steady state, 1e5 points, default rule [points/CPU-s]",
                     "jaxterra": default["points_per_cpu_s"], "reference": cpu_ref,
                     "ratio": default.get("ratio_vs_scipy_cpu_time")})
        share = d.get("default_side_by_side") or default  # paired calls where measured
        paired = " (median of calls side by side)" if "default_side_by_side" in d else ""
        if "share_of_ceiling" in share:
            rows.append({"what": "steady state, default: share of the ceiling (node evaluations "
                                 f"per CPU-s over those of the node's fused arithmetic){paired}",
                         "jaxterra": share["share_of_ceiling"], "reference": None,
                         "ratio": None})
        if "share_of_ceiling_in_cache" in share:
            rows.append({"what": "steady state, default: share of the ceiling at the batch's "
                                 "size (the same arithmetic in a node loop over 1e5 points)"
                                 + paired,
                         "jaxterra": share["share_of_ceiling_in_cache"], "reference": None,
                         "ratio": None})
        rows.append({"what": "steady state compile time, default [s]",
                     "jaxterra": default["compile_s"], "reference": None, "ratio": None})
    if "default_over_baseline_cpu" in d:
        base = d["baseline"]["points_per_cpu_s"]
        rows.append({"what": "steady state, default, against the previous default in the same "
                             "run [points/CPU-s; ratio: median of calls side by side]",
                     "jaxterra": (statistics.median(d["default_side_by_side"]
                                                    ["default_points_per_cpu_s"])
                                  if "default_side_by_side" in d
                                  else default["points_per_cpu_s"]),
                     "reference": base, "ratio": d["default_over_baseline_cpu"]})
    if "default_gradient_over_forward" in d:
        n = d.get("default", {}).get("points", 100_000)
        rows.append({"what": f"steady state, gradient of DP with respect to the soil / forward "
                             f"solve, {n:,} points [CPU time, median of paired calls]",
                     "jaxterra": d["default_gradient_over_forward"], "reference": None,
                     "ratio": None})
    if "default_gradient_over_forward_10k" in d:
        rows.append({"what": "steady state, gradient of DP with respect to the soil / forward "
                             "solve, 10,000 points [CPU time, median of paired calls]",
                     "jaxterra": d["default_gradient_over_forward_10k"], "reference": None,
                     "ratio": None})
    acc = d.get("default_accuracy_vs_converged_f64")
    if acc:
        rows.append({"what": f"steady state, default (float32): max abs(dDP)/W against a "
                             f"converged float64 solve, {acc['points']:,} points",
                     "jaxterra": acc["max_err_dp_over_load"], "reference": None, "ratio": None})
    return rows


def _rows_fit(d: dict) -> list[dict]:
    rows = []
    if "jaxterra_3param_fit_s" in d:
        rows.append({"what": "fit c, phi, K to one curve [s]",
                     "jaxterra": d["jaxterra_3param_fit_s"],
                     "reference": d.get("scipy_3param_fit_s"),
                     "ratio": d.get("speedup_vs_scipy_3param")})
    for key, what in (("six_param_fit_s", "one 6-parameter fit after compile [s]"),
                      ("six_param_compile_s",
                       "one 6-parameter fit, compile (first call less a compiled call) [s]"),
                      ("batch_first_call_s",
                       "1,000-curve batched fit, first call with compile [s]"),
                      ("batch_fit_s", "1,000-curve batched fit after compile [s]"),
                      ("grad_over_forward", "cost of a loss gradient / one forward evaluation")):
        if key in d:
            rows.append({"what": what, "jaxterra": d[key], "reference": None, "ratio": None})
    return rows


def _rows_vehicle(d: dict) -> list[dict]:
    rows = []
    ref = _get(d, "scipy", "vehicle_steps_per_s")
    for run in d.get("jax", []):
        label = f"{run['batch']:,} vehicle(s), {run['steps']} steps, {run['method']}"
        rows.append({"what": f"vehicle ODE, {label} [vehicle-steps/s]",
                     "jaxterra": run["vehicle_steps_per_s"], "reference": ref,
                     "ratio": run["vehicle_steps_per_s"] / ref if ref else None})
    if "target_1000x3s_wall_s" in d:
        rows.append({"what": "vehicle ODE, 1,000 vehicles x 3 s at dt = 1 ms, wall time [s]",
                     "jaxterra": d["target_1000x3s_wall_s"], "reference": None, "ratio": None})
    base = d.get("baseline")
    if base:
        rows.append({"what": "vehicle ODE, 1,000 vehicles x 3 s, against the version before the "
                             "default path's rewrite, side by side [vehicle-steps/CPU-s, "
                             "medians]",
                     "jaxterra": statistics.median(base["this_vehicle_steps_per_cpu_s"]),
                     "reference": statistics.median(base["baseline_vehicle_steps_per_cpu_s"]),
                     "ratio": base["ratio_cpu"]})
    comp = [run["compile_s"] for run in d.get("jax", [])]
    if comp:
        rows.append({"what": "vehicle ODE, longest compile time [s]", "jaxterra": max(comp),
                     "reference": None, "ratio": None})
    return rows


_EXTRACT = {"steady_state": _rows_steady_state, "fit": _rows_fit, "vehicle": _rows_vehicle}


def render_performance() -> str:
    rows = []
    machine = None
    for name in BENCHMARKS:
        data = _load(name)
        if data is None:
            continue
        machine = machine or data.get("machine")
        found = data.get("readme_rows") or _EXTRACT.get(name, lambda d: [])(data)
        for row in found:
            rows.append(
                "| {what} | {jax} | {ref} | {ratio} |".format(
                    what=row["what"],
                    jax=_fmt(row.get("jaxterra")),
                    ref=_fmt(row.get("reference")),
                    ratio=_fmt(row.get("ratio")) if row.get("ratio") is not None else "—",
                )
            )
    if not rows:
        return "No benchmark results saved yet: run `python benchmarks/make_readme.py --run`."
    head = [
        "Measured side by side with plain NumPy/SciPy implementations of the same models "
        "(`scipy.integrate.quad`, `brentq`, `solve_ivp`, `least_squares`), in the same run, "
        f"on {machine or 'the machine named in each result file'}; float32 unless stated. "
        "Regenerate with `python benchmarks/make_readme.py --run`.",
        "",
        "| benchmark | jaxterra | NumPy/SciPy | ratio |",
        "| --- | --- | --- | --- |",
    ]
    return "\n".join(head + rows)


def render_validation() -> str:
    data = _load("validation")
    if not data:
        return (
            "No validation numbers recorded yet: run "
            "`JAXTERRA_RECORD=benchmarks/results/validation.json python -m pytest`."
        )
    lines = [
        "Numbers measured by the test suite (each row names its test); regenerate with "
        "`JAXTERRA_RECORD=benchmarks/results/validation.json python -m pytest` and "
        "`python benchmarks/make_readme.py`.",
        "",
        "| check | measured | target | test |",
        "| --- | --- | --- | --- |",
    ]
    for key, item in data.items():
        unit = f" {item['unit']}" if item.get("unit") else ""
        test = item.get("test", "").split("::")
        test_s = f"`{test[0].removeprefix('tests/')}::{test[-1]}`" if len(test) > 1 else ""
        target = item.get("target") or "—"
        lines.append(f"| {item['what']} | {_fmt(item['value'])}{unit} | {target} | {test_s} |")
    return "\n".join(lines)


def render_figure() -> str:
    fig = ROOT / "docs" / "m113_dpw.png"
    if not fig.exists():
        return ""
    alt = "M113 drawbar pull against slip, Bevameter vs Penetro-Shear soil values"
    return f"![{alt}](docs/m113_dpw.png)"


SECTIONS = {"performance": render_performance, "validation": render_validation,
            "figure": render_figure}


def rewrite(text: str) -> str:
    for name, fn in SECTIONS.items():
        pattern = re.compile(
            rf"(<!-- BEGIN GENERATED: {name} -->\n)(.*?)(<!-- END GENERATED: {name} -->)", re.S
        )
        body = fn().rstrip("\n")
        text = pattern.sub(lambda m: m.group(1) + (body + "\n" if body else "") + m.group(3), text)
    return text


def run_benchmarks(names) -> None:
    RESULTS.mkdir(parents=True, exist_ok=True)
    for name in names:
        script = ROOT / "benchmarks" / f"{name}.py"
        if not script.exists():
            print(f"skip {name}: no {script.name}", file=sys.stderr)
            continue
        print(f"running {script.name} ...", file=sys.stderr)
        out = subprocess.run([sys.executable, str(script)], capture_output=True, text=True,
                             cwd=ROOT, check=True)
        line = [ln for ln in out.stdout.splitlines() if ln.strip().startswith("{")][-1]
        (RESULTS / f"{name}.json").write_text(json.dumps(json.loads(line), indent=1) + "\n")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", nargs="*", metavar="NAME",
                    help="run these benchmarks first (all if no name is given)")
    ap.add_argument("--check", action="store_true", help="only check that README is current")
    args = ap.parse_args(argv)
    if args.run is not None:
        run_benchmarks(args.run or BENCHMARKS)
    text = README.read_text()
    new = rewrite(text)
    if args.check:
        if new != text:
            print("README.md generated sections are out of date", file=sys.stderr)
            return 1
        return 0
    README.write_text(new)
    return 0


if __name__ == "__main__":
    sys.exit(main())
