"""Steered-wheel steady states per CPU-second against the planar ones, side by side.

The same random soils, loads and slips (10^4 points by default, float32) are solved with
:func:`jaxterra.steady_state` planar (``slip_angle=None``) and in three dimensions (random slip
angles in [-60, 60] deg, Ishigami et al.'s model with side bulldozing), each jitted over the
batch, compile timed separately, then timed over repeated calls blocked on the result. The
cost is measured in CPU-seconds of this process (``time.process_time``: all threads of XLA's
pool), so the ratio does not depend on how busy the machine's other cores are; wall seconds are
reported too.

Prints ONE JSON line (with ``readme_rows`` for ``benchmarks/make_readme.py``). ``--quick`` uses
a smaller batch.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time

import jax
import jax.numpy as jnp
import numpy as np

from jaxterra.contact.steering import Steering
from jaxterra.gear import RigidWheel
from jaxterra.soil import Soil
from jaxterra.steady import steady_state

RADIUS, WIDTH = 0.35, 0.25


def sample(rng, m):
    """Random soils (c, phi, k_c, k_phi, n, K, unit weight), loads [N], slips, slip angles."""
    soil = Soil(c=rng.uniform(0, 5e3, m), phi=np.radians(rng.uniform(15, 40, m)),
                k_c=rng.uniform(0, 2e4, m), k_phi=rng.uniform(3e5, 3e6, m),
                n=rng.uniform(0.5, 1.3, m), K=rng.uniform(0.005, 0.04, m),
                unit_weight=rng.uniform(1.2e4, 1.8e4, m))
    soil = jax.tree_util.tree_map(lambda x: jnp.asarray(x, jnp.float32), soil)
    f32 = lambda x: jnp.asarray(x, jnp.float32)  # noqa: E731
    return (soil, f32(rng.uniform(500, 4000, m)), f32(rng.uniform(-0.3, 0.8, m)),
            f32(np.radians(rng.uniform(-60, 60, m))))


def timed(fn, *args, repeats):
    """(compile wall s, CPU s per call, wall s per call)."""
    t0 = time.perf_counter()
    jax.block_until_ready(fn(*args))
    compile_s = time.perf_counter() - t0
    c0, w0 = time.process_time(), time.perf_counter()
    for _ in range(repeats):
        jax.block_until_ready(fn(*args))
    return (compile_s, (time.process_time() - c0) / repeats,
            (time.perf_counter() - w0) / repeats)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--points", type=int, default=10_000)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    m = 1000 if args.quick else args.points
    repeats = 2 if args.quick else args.repeats
    soil, load, slip, beta = sample(np.random.default_rng(15), m)
    wheel = RigidWheel(radius=RADIUS, width=WIDTH)
    model = Steering(bulldozing_factor=1.0, bulldozing_modulus=0.005, side_sinkage=0.3)

    planar = jax.jit(lambda s, w, i: steady_state(s, wheel, w, i).drawbar_pull)
    steered = jax.jit(lambda s, w, i, b: steady_state(s, wheel, w, i, slip_angle=b,
                                                      distribution=model).lateral_force)
    # interleaved, twice each, best of both: the two measured under the same load of the machine
    res_p, res_s = [], []
    for _ in range(2):
        res_p.append(timed(planar, soil, load, slip, repeats=repeats))
        res_s.append(timed(steered, soil, load, slip, beta, repeats=repeats))
    cp, cs = min(r[1] for r in res_p), min(r[1] for r in res_s)
    wp, ws = min(r[2] for r in res_p), min(r[2] for r in res_s)
    pp, ps = m / cp, m / cs
    out = {
        "benchmark": "steering", "points": m, "repeats": repeats, "dtype": "float32",
        "machine": f"{platform.machine()}, {os.cpu_count()} CPU cores, jax {jax.__version__}",
        "planar_points_per_cpu_s": pp, "steered_points_per_cpu_s": ps,
        "planar_points_per_wall_s": m / wp, "steered_points_per_wall_s": m / ws,
        "ratio_steered_over_planar": ps / pp, "target_ratio": 1.0 / 3.0,
        "planar_compile_s": res_p[0][0], "steered_compile_s": res_s[0][0],
        "readme_rows": [
            {"what": f"steered wheel steady state, {m:,} points [points per CPU-s]",
             "jaxterra": ps, "reference": None, "ratio": None},
            {"what": "steered / planar steady state, points per CPU-s (target >= 1/3)",
             "jaxterra": ps / pp, "reference": None, "ratio": None},
        ],
    }
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
