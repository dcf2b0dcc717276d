"""Steady-state operating points of a wheel or tire on level soil, and performance curves.

:func:`steady_state` solves the sinkage equilibrium W(z0) = load for the sinkage z0 and returns an
:class:`jaxterra.OperatingPoint`. The solve is a fixed number of safeguarded quasi-Newton steps
on g(u) = log W - log load with u = log(z0 - z_f) (z_f = 0 on virgin soil, the rut floor on a
second pass): a fixed trip count vmaps with no data-dependent control flow; in log z the
iteration cannot fall to z0 <= 0 where the force and its slope vanish; and log W is nearly
linear in log z (W ~ z0^(n + 1/2) for Bekker's rigid wheel), so the secant slope from the last
two iterates (``method="secant"``, the default, one force evaluation per step) reaches the
float32 floor in 3-4 steps from the start below (:data:`DEFAULT_NEWTON_STEPS` = 4, measured on
random soils, loads and slips from -0.3 to 0.8; a point that is not converged says so in its
status). ``method="newton"`` takes the slope by forward-mode
differentiation instead (about twice the cost per step). Each step keeps a bracket
[u_lo, u_hi] (g < 0 at u_lo, > 0 at u_hi) and bisects when a step leaves it.

The start is Bekker's sinkage of a rigid wheel [1]_,

    z0 = [3 W / ((3 - n)(k_c + b k_phi) sqrt(D))]^(2/(2n + 1)),  D = 2 r,

scaled by a fitted factor of n and slip (about 1.3: the Wong-Reece [2]_ stress peak lies ahead
of the bottom, so it carries less than Bekker's distribution at the same sinkage).

Derivatives follow the implicit function theorem (a ``jax.custom_jvp`` on the solve and the
forces at its root): the iteration itself is never differentiated; at the solution
dz0 = -(dW/dp . dp - d load) / W_z and dF = dF/dp . dp + dF/dz dz0, from a forward-mode pass
along z nested in one along the parameters' tangents, for every soil and gear parameter (and
the load, slip and previous rut). Under differentiation the solve takes one secant step fewer
and ends with Newton's step on that W_z, every force to first order: the soil gradient of the
default costs about 10 % less. Its derivatives are those at the iterate before that step: on
random soils, loads and slips, within 1.1e-6 of each parameter's largest derivative at all but
7 of 3,997 converged points, at most 6.2e-5 (2 points, slip 0.73-0.76), against 1.1e-6 with
the forward's steps, which one more ``newton_steps`` restores.

Status codes (:mod:`jaxterra.status`): CONVERGED when ``|W - load|`` <= rtol load; OUT_OF_CONTACT
for a traced load <= 0 (zero forces); NOT_CONVERGED when the load cannot be carried with the
rim sunk less than its radius (at a slip angle, its diameter) below the surface it enters (the
wheel is buried) or the steps ran out; INVALID for traced non-finite input or a slip outside
[-1, 1]. Every field is finite: a field that is not is returned as 0 (every field, where the
sinkage or the vertical force is not), and the point's status is not CONVERGED.

Multi-pass: ``previous_sinkage=z_u`` runs the wheel on the rut left by a previous pass whose
maximum sinkage was z_u (Wong's unloading/reloading law with ``Soil.k_unload``; see
:mod:`jaxterra.wheel`); the returned sinkage is measured from the original surface.

References
----------
.. [1] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems, Univ. of Michigan Press;
       Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., eq. (2.52).
.. [2] Wong, J. Y. and Reece, A. R. (1967). J. Terramechanics 4(1), 81-98.
"""

from __future__ import annotations

import dataclasses
import functools

import jax
import jax.numpy as jnp
import numpy as np

from . import status as _status
from ._checks import check_range
from ._math import safe_div, safe_pow
from ._newton import Trail, newton_finish
from ._pytree import all_finite, leaves_shape
from ._pytree import combine_arrays as _combine
from ._pytree import partition_arrays as _partition
from ._xla import SmallCallsFast, points
from .contact import ContactModel, default_model
from .contact.base import check_inputs, inputs_valid, tractive_efficiency
from .contact.steering import LATERAL_FIELDS, Steering, steered_model
from .contact.wong_reece import rut_floor
from .gear import FlexibleTire
from .operating_point import OperatingPoint
from .quadrature import DEFAULT_PATCH_RULE, Rule

