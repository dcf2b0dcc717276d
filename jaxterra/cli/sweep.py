"""``jaxterra sweep CONFIG``: run a Monte-Carlo mobility sweep from a JSON config.

The config is validated completely before any work starts (a bad config exits with code 2 and a
one-line message naming the field). Results go chunk by chunk to ``--out`` (default: the
config's name without ``.json`` plus ``_results``); running the same command again resumes a
killed sweep.

Config (JSON object; SI units, angles in rad): ``n_samples``, ``seed``, ``chunk_size``;
``soil`` (c [Pa], phi [rad], k_c [N/m^(n+1)], k_phi [N/m^(n+2)], n [-], K [m]), ``gear``
(``{"type": "rigid_wheel", "radius": [m], "width": [m]}`` or ``flexible_tire`` with
``inflation_pressure``, ``carcass_pressure`` [Pa]), ``load`` [N], ``slope`` [rad], ``slips``,
``peak_slips``, ``speed`` [m/s], ``metrics``, optional ``correlation``. Each value is a number or
a distribution:

  {"dist": "uniform", "low": L, "high": H}
  {"dist": "normal", "mean": M, "std": S}          or "mean", "cv" (std = cv |mean|)
  {"dist": "truncated_normal", "mean": M, "std": S, "low": L, "high": H}
  {"dist": "lognormal", "median": M, "cv": V}      or "mean", "std" of x, or "mu", "sigma" of log x

Outputs in OUT/: ``results.csv`` (one row per sample, headers ``name [unit]``, per-slip metrics
as ``name[i=0.2] [unit]``, status in words; an efficiency where DP <= 0 and the required slip of
a sample that cannot climb are empty, i.e. not defined), ``results.parquet`` (if pyarrow is
installed), ``summary.json`` (statistics over converged samples, each metric with its unit),
the chunks and manifest; ``--plots`` adds figures. A compact summary goes to stdout (``--json``
prints summary.json instead); progress to stderr.

Example (the packaged example config, made small)::

    jaxterra sweep --example sweep.json
    jaxterra sweep sweep.json --n-samples 256 --chunk-size 128 --out sweep_results
"""

from __future__ import annotations

import argparse
import json
import os
import sys

from ._common import bounded, input_file, output_dir, output_file

MAX_CONFIG_BYTES = 2**20
#: largest quadrature rule (nodes per patch) a config may ask for
MAX_RULE_NODES = 4096
#: largest working set of one chunk: samples x slips x rule nodes (float64 each, several arrays)
MAX_CHUNK_ELEMENTS = 2**28


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep", help="Monte-Carlo mobility sweep from a JSON config (resumable)",
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("config", nargs="?", help="JSON config file (see the format above)")
    p.add_argument("--example", metavar="FILE",
                   help="write the packaged example config to FILE and exit")
    p.add_argument("--out", help="results directory (default: CONFIG stem + '_results')")
    p.add_argument("--n-samples", type=bounded(int, 1, 10**9), help="override n_samples")
    p.add_argument("--chunk-size", type=bounded(int, 1, 2**24), help="override chunk_size")
    p.add_argument("--seed", type=bounded(int, 0, 2**63 - 1), help="override seed")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the results of a different sweep in --out")
    p.add_argument("--sensitivities", type=bounded(int, 0, 10**7), metavar="N", default=0,
                   help="also compute pathwise sensitivities of the means over N samples")
    p.add_argument("--plots", action="store_true",
                   help="write figures (histograms, go/no-go map, sensitivities) to OUT")
    p.add_argument("--json", action="store_true", help="print summary.json instead of the table")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def read_config(path: str) -> dict:
    """The JSON config at ``path``; ValueError naming the path for anything unreadable."""
    input_file(path, "CONFIG", max_bytes=MAX_CONFIG_BYTES)
    try:
        with open(path, encoding="utf-8-sig") as fh:
            return json.load(fh)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from None
    except UnicodeDecodeError as exc:
        raise ValueError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except RecursionError:
        raise ValueError(f"{path}: JSON nested too deeply") from None


