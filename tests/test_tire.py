"""Flexible tire: soil pressure capped at P' = Pi + Pc, flat zone, rigid-wheel limit.

An independent SciPy computation (stress written as scalar functions, capped at P', integrated
with ``quad`` and solved with ``brentq``) checks the tire's operating point.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from jaxterra import status
from jaxterra.gear import FlexibleTire, RigidWheel
from jaxterra.soil import Soil
from jaxterra.steady import performance_curve, steady_state
from jaxterra.tire import deflection, flat_zone_sinkage, rut_depth
from jaxterra.wheel import WongReece, wong_reece_stresses

jax.config.update("jax_enable_x64", True)

C, PHI, KC, KPHI, N, K = 1.0e3, 0.5, 5.0e3, 8.0e5, 1.0, 0.02
R, B, LOAD = 0.4, 0.3, 3000.0
SOIL = Soil(C, PHI, KC, KPHI, N, K)


def ref_tire(limit, slip, load=LOAD, n=N):
    """(rut depth, z_TH, W, DP, T) of the capped Wong-Reece tire, by quad + brentq (its flat
    zone horizontal)."""
    k = KC / B + KPHI

    def stress(t, z):
        t1 = math.acos(1 - z / R)
        tm = (0.43 + 0.32 * slip) * t1
        te = t1 - t / tm * (t1 - tm) if t < tm else t
        sigma = min(k * max(R * (math.cos(te) - math.cos(t1)), 0.0) ** n, limit)
        j = R * ((t1 - t) - (1 - slip) * (math.sin(t1) - math.sin(t)))
        # flat zone [tb, tf]: the tread slides along the chord, dj = i r cos(t) dt
        zp = (limit / k) ** (1 / n)
        x = math.cos(t1) + zp / R
        tf = min(max(math.acos(x) if x < 1 else 0.0, tm), t1)
        tb = (t1 - tf) / (t1 - tm) * tm
        lo = min(max(t, tb), tf)
        j -= R * ((tf - lo) - (math.sin(tf) - math.sin(lo)))
        mob = 1 - math.exp(-j / K) if j >= 0 else math.exp(j / K) - 1
        # on the flat zone the tread is horizontal: pressure vertical, shear horizontal
        sine = 0.0 if tb < t < tf else math.sin(t)
        return sigma, (C + sigma * math.tan(PHI)) * mob, sine

    def forces(z):
        t1 = math.acos(1 - z / R)
        tm = (0.43 + 0.32 * slip) * t1
        zp = (limit / k) ** (1 / n)
        x = math.cos(t1) + zp / R
        tf = min(max(math.acos(x) if x < 1 else 0.0, tm), t1)
        tb = (t1 - tf) / (t1 - tm) * tm
        edges = sorted({0.0, tb, tm, tf, t1})  # the flat zone's edges are kinks too

        def integ(f):
            return sum(quad(f, a, b, epsabs=1e-7, epsrel=1e-11, limit=400)[0]
                       for a, b in zip(edges[:-1], edges[1:]) if b > a)
        def w_of(t):
            s_, tau, sine = stress(t, z)
            return s_ * math.cos(t) + tau * sine

        def dp_of(t):
            s_, tau, sine = stress(t, z)
            return tau * math.cos(t) - s_ * sine

        W = R * B * integ(w_of)
        DP = R * B * integ(dp_of)
        T = R * R * B * integ(lambda t: stress(t, z)[1])
        return W, DP, T

    z = brentq(lambda z: forces(z)[0] - load, 1e-6, R, xtol=1e-13)
    rut = min(z, (limit / k) ** (1 / n))
    return (rut, z, *forces(z))


def test_very_high_inflation_is_the_rigid_wheel(record):
    rigid = performance_curve(SOIL, RigidWheel(R, B), LOAD, jnp.array([-0.2, 0.1, 0.5]))
    tire = performance_curve(SOIL, FlexibleTire(R, B, 1e9, 5e4), LOAD, jnp.array([-0.2, 0.1, 0.5]))
    worst = 0.0
    for name in ("sinkage", "drawbar_pull", "torque", "entry_angle"):
        a, b = np.asarray(getattr(tire, name)), np.asarray(getattr(rigid, name))
        worst = max(worst, np.max(np.abs(a - b) / np.abs(b)))
    record("tire_high_pressure_vs_rigid", worst, what="max rel. diff tire (P'=1 GPa) vs rigid",
           target="5e-3")
    assert worst < 5e-3
    assert worst < 1e-10  # no flat zone at all: the same computation


def test_flat_zone_appears_at_low_pressure():
    tire = FlexibleTire(R, B, 2.5e4, 0.5e4)  # P' = 30 kPa, well below the rigid peak stress
    op = steady_state(SOIL, tire, LOAD, 0.2)
    assert int(op.status) == status.CONVERGED
    # equilibrium rim sinkage (undeflected) is recovered from the entry angle
    z_th = R * (1 - math.cos(float(op.entry_angle)))
    theta = jnp.linspace(0.0, float(op.entry_angle), 2001)
    sigma, _ = wong_reece_stresses(SOIL, tire, theta, z_th, 0.2)
    sigma = np.asarray(sigma)
    limit = 3.0e4
    assert sigma.max() == pytest.approx(limit, rel=1e-12)
    flat = theta[sigma >= limit * (1 - 1e-12)]
    width = float(flat.max() - flat.min())
    assert width > 0.2 * float(op.entry_angle)  # a zone, not a point
    # the rigid wheel at the same rim sinkage would press harder than P' there
    s_rigid, _ = wong_reece_stresses(SOIL, RigidWheel(R, B), theta, z_th, 0.2)
    assert float(jnp.max(s_rigid)) > 1.3 * limit
    # sinkage is that of the flat zone, z_P = (P'/k)^(1/n), below the rigid wheel's
    k = KC / B + KPHI
    assert float(op.sinkage) == pytest.approx((limit / k) ** (1 / N), rel=1e-12)
    rigid = steady_state(SOIL, RigidWheel(R, B), LOAD, 0.2)
    assert float(op.sinkage) < 0.5 * float(rigid.sinkage)
    assert float(op.vertical_force) == pytest.approx(LOAD, rel=1e-6)
    np.testing.assert_allclose(float(deflection(SOIL, tire, z_th)), z_th - float(op.sinkage),
                               rtol=1e-9)


def test_sinkage_falls_with_pressure():
    pressures = jnp.array([3e4, 4e4, 6e4, 1e5, 1e6])
    op = steady_state(SOIL, FlexibleTire(R, B, pressures, 0.0), LOAD, 0.2)
    z = np.asarray(op.sinkage)
    assert np.all(np.asarray(op.status) == status.CONVERGED)
    # too soft to carry the load on the flat zone ahead of the rim's bottom: buried, and said
    too_soft = steady_state(SOIL, FlexibleTire(R, B, 2e4, 0.0), LOAD, 0.2)
    assert status.describe(too_soft.status) == "buried"  # P' b r = 2.4 kN < 3 kN
    assert np.all(np.diff(z) >= 0) and z[0] < 0.5 * z[-1]
    rigid = steady_state(SOIL, RigidWheel(R, B), LOAD, 0.2)
    assert z[-1] == pytest.approx(float(rigid.sinkage), rel=1e-10)  # 1 MPa: no flat zone


@pytest.mark.parametrize("limit, slip", [(3e4, 0.2), (4.5e4, 0.6), (4e4, -0.2), (3e4, 0.0)])
def test_tire_against_scipy(limit, slip, record):
    op = steady_state(SOIL, FlexibleTire(R, B, limit, 0.0), LOAD, slip)
    rut, z_th, W, DP, T = ref_tire(limit, slip)
    assert abs(W / LOAD - 1) < 1e-9
    np.testing.assert_allclose(float(op.sinkage), rut, rtol=1e-3)
    np.testing.assert_allclose(R * (1 - math.cos(float(op.entry_angle))), z_th, rtol=1e-3)
    np.testing.assert_allclose(float(op.torque), T, rtol=1e-3)
    err = abs(float(op.drawbar_pull) - DP) / LOAD
    record(f"tire_dp_vs_scipy_{limit:.0f}_{slip:+.1f}", err, what="tire DP error / load vs quad",
           target="1e-3")
    assert err < 1e-3


def test_tire_gradients_match_finite_differences():
    def f(x):
        pi, k_phi = x[0], x[1]
        op = steady_state(Soil(C, PHI, KC, k_phi, N, K), FlexibleTire(R, B, pi, 5e3), LOAD, 0.3)
        return jnp.stack([op.drawbar_pull, op.torque, op.sinkage])

    x0 = np.array([2.5e4, 8e5])
    jac = np.asarray(jax.jacfwd(f)(jnp.asarray(x0)))
    assert np.all(np.isfinite(jac))
    for k in range(2):
        h = 1e-5 * x0[k]
        e = np.zeros(2)
        e[k] = h
        fd = (np.asarray(f(jnp.asarray(x0 + e))) - np.asarray(f(jnp.asarray(x0 - e)))) / (2 * h)
        np.testing.assert_allclose(jac[:, k], fd, rtol=1e-4)


def test_rut_depth_helpers():
    tire = FlexibleTire(R, B, 2e4, 1e4)
    k = KC / B + KPHI
    assert float(flat_zone_sinkage(SOIL, tire)) == pytest.approx(3e4 / k)
    assert float(rut_depth(SOIL, tire, 0.01)) == pytest.approx(0.01)
    assert float(rut_depth(SOIL, tire, 0.2)) == pytest.approx(3e4 / k)
    assert float(rut_depth(SOIL, RigidWheel(R, B), 0.2)) == pytest.approx(0.2)
    assert tire.limit_pressure == 3e4


def test_wong_reece_forces_accepts_tire():
    f = WongReece().forces(SOIL, FlexibleTire(R, B, 3e4, 0.0), 0.1, 0.2)
    g = WongReece().forces(SOIL, RigidWheel(R, B), 0.1, 0.2)
    assert 0 < float(f.vertical_force) < float(g.vertical_force)


def test_softer_tire_pulls_more_on_soft_soil():
    """LETE sand, 6 kN, 20 % slip, r 0.45 m, b 0.3 m: as inflation falls from 300 to 70 kPa the
    tire's flat zone grows, its rut and motion resistance fall and its drawbar pull rises; at
    very high inflation it is the rigid wheel."""
    from jaxterra import catalogue

    sand = catalogue.soil("lete_sand", K=0.0127)
    pressures = jnp.array([300e3, 200e3, 150e3, 100e3, 70e3])
    op = steady_state(sand, FlexibleTire(0.45, 0.3, pressures), 6e3, 0.2)
    assert np.all(np.asarray(op.status) == status.CONVERGED)
    dpw = np.asarray(op.drawbar_pull) / 6e3
    assert np.all(np.diff(dpw) > 0), dpw
    assert np.all(np.diff(np.asarray(op.sinkage)) < 0)
    assert np.all(np.diff(np.asarray(op.motion_resistance)) < 0)
    rigid = steady_state(sand, RigidWheel(0.45, 0.3), 6e3, 0.2)
    stiff = steady_state(sand, FlexibleTire(0.45, 0.3, 1e9), 6e3, 0.2)
    assert float(stiff.drawbar_pull) == pytest.approx(float(rigid.drawbar_pull), rel=1e-10)
