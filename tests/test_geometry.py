"""Contact geometry: 1 - cos and x - sin without cancellation, in float32 and float64, and
their derivatives by identities, against NumPy's float64 trigonometry."""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxterra.contact.geometry import entry_angle, vers_xms


def _exact(x):
    """(1 - cos x, x - sin x) in float64 without cancellation (half-angle; a long series)."""
    x = np.asarray(x, float)
    vers = 2.0 * np.sin(0.5 * x) ** 2
    xms = x ** 3 * sum((-1.0) ** k * x ** (2 * k) / math.factorial(2 * k + 3) for k in range(25))
    return vers, xms


def test_float32_polynomials_hold_float32_accuracy_on_minus_pi_to_pi():
    x = np.concatenate([np.linspace(-math.pi, math.pi, 40001), np.geomspace(1e-6, 1e-1, 200)])
    x32 = x.astype(np.float32)
    vers, xms = (np.asarray(v, float) for v in vers_xms(jnp.asarray(x32)))
    ev, em = _exact(x32.astype(float))
    nz = x32 != 0
    rel_v = np.abs(vers[nz] / ev[nz] - 1.0)
    rel_m = np.abs(xms[nz] / em[nz] - 1.0)
    eps = float(np.finfo(np.float32).eps)
    # a few ulp, at every angle including the smallest (no cancellation: relative, not absolute)
    assert rel_v.max() < 6 * eps and rel_m.max() < 6 * eps, (rel_v.max(), rel_m.max())
    assert vers.dtype == float and np.asarray(vers_xms(jnp.asarray(x32))[0]).dtype == np.float32
    # even and odd as the functions are, bit for bit
    v_neg, m_neg = (np.asarray(v) for v in vers_xms(jnp.asarray(-x32)))
    np.testing.assert_array_equal(v_neg, np.asarray(vers_xms(jnp.asarray(x32))[0]))
    np.testing.assert_array_equal(m_neg, -np.asarray(vers_xms(jnp.asarray(x32))[1]))


@pytest.mark.usefixtures("x64")
def test_float64_to_rounding_and_derivatives_by_identities():
    x = np.concatenate([np.linspace(-math.pi, math.pi, 2001), np.geomspace(1e-8, 1e-1, 50)])
    vers, xms = (np.asarray(v) for v in vers_xms(jnp.asarray(x)))
    ev, em = _exact(x)
    np.testing.assert_allclose(vers, ev, rtol=2e-15, atol=0)
    np.testing.assert_allclose(xms, em, rtol=2e-15, atol=0)
    dv = jax.vmap(jax.grad(lambda t: vers_xms(t)[0]))(jnp.asarray(x))
    dm = jax.vmap(jax.grad(lambda t: vers_xms(t)[1]))(jnp.asarray(x))
    np.testing.assert_allclose(np.asarray(dv), np.sin(x), rtol=1e-14, atol=2e-15)  # x - xms at pi
    np.testing.assert_allclose(np.asarray(dm), ev, rtol=1e-15, atol=0)  # d xms = vers dx


@pytest.mark.usefixtures("x64")
def test_entry_angle_is_arccos_and_saturates():
    r = 0.3
    z = np.array([-0.01, 0.0, 1e-9, 0.05, 0.3, 0.59, 0.6, 0.7])
    th = np.asarray(entry_angle(r, jnp.asarray(z)))
    inside = (z > 0) & (z < 2 * r)
    np.testing.assert_allclose(th[inside], np.arccos(1.0 - z[inside] / r), rtol=1e-7)
    assert th[0] == 0.0 and th[1] == 0.0 and th[-1] == math.pi and th[-2] == math.pi


def test_float32_atan2_holds_float32_accuracy_in_every_quadrant():
    from jaxterra._math import atan2
    rng = np.random.default_rng(0)
    ang = np.concatenate([np.linspace(-math.pi, math.pi, 20001), [math.pi, -math.pi / 2]])
    rad = np.exp(rng.uniform(-8, 8, ang.size))
    y, x = (rad * np.sin(ang)).astype(np.float32), (rad * np.cos(ang)).astype(np.float32)
    edges = np.array([[0, 1], [0, -1], [1, 0], [-1, 0], [0, 0], [1, 1], [-1, -1], [2, -2]],
                     np.float32)
    y, x = np.concatenate([y, edges[:, 0]]), np.concatenate([x, edges[:, 1]])
    got = np.asarray(atan2(jnp.asarray(y), jnp.asarray(x)))
    want = np.arctan2(y.astype(float), x.astype(float))
    assert got.dtype == np.float32
    # a few ulp of pi (2.4e-7) at worst, and the branch cut where arctan2 puts it
    assert np.max(np.abs(got - want)) < 5e-7, np.max(np.abs(got - want))
    np.testing.assert_allclose(got[-8:], [0, math.pi, math.pi / 2, -math.pi / 2, 0,
                                          math.pi / 4, -3 * math.pi / 4, 3 * math.pi / 4],
                               atol=3e-7)
    # the gradient: (d/dy, d/dx) = (x, -y) / (x^2 + y^2), smooth through y = 0 and |y| = |x|
    pts = np.array([[0.0, 1.0], [1e-3, 1.0], [1.0, 1.0], [1.0, -0.999], [-0.3, -2.0],
                    [5.0, 0.01]], np.float32)
    g = jax.vmap(jax.grad(atan2, argnums=(0, 1)))(jnp.asarray(pts[:, 0]), jnp.asarray(pts[:, 1]))
    r2 = pts[:, 0] ** 2 + pts[:, 1] ** 2
    np.testing.assert_allclose(np.asarray(g[0]), pts[:, 1] / r2, rtol=2e-5, atol=1e-6)
    np.testing.assert_allclose(np.asarray(g[1]), -pts[:, 0] / r2, rtol=2e-5, atol=1e-6)