__all__ = ["steady_state", "performance_curve", "DEFAULT_NEWTON_STEPS", "bekker_wheel_sinkage",
           "tractive_efficiency", "DEFAULT_ROBUST_STEPS", "DEFAULT_STEERED_STEPS"]

#: Steps of the sinkage solve for a rigid wheel on virgin soil (each one evaluation of the
#: vertical force): on the distribution of ``benchmarks/steady_state.py`` (float32) 4 reach the
#: float32 floor (max abs(dDP)/W 8e-7 against a converged float64 solve; 3 leave 1.8e-5).
DEFAULT_NEWTON_STEPS = 4
#: Steps where Bekker's rigid-wheel start lies farther from the root: a flexible tire (its flat
#: zone) and a rut (``previous_sinkage``; 4 steps leave a relative torque error of 1.4e-4, 6
#: below 1e-11).
DEFAULT_ROBUST_STEPS = 8
#: Steps at a slip angle with side-slip sinkage S_y > 0 (3,000 random points to 89.9 deg, S_y 0.75
#: and 1.5: 8 converge all, max abs(dDP)/W 4e-6, 8e-6; 6 leave 2 unconverged). S_y a concrete 0:
#: 5 (max abs(dDP)/W 9.9e-7, abs(dF_y)/W 4.8e-6, as 8 give).
DEFAULT_STEERED_STEPS = 8
#: Relative residual |W - load| / load under which a point counts as converged.
DEFAULT_RTOL = 1e-4


def _start_scale(n, slip):
    """Wong-Reece / Bekker sinkage ratio, a least-squares fit over random soils and wheels.

    log(z_WR / z_Bekker) ~ 0.28 - 0.055 n + 0.007 i + 0.287 i^2 + 0.109 n i (residual 3 %, at
    most 20 %, for n 0.5-1.3, slip -0.3-0.8); only the start of the iteration depends on it.
    """
    return jnp.exp(0.28 - 0.055 * n + 0.007 * slip + 0.287 * slip * slip + 0.109 * n * slip)


def bekker_wheel_sinkage(soil, gear, load):
    """Bekker's rigid-wheel sinkage z0 = [3W / ((3 - n)(k_c + b k_phi) sqrt(D))]^(2/(2n+1)) [m].

    Eq. (2.52) of Wong (2008); valid for n < 3 (the factor 3 - n is kept >= 0.5 beyond).

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    gear : RigidWheel or FlexibleTire (radius r [m], width b [m])
    load : W [N]
    """
    kb = soil.k_c + gear.width * soil.k_phi
    d = 2.0 * gear.radius
    base = safe_div(3.0 * load, jnp.maximum(3.0 - soil.n, 0.5) * kb * jnp.sqrt(d))
    return safe_pow(base, 2.0 / (2.0 * soil.n + 1.0))


def _vertical_force_fn(distribution, soil, gear, slip, rule, previous_sinkage):
    vf = getattr(distribution, "vertical_force", None)
    kw = {} if previous_sinkage is None else {"previous_sinkage": previous_sinkage}
    if vf is not None:
        return lambda z: vf(soil, gear, z, slip, rule, **kw)
    return lambda z: distribution.forces(soil, gear, z, slip, rule, **kw).vertical_force


def _log_force_gap(force, floor, log_load, load):
    """g(u) = log W(z_f + e^u) - log(load) (W <= 0 counts as far below the load)."""
    def g(u):
        w = force(floor + jnp.exp(u))
        return jnp.log(jnp.maximum(w, 1e-30 * load)) - log_load
    return g


