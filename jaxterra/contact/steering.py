"""A wheel in three dimensions: slip i and slip angle beta (steering, side slip).

After Ishigami, Miwa, Nagatani and Yoshida [1]_, on the patch, stresses and angles of
:mod:`jaxterra.contact.wong_reece` (angles theta from the downward vertical, positive forward).
The wheel's heading is x, its axle y; its centre moves at v_x = r omega (1 - i) along the
heading and v_y = v_x tan beta across it, so a point of the rim that entered the soil at
theta1 has been displaced, relative to the soil, by::

    j_x = r [(theta1 - theta) - (1 - i)(sin theta1 - sin theta)]                         (1)
    j_y = r (1 - i)(theta1 - theta) tan beta                                             (2)

Eq. (1) is the planar shear displacement, eq. (2) v_y times the time in contact,
(theta1 - theta) / omega. The soil's shear law acts on the resultant, along it (an isotropic soil)::

    j = sqrt(j_x^2 + j_y^2),  tau = soil.shear(soil, sigma, j),
    tau_x = tau j_x / j,  tau_y = tau j_y / j   (0 at j = 0)                             (3)

The normal stress sigma is the soil's pressure-sinkage law on the Wong-Reece patch, divided by
a side-slip sinkage factor (an addition to [1]_; S_y = ``side_sinkage``, 0 by default,
L_y = ``side_sinkage_limit``)::

    sigma = p(z(theta)) / (1 + S_y t_y),                                                 (4)
    t_y = |sin beta| / sqrt(cos^2 beta + 1 / L_y^2) = |v_y| / sqrt(v_x^2 + (|v| / L_y)^2)

A wheel sliding sideways sinks deeper at the same load, as the longitudinal slip-sinkage laws
(Lyasko, Ding) make it do with slip i; its flank then bulldozes deeper. t_y is the ratio of
lateral to longitudinal travel, ``|tan beta| = |v_y| / v_x``, where ``cos beta`` >> 1/L_y,
bounded by L_y at beta = +-pi/2 (the wheel sliding straight sideways, v_x = 0), smooth, and
even about +-pi/2 (sliding sideways a little forwards or a little backwards is the same state);
L_y -> infinity gives 1 + S_y ``|tan beta|``. The saturating form of t_y is empirical, S_y and
L_y are fitted to lateral tests.

The flank pushed into the soil (the side the wheel slides towards) meets the side bulldozing
resistance of [1]_ after Hegedus [2]_: a blade reaching a depth h below the surface resists
with, per unit length::

    R_b(h) = D1 (c h + D2 gamma h^2 / 2),                                                (5)
    D1 = cot X_c + tan(X_c + phi),  D2 = cot X_c + cot^2 X_c / cot phi,  X_c = pi/4 - phi/2,

gamma = ``Soil.unit_weight`` [N/m^3], multiplied by ``bulldozing_factor`` f_b (1: Hegedus'
form). [1]_ applies R_b(h(theta)) over the element (r - h cos theta) d theta of the contact
patch [theta2, theta1] whenever beta != 0. Here, two additions: (a) the flank is summed as
vertical strips x = r sin theta, dx = r cos theta d theta, over its whole buried chord
[-theta_f, theta_f], theta_f = min(theta1, pi/2): the soil beside the leading flank has never
been under the wheel (the wheel moves away from it), so it stands at the original surface
behind the axle too, not in the rut. A strip reaches from the rim, h = r (cos theta -
cos theta1), up to the surface, or, once the rim is buried past its axle (theta1 > pi/2), up
to the disc's top at h_t = max(0, -r (cos theta + cos theta1)), and resists with
R_b(h) - R_b(h_t) (the element of [1]_ turns negative past the axle). (b) R_b is mobilised by
the flank's lateral travel relative to the soil beside it::

    m = sign(beta) (1 - exp(-j_f / K_b)),   j_f = r (sin theta_f - sin theta) |tan beta|   (6)

the soil beside the strip at x came alongside the flank's front edge x_f = r sin theta_f a
forward travel x_f - x earlier, while the flank moved (x_f - x) tan beta into it
(K_b = ``bulldozing_modulus``; m is :func:`jaxterra.laws.shear.mobilised`, smooth and odd in
beta; K_b -> 0 gives the full R_b of [1]_, and m -> 1 as beta -> +-pi/2, the wheel ploughing
sideways, slowly near x_f when theta1 > pi/2: there j_f ~ (theta - pi/2)^2 tan beta). With
the rim integrals over [theta2, theta1] and the flank's over [-theta_f, theta_f]::

    F_x = r b ∫ (tau_x cos theta - sigma sin theta) d theta           (drawbar pull)     (7)
    F_z = r b ∫ (tau_x sin theta + sigma cos theta) d theta           (vertical force)
    T   = r^2 b ∫ tau_x d theta                                       (driving torque)
    F_y = r b ∫ tau_y d theta + F_b,                                  (lateral force)    (8)
    F_b = f_b ∫ m [R_b(h) - R_b(h_t)] r cos theta d theta
    M_z = -r [r b ∫ tau_y sin theta d theta
              + f_b ∫ m [R_b(h) - R_b(h_t)] r cos theta sin theta d theta]               (9)

F_y > 0 for beta > 0 (it opposes the side slip); M_z (9) is the moment about the vertical
through the axle, positive when it turns the heading toward the direction of travel (reduces
``|beta|``): a lateral force acting ahead of the axle (theta > 0) gives M_z < 0.

At beta = 0, j_y = 0 and (3) evaluates the shear law at j_x itself, so every planar force is
the Wong-Reece one (:func:`jaxterra.steady_state` with a concrete beta = 0 runs the planar
solve itself, bit for bit). The sinkage solve of a steered wheel extends to the wheel's
diameter, z0 <= 2r (theta1 up to pi): a wheel sliding sideways can carry its load with the rim
buried past its axle, the Wong-Reece stresses then acting on the rim above the axle too. As
1 - i = v_x / (r omega) and (1 - i) tan beta = v_y / (r omega), a wheel sliding straight
sideways at v_y / (r omega) = s_y is the limit beta -> pi/2 with i = 1 - s_y cot beta (beta
itself stays inside (-pi/2, pi/2); every force is continuous in that limit). For a flexible
tire (1)-(2) hold on the flat zone too (the tread moves at the rim speed) and the flank depth
is capped at the flat zone's. A second pass on a rut is not supported with a slip angle.

References
----------
.. [1] Ishigami, G., Miwa, A., Nagatani, K. and Yoshida, K. (2007). Terramechanics-based model
       for steering maneuver of planetary exploration rovers on loose deformable terrain.
       J. Field Robotics 24(3), 233-250.
.. [2] Hegedus, E. (1960). A simplified method for the determination of bulldozing
       resistance. Land Locomotion Research Laboratory, US Army Tank-Automotive Command,
       Report 61 (the form of eq. 5 as quoted and used by [1]_).
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import Range, check_fields, check_range, in_domain, is_concrete
from .._pytree import pytree_dataclass
from ..forces import WheelForces
from ..laws.shear import mobilised
from ..quadrature import DEFAULT_PATCH_RULE, Rule, gauss_legendre, graded, map_nodes, sum_over_nodes
from . import wong_reece as _wr
from .base import ContactModel
from .geometry import vers_xms

__all__ = ["Steering", "SteeredForces", "STEERING_DOMAIN", "LATERAL_FIELDS",
           "hegedus_coefficients", "bulldozing_resistance", "steered_forces", "steered_model"]

#: the fields a steered wheel adds to :class:`jaxterra.forces.WheelForces` (and to
#: :class:`jaxterra.OperatingPoint`)
LATERAL_FIELDS = ("lateral_force", "aligning_moment")


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class SteeredForces(WheelForces):
    """:class:`jaxterra.forces.WheelForces` and the lateral resultants of a steered wheel.

    Attributes
    ----------
    lateral_force : F_y [N]
        the soil force along the axle, positive against the side slip (beta > 0)
    aligning_moment : M_z [N m]
        the moment about the vertical through the axle, positive when it reduces ``|beta|``
    """

    lateral_force: Any = 0.0
    aligning_moment: Any = 0.0


def hegedus_coefficients(phi):
    """Hegedus' bulldozing coefficients (D1, D2) [-] at the friction angle phi [rad] (eq. 5):
    D1 = cot X_c + tan(X_c + phi), D2 = cot X_c + cot^2 X_c / cot phi, X_c = pi/4 - phi/2."""
    xc = 0.25 * math.pi - 0.5 * phi
    cot_xc = 1.0 / jnp.tan(xc)
    d1 = cot_xc + jnp.tan(xc + phi)
    d2 = cot_xc + cot_xc * cot_xc * jnp.tan(phi)
    return d1, d2


def bulldozing_resistance(soil, depth):
    """R_b = D1 (c h + D2 gamma h^2 / 2) [N/m] of a blade of depth h [m] (eq. 5),
    c [Pa], phi and gamma = ``soil.unit_weight`` [N/m^3] of the soil."""
    d1, d2 = hegedus_coefficients(soil.phi)
    h = jnp.maximum(depth, 0.0)
    return d1 * (soil.c * h + 0.5 * d2 * soil.unit_weight * h * h)


#: documented domains of the steering model's own parameters
STEERING_DOMAIN = {
    "slip_angle": Range(lo=-0.5 * math.pi, hi=0.5 * math.pi, lo_open=True, hi_open=True,
                        unit="[rad]"),
    "bulldozing_factor": Range(lo=0.0, unit="[-]"),
    "bulldozing_modulus": Range(lo=0.0, lo_open=True, unit="[m]"),
    "side_sinkage": Range(lo=0.0, unit="[-]"),
    "side_sinkage_limit": Range(lo=0.0, lo_open=True, unit="[-]"),
}


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class Steering(ContactModel):
    """Ishigami et al.'s steered wheel on the Wong-Reece patch (see the module docstring).

    :func:`jaxterra.steady_state` builds one from ``slip_angle=``; it is also a contact model
    of its own (``distribution=Steering(slip_angle=...)``). Array fields are traced: they vmap,
    differentiate and are fitted by name (``"distribution.bulldozing_factor"``).

    Parameters
    ----------
    slip_angle : beta [rad], in (-pi/2, pi/2): angle from the wheel's heading to its velocity
    planar : the :class:`jaxterra.contact.WongReece` patch (c1, c2, c3, c4, exit_angle)
    bulldozing_factor : multiplier of Hegedus' R_b [-] (1 by default; 0 switches it off)
    bulldozing_modulus : K_b [m], the flank's lateral travel j_f that mobilises 1 - 1/e of
        R_b (eq. 6; default 5 mm)
    side_sinkage : S_y [-], >= 0: sigma = p(z) / (1 + S_y t_y) (eq. 4; default 0)
    side_sinkage_limit : L_y [-], > 0: the bound of t_y, its value at beta = +-pi/2 (eq. 4;
        default 10, t_y within 2 % of ``|tan beta|`` up to 60 deg)
    """

    slip_angle: Any = 0.0
    planar: Any = _wr.WongReece()
    bulldozing_factor: Any = 1.0
    bulldozing_modulus: Any = 0.005
    side_sinkage: Any = 0.0
    side_sinkage_limit: Any = 10.0

    def __post_init__(self) -> None:
        if not isinstance(self.planar, _wr.WongReece):
            raise ValueError(f"Steering.planar = {type(self.planar).__name__} must be a "
                             "jaxterra.contact.WongReece")
        check_fields("Steering", self, STEERING_DOMAIN)

    def valid(self):
        """Traced: the patch's coefficients and beta, the bulldozing factor and K_b in range."""
        return self.planar.valid() & in_domain(self, STEERING_DOMAIN)

    def forces(self, soil, gear, sinkage, slip, rule: Rule = DEFAULT_PATCH_RULE, *,
               previous_sinkage=None) -> SteeredForces:
        """Soil forces at sinkage z0 [m], slip i [-] and ``self.slip_angle`` (module docstring).

        Returns
        -------
        :class:`SteeredForces` (vertical_force F_z, drawbar_pull F_x, torque T, thrust,
        lateral_force F_y, aligning_moment M_z)
        """
        if previous_sinkage is not None:
            raise ValueError("Steering.forces: previous_sinkage (a second pass on a rut) is not "
                             "supported with a slip angle; use WongReece")
        return steered_forces(self, soil, gear, sinkage, slip, rule)

    def vertical_force(self, soil, gear, sinkage, slip, rule: Rule = DEFAULT_PATCH_RULE,
                       **kwargs):
        """F_z [N] only (what the sinkage solve evaluates)."""
        return steered_forces(self, soil, gear, sinkage, slip, rule, need_all=False)

    @property
    def has_side_sinkage(self) -> bool:
        """Static: False where S_y is a concrete 0 (eq. 4 is then skipped)."""
        return not (isinstance(self.side_sinkage, (int, float)) and self.side_sinkage == 0)

    def start_factor(self, soil):
        """The sinkage solve's start over Bekker's planar one: the side-slip divisor of eq. 4
        carried to z ~ (W / k)^(1/(n + 1/2)) (1 where S_y = 0)."""
        d = _divisor(self)
        return 1.0 if d is None else d ** (1.0 / (soil.n + 0.5))

    def rut_depth(self, soil, gear, sinkage, slip=0.0):
        """Depth of the rut left behind [m] (that of the planar patch)."""
        return self.planar.rut_depth(soil, gear, sinkage, slip)