def check_size(cfg: dict, n_slips: int) -> None:
    """Refuse a config whose quadrature rule or chunk would not fit in memory."""
    rule = (cfg.get("steady_state") or {}).get("rule") if isinstance(cfg, dict) else None
    nodes = 16
    if isinstance(rule, dict):
        pts, panels = rule.get("points", 8), rule.get("panels", 1)
        for key, v in (("points", pts), ("panels", panels)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ValueError(f"steady_state.rule.{key} = {v!r} must be an integer >= 1")
        nodes = pts * panels
        if nodes > MAX_RULE_NODES:
            raise ValueError(f"steady_state.rule: {pts} points x {panels} panels = {nodes} "
                             f"nodes; at most {MAX_RULE_NODES} (a patch rule of 12-64 nodes "
                             "is converged)")
    chunk = cfg.get("chunk_size", 4096) if isinstance(cfg, dict) else 4096
    if isinstance(chunk, int) and chunk * max(n_slips, 1) * nodes > MAX_CHUNK_ELEMENTS:
        gib = chunk * max(n_slips, 1) * nodes * 8 * 8 / 2**30
        raise ValueError(f"chunk_size = {chunk} with {n_slips} slips and {nodes} rule nodes "
                         f"needs about {gib:.0f} GiB; lower chunk_size")


def _n_slips(cfg) -> int:
    if not isinstance(cfg, dict):
        return 1
    n = len(cfg["slips"]) if isinstance(cfg.get("slips"), list) else 3
    peak = cfg.get("peak_slips")
    if isinstance(peak, list):
        n += len(peak)
    elif isinstance(peak, dict) and isinstance(peak.get("num"), int):
        if peak["num"] > 10_000:
            raise ValueError(f"peak_slips.num = {peak['num']} is more than 10000 slips")
        n += peak["num"]
    return n


def run(args: argparse.Namespace) -> int:
    if args.example:
        from ..sweep.config import example_config

        output_file(args.example, "--example")
        with open(args.example, "w") as fh:
            json.dump(example_config(), fh, indent=1)
        print(f"jaxterra sweep: wrote the example config to {args.example}", file=sys.stderr)
        return 0
    if not args.config:
        raise ValueError("CONFIG: give a JSON config file (or --example FILE to write one)")
    from ..sweep import config as _config
    from ..sweep import run as _run
    from . import _sweep_export as ex

    cfg = read_config(args.config)
    if isinstance(cfg, dict):
        for key, val in (("n_samples", args.n_samples), ("chunk_size", args.chunk_size),
                         ("seed", args.seed)):
            if val is not None:
                cfg[key] = val
    check_size(cfg, _n_slips(cfg))  # before the rule is built
    spec = _config.spec_from_config(cfg)  # every check before any work
    out = args.out or os.path.splitext(args.config)[0] + "_results"
    output_dir(out, "--out")
    result = _run.run_sweep(spec, out, progress=not args.quiet, overwrite=args.overwrite)
    summary = ex.summary(result)
    summary["out_dir"] = out
    sens = None
    if args.sensitivities:
        sens = _run.sensitivities(spec, n_samples=args.sensitivities, progress=not args.quiet)
        summary["sensitivities"] = {
            "n_samples": args.sensitivities, "n_used": sens.n_used,
            "rows": sens.rows(), "not_differentiable": sens.not_differentiable,
        }
    files = ["summary.json", "results.csv"]
    ex.write_csv(result, os.path.join(out, "results.csv"))
    if ex.write_parquet(result, os.path.join(out, "results.parquet")):
        files.append("results.parquet")
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    if args.plots:
        files += _plots(result, sens, out)
    if args.json:
        json.dump(summary, sys.stdout, indent=1)
        sys.stdout.write("\n")
    else:
        sys.stdout.write(ex.text(summary, out, files))
    return 0


def _plots(result, sens, out: str) -> list[str]:
    from ..plot import sweep as psweep

    made = ["histograms.png"]
    psweep.histograms(result).savefig(os.path.join(out, "histograms.png"), dpi=100)
    if "go" in result.columns and "slope" in result.columns:
        psweep.go_probability_map(result).savefig(os.path.join(out, "go_probability.png"),
                                                  dpi=100)
        made.append("go_probability.png")
    if sens is not None:
        slips = result.manifest.get("slips") or []
        fig = psweep.sensitivity_bars(sens, labels=[f"i={x:g}" for x in slips])
        fig.savefig(os.path.join(out, "sensitivities.png"), dpi=100)
        made.append("sensitivities.png")
    return made