def _iterate(soil, gear, load, slip, previous_sinkage, distribution, rule, steps, method):
    """z* by ``steps`` safeguarded quasi-Newton (secant) or Newton steps on u = log(z0 - z_f).

    The iteration solves g(u) = log W - log load = 0, nearly linear in u (W ~ z0^(n + 1/2) for
    Bekker's rigid wheel), starting from Bekker's sinkage with slope n + 1/2. A bracket
    [lo, hi] is kept from the signs of g; a step that leaves it is replaced by bisection.
    """
    shape = leaves_shape(soil, gear, load, slip, previous_sinkage)
    dtype = jnp.result_type(*jax.tree_util.tree_leaves((soil, gear, load, slip)), float)
    floor = 0.0 if previous_sinkage is None else rut_floor(soil, gear, previous_sinkage)
    force = _vertical_force_fn(distribution, soil, gear, slip, rule, previous_sinkage)
    g = _log_force_gap(force, floor, jnp.log(load), load)
    radius = gear.radius

    depth = 2.0 * radius if isinstance(distribution, Steering) else radius  # the bracket's top
    z_start = _start_scale(soil.n, slip) * bekker_wheel_sinkage(soil, gear, load)
    factor = getattr(distribution, "start_factor", None)  # a model that softens the soil
    z_start = z_start * (1.0 if factor is None else factor(soil))
    z_start = jnp.clip(z_start, 1e-6 * radius, 0.9 * depth)

    def full(x):
        return jnp.broadcast_to(jnp.asarray(x, dtype), shape)

    u0 = full(jnp.log(z_start))
    lo0 = full(jnp.log(1e-10 * radius))
    hi0 = full(jnp.log(depth))
    slope0 = full(jnp.clip(soil.n + 0.5, 0.5, 3.0))

    def body(_, carry):
        u_prev, g_prev, u, slope, lo, hi = carry
        if method == "newton":
            gu, slope_new = jax.jvp(g, (u,), (jnp.ones_like(u),))
            du_ok = jnp.isfinite(slope_new) & (slope_new > 0)
        else:
            gu = g(u)
            du = u - u_prev
            du_ok = jnp.abs(du) > 1e-5
            slope_new = safe_div(gu - g_prev, du)
            du_ok = du_ok & jnp.isfinite(slope_new) & (slope_new > 0)
        slope = jnp.where(du_ok, jnp.clip(slope_new, 0.05, 20.0), slope)
        above = gu > 0
        hi = jnp.where(above, jnp.minimum(u, hi), hi)
        lo = jnp.where(above, lo, jnp.maximum(u, lo))
        un = u - gu / slope
        inside = (un >= lo) & (un <= hi) & jnp.isfinite(un)
        un = jnp.where(inside, un, 0.5 * (lo + hi))
        un = jnp.where(gu == 0, u, un)
        return u, gu, un, slope, lo, hi

    carry = (u0, jnp.zeros_like(u0), u0, slope0, lo0, hi0)
    u_prev, g_prev, u, _, lo, hi = jax.lax.fori_loop(0, steps, body, carry)
    trail = Trail(floor, floor + jnp.exp(u_prev), load * jnp.exp(g_prev), u_prev != u,
                   floor + jnp.exp(lo), floor + jnp.exp(hi))
    return floor + jnp.exp(u), hi - lo, trail


def _forces_fn(static, rule, previous_sinkage):
    kw = {} if previous_sinkage is None else {"previous_sinkage": previous_sinkage}

    def forces(z, soil, gear, slip, dynamic):
        out = _combine(dynamic, static).forces(soil, gear, z, slip, rule, **kw)
        # every field is tied to z (0 z added): a field that does not vary with the sinkage,
        # such as a fixed exit angle, then has a primal batched like its tangent under vmap
        zero = 0.0 * z
        return jax.tree_util.tree_map(lambda v: v + zero, out)
    return forces


@functools.partial(jax.custom_jvp, nondiff_argnums=(6, 7, 8, 9))
def _equilibrium(soil, gear, load, slip, previous_sinkage, dynamic, static, rule, steps, method):
    """(z*, bracket width, forces at z*): the sinkage with W(z*) = load and the soil forces
    there; derivatives by the implicit function theorem (below)."""
    z, width, _ = _iterate(soil, gear, load, slip, previous_sinkage, _combine(dynamic, static),
                           rule, steps, method)
    forces = _forces_fn(static, rule, previous_sinkage)(z, soil, gear, slip, dynamic)
    return z, width, forces, jnp.abs(forces.vertical_force - load)


