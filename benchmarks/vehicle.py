"""Vehicle simulation throughput: jaxterra.vehicle.simulate (float32, jit + vmap) against a plain
NumPy/SciPy implementation of the same model for one vehicle (solve_ivp with quad in the
right-hand side), timed in the same run. Prints one JSON line.

Scenario: the seed's validation run (Miszklevitz 1973, section V): M151A1-like vehicle, 15 %
slope, c = 0, n = 1, K = 0.2 in, tan(phi) = 0.28, k_phi = 40 lb/in^3 (jaxterra.vehicle.seed_soil;
k_c and k_u chosen), started at 60 in/s, dt = 1 ms, gear held in first.

With ``--baseline DIR`` (a checkout of an earlier version) the 1,000-vehicle x 3 s run is
compiled with that version's jaxterra and with this one in two subprocesses held side by side,
then run by each in turn, seven rounds (``_side_by_side.py``); the JSON line carries the median
of the paired ratios of vehicle-steps per CPU-second (:func:`against_baseline`).

Usage: python benchmarks/vehicle.py [--quick] [--baseline DIR]
"""

from __future__ import annotations

import json
import math
import os
import resource
import sys
import time

import jax
import jax.numpy as jnp
import numpy as np
from _side_by_side import Worker, side_by_side
from scipy import integrate

from jaxterra import vehicle as jv
from jaxterra.soil import INCH, POUND_FORCE

DT = 1e-3
GRADE = 0.15


def _soil():
    return jv.seed_soil(40.0)


def _prepared(batch: int, n_steps: int, method: str):
    """(compiled vmapped run, its argument, compile seconds) of ``batch`` vehicles."""
    vehicle = jv.m151a1()
    terrain = jv.Terrain.slope(_soil(), GRADE, length=12.0, spacing=0.02, start=-3.0)
    s0 = jv.rest_state(vehicle, terrain, x=0.0, speed=60 * INCH)
    kphi = jnp.linspace(30.0, 50.0, batch) * POUND_FORCE / INCH**3

    def one(k):
        t = terrain.replace(soil=terrain.soil.replace(k_phi=k))
        tr = jv.simulate(vehicle, t, s0, DT, n_steps, save_every=n_steps // 10, method=method,
                         fixed_gear=0)
        return tr.final_state.x, tr.speed

    f = jax.jit(jax.vmap(one))
    t0 = time.perf_counter()
    compiled = f.lower(kphi).compile()
    return compiled, kphi, time.perf_counter() - t0


def jax_rate(batch: int, n_steps: int, method: str):
    compiled, kphi, compile_s = _prepared(batch, n_steps, method)
    jax.block_until_ready(compiled(kphi))          # warm-up
    runs, cpus = [], []
    for _ in range(2):  # the better of two calls: this shared machine's speed drifts
        t2, c2 = time.perf_counter(), time.process_time()
        out = compiled(kphi)
        jax.block_until_ready(out)
        runs.append(time.perf_counter() - t2)
        cpus.append(time.process_time() - c2)
    run_s = min(runs)
    return {"batch": batch, "steps": n_steps, "method": method, "compile_s": compile_s,
            "run_s": run_s, "vehicle_steps_per_s": batch * n_steps / run_s,
            "vehicle_steps_per_cpu_s": batch * n_steps / min(cpus),
            "finite": bool(np.all(np.isfinite(np.asarray(out[0]))))}


