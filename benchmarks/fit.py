"""Fitting benchmark: jaxterra's vmappable Levenberg-Marquardt vs scipy.optimize.least_squares.

* one 6-parameter fit (c, phi, k_c, k_phi, n, K) of a rigid wheel, two widths x two loads,
  drawbar pull + sinkage + torque at 5 slips (20 operating points), time after compile, and
  the compile time of the fit (first call less a compiled call: ``six_param_compile_s``);
* a 1,000-curve batched fit (one vmapped call; c, phi, k_phi, n, K free, k_c fixed, one test per
  curve: DP + sinkage + torque at 6 slips), compile and run times;
* the cost of one gradient of the loss against one forward evaluation (and of the
  forward-mode Jacobian LM uses);
* Levenberg-Marquardt vs optax Adam and L-BFGS from the same start (iterations, final cost);
* scipy.optimize.least_squares (trf, 2-point Jacobian) on the plain SciPy wheel model
  (``benchmarks/_scipy_wheel.py``: quad + brentq) on a 3-parameter fit (c, phi, K) of one curve,
  against jaxterra on the same problem, in the same run.

All in float64. Prints ONE JSON line. ``--quick`` uses 100 curves instead of 1,000.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import _scipy_wheel  # noqa: E402

from jaxterra import Soil, steady_state  # noqa: E402
from jaxterra.fit import MeasuredTest, fit_batch, fit_soil, residual_function, stack_tests  # noqa: E402
from jaxterra.gear import RigidWheel  # noqa: E402

NAMES = ("c", "phi", "k_c", "k_phi", "n", "K")
TRUTH = Soil(c=15e3, phi=0.55, k_c=6e4, k_phi=7e5, n=0.95, K=0.015)
START = Soil(c=12e3, phi=np.radians(30.0), k_c=1e5, k_phi=6e5, n=0.95, K=0.012)
RADIUS = 0.3


def timed(f, *a, repeat=3):
    out = f(*a)
    jax.block_until_ready(out)
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        jax.block_until_ready(f(*a))
        best = min(best, time.perf_counter() - t0)
    return best, out


def tests_6(rng):
    slips = np.array([0.05, 0.15, 0.3, 0.45, 0.6])
    out = []
    for b in (0.1, 0.25):
        for W in (1500.0, 4000.0):
            g = RigidWheel(radius=RADIUS, width=b)
            op = steady_state(TRUTH, g, W, slips)
            nz = lambda a: np.asarray(a) * (1 + 0.01 * rng.standard_normal(5))  # noqa: E731
            out.append(MeasuredTest(slip=slips, drawbar_pull=nz(op.drawbar_pull),
                                    sinkage=nz(op.sinkage), torque=nz(op.torque), load=W,
                                    gear=g))
    return out


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args(argv)
    rng = np.random.default_rng(0)
    res = {"benchmark": "fit", "dtype": "float64", "device": jax.devices()[0].platform}

    # --- one 6-parameter fit
    tests = tests_6(rng)
    t0 = time.perf_counter()
    r = fit_soil(tests, NAMES, start=START, max_iter=50)
    res["six_param_first_call_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    r = fit_soil(tests, NAMES, start=START, max_iter=50)
    res["six_param_fit_s"] = time.perf_counter() - t0
    # compilation (and tracing) of the fit: the first call less a compiled call
    res["six_param_compile_s"] = res["six_param_first_call_s"] - res["six_param_fit_s"]
    res["six_param_iterations"] = int(r.iterations)
    res["six_param_status"] = r.status_text
    res["six_param_max_rel_error"] = float(np.max(np.abs(
        np.asarray(r.values) / np.array([getattr(TRUTH, n) for n in NAMES]) - 1)))

    # --- gradient vs forward cost of the loss
    rf, to_u, _ = residual_function(tests, NAMES, start=START)
    u0 = to_u(jnp.asarray([getattr(START, n) for n in NAMES], float))
    loss = jax.jit(lambda u: 0.5 * jnp.sum(rf(u) ** 2))
    grad = jax.jit(jax.value_and_grad(lambda u: 0.5 * jnp.sum(rf(u) ** 2)))
    jac = jax.jit(jax.jacfwd(rf))
    t_f, _ = timed(loss, u0, repeat=20)
    t_g, _ = timed(grad, u0, repeat=20)
    t_j, _ = timed(jac, u0, repeat=20)
    res["loss_forward_ms"] = 1e3 * t_f
    res["loss_value_and_grad_ms"] = 1e3 * t_g
    res["grad_over_forward"] = t_g / t_f
    res["jacfwd_6_over_forward"] = t_j / t_f

    # --- LM vs optax from the same start
    for method, it in (("adam", 500), ("lbfgs", 200)):
        o = fit_soil(tests, NAMES, start=START, method=method, max_iter=it, learning_rate=0.05)
        t0 = time.perf_counter()
        o = fit_soil(tests, NAMES, start=START, method=method, max_iter=it, learning_rate=0.05)
        res[f"{method}_s"] = time.perf_counter() - t0
        res[f"{method}_iterations"] = int(o.iterations)
        res[f"{method}_cost"] = float(o.cost)
    res["lm_cost"] = float(r.cost)

    # --- 1,000-curve batched fit
    m = 100 if args.quick else 1000
    slips = np.array([0.05, 0.15, 0.25, 0.35, 0.5, 0.6])
    truths = Soil(c=rng.uniform(5e3, 20e3, m)[:, None],
                  phi=np.radians(rng.uniform(25, 38, m))[:, None],
                  k_c=np.full((m, 1), 3e4), k_phi=rng.uniform(4e5, 1.2e6, m)[:, None],
                  n=rng.uniform(0.8, 1.1, m)[:, None], K=rng.uniform(0.008, 0.025, m)[:, None])
    g = RigidWheel(radius=RADIUS, width=0.2)
    op = steady_state(truths, g, 3000.0, slips[None, :])
    ok = np.all(np.asarray(op.status) == 0, axis=1)
    nz = lambda a: np.asarray(a) * (1 + 0.01 * rng.standard_normal(np.shape(a)))  # noqa: E731
    batch = stack_tests([MeasuredTest(slip=slips, drawbar_pull=nz(op.drawbar_pull[k]),
                                      sinkage=nz(op.sinkage[k]), torque=nz(op.torque[k]),
                                      load=3000.0, gear=g) for k in range(m)])
    free5 = ("c", "phi", "k_phi", "n", "K")
    start5 = START.replace(k_c=3e4)
    t0 = time.perf_counter()
    b = fit_batch(batch, free5, start=start5, max_iter=40)
    res["batch_curves"] = m
    res["batch_first_call_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    b = fit_batch(batch, free5, start=start5, max_iter=40)
    res["batch_fit_s"] = time.perf_counter() - t0
    res["batch_converged_fraction"] = float(np.mean(np.asarray(b.status) == 0))
    res["batch_valid_truths"] = int(ok.sum())
    tv = np.stack([np.asarray(getattr(truths, n))[:, 0] for n in free5], 1)
    rel = np.abs(np.asarray(b.values) / tv - 1)[ok]
    res["batch_median_rel_error"] = {n: float(np.median(rel[:, k])) for k, n in enumerate(free5)}

    # --- scipy.optimize.least_squares on the plain SciPy model, 3 parameters, one curve
    from scipy.optimize import least_squares
    t1 = tests[1]
    W = float(t1.load[0])
    s1 = np.asarray(t1.slip)
    y = np.concatenate([np.asarray(t1.drawbar_pull) / W, np.asarray(t1.torque) / (W * RADIUS)])
    fixed = (float(TRUTH.k_c), float(TRUTH.k_phi), float(TRUTH.n))

    def scipy_res(x):
        c, phi, K = x
        soil = (c, phi, fixed[0], fixed[1], fixed[2], K)
        out = [_scipy_wheel.steady_state(soil, RADIUS, 0.1, W, s, epsrel=1e-6) for s in s1]
        dp = np.array([o["drawbar_pull"] for o in out]) / W
        tq = np.array([o["torque"] for o in out]) / (W * RADIUS)
        return np.concatenate([dp, tq]) - y

    x0 = np.array([12e3, np.radians(30.0), 0.012])
    t0 = time.perf_counter()
    sp = least_squares(scipy_res, x0, x_scale=x0, bounds=([0, 0, 1e-4], [np.inf, 1.5, 1.0]))
    res["scipy_3param_fit_s"] = time.perf_counter() - t0
    res["scipy_nfev"] = int(sp.nfev)
    res["scipy_x"] = [float(v) for v in sp.x]
    t_one = t1.replace(sinkage=None)
    start3 = TRUTH.replace(c=12e3, phi=np.radians(30.0), K=0.012)
    j3 = fit_soil(t_one, ("c", "phi", "K"), start=start3, max_iter=50)
    t0 = time.perf_counter()
    j3 = fit_soil(t_one, ("c", "phi", "K"), start=start3, max_iter=50)
    res["jaxterra_3param_fit_s"] = time.perf_counter() - t0
    res["jaxterra_x"] = [float(v) for v in j3.values]
    res["speedup_vs_scipy_3param"] = res["scipy_3param_fit_s"] / res["jaxterra_3param_fit_s"]
    print(json.dumps(res))


if __name__ == "__main__":
    main()