@_equilibrium.defjvp
def _equilibrium_jvp(static, rule, steps, method, primals, tangents):
    """Implicit derivatives at the root: with F(z, p) the forces and W their vertical part,
    dz* = -(dW/dp . dp - d load) / W_z and dF = dF/dp . dp + F_z dz*, from a pass along z nested
    in one along the parameters' tangents (one node loop whose primal is (F, F_z); one loop per
    pass cost 0.13 forward passes more). The iteration is never differentiated: it takes one
    step fewer than the forward's and ends with Newton's step on this W_z (:mod:`._newton`)."""
    soil, gear, load, slip, prev, dynamic = primals
    d_soil, d_gear, d_load, d_slip, d_prev, d_dynamic = tangents
    z, width, trail = _iterate(soil, gear, load, slip, prev, _combine(dynamic, static), rule,
                               max(steps - 1, 1), method)

    def with_slope(s, g, sl, d, pv):  # (F, dF/dz) at z
        return jax.jvp(lambda z_: _forces_fn(static, rule, pv)(z_, s, g, sl, d), (z,),
                       (jnp.ones_like(z),))
    (forces, f_z), (f_p, _) = jax.jvp(with_slope, (soil, gear, slip, dynamic, prev),
                                      (d_soil, d_gear, d_slip, d_dynamic, d_prev))
    w_z = f_z.vertical_force
    ok = w_z > 0
    z_dot = jnp.where(ok, -(f_p.vertical_force - d_load) / jnp.where(ok, w_z, 1.0), 0.0)
    f_dot = jax.tree_util.tree_map(lambda a, b: a + b * z_dot, f_p, f_z)
    z_new, forces, resid = newton_finish(z, forces, f_z, load, trail)
    return (z_new, width, forces, resid), (z_dot, jnp.zeros_like(width), f_dot,
                                           jnp.zeros_like(resid))


def _status_code(valid, in_contact, finite, converged, buried, bracket_width, dtype):
    """The status of each point (:mod:`jaxterra.status`), most specific reason first."""
    precise = bracket_width <= 64.0 * jnp.finfo(dtype).eps  # root bracketed to the precision
    code = jnp.where(buried, _status.BURIED,
                     jnp.where(precise, _status.PRECISION_LIMIT, _status.NOT_CONVERGED))
    code = jnp.where(converged & finite, _status.CONVERGED, code)
    code = jnp.where(in_contact, code, _status.OUT_OF_CONTACT)
    return jnp.where(valid, code, _status.INVALID)


def _solve(soil, gear, load, slip, previous_sinkage, rtol, dynamic, static, rule, newton_steps,
           method="secant", slope=None):
    """The traced steady-state computation (no validation)."""
    distribution = _combine(dynamic, static)
    shape = leaves_shape(soil, gear, load, slip, previous_sinkage, slope)
    dtype = jnp.result_type(*jax.tree_util.tree_leaves((soil, gear, load, slip)), float)
    load = jnp.asarray(load, dtype)
    slip = jnp.asarray(slip, dtype)
    valid = (all_finite(soil, gear, load, slip, previous_sinkage, dynamic, slope)
             & (slip >= -1) & (slip <= 1) & inputs_valid(soil, gear, distribution))
    normal = load
    if slope is not None:  # the soil carries W cos(alpha); W sin(alpha) is the grade resistance
        valid = valid & (jnp.abs(slope) < 0.5 * jnp.pi)
        normal = load * jnp.cos(slope)
    in_contact = normal > 0
    load_s = jnp.where(valid & in_contact, normal, 1.0)
    slip_s = jnp.where(valid, slip, 0.0)

    z, width, forces, resid = _equilibrium(soil, gear, load_s, slip_s, previous_sinkage,
                                           dynamic, static, rule, newton_steps, method)
    converged = resid <= rtol * load_s
    floor = 0.0 if previous_sinkage is None else rut_floor(soil, gear, previous_sinkage)
    buried = (forces.vertical_force < load_s) & (z - floor >= 0.98 * gear.radius)
    if isinstance(distribution, ContactModel):
        sinkage = distribution.rut_depth(soil, gear, z, slip_s)
    else:
        rut = getattr(distribution, "rut_depth", None)
        sinkage = rut(soil, gear, z) if rut is not None else z

    dp, torque, thrust = forces.drawbar_pull, forces.torque, forces.thrust
    net = dp if slope is None else dp - load * jnp.sin(slope)
    fields = dict(
        sinkage=sinkage, entry_angle=forces.entry_angle, exit_angle=forces.exit_angle,
        vertical_force=forces.vertical_force, drawbar_pull=net, torque=torque, thrust=thrust,
        motion_resistance=thrust - dp,
        tractive_efficiency=tractive_efficiency(net, torque, slip_s, gear.radius),
    )
    fields.update({k: getattr(forces, k) for k in LATERAL_FIELDS if hasattr(forces, k)})
    finite = {k: jnp.isfinite(v) for k, v in fields.items()}
    every = functools.reduce(jnp.logical_and, finite.values(), jnp.ones(shape, bool))
    code = _status_code(valid, in_contact, every, converged, buried, width, dtype)
    # Where the solve failed (sinkage or vertical force not finite) every field is zero; any
    # other field that is not finite is zeroed alone; the status flags both. Each field's mask
    # stays free of the others, so a program that reads one field (a drawbar-pull fit and its
    # gradient) does not compute the rest: with one mask over every field a soil gradient of
    # drawbar pull also integrated torque and thrust (measured at 1e5 points: 5-8 % of it).
    solved = valid & in_contact & finite["sinkage"] & finite["vertical_force"]
    out = {k: jnp.broadcast_to(jnp.where(solved & finite[k], v, 0.0), shape).astype(dtype)
           for k, v in fields.items()}
    for k in LATERAL_FIELDS:  # a planar model: no lateral force, no aligning moment
        out.setdefault(k, jnp.zeros(shape, dtype))
    return OperatingPoint(
        **out,
        slip=jnp.broadcast_to(slip, shape),
        load=jnp.broadcast_to(load, shape),
        status=jnp.broadcast_to(code, shape).astype(jnp.int32),
    )


