"""Compatibility module: the tire's flat zone moved to :mod:`jaxterra.contact.flat_zone`."""

from .contact.flat_zone import deflection as deflection
from .contact.flat_zone import flat_zone_front_angle as flat_zone_front_angle
from .contact.flat_zone import flat_zone_sinkage as flat_zone_sinkage
from .contact.flat_zone import rut_depth as rut_depth

__all__ = ["flat_zone_sinkage", "rut_depth", "deflection", "flat_zone_front_angle"]
