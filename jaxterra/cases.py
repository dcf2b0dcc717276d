"""Reproductions of published cases: moved to :mod:`jaxterra.seeds.chang_baker` (the M113 track)
and :mod:`jaxterra.seeds.upadhyaya` (Table 4); this module re-exports them for compatibility.
"""

from ._tables import read_table
from .seeds import chang_baker as _m113
from .seeds.upadhyaya import upadhyaya_table4

_NAMES = ("m113_track", "m113_soils", "m113_predictions", "fit_track_shear_modulus",
          "m113_comparison", "m113_curve", "fit_track_thrust", "m113_summary", "M113_LENGTH_IN",
          "M113_WIDTH_IN", "CONDITIONS", "DEVICES")
globals().update({name: getattr(_m113, name) for name in _NAMES})

__all__ = ["read_table", "upadhyaya_table4", *_NAMES]
