"""Contact models: soil forces on a running gear from the soil's laws.

=============================== ====================================================
:class:`ContactModel`           the interface (:mod:`jaxterra.contact.base`)
:class:`WongReece`              Wong-Reece stresses under a rigid wheel or a flexible tire
                                (:mod:`~jaxterra.contact.wong_reece`; the tire's flat zone
                                in :mod:`~jaxterra.contact.flat_zone`)
:class:`Miszklevitz`            Miszklevitz's parabolic stresses, also the vehicle's wheel
                                contact (:mod:`~jaxterra.contact.miszklevitz`)
:class:`Steering`               the wheel at a slip angle: lateral force, aligning moment
                                (:mod:`~jaxterra.contact.steering`)
:class:`TrackModel`             the track equations (:mod:`~jaxterra.contact.track`)
=============================== ====================================================

:data:`DEFAULT_MODELS` is the one place where a running-gear type is given its default model.
"""

from __future__ import annotations

from ..gear import FlexibleTire, RigidWheel, Track
from .base import ContactModel
from .miszklevitz import Miszklevitz
from .steering import Steering
from .track import TrackModel
from .wong_reece import WongReece

__all__ = ["ContactModel", "WongReece", "Miszklevitz", "Steering", "TrackModel",
           "DEFAULT_MODELS", "default_model"]

#: running-gear type -> its default contact model (the only registry of gear types)
DEFAULT_MODELS = {RigidWheel: WongReece(), FlexibleTire: WongReece(), Track: TrackModel()}


def default_model(gear) -> ContactModel:
    """The default contact model of a running gear (``ValueError`` for an unknown type)."""
    for cls, model in DEFAULT_MODELS.items():
        if isinstance(gear, cls):
            return model
    known = ", ".join(c.__name__ for c in DEFAULT_MODELS)
    raise ValueError(f"gear = {type(gear).__name__} has no default contact model (known: {known});"
                     " pass distribution= a jaxterra.contact.ContactModel")
