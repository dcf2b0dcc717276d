"""jaxterra: vectorised, differentiable terramechanics in JAX.

The public surface is re-exported here explicitly; submodules hold the details.
"""

from . import laws as laws
from . import quadrature as quadrature
from . import status as status
from .operating_point import OperatingPoint as OperatingPoint
from .soil import Soil as Soil

# soil catalogue
from . import catalogue as catalogue
# wheels and tires
from .gear import FlexibleTire as FlexibleTire
from .gear import RigidWheel as RigidWheel
from .steady import performance_curve as performance_curve
from .steady import steady_state as steady_state
from . import contact as contact
from .contact import ContactModel as ContactModel
from .contact import Steering as Steering
from .contact.wong_reece import WongReece as WongReece
from .contact.wong_reece import wheel_forces as wheel_forces
from .contact.wong_reece import wong_reece_stresses as wong_reece_stresses
# tracks, instruments, empirical equations, seed-paper reproductions
from . import cases as cases
from . import chang_baker as chang_baker
from . import seeds as seeds
from . import empirical as empirical
from . import instruments as instruments
from .gear import Track as Track
from .contact.track import track_steady_state as track_steady_state
# planar vehicle dynamics
from . import vehicle as vehicle
from .contact.miszklevitz import Miszklevitz as Miszklevitz
from .vehicle import Terrain as Terrain
from .vehicle import Trajectory as Trajectory
from .vehicle import Vehicle as Vehicle
from .vehicle import VehicleState as VehicleState
from .vehicle import simulate as simulate
# inverse fitting
from . import fit as fit
from .fit import FitResult as FitResult
from .fit import MeasuredTest as MeasuredTest
from .fit import fit_batch as fit_batch
from .fit import fit_soil as fit_soil
# Monte-Carlo sweeps
from . import sweep as sweep
from .sweep import Mobility as Mobility
from .sweep import SampleSpec as SampleSpec
from .sweep import SweepResult as SweepResult
from .sweep import SweepSpec as SweepSpec
from .sweep import run_sweep as run_sweep
# slip-sinkage models
from . import slip_sinkage as slip_sinkage
from .slip_sinkage import DingSlipSinkage as DingSlipSinkage
from .slip_sinkage import SlipSinkageCoefficient as SlipSinkageCoefficient
from .slip_sinkage import track_slip_sinkage_steady_state as track_slip_sinkage_steady_state

__version__ = "0.1.0"
