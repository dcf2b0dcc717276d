"""Compatibility module: the slip-sinkage models moved to :mod:`jaxterra.contact.slip_sinkage`
(their laws are :class:`jaxterra.laws.Ding` and :class:`jaxterra.laws.SlipSinkageRatio`) and the
comparisons with the plain model to :mod:`jaxterra.fit.slip_sinkage`."""

from .contact.slip_sinkage import DingSlipSinkage as DingSlipSinkage
from .contact.slip_sinkage import SlipSinkageCoefficient as SlipSinkageCoefficient
from .contact.slip_sinkage import ding_exponent as ding_exponent
from .contact.slip_sinkage import penetro_shear_weight as penetro_shear_weight
from .contact.slip_sinkage import slip_sinkage_ratio as slip_sinkage_ratio
from .contact.slip_sinkage import (
    track_slip_sinkage_steady_state as track_slip_sinkage_steady_state,
)
from .fit.slip_sinkage import DATA_SETS as DATA_SETS
from .fit.slip_sinkage import NEUTRAL as NEUTRAL
from .fit.slip_sinkage import PenetroShearTrackModel as PenetroShearTrackModel
from .fit.slip_sinkage import SlipSinkageModel as SlipSinkageModel
from .fit.slip_sinkage import compare_with_plain as compare_with_plain
from .fit.slip_sinkage import slip_sinkage_identifiability as slip_sinkage_identifiability

__all__ = ["DingSlipSinkage", "SlipSinkageCoefficient", "ding_exponent", "slip_sinkage_ratio",
           "penetro_shear_weight", "track_slip_sinkage_steady_state", "PenetroShearTrackModel",
           "SlipSinkageModel", "compare_with_plain", "slip_sinkage_identifiability", "NEUTRAL",
           "DATA_SETS"]
