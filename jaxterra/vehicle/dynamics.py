"""State and equations of motion of the planar vehicle (eqs. 94-99 of Miszklevitz 1973).

Degrees of freedom (section III.A of [1]_): hull surge x and heave z (the CG of the sprung mass, in
inertial axes: x horizontal forward, z up) and pitch theta (nose up positive); heave z_1, z_2 of
each wheel station along the hull Z axis from its rest position (up positive, i.e. towards the
hull: a compression); and one wheel spin omega (clockwise positive, rolling forward) shared by
both axles (the transfer case).

Forces (Fig. 18 of [1]_): weight; the soil forces on each wheel from
:func:`jaxterra.miszklevitz.wheel_soil_forces` at the wheel's actual position, velocity and spin
over the current terrain; the suspension force D_i = P_i + k_i z_i + c_i dz_i/dt along hull Z
between hull and wheel (P_i the static preload); the driving torque T on the wheels and its
reaction on the hull; the shear moments M_tau,i resisting the spin.

The hull equations (94)-(96) and wheel equations (97)-(98) of [1]_ are written in hull axes with
the wheels' inertia in the hull X direction carried by the hull and the inertial coupling of
wheel and hull accelerations neglected. We keep that coupling (the paper's recommendation 2,
section VI.B): with generalised coordinates q = (x, z, theta, z_1, z_2) and the axle positions
    p_i = (x, z) + R(theta) (a_i, Z_Ri + z_i),
the equations are M(q) q'' = Q - sum_i m_i J_i^T (dJ_i/dt q'), with the mass matrix
M = diag(M, M, I_y, 0, 0) + sum_i m_i J_i^T J_i, J_i = dp_i/dq and the generalised forces Q of
the weights, soil forces (at the axles: the normal stresses act through the axle, and the shear
stresses act there plus the moment M_tau on the spin), suspension forces and the drive-torque
reaction. Dropping the off-diagonal terms gives back eqs. (94)-(98); keeping them makes the
model conserve energy exactly when the soil does no work (a test checks it). The spin equation
is eq. (99):
    (I_w + I_e G^2) d omega/dt = T - n_w (M_tau,1 + M_tau,2),
with G the total gear ratio, I_e the engine inertia and n_w the wheels per axle.

Readings of the seed (its OCR is damaged; the validation runs are Tables 2-3 of [1]_):

- Pitch moment of the soil forces: they act at the axle, plus the drive-torque reaction on the
  hull (exact for a wheel whose normal stresses are radial). Eqs. (27), (38) of [1]_ instead give
  the X components arms to the rim (r cos alpha) and eq. (96)'s sign of M_W is illegible; the
  three readings (rim arms for the normal stress only; for both, with or without the drive
  reaction) move the 3 s velocities of the five runs by at most 5 in/s on the 2 cm grid and
  none removes the stall at 20 %, so the exact form is kept.
- Rear wheel (eqs. 45-48, Fig. 13): its parabola starts at the theoretical entry on the
  ORIGINAL profile and ends at the actual exit on the current one, as for the front wheel;
  its peak is capped by elastic reloading of the rut (:mod:`jaxterra.miszklevitz`).
- Powertrain (section IV.C; the seed prints no vehicle data): full throttle, shifts by engine
  speed. On the seed's soil every run is traction-limited: the drive torque exceeds the largest
  shear moment (about r W tan phi) in first and second gear, the wheels spin up (slip 0.85-1)
  and the engine settles in third where its torque meets that moment. The map sets the wheel
  spin, not the thrust.
- Suspension damping (not given): see :func:`jaxterra.vehicle.seed_vehicle`. With an
  under-damped wheel heave the wheels hop on the plastic soil and the mean pull rises with
  speed, which is what made the model stall on the 20 % slope.

References
----------
.. [1] Miszklevitz, S. L. (1973). Davidson Laboratory report R-1689, sections III.B and III.H.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp

from ..contact.geometry import cos_sin
from ..contact.miszklevitz import VEHICLE_RULE
from .params import GRAVITY, Vehicle
from .powertrain import total_ratio, wheel_torque
from .terrain import Terrain, wheel_contact

__all__ = ["VehicleState", "Diagnostics", "hub_positions", "axle_contacts", "derivatives",
           "energy"]


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class VehicleState:
    """State of the planar vehicle (a pytree).

    Attributes
    ----------
    x, z : position of the hull CG [m] (inertial: x horizontal forward, z up)
    pitch : theta [rad], nose up positive
    wheel_heave : (2,) z_1, z_2, wheel displacement from rest along hull Z [m] (up positive)
    vx, vz : velocity of the hull CG [m/s]
    pitch_rate : d theta/dt [rad/s]
    wheel_heave_rate : (2,) [m/s]
    spin : omega, wheel spin [rad/s], clockwise (rolling forward) positive
    """

    x: Any
    z: Any
    pitch: Any
    wheel_heave: Any
    vx: Any
    vz: Any
    pitch_rate: Any
    wheel_heave_rate: Any
    spin: Any


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Diagnostics:
    """What the right-hand side computed besides the derivatives ((2,) = front, rear).

    Attributes
    ----------
    sinkage : (2,) depth of each rim's lowest point below the original profile [m]
    slip : (2,) s = 1 - V/(omega r) of each wheel, V its axle speed along the ground [-]
    force_x, force_z : (2,) soil force on each axle in hull axes (all its wheels) [N]
    shear_moment : (2,) shear moment on each axle [N m]
    entry_angle, exit_angle : (2,) psi1, psi2 from the horizontal [rad]
    peak_pressure : (2,) sigma_max [Pa]
    engine_speed : [rad/s]
    drive_torque : T, torque on all wheels [N m]
    """

    sinkage: Any
    slip: Any
    force_x: Any
    force_z: Any
    shear_moment: Any
    entry_angle: Any
    exit_angle: Any
    peak_pressure: Any
    engine_speed: Any
    drive_torque: Any


def hub_positions(vehicle: Vehicle, state: VehicleState):
    """Axle positions and velocities in inertial axes: (px, pz, vx, vz), each (2,) [m, m/s]."""
    return _hubs(vehicle, state, *cos_sin(state.pitch))


def _hubs(vehicle, state, c, s):
    a = jnp.asarray(vehicle.axle_x)
    e = jnp.asarray(vehicle.axle_z) + state.wheel_heave
    px = state.x + c * a - s * e
    pz = state.z + s * a + c * e
    w = state.pitch_rate
    zd = state.wheel_heave_rate
    vx = state.vx + w * (-s * a - c * e) - s * zd
    vz = state.vz + w * (c * a - s * e) + c * zd
    return px, pz, vx, vz


def axle_contacts(vehicle: Vehicle, terrain: Terrain, table, current, state: VehicleState,
                  pitch_cs, *, rule=VEHICLE_RULE):
    """Soil forces on one wheel of each axle ((2,) fields, front then rear) and the (2,) cosine
    and sine of the ground slope under them (:func:`jaxterra.vehicle.terrain.wheel_contact`).

    One contact computation per axle on that axle's own scalars (hub position and velocity as
    in :func:`hub_positions`): under ``vmap`` every array is then (batch,), which the CPU
    vectorises better than (batch, 2).
    """
    c, s = pitch_cs
    w = state.pitch_rate
    out = []
    for i, gear in enumerate((vehicle.front_wheel, vehicle.rear_wheel)):
        a = jnp.asarray(vehicle.axle_x)[i]
        e = jnp.asarray(vehicle.axle_z)[i] + state.wheel_heave[..., i]
        zd = state.wheel_heave_rate[..., i]
        hub = (state.x + c * a - s * e, state.z + s * a + c * e)
        vel = (state.vx + w * (-s * a - c * e) - s * zd, state.vz + w * (c * a - s * e) + c * zd)
        out.append(wheel_contact(terrain, table, current, gear, hub, vel, state.spin, pitch_cs,
                                 rule=rule))
    return jax.tree_util.tree_map(lambda u, v: jnp.stack([u, v], axis=-1), *out)


def _spin_inertia(vehicle: Vehicle, gear):
    g = total_ratio(vehicle.powertrain, gear)
    return vehicle.wheel_inertia + vehicle.powertrain.engine_inertia * g * g


def _solve_mass(mtot, inertia, m, a, e, jtx, jtz, c, s, q):
    """Solve M(q) q'' = Q for the 5x5 mass matrix by its block structure.

    M = [[A, B], [B^T, diag(m)]] with A the 3x3 hull block (total mass, the wheels' moments,
    pitch inertia) and B_i = m_i (-s, c, a_i) the coupling of wheel heave i. Eliminating the
    wheel heaves leaves the 3x3 Schur complement S = A - B diag(m)^-1 B^T, solved by Cramer's
    rule (no pivoting needed: M is symmetric positive definite).
    """
    m02 = (m * jtx).sum()
    m12 = (m * jtz).sum()
    m22 = inertia + (m * (a * a + e * e)).sum()
    msum = m.sum()
    ma = (m * a).sum()
    ma2 = (m * a * a).sum()
    # S = A - sum_i m_i u_i u_i^T, u_i = (-s, c, a_i)
    s00 = mtot - msum * s * s
    s01 = msum * s * c
    s11 = mtot - msum * c * c
    s02 = m02 + s * ma
    s12 = m12 - c * ma
    s22 = m22 - ma2
    # right-hand side: q_top - sum_i u_i q_zi
    qz = q[3:5]
    r0 = q[0] + s * qz.sum()
    r1 = q[1] - c * qz.sum()
    r2 = q[2] - (a * qz).sum()
    c00 = s11 * s22 - s12 * s12
    c01 = s02 * s12 - s01 * s22
    c02 = s01 * s12 - s02 * s11
    c11 = s00 * s22 - s02 * s02
    c12 = s01 * s02 - s00 * s12
    c22 = s00 * s11 - s01 * s01
    det = s00 * c00 + s01 * c01 + s02 * c02
    x0 = (c00 * r0 + c01 * r1 + c02 * r2) / det
    x1 = (c01 * r0 + c11 * r1 + c12 * r2) / det
    x2 = (c02 * r0 + c12 * r1 + c22 * r2) / det
    zdd = (qz - m * (-s * x0 + c * x1 + a * x2)) / m
    return jnp.stack([x0, x1, x2, zdd[0], zdd[1]])


def derivatives(vehicle: Vehicle, terrain: Terrain, table, current, gear, throttle,
                state: VehicleState, *, rule=VEHICLE_RULE):
    """d(state)/dt and :class:`Diagnostics` (eqs. 94-99 with the inertial coupling kept).

    Parameters
    ----------
    vehicle : :class:`jaxterra.vehicle.Vehicle`
    terrain : :class:`jaxterra.vehicle.Terrain` (its original profile and grid)
    table : per-node soil table of the terrain (``terrain._soil_table``)
    current : (N,) current profile heights [m] (the ruts, part of the simulation carry)
    gear : int gear index (0 = first)
    throttle : [-], in [0, 1]
    state : :class:`VehicleState`
    rule : static quadrature rule for the wheel-soil integrals
    """
    c, s = cos_sin(state.pitch)
    a = jnp.asarray(vehicle.axle_x)
    e = jnp.asarray(vehicle.axle_z) + state.wheel_heave
    _, _, hvx, hvz = _hubs(vehicle, state, c, s)
    nw = vehicle.wheels_per_axle
    m = jnp.asarray(vehicle.unsprung_mass)
    w, zd = state.pitch_rate, state.wheel_heave_rate

    cf, (cg, sg) = axle_contacts(vehicle, terrain, table, current, state, (c, s), rule=rule)
    fx = nw * cf.horizontal_force
    fz = nw * cf.vertical_force
    mt = nw * cf.shear_moment

    # bias accelerations dJ/dt q' of each axle
    bx = w * w * (-c * a + s * e) + 2.0 * w * zd * (-c)
    bz = w * w * (-s * a - c * e) + 2.0 * w * zd * (-s)
    jtx = -s * a - c * e
    jtz = c * a - s * e
    gx = fx - m * bx
    gz = fz - m * GRAVITY - m * bz
    drive, engine_speed = wheel_torque(vehicle.powertrain, gear, state.spin + w, throttle)
    preload = vehicle.spring_preload
    susp = preload + jnp.asarray(vehicle.spring_stiffness) * state.wheel_heave \
        + jnp.asarray(vehicle.damping) * zd
    q = jnp.stack([
        gx.sum(),
        gz.sum() - vehicle.hull_mass * GRAVITY,
        (jtx * gx + jtz * gz).sum() + drive,
        -s * gx[0] + c * gz[0] - susp[0],
        -s * gx[1] + c * gz[1] - susp[1],
    ])
    mtot = vehicle.hull_mass + m.sum()
    qdd = _solve_mass(mtot, vehicle.pitch_inertia, m, a, e, jtx, jtz, c, s, q)
    spin_dot = (drive - mt.sum()) / _spin_inertia(vehicle, gear)

    d = VehicleState(
        x=state.vx, z=state.vz, pitch=w, wheel_heave=zd,
        vx=qdd[0], vz=qdd[1], pitch_rate=qdd[2], wheel_heave_rate=qdd[3:5], spin=spin_dot,
    )
    v_along = hvx * cg + hvz * sg
    wr = state.spin * jnp.stack([vehicle.front_wheel.radius, vehicle.rear_wheel.radius])
    ok = jnp.abs(wr) > 1e-6
    dgn = Diagnostics(
        sinkage=cf.sinkage,
        slip=jnp.where(ok, 1.0 - v_along / jnp.where(ok, wr, 1.0), 0.0),
        force_x=fx * c + fz * s,
        force_z=-fx * s + fz * c,
        shear_moment=mt,
        entry_angle=cf.entry_angle,
        exit_angle=cf.exit_angle,
        peak_pressure=cf.peak_pressure,
        engine_speed=engine_speed,
        drive_torque=drive,
    )
    return d, dgn


def energy(vehicle: Vehicle, state: VehicleState, gear=0):
    """Mechanical energy [J]: kinetic (hull, wheel stations, spin) + gravity + springs.

    The soil's elastic energy is not included (the soil model is plastic with rebound).
    """
    _, pz, hvx, hvz = hub_positions(vehicle, state)
    m = jnp.asarray(vehicle.unsprung_mass)
    ke = 0.5 * vehicle.hull_mass * (state.vx ** 2 + state.vz ** 2) \
        + 0.5 * vehicle.pitch_inertia * state.pitch_rate ** 2 \
        + 0.5 * (m * (hvx ** 2 + hvz ** 2)).sum(-1) \
        + 0.5 * _spin_inertia(vehicle, gear) * state.spin ** 2
    pe = GRAVITY * (vehicle.hull_mass * state.z + (m * pz).sum(-1))
    k = jnp.asarray(vehicle.spring_stiffness)
    se = (vehicle.spring_preload * state.wheel_heave
          + 0.5 * k * state.wheel_heave ** 2).sum(-1)
    return ke + pe + se
