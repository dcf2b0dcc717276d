"""Compatibility module: Miszklevitz's contact model moved to :mod:`jaxterra.contact.miszklevitz`
and his validation tables to :mod:`jaxterra.seeds.miszklevitz`."""

from .contact.miszklevitz import SPEED_EPS as SPEED_EPS
from .contact.miszklevitz import STIFF_RELOAD_MODULUS as STIFF_RELOAD_MODULUS
from .contact.miszklevitz import VEHICLE_RULE as VEHICLE_RULE
from .contact.miszklevitz import ContactForces as ContactForces
from .contact.miszklevitz import LocalTerrain as LocalTerrain
from .contact.miszklevitz import Miszklevitz as Miszklevitz
from .contact.miszklevitz import parabola_normal_force as parabola_normal_force
from .contact.miszklevitz import reload_modulus as reload_modulus
from .contact.miszklevitz import wheel_soil_forces as wheel_soil_forces
from .seeds.miszklevitz import validation_tables as validation_tables

__all__ = ["Miszklevitz", "LocalTerrain", "ContactForces", "wheel_soil_forces",
           "parabola_normal_force", "reload_modulus", "VEHICLE_RULE", "STIFF_RELOAD_MODULUS",
           "SPEED_EPS", "validation_tables"]
