"""The :class:`OperatingPoint` pytree: what :func:`jaxterra.steady_state` returns for any gear."""

from __future__ import annotations

import dataclasses
from typing import Any

import jax

__all__ = ["OperatingPoint"]


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class OperatingPoint:
    """Steady-state operating point of a wheel, tire or track on level soil.

    All fields are arrays of the broadcast shape of the inputs.

    Attributes
    ----------
    sinkage : z0, sinkage of the lowest point below the undisturbed surface [m]
    entry_angle : theta1, contact entry angle from the vertical [rad] (0 for a track)
    exit_angle : theta2, exit angle from the vertical [rad] (<= 0 behind the axle; 0 for a track)
    vertical_force : W, vertical soil reaction [N] (equals the load when converged)
    drawbar_pull : DP, net horizontal force in the direction of travel [N]
    torque : T, driving torque about the axle [N m] (track: sprocket torque)
    thrust : gross tractive force (shear resultant) [N]
    motion_resistance : thrust - drawbar_pull [N]
    tractive_efficiency : DP v / (T omega) = DP (1 - i) r / T [-], 0 where T <= 0
    slip : i [-]
    load : W requested [N]
    status : int32 code from :mod:`jaxterra.status`
    lateral_force : F_y [N]
        the soil force along the axle of a steered wheel (``steady_state(..., slip_angle=)``),
        positive against its side slip; 0 at slip angle 0
    aligning_moment : M_z [N m]
        the moment of the lateral stresses about the vertical through the axle, positive when
        it turns the heading towards the direction of travel; 0 at slip angle 0
    """

    sinkage: Any
    entry_angle: Any
    exit_angle: Any
    vertical_force: Any
    drawbar_pull: Any
    torque: Any
    thrust: Any
    motion_resistance: Any
    tractive_efficiency: Any
    slip: Any
    load: Any
    status: Any
    lateral_force: Any = 0.0
    aligning_moment: Any = 0.0

    @property
    def drawbar_pull_coefficient(self):
        """DP / W [-]."""
        return self.drawbar_pull / self.load