def against_baseline(src: str, batch: int = 1000, n_steps: int = 3000, rounds: int = 7):
    """This version's and ``src``'s vehicle-steps per CPU-second on the same run: both compiled
    in subprocesses held side by side and called in turn (:mod:`_side_by_side`); the ratio is
    the median over the rounds of the paired calls' ratios."""
    setup = (f"from vehicle import _prepared\nf, k, _ = _prepared({batch}, {n_steps}, "
             "'hamming')\ndef run():\n    return f(k)\n")
    this_src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    workers = {"baseline": Worker(src, setup), "this": Worker(this_src, setup)}
    cpu = side_by_side(workers, rounds)
    for w in workers.values():
        w.close()
    base, this = (batch * n_steps / cpu[name] for name in ("baseline", "this"))
    return {"src": workers["baseline"].where, "this_src": workers["this"].where,
            "batch": batch, "steps": n_steps,
            "baseline_vehicle_steps_per_cpu_s": base.tolist(),
            "this_vehicle_steps_per_cpu_s": this.tolist(),
            "ratio_cpu": float(np.median(this / base))}


# ------------------------------------------------------------------ plain NumPy / SciPy model
def scipy_rhs_factory():
    """The same equations (rigid wheels, virgin slope, no rut read yet) in NumPy + quad."""
    v = jv.m151a1()
    s = _soil()
    r, b = float(v.front_wheel.radius), float(v.front_wheel.width)
    k = float(s.k_c) / b + float(s.k_phi)
    ku = float(s.k_unload)
    tanp, K = math.tan(float(s.phi)), float(s.K)
    a = np.asarray(v.axle_x, float)
    ez = np.asarray(v.axle_z, float)
    m = np.asarray(v.unsprung_mass, float)
    Mh, Iy = float(v.hull_mass), float(v.pitch_inertia)
    ks, cs = np.asarray(v.spring_stiffness, float), np.asarray(v.damping, float)
    pre = np.asarray(v.spring_preload, float)
    pt = v.powertrain
    G = float(pt.gear_ratios[0]) * float(pt.final_drive)
    Ieff = float(v.wheel_inertia) + float(pt.engine_inertia) * G * G
    sp, tq = np.asarray(pt.engine_speed, float), np.asarray(pt.engine_torque, float)
    g = 9.80665
    tg = math.atan(GRADE)

    def wheel(px, pz, vx, vz, w):
        d = (pz - GRADE * px) * math.cos(tg)
        pen = r - d
        if pen <= 0:
            return 0.0, 0.0, 0.0
        al = math.acos(1 - pen / r)
        p1, p2 = tg - math.pi / 2 + al, tg - math.pi / 2 - al
        p0 = 0.5 * (p1 + p2)
        zm = r * (math.sin(tg - p0) - math.sin(tg - p1))
        smax = min(k * max(zm, 0.0), ku * max(pen, zm))
        h = p1 - p2
        D = max(abs(w * r), math.sqrt(vx * vx + vz * vz + 0.01))

        def sig(p):
            t = (p1 - p) / h
            return smax * 4 * t * (1 - t)

        def tau(p):
            j = (w * r * r * (p1 - p) + r * (vx * (math.cos(p) - math.cos(p1))
                                             + vz * (math.sin(p) - math.sin(p1)))) / D
            x = max(min(j / K, 80.0), -80.0)
            return sig(p) * tanp * (1 - math.exp(-x) if x >= 0 else math.exp(x) - 1)

        def q(fn):
            return integrate.quad(fn, p2, p1, epsrel=1e-6, limit=50)[0]
        fx = -b * r * q(lambda p: sig(p) * math.cos(p) + tau(p) * math.sin(p))
        fz = b * r * q(lambda p: -sig(p) * math.sin(p) + tau(p) * math.cos(p))
        mt = b * r * r * q(tau)
        return 2 * fx, 2 * fz, 2 * mt

    def rhs(t, y):
        X, Z, th, z1, z2, vx, vz, thd, z1d, z2d, w = y
        c, sn = math.cos(th), math.sin(th)
        zz = np.array([z1, z2])
        zd = np.array([z1d, z2d])
        e = ez + zz
        px = X + c * a - sn * e
        pz = Z + sn * a + c * e
        hvx = vx + thd * (-sn * a - c * e) - sn * zd
        hvz = vz + thd * (c * a - sn * e) + c * zd
        F = [wheel(px[i], pz[i], hvx[i], hvz[i], w) for i in range(2)]
        fx = np.array([f[0] for f in F])
        fz = np.array([f[1] for f in F])
        mt = sum(f[2] for f in F)
        bx = thd**2 * (-c * a + sn * e) - 2 * thd * zd * c
        bz = thd**2 * (-sn * a - c * e) - 2 * thd * zd * sn
        jtx, jtz = -sn * a - c * e, c * a - sn * e
        gx, gz = fx - m * bx, fz - m * g - m * bz
        drive = np.interp(max((w + thd) * G, 0.0), sp, tq) * G * float(pt.efficiency)
        susp = pre + ks * zz + cs * zd
        Q = np.array([gx.sum(), gz.sum() - Mh * g, (jtx * gx + jtz * gz).sum() + drive,
                      -sn * gx[0] + c * gz[0] - susp[0], -sn * gx[1] + c * gz[1] - susp[1]])
        mt_ = Mh + m.sum()
        M = np.array([
            [mt_, 0, (m * jtx).sum(), -sn * m[0], -sn * m[1]],
            [0, mt_, (m * jtz).sum(), c * m[0], c * m[1]],
            [(m * jtx).sum(), (m * jtz).sum(), Iy + (m * (a * a + e * e)).sum(), m[0] * a[0],
             m[1] * a[1]],
            [-sn * m[0], c * m[0], m[0] * a[0], m[0], 0],
            [-sn * m[1], c * m[1], m[1] * a[1], 0, m[1]]])
        qdd = np.linalg.solve(M, Q)
        return [vx, vz, thd, z1d, z2d, *qdd, (drive - mt) / Ieff]

    terrain = jv.Terrain.slope(s, GRADE, length=12.0, spacing=0.02, start=-3.0)
    s0 = jv.rest_state(v, terrain, x=0.0, speed=60 * INCH)
    y0 = [float(s0.x), float(s0.z), float(s0.pitch), *map(float, s0.wheel_heave),
          float(s0.vx), float(s0.vz), float(s0.pitch_rate), *map(float, s0.wheel_heave_rate),
          float(s0.spin)]
    return rhs, y0


