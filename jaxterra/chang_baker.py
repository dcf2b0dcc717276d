"""Chang & Baker's slip-sinkage analyses: moved to :mod:`jaxterra.seeds.chang_baker`; kept for
compatibility.

The functions live in :mod:`jaxterra.seeds.chang_baker_penetro_shear` and are re-exported by
:mod:`jaxterra.seeds.chang_baker` together with the paper's M113 case.
"""

from .seeds.chang_baker_penetro_shear import (
    circular_cohesion_ratio,
    circular_friction_ratio,
    circular_plate_forces,
    developed_friction,
    motion_ratio,
    rectangular_cohesion_ratio,
    rectangular_contact_pressure,
    rectangular_contact_shear,
    rectangular_friction_ratio,
    rectangular_frictionless_pressure,
    true_cohesion,
    true_friction,
    wedge_angle,
)

__all__ = [
    "wedge_angle",
    "rectangular_contact_pressure",
    "rectangular_contact_shear",
    "rectangular_friction_ratio",
    "rectangular_cohesion_ratio",
    "rectangular_frictionless_pressure",
    "circular_plate_forces",
    "circular_friction_ratio",
    "circular_cohesion_ratio",
    "developed_friction",
    "motion_ratio",
    "true_friction",
    "true_cohesion",
]
