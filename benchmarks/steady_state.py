"""Steady-state operating points per second: jaxterra (float32, jit) vs plain SciPy.

Random soils, loads and slips (10^5 by default); jaxterra's ``steady_state`` jitted over the batch
(compile time measured separately, timings after a warm-up call, blocked on the result), against
the same Wong-Reece model written with ``scipy.integrate.quad`` + ``scipy.optimize.brentq``
(``benchmarks/_scipy_wheel.py``) on a subsample, timed in the same run and extrapolated.
Configurations: the defaults (graded 10-point Gauss-Legendre on each of three pieces, 4 secant
steps), a compact one (graded 6-point, 3 steps), and the compact one vmapped in chunks of 8192
points (``lax.map`` with ``batch_size``), each with its accuracy against the SciPy solve (float64)
on the timed subsample and, for the default, against a converged float64 solve (graded 40-point
rule, 30 Newton steps) on 4,000 points of the sample, braking included.

A fourth configuration shards the compact chunked solve over one XLA host device per CPU core
(``--xla_force_host_platform_device_count``, set before JAX starts; ``jax.shard_map`` on a
one-axis ``Mesh``), which is how the library uses every core of a machine; the SciPy reference
runs on one core, as a researcher's script would.

Also measured in the same run: the ceiling (the node's own arithmetic fused over 1e7 float32
elements, :func:`_node`), so each configuration reports its share of it (node evaluations per
CPU-second over the ceiling's), and the same arithmetic in a node loop over as many points as
the main batch (:func:`_node_loop`, the stricter bound: the 1e7-element loop streams its
arrays from memory, and the node loops, whose arrays stay in cache, can beat it); the cost of a
gradient with respect to the soil over that of the forward solve (on the main batch and on
10,000 points, the median of paired forward and gradient calls); and, with ``--baseline DIR``
(a checkout of an earlier version), that version's default in a subprocess, for the speed-up in
points per CPU-second. The default's shares of both ceilings and its speed-up over the baseline
are also taken from calls side by side (``_side_by_side.py``: the default, the two ceilings and
the baseline called in turn, 7 rounds; medians of the paired ratios, in
``default_side_by_side``), which this machine's drifting speed does not skew.

Prints ONE JSON line. ``--quick`` uses smaller batches (for a smoke test).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import sys
import time

if "xla_force_host_platform_device_count" not in os.environ.get("XLA_FLAGS", ""):
    os.environ["XLA_FLAGS"] = (os.environ.get("XLA_FLAGS", "") + " --xla_force_host_platform_"
                               f"device_count={os.cpu_count() or 1}").strip()

import jax  # noqa: E402
import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
from jax.sharding import Mesh, PartitionSpec  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _scipy_wheel  # noqa: E402
from _side_by_side import Worker, cpu_call, side_by_side  # noqa: E402

from jaxterra.contact.geometry import vers_xms  # noqa: E402
from jaxterra.gear import RigidWheel  # noqa: E402
from jaxterra.quadrature import DEFAULT_PATCH_RULE, gauss_legendre, graded  # noqa: E402
from jaxterra.soil import Soil  # noqa: E402
from jaxterra.steady import DEFAULT_NEWTON_STEPS, steady_state  # noqa: E402
from jaxterra.wheel import WongReece  # noqa: E402

RADIUS, WIDTH = 0.35, 0.25


def sample(rng, m):
    """Random soils (c, phi, k_c, k_phi, n, K), loads [N] and slips."""
    soil = np.stack([
        rng.uniform(0, 5e3, m), np.radians(rng.uniform(15, 40, m)), rng.uniform(0, 2e4, m),
        rng.uniform(3e5, 3e6, m), rng.uniform(0.5, 1.3, m), rng.uniform(0.005, 0.04, m)], axis=1)
    return soil, rng.uniform(500, 4000, m), rng.uniform(-0.3, 0.8, m)


def make_fn(rule, steps, distribution=WongReece(), chunk=None):
    """Jitted batch solve; with ``chunk`` the batch is vmapped in chunks of that many points
    (``lax.map(..., batch_size=chunk)``), which keeps the per-node arrays in cache."""
    wheel = RigidWheel(RADIUS, WIDTH)

    def solve(p, load, slip):
        soil = Soil(*[p[..., k] for k in range(6)])
        op = steady_state(soil, wheel, load, slip, rule=rule, newton_steps=steps,
                          distribution=distribution)
        return op.sinkage, op.drawbar_pull, op.torque, op.status

    @jax.jit
    def run(p, load, slip):
        if chunk is None or p.shape[0] <= chunk:
            return solve(p, load, slip)
        return jax.lax.map(lambda a: solve(*a), (p, load, slip), batch_size=chunk)
    return run


def make_sharded(rule, steps, chunk):
    """The chunked solve split over all local devices (one per CPU core here)."""
    inner = make_fn(rule, steps, chunk=chunk)
    mesh = Mesh(np.array(jax.devices()), ("points",))
    spec = PartitionSpec("points")
    return jax.jit(jax.shard_map(inner, mesh=mesh, in_specs=(spec, spec, spec),
                                 out_specs=(spec, spec, spec, spec), check_vma=False))


#: pieces of a rigid wheel's patch on virgin soil (each carries the rule's nodes)
PIECES = 3


def best_cpu_s(fn, *args, repeat=3):
    """Least CPU time of ``repeat`` calls of ``fn(*args)`` after a warm-up call [s]."""
    jax.block_until_ready(fn(*args))
    best = np.inf
    for _ in range(repeat):
        c0 = time.process_time()
        jax.block_until_ready(fn(*args))
        best = min(best, time.process_time() - c0)
    return best


def _node(x):
    """The node's own arithmetic: 1 - cos and x - sin (the float32 series), Bekker's power
    (exp, log) and the Janosi-Hanamoto factor (1 - exp, as :func:`jaxterra.laws.shear.mobilised`
    writes it), summed with a weight."""
    vx, mx = vers_xms(x)
    local = RADIUS * (0.18 - vx)
    sigma = 4e6 * jnp.exp(0.8 * jnp.log(jnp.maximum(local, 1e-9)))
    j = RADIUS * (0.2 * (0.6 - x) + 0.8 * (0.035 - mx))
    tau = (800.0 + 0.6 * sigma) * (1.0 - jnp.exp(-j / 0.02))
    return 1e-3 * (sigma * (1.0 - vx) + tau * (x - mx))


def _node_loop(nodes):
    """:func:`_node` at ``nodes`` nodes of every point, one ``fori_loop`` with an accumulator,
    jitted: the in-cache ceiling (the node loops' layout: arrays of the batch's size, which
    stay in cache; the ceiling proper, ``jax.jit(_node)`` over 1e7 elements, streams its arrays
    from memory). Measured here: 448M node evaluations per CPU-s at 10,000 points, 239M at
    100,000, against 163M for the 1e7-element loop."""
    @jax.jit
    def loop(x):
        def body(k, acc):
            return acc + _node(x + 1e-7 * k.astype(x.dtype))
        return jax.lax.fori_loop(0, nodes, body, jnp.zeros_like(x))
    return loop


def gradient_cost(rule, steps, p, load, slip, repeat=7):
    """CPU time of the gradient of sum(DP) with respect to the six soil parameters of every
    point, over that of the forward solve (both jitted, after a warm-up): ``(least over least,
    median of the paired ratios)`` of ``repeat`` rounds, each a forward and a gradient call
    back to back. This machine's speed can change by 2x within minutes; the paired median
    compares calls that met the same speed, the least of each may pick them from different
    spells."""
    wheel = RigidWheel(RADIUS, WIDTH)

    def total_dp(q):
        soil = Soil(*[q[..., k] for k in range(6)])
        return jnp.sum(steady_state(soil, wheel, load, slip, rule=rule,
                                    newton_steps=steps).drawbar_pull)
    fwd, grad = jax.jit(total_dp), jax.jit(jax.grad(total_dp))
    cpu = side_by_side({"fwd": cpu_call(fwd, p), "grad": cpu_call(grad, p)}, repeat)
    f, g = cpu["fwd"], cpu["grad"]
    return float(g.min() / f.min()), float(np.median(g / f))


def baseline_worker(src, n):
    """A :class:`_side_by_side.Worker` holding the default steady state of an earlier checkout
    ``src`` (its own defaults) on the same sample of ``n`` points."""
    return Worker(src, f"""