def scipy_rate(t_end: float):
    rhs, y0 = scipy_rhs_factory()
    t0 = time.perf_counter()
    sol = integrate.solve_ivp(rhs, (0.0, t_end), y0, method="RK45", max_step=DT, rtol=1e-6,
                              atol=1e-9)
    wall = time.perf_counter() - t0
    return {"t_end_s": t_end, "wall_s": wall, "nfev": int(sol.nfev),
            "vehicle_steps_per_s": (t_end / DT) / wall, "success": bool(sol.success)}


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    quick = "--quick" in argv
    baseline = argv[argv.index("--baseline") + 1] if "--baseline" in argv else None
    steps_full = 300 if quick else 3000
    runs = []
    for batch, steps in [(1, steps_full), (100, steps_full), (1000, steps_full),
                         (10000, 300 if not quick else 100)]:
        if quick and batch > 1000:
            continue
        runs.append(jax_rate(batch, steps, "hamming"))
    runs.append(jax_rate(1000, 300, "rk4"))
    ref = scipy_rate(0.02 if quick else 0.05)
    best = max(r["vehicle_steps_per_s"] for r in runs if r["method"] == "hamming")
    target = next((r for r in runs if r["batch"] == 1000 and r["method"] == "hamming"), None)
    out = {
        "benchmark": "vehicle",
        "device": jax.devices()[0].platform,
        "dtype": "float32",
        "dt_s": DT,
        "jax": runs,
        "scipy": ref,
        "ratio_best_jax_to_scipy": best / ref["vehicle_steps_per_s"],
        "target_1000x3s_wall_s": (None if target is None else
                                  1000 * 3000 / target["vehicle_steps_per_s"]),
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0,
    }
    if baseline:
        out["baseline"] = against_baseline(baseline)
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
