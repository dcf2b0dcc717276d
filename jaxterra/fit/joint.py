"""Joint identification: plate tests, shear tests and traction tests in one fit, one covariance.

The Bekker school's way to a soil: plate-sinkage tests of several plate widths give k_c,
k_phi and n; shear-ring (or shear-box) tests give c, phi and K; a traction test of the running
gear checks them. Fitting all of them at once, with each test's trials recognised, gives one
covariance of all six parameters, in which each kind of test determines what it can.

Each measurement becomes a :class:`~jaxterra.fit.MeasuredTest` whose "gear" says what it is,
and :class:`JointModel` predicts it with the soil's own laws:

* :func:`plate_test` (gear :class:`Plate`): p = ``soil.pressure_sinkage(soil, b, z)``
  [Pa], relative residuals (p_model - p) / p;
* :func:`shear_test` (gear :class:`ShearRing`): tau = ``soil.shear(soil, sigma, j)`` [Pa],
  residuals relative to the test's largest shear stress;
* any other test: :func:`jaxterra.steady_state` of its gear (:class:`~jaxterra.fit.SteadyModel`).

The measured value sits in the test's ``drawbar_pull`` slot (the fit's first quantity), so the
pooled R^2 of that quantity mixes kinds; :func:`r_squared_by_kind` gives one per kind.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax.numpy as jnp
import numpy as np

from .._pytree import pytree_dataclass
from ._data import MeasuredTest
from .problem import Prediction, SteadyModel

__all__ = ["Plate", "ShearRing", "plate_test", "shear_test", "JointModel",
           "r_squared_by_kind"]


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class Plate:
    """A sinkage plate: width b [m] and the sinkage z [m] of each reading."""

    width: Any
    sinkage: Any


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class ShearRing:
    """A shear test: normal stress sigma [Pa] and shear displacement j [m] of each reading."""

    normal: Any
    displacement: Any


def plate_test(width, sinkage, pressure, *, trial=None, name="") -> MeasuredTest:
    """One plate-sinkage trial as a test of a joint fit (SI units: m, m, Pa; pressure > 0)."""
    z = np.asarray(sinkage, float).ravel()
    p = np.asarray(pressure, float).ravel()
    if z.shape != p.shape or not np.all(p > 0) or not np.all(z > 0):
        raise ValueError("plate_test: sinkage [m] and pressure [Pa] must be arrays of one "
                         "length, all > 0")
    return MeasuredTest(slip=np.zeros_like(z), drawbar_pull=p, load=p,
                        gear=Plate(jnp.asarray(float(width)), jnp.asarray(z)), trial=trial,
                        sinkage_scale=1.0, length_scale=1.0, name=name)


def shear_test(normal, displacement, shear, *, trial=None, name="") -> MeasuredTest:
    """One shear test (readings at one or several normal stresses) as a test of a joint fit
    (SI: Pa, m, Pa); residuals relative to its largest shear stress."""
    j = np.asarray(displacement, float).ravel()
    tau = np.asarray(shear, float).ravel()
    sigma = np.broadcast_to(np.asarray(normal, float), j.shape).ravel()
    if j.shape != tau.shape:
        raise ValueError("shear_test: displacement and shear must have one length")
    scale = float(np.max(np.abs(tau)))
    if not scale > 0:
        raise ValueError("shear_test: every shear stress is 0")
    return MeasuredTest(slip=np.zeros_like(j), drawbar_pull=tau, load=scale,
                        gear=ShearRing(jnp.asarray(sigma), jnp.asarray(j)), trial=trial,
                        sinkage_scale=1.0, length_scale=1.0, name=name)


@dataclasses.dataclass(frozen=True, eq=False)
class JointModel:
    """The model of a joint fit (module docstring): plates and shear tests by the soil's laws,
    anything else by ``traction`` (default :class:`SteadyModel`)."""

    traction: Any = SteadyModel()

    def __call__(self, params, test):
        soil = params["soil"] if isinstance(params, dict) else params
        nan = jnp.full(jnp.shape(test.slip), jnp.nan)
        if isinstance(test.gear, Plate):
            p = soil.pressure_sinkage(soil, test.gear.width, test.gear.sinkage)
            return Prediction(p, nan, nan)
        if isinstance(test.gear, ShearRing):
            tau = soil.shear(soil, test.gear.normal, test.gear.displacement)
            return Prediction(tau, nan, nan)
        return self.traction(params, test)


def _kind(test):
    if isinstance(test.gear, Plate):
        return "plate"
    if isinstance(test.gear, ShearRing):
        return "shear"
    return "traction"


def r_squared_by_kind(result, tests, model=None) -> dict:
    """R^2 of the measured value per kind of test ("plate" on log p, "shear" on tau,
    "traction" on DP/W and sinkage) at a joint fit's parameters."""
    model = result.model if model is None else model
    acc: dict = {}
    for t in tests:
        pred = model(result.params, t)
        kind = _kind(t)
        pairs = [("", t.drawbar_pull, pred.drawbar_pull)]
        if kind == "traction":
            pairs = [(" DP/W", t.drawbar_pull / t.load, pred.drawbar_pull / t.load),
                     (" sinkage", t.sinkage, pred.sinkage)]
        elif kind == "plate":
            pairs = [(" log p", jnp.log(t.drawbar_pull), jnp.log(pred.drawbar_pull))]
        for suffix, y, f in pairs:
            y, f = np.asarray(y, float), np.asarray(f, float)
            ok = np.isfinite(y)
            ys, fs = acc.setdefault(kind + suffix, ([], []))
            ys.append(y[ok])
            fs.append(f[ok])
    out = {}
    for k, (ys, fs) in acc.items():
        y, f = np.concatenate(ys), np.concatenate(fs)
        if y.size:
            out[k] = float(1.0 - np.sum((y - f) ** 2) / np.sum((y - y.mean()) ** 2))
    return out
