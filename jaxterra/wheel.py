"""Compatibility module: the Wong-Reece model moved to :mod:`jaxterra.contact.wong_reece`."""

from .contact.geometry import entry_angle as entry_angle
from .contact.wong_reece import WongReece as WongReece
from .contact.wong_reece import previous_pressure as previous_pressure
from .contact.wong_reece import rut_floor as rut_floor
from .contact.wong_reece import shear_reversal_angle as shear_reversal_angle
from .contact.wong_reece import wheel_forces as wheel_forces
from .contact.wong_reece import wong_reece_stresses as wong_reece_stresses

__all__ = ["WongReece", "wong_reece_stresses", "wheel_forces", "entry_angle", "rut_floor",
           "previous_pressure", "shear_reversal_angle"]
