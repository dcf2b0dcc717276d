"""Chang & Baker's slip-sinkage analyses: moved to
:mod:`jaxterra.seeds.chang_baker_penetro_shear` (the paper's M113 case is in
:mod:`jaxterra.seeds.chang_baker`); this module re-exports them for compatibility."""

from .seeds import chang_baker_penetro_shear as _moved
from .seeds.chang_baker_penetro_shear import *  # noqa: F403

__all__ = list(_moved.__all__)
