"""Inverse fitting: soil parameters from measured traction tests, with uncertainty.

A user who measured drawbar pull (often also sinkage and torque) against slip gets c, phi, k_c,
k_phi, n and K (any subset; the rest fixed), their standard errors and correlations, and a
plain-language report of what the data cannot determine.

* :class:`MeasuredTest`, :func:`load_csv`, :func:`load_json` — the measurements (file formats
  documented in :mod:`jaxterra.fit._loaders`; trial ids for repeated trials);
* :func:`fit_soil` — one test or several jointly; :func:`fit_batch` — many independent curves
  in one vmapped call; both return a :class:`FitResult`;
* the 29 traction tests of Upadhyaya & Wulfsohn (1993) are fitted in
  :func:`jaxterra.seeds.upadhyaya.upadhyaya_study` (a layer above: the seed reproductions);
* repeated trials (``MeasuredTest.trial``): intervals from the scatter between trials
  (:mod:`jaxterra.fit._uncertainty`); Gaussian ``priors=``; ``soil_type=`` and
  :mod:`jaxterra.fit.plausibility` (does the fit describe the data, does its soil exist);
* :mod:`jaxterra.fit.joint` — plate, shear and traction tests in one fit
  (:func:`~jaxterra.fit.joint.plate_test`, :func:`~jaxterra.fit.joint.shear_test`,
  :class:`JointModel`);
* :mod:`jaxterra.fit.datasets` — real measurements shipped with the package
  (:func:`~jaxterra.fit.datasets.cmu_smooth_wheel`);
* :mod:`jaxterra.fit.slip_sinkage` — whether data tell a slip-sinkage model from the plain one
  (:func:`~jaxterra.fit.slip_sinkage.compare_with_plain`).

Any numeric leaf of the start is fitted by name, a soil law's own parameters included
(``free=("c", "phi", "pressure_sinkage.m")``; default bounds in
:mod:`jaxterra.fit._transforms`). Modules: :mod:`~jaxterra.fit.problem` (named leaves,
residuals, set-up), :mod:`~jaxterra.fit.solvers` (Levenberg-Marquardt, optax, the compiled
loop), :mod:`~jaxterra.fit.result` (:class:`FitResult`, uncertainty, reports),
:mod:`~jaxterra.fit.api` (the entry points). Status codes are those of :mod:`jaxterra.status`
(``CONVERGED``, ``ITERATION_LIMIT`` = ``NOT_CONVERGED``, ``DIVERGED``, ``INTERRUPTED``;
:func:`describe_status` is :func:`jaxterra.status.describe`).
"""

from ..status import CONVERGED as CONVERGED
from ..status import DIVERGED as DIVERGED
from ..status import INTERRUPTED as INTERRUPTED
from ..status import ITERATION_LIMIT as ITERATION_LIMIT
from ..status import NOT_CONVERGED as NOT_CONVERGED
from ..status import describe as describe_status
from ._data import MeasuredTest as MeasuredTest
from ._data import stack_tests as stack_tests
from ._data import unstack_tests as unstack_tests
from ._loaders import load_csv as load_csv
from ._loaders import load_json as load_json
from ._transforms import DEFAULT_BOUNDS as DEFAULT_BOUNDS
from ._transforms import Bound as Bound
from .api import fit_batch as fit_batch
from .api import fit_soil as fit_soil
from .joint import JointModel as JointModel
from .joint import r_squared_by_kind as r_squared_by_kind
from .plausibility import SOIL_TYPES as SOIL_TYPES
from .problem import SOIL_PARAMETERS as SOIL_PARAMETERS
from .problem import Prediction as Prediction
from .problem import SteadyModel as SteadyModel
from .problem import get_leaf as get_leaf
from .problem import residual_function as residual_function
from .problem import set_leaf as set_leaf
from .problem import steady_model as steady_model
from .result import FitResult as FitResult

__all__ = [
    "MeasuredTest", "load_csv", "load_json", "stack_tests", "unstack_tests", "fit_soil",
    "fit_batch", "FitResult", "Prediction", "SteadyModel", "steady_model", "Bound",
    "DEFAULT_BOUNDS", "SOIL_PARAMETERS", "describe_status", "residual_function", "get_leaf",
    "set_leaf", "JointModel", "r_squared_by_kind", "SOIL_TYPES",
    "CONVERGED", "ITERATION_LIMIT", "NOT_CONVERGED", "DIVERGED", "INTERRUPTED",
]

# the seed studies that lived here moved up to jaxterra.seeds; the old names still resolve
_MOVED = {"upadhyaya_study": "upadhyaya", "upadhyaya_tests": "upadhyaya",
          "UpadhyayaStudy": "upadhyaya", "TIRE_18_4R38": "upadhyaya", "m113_study": "chang_baker"}


def __getattr__(name):
    if name in _MOVED:
        import importlib

        return getattr(importlib.import_module(f"jaxterra.seeds.{_MOVED[name]}"), name)
    raise AttributeError(f"module 'jaxterra.fit' has no attribute {name!r}")