@pytest.mark.usefixtures("x64")
def test_float64_atan2_is_numpys():
    from jaxterra._math import atan2
    y, x = np.random.default_rng(1).normal(size=(2, 1000))
    np.testing.assert_allclose(np.asarray(atan2(jnp.asarray(y), jnp.asarray(x))),
                               np.arctan2(y, x), rtol=1e-15, atol=1e-15)


def test_float32_entry_angle_holds_float32_accuracy():
    r = 0.3
    z = np.concatenate([np.geomspace(1e-7, 0.3, 500), np.linspace(0.3, 0.6, 500)[1:-1]])
    th = np.asarray(entry_angle(np.float32(r), jnp.asarray(z, jnp.float32)))
    want = 2.0 * np.arcsin(np.sqrt(z.astype(np.float32).astype(float) / (2 * r)))
    assert th.dtype == np.float32
    np.testing.assert_allclose(th, want, rtol=4e-7, atol=2e-7)



def test_float32_cos_sin_hold_float32_accuracy_after_range_reduction():
    from jaxterra.contact.geometry import cos_sin
    x = np.concatenate([np.linspace(-100.0, 100.0, 200001), np.geomspace(1e-7, 1.0, 300),
                        [math.pi, -math.pi, 0.5 * math.pi, 0.0]]).astype(np.float32)
    c, s = (np.asarray(v) for v in cos_sin(jnp.asarray(x)))
    assert c.dtype == np.float32 and s.dtype == np.float32
    xd = x.astype(float)
    # absolute: about 3 ulp of pi where the reduced angle nears +-pi (sin = x - xms cancels)
    assert np.max(np.abs(c - np.cos(xd))) < 8e-7 and np.max(np.abs(s - np.sin(xd))) < 8e-7
    small = np.abs(xd) < 1.0  # sin keeps its relative accuracy at small angles
    np.testing.assert_allclose(s[small], np.sin(xd[small]), rtol=5e-7, atol=0)
    # derivatives (-sin, cos), by the identities of vers_xms
    pts = jnp.asarray([-7.0, -1.0, 0.0, 1e-3, 2.5, 40.0], jnp.float32)
    dc = jax.vmap(jax.grad(lambda t: cos_sin(t)[0]))(pts)
    ds = jax.vmap(jax.grad(lambda t: cos_sin(t)[1]))(pts)
    np.testing.assert_allclose(np.asarray(dc), -np.sin(np.asarray(pts, float)), atol=5e-7)
    np.testing.assert_allclose(np.asarray(ds), np.cos(np.asarray(pts, float)), atol=5e-7)


@pytest.mark.usefixtures("x64")
def test_float64_cos_sin_are_numpys():
    from jaxterra.contact.geometry import cos_sin
    x = np.linspace(-50, 50, 1001)
    c, s = cos_sin(jnp.asarray(x))
    np.testing.assert_array_equal(np.asarray(c), np.asarray(jnp.cos(jnp.asarray(x))))
    np.testing.assert_array_equal(np.asarray(s), np.asarray(jnp.sin(jnp.asarray(x))))


def test_barrier_keeps_zero_tangents_symbolic_and_differentiates():
    # jax.lax.optimization_barrier's JVP turns every zero tangent into an array of zeros behind
    # the barrier; jaxterra's barrier leaves them out (one operand fewer here) and its forward
    # and reverse derivatives are those of the identity
    from jaxterra._math import barrier

    def f(a, b):
        u, v = barrier((jnp.sin(a), jnp.cos(b)))
        return u * v

    def barrier_operands(fn):
        jaxpr = jax.make_jaxpr(lambda a: jax.jvp(lambda a_: fn(a_, 2.0), (a,), (1.0,)))(1.0)
        return sorted(len(e.invars) for e in jaxpr.jaxpr.eqns
                      if e.primitive.name == "optimization_barrier")

    def plain(a, b):
        u, v = jax.lax.optimization_barrier((jnp.sin(a), jnp.cos(b)))
        return u * v

    assert barrier_operands(plain) == [2, 2]  # b's zero tangent as an array
    assert barrier_operands(f) == [1, 2]
    _, tangent = jax.jvp(lambda a: f(a, 2.0), (1.0,), (1.0,))
    assert math.isclose(float(tangent), math.cos(1.0) * math.cos(2.0), rel_tol=1e-6)
    da, db = jax.grad(f, argnums=(0, 1))(1.0, 2.0)
    assert math.isclose(float(da), math.cos(1.0) * math.cos(2.0), rel_tol=1e-6)
    assert math.isclose(float(db), -math.sin(1.0) * math.sin(2.0), rel_tol=1e-6)
