"""The flexible tire under the Wong-Reece stress distribution.

A pneumatic tire cannot press on the soil harder than its limit pressure P' = Pi + Pc (inflation
plus carcass pressure). Following Miszklevitz (1973) [1]_, eqs. (58)-(69), the tire is first
placed as a rigid rim at its "theoretical" sinkage z_TH (the axle sits r - z_TH above the
undisturbed surface). Where the rigid-wheel normal stress would exceed P' the tire flattens:
that *flat zone* carries the uniform pressure P', and outside it the rigid-wheel stresses hold.
The soil under the flat zone sinks only as far as the soil's law allows
under P',

    z_P = (P' / k)^(1/n),   k = k_c / b + k_phi,                      (Bekker, eq. 1 of [2]_)

so the rut left by the tire is ``min(z_TH, z_P)`` deep, and the tire's deflection is
``max(z_TH - z_P, 0)`` (Wong's "elastic mode" [3]_: at low inflation the sinkage is set by the
pressure, not the load).

On the Wong-Reece patch (stress peak at theta_m = (c1 + c2 i) theta1) the flat zone is the angular
interval [theta_b, theta_f] around theta_m where the rigid stress exceeds P': theta_f in front,
where the rim's local sinkage r (cos theta - cos theta1) equals z_P, and theta_b behind, at the
rear angle whose equivalent front angle is theta_f. The shear in the zone uses sigma = P' in the
soil's shear law (eqs. 81-85 of [1]_). On the flat zone the tread moves along the chord, so the
shear displacement grows as under a track, dj = i dx = i r cos(theta) dtheta, not as on the rim,
r [1 - (1 - i) cos(theta)] dtheta: at zero slip the flat zone adds no shear displacement.

The flat zone is the tread pressed flat on the soil it has compacted to z_P, so it lies
horizontal: its pressure P' acts vertically and its shear horizontally (on the zone the rim's
radial projections lose their sine terms, :func:`jaxterra.contact.wong_reece.tread_sine`). A
softer tire has a longer flat zone, a shallower rut, less motion resistance and more drawbar
pull on soft soil, the known inflation-pressure trend (``tests/test_tire.py``: LETE sand, 6 kN,
20 % slip, DP/W 0.24 at 300 kPa to 0.50 at 70 kPa). Like the rigid patch it ends at the exit
angle (0 by default): the zone lies ahead of the rim's bottom, so it carries at most
P' b r sin(theta1); a tire too soft to carry its load there sinks to its radius and is
reported BURIED.

At very high inflation z_P exceeds every local sinkage, the flat zone is empty and the tire is
exactly the rigid wheel.

References
----------
.. [1] Miszklevitz, C. T. (1973). Davidson Laboratory report R-1689, eqs. (58)-(90).
.. [2] Chang, C. and Baker, W. J. (1973), eq. (1); Bekker, M. G. (1969).
.. [3] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, section 2.4.
"""

from __future__ import annotations

import jax.numpy as jnp

from ..gear import FlexibleTire

__all__ = ["flat_zone_sinkage", "rut_depth", "deflection", "flat_zone_front_angle"]


def flat_zone_sinkage(soil, tire: FlexibleTire, slip=0.0):
    """z_P, the soil sinkage under the flat zone of a tire [m]: the inverse of the soil's
    pressure-sinkage law at P' (Bekker: z_P = (P'/k)^(1/n)).

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    tire : :class:`jaxterra.FlexibleTire`
    slip : i [-] (for slip-dependent laws)

    Returns
    -------
    z_P : [m]; the rigid-wheel sinkage at which the soil pressure reaches P' = Pi + Pc
    """
    return soil.pressure_sinkage.sinkage(soil, tire.width, tire.limit_pressure, slip)


def rut_depth(soil, gear, sinkage, slip=0.0):
    """Depth of the rut left behind [m]: the sinkage for a rigid wheel, min(z_TH, z_P) for a tire.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    gear : RigidWheel or FlexibleTire
    sinkage : z_TH, sinkage of the undeflected rim [m]
    slip : i [-] (for slip-dependent laws)
    """
    if isinstance(gear, FlexibleTire):
        return jnp.minimum(sinkage, flat_zone_sinkage(soil, gear, slip))
    return jnp.asarray(sinkage)


def deflection(soil, tire: FlexibleTire, sinkage, slip=0.0):
    """Tire deflection max(z_TH - z_P, 0) [m] at undeflected-rim sinkage z_TH [m]."""
    return jnp.maximum(sinkage - flat_zone_sinkage(soil, tire, slip), 0.0)


def flat_zone_front_angle(radius, theta1, theta_m, z_p):
    """theta_f: the front edge of the flat zone [rad], clamped to [theta_m, theta1].

    It is the angle where the rim's local sinkage r (cos theta - cos theta1) equals z_P; when z_P
    exceeds the local sinkage at theta_m there is no flat zone and theta_f = theta_m.

    Parameters
    ----------
    radius : r [m]; theta1 : entry angle [rad]; theta_m : stress-peak angle [rad];
    z_p : flat-zone sinkage [m] (:func:`flat_zone_sinkage`)
    """
    x = jnp.cos(theta1) + z_p / radius
    inside = x < 1.0
    xs = jnp.where(inside, x, 0.5)
    theta_f = jnp.where(inside, jnp.arccos(jnp.clip(xs, -1.0, 1.0)), 0.0)
    return jnp.clip(theta_f, theta_m, theta1)
