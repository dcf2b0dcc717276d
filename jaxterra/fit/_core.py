"""Former single module of the fitting machinery, kept as re-exports for the modules and tests
that import from it; the code is in :mod:`~jaxterra.fit.problem`,
:mod:`~jaxterra.fit.solvers`, :mod:`~jaxterra.fit.result` and :mod:`~jaxterra.fit.api`."""

from ..status import CONVERGED as CONVERGED
from ..status import DIVERGED as DIVERGED
from ..status import INTERRUPTED as INTERRUPTED
from ..status import ITERATION_LIMIT as ITERATION_LIMIT
from ..status import describe as describe_status
from .api import fit_batch as fit_batch
from .api import fit_soil as fit_soil
from .problem import SOIL_PARAMETERS as SOIL_PARAMETERS
from .problem import Prediction as Prediction
from .problem import SteadyModel as SteadyModel
from .problem import _setup as _setup
from .problem import get_leaf as get_leaf
from .problem import residual_function as residual_function
from .problem import set_leaf as set_leaf
from .problem import steady_model as steady_model
from .result import FitResult as FitResult
from .solvers import _compiled as _compiled

__all__ = [
    "Prediction", "SteadyModel", "FitResult", "fit_soil", "fit_batch", "residual_function",
    "CONVERGED", "ITERATION_LIMIT", "DIVERGED", "INTERRUPTED", "describe_status",
    "SOIL_PARAMETERS", "get_leaf", "set_leaf", "steady_model", "_setup", "_compiled",
]
