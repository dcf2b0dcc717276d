"""Powertrain: engine torque-speed map, transmission gears and the shift logic.

Miszklevitz's program (section IV of [1]_) "calculates engine torque; checks engine torque vs RPM
map and shifts to proper transmission gear". Here the engine torque at full throttle is a table
against engine speed (linear interpolation, flat below its first speed: the clutch slips), the
transmission has a list of ratios and a fixed final drive (transfer case and axles, the same for
both axles: front and rear wheels turn together, as through the transfer case of [1]_), and the
gear is shifted up when the engine speed exceeds ``upshift_speed`` and down when it falls below
``downshift_speed``. The shift is a jump: it happens between integration steps, never inside one,
and it can be switched off (``fixed_gear`` in :func:`jaxterra.vehicle.simulate`), as gradient
computations need.

References
----------
.. [1] Miszklevitz, S. L. (1973). Davidson Laboratory report R-1689, section IV.C.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp

from ..soil import check_range

__all__ = ["Powertrain", "engine_torque", "total_ratio", "wheel_torque", "shift_gear",
           "RPM"]

#: one revolution per minute [rad/s]
RPM = 2.0 * jnp.pi / 60.0


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Powertrain:
    """Engine map and driveline.

    Parameters
    ----------
    engine_speed : (M,) increasing engine speeds of the torque map [rad/s]
    engine_torque : (M,) full-throttle engine torque at those speeds [N m]
    gear_ratios : (G,) transmission ratios, first gear first [-]
    final_drive : overall ratio of transfer case and axle [-]
    efficiency : driveline efficiency [-], in (0, 1]
    engine_inertia : rotating inertia of engine and flywheel [kg m^2]
    upshift_speed : engine speed above which the next gear is selected [rad/s]
    downshift_speed : engine speed below which the previous gear is selected [rad/s]
    """

    engine_speed: Any
    engine_torque: Any
    gear_ratios: Any
    final_drive: Any
    efficiency: Any = 0.9
    engine_inertia: Any = 0.15
    upshift_speed: Any = 3600.0 * 2.0 * 3.141592653589793 / 60.0
    downshift_speed: Any = 1400.0 * 2.0 * 3.141592653589793 / 60.0

    def __post_init__(self) -> None:
        check_range("Powertrain", "final_drive", self.final_drive, lo=0.0, lo_open=True)
        check_range("Powertrain", "gear_ratios", self.gear_ratios, lo=0.0, lo_open=True)
        check_range("Powertrain", "efficiency", self.efficiency, lo=0.0, hi=1.0, lo_open=True)
        check_range("Powertrain", "engine_inertia", self.engine_inertia, lo=0.0,
                    unit="[kg m^2]")
        check_range("Powertrain", "engine_torque", self.engine_torque, unit="[N m]")

    @property
    def n_gears(self) -> int:
        """Number of transmission gears (static)."""
        return int(jnp.shape(self.gear_ratios)[-1])


def engine_torque(powertrain: Powertrain, speed, throttle=1.0):
    """Engine torque [N m] at engine speed [rad/s] and throttle in [0, 1] (map interpolation)."""
    xs = jnp.asarray(powertrain.engine_speed)
    ts = jnp.asarray(powertrain.engine_torque)
    # piecewise-linear map as a sum of clipped ramps (cheap under vmap; flat outside the table)
    u = jnp.clip((speed[..., None] - xs[..., :-1]) / (xs[..., 1:] - xs[..., :-1]), 0.0, 1.0)
    torque = ts[..., 0] + jnp.sum((ts[..., 1:] - ts[..., :-1]) * u, axis=-1)
    return throttle * torque


def total_ratio(powertrain: Powertrain, gear):
    """Transmission ratio of gear index ``gear`` (int, 0 = first) times the final drive [-]."""
    ratios = jnp.asarray(powertrain.gear_ratios)
    n = ratios.shape[-1]
    onehot = jnp.asarray(gear)[..., None] == jnp.arange(n)
    return jnp.sum(jnp.where(onehot, ratios, 0.0), axis=-1) * powertrain.final_drive


def wheel_torque(powertrain: Powertrain, gear, wheel_speed, throttle=1.0):
    """Total driving torque on all wheels [N m] and the engine speed [rad/s].

    Parameters
    ----------
    gear : int gear index (0 = first)
    wheel_speed : spin of the wheels relative to the hull [rad/s]
    throttle : [-], in [0, 1]
    """
    ratio = total_ratio(powertrain, gear)
    speed = wheel_speed * ratio
    return engine_torque(powertrain, speed, throttle) * ratio * powertrain.efficiency, speed


def shift_gear(powertrain: Powertrain, gear, wheel_speed):
    """The gear after the shift logic at the present wheel speed [rad/s] (one gear at a time)."""
    n = powertrain.n_gears
    speed = wheel_speed * total_ratio(powertrain, gear)
    up = (speed > powertrain.upshift_speed) & (gear < n - 1)
    down = (speed < powertrain.downshift_speed) & (gear > 0)
    return jnp.where(up, gear + 1, jnp.where(down, gear - 1, gear)).astype(jnp.int32)