def _split_shear(soil, sigma, jx, jy):
    """tau_x, tau_y = tau(j) j_x / j, tau(j) j_y / j with j = sqrt(j_x^2 + j_y^2) [Pa].

    The law is evaluated at the resultant carrying the sign of j_x, j_s = sign(j_x) j (the law
    being odd, tau(j_s) = sign(j_x) tau(j)); where j_y = 0, j_s is j_x itself, so tau_x is the
    planar stress bit for bit. j = 0 gives 0 with finite gradients."""
    j2 = jx * jx + jy * jy
    pos = j2 > 0
    sign = jnp.where(jx < 0, -1.0, 1.0)
    j = jnp.where(jy == 0, jnp.abs(jx), jnp.sqrt(jnp.where(pos, j2, 1.0)))
    j_signed = jnp.where(jy == 0, jx, sign * jnp.where(pos, j, 0.0))
    tau_s = soil.shear(soil, sigma, j_signed)
    j_safe = jnp.where(pos, j, 1.0)
    return tau_s * (jnp.abs(jx) / j_safe), tau_s * (sign * jy / j_safe)


def _flank_depth(p, vers_theta):
    """h(theta) = r (cos theta - cos theta1) [m], capped on a tire at its flat zone's depth."""
    h = p.radius * (p.vers1 - vers_theta)
    if p.flat_front is not None:
        h = jnp.minimum(h, p.radius * (p.vers1 - vers_xms(p.flat_front)[0]))
    return jnp.maximum(h, 0.0)


