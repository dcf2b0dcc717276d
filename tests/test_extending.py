"""A user's own laws, defined here and nowhere in the package, drive every running gear.

The pressure-sinkage law has one extra parameter (a stiffening term m); the shear law is a
tanh curve. Without any change to the package they run the rigid wheel, the flexible tire,
the track, the vehicle and the sweep; the fit recovers m by name, and its gradient matches
central differences. An independent SciPy computation of the same equations checks the wheel.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import jaxterra as jt
from jaxterra.laws import PressureSinkageLaw, ShearLaw, bekker, law


@law
class Stiffening(PressureSinkageLaw):
    """p = (k_c/b + k_phi) z^n (1 + m z / b): Bekker's law stiffening with depth."""

    m: object = 0.0

    def __call__(self, soil, width, sinkage, slip=0.0):
        z = jnp.maximum(sinkage, 0.0)
        return bekker(sinkage, width, soil.k_c, soil.k_phi, soil.n) * (1.0 + self.m * z / width)


@law
class TanhShear(ShearLaw):
    """tau = (c + sigma tan phi) tanh(j / K) (odd in j)."""

    def __call__(self, soil, sigma, j):
        return (soil.c + sigma * jnp.tan(soil.phi)) * jnp.tanh(j / soil.K)


BASE = jt.Soil(c=800.0, phi=math.radians(30.0), k_c=2.0e4, k_phi=1.5e6, n=0.9, K=0.015)
SOIL = BASE.replace(pressure_sinkage=Stiffening(m=2.0), shear=TanhShear())
WHEEL = jt.RigidWheel(radius=0.4, width=0.25)
LOAD = 3000.0


def _scipy_wheel(soil, radius, width, load, slip):
    """Wong-Reece on the same laws in plain Python: quad over the patch, brentq on W = load."""
    c, phi, k_c, k_phi, n, K = (float(getattr(soil, f)) for f in ("c", "phi", "k_c", "k_phi",
                                                                    "n", "K"))
    m = float(soil.pressure_sinkage.m)

    def stresses(t, z):
        t1 = math.acos(1.0 - z / radius)
        tm = (0.43 + 0.32 * slip) * t1
        teq = t if t >= tm else t1 - t / tm * (t1 - tm)
        d = max(radius * (math.cos(teq) - math.cos(t1)), 0.0)
        sigma = (k_c / width + k_phi) * d**n * (1.0 + m * d / width)
        j = radius * ((t1 - t) - (1.0 - slip) * (math.sin(t1) - math.sin(t)))
        return sigma, (c + sigma * math.tan(phi)) * math.tanh(j / K)

    def integral(f, z):
        t1 = math.acos(1.0 - z / radius)
        tm = (0.43 + 0.32 * slip) * t1
        return sum(quad(lambda t: f(t, z), a, b, epsrel=1e-11, limit=200)[0]
                   for a, b in ((0.0, tm), (tm, t1)))

    def w(t, z):
        s, tau = stresses(t, z)
        return s * math.cos(t) + tau * math.sin(t)

    def dp(t, z):
        s, tau = stresses(t, z)
        return tau * math.cos(t) - s * math.sin(t)

    rb = radius * width
    z = brentq(lambda z: rb * integral(w, z) - load, 1e-7, 0.9 * radius, xtol=1e-13)
    return z, rb * integral(dp, z)


def test_rigid_wheel_matches_an_independent_scipy_computation(x64):
    for slip in (0.1, 0.5):
        op = jt.steady_state(SOIL, WHEEL, LOAD, slip)
        z_ref, dp_ref = _scipy_wheel(SOIL, 0.4, 0.25, LOAD, slip)
        assert jt.status.describe(op.status) == "converged"
        assert float(op.sinkage) == pytest.approx(z_ref, rel=2e-5)
        assert float(op.drawbar_pull) == pytest.approx(dp_ref, abs=2e-5 * LOAD)


def test_the_extra_parameter_changes_every_gear_and_zero_is_bekker(x64):
    plain = BASE.replace(pressure_sinkage=Stiffening(m=0.0))
    tire = jt.FlexibleTire(radius=0.4, width=0.25, inflation_pressure=6e4)
    track = jt.Track(length=2.0, width=0.4, sprocket_radius=0.25)
    for gear, load in ((WHEEL, LOAD), (tire, LOAD), (track, 2e4)):
        a = jt.steady_state(plain, gear, load, 0.2)
        b = jt.steady_state(BASE, gear, load, 0.2)
        stiff = jt.steady_state(BASE.replace(pressure_sinkage=Stiffening(m=3.0)), gear, load, 0.2)
        assert float(a.drawbar_pull) == pytest.approx(float(b.drawbar_pull), rel=1e-7)
        assert float(stiff.sinkage) < 0.97 * float(a.sinkage)  # a stiffer soil sinks less
        # the user's shear law drives the same gear: tanh mobilises faster than 1 - exp
        tanh = jt.steady_state(SOIL.replace(pressure_sinkage=Stiffening(m=3.0)), gear, load, 0.2)
        assert float(tanh.thrust) > 1.01 * float(stiff.thrust)
        assert np.all(np.asarray([stiff.status, tanh.status]) == jt.status.CONVERGED)


