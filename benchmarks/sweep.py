"""Benchmark: Monte-Carlo sweep throughput, DP/W of a rigid wheel at three slips.

Times :func:`jaxterra.sweep.run_sweep` (float32, results written chunk by chunk to a temporary
results directory, compilation excluded and reported separately) for 10^4, 10^5 and 10^6
samples of uncertain soil and load, records the peak resident memory of the process
(``resource.getrusage(RUSAGE_SELF).ru_maxrss``), and times the plain NumPy/SciPy reference
(``benchmarks/_scipy_wheel.py``: ``scipy.integrate.quad`` + ``brentq``) on a subsample in the
same run, comparing the values. Prints one JSON line. Unless ``XLA_FLAGS`` is set, the CPU
is split into one XLA host device per core (``--xla_force_host_platform_device_count``),
over which each chunk is sharded.

    python benchmarks/sweep.py [--sizes 10000 100000 1000000] [--scipy-samples 20]
                               [--chunk-size 10000] [--rule-points 8] [--newton-steps 4]

The timed runs use a cheaper steady-state setting than :func:`jaxterra.steady_state`'s
defaults (graded 8-point Gauss-Legendre per patch piece, 4 Newton steps; options
``steady_state.rule`` and ``steady_state.newton_steps`` of a sweep config); the same samples
are also run with the defaults, and the JSON reports both rates and the DP/W difference.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import sys
import tempfile
import time

import numpy as np

# one XLA host device per core, so that the sweep's sharding uses every core of a CPU
# (XLA:CPU runs one device's elementwise loops on one thread); set XLA_FLAGS to override
if "XLA_FLAGS" not in os.environ:
    os.environ["XLA_FLAGS"] = f"--xla_force_host_platform_device_count={os.cpu_count()}"

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

CONFIG = {
    "seed": 0,
    "soil": {"c": {"dist": "truncated_normal", "mean": 1000.0, "std": 400.0, "low": 0.0},
             "phi": {"dist": "truncated_normal", "mean": 0.45, "std": 0.05, "low": 0.2,
                     "high": 0.7},
             "k_c": 990.0,
             "k_phi": {"dist": "lognormal", "mu": 14.24, "sigma": 0.3},
             "n": {"dist": "uniform", "low": 0.9, "high": 1.2},
             "K": {"dist": "lognormal", "mu": -3.7, "sigma": 0.2}},
    "gear": {"type": "rigid_wheel", "radius": 0.5, "width": 0.3},
    "load": {"dist": "uniform", "low": 2000.0, "high": 3000.0},
    "slips": [0.1, 0.2, 0.3],
    "metrics": ["drawbar_pull_coefficient"],
}


def _spec(n, chunk, rule_points, newton_steps):
    from jaxterra.sweep import spec_from_config

    opts = {}
    if rule_points:
        opts["rule"] = {"name": "gauss_legendre", "points": rule_points, "graded": True}
    if newton_steps:
        opts["newton_steps"] = newton_steps
    return spec_from_config(dict(CONFIG, n_samples=n, chunk_size=chunk, steady_state=opts))


def _timed(spec, out):
    from jaxterra.sweep import run_sweep

    t0 = time.perf_counter()
    res = run_sweep(spec, out, progress=False)
    return res, time.perf_counter() - t0


def readme_rows(result: dict) -> list[dict]:
    """Rows of the README performance table (see ``benchmarks/make_readme.py``)."""
    big = result["runs"][-1]
    ref_rate = result["scipy_samples_per_s"]
    n = big["n_samples"]
    return [
        {"what": f"sweep: {n:.0e} samples, DP/W at 3 slips [samples/s]",
         "jaxterra": big["samples_per_s"], "reference": ref_rate,
         "ratio": round(big["samples_per_s"] / ref_rate, 1)},
        {"what": f"sweep: {n:.0e} samples wall time [s] (SciPy extrapolated)",
         "jaxterra": big["seconds"], "reference": round(n / ref_rate, 1),
         "ratio": round(n / ref_rate / big["seconds"], 1)},
        {"what": "sweep: peak resident memory [MB]", "jaxterra": result["peak_rss_mb"],
         "reference": None, "ratio": None},
    ]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[10_000, 100_000, 1_000_000])
    ap.add_argument("--chunk-size", type=int, default=10_000)
    ap.add_argument("--scipy-samples", type=int, default=20)
    ap.add_argument("--rule-points", type=int, default=8,
                    help="graded Gauss-Legendre points per patch piece of the timed runs "
                         "(0: steady_state's default rule)")
    ap.add_argument("--newton-steps", type=int, default=4,
                    help="Newton steps of the timed runs (0: steady_state's default)")
    ap.add_argument("--default-samples", type=int, default=20_000,
                    help="samples also run with steady_state's defaults, for rate and accuracy")
    args = ap.parse_args()

    import jax

    from jaxterra.quadrature import DEFAULT_PATCH_RULE
    from jaxterra.steady import DEFAULT_NEWTON_STEPS

    tmp = tempfile.mkdtemp(prefix="jaxterra_sweep_bench_")
    cs = args.chunk_size
    # warm-up: compile + one chunk (excluded from the rates)
    t0 = time.perf_counter()
    _timed(_spec(cs, cs, args.rule_points, args.newton_steps), os.path.join(tmp, "warm"))
    compile_s = time.perf_counter() - t0

    runs = []
    for n in args.sizes:
        res, dt = _timed(_spec(n, cs, args.rule_points, args.newton_steps),
                         os.path.join(tmp, f"n{n}"))
        runs.append({"n_samples": n, "seconds": round(dt, 3),
                     "samples_per_s": round(n / dt, 1),
                     "converged": int(np.sum(res["status"] == 0))})
        last = res
    rss_mb = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0

    # the same samples with steady_state's default rule and Newton steps
    nd = min(args.default_samples, len(last))
    default = None
    if nd:
        _timed(_spec(cs, cs, 0, 0), os.path.join(tmp, "warm_default"))
        dres, ddt = _timed(_spec(nd, cs, 0, 0), os.path.join(tmp, "default"))
        diff = np.abs(dres["drawbar_pull_coefficient"].astype(float)
                      - last["drawbar_pull_coefficient"][:nd].astype(float))
        default = {"n_samples": nd, "samples_per_s": round(nd / ddt, 1),
                   "rule": DEFAULT_PATCH_RULE.name, "newton_steps": DEFAULT_NEWTON_STEPS,
                   "converged": int(np.sum(dres["status"] == 0)),
                   "max_abs_dpw_diff_timed_vs_default": float(diff.max()),
                   "mean_abs_dpw_diff_timed_vs_default": float(diff.mean())}

    # NumPy/SciPy reference on the first samples of the same sweep
    import _scipy_wheel as ref

    k = args.scipy_samples
    t0 = time.perf_counter()
    ref_dpw = np.empty((k, 3))
    for i in range(k):  # the reference is a scalar Python model: one sample at a time
        soil = tuple(float(last[n][i]) for n in ("c", "phi", "k_c", "k_phi", "n", "K"))
        for j, s in enumerate(CONFIG["slips"]):
            op = ref.steady_state(soil, float(last["radius"][i]), float(last["width"][i]),
                                  float(last["load"][i]), s)
            ref_dpw[i, j] = op["drawbar_pull"] / float(last["load"][i])
    scipy_s = time.perf_counter() - t0
    jx = last["drawbar_pull_coefficient"][:k].astype(float)
    ok = np.isfinite(ref_dpw)
    rates = [r["samples_per_s"] for r in runs]
    result = {
        "benchmark": "sweep",
        "what": "DP/W of a rigid wheel at 3 slips per sample (Wong-Reece steady state), float32",
        "device": f"{jax.devices()[0].platform} x{len(jax.devices())}",
        "cpu_count": os.cpu_count(),
        "load_average_1min": round(os.getloadavg()[0], 2),
        "chunk_size": cs,
        "rule": (f"graded(gauss_legendre({args.rule_points}))" if args.rule_points
                 else DEFAULT_PATCH_RULE.name),
        "newton_steps": args.newton_steps or DEFAULT_NEWTON_STEPS,
        "compile_plus_first_chunk_s": round(compile_s, 2),
        "runs": runs,
        "wall_s_1e6": next((r["seconds"] for r in runs if r["n_samples"] == 10**6), None),
        "scaling_efficiency": round(rates[-1] / rates[0], 3),
        "peak_rss_mb": round(rss_mb, 1),
        "steady_state_defaults": default,
        "scipy_samples": k,
        "scipy_samples_per_s": round(k / scipy_s, 2),
        "speedup_vs_scipy": round(rates[-1] / (k / scipy_s), 1),
        "max_abs_dpw_diff_vs_scipy": float(np.max(np.abs(jx - ref_dpw)[ok])) if ok.any()
        else None,
    }
    result["machine"] = (f"{os.cpu_count()}-core {platform.machine()} CPU "
                         f"(load average {result['load_average_1min']})")
    result["readme_rows"] = readme_rows(result)
    print(json.dumps(result))


if __name__ == "__main__":
    main()