_STATIC = ("static", "rule", "newton_steps", "method")


#: A direct call of at most this many points compiles with the fast options
#: (:class:`jaxterra._xla.SmallCallsFast`). Rigid wheel, one core: compile 2.2-2.8 s -> 0.8-1.2 s;
#: a point then costs about 17 us instead of 1.6 us (1,024 points: 17 ms against 1.6 ms).
FAST_COMPILE_POINTS = 1024


def _steady(soil, gear, load, slip, previous_sinkage, rtol, dynamic, slope, *, static, rule,
            newton_steps, method):
    return _solve(soil, gear, load, slip, previous_sinkage, rtol, dynamic, static, rule,
                  newton_steps, method, slope)


def _curve(soil, gear, load, slips, previous_sinkage, rtol, dynamic, slope, *, static, rule,
           newton_steps, method):
    def one(s):
        return _solve(soil, gear, load, s, previous_sinkage, rtol, dynamic, static, rule,
                      newton_steps, method, slope)
    return jax.vmap(one, out_axes=-1)(jnp.asarray(slips))


def _grid(soil, gear, load, slips, slip_angles, previous_sinkage, rtol, dynamic, slope, *,
          static, rule, newton_steps, method):
    """Points on the (slip, slip angle) grid of a steered model: S + (len(slips), len(betas))."""
    def one(s, b):
        dyn, st = _partition(dataclasses.replace(_combine(dynamic, static), slip_angle=b))
        return _solve(soil, gear, load, s, previous_sinkage, rtol, dyn, st, rule, newton_steps,
                      method, slope)
    row = jax.vmap(one, in_axes=(None, 0), out_axes=-1)
    return jax.vmap(row, in_axes=(0, None), out_axes=-2)(jnp.asarray(slips),
                                                          jnp.asarray(slip_angles))


_steady_jit = SmallCallsFast(_steady, _STATIC, points, FAST_COMPILE_POINTS)
_curve_jit = SmallCallsFast(_curve, _STATIC, lambda *a, **_: points(*a[:3], *a[4:])
                            * np.size(a[3]), FAST_COMPILE_POINTS)
_grid_jit = SmallCallsFast(_grid, _STATIC, lambda *a, **_: points(*a[:3], *a[5:]) * np.size(a[3])
                           * np.size(a[4]), FAST_COMPILE_POINTS)


def _floats(tree):
    """Python ints in a pytree's leaves become floats (one compiled version for both)."""
    return jax.tree_util.tree_map(
        lambda x: float(x) if isinstance(x, int) and not isinstance(x, bool) else x, tree)