def test_track_equations_on_the_user_laws(x64):
    track = jt.Track(length=2.0, width=0.4, sprocket_radius=0.25, bulldozing=False)
    load, slip = 2e4, 0.3
    op = jt.steady_state(SOIL, track, load, slip)
    p = load / (2.0 * 0.4)
    z = float(op.sinkage)
    assert float(SOIL.pressure_sinkage(SOIL, 0.4, z)) == pytest.approx(p, rel=1e-4)
    k = BASE.k_c / 0.4 + BASE.k_phi
    n, m = BASE.n, 2.0
    rc = 0.4 * k * (z ** (n + 1) / (n + 1) + m * z ** (n + 2) / ((n + 2) * 0.4))  # b ∫ p dz
    jmax = slip * 2.0
    h = 0.8 * (BASE.c + p * math.tan(BASE.phi)) * BASE.K * math.log(math.cosh(jmax / BASE.K)) / jmax
    assert float(op.motion_resistance) == pytest.approx(rc, rel=1e-4)
    assert float(op.thrust) == pytest.approx(h, rel=1e-6)


def test_fit_recovers_the_extra_parameter_by_name():
    slips = np.linspace(0.05, 0.7, 8)
    tests = []
    for load in (2000.0, 4000.0):
        op = jt.performance_curve(SOIL, WHEEL, load, slips)
        tests.append(jt.MeasuredTest(slip=slips, drawbar_pull=np.asarray(op.drawbar_pull),
                                     sinkage=np.asarray(op.sinkage), load=load, gear=WHEEL))
    start = SOIL.replace(pressure_sinkage=Stiffening(m=0.5), phi=math.radians(25.0))
    res = jt.fit_soil(tests, free=("phi", "pressure_sinkage.m"), start=start)
    assert res.value("pressure_sinkage.m") == pytest.approx(2.0, rel=2e-3)
    assert res.value("phi") == pytest.approx(math.radians(30.0), rel=1e-3)


def test_gradient_of_the_extra_parameter_matches_central_differences(x64):
    def dp(m):
        soil = SOIL.replace(pressure_sinkage=Stiffening(m=m))
        return jt.steady_state(soil, WHEEL, LOAD, 0.3).drawbar_pull

    g = jax.grad(lambda s: jt.steady_state(s, WHEEL, LOAD, 0.3).drawbar_pull)(SOIL)
    h = 1e-5
    fd = (float(dp(2.0 + h)) - float(dp(2.0 - h))) / (2 * h)
    assert float(g.pressure_sinkage.m) == pytest.approx(fd, rel=1e-5)
    assert float(jax.grad(dp)(2.0)) == pytest.approx(fd, rel=1e-5)


def test_vehicle_runs_on_the_user_laws():
    from jaxterra.vehicle import Terrain, m151a1, rest_state

    vehicle = m151a1()

    def run(soil):
        terrain = Terrain.slope(soil, 0.0, length=8.0, spacing=0.05, start=-3.0)
        state = rest_state(vehicle, terrain, x=0.0, speed=1.5)
        return jt.simulate(vehicle, terrain, state, 2e-3, 100, save_every=100)

    plain = run(BASE.replace(pressure_sinkage=Stiffening(m=0.0)))
    default = run(BASE)
    stiff = run(BASE.replace(pressure_sinkage=Stiffening(m=5.0)))
    both = run(SOIL.replace(pressure_sinkage=Stiffening(m=5.0)))  # the user's shear law too
    np.testing.assert_array_equal(np.asarray(plain.state.x), np.asarray(default.state.x))
    z_plain = float(plain.state.z[-1])
    z_stiff = float(stiff.state.z[-1])
    assert np.isfinite(z_stiff) and z_stiff > z_plain  # the hull rides higher on stiffer soil
    assert jt.status.describe(both.status) == "converged"
    assert float(both.state.x[-1]) != float(stiff.state.x[-1])  # the shear law moves it


def test_readme_extending_examples_run():
    import pathlib
    import re

    text = (pathlib.Path(__file__).resolve().parent.parent / "README.md").read_text()
    section = text[text.index("## Extending jaxterra"):]
    section = section[:section.index("\n## ", 5)]
    blocks = re.findall(r"```python\n(.*?)```", section, re.S)
    assert len(blocks) == 2
    ns = {}
    for block in blocks:
        exec(block, ns)  # noqa: S102 - the README's own examples
        assert jt.status.describe(ns["op"].status) == "converged"


def test_sweep_samples_the_extra_parameter_on_real_physics():
    from jaxterra import sweep as sw

    model = sw.Mobility(soil=SOIL, slips=(0.2,), metrics=("drawbar_pull_coefficient", "sinkage"))
    samples = sw.SampleSpec({"pressure_sinkage.m": sw.Uniform(0.0, 4.0),
                             "radius": sw.Fixed(0.4), "width": sw.Fixed(0.25),
                             "load": sw.Fixed(LOAD)})
    spec = sw.SweepSpec(samples, model=model, n_samples=16, chunk_size=16, seed=3)
    r = sw.run_sweep(spec, progress=False)
    m = r["pressure_sinkage.m"]
    assert np.all(r["status"] == jt.status.CONVERGED) and np.ptp(m) > 2.0
    # each sample ran on the user's law with its own m: the steady state of that soil
    for k in (int(np.argmin(m)), int(np.argmax(m))):
        soil = SOIL.replace(pressure_sinkage=Stiffening(m=float(m[k])))
        op = jt.steady_state(soil, WHEEL, LOAD, 0.2)
        assert r["sinkage"][k, 0] == pytest.approx(float(op.sinkage), rel=1e-5)
    # a stiffer soil sinks less
    order = np.argsort(m)
    assert np.all(np.diff(r["sinkage"][order, 0]) < 0)
