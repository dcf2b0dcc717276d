"""``jaxterra sweep CONFIG``: run a Monte-Carlo mobility sweep from a JSON config.

The config is validated completely before any work starts (a bad config exits with code 2 and a
message naming the field). Results go chunk by chunk to ``--out`` (default: the config's name
without ``.json`` plus ``_results``); running the same command again resumes a killed sweep.
A summary (means and probabilities with confidence intervals, status counts) is printed as JSON
on stdout and written to ``OUT/summary.json``; progress goes to stderr.
"""

from __future__ import annotations

import argparse
import json
import os
import sys


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "sweep",
        help="Monte-Carlo mobility sweep from a JSON config (resumable)",
        description=__doc__.split("\n\n")[0] + " See jaxterra.sweep.config for the format.",
    )
    p.add_argument("config", help="JSON config file (see jaxterra/data/sweep_example.json)")
    p.add_argument("--out", help="results directory (default: CONFIG stem + '_results')")
    p.add_argument("--n-samples", type=int, help="override n_samples")
    p.add_argument("--chunk-size", type=int, help="override chunk_size")
    p.add_argument("--seed", type=int, help="override seed")
    p.add_argument("--overwrite", action="store_true",
                   help="replace the results of a different sweep in --out")
    p.add_argument("--sensitivities", type=int, metavar="N", default=0,
                   help="also compute pathwise sensitivities of the means over N samples")
    p.add_argument("--plots", action="store_true",
                   help="write figures (histograms, go/no-go map, sensitivities) to OUT")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from ..sweep import config as _config
    from ..sweep import run as _run

    try:
        with open(args.config) as fh:
            cfg = json.load(fh)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{args.config}: not valid JSON ({exc})") from None
    if isinstance(cfg, dict):
        for key, val in (("n_samples", args.n_samples), ("chunk_size", args.chunk_size),
                         ("seed", args.seed)):
            if val is not None:
                cfg[key] = val
    spec = _config.spec_from_config(cfg)  # every check before any work
    if args.sensitivities < 0:
        raise ValueError(f"--sensitivities = {args.sensitivities} must be >= 0")
    out = args.out or os.path.splitext(args.config)[0] + "_results"
    result = _run.run_sweep(spec, out, progress=not args.quiet, overwrite=args.overwrite)
    summary = result.summary()
    summary["out_dir"] = out
    sens = None
    if args.sensitivities:
        sens = _run.sensitivities(spec, n_samples=args.sensitivities, progress=not args.quiet)
        summary["sensitivities"] = {
            "n_samples": args.sensitivities, "n_used": sens.n_used,
            "rows": sens.rows(), "not_differentiable": sens.not_differentiable,
        }
    with open(os.path.join(out, "summary.json"), "w") as fh:
        json.dump(summary, fh, indent=1)
    if args.plots:
        _plots(result, sens, out)
    json.dump(summary, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0


def _plots(result, sens, out: str) -> None:
    from ..plot import sweep as psweep

    fig = psweep.histograms(result)
    fig.savefig(os.path.join(out, "histograms.png"), dpi=100)
    if "go" in result.columns and "slope" in result.columns:
        fig = psweep.go_probability_map(result)
        fig.savefig(os.path.join(out, "go_probability.png"), dpi=100)
    if sens is not None:
        slips = result.manifest.get("slips") or []
        fig = psweep.sensitivity_bars(sens, labels=[f"i={x:g}" for x in slips])
        fig.savefig(os.path.join(out, "sensitivities.png"), dpi=100)
