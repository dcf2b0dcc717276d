"""Track equations (Chang & Baker 1973, eqs. 1-4): limits, closed forms against independent
numerical integration, the DP identity, gradients against finite differences."""

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad

import jaxterra
from jaxterra import status
from jaxterra.soil import Soil
from jaxterra.track import (
    Track,
    bulldozing_resistance,
    compaction_resistance,
    sinkage,
    slip_factor,
    thrust,
    track_steady_state,
)

jax.config.update("jax_enable_x64", True)

SOIL = Soil(c=1.4e3, phi=math.radians(32.0), k_c=5.0e4, k_phi=1.2e6, n=0.9, K=0.025,
            unit_weight=15e3)
TRACK = Track(length=2.7, width=0.38, sprocket_radius=0.25)
LOAD = 57.8e3


def test_thrust_tends_to_coulomb_limit():
    # H -> A c + W tan(phi) as i L / K grows; the gap is K/(iL)(1 - exp(-iL/K)) of the limit
    h_max = TRACK.area * SOIL.c + LOAD * math.tan(SOIL.phi)
    for K, tol in [(0.025, 0.01), (1e-3, 4e-4)]:
        h = float(thrust(SOIL.replace(K=K), TRACK, LOAD, 1.0))
        assert abs(h / h_max - 1.0) < tol
        assert h < h_max
    # and monotone in slip
    hs = np.asarray(thrust(SOIL, TRACK, LOAD, jnp.linspace(0.0, 1.0, 21)))
    assert np.all(np.diff(hs) > 0)


def test_thrust_matches_integrated_janosi_hanamoto():
    # independent: integrate tau = (c + p tan phi)(1 - exp(-i x / K)) over the track length
    p = LOAD / TRACK.area
    for i in [0.02, 0.1, 0.5, 1.0]:
        ref = TRACK.width * quad(lambda x: (SOIL.c + p * math.tan(SOIL.phi))
                                 * (1 - math.exp(-i * x / SOIL.K)), 0.0, TRACK.length)[0]
        assert float(thrust(SOIL, TRACK, LOAD, i)) == pytest.approx(ref, rel=1e-10)


def test_thrust_is_odd_and_finite_at_zero_slip():
    s = jnp.array([-0.3, -1e-4, 0.0, 1e-4, 0.3])
    h = np.asarray(thrust(SOIL, TRACK, LOAD, s))
    np.testing.assert_allclose(h[:2], -h[:2:-1][:2], rtol=1e-12)
    assert h[2] == 0.0
    # slope at zero: H_max L / (2 K)
    h_max = TRACK.area * SOIL.c + LOAD * math.tan(SOIL.phi)
    slope = float(jax.grad(lambda i: thrust(SOIL, TRACK, LOAD, i))(0.0))
    assert slope == pytest.approx(h_max * TRACK.length / (2 * SOIL.K), rel=1e-12)


def test_slip_factor_series_joins_closed_form():
    # the series branch (|x| < 1e-2) against the closed form in float64 on both sides
    x = np.array([1e-6, 1e-4, 9.99e-3, 1.001e-2, 0.5, 5.0])
    ref = 1.0 + np.expm1(-x) / x
    np.testing.assert_allclose(np.asarray(slip_factor(jnp.asarray(x))), ref, rtol=1e-9)


def test_compaction_resistance_matches_numerical_bekker_integral():
    # independent: z from p = k z^n, then Rc = b * integral_0^z k z'^n dz'
    for soil in [SOIL, SOIL.replace(n=0.5), SOIL.replace(n=1.3, k_c=0.0)]:
        k = soil.k_c / TRACK.width + soil.k_phi
        z = (LOAD / TRACK.area / k) ** (1 / soil.n)
        ref = TRACK.width * quad(lambda zz: k * zz**soil.n, 0.0, z)[0]
        assert float(compaction_resistance(soil, TRACK, LOAD)) == pytest.approx(ref, rel=1e-9)
        assert float(sinkage(soil, TRACK, LOAD)) == pytest.approx(z, rel=1e-12)


