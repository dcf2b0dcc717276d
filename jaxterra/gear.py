"""Running-gear pytrees: :class:`RigidWheel`, :class:`FlexibleTire` and :class:`Track`.

The wheel quantities follow Wong [1]_, the flexible tire Miszklevitz [2]_. All are frozen
dataclasses registered as JAX pytrees, so they can be ``vmap``-ed over (a batch
of wheel sizes) and differentiated (``grad`` with respect to radius or width). Concrete values are
validated at construction; traced values pass through unchecked.

References
----------
.. [1] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, section 2.4.
.. [2] Miszklevitz, C. T. (1973). Davidson Laboratory report R-1689, eqs. (58)-(90)
       (the flexible wheel: soil pressure capped at the inflation plus carcass pressure).
"""

from __future__ import annotations

import dataclasses
from typing import Any

from ._checks import Range, check_fields, in_domain
from ._pytree import pytree_dataclass

__all__ = ["RigidWheel", "FlexibleTire", "Track", "WHEEL_DOMAIN", "TIRE_DOMAIN", "TRACK_DOMAIN"]


_POSITIVE_M = Range(lo=0.0, lo_open=True, unit="[m]")
_PRESSURE = Range(lo=0.0, unit="[Pa]")
#: documented domains of the gear fields (constructor checks and the solvers' traced masks)
WHEEL_DOMAIN = {"radius": _POSITIVE_M, "width": _POSITIVE_M}
TIRE_DOMAIN = {**WHEEL_DOMAIN, "inflation_pressure": _PRESSURE, "carcass_pressure": _PRESSURE}
TRACK_DOMAIN = {"length": _POSITIVE_M, "width": _POSITIVE_M,
                "sprocket_radius": Range(lo=0.0, unit="[m]")}


class _Gear:
    _DOMAIN: dict = {}

    def __post_init__(self) -> None:
        check_fields(type(self).__name__, self, self._DOMAIN)

    def in_domain(self):
        """Traced: True where every field is finite and in its documented domain."""
        return in_domain(self, self._DOMAIN)

    def replace(self, **changes: Any):
        """A copy with some fields changed (validated like the constructor)."""
        return dataclasses.replace(self, **changes)


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class RigidWheel(_Gear):
    """A rigid cylindrical wheel.

    Parameters
    ----------
    radius : r, wheel radius [m], > 0
    width : b, wheel width [m], > 0
    """

    radius: Any
    width: Any
    _DOMAIN = WHEEL_DOMAIN


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class FlexibleTire(_Gear):
    """A pneumatic tire that flattens where the soil pressure would exceed P' = Pi + Pc.

    The soil under the tire cannot carry more than the limit pressure P' = inflation + carcass
    pressure (eqs. 58-69 of Miszklevitz 1973 [2]_); see :mod:`jaxterra.tire`.

    Parameters
    ----------
    radius : r, undeflected tire radius [m], > 0
    width : b, section width [m], > 0
    inflation_pressure : Pi [Pa], >= 0
    carcass_pressure : Pc, pressure equivalent of the carcass stiffness [Pa], >= 0
    """

    radius: Any
    width: Any
    inflation_pressure: Any
    carcass_pressure: Any = 0.0
    _DOMAIN = TIRE_DOMAIN

    @property
    def limit_pressure(self) -> Any:
        """P' = Pi + Pc, the largest soil pressure the tire can exert [Pa]."""
        return self.inflation_pressure + self.carcass_pressure



@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class Track(_Gear):
    """A rigid track (or any flat, uniformly loaded traction element) on level soil.

    Parameters
    ----------
    length : contact length L [m], > 0
    width : track width b [m], > 0 (the smaller plate dimension in Bekker's k_c/b)
    sprocket_radius : pitch radius of the driving sprocket [m], >= 0; the sprocket torque is
        H times this radius. 0 means "not given" and reports a zero torque.
    bulldozing : static; include the bulldozing resistance Rb of the track front (default True)
    """

    length: Any
    width: Any
    sprocket_radius: Any = 0.0
    bulldozing: bool = dataclasses.field(default=True, metadata=dict(static=True))
    _DOMAIN = TRACK_DOMAIN

    @property
    def area(self):
        """Contact area A = b L [m^2]."""
        return self.length * self.width

