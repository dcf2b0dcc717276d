"""Data reduction for soil-measuring instruments: Penetro-Shear apparatus, bevameter, shear tests,
and plate tests of real data (:mod:`jaxterra.instruments.plate_tests`: trials, cleaning,
bootstrap over trials).

The soil values they reduce to are those of Wong [3]_, sections 2.2-2.4. Every reduction
returns a small frozen dataclass that carries its estimates, standard errors,
95 % intervals and residuals. Intervals come from the least-squares Jacobian J at the solution:
cov = s^2 (J^T J)^(-1), s^2 = RSS / (N - P), half-width t_(0.975, N-P) sqrt(diag cov) (the
Student t quantile from :func:`t_quantile_975`). The Gauss-Newton iterations are plain JAX with
a fixed number of steps, so the estimates are differentiable with respect to the data.

References
----------
.. [1] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31, eqs. (16)-(17).
.. [2] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. Univ. of Michigan Press
       (plate-sinkage tests with two or more plate sizes).
.. [3] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, sections 2.2-2.4.
.. [4] Janosi, Z. and Hanamoto, B. (1961). Proc. 1st ISTVS Conf., Turin.
.. [5] Abramowitz, M. and Stegun, I. A. (1964). Handbook of Mathematical Functions, 26.7.5.
"""

from ._bevameter import BevameterFit as BevameterFit
from ._bevameter import _bevameter_solve as _bevameter_solve  # noqa: F401  (for tests)
from ._bevameter import bevameter as bevameter
from ._penetro_shear import ShearStrengthFit as ShearStrengthFit
from ._penetro_shear import penetro_shear_strength as penetro_shear_strength
from ._penetro_shear import penetro_shear_stresses as penetro_shear_stresses
from ._shear_test import ShearTestFit as ShearTestFit
from ._shear_test import _shear_solve as _shear_solve  # noqa: F401
from ._shear_test import shear_test as shear_test
from ._stats import t_quantile_975 as t_quantile_975
from .plate_tests import PlateReduction as PlateReduction
from .plate_tests import PlateTrial as PlateTrial
from .plate_tests import check_moduli_units as check_moduli_units
from .plate_tests import clean_trial as clean_trial
from .plate_tests import loading_branch as loading_branch
from .plate_tests import plate_reduction as plate_reduction
from .plate_tests import plate_trials as plate_trials
from .plate_tests import remove_glitches as remove_glitches
from .plate_tests import remove_repeated_readouts as remove_repeated_readouts
from .plate_tests import remove_zero_offset as remove_zero_offset

__all__ = [
    "penetro_shear_stresses", "ShearStrengthFit", "penetro_shear_strength", "BevameterFit",
    "bevameter", "ShearTestFit", "shear_test", "t_quantile_975", "PlateTrial", "plate_trials",
    "remove_zero_offset", "remove_glitches", "remove_repeated_readouts", "loading_branch",
    "clean_trial", "plate_reduction", "PlateReduction", "check_moduli_units",
]
