"""Vehicle parameters: a planar (pitch-plane) wheeled vehicle, and an M151A1 1/4-ton truck.

The vehicle of Miszklevitz (1973) [1]_, section III.A: a hull (sprung mass) free in surge, heave and
pitch; one wheel station per axle, free to heave along the hull's Z axis on a spring and damper;
the wheels of both axles turn together (the transfer case), driven by the engine through the
transmission. In the pitch plane each axle stands for its ``wheels_per_axle`` wheels: the soil
forces of one wheel are multiplied by that number.

Positions are in hull axes from the centre of gravity of the sprung mass: X forward, Z up.

The embedded default, :func:`m151a1`, is a vehicle like the seed's prototype, the US Army M151A1
1/4-ton 4x4 truck. Published figures used (M151 data as given by the public specification
tables, e.g. the Wikipedia article "M151 1/4-ton 4x4 utility truck"): wheelbase 85 in (2.16 m);
curb weight 2,400 lb (1,100 kg); engine 71 hp (53 kW) at 4,000 rpm and 128 lbf ft (174 N m) at
1,800 rpm; 4-speed manual transmission, single-speed transfer case; 7.00-16 tires. Everything
else is ASSUMED (not from a cited source) and marked so in :func:`m151a1`: the split of the mass
into sprung and unsprung parts, the CG position, the pitch inertia, the suspension rates and
damping, the gear and final-drive ratios, the torque-curve shape between the two published
points, the inertias, and the tire's rolling radius, width and pressures.

References
----------
.. [1] Miszklevitz, S. L. (1973). A dynamic simulation of soil-wheel interaction. Davidson
       Laboratory report R-1689, sections III.A-B and IV.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ..soil import INCH, POUND_FORCE, check_range, is_concrete
from .powertrain import RPM, Powertrain

__all__ = ["Vehicle", "m151a1", "GRAVITY", "seed_soil", "seed_vehicle", "SEED_K_C",
           "SEED_K_UNLOAD", "SEED_DAMPING"]

#: standard gravity [m/s^2]
GRAVITY = 9.80665


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Vehicle:
    """Parameters of the planar vehicle (a pytree: vmap and grad over any field).

    Parameters
    ----------
    hull_mass : M, sprung mass [kg]
    pitch_inertia : I_y, pitch moment of inertia of the sprung mass about its CG [kg m^2]
    axle_x : (2,) front and rear axle positions along hull X from the CG [m] (front > 0 > rear)
    axle_z : (2,) rest positions Z_R of the axles along hull Z from the CG [m] (< 0, below)
    unsprung_mass : (2,) m_1, m_2, unsprung mass of each axle (its wheels, hubs, arms) [kg]
    spring_stiffness : (2,) suspension rate of each axle, all its wheels together [N/m]
    damping : (2,) suspension damping of each axle [N s/m]
    front_wheel, rear_wheel : ``jaxterra.RigidWheel`` or ``jaxterra.FlexibleTire`` (one wheel)
    wheel_inertia : spin inertia of all wheels and the driveline up to the transmission,
        referred to the wheels [kg m^2] (the engine's, times the ratio squared, is added)
    powertrain : :class:`jaxterra.vehicle.Powertrain`
    wheels_per_axle : static int, wheels each axle stands for in the pitch plane (2)
    """

    hull_mass: Any
    pitch_inertia: Any
    axle_x: Any
    axle_z: Any
    unsprung_mass: Any
    spring_stiffness: Any
    damping: Any
    front_wheel: Any
    rear_wheel: Any
    wheel_inertia: Any
    powertrain: Powertrain
    wheels_per_axle: int = dataclasses.field(default=2, metadata=dict(static=True))

    def __post_init__(self) -> None:
        check_range("Vehicle", "hull_mass", self.hull_mass, lo=0.0, lo_open=True, unit="[kg]")
        check_range("Vehicle", "pitch_inertia", self.pitch_inertia, lo=0.0, lo_open=True,
                    unit="[kg m^2]")
        check_range("Vehicle", "unsprung_mass", self.unsprung_mass, lo=0.0, lo_open=True,
                    unit="[kg]")
        check_range("Vehicle", "spring_stiffness", self.spring_stiffness, lo=0.0,
                    lo_open=True, unit="[N/m]")
        check_range("Vehicle", "damping", self.damping, lo=0.0, unit="[N s/m]")
        check_range("Vehicle", "wheel_inertia", self.wheel_inertia, lo=0.0, lo_open=True,
                    unit="[kg m^2]")
        if not isinstance(self.wheels_per_axle, int) or self.wheels_per_axle < 1:
            raise ValueError(f"Vehicle.wheels_per_axle = {self.wheels_per_axle!r} must be an "
                             "integer >= 1")
        if not all(is_concrete(getattr(self, f)) for f in ("axle_x", "axle_z", "unsprung_mass",
                                                           "spring_stiffness", "damping")):
            return
        for name in ("axle_x", "axle_z", "unsprung_mass", "spring_stiffness", "damping"):
            shape = np.shape(getattr(self, name))
            if not shape or shape[-1] != 2:
                raise ValueError(f"Vehicle.{name} must have a last axis of length 2 (front, "
                                 f"rear); got shape {shape}")
        a = np.asarray(self.axle_x, dtype=float)
        if np.any(a[..., 0] <= 0) or np.any(a[..., 1] >= 0):
            raise ValueError(f"Vehicle.axle_x = {a.tolist()!r} must be (front > 0, rear < 0) "
                             "[m] from the CG")

    def replace(self, **changes: Any) -> Vehicle:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    @property
    def mass(self):
        """Total mass M + m_1 + m_2 [kg]."""
        return self.hull_mass + jnp.sum(jnp.asarray(self.unsprung_mass), axis=-1)

    @property
    def spring_preload(self):
        """(2,) spring force of each axle at its rest position [N].

        The static shares of the sprung weight on level ground, P_1 = M g (-a_2)/(a_1 - a_2),
        P_2 = M g a_1/(a_1 - a_2), so the vehicle at rest on level ground has its wheels at
        their rest positions.
        """
        a = jnp.asarray(self.axle_x)
        a1, a2 = a[..., 0], a[..., 1]
        w = self.hull_mass * GRAVITY
        return jnp.stack([w * (-a2) / (a1 - a2), w * a1 / (a1 - a2)], axis=-1)

    @property
    def axle_loads(self):
        """(2,) static vertical load of each axle on level ground, P_i + m_i g [N]."""
        return self.spring_preload + jnp.asarray(self.unsprung_mass) * GRAVITY

    @property
    def wheel_loads(self):
        """(2,) static load of one wheel of each axle on level ground [N]."""
        return self.axle_loads / self.wheels_per_axle


def m151a1(*, flexible: bool = False) -> Vehicle:
    """A vehicle like the M151A1 1/4-ton truck, the prototype of Miszklevitz (1973).

    Cited (public specification, see the module docstring): wheelbase 85 in, curb weight
    2,400 lb, engine 71 hp at 4,000 rpm and 128 lbf ft at 1,800 rpm, 4-speed transmission,
    single-speed transfer case, 7.00-16 tires. Assumed: everything else (listed in the code).

    Parameters
    ----------
    flexible : static; ``True`` gives ``FlexibleTire`` wheels (assumed 20 psi inflation, 3 psi
        carcass), ``False`` rigid wheels of the same size
    """
    from ..gear import FlexibleTire, RigidWheel

    wheelbase = 85.0 * INCH                          # cited: 85 in
    curb_mass = 2400.0 * POUND_FORCE / 9.80665       # cited: 2,400 lb -> 1,089 kg
    unsprung = np.array([95.0, 95.0])                # ASSUMED: per axle (2 wheels, hubs, arms)
    hull = curb_mass - unsprung.sum()
    front_share = 0.53                               # ASSUMED: 53 % of the sprung weight in front
    a1 = (1.0 - front_share) * wheelbase
    a2 = -front_share * wheelbase
    radius = 0.5 * 29.5 * INCH                       # ASSUMED: 7.00-16 loaded rolling radius
    width = 7.0 * INCH                               # ASSUMED: section width about 7 in
    if flexible:
        wheel = FlexibleTire(radius, width, 20.0 * 6894.757, 3.0 * 6894.757)  # ASSUMED
    else:
        wheel = RigidWheel(radius, width)
    peak_torque = 128.0 * POUND_FORCE * 12.0 * INCH   # cited: 128 lbf ft (174 N m) at 1,800 rpm
    rated_torque = 71.0 * 745.7 / (4000.0 * RPM)      # cited: 71 hp at 4,000 rpm -> 126 N m
    powertrain = Powertrain(
        # ASSUMED torque-curve shape through the two cited points; governed at 4,400 rpm.
        engine_speed=np.array([0.0, 800.0, 1800.0, 3000.0, 4000.0, 4400.0]) * RPM,
        engine_torque=np.array([0.8 * peak_torque, 0.88 * peak_torque, peak_torque,
                                0.93 * peak_torque, rated_torque, 0.0]),
        gear_ratios=np.array([6.40, 3.60, 1.90, 1.00]),   # ASSUMED 4-speed ratios
        final_drive=4.86,                                  # ASSUMED transfer x axle ratio
        efficiency=0.85,                                   # ASSUMED
        engine_inertia=0.15,                               # ASSUMED [kg m^2]
        upshift_speed=3600.0 * RPM,                        # ASSUMED
        downshift_speed=1400.0 * RPM,                      # ASSUMED
    )
    return Vehicle(
        hull_mass=float(hull),
        pitch_inertia=float(hull * 0.95**2),               # ASSUMED radius of gyration 0.95 m
        axle_x=np.array([a1, a2]),
        axle_z=np.array([-0.30, -0.30]),                   # ASSUMED axle 0.30 m below the CG
        unsprung_mass=unsprung,
        spring_stiffness=np.array([90e3, 90e3]),           # ASSUMED 45 kN/m per wheel
        damping=np.array([6e3, 6e3]),                      # ASSUMED
        front_wheel=wheel,
        rear_wheel=wheel,
        wheel_inertia=4 * 1.6 + 0.6,                       # ASSUMED 1.6 kg m^2 per wheel
        powertrain=powertrain,
        wheels_per_axle=2,
    )




#: suspension damping [N s/m] per axle of the seed's validation runs: not given in the seed;
#: chosen with the soil values below by fitting Tables 2 and 3 together (see seed_vehicle).
SEED_DAMPING = 3.0e4
#: k_c [lb/in^2] of the seed's validation soil: illegible in the seed; chosen (see seed_soil).
SEED_K_C = 20.0
#: rebound/reload modulus k_u [N/m^3] of the validation soil: not given in the seed; chosen.
SEED_K_UNLOAD = 6.0e8


def seed_soil(k_phi=40.0):
    """The soil of Miszklevitz's validation runs (section V), in SI.

    c = 0, n = 1, K = 0.2 in, tan(phi) = 0.28 (as read in the OCR), k_phi [lb/in^3] given (30,
    40 or 50 in the seed). Not in the seed, chosen by fitting (``tests/test_vehicle_validation.py``
    says how): k_c = :data:`SEED_K_C` lb/in^2 and the rebound modulus k_u =
    :data:`SEED_K_UNLOAD` N/m^3, first against the k_phi = 40, 15 % run alone; kept when the
    suspension damping of :func:`seed_vehicle` was fitted to all five runs.

    Parameters
    ----------
    k_phi : [lb/in^3] (may be traced)
    """
    from ..soil import Soil

    return Soil(c=0.0, phi=math.atan(0.28), k_c=SEED_K_C * POUND_FORCE / INCH**2,
                k_phi=k_phi * POUND_FORCE / INCH**3, n=1.0, K=0.2 * INCH,
                k_unload=SEED_K_UNLOAD)


def seed_vehicle(*, flexible: bool = False) -> Vehicle:
    """The vehicle of Miszklevitz's validation runs: :func:`m151a1` with damped wheel heave.

    The seed gives the suspension as "a spring and damper system" (section III.A) with no
    numbers, and expects "nearly equal wheel sinkages" on a uniform slope (section III.B). With
    the 6 kN s/m per axle of :func:`m151a1` (a road vehicle's shock absorbers) the wheels hop on
    the plastic, stiffly reloading soil (k_u = :data:`SEED_K_UNLOAD`; on the 20 % slope the axle
    loads swing by up to +-45 %), and the mean drawbar pull per unit load rises with speed
    (about 0.15 below 35 in/s, 0.18 at 90-110 in/s): a vehicle that slows loses pull, so the
    steeper runs run away to a stall (the 20 % run rolled back), and the result hangs on the rut
    grid (3 s velocities up to 13 in/s apart between a 2 cm and a 1 cm grid). The seed's
    velocities instead imply, for this vehicle's mass, a soil force along the slope that hardly
    varies from 15 % to 20 % (1,660 to 1,710 N after the 1.5 s transient). Damping the heave by
    :data:`SEED_DAMPING` N s/m per axle (fitted: 2, 2.5, 3, 4, 6 x 10^4 tried against all five
    runs of Tables 2 and 3 on a 1 cm grid, 3 x 10^4 best) makes the pull per unit load fall
    with speed instead (about 0.19 at 35-55 in/s, 0.155 at 85 in/s), and the 3 s velocities
    agree within 3.5 in/s with a 5 mm grid. It is about twice critical for the wheel-hop mode:
    a stand-in for the seed's unknown heave behaviour, not a real jeep's shock absorbers.

    Parameters
    ----------
    flexible : as for :func:`m151a1`
    """
    return m151a1(flexible=flexible).replace(damping=np.array([SEED_DAMPING, SEED_DAMPING]))
