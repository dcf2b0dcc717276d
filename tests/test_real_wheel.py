"""The real wheel: the 15 driving trials at slip angle 0 of the CMU smooth wheel in dry sand
(``jaxterra/data/cmu2022_smooth_wheel_trials.csv``), each trial's measured load, sand-like
bounds (c <= 1 kPa, 25 deg <= phi <= 45 deg, 0.3 <= n <= 1.5), fitted with the saturating
slip sinkage (excavation) and slip-dependent theta_m. The numbers are recorded for the
validation table whether or not they meet the targets; the report must name every parameter
the bounds, not the data, set."""

from __future__ import annotations

import math

import jax
import numpy as np
import pytest

import jaxterra as jt
from jaxterra.fit import fit_soil, steady_model
from jaxterra.fit.datasets import CMU_WHEEL, cmu_smooth_wheel
from jaxterra.laws.excavation import SaturatingSlipSinkage

BOUNDS = {"c": (0.0, 1000.0), "phi": (math.radians(25), math.radians(45)), "n": (0.3, 1.5),
          "distribution.c1": (0.0, 1.0), "distribution.c2": (-1.0, 1.0)}
Q = ("drawbar_pull", "sinkage")  # the lateral force needs a steering model
FREE = ("c", "phi", "k_phi", "n", "K", "pressure_sinkage.a", "pressure_sinkage.slip_scale",
        "distribution.c1", "distribution.c2")
SOIL = ("c", "phi", "k_phi", "n", "K")


pytestmark = pytest.mark.usefixtures("x64")  # double precision (conftest)


def _start():
    soil = jt.Soil(c=300.0, phi=math.radians(32), k_c=0.0, k_phi=8e6, n=1.0, K=0.02,
                   pressure_sinkage=SaturatingSlipSinkage(a=0.8, slip_scale=0.2))
    return {"soil": soil, "distribution": jt.WongReece(c1=0.43, c2=0.32)}


@pytest.fixture(scope="module")
def fits():
    tests = cmu_smooth_wheel(0)
    full = fit_soil(tests, FREE, start=_start(), bounds=BOUNDS, max_iter=120, quantities=Q,
                    soil_type="dry sand")
    # fitted on alternate slip levels (0, 0.5, 0.9), the others (0.23, 0.75) held out: the
    # held-out readings are NaN, so the fit has the same shapes (no new compilation)
    level = [round(float(t.slip[0]), 1) for t in tests]
    held = [lv in (0.2, 0.8) for lv in level]
    train = [t.replace(drawbar_pull=t.drawbar_pull * np.nan, sinkage=t.sinkage * np.nan)
             if h else t for t, h in zip(tests, held)]
    alt = fit_soil(train, FREE, start=_start(), bounds=BOUNDS, max_iter=120, quantities=Q)
    model = jax.jit(steady_model())
    pred = np.array([float(model(alt.params, t).drawbar_pull[0])
                     for t, h in zip(tests, held) if h])
    meas = np.array([float(t.drawbar_pull[0]) for t, h in zip(tests, held) if h])
    return tests, full, float(np.sqrt(np.mean((pred - meas) ** 2)))


def test_loader_gives_each_trial_with_its_load():
    tests = cmu_smooth_wheel(0)
    assert len(tests) == 15
    loads = np.array([float(t.load[0]) for t in tests])
    assert 21.0 < loads.min() and loads.max() < 26.5
    levels = sorted({round(float(t.slip[0]), 1) for t in tests})
    assert levels == [0.0, 0.2, 0.5, 0.8, 0.9]
    assert [int(t.trial[0]) for t in tests] == list(range(15))
    assert all(t.gear == CMU_WHEEL and t.slip_angle is None for t in tests)
    assert all(t.has("lateral_force") for t in tests)
    assert cmu_smooth_wheel(15)[0].slip_angle is not None
    with pytest.raises(ValueError, match="slip_angle_deg"):
        cmu_smooth_wheel(7)


def test_real_wheel_fit_is_reported_honestly(fits, record):
    tests, res, rmse = fits
    r2_dp, r2_z = float(res.r2("drawbar_pull")), float(res.r2("sinkage"))
    at_b = [n for k, n in enumerate(res.names) if bool(res.at_bound[k])]
    soil_at_bound = [n for n in at_b if n in SOIL]
    record("real_wheel.r2_dpw", r2_dp, what="CMU smooth wheel, 15 trials at slip angle 0, "
           "measured loads, sand bounds: R^2 of DP/W", target=">= 0.8")
    record("real_wheel.r2_sinkage", r2_z, what="the same fit: R^2 of sinkage",
           target=">= 0.9")
    record("real_wheel.soil_parameters_at_bound", len(soil_at_bound),
           what=f"the same fit: soil parameters at a bound ({', '.join(soil_at_bound)})",
           target="0")
    record("real_wheel.alternate_slip_dp_rmse", rmse, unit="N",
           what="fitted on slips 0, 0.5, 0.9: DP RMSE at the held-out slips 0.23, 0.75",
           target="<= 0.4")
    for name, scale, unit in (("phi", 180 / math.pi, "deg"), ("K", 1e3, "mm"),
                              ("n", 1.0, "")):
        k = res.names.index(name)
        record(f"real_wheel.{name}", float(res.values[k]) * scale, unit=unit,
               what=f"the same fit: {name}" + (" (at a bound)" if bool(res.at_bound[k])
                                               else ""))
    # what the excavation law and the moving theta_m reach (the plain model: 0.24 / 0.77)
    assert r2_z >= 0.9
    assert r2_dp >= 0.6
    # the report names every parameter set by a bound, and its verdict follows the R^2
    notes = res.plausibility()
    for n in at_b:
        assert any(n in s and "at a bound" in s for s in notes), (n, notes)
    assert res.describes_data() == (r2_dp >= 0.8 and r2_z >= 0.8)
    assert ("describes the data: yes" in res.summary()) == res.describes_data()