def _model(gear, distribution):
    """The contact model to use: ``distribution``, or the gear's default."""
    model = default_model(gear) if distribution is None else distribution
    if not getattr(model, "closed_form", False):
        for name in ("radius", "width"):
            if not hasattr(gear, name):
                raise ValueError(f"steady_state gear = {type(gear).__name__} has no {name}; the "
                                 f"sinkage solve of {type(model).__name__} needs a wheel")
    return model


def _method(method):
    if method not in ("secant", "newton"):
        raise ValueError(f"steady_state method = {method!r} is not one of 'secant', 'newton'")
    return method


def _steps(newton_steps, gear, model, previous_sinkage):
    """The step count: the given one, else the measured default for this kind of solve."""
    if newton_steps is not None:
        return newton_steps
    if previous_sinkage is not None or isinstance(gear, FlexibleTire):
        return DEFAULT_ROBUST_STEPS
    if not isinstance(model, Steering):
        return DEFAULT_NEWTON_STEPS
    return DEFAULT_STEERED_STEPS if model.has_side_sinkage else DEFAULT_NEWTON_STEPS + 1


def _validate(load, slip, previous_sinkage, slope=None, newton_steps=1):
    check_range("steady_state", "load", load, lo=0.0, lo_open=True, unit="[N]")
    check_range("steady_state", "slip", slip, lo=-1.0, hi=1.0, unit="[-]")
    if previous_sinkage is not None:
        check_range("steady_state", "previous_sinkage", previous_sinkage, lo=0.0, unit="[m]")
    if slope is not None:
        check_range("steady_state", "slope", slope, lo=-0.5 * np.pi, hi=0.5 * np.pi,
                    lo_open=True, hi_open=True, unit="[rad]")
    if not isinstance(newton_steps, int) or isinstance(newton_steps, bool) or newton_steps < 1:
        raise ValueError(f"steady_state newton_steps = {newton_steps!r} must be an int >= 1")


def steady_state(soil, gear, load, slip, *, distribution=None,
                 rule: Rule = DEFAULT_PATCH_RULE, newton_steps: int | None = None,
                 method: str = "secant", previous_sinkage=None,
                 rtol=DEFAULT_RTOL, slope=None, slip_angle=None) -> OperatingPoint:
    """Steady-state operating point of a wheel, tire or track at a given load and slip.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (arrays broadcast: a batch of soils gives a batch of points);
        its laws (``soil.pressure_sinkage``, ``soil.shear``) drive every contact model
    gear : :class:`jaxterra.RigidWheel`, :class:`jaxterra.FlexibleTire`, :class:`jaxterra.Track`
        or any gear a given ``distribution`` handles
    load : W, vertical load on the wheel [N], > 0
    slip : i [-], in [-1, 1], positive when driving
    distribution : the contact model, a :class:`jaxterra.contact.ContactModel` (``None``, the
        default: the gear's default from :data:`jaxterra.contact.DEFAULT_MODELS`: Wong-Reece
        for wheels and tires, the track equations for a track). Its array-valued fields are
        traced (they vmap and differentiate); Python numbers are compile-time constants.
    rule : static quadrature rule applied on each piece of the contact patch
    newton_steps : fixed number of safeguarded (quasi-)Newton steps, each one evaluation of
        the vertical force (static, >= 1); ``None``: :data:`DEFAULT_NEWTON_STEPS` for a
        rigid wheel on virgin soil, :data:`DEFAULT_STEERED_STEPS` at a slip angle,
        :data:`DEFAULT_ROBUST_STEPS` for a tire or on a rut
    method : ``"secant"`` (default: quasi-Newton, the slope from the last two iterates, one
        force evaluation per step) or ``"newton"`` (the slope by forward-mode differentiation,
        about twice the cost per step); both on g(u) = log W - log load, u = log(z0 - z_f)
    previous_sinkage : optional maximum sinkage z_u [m] of a previous pass in the same rut
        (multi-pass; needs a distribution that accepts ``previous_sinkage``)
    rtol : relative residual ``|W - load|`` / load accepted as converged [-]
    slope : alpha [rad], ``|alpha|`` < pi/2, uphill positive (``None``: level ground). The soil
        carries the normal load W cos(alpha); the returned ``drawbar_pull`` is what is left
        after the grade resistance W sin(alpha), ``vertical_force`` the soil's normal reaction
    slip_angle : optional beta [rad], ``|beta|`` < pi/2: the angle from the wheel's heading to
        its velocity (steering, side slip). The wheel or tire in three dimensions,
        :class:`jaxterra.contact.steering.Steering` (Ishigami et al. 2007) on the patch of
        ``distribution`` (a :class:`jaxterra.contact.WongReece`, or a ``Steering`` for its
        bulldozing parameters); ``slip`` is then the longitudinal slip, v_x = r omega (1 - i),
        and the result's ``lateral_force`` and ``aligning_moment`` are set. ``None`` (default):
        planar; a concrete beta = 0 is the planar solve bit for bit

    Returns
    -------
    :class:`jaxterra.OperatingPoint` of the broadcast shape of the inputs; ``sinkage`` is the
    rut depth below the original surface (for a tire, that of its flat zone when it deflects),
    ``tractive_efficiency`` = DP (1 - i) r / T in [0, 1] where DP > 0 and T > 0, else 0
    (:func:`tractive_efficiency`); ``status`` says why a point failed (:mod:`jaxterra.status`:
    INVALID, OUT_OF_CONTACT, BURIED, PRECISION_LIMIT, NOT_CONVERGED).

    Raises
    ------
    ValueError
        for concrete load <= 0 or not finite, slip outside [-1, 1] or
        ``|slip_angle|`` >= pi/2.
    """
    model = _model(gear, distribution)
    model, slip = steered_model("steady_state", model, slip, slip_angle, previous_sinkage)
    if getattr(model, "closed_form", False):
        return model.steady_state(soil, gear, load, slip, slope=slope)
    newton_steps = _steps(newton_steps, gear, model, previous_sinkage)
    _validate(load, slip, previous_sinkage, slope, newton_steps)
    check_inputs("steady_state", soil, gear)
    dynamic, static = _partition(model)
    return _steady_jit(_floats(soil), _floats(gear), _floats(load), _floats(slip),
                       _floats(previous_sinkage), rtol, dynamic, _floats(slope), static=static,
                       rule=rule, newton_steps=newton_steps, method=_method(method))