#: the rule on each piece [-theta_f, -theta_t], [-theta_t, 0], [0, theta_t], [theta_t, theta_f]
#: of the flank's chord (eqs. 6, 8, 9): graded nodes resolve the mobilisation's rise, over a
#: travel K_b, behind the front edge theta_f (against quad on 30 random cases to 85 deg and
#: z0 = 1.3 r, worst F_y error 6e-6 of the load; 3e-5 with 10 nodes)
_FLANK_RULE = graded(gauss_legendre(12))


def _flank_sums(model: Steering, soil, p, tan_beta):
    """(F_b, ∫ f_b m [R_b(h) - R_b(h_t)] r cos theta sin theta d theta) over the leading flank's
    chord [-theta_f, theta_f] [N, N] (eqs. 5-6, 8-9). One loop over the rule's nodes whose
    body holds that node of the four pieces for every point (as
    :func:`jaxterra.contact.wong_reece.node_sums`)."""
    theta_f = jnp.minimum(p.theta1, 0.5 * math.pi)
    theta_t = jnp.minimum(math.pi - p.theta1, theta_f)  # the disc's top meets the surface
    front = jnp.sin(theta_f)  # x_f / r
    zero = jnp.zeros_like(theta_f)
    pieces = list(zip((-theta_f, -theta_t, zero, theta_t), (-theta_t, zero, theta_t, theta_f)))
    nodes = jnp.asarray(np.asarray(_FLANK_RULE.nodes), theta_f.dtype)
    weights = jnp.asarray(np.asarray(_FLANK_RULE.weights), theta_f.dtype)
    travel = p.radius * tan_beta * (1.0 / model.bulldozing_modulus)  # (x_f - x) / r -> j_f / K_b

    def body(k, acc):
        for lo, hi in pieces:  # the k-th node of every piece
            x, w = map_nodes(lo, hi - lo, nodes[k], weights[k])
            vx, mx = vers_xms(x)
            cx, sx = 1.0 - vx, x - mx
            h = _flank_depth(p, vx)  # the strip's bottom, the rim, below the surface
            h_top = jnp.maximum(p.radius * (p.vers1 + vx - 2.0), 0.0)  # its top, if buried
            m = mobilised((front - sx) * travel)
            f = w * (m * (bulldozing_resistance(soil, h) - bulldozing_resistance(soil, h_top))
                     * p.radius * cx)
            acc = (f, f * sx) if acc is None else (acc[0] + f, acc[1] + f * sx)
        return acc

    fy, my = sum_over_nodes(body, _FLANK_RULE.size)
    return model.bulldozing_factor * fy, model.bulldozing_factor * my


