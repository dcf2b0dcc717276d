"""Planar vehicle dynamics on deformable, rutting terrain (Miszklevitz 1973).

- :class:`Vehicle`, :func:`m151a1` and :func:`seed_vehicle` (parameters), :class:`Powertrain`
  (engine map, gears, shifts);
- :class:`Terrain` (profile with original and current heights, soil along x, ruts);
- :class:`VehicleState`, :func:`derivatives` (equations of motion, eqs. 94-99);
- :func:`rk4_step`, :func:`hamming_step`, :func:`integrate` (fixed-step integrators);
- :func:`simulate` (trajectory in ``lax.scan``) and :func:`rest_state` (a starting state).
"""

from .dynamics import Diagnostics as Diagnostics
from .dynamics import VehicleState as VehicleState
from .dynamics import derivatives as derivatives
from .dynamics import energy as energy
from .dynamics import hub_positions as hub_positions
from .integrators import HammingCarry as HammingCarry
from .integrators import hamming_init as hamming_init
from .integrators import hamming_step as hamming_step
from .integrators import integrate as integrate
from .integrators import rk4_step as rk4_step
from .params import GRAVITY as GRAVITY
from .params import Vehicle as Vehicle
from .params import m151a1 as m151a1
from .params import seed_soil as seed_soil
from .params import seed_vehicle as seed_vehicle
from .powertrain import Powertrain as Powertrain
from .simulate import Trajectory as Trajectory
from .simulate import rest_state as rest_state
from .simulate import simulate as simulate
from .terrain import Terrain as Terrain

__all__ = [
    "Diagnostics",
    "VehicleState",
    "derivatives",
    "energy",
    "hub_positions",
    "HammingCarry",
    "hamming_init",
    "hamming_step",
    "integrate",
    "rk4_step",
    "GRAVITY",
    "Vehicle",
    "m151a1",
    "seed_soil",
    "seed_vehicle",
    "Powertrain",
    "Trajectory",
    "rest_state",
    "simulate",
    "Terrain",
]