def performance_curve(soil, gear, load, slips, *, distribution=None,
                      rule: Rule = DEFAULT_PATCH_RULE, newton_steps: int | None = None,
                      method: str = "secant", previous_sinkage=None,
                      rtol=DEFAULT_RTOL, slope=None, slip_angle=None) -> OperatingPoint:
    """Operating points against slip: :func:`steady_state` vmapped over a trailing slip axis.

    Parameters are those of :func:`steady_state`, with ``slips`` a 1-D array of slips [-]; every
    field of the result has shape S + (len(slips),), S the broadcast shape of the other inputs.
    ``result.drawbar_pull_coefficient`` is DP/W against slip. A 1-D ``slip_angle`` [rad]
    gives the grid over (slip, slip angle): fields of shape S + (len(slips), len(slip_angle)).
    """
    slips = jnp.asarray(slips) if not hasattr(slips, "shape") else slips
    if jnp.ndim(slips) != 1:
        raise ValueError(f"performance_curve slips must be a 1-D array; got shape "
                         f"{jnp.shape(slips)}")
    model = _model(gear, distribution)
    grid = slip_angle is not None and jnp.ndim(slip_angle) == 1
    model, _ = steered_model("performance_curve", model, 0.0, slip_angle, previous_sinkage,
                             planar_at_zero=not grid)
    if getattr(model, "closed_form", False):
        return jax.vmap(lambda s: model.steady_state(soil, gear, load, s, slope=slope),
                        out_axes=-1)(slips)
    newton_steps = _steps(newton_steps, gear, model, previous_sinkage)
    _validate(load, slips, previous_sinkage, slope, newton_steps)
    check_inputs("performance_curve", soil, gear)
    dynamic, static = _partition(model)
    if grid:
        return _grid_jit(_floats(soil), _floats(gear), _floats(load), slips,
                         jnp.asarray(slip_angle), _floats(previous_sinkage), rtol, dynamic,
                         _floats(slope), static=static, rule=rule,
                         newton_steps=newton_steps, method=_method(method))
    return _curve_jit(_floats(soil), _floats(gear), _floats(load), slips,
                      _floats(previous_sinkage), rtol, dynamic, _floats(slope), static=static,
                      rule=rule, newton_steps=newton_steps, method=_method(method))
