"""Reproductions of published cases: moved to :mod:`jaxterra.seeds.chang_baker` (the M113 track)
and :mod:`jaxterra.seeds.upadhyaya` (Table 4); kept for compatibility.
"""

from ._tables import read_table
from .seeds.chang_baker import (
    CONDITIONS,
    DEVICES,
    M113_LENGTH_IN,
    M113_WIDTH_IN,
    fit_track_shear_modulus,
    fit_track_thrust,
    m113_comparison,
    m113_curve,
    m113_predictions,
    m113_soils,
    m113_summary,
    m113_track,
)
from .seeds.upadhyaya import upadhyaya_table4

__all__ = [
    "read_table",
    "m113_track",
    "m113_soils",
    "m113_predictions",
    "fit_track_shear_modulus",
    "m113_comparison",
    "m113_curve",
    "fit_track_thrust",
    "m113_summary",
    "upadhyaya_table4",
    "M113_LENGTH_IN",
    "M113_WIDTH_IN",
    "CONDITIONS",
    "DEVICES",
]