import numpy as np, jax, jax.numpy as jnp
from steady_state import sample, RADIUS, WIDTH
import jaxterra as jt
p, load, slip = sample(np.random.default_rng(0), {n})
dev = [jnp.asarray(a.astype(np.float32)) for a in (p, load, slip)]
wheel = jt.RigidWheel(RADIUS, WIDTH)
f = jax.jit(lambda q, l, s: jt.steady_state(jt.Soil(*[q[..., k] for k in range(6)]), wheel,
                                            l, s).drawbar_pull)
def run():
    return f(*dev)
""")


def converged_error(z, dp, p, load, slip, m=4000):
    """max |DP - DP_ref| / W and max |z / z_ref - 1| of the float32 results over the first
    ``m`` points, against a converged float64 solve (graded 40-point rule, 30 Newton steps);
    points the reference does not converge are left out. Switches JAX to float64: call last."""
    jax.config.update("jax_enable_x64", True)
    ref = make_fn(graded(gauss_legendre(40)), 30)
    rz, rdp, _, code = (np.asarray(a) for a in ref(*[jnp.asarray(a[:m]) for a in (p, load,
                                                                                   slip)]))
    ok = code == 0
    return {"points": int(ok.sum()),
            "max_err_dp_over_load": float(np.max(np.abs(dp[:m][ok] - rdp[ok]) / load[:m][ok])),
            "max_rel_err_sinkage": float(np.max(np.abs(z[:m][ok] / rz[ok] - 1)))}


def timed(fn, *args, repeat=3):
    t0 = time.perf_counter()
    jax.block_until_ready(fn(*args))
    first = time.perf_counter() - t0
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        jax.block_until_ready(fn(*args))
        best = min(best, time.perf_counter() - t0)
    return first - best, best  # compile (approx.), run


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true")
    parser.add_argument("--scipy-points", type=int, default=20)
    parser.add_argument("--baseline", metavar="DIR",
                        help="a checkout of an earlier version: its default steady state is "
                             "timed in a subprocess in the same run (points per CPU-second)")
    args = parser.parse_args(argv)
    n_main = 10_000 if args.quick else 100_000
    batches = [100, 1_000, 10_000] if args.quick else [100, 1_000, 10_000, 100_000, 1_000_000]

    rng = np.random.default_rng(0)
    p, load, slip = sample(rng, max(batches + [n_main]))
    f32 = np.float32
    dev = [jnp.asarray(a.astype(f32)) for a in (p, load, slip)]

    # --- SciPy reference, timed on a subsample: half before and half after jaxterra, so a
    # change in the load of a shared machine affects both sides alike; wall and CPU time
    ref = []
    clock = {"wall": 0.0, "cpu": 0.0}

    def scipy_points(ks):
        t0, c0 = time.perf_counter(), time.process_time()
        for k in ks:
            ref.append(_scipy_wheel.steady_state(tuple(p[k]), RADIUS, WIDTH, load[k], slip[k]))
        clock["wall"] += time.perf_counter() - t0
        clock["cpu"] += time.process_time() - c0

    half = args.scipy_points // 2
    scipy_points(range(half))

    configs = {
        "default": (DEFAULT_PATCH_RULE, DEFAULT_NEWTON_STEPS, None),
        "compact": (graded(gauss_legendre(6)), 3, None),
        "compact_chunked": (graded(gauss_legendre(6)), 3, 8192),
        "compact_chunked_all_cores": (graded(gauss_legendre(6)), 3, 8192),
    }
    maker = {"compact_chunked_all_cores": lambda r, st, chunk: make_sharded(r, st, chunk)}
    result = {"benchmark": "steady_state", "dtype": "float32", "devices": str(jax.devices()),
              "machine": f"{os.cpu_count()}-core {os.uname().machine} CPU",
              "cpu_count": os.cpu_count(), "load_average_1min": os.getloadavg()[0]}
    measured, programs = {}, {}
    for name, (rule, steps, chunk) in configs.items():
        fn = maker.get(name, lambda r, st, chunk: make_fn(r, st, chunk=chunk))(rule, steps, chunk)
        sub = [a[:n_main] for a in dev]
        compile_s, run_s = timed(fn, *sub)
        cpu_s = best_cpu_s(fn, *sub)  # least of 3, as the wall time (ceilings: medians below)
        out = jax.block_until_ready(fn(*sub))
        z, dp, t, code = (np.asarray(a) for a in out)
        measured[name] = (compile_s, run_s, cpu_s, z, dp, t, code, rule, steps, chunk)
        programs[name] = fn
    scipy_points(range(half, args.scipy_points))
    least, paired = gradient_cost(DEFAULT_PATCH_RULE, DEFAULT_NEWTON_STEPS,
                                  *[a[:n_main] for a in dev], repeat=9)
    result["default_gradient_over_forward"] = paired
    result["default_gradient_over_forward_least"] = least
    # a fit's or a sweep chunk's size, where the node loops' stored values stay in cache
    least, paired = gradient_cost(DEFAULT_PATCH_RULE, DEFAULT_NEWTON_STEPS,
                                  *[a[:10_000] for a in dev], repeat=21)
    result["default_gradient_over_forward_10k"] = paired
    result["default_gradient_over_forward_10k_least"] = least
    # --- both ceilings and the default's ratios (its shares, the baseline), side by side
    evals = (DEFAULT_NEWTON_STEPS + 1) * PIECES * DEFAULT_PATCH_RULE.size * n_main
    m_ceil, m_cache, nodes_cache = ((1_000_000, 10_000, 100) if args.quick
                                    else (10_000_000, 100_000, 100))
    x_ceil = jnp.linspace(0.01, 0.6, m_ceil, dtype=jnp.float32)
    x_cache = jnp.linspace(0.01, 0.6, m_cache, dtype=jnp.float32)
    calls = {"default": cpu_call(programs["default"], *[a[:n_main] for a in dev]),
             "ceiling": cpu_call(jax.jit(_node), x_ceil),
             "ceiling_in_cache": cpu_call(_node_loop(nodes_cache), x_cache)}
    worker = baseline_worker(args.baseline, n_main) if args.baseline else None
    if worker is not None:
        calls["baseline"] = worker
    cpu = side_by_side(calls)
    # the ceilings (median node evaluations per CPU-s), for every configuration's share
    result["ceiling_node_evals_per_cpu_s"] = ceil = m_ceil / float(np.median(cpu["ceiling"]))
    result["ceiling_in_cache_node_evals_per_cpu_s"] = ceil_cache = (
        m_cache * nodes_cache / float(np.median(cpu["ceiling_in_cache"])))
    paired = {"rounds": len(cpu["default"]),
              "share_of_ceiling": float(np.median(
                  evals / cpu["default"] / (m_ceil / cpu["ceiling"]))),
              "share_of_ceiling_in_cache": float(np.median(
                  evals / cpu["default"] / (m_cache * nodes_cache / cpu["ceiling_in_cache"]))),
              "default_points_per_cpu_s": (n_main / cpu["default"]).tolist()}
    if worker is not None:
        worker.close()
        paired["baseline_points_per_cpu_s"] = (n_main / cpu["baseline"]).tolist()
        paired["default_over_baseline_cpu"] = float(np.median(cpu["baseline"] / cpu["default"]))
        result["baseline"] = {"src": worker.where,
                              "points_per_cpu_s": float(np.median(n_main / cpu["baseline"]))}
    result["default_side_by_side"] = paired
    scipy_pps = args.scipy_points / clock["wall"]
    scipy_cpu_pps = args.scipy_points / clock["cpu"]
    result.update({"scipy_points_per_s": scipy_pps, "scipy_points_per_cpu_s": scipy_cpu_pps,
                   "scipy_points_timed": args.scipy_points})
    for name, (compile_s, run_s, cpu_s, z, dp, t, code, rule, steps, chunk) in measured.items():
        pps = n_main / run_s
        # accuracy on the SciPy subsample (float32 vs quad + brentq in float64)
        k = args.scipy_points
        rz = np.array([r["sinkage"] for r in ref])
        rdp = np.array([r["drawbar_pull"] for r in ref])
        rt = np.array([r["torque"] for r in ref])
        ok = np.isfinite(rz)
        scaling = {}
        for b in batches:
            # a new shape compiles before timing
            fb = maker.get(name, lambda r, st, chunk: make_fn(r, st, chunk=chunk))(rule, steps,
                                                                                 chunk)
            _, rb = timed(fb, *[a[:b] for a in dev], repeat=2 if b < 1_000_000 else 1)
            scaling[str(b)] = b / rb
        result[name] = {
            "rule": rule.name, "nodes_per_piece": rule.size, "steps": steps, "chunk": chunk,
            "points": n_main, "compile_s": compile_s, "run_s": run_s, "points_per_s": pps,
            "ratio_vs_scipy": pps / scipy_pps,
            "points_per_cpu_s": n_main / cpu_s,
            "node_evals_per_point": (steps + 1) * PIECES * rule.size,
            "share_of_ceiling": (n_main / cpu_s) * (steps + 1) * PIECES * rule.size / ceil,
            "share_of_ceiling_in_cache": ((n_main / cpu_s) * (steps + 1) * PIECES * rule.size
                                          / ceil_cache),
            "ratio_vs_scipy_cpu_time": (n_main / cpu_s) / scipy_cpu_pps,
            "converged_fraction": float(np.mean(code == 0)),
            "max_rel_err_sinkage_vs_scipy": float(np.max(np.abs(z[:k][ok] / rz[ok] - 1))),
            "max_err_torque_over_r_load_vs_scipy": float(np.max(np.abs(t[:k][ok] - rt[ok])
                                                                / (RADIUS * load[:k][ok]))),
            "max_err_dp_over_load_vs_scipy": float(np.max(np.abs(dp[:k][ok] - rdp[ok])
                                                          / load[:k][ok])),
            "points_per_s_by_batch": scaling,
        }
    result["default_accuracy_vs_converged_f64"] = converged_error(*measured["default"][3:5],
                                                                  p, load, slip)
    if args.baseline:
        result["default_over_baseline_cpu"] = paired["default_over_baseline_cpu"]
    result["peak_rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(json.dumps(result))


if __name__ == "__main__":
    main()
