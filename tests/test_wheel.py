"""Wong-Reece stresses and wheel forces at a given sinkage (DESIGN.md formulas)."""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad

from jaxterra import quadrature
from jaxterra.gear import RigidWheel
from jaxterra.soil import Soil
from jaxterra.wheel import (
    WongReece,
    entry_angle,
    shear_reversal_angle,
    wheel_forces,
    wong_reece_stresses,
)

jax.config.update("jax_enable_x64", True)

C, PHI, KC, KPHI, N, K = 800.0, 0.55, 6e3, 1.2e6, 0.8, 0.012
R, B = 0.35, 0.2
SOIL = Soil(C, PHI, KC, KPHI, N, K)
WHEEL = RigidWheel(R, B)


def hand_stress(t, z, i, n=N, theta2=0.0):
    """The DESIGN.md formulas, written out once more for one angle."""
    t1 = math.acos(1 - z / R)
    tm = (0.43 + 0.32 * i) * t1
    if t < theta2 or t > t1:
        return 0.0, 0.0
    te = t if t >= tm else t1 - (t - theta2) / (tm - theta2) * (t1 - tm)
    sigma = (KC / B + KPHI) * R**n * max(math.cos(te) - math.cos(t1), 0.0) ** n
    j = R * ((t1 - t) - (1 - i) * (math.sin(t1) - math.sin(t)))
    mob = 1 - math.exp(-j / K) if j >= 0 else -(1 - math.exp(j / K))
    return sigma, (C + sigma * math.tan(PHI)) * mob


@pytest.mark.parametrize("z, i", [(0.05, 0.3), (0.02, -0.4), (0.12, 0.9)])
def test_stresses_match_formulas(z, i):
    t1 = math.acos(1 - z / R)
    theta = np.linspace(-0.1, t1 + 0.1, 37)
    sigma, tau = wong_reece_stresses(SOIL, WHEEL, jnp.asarray(theta), z, i)
    expect = np.array([hand_stress(t, z, i) for t in theta])
    np.testing.assert_allclose(np.asarray(sigma), expect[:, 0], rtol=1e-10, atol=1e-6)
    np.testing.assert_allclose(np.asarray(tau), expect[:, 1], rtol=1e-10, atol=1e-6)


def test_peak_stress_at_theta_m():
    z, i = 0.06, 0.25
    t1 = float(entry_angle(R, z))
    theta = jnp.linspace(0.0, t1, 20001)
    sigma, _ = wong_reece_stresses(SOIL, WHEEL, theta, z, i)
    assert float(theta[jnp.argmax(sigma)]) == pytest.approx((0.43 + 0.32 * i) * t1, abs=2e-4)


def test_entry_angle():
    z = np.array([1e-9, 1e-4, 0.05, 0.2, 0.35, 0.7])
    np.testing.assert_allclose(np.asarray(entry_angle(R, z)), np.arccos(1 - z / R), rtol=1e-7)
    assert float(entry_angle(R, 0.0)) == 0.0 and float(entry_angle(R, -1.0)) == 0.0


def ref_forces(z, i, theta2=0.0, n=N):
    t1 = math.acos(1 - z / R)
    tm = (0.43 + 0.32 * i) * t1

    def integ(f):
        return sum(quad(f, a, b, epsabs=1e-9, epsrel=1e-12, limit=400)[0]
                   for a, b in ((theta2, tm), (tm, t1)))
    s = lambda t: hand_stress(t, z, i, n, theta2)  # noqa: E731
    W = R * B * integ(lambda t: s(t)[0] * math.cos(t) + s(t)[1] * math.sin(t))
    DP = R * B * integ(lambda t: s(t)[1] * math.cos(t) - s(t)[0] * math.sin(t))
    T = R * R * B * integ(lambda t: s(t)[1])
    H = R * B * integ(lambda t: s(t)[1] * math.cos(t))
    return W, DP, T, H


@pytest.mark.parametrize("z, i, theta2", [(0.05, 0.3, 0.0), (0.02, -0.4, 0.0), (0.12, 0.9, 0.0),
                                          (0.08, 0.1, -0.15), (0.03, -0.8, -0.05)])
def test_forces_match_quad(z, i, theta2):
    f = wheel_forces(SOIL, WHEEL, z, i, distribution=WongReece(exit_angle=theta2))
    W, DP, T, H = ref_forces(z, i, theta2)
    np.testing.assert_allclose(float(f.vertical_force), W, rtol=2e-5)
    for got, want in ((f.drawbar_pull, DP), (f.thrust, H)):
        assert abs(float(got) - want) < 2e-5 * W
    assert abs(float(f.torque) - T) < 2e-5 * W * R
    assert float(f.entry_angle) == pytest.approx(math.acos(1 - z / R), rel=1e-12)
    assert float(f.exit_angle) == theta2