def _divisor(model: Steering):
    """1 + S_y t_y of eq. 4, or None where S_y is a concrete 0."""
    if not model.has_side_sinkage:
        return None
    beta = jnp.asarray(model.slip_angle)
    cos_b, lim = jnp.cos(beta), model.side_sinkage_limit
    return 1.0 + model.side_sinkage * jnp.abs(jnp.sin(beta)) / jnp.sqrt(
        cos_b * cos_b + 1.0 / (lim * lim))


def steered_forces(model: Steering, soil, gear, sinkage, slip, rule: Rule = DEFAULT_PATCH_RULE,
                   need_all: bool = True):
    """:class:`SteeredForces` at sinkage z0 [m], slip i [-] and ``model.slip_angle`` (eqs. in
    the module docstring); with ``need_all=False`` only F_z [N]."""
    dist = model.planar
    p = _wr._make_patch(dist, soil, gear, sinkage, slip)
    beta = jnp.asarray(model.slip_angle)
    tan_beta = jnp.tan(beta)
    divisor = _divisor(model)
    squeeze = divisor is not None
    # a product at every node, not a division: with the division, XLA compiled a step of the
    # sinkage solve with one more loop, 1.4 times as long at S_y > 0 (10,000 points, one core)
    inv_divisor = 1.0 / divisor if squeeze else None
    lat = (1.0 - p.slip) * tan_beta  # v_y / (r omega) = (1 - i) tan beta

    def terms(p, x, w, v_eq, vx, mx):
        sigma, jx = _wr._normal_and_displacement(p, x, v_eq, mx)
        if squeeze:
            sigma = sigma * inv_divisor
        jy = p.radius * lat * (p.theta1 - x)
        tau_x, tau_y = _split_shear(soil, sigma, jx, jy)
        cx, sx_rim = 1.0 - vx, x - mx
        sx = _wr.tread_sine(p, x, sx_rim)  # a tire's flat zone is horizontal
        W = w * (sigma * cx + tau_x * sx)
        if not need_all:
            return (W,)
        side = w * tau_y  # lateral shear per radian of patch [Pa/rad]
        return (W, w * (tau_x * cx - sigma * sx), w * tau_x, w * tau_x * cx, side,
                side * sx_rim)  # the aligning moment's arm: the rim point's position

    rb = p.radius * p.width
    sums = _wr.node_sums(p, rule, dist.split_reversal, terms)
    if not need_all:
        return rb * sums[0]
    W, DP, T, H, Fy, My = sums
    flank_y, flank_m = _flank_sums(model, soil, p, tan_beta)
    shape = jnp.shape(p.theta1)
    return SteeredForces(vertical_force=rb * W, drawbar_pull=rb * DP, torque=rb * p.radius * T,
                         thrust=rb * H, entry_angle=p.theta1,
                         exit_angle=jnp.broadcast_to(p.theta2, shape),
                         lateral_force=rb * Fy + flank_y,
                         aligning_moment=-p.radius * (rb * My + flank_m))


