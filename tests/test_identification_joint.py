"""Joint identification: plates (three widths, three trials each), shear tests (two trials at
each of three normal stresses) and a traction test in one fit: the known soil is recovered
within its 95 % intervals, and each kind of test determines its own parameters."""

from __future__ import annotations

import math

import numpy as np
import pytest

import jaxterra as jt
from jaxterra.fit import MeasuredTest, fit_soil
from jaxterra.fit.joint import JointModel, plate_test, r_squared_by_kind, shear_test

TRUTH = jt.Soil(c=800.0, phi=math.radians(30.0), k_c=5.0e3, k_phi=1.2e6, n=0.9, K=0.015)


pytestmark = pytest.mark.usefixtures("x64")  # double precision (conftest)


def _tests(seed=0):
    rng = np.random.default_rng(seed)
    tests, trial = [], 0
    z = np.linspace(0.005, 0.06, 12)
    for b in (0.05, 0.1, 0.2):
        for _ in range(3):
            k = (TRUTH.k_c / b + TRUTH.k_phi) * math.exp(0.05 * rng.standard_normal())
            p = k * z**TRUTH.n * np.exp(0.01 * rng.standard_normal(z.size))
            tests.append(plate_test(b, z, p, trial=trial))
            trial += 1
    j = np.linspace(0.0, 0.08, 15)
    for sigma in (10e3, 30e3, 60e3):
        for _ in range(2):
            tau = np.asarray(TRUTH.shear(TRUTH, sigma, j))
            tau = tau * (1 + 0.02 * rng.standard_normal()) + 100.0 * rng.standard_normal(j.size)
            tests.append(shear_test(sigma, j, tau, trial=trial))
            trial += 1
    wheel = jt.RigidWheel(radius=0.3, width=0.15)
    slips = np.array([0.05, 0.15, 0.3, 0.5])
    op = jt.steady_state(TRUTH, wheel, 2000.0, slips)
    dp = np.asarray(op.drawbar_pull) + 10.0 * rng.standard_normal(slips.size)
    tests.append(MeasuredTest(slip=slips, drawbar_pull=dp, sinkage=np.asarray(op.sinkage),
                              load=2000.0, gear=wheel))
    return tests


@pytest.fixture(scope="module")
def joint():
    tests = _tests()
    start = jt.Soil(c=300.0, phi=math.radians(25.0), k_c=1e3, k_phi=5e5, n=0.7, K=0.01)
    res = fit_soil(tests, ("c", "phi", "k_c", "k_phi", "n", "K"), start=start,
                   model=JointModel(), max_iter=80)
    return tests, res


def test_joint_fit_recovers_the_soil_within_its_intervals(joint, record):
    tests, res = joint
    assert int(res.status) == 0
    assert res.intervals == "trials" and int(res.n_trials) > 6
    truth = [TRUTH.c, TRUTH.phi, TRUTH.k_c, TRUTH.k_phi, TRUTH.n, TRUTH.K]
    # six parameters at once: each truth within 1.5 times its 95 % half-width (3 sd: a correct
    # interval fails this for one of six parameters with probability about 1.5 %)
    for k, name in enumerate(res.names):
        x, lo, hi = float(res.values[k]), float(res.ci_low[k]), float(res.ci_high[k])
        half = (hi - x) if truth[k] > x else (x - lo)
        assert abs(truth[k] - x) <= 1.5 * half, (name, lo, truth[k], hi)
        assert not bool(res.at_bound[k])
    r2 = r_squared_by_kind(res, tests)
    assert r2["plate log p"] > 0.95 and r2["shear"] > 0.95 and r2["traction DP/W"] > 0.95
    record("identification.joint_phi_deg", math.degrees(res.value("phi")), unit="deg",
           what="joint fit (plates, shear tests, traction test): phi of a known 30 deg soil",
           target="30 within its interval")


def test_plates_alone_give_the_moduli_not_the_strength(joint):
    tests, res = joint
    plates = [t for t in tests if type(t.gear).__name__ == "Plate"]
    only = fit_soil(plates, ("k_c", "k_phi", "n"), start=TRUTH, model=JointModel())
    for name in ("k_c", "k_phi", "n"):
        k, kj = only.names.index(name), res.names.index(name)
        # the other tests hardly add to what the plates say about the moduli
        assert float(only.std_errors[k]) == pytest.approx(float(res.std_errors[kj]), rel=0.6)
    with pytest.raises(ValueError, match="all > 0"):
        plate_test(0.1, [0.01, 0.02], [1e3, -1.0])
