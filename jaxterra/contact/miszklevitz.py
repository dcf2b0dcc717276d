"""Miszklevitz's parabolic stress distribution under a rigid wheel or a flexible tire.

Miszklevitz (1973) [1]_ assumes that the normal stress under a wheel is a parabola that vanishes at
the entry and exit angles and peaks at the centre of the patch, with the peak given by Bekker's
pressure-sinkage law [2]_ at the depth of the patch centre. Shear follows Janosi-Hanamoto [3]_
with the shear displacement of a slipping rim. This module computes the stresses and their
resultants for

- a wheel anywhere over a local terrain (original and current profile, any slope):
  :func:`wheel_soil_forces`, used by the vehicle equations of motion (:mod:`jaxterra.vehicle`);
- a wheel on level, virgin ground at a given sinkage and slip: :class:`Miszklevitz`, a static
  distribution for :func:`jaxterra.steady_state` (``distribution=Miszklevitz()``).

Angles and conventions
----------------------
Rim angles psi are measured from the horizontal, counter-clockwise positive (x forward, z up), so
the lower rim runs from about -20 deg (front) through -90 deg (bottom) to about -110 deg (behind).
Miszklevitz measures his gamma from the hull X axis, psi = gamma + theta with theta the hull pitch
(nose up positive); the hull-axis forces returned below are the paper's F_X and F_Z. The wheel
spins clockwise (omega > 0 when rolling forward).

Normal stress (eqs. 39-44, 45-48 of [1]_)::

    sigma(psi) = sigma_max (psi1 - psi)(psi - psi2) / ((psi1 - psi0)(psi0 - psi2)),
    psi0 = (psi1 + psi2) / 2,

which is eq. (41) with A = -4 sigma_max / (psi1 - psi2)^2, B = -A (psi1 + psi2), C = A psi1 psi2.
psi1 is the entry angle on the ORIGINAL profile (Fig. 13's theoretical entry gamma_1o; for a wheel
on virgin soil the actual entry), psi2 the actual exit angle on the CURRENT (rutted) profile; the
parabola is not extended to the theoretical exit on the original profile because the soil
unloads at once (Figs. 12-13). The peak is Bekker's law at the depth z_m of the rim's point at
psi0 below the original ground chord of slope theta_G (eqs. 43-44, 48)::

    z_m = r sin(theta_G - psi0) - r sin(theta_G - psi1),   sigma_max = p(z_m),

with p the soil's pressure-sinkage law (``soil.pressure_sinkage``; Bekker's (k_c/b + k_phi) z^n
by default) and the shear from ``soil.shear`` (Janosi-Hanamoto by default).

Reloading and rebound (Fig. 12-13). After a pass the soil springs back by Delta = p / k_u
(``Soil.k_unload``; where it is 0, "no rebound", a stiff reload modulus of 1e9 N/m^3 is used, so
Delta is a fraction of a millimetre). The current profile the next wheel sees is the rut floor
plus Delta. Where the rim enters soil already rutted, the reloading is elastic until the virgin
curve is met (Bekker's Fig. 12: the pressure returns "almost immediately" to its previous value):
sigma_max = min(k z_m^n, k_u e), with e the rim's penetration of the current profile. On virgin
soil ahead of the wheel e is z_m and the cap is inactive; for the front wheel on its own rut the
cap k_u Delta equals the pressure that made the rut, so it is inactive too. The cap only acts
on a wheel that runs in a rut it did not make (the rear wheel), and it makes the force vanish
continuously as that wheel lifts out of the rut.

Shear (eqs. 49-51). The shear displacement of the rim point at psi is the tangential slip
accumulated since the point entered the patch at psi1. For a hub moving at (v_x, v_z) and
spinning at omega::

    j = [omega r * r (psi1 - psi) + r (v_x (cos psi - cos psi1) + v_z (sin psi - sin psi1))] / D,

with D = omega r this is exactly eq. (49), j = r[(psi1 - psi) + (1 - s)(cos(psi - a) -
cos(psi1 - a))] for travel at angle a with slip s = 1 - V/(omega r) (eq. 50). We take
``D = max(|omega| r, sqrt(v_x^2 + v_z^2 + v_eps^2))``, which is eq. (49) whenever the wheel drives,
the skid form (time base V instead of omega r) when it brakes, and j -> 0 (no shear) for a wheel
at rest, without a division by zero. tau = (c + sigma tan phi)(1 - exp(-j/K)) (eq. 51; odd in j).

Flexible tire (eqs. 58-90). The soil pressure under the tire cannot exceed P' = Pi + Pc (eq. 58).
The parabola computed for the undeflected rim ("theoretical", sigma_max,TH) exceeds P' on
[psi2P, psi1P] = psi0 -/+ (psi1 - psi0) sqrt(1 - P'/sigma_max,TH) (eqs. 64-66). There the tire is
a flat chord of length L = 2 r sin((psi1P - psi2P)/2) (eq. 68) under uniform pressure P', whose
resultant 2 b r P' sin((psi1P - psi2P)/2) (eq. 69) acts normal to the chord, through the axle,
at the zone's centre angle psi0 (eq. 67). The shear in the zone uses sigma = P' in eq. (51); its
resultant is b L times the mean shear over the zone, along the chord, at arm r cos(half-angle)
from the axle (eqs. 81-86; the eccentricity, about 1 deg in [1]_, is neglected as there).
Outside the zone the rigid-wheel stresses hold.

Forces (eqs. 20-23, 32-37). On the wheel, per unit angle, the normal stress gives
-b r sigma (cos psi, sin psi) and the shear b r tau (-sin psi, cos psi); the shear moment about
the axle, resisting the spin, is M_tau = b r^2 ∫ tau dpsi (eq. 37). All are integrated with a
static quadrature rule over the patch (one piece for the rigid wheel, three for the tire with a
flat zone); the normal-stress integrals also have the closed forms of eqs. (55)-(56),
:func:`parabola_normal_force`, used by the tests to check the quadrature.

References
----------
.. [1] Miszklevitz, S. L. (1973). A dynamic simulation of soil-wheel interaction. Davidson
       Laboratory report R-1689, Stevens Institute of Technology (AD-769 637).
.. [2] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. Univ. of Michigan Press.
.. [3] Janosi, Z. and Hanamoto, B. (1961). Proc. 1st ISTVS Conf., Turin.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp

from .._math import safe_sqrt
from .._pytree import pytree_dataclass
from ..forces import WheelForces
from ..quadrature import Rule, gauss_legendre, map_nodes, sum_over_nodes
from .base import ContactModel
from .geometry import cos_sin, entry_angle, vers_xms

__all__ = [
    "Miszklevitz",
    "LocalTerrain",
    "ContactForces",
    "wheel_soil_forces",
    "patch_forces",
    "parabola_normal_force",
    "reload_modulus",
    "VEHICLE_RULE",
    "STIFF_RELOAD_MODULUS",
    "SPEED_EPS",
]

#: Quadrature rule on each piece of the patch inside the vehicle right-hand side. Measured in
#: ``tests/test_miszklevitz.py::test_vehicle_rule_accuracy``: 6-point Gauss-Legendre integrates
#: the parabola-times-trig normal forces to ~1e-9 and the shear moment to < 1e-4 relative against
#: a 64-point rule over sinkages, slips and slopes of the validation runs.
VEHICLE_RULE = gauss_legendre(6)
#: Reload/rebound modulus [N/m^3] used where ``Soil.k_unload`` is 0 ("no rebound").
STIFF_RELOAD_MODULUS = 1.0e9
#: Speed scale v_eps [m/s] in the shear time base D (see the module docstring). Below about this
#: speed the shear is mobilised over a slip speed of about K v_eps / (r (psi1 - psi2)) instead
#: of at once (a stand-in for the displacement history a wheel at rest would need); 0.1 m/s keeps
#: the standing vehicle from chattering at millisecond steps and changes a wheel rolling at
#: 1.5 m/s and zero slip by 0.2 %, one that drives (omega r > V) not at all.
SPEED_EPS = 0.1


def reload_modulus(k_unload):
    """The rebound/reload modulus k_u [N/m^3]: ``Soil.k_unload`` where > 0, else 1e9."""
    k_unload = jnp.asarray(k_unload)
    return jnp.where(k_unload > 0, k_unload, STIFF_RELOAD_MODULUS)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class LocalTerrain:
    """The terrain around one wheel, as two straight lines (original and current profile).

    Parameters
    ----------
    x : abscissa at which the heights are given [m]
    original_height : height of the original (undisturbed) profile chord at ``x`` [m]
    original_slope : theta_G, local slope of the original profile [rad] (uphill positive)
    current_height : height at ``x`` of the current (rutted, rebounded) profile just behind the
        wheel, as a line [m]; equal to ``original_height`` on virgin soil
    current_slope : slope of that line [rad]
    rut_ahead : depth of the current profile below the original at the wheel's entry point [m]
        (0 on virgin soil ahead of the wheel)
    reload_modulus : k_u, rebound/reload modulus of the soil [N/m^3] (:func:`reload_modulus`)
    """

    x: Any
    original_height: Any
    original_slope: Any
    current_height: Any
    current_slope: Any
    rut_ahead: Any = 0.0
    reload_modulus: Any = STIFF_RELOAD_MODULUS

    @classmethod
    def level(cls, height=0.0, k_unload=0.0):
        """Level virgin ground at ``height`` [m]."""
        return cls(x=0.0, original_height=height, original_slope=0.0, current_height=height,
                   current_slope=0.0, rut_ahead=0.0, reload_modulus=reload_modulus(k_unload))


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class ContactForces:
    """Soil forces on one wheel (or tire) and the contact it makes.

    Attributes
    ----------
    force_x, force_z : resultant soil force on the wheel in hull axes X (forward) and Z (up) [N]
        (Miszklevitz's F_X = F_Xsigma + F_Xtau and F_Z = F_Zsigma + F_Ztau, eqs. 22-23, 34-35)
    horizontal_force, vertical_force : the same resultant in inertial axes [N]
    shear_moment : M_tau, moment of the shear stresses about the axle, resisting the spin [N m]
    thrust : horizontal (inertial) component of the shear resultant alone [N]
    entry_angle : psi1 [rad] from the horizontal (the paper's gamma_1o + theta)
    exit_angle : psi2 [rad] from the horizontal (the paper's gamma_2 + theta)
    peak_pressure : sigma_max at the patch centre, capped at P' for a tire [Pa]
    centre_depth : z_m, depth of the patch centre below the original profile [m]
    sinkage : depth of the rim's lowest point below the original profile [m] (<= 0 above it)
    flat_zone : angular width psi1P - psi2P of a tire's flat zone [rad] (0 for a rigid wheel)
    """

    force_x: Any
    force_z: Any
    horizontal_force: Any
    vertical_force: Any
    shear_moment: Any
    thrust: Any
    entry_angle: Any
    exit_angle: Any
    peak_pressure: Any
    centre_depth: Any
    sinkage: Any
    flat_zone: Any


def _is_tire(gear) -> bool:
    return hasattr(gear, "inflation_pressure")


def _limit_pressure(gear):
    return gear.inflation_pressure + getattr(gear, "carcass_pressure", 0.0)


def parabola_normal_force(sigma_max, entry_angle, exit_angle, radius, width):
    """Closed-form resultant of the parabolic normal stress on a rigid wheel, eqs. 55-56 of [1]_.

    With sigma = A psi^2 + B psi + C (eq. 41, zero at both ends)::

        ∫ sigma cos psi = [sigma sin psi + (2 A psi + B) cos psi - 2 A sin psi],
        ∫ sigma sin psi = [-sigma cos psi + (2 A psi + B) sin psi + 2 A cos psi],

    between psi2 and psi1; the force on the wheel is -b r (∫ sigma cos, ∫ sigma sin).

    Parameters
    ----------
    sigma_max : peak stress [Pa]
    entry_angle : psi1 [rad] from the horizontal
    exit_angle : psi2 [rad] from the horizontal, < psi1
    radius : r [m]
    width : b [m]

    Returns
    -------
    (horizontal, vertical) : inertial components of the normal-stress force on the wheel [N]
    """
    p1, p2 = jnp.asarray(entry_angle), jnp.asarray(exit_angle)
    A = -4.0 * sigma_max / (p1 - p2) ** 2
    B = -A * (p1 + p2)

    def icos(p):
        return (2.0 * A * p + B) * jnp.cos(p) - 2.0 * A * jnp.sin(p)

    def isin(p):
        return (2.0 * A * p + B) * jnp.sin(p) + 2.0 * A * jnp.cos(p)

    return (-width * radius * (icos(p1) - icos(p2)), -width * radius * (isin(p1) - isin(p2)))


def _symmetric(rule: Rule) -> bool:
    """Static: the rule's nodes and weights are mirror images about 1/2 (Gauss-Legendre is)."""
    n, w = rule.nodes, rule.weights
    return all(abs(n[k] + n[-1 - k] - 1.0) < 1e-12 and abs(w[k] - w[-1 - k]) < 1e-12
               for k in range(len(n)))


def wheel_soil_forces(gear, soil, position, pitch, spin, velocity, terrain: LocalTerrain, *,
                      rule: Rule = VEHICLE_RULE, speed_eps: float = SPEED_EPS,
                      slip=None) -> ContactForces:
    """Soil forces on a wheel at any position over a local terrain (Miszklevitz 1973).

    Everything broadcasts: a batch of wheels, soils or terrains gives a batch of forces. Values
    and gradients are finite everywhere, including where the contact opens or closes.

    Parameters
    ----------
    gear : ``jaxterra.RigidWheel`` (radius r, width b [m]) or ``jaxterra.FlexibleTire`` (adds
        inflation and carcass pressure [Pa]); a tire gets the flat zone of eqs. (58)-(90)
    soil : :class:`jaxterra.Soil` at the wheel (c [Pa], phi [rad], k_c, k_phi, n, K [m])
    position : (x, z) of the axle in inertial axes [m]
    pitch : theta, hull pitch [rad] (nose up positive); only used to resolve into hull axes
    spin : omega, wheel spin rate [rad/s], clockwise (rolling forward) positive
    velocity : (v_x, v_z) of the axle in inertial axes [m/s]
    terrain : :class:`LocalTerrain` around the wheel
    rule : static quadrature rule on each piece of the patch
    speed_eps : v_eps [m/s] of the shear time base (static)
    slip : i [-] passed to slip-dependent laws; ``None``: from the kinematics,
        (omega r - v_x) / D with the time base D below (1 - V/(omega r) when driving)

    Returns
    -------
    :class:`ContactForces`
    """
    x, z = position
    r = gear.radius
    # Original profile: entry angle psi1 (eq. 42: the chord's slope is the local ground slope).
    tg = terrain.original_slope
    cg = jnp.cos(tg)
    zo = terrain.original_height + jnp.tan(tg) * (x - terrain.x)
    d_o = (z - zo) * cg
    a_o = entry_angle(r, r - d_o)
    psi1 = tg - 0.5 * math.pi + a_o
    # Current profile: actual exit angle psi2 (Fig. 13).
    tc = terrain.current_slope
    zc = terrain.current_height + jnp.tan(tc) * (x - terrain.x)
    d_c = (z - zc) * jnp.cos(tc)
    psi2 = tc - 0.5 * math.pi - entry_angle(r, r - d_c)
    return patch_forces(gear, soil, psi1, psi2, a_o, jnp.cos(psi1), jnp.sin(psi1), r - d_o,
                        r - d_c, cg, terrain.rut_ahead, terrain.reload_modulus, spin, velocity,
                        (jnp.cos(pitch), jnp.sin(pitch)), rule=rule, speed_eps=speed_eps,
                        slip=slip)


def patch_forces(gear, soil, psi1, psi2, a_o, c1, s1, sinkage, exit_penetration, cos_slope,
                 rut_ahead, k_u, spin, velocity, pitch_cs, *, rule: Rule = VEHICLE_RULE,
                 speed_eps: float = SPEED_EPS, slip=None) -> ContactForces:
    """The stresses and resultants of :func:`wheel_soil_forces` once the patch is located:
    entry and exit angles psi1, psi2 [rad], a_o = psi1 - theta_G + pi/2 [rad], c1, s1 = cos psi1,
    sin psi1, the rim's lowest point below the original chord (``sinkage``) and below the current
    line (``exit_penetration``) [m], cos theta_G, ``rut_ahead`` [m] and k_u [N/m^3] as in
    :class:`LocalTerrain`, and (cos, sin) of the pitch; the other arguments as for
    :func:`wheel_soil_forces`. Returns :class:`ContactForces`.
    """
    vx, vz = velocity
    r, b = gear.radius, gear.width
    h = jnp.maximum(psi1 - psi2, 0.0)
    psi0 = psi1 - 0.5 * h
    c0, s0 = cos_sin(psi0)
    # Peak stress at the patch centre (eqs. 44, 48), capped by elastic reloading of a rut:
    # z_m = r [sin(theta_G - psi0) - sin(theta_G - psi1)] = r [cos(a_o - h/2) - cos a_o].
    z_m = 2.0 * r * cos_sin(a_o - 0.25 * h)[1] * cos_sin(0.25 * h)[1]
    wr = spin * r
    speed = jnp.sqrt(vx * vx + vz * vz + speed_eps * speed_eps)
    D = jnp.maximum(jnp.abs(wr), speed)
    if slip is None:  # 1 - V/(omega r) driving, the skid form braking
        slip = jnp.clip((wr - vx) / D, -1.0, 1.0)
    virgin = soil.pressure_sinkage(soil, b, z_m, slip)
    penetration = jnp.maximum(jnp.maximum(exit_penetration, z_m - rut_ahead * cos_slope), 0.0)
    sigma_max = jnp.minimum(virgin, k_u * penetration)

    tire = _is_tire(gear)
    zero = jnp.zeros_like(sigma_max)
    if tire:
        p_lim = _limit_pressure(gear)
        over = sigma_max > p_lim
        ratio = jnp.where(over, p_lim / jnp.where(over, sigma_max, 1.0), 1.0)
        q = safe_sqrt(1.0 - ratio)  # half-width of the zone in units of (psi1 - psi0), eq. 65-66
        t_a, t_b = 0.5 * (1.0 - q), 0.5 * (1.0 + q)
        breaks = [(zero, t_a), (t_b, zero + 1.0)]
    else:
        breaks = [(zero, zero + 1.0)]
    symmetric = _symmetric(rule)
    nodes, weights = rule.node_array(sigma_max.dtype), rule.weight_array(sigma_max.dtype)

    def at(t):  # cos, sin of psi - psi0 at t (psi = psi1 - h t); j there (eq. 49)
        u = h * (0.5 - t)
        vers, xms = vers_xms(u)  # |u| <= pi / 2
        cu, su = 1.0 - vers, u - xms
        cos_p, sin_p = c0 * cu - s0 * su, s0 * cu + c0 * su
        j = r * (wr * t * h + vx * (cos_p - c1) + vz * (sin_p - s1)) / D
        return cu, su, j

    def body(k, acc):
        # node k of every piece, on the wheels' own shape: the per-wheel values above are
        # loop-invariant, computed once (on a trailing node axis XLA fused their whole
        # computation into each per-node kernel and repeated it at every node)
        terms = None
        for lo, hi in breaks:
            t, w = map_nodes(lo, hi - lo, nodes[k], weights[k])
            cu, su, j = at(t)
            shape = t * (1.0 - t) * 4.0  # sigma / sigma_max
            tau = soil.shear(soil, sigma_max * shape, j)
            wh = w * h  # weight in psi
            # integrals over psi of tau (cos, sin)(psi - psi0), tau, shape (cos, sin)(psi - psi0);
            # the sine moment of a symmetric shape vanishes
            piece = (wh * tau * cu, wh * tau * su, wh * tau, wh * shape * cu) \
                + (() if symmetric else (wh * shape * su,))
            terms = piece if terms is None else tuple(a + v for a, v in zip(terms, piece))
        if tire:  # the flat zone's shear under sigma = P' (below)
            tz, wz = map_nodes(t_a, t_b - t_a, nodes[k], weights[k])
            terms = terms + (wz * h * soil.shear(soil, p_lim, at(tz)[2]),)
        return terms if acc is None else tuple(a + v for a, v in zip(acc, terms))

    sums = sum_over_nodes(body, rule.size)
    tc_, ts_, t1, gc = sums[:4]
    gs = zero if symmetric else sums[4]
    tau_sin, tau_cos = s0 * tc_ + c0 * ts_, c0 * tc_ - s0 * ts_
    br = b * r
    fx = -br * (sigma_max * (c0 * gc - s0 * gs) + tau_sin)
    fz = br * (-sigma_max * (s0 * gc + c0 * gs) + tau_cos)
    thrust = -br * tau_sin
    moment = br * r * t1
    zone = zero
    if tire:
        # Flat zone (eqs. 67-69, 81-86): uniform P' on the chord; shear with sigma = P'.
        zone = q * h
        fn = 2.0 * br * p_lim * jnp.sin(0.5 * zone)
        integral = sums[-1]  # ∫ tau dpsi over the zone
        # 2 sin(zone/2) / zone, finite at zone = 0 (jnp.sinc is gradient-safe at 0).
        chord_ratio = jnp.sinc(zone / (2.0 * math.pi))
        ft = br * chord_ratio * integral
        fx = fx - fn * c0 - ft * s0
        fz = fz - fn * s0 + ft * c0
        thrust = thrust - ft * s0
        moment = moment + r * jnp.cos(0.5 * zone) * ft
        sigma_max = jnp.minimum(sigma_max, p_lim)

    ct, st = pitch_cs
    return ContactForces(force_x=fx * ct + fz * st, force_z=-fx * st + fz * ct,
                         horizontal_force=fx, vertical_force=fz, shear_moment=moment,
                         thrust=thrust, entry_angle=psi1, exit_angle=psi2,
                         peak_pressure=sigma_max, centre_depth=z_m, sinkage=sinkage,
                         flat_zone=zone)


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class Miszklevitz(ContactModel):
    """Miszklevitz's parabolic distribution on level ground, for :func:`jaxterra.steady_state`.

    A static (hashable) choice of model, never traced: ``steady_state(soil, gear, load, slip,
    distribution=Miszklevitz())``. The wheel rolls on level virgin soil; its exit angle is on the
    rut it leaves, which rebounds by Delta = k z0^n / k_u at the bottom (``Soil.k_unload``; 0
    means no rebound, see :func:`reload_modulus`), so with no rebound the patch ends at the
    lowest point of the rim, as the default Wong-Reece patch does.

    Parameters
    ----------
    rolling : bool, static. ``True`` (default): a rolling wheel, exit on its own rut, shear from
        the slip. ``False``: a wheel pressed into the soil at rest (not rolling): the patch is
        symmetric (exit on the original surface) and there is no shear; the slip is ignored.
        This is the state of a vehicle standing on soft soil.
    """

    rolling: bool = dataclasses.field(default=True, metadata=dict(static=True))

    def __post_init__(self) -> None:
        if not isinstance(self.rolling, bool):
            raise ValueError(f"Miszklevitz.rolling = {self.rolling!r} must be True or False")

    def contact(self, soil, gear, sinkage, slip, rule: Rule = VEHICLE_RULE) -> ContactForces:
        """The full :class:`ContactForces` at sinkage z0 [m] and slip i [-] on level ground."""
        r = gear.radius
        z0 = jnp.asarray(sinkage)
        slip = jnp.asarray(slip)
        k_u = reload_modulus(soil.k_unload)
        if self.rolling:
            rebound = soil.pressure_sinkage(soil, gear.width, z0, slip) / k_u
            current = jnp.minimum(-z0 + rebound, 0.0)
            # omega r = 1 m/s, V = (1 - i) omega r: eq. (50) for any sign of the slip.
            spin = 1.0 / r
            vx = 1.0 - slip
        else:
            current = jnp.zeros_like(z0)
            spin = 0.0 * z0
            vx = 0.0 * slip
        terrain = LocalTerrain(x=0.0, original_height=0.0, original_slope=0.0,
                               current_height=current, current_slope=0.0, rut_ahead=0.0,
                               reload_modulus=k_u)
        shape = jnp.broadcast_shapes(jnp.shape(z0), jnp.shape(slip))
        vx = jnp.broadcast_to(vx, shape)
        return wheel_soil_forces(gear, soil, (0.0, r - z0), 0.0, spin, (vx, jnp.zeros_like(vx)),
                                 terrain, rule=rule, speed_eps=0.0 if self.rolling else SPEED_EPS,
                                 slip=slip)

    def forces(self, soil, gear, sinkage, slip, rule: Rule = VEHICLE_RULE, *,
               previous_sinkage=None) -> WheelForces:
        """Soil forces on a wheel on level ground at a given sinkage and slip.

        Parameters
        ----------
        soil : :class:`jaxterra.Soil`
        gear : ``jaxterra.RigidWheel`` or ``jaxterra.FlexibleTire``
        sinkage : z0, depth of the (undeflected) rim's lowest point below the surface [m]
        slip : i [-], positive when driving (eq. 50)
        rule : static quadrature rule on each piece of the patch

        Returns
        -------
        :class:`jaxterra.forces.WheelForces`; angles from the downward vertical
        (theta = psi + pi/2: entry positive, exit <= 0 behind the axle)
        """
        if previous_sinkage is not None:
            raise ValueError("Miszklevitz.forces: previous_sinkage is not supported (the vehicle "
                             "keeps its ruts in jaxterra.vehicle.Terrain)")
        cf = self.contact(soil, gear, sinkage, slip, rule or VEHICLE_RULE)
        return WheelForces(
            vertical_force=cf.vertical_force,
            drawbar_pull=cf.horizontal_force,
            torque=cf.shear_moment,
            thrust=cf.thrust,
            entry_angle=cf.entry_angle + 0.5 * math.pi,
            exit_angle=cf.exit_angle + 0.5 * math.pi,
        )

    def vertical_force(self, soil, gear, sinkage, slip, rule: Rule = VEHICLE_RULE, **kwargs):
        """W [N] only."""
        return self.contact(soil, gear, sinkage, slip, rule or VEHICLE_RULE).vertical_force