def test_bulldozing_rankine_form_and_zero_at_zero_sinkage():
    z = 0.05
    n_phi = math.tan(math.pi / 4 + SOIL.phi / 2) ** 2
    ref = TRACK.width * (0.5 * SOIL.unit_weight * z**2 * n_phi + 2 * SOIL.c * z * math.sqrt(n_phi))
    assert float(bulldozing_resistance(SOIL, TRACK, z)) == pytest.approx(ref, rel=1e-12)
    assert float(bulldozing_resistance(SOIL, TRACK, 0.0)) == 0.0
    g = jax.grad(lambda d: bulldozing_resistance(SOIL, TRACK, d))(0.0)
    assert np.isfinite(g)


def test_drawbar_pull_identity_and_operating_point():
    slips = jnp.linspace(-0.5, 1.0, 7)
    op = track_steady_state(SOIL, TRACK, LOAD, slips)
    h = np.asarray(thrust(SOIL, TRACK, LOAD, slips))
    rc = float(compaction_resistance(SOIL, TRACK, LOAD))
    rb = float(bulldozing_resistance(SOIL, TRACK, sinkage(SOIL, TRACK, LOAD)))
    assert rb > 0
    np.testing.assert_allclose(np.asarray(op.drawbar_pull), h - rc - rb, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(op.motion_resistance), rc + rb, rtol=1e-12)
    np.testing.assert_allclose(np.asarray(op.torque), h * 0.25, rtol=1e-12)
    te = np.where(h > 0, (h - rc - rb) * (1 - np.asarray(slips)) / np.where(h > 0, h, 1), 0)
    np.testing.assert_allclose(np.asarray(op.tractive_efficiency), te, rtol=1e-12)
    assert np.all(np.asarray(op.status) == status.CONVERGED)
    assert np.all(np.asarray(op.entry_angle) == 0) and np.all(np.asarray(op.exit_angle) == 0)
    np.testing.assert_allclose(np.asarray(op.vertical_force), LOAD)
    # without bulldozing the resistance is Rc alone
    op2 = track_steady_state(SOIL, TRACK.replace(bulldozing=False), LOAD, slips)
    np.testing.assert_allclose(np.asarray(op2.motion_resistance), rc, rtol=1e-12)


def test_broadcast_vmap_jit_and_dispatch():
    loads = jnp.array([[30e3], [60e3]])
    slips = jnp.array([0.0, 0.1, 0.4])
    op = track_steady_state(SOIL, TRACK, loads, slips)
    assert op.drawbar_pull.shape == (2, 3)
    vm = jax.vmap(lambda w: track_steady_state(SOIL, TRACK, w, slips))(loads[:, 0])
    np.testing.assert_allclose(np.asarray(vm.drawbar_pull), np.asarray(op.drawbar_pull),
                               rtol=1e-12)
    jitted = jax.jit(track_steady_state)(SOIL, TRACK, loads, slips)
    np.testing.assert_allclose(np.asarray(jitted.drawbar_pull), np.asarray(op.drawbar_pull),
                               rtol=1e-12)
    ss = jaxterra.steady_state(SOIL, TRACK, 60e3, 0.1)
    assert float(ss.drawbar_pull) == pytest.approx(float(op.drawbar_pull[1, 1]), rel=1e-12)
    curve = jaxterra.performance_curve(SOIL, TRACK, 60e3, slips)
    np.testing.assert_allclose(np.asarray(curve.drawbar_pull), np.asarray(op.drawbar_pull[1]),
                               rtol=1e-12)


def test_validation_and_status():
    with pytest.raises(ValueError, match="Track.length"):
        Track(length=-1.0, width=0.3)
    with pytest.raises(ValueError, match="Track.width"):
        Track(length=1.0, width=0.0)
    with pytest.raises(ValueError, match="load"):
        track_steady_state(SOIL, TRACK, -5.0, 0.1)
    with pytest.raises(ValueError, match="slip"):
        track_steady_state(SOIL, TRACK, 5e3, 1.5)
    # traced bad input: a status, never a NaN
    op = jax.jit(track_steady_state)(SOIL, TRACK, jnp.array([-1.0, 5e3, 5e3]),
                                     jnp.array([0.1, 2.0, 0.1]))
    assert list(np.asarray(op.status)) == [status.INVALID, status.INVALID, status.CONVERGED]
    assert np.all(np.isfinite(np.asarray(op.drawbar_pull)))