def steered_model(owner: str, model, slip, slip_angle, previous_sinkage=None, *,
                  planar_at_zero: bool = True):
    """(contact model, slip) of a solve at ``slip_angle`` beta [rad] (used by
    :func:`jaxterra.steady_state`).

    ``None``: ``model`` and ``slip`` unchanged. Otherwise a :class:`Steering` on the patch of
    ``model`` (a :class:`WongReece`, or a ``Steering`` whose slip angle is replaced), with
    ``slip`` broadcast against beta and the model's array parameters (the solve's batch
    shape). With ``planar_at_zero``, a concrete beta that is 0 everywhere gives the planar
    model itself (the planar solve bit for bit). ``ValueError`` for a concrete
    ``|beta|`` >= pi/2, a track, a second pass on a rut or another contact model.
    """
    if slip_angle is None:
        return model, slip
    check_range(owner, "slip_angle", slip_angle, lo=-0.5 * math.pi, hi=0.5 * math.pi,
                lo_open=True, hi_open=True, unit="[rad]")
    name = type(model).__name__
    if getattr(model, "closed_form", False) or not isinstance(model, (Steering, _wr.WongReece)):
        raise ValueError(f"{owner}: slip_angle needs a WongReece or Steering distribution (a "
                         f"wheel or tire); got {name}")
    if previous_sinkage is not None:
        raise ValueError(f"{owner}: slip_angle with previous_sinkage (a second pass on a rut) "
                         "is not supported")
    if not isinstance(slip_angle, jax.core.Tracer):
        slip_angle = jnp.asarray(slip_angle, dtype=jnp.result_type(float))
    planar = model.planar if isinstance(model, Steering) else model
    if planar_at_zero and is_concrete(slip_angle) and not np.any(np.asarray(slip_angle)):
        model = planar
        leaves = [slip_angle]
    else:
        model = (dataclasses.replace(model, slip_angle=slip_angle)
                 if isinstance(model, Steering) else Steering(slip_angle=slip_angle,
                                                              planar=model))
        leaves = jax.tree_util.tree_leaves(model)
    shape = jnp.broadcast_shapes(jnp.shape(slip), *[jnp.shape(x) for x in leaves])
    if shape != jnp.shape(slip):
        slip = jnp.broadcast_to(slip, shape)
    return model, slip

