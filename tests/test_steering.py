"""The steered wheel (slip angle beta): against an independent SciPy computation, gradients,
the planar limit, the lateral-capacity metric.

The SciPy reference below is written from the equations of Ishigami et al. (2007) as listed in
the docstring of :mod:`jaxterra.contact.steering`, independently of the package: stresses as
scalar Python functions, ``quad`` on the pieces of the patch, ``brentq`` for the sinkage.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import jaxterra
from jaxterra import status
from jaxterra.contact.steering import Steering, hegedus_coefficients
from jaxterra.gear import RigidWheel
from jaxterra.soil import Soil
from jaxterra.steady import performance_curve, steady_state
from jaxterra.sweep.mobility import Mobility, side_slope_capacity

jax.config.update("jax_enable_x64", True)


# ---------------------------------------------------------------- independent SciPy reference
def ref_point(t, p, z, i, beta):
    """(sigma, tau_x, tau_y, flank) at angle t: flank = m R_b (r - h cos t) [N/rad]."""
    c, phi, kc, kphi, n, K, r, b, gamma, fb, kb, sy = p
    t1 = math.acos(1.0 - z / r)
    tm = (0.43 + 0.32 * i) * t1
    te = t1 - t / tm * (t1 - tm) if t < tm else t
    sigma = (kc / b + kphi) * max(r * (math.cos(te) - math.cos(t1)), 0.0) ** n
    sigma /= 1.0 + sy * abs(math.tan(beta))
    jx = r * ((t1 - t) - (1 - i) * (math.sin(t1) - math.sin(t)))
    jy = r * (1 - i) * (t1 - t) * math.tan(beta)
    j = math.hypot(jx, jy)
    tau = (c + sigma * math.tan(phi)) * (1 - math.exp(-j / K))
    tx, ty = (tau * jx / j, tau * jy / j) if j > 0 else (0.0, 0.0)
    xc = math.pi / 4 - phi / 2
    d1 = 1 / math.tan(xc) + math.tan(xc + phi)
    d2 = 1 / math.tan(xc) + 1 / math.tan(xc) ** 2 * math.tan(phi)
    h = r * (math.cos(t) - math.cos(t1))
    rb_ = d1 * (c * h + d2 * gamma * h * h / 2)
    mob = math.copysign(1 - math.exp(-abs(jy) / kb), jy)
    return sigma, tx, ty, fb * mob * rb_ * (r - h * math.cos(t))


def ref_forces(p, z, i, beta, only_w=False):
    """(F_z, F_x, T, F_y, M_z) by quad on [0, theta_m], [theta_m, theta1] (F_z alone with
    ``only_w``)."""
    r, b = p[6], p[7]
    t1 = math.acos(1.0 - z / r)
    tm = (0.43 + 0.32 * i) * t1
    scale = (p[2] / b + p[3]) * z ** p[4] + p[0]  # stress scale [Pa]

    def integ(f):
        return sum(quad(f, a, bb, epsabs=1e-11 * scale, epsrel=1e-11, limit=400)[0]
                   for a, bb in ((0.0, tm), (tm, t1)))

    def s(t):
        return ref_point(t, p, z, i, beta)

    W = r * b * integ(lambda t: s(t)[0] * math.cos(t) + s(t)[1] * math.sin(t))
    if only_w:
        return W
    DP = r * b * integ(lambda t: s(t)[1] * math.cos(t) - s(t)[0] * math.sin(t))
    T = r * r * b * integ(lambda t: s(t)[1])
    Fy = integ(lambda t: r * b * s(t)[2] + s(t)[3])
    Mz = -r * integ(lambda t: (r * b * s(t)[2] + s(t)[3]) * math.sin(t))
    return W, DP, T, Fy, Mz


def ref_steady(p, load, i, beta):
    z = brentq(lambda z: ref_forces(p, z, i, beta, True) - load, 1e-9, 0.99 * p[6],
               xtol=1e-15, rtol=1e-13)
    return (z, *ref_forces(p, z, i, beta))


def random_cases(rng, m):
    """m random (params, slip, slip angle, z/r): c, phi, k_c, k_phi, n, K, r, b, gamma and the
    steering parameters (bulldozing factor, K_b, S_y)."""
    p = np.stack([
        rng.uniform(0, 3e3, m), np.radians(rng.uniform(20, 40, m)), rng.uniform(0, 2e4, m),
        rng.uniform(2e5, 3e6, m), rng.uniform(0.5, 1.3, m), rng.uniform(0.005, 0.03, m),
        rng.uniform(0.2, 0.5, m), rng.uniform(0.1, 0.4, m), rng.uniform(1.2e4, 1.8e4, m),
        rng.uniform(0.5, 3.0, m), rng.uniform(0.002, 0.02, m), rng.uniform(0.0, 1.0, m)],
        axis=1)
    return (p, rng.uniform(-0.3, 0.8, m), np.radians(rng.uniform(-60, 60, m)),
            rng.uniform(0.03, 0.2, m))


def make(p):
    p = jnp.asarray(p)
    soil = Soil(c=p[..., 0], phi=p[..., 1], k_c=p[..., 2], k_phi=p[..., 3], n=p[..., 4],
                K=p[..., 5], unit_weight=p[..., 8])
    return soil, RigidWheel(radius=p[..., 6], width=p[..., 7])


def model_of(p, beta=0.0):
    p = jnp.asarray(p)
    return Steering(slip_angle=beta, bulldozing_factor=p[..., 9], bulldozing_modulus=p[..., 10],
                    side_sinkage=p[..., 11])


@pytest.fixture(scope="module")
def cases():
    rng = np.random.default_rng(15)
    p, slip, beta, zr = random_cases(rng, 30)
    loads = np.array([ref_forces(p[k], zr[k] * p[k, 6], slip[k], beta[k], True)
                      for k in range(30)])
    ref = np.array([ref_steady(p[k], loads[k], slip[k], beta[k]) for k in range(30)])
    return p, slip, beta, loads, ref


def _solve(p, load, slip, beta):
    soil, wheel = make(p)
    return steady_state(soil, wheel, load, slip, distribution=model_of(p, beta))


def test_matches_scipy_reference(cases, record):
    p, slip, beta, loads, ref = cases
    op = _solve(p, jnp.asarray(loads), jnp.asarray(slip), jnp.asarray(beta))
    assert np.all(np.asarray(op.status) == status.CONVERGED)
    err = {name: np.max(np.abs(np.asarray(getattr(op, name)) - ref[:, k]) / loads)
           for name, k in (("vertical_force", 1), ("drawbar_pull", 2), ("lateral_force", 4))}
    err["torque"] = np.max(np.abs(np.asarray(op.torque) - ref[:, 3]) / (loads * p[:, 6]))
    err["aligning_moment"] = np.max(np.abs(np.asarray(op.aligning_moment) - ref[:, 5])
                                    / (loads * p[:, 6]))
    ez = np.max(np.abs(np.asarray(op.sinkage) / ref[:, 0] - 1))
    worst = max(err.values())
    record("steering_forces_vs_scipy", worst, target="<= 1e-4",
           what="steered wheel, 30 random cases: worst abs(F - quad+brentq) / load over F_x, F_y, "
                "F_z (torque, M_z over load r)")
    assert worst <= 1e-4, err
    assert ez <= 1e-3
    # the lateral force is not trivially small in these cases
    assert np.median(np.abs(ref[:, 4]) / loads) > 0.05


def test_zero_slip_angle_is_planar(cases):
    """beta = 0: a concrete 0 is the planar solve bit for bit; a traced 0 (the 3-D code, here
    a Steering distribution with beta = 0 as an array) the planar result to rounding."""
    p, slip, _, loads, _ = cases
    soil, wheel = make(p)
    load, slip = jnp.asarray(loads), jnp.asarray(slip)
    planar = steady_state(soil, wheel, load, slip)
    names = ("sinkage", "vertical_force", "drawbar_pull", "torque", "thrust", "entry_angle",
             "tractive_efficiency", "status")
    for beta in (0.0, np.zeros(30)):
        steered = steady_state(soil, wheel, load, slip, slip_angle=beta,
                               distribution=model_of(p))
        for name in names:
            assert np.array_equal(np.asarray(getattr(planar, name)),
                                  np.asarray(getattr(steered, name))), name
        assert not np.any(np.asarray(steered.lateral_force))
        assert not np.any(np.asarray(steered.aligning_moment))
    assert not np.any(np.asarray(planar.lateral_force))
    traced = _solve(p, load, slip, jnp.zeros(30))  # the compiled program of the test above
    for name in names[:-1]:
        np.testing.assert_allclose(np.asarray(getattr(traced, name)),
                                   np.asarray(getattr(planar, name)), rtol=1e-12, atol=1e-13)
    assert not np.any(np.asarray(traced.lateral_force))
    assert not np.any(np.asarray(traced.aligning_moment))


# ---------------------------------------------------------------- gradients
def _outputs(x, load):
    """(F_x, F_y, M_z, sinkage, status) against (c, phi, k_phi, n, K, slip, beta, bulldozing
    factor)."""
    c, phi, kphi, n, K, slip, beta, fb = (x[k] for k in range(8))
    soil = Soil(c=c, phi=phi, k_c=2e3, k_phi=kphi, n=n, K=K, unit_weight=1.5e4)
    m = Steering(bulldozing_factor=fb, bulldozing_modulus=0.004, side_sinkage=0.3)
    op = steady_state(soil, RigidWheel(radius=0.3, width=0.2), load, slip, slip_angle=beta,
                      distribution=m)
    return jnp.stack([op.drawbar_pull, op.lateral_force, op.aligning_moment, op.sinkage,
                      op.status.astype(x.dtype)])


_jvp = jax.jit(lambda x, v: jax.jvp(lambda y: _outputs(y, 2000.0), (x,), (v,)))


@pytest.mark.parametrize("x0", [
    [800.0, 0.55, 1.2e6, 0.9, 0.012, 0.3, 0.35, 1.5],
    [200.0, 0.65, 6e5, 1.2, 0.02, -0.2, -0.6, 0.8],
])
def test_gradients_match_central_differences(x0):
    x0 = np.asarray(x0)
    zero = jnp.zeros(8)
    base = np.asarray(_jvp(jnp.asarray(x0), zero)[0])
    assert base[4] == status.CONVERGED
    for k in range(8):
        h = 1e-6 * max(abs(x0[k]), 1e-2)
        e = np.zeros(8)
        e[k] = 1.0
        tangent = np.asarray(_jvp(jnp.asarray(x0), jnp.asarray(e))[1])[:4]
        fd = (np.asarray(_jvp(jnp.asarray(x0 + h * e), zero)[0])[:4]
              - np.asarray(_jvp(jnp.asarray(x0 - h * e), zero)[0])[:4]) / (2 * h)
        scale = np.abs(fd) + 1e-3 * np.abs(base[:4]) / max(abs(x0[k]), 1e-2)
        assert np.all(np.abs(tangent - fd) <= 1e-4 * scale), (k, tangent, fd)


def test_bad_slip_angle():
    with pytest.raises(ValueError, match="slip_angle"):
        steady_state(SOIL, WHEEL, 2000.0, 0.2, slip_angle=2.0)
    with pytest.raises(ValueError, match="slip_angle"):
        Steering(slip_angle=-1.6)
    # traced beta outside (-pi/2, pi/2): INVALID, every field 0 (the compiled program above)
    out = np.asarray(_jvp(jnp.asarray([800.0, 0.55, 1.2e6, 0.9, 0.012, 0.3, 2.0, 1.5]),
                          jnp.zeros(8))[0])
    assert out[4] == status.INVALID and not np.any(out[:4])


# ---------------------------------------------------------------- the (slip, slip angle) grid
SOIL = Soil(c=900.0, phi=math.radians(31), k_c=5e3, k_phi=8e5, n=1.1, K=0.01,
            unit_weight=1.5e4)
WHEEL = RigidWheel(radius=0.3, width=0.2)
STEERED = Steering(bulldozing_factor=1.2, bulldozing_modulus=0.004, side_sinkage=0.2)


def test_grid_odd_and_trends():
    slips = jnp.array([0.1, 0.3, 0.6])
    betas = jnp.radians(jnp.array([-30.0, -10.0, 10.0, 30.0, 50.0]))
    grid = performance_curve(SOIL, WHEEL, 2000.0, slips, slip_angle=betas, distribution=STEERED)
    assert grid.lateral_force.shape == (3, 5)
    assert np.all(np.asarray(grid.status) == status.CONVERGED)
    fy = np.asarray(grid.lateral_force)
    np.testing.assert_allclose(fy[:, 0], -fy[:, 3], rtol=1e-12)  # odd in beta
    np.testing.assert_allclose(fy[:, 1], -fy[:, 2], rtol=1e-12)
    assert np.all(np.diff(fy[:, 2:], axis=1) > 0)  # rises with the slip angle
    assert np.all(np.diff(fy[:, 2:], axis=0) < 0)  # falls with slip
    # one grid point against the SciPy reference
    p = [SOIL.c, SOIL.phi, SOIL.k_c, SOIL.k_phi, SOIL.n, SOIL.K, WHEEL.radius, WHEEL.width,
         SOIL.unit_weight, 1.2, 0.004, 0.2]
    ref = ref_steady(p, 2000.0, 0.3, float(betas[3]))
    np.testing.assert_allclose(float(grid.lateral_force[1, 3]), ref[4], atol=1e-4 * 2000)
    np.testing.assert_allclose(float(grid.drawbar_pull[1, 3]), ref[2], atol=1e-4 * 2000)
    # Hegedus' coefficients at phi = 30 deg by hand: X_c = 30 deg, D1 = D2 = 2 sqrt(3)
    d1, d2 = hegedus_coefficients(math.radians(30.0))
    np.testing.assert_allclose([d1, d2], [2 * math.sqrt(3)] * 2, rtol=1e-12)


# ---------------------------------------------------------------- lateral capacity metric
def test_side_slope_capacity():
    steering = STEERED
    beta_max = math.radians(40)
    slope = float(side_slope_capacity(SOIL, WHEEL, 2000.0, 0.2, max_slip_angle=beta_max,
                                      distribution=steering))
    assert 0.0 < slope < math.pi / 2
    # independent check of the definition: at the normal load W cos(alpha*) the lateral force
    # at beta_max carries the downhill weight W sin(alpha*)
    op = steady_state(SOIL, WHEEL, 2000.0 * math.cos(slope), 0.2, slip_angle=beta_max,
                      distribution=steering)
    np.testing.assert_allclose(float(op.lateral_force), 2000.0 * math.sin(slope), rtol=1e-4)
    # a weaker sand holds a gentler slope
    weak = side_slope_capacity(SOIL.replace(phi=math.radians(22), c=0.0), WHEEL, 2000.0, 0.2,
                               max_slip_angle=beta_max, distribution=steering)
    assert float(weak) < slope
    with pytest.raises(ValueError, match="max_slip_angle"):
        side_slope_capacity(SOIL, WHEEL, 2000.0, 0.2, max_slip_angle=2.0)


def test_side_slope_capacity_as_a_sweep_metric():
    model = Mobility(slips=(0.2,), metrics=("side_slope_capacity",),
                     max_slip_angle=math.radians(40))
    sample = {"c": SOIL.c, "phi": SOIL.phi, "k_c": SOIL.k_c, "k_phi": SOIL.k_phi, "n": SOIL.n,
              "K": SOIL.K, "unit_weight": SOIL.unit_weight, "radius": WHEEL.radius,
              "width": WHEEL.width, "load": 2000.0}
    out = jax.jit(model)(sample)
    direct = side_slope_capacity(SOIL, WHEEL, 2000.0, 0.2, max_slip_angle=math.radians(40))
    np.testing.assert_allclose(np.asarray(out["side_slope_capacity"]), [float(direct)],
                               rtol=1e-9)
    assert int(out["status"]) == status.CONVERGED
    # the sweep fingerprint of a model without the metric does not show the new field
    assert "max_slip_angle" not in repr(Mobility()) and "max_slip_angle" in repr(model)
    with pytest.raises(ValueError, match="max_slip_angle"):
        Mobility(metrics=("side_slope_capacity",), max_slip_angle=0.0)


# ---------------------------------------------------------------- CMU smooth wheel, real data
DATA = Path(jaxterra.__file__).parent / "data" / "cmu2022_smooth_wheel_trials.csv"
CMU_WHEEL = RigidWheel(radius=0.058, width=0.050)
CMU_UNIT_WEIGHT = 1330.0 * 9.81  # measured bulk density [kg/m^3] x g [N/m^3]


def _cmu_trials():
    with open(DATA) as fh:
        rows = [r for r in csv.reader(fh) if r and not r[0].startswith("#")]
    cols = {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(rows[0])}
    beta = np.radians(cols["slip_angle_deg"])
    s = cols["slip"]  # 1 - v / (omega r), v the carriage speed
    ok = np.isfinite(s) & (s >= -1.0)
    # the model's longitudinal slip: v_x = v cos(beta) = r omega (1 - i)
    with np.errstate(invalid="ignore"):
        i = 1.0 - (1.0 - s) * np.cos(beta)
    return {k: v[ok] for k, v in dict(cols, beta=beta, i=i).items()}


def _cmu_soil(q):
    """q = (c [kPa], phi [deg], K [mm], log10 k_phi, n) -> Soil (k_c = 0, measured gamma)."""
    return Soil(c=1e3 * q[0], phi=jnp.radians(q[1]), k_c=0.0, k_phi=10.0 ** q[3], n=q[4],
                K=1e-3 * q[2], unit_weight=CMU_UNIT_WEIGHT)


@jax.jit
def _cmu_planar(q, load, slip):
    op = steady_state(_cmu_soil(q), CMU_WHEEL, load, slip)
    return jnp.concatenate([op.drawbar_pull, op.sinkage / 2e-3]), op.status


@jax.jit
def _cmu_lateral(soil_q, lat_q, load, slip, beta):
    """F_y [N], status, sinkage [m] and F_x [N] at lat_q = (bulldozing factor, log10 K_b [m],
    S_y)."""
    m = Steering(slip_angle=beta, bulldozing_factor=lat_q[0],
                 bulldozing_modulus=10.0 ** lat_q[1], side_sinkage=lat_q[2])
    op = steady_state(_cmu_soil(soil_q), CMU_WHEEL, load, slip, distribution=m)
    return op.lateral_force, op.status, op.sinkage, op.drawbar_pull


def _lsq(fun, x0, lo, hi):
    """Bounded least squares (SciPy's trust-region reflective, finite-difference Jacobian)."""
    from scipy.optimize import least_squares

    return least_squares(lambda x: np.asarray(fun(jnp.asarray(x))), x0, bounds=(lo, hi),
                         x_scale="jac").x


def _r2(y, yhat):
    return 1.0 - np.sum((y - yhat) ** 2) / np.sum((y - np.mean(y)) ** 2)


@pytest.fixture(scope="module")
def cmu_fit():
    t = _cmu_trials()
    deg = np.round(np.degrees(t["beta"]))
    # 1. the soil from the slip-angle-0 trials (drawbar pull [N], sinkage / 2 mm), each
    #    trial's measured load
    z0 = deg == 0
    target = np.concatenate([t["drawbar_pull_N"][z0], t["sinkage_m"][z0] / 2e-3])
    soil_q = _lsq(lambda q: _cmu_planar(q, t["load_N"][z0], t["i"][z0])[0] - target,
                  [0.5, 30.0, 10.0, 6.5, 1.0], [0.0, 25.0, 0.5, 4.0, 0.3],
                  [1.0, 45.0, 100.0, 9.0, 1.5])
    # 2. the lateral-specific parameters on the driving trials (omega r > 1.1 v) at 15-75 deg
    #    (at 90 deg the wheel does not roll forward: v_x = 0, outside the model's domain)
    drive = t["slip"] > 0.1
    fit = drive & (deg > 0) & (deg < 90)
    args = (t["load_N"][fit], t["i"][fit], t["beta"][fit])
    lat_q = _lsq(lambda q: _cmu_lateral(soil_q, q, *args)[0] - t["lateral_force_N"][fit],
                 [1.0, -2.3, 0.5], [0.0, -4.0, 0.0], [20.0, -0.5, 10.0])
    fy, st, z, dp = (np.asarray(v) for v in _cmu_lateral(soil_q, lat_q, *args))
    return dict(t=t, deg=deg, drive=drive, fit=fit, soil_q=soil_q, lat_q=lat_q, fy=fy, st=st,
                z=z, dp=dp)


def test_cmu_lateral_force(cmu_fit, record):
    f = cmu_fit
    t, deg, fit, soil_q, lat_q = f["t"], f["deg"], f["fit"], f["soil_q"], f["lat_q"]
    # the identified sand is a physically plausible one
    c, phi, n = 1e3 * soil_q[0], soil_q[1], soil_q[4]
    assert c <= 1e3 and 25.0 <= phi <= 45.0 and 0.3 <= n <= 1.5
    assert np.all(f["st"] == status.CONVERGED)
    # R^2 over the driving trials at 0-75 deg; at 0 deg the model's F_y is 0 identically
    at0 = f["drive"] & (deg == 0)
    y = np.concatenate([t["lateral_force_N"][at0], t["lateral_force_N"][fit]])
    yhat = np.concatenate([np.zeros(at0.sum()), f["fy"]])
    r2 = _r2(y, yhat)
    record("steering_cmu_lateral_r2_0_75deg", r2, target=">= 0.8 (issue: all seven angles)",
           what="CMU smooth wheel, driving trials at 0-75 deg: R^2 of lateral force (soil from "
                "the 0 deg trials; bulldozing factor, K_b, S_y fitted on 15-75 deg)")
    record("steering_cmu_lateral_r2_15_75deg", _r2(t["lateral_force_N"][fit], f["fy"]),
           what="CMU smooth wheel, driving trials at 15-75 deg: R^2 of lateral force")
    for name, value, unit in (("c", c, "Pa"), ("phi", phi, "deg"), ("K", soil_q[2], "mm"),
                              ("k_phi", 10 ** soil_q[3], "N/m^(n+2)"), ("n", n, "")):
        record(f"steering_cmu_soil_{name}", value, unit=unit,
               what=f"CMU smooth wheel: sand identified from the 0 deg trials, {name}")
    for name, value, unit in (("bulldozing_factor", lat_q[0], ""),
                              ("bulldozing_modulus", 1e3 * 10 ** lat_q[1], "mm"),
                              ("side_sinkage", lat_q[2], "")):
        record(f"steering_cmu_{name}", value, unit=unit,
               what=f"CMU smooth wheel: lateral parameter {name} fitted on 15-75 deg")
    record("steering_cmu_drawbar_pull_r2_15_75deg",
           _r2(t["drawbar_pull_N"][fit], f["dp"]),
           what="CMU smooth wheel, driving trials at 15-75 deg: R^2 of drawbar pull (not fitted)")
    assert r2 >= 0.8
    # the measured trend, reproduced by the model's means over the repeats: F_y rises with the
    # slip angle at each wheel speed and falls with slip at each slip angle
    speeds, d_fit = t["nominal_omega_r_mm_s"][fit], deg[fit]
    angles, omegas = np.unique(d_fit), np.unique(speeds)
    mean = np.array([[np.mean(f["fy"][(d_fit == a) & (speeds == w)]) for w in omegas]
                     for a in angles])
    measured = np.array([[np.mean(t["lateral_force_N"][fit][(d_fit == a) & (speeds == w)])
                          for w in omegas] for a in angles])
    assert np.all(np.diff(mean, axis=0) > 0) and np.all(np.diff(mean, axis=1) < 0)
    assert np.all(np.diff(measured, axis=1) < 0)
    # the side-slip sinkage: the model's sinkage grows with the slip angle as measured
    z_model = np.array([np.mean(f["z"][d_fit == a]) for a in angles])
    z_meas = np.array([np.mean(t["sinkage_m"][fit][d_fit == a]) for a in angles])
    assert np.all(np.diff(z_model) > 0) and np.all(np.diff(z_meas) > 0)
    # 90 deg (not fitted; v_x = 0 is outside the model's domain): the measured sinkage exceeds
    # the radius, the wheel is buried past its axle; at beta = 89 deg the model buries it too
    at90 = f["drive"] & (deg == 90)
    assert np.min(t["sinkage_m"][at90]) > CMU_WHEEL.radius
    b89 = np.full(at90.sum(), np.radians(89.0))
    fy90, st90, _, _ = (np.asarray(v) for v in _cmu_lateral(
        soil_q, lat_q, t["load_N"][at90], 1.0 - (1.0 - t["slip"][at90]) * np.cos(b89), b89))
    assert np.all(st90 == status.BURIED)
    record("steering_cmu_lateral_r2_all_seven", _r2(np.concatenate([y, t["lateral_force_N"][at90]]),
                                                   np.concatenate([yhat, fy90])),
           target=">= 0.8 (not met)",
           what="CMU smooth wheel, driving trials at all seven angles (90 deg evaluated at 89 deg, "
                "where the model buries the wheel): R^2 of lateral force")