def test_float32_inputs_stay_float32_and_finite():
    f32 = jnp.float32
    soil = jax.tree_util.tree_map(f32, SOIL)
    track = Track(length=f32(2.7), width=f32(0.38), sprocket_radius=f32(0.25))
    slips = jnp.array([0.0, 1e-6, 1e-3, 0.2, 1.0], dtype=f32)
    op = track_steady_state(soil, track, f32(LOAD), slips)
    assert op.drawbar_pull.dtype == jnp.float32
    ref = track_steady_state(SOIL, TRACK, LOAD, np.asarray(slips, dtype=np.float64))
    np.testing.assert_allclose(np.asarray(op.drawbar_pull), np.asarray(ref.drawbar_pull),
                               rtol=2e-5, atol=1e-3 * float(ref.motion_resistance[0]))
    g = jax.grad(lambda s: track_steady_state(soil, track, f32(LOAD), s).drawbar_pull)(f32(0.0))
    assert g.dtype == jnp.float32 and np.isfinite(float(g))


def _fd(f, x, h):
    return (f(x + h) - f(x - h)) / (2 * h)


def _numbers(soil):
    """The numeric fields of a soil (its law objects left at their defaults)."""
    return {k: v for k, v in vars(soil).items() if k not in ("pressure_sinkage", "shear")}


@pytest.mark.parametrize("slip", [0.0, 0.05, 0.6])
def test_gradients_match_finite_differences(slip):
    # gradients w.r.t. plain dicts of fields: a Soil/Track pytree of cotangents would be
    # validated by the constructors like a real soil (phi-cotangent outside [0, pi/2) raises)
    def dp_fields(soil_f, track_f, load, s):
        soil = Soil(**soil_f)
        track = Track(**track_f)
        return track_steady_state(soil, track, load, s).drawbar_pull

    dp_jit = jax.jit(dp_fields)

    def dp(soil, track, load, s):
        return dp_jit(_numbers(soil), {k: v for k, v in vars(track).items() if k != "bulldozing"},
                      load, s)

    soil_f = {k: jnp.asarray(v) for k, v in _numbers(SOIL).items()}
    track_f = {k: jnp.asarray(v) for k, v in vars(TRACK).items() if k != "bulldozing"}
    g_soil, g_track, g_load, g_slip = jax.grad(dp_fields, argnums=(0, 1, 2, 3))(
        soil_f, track_f, LOAD, slip)
    f = lambda s: float(dp(SOIL, TRACK, LOAD, s))  # noqa: E731
    # at i = 0 H is odd with a |i| term in its second order (the odd extension), so the central
    # difference carries an O(h L / K) error there: a smaller step
    assert float(g_slip) == pytest.approx(_fd(f, slip, 1e-6 if slip else 1e-9), rel=1e-6)
    f = lambda w: float(dp(SOIL, TRACK, w, slip))  # noqa: E731
    assert float(g_load) == pytest.approx(_fd(f, LOAD, 1.0), rel=1e-6)
    for name in ["c", "phi", "k_c", "k_phi", "n", "K", "unit_weight"]:
        x0 = getattr(SOIL, name)
        h = 1e-6 * max(abs(x0), 1e-3)
        f = lambda x: float(dp(SOIL.replace(**{name: x}), TRACK, LOAD, slip))  # noqa: E731,B023
        g = float(g_soil[name])
        assert np.isfinite(g)
        assert g == pytest.approx(_fd(f, x0, h), rel=1e-5, abs=1e-9 * abs(f(x0))), name
    for name in ["length", "width", "sprocket_radius"]:
        x0 = getattr(TRACK, name)
        f = lambda x: float(dp(SOIL, TRACK.replace(**{name: x}), LOAD, slip))  # noqa: E731,B023
        g = float(g_track[name])
        assert g == pytest.approx(_fd(f, x0, 1e-6 * x0), rel=1e-5, abs=1e-6), name