def test_low_exponent_converges_with_rule():
    # n = 0.3: (theta1 - theta)^n ends; the default graded rule stays within 1e-4 of quad
    soil = SOIL.replace(n=0.3)
    W, DP, T, _ = ref_forces(0.04, 0.2, n=0.3)
    f = wheel_forces(soil, WHEEL, 0.04, 0.2)
    assert abs(float(f.vertical_force) / W - 1) < 1e-4
    assert abs(float(f.drawbar_pull) - DP) < 1e-4 * W
    coarse = wheel_forces(soil, WHEEL, 0.04, 0.2, rule=quadrature.boole())
    assert abs(float(coarse.vertical_force) / W - 1) > 1e-4  # a 5-point rule is visibly worse


def test_shear_reversal_angle_is_a_root_of_j():
    for z, i in ((0.05, -0.3), (0.1, -0.6), (0.02, -0.1)):
        t1 = float(entry_angle(R, z))
        tm = (0.43 + 0.32 * i) * t1
        t0 = float(shear_reversal_angle(t1, tm, 0.0, i))
        j = lambda t: (t1 - t) - (1 - i) * (math.sin(t1) - math.sin(t))  # noqa: E731
        if t0 != tm:
            assert abs(j(t0)) < 1e-4 * t1 and 0 < t0 < t1
        else:  # no sign change inside the patch
            assert all(j(t) * j(0.999 * t1) > 0 for t in np.linspace(0, 0.99 * t1, 50))
    assert float(shear_reversal_angle(0.5, 0.3, 0.0, 0.2)) == 0.3  # driving: none


def test_float32_close_to_float64():
    soil32 = Soil(*[np.float32(v) for v in (C, PHI, KC, KPHI, N, K)])
    wheel32 = RigidWheel(np.float32(R), np.float32(B))
    f32 = wheel_forces(soil32, wheel32, np.float32(0.05), np.float32(0.3))
    f64 = wheel_forces(SOIL, WHEEL, 0.05, 0.3)
    assert f32.vertical_force.dtype == jnp.float32
    np.testing.assert_allclose(float(f32.vertical_force), float(f64.vertical_force), rtol=2e-5)
    assert abs(float(f32.drawbar_pull) - float(f64.drawbar_pull)) < 2e-5 * float(f64.vertical_force)


def test_gradients_finite_at_and_near_zero_sinkage():
    def w(z):
        return wheel_forces(SOIL, WHEEL, z, 0.2).vertical_force
    for z in (0.0, 1e-12, 1e-6):
        g = jax.grad(w)(z)
        assert np.isfinite(float(g))
    assert float(w(0.0)) == 0.0
    g = jax.grad(lambda n: wheel_forces(SOIL.replace(n=n), WHEEL, 0.0, 0.2).vertical_force)(0.7)
    assert float(g) == 0.0


def test_wong_reece_is_hashable_validated_and_a_pytree():
    assert hash(WongReece()) == hash(WongReece(0.43, 0.32, 0.0))
    assert WongReece() != WongReece(c1=0.4)
    with pytest.raises(ValueError, match="WongReece.exit_angle"):
        WongReece(exit_angle=0.1)
    with pytest.raises(ValueError, match="WongReece.c1"):
        WongReece(c1=1.5)
    with pytest.raises(ValueError, match="WongReece.c3"):
        WongReece(c3=-0.1)
    # coefficients are leaves (traced when they are arrays), split_reversal is static
    leaves, treedef = jax.tree_util.tree_flatten(WongReece(c1=jnp.asarray(0.4)))
    assert len(leaves) == 5 and treedef == jax.tree_util.tree_structure(WongReece())


def test_batched_forces_broadcast():
    z = jnp.array([0.02, 0.05, 0.1])
    f = wheel_forces(SOIL, WHEEL, z, 0.3)
    for k in range(3):
        one = wheel_forces(SOIL, WHEEL, float(z[k]), 0.3)
        np.testing.assert_allclose(float(f.drawbar_pull[k]), float(one.drawbar_pull), rtol=1e-12)
    theta = jnp.linspace(0, 0.5, 7)[:, None]  # (angles, batch)
    sigma, _ = wong_reece_stresses(SOIL, WHEEL, theta, z, 0.3)
    assert sigma.shape == (7, 3)
