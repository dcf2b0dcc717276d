"""Tracked running gear on level soil: thrust, compaction and bulldozing resistance, drawbar pull.

The classical track equations as Chang & Baker (1973) [1]_ collect them (their eqs. 1-4, after
Bekker [2]_ and Janosi & Hanamoto [3]_), for a rigid track of contact length L [m] and width
b [m] carrying a load W [N] uniformly:

- eq. (1): DP = H - (Rc + Rb)
- eq. (2): H = (A c + W tan phi) [1 - K/(i L) (1 - exp(-i L / K))],  A = b L
- eq. (3): Rc = [1 / ((n + 1) (b k)^(1/n))] (W / L)^((n+1)/n),  k = k_c/b + k_phi
- eq. (4): z = (p / k)^(1/n),  p = W / (b L)

Eq. (3) is the closed form of Bekker's work integral Rc = b ∫_0^z k z'^n dz' = b k z^(n+1)/(n+1)
with z from eq. (4): the work of compacting a rut of depth z and width b per unit distance.

Bulldozing Rb is the passive earth pressure of the soil ahead of the track front on a vertical
face of depth z (Rankine/Terzaghi passive pressure, the form Bekker [2]_ uses for the bulldozing
resistance of a blade and a track front; Wong [4]_, section 2.5; Chang & Baker cite Hegedus's
simplified method [5]_, which is not reproduced here):

    Rb = b (0.5 gamma z^2 N_phi + 2 c z sqrt(N_phi)),  N_phi = tan^2(45 deg + phi/2)

It vanishes with the sinkage z (and uses the soil's ``unit_weight`` gamma; 0 there drops the
weight term). Chang & Baker found bulldozing negligible for the M113 ("due to the trim angle and
small sinkage at the front of the track"); set ``Track(..., bulldozing=False)`` to leave it out.

Slip i is a fraction (``1 - v/(omega r)``), positive when driving. For i < 0 the thrust is the
odd extension H(i) = -H(-i), as the Janosi-Hanamoto law is odd in the shear displacement. At
i -> 0 the factor 1 - (1 - e^(-x))/x, x = i L/K, is evaluated by its Taylor series (double where),
so H, DP and their gradients are finite at zero slip (H(0) = 0, dH/di = Hmax L/(2K)).

References
----------
.. [1] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31, eqs. (1)-(4).
.. [2] Bekker, M. G. (1956). Theory of Land Locomotion. Univ. of Michigan Press, Ann Arbor.
.. [3] Janosi, Z. and Hanamoto, B. (1961). The analytical determination of drawbar pull as a
       function of slip for tracked vehicles in deformable soils. Proc. 1st ISTVS Conf., Turin.
.. [4] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, section 2.5 (passive
       earth pressure) and chapter 3.
.. [5] Hegedus, E. (1960). A simplified method for the determination of bulldozing resistance.
       Land Locomotion Laboratory Report No. 61, U.S. Army TACOM, Warren, Michigan.
"""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp

from .. import status as _status
from .._checks import check_range
from .._math import safe_sqrt
from .._pytree import pytree_dataclass
from ..gear import Track
from ..laws.shear import track_factor as slip_factor
from ..operating_point import OperatingPoint
from ..soil import Soil
from .base import ContactModel, check_inputs, inputs_valid, tractive_efficiency

__all__ = [
    "Track",
    "slip_factor",
    "thrust",
    "sinkage",
    "compaction_resistance",
    "bulldozing_resistance",
    "drawbar_pull",
    "track_steady_state",
    "TrackModel",
]


def thrust(soil: Soil, track: Track, load, slip):
    """Gross thrust H [N], eq. (2) of Chang & Baker (1973).

    H = A tau_mean(p, i L), the soil's shear law (``soil.shear.mean``) averaged over the shear
    displacements j = i x, 0 <= x <= L, under the uniform pressure p = W / A; for
    Janosi-Hanamoto (the default) this is

    H = (A c + W tan phi) [1 - K/(i L) (1 - exp(-i L/K))]

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (c [Pa], phi [rad], K [m] used)
    track : :class:`Track`
    load : W, vertical load on the track [N]
    slip : i [-], fraction; negative (skid) gives the odd extension -H(-i)

    Returns
    -------
    H : [N]; tends to A c + W tan phi as i L / K -> inf.
    """
    area = track.area
    return area * soil.shear.mean(soil, load / area, slip * track.length)


def sinkage(soil: Soil, track: Track, load, slip=0.0):
    """Static sinkage z [m] under p = W/(b L): the inverse of the soil's pressure-sinkage law
    (Bekker: z = (p/k)^(1/n), k = k_c/b + k_phi; eq. (4) of [1]_)."""
    return soil.pressure_sinkage.sinkage(soil, track.width, load / track.area, slip)


def compaction_resistance(soil: Soil, track: Track, load, slip=0.0):
    """Compaction (motion) resistance Rc = b * work(z) [N], the work of the soil's
    pressure-sinkage law to the sinkage z of :func:`sinkage` per unit distance.

    For Bekker's law this is eq. (3) of Chang & Baker (1973),
    Rc = b k z^(n+1)/(n+1) = [1 / ((n + 1) (b k)^(1/n))] (W / L)^((n + 1)/n), k = k_c / b + k_phi.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    track : :class:`Track`
    load : W [N]
    slip : i [-] (for slip-dependent laws)
    """
    z = sinkage(soil, track, load, slip)
    return track.width * soil.pressure_sinkage.work(soil, track.width, z, slip)


def bulldozing_resistance(soil: Soil, track: Track, depth):
    """Bulldozing resistance Rb [N] of the track front, passive earth pressure (see module doc).

    Rb = b (0.5 gamma z^2 N_phi + 2 c z sqrt(N_phi)),  N_phi = tan^2(pi/4 + phi/2)

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (c [Pa], phi [rad], unit_weight gamma [N/m^3] used)
    track : :class:`Track` (width b [m] used)
    depth : depth z of soil pushed by the front [m] (the sinkage); 0 for z <= 0
    """
    z = jnp.maximum(depth, 0.0)
    n_phi = jnp.tan(jnp.pi / 4 + soil.phi / 2) ** 2
    weight = 0.5 * soil.unit_weight * z**2 * n_phi
    return track.width * (weight + 2.0 * soil.c * z * safe_sqrt(n_phi))


def drawbar_pull(soil: Soil, track: Track, load, slip):
    """Drawbar pull DP = H - (Rc + Rb) [N], eq. (1) of Chang & Baker (1973).

    Parameters as :func:`thrust`. Rb is included when ``track.bulldozing`` is True.
    """
    h = thrust(soil, track, load, slip)
    rc = compaction_resistance(soil, track, load, slip)
    rb = (bulldozing_resistance(soil, track, sinkage(soil, track, load, slip))
          if track.bulldozing else 0.0)
    return h - (rc + rb)


def track_steady_state(soil: Soil, track: Track, load, slip, slope=None) -> OperatingPoint:
    """Steady-state operating point of a track on level soil (Chang & Baker 1973, eqs. 1-4).

    The track sinks uniformly to z of eq. (4), so the vertical equilibrium is closed-form
    (vertical force = load); there is no iteration. Broadcasts over ``load`` and ``slip``
    (and over array-valued soil/track fields), and is ``jit``/``vmap``/``grad`` friendly.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    track : :class:`Track`
    load : W, vertical load on the track [N], > 0
    slip : i [-], in [-1, 1]
    slope : alpha [rad], ``|alpha|`` < pi/2, uphill positive (``None``: level). The soil carries
        W cos(alpha) and the drawbar pull is net of the grade resistance W sin(alpha).

    Returns
    -------
    :class:`jaxterra.OperatingPoint` with entry and exit angle 0, torque = H * sprocket radius,
    motion resistance Rc + Rb, tractive efficiency DP (1 - i)/H in [0, 1] where DP > 0 (else
    0), and status CONVERGED; BURIED where the sinkage exceeds half the track length (the
    uniform-sinkage theory no longer describes a track there); INVALID (values replaced by the
    finite placeholder 0) where an input is outside its domain or a result not finite.
    """
    check_range("track_steady_state", "load", load, lo=0.0, lo_open=True, unit="[N]")
    check_range("track_steady_state", "slip", slip, lo=-1.0, hi=1.0, unit="[-]")
    check_inputs("track_steady_state", soil, track)
    load = jnp.asarray(load)
    slip = jnp.asarray(slip)
    valid_in = (load > 0) & (jnp.abs(slip) <= 1.0) & inputs_valid(soil, track)
    normal, grade = load, 0.0
    if slope is not None:
        check_range("track_steady_state", "slope", slope, lo=-0.5 * jnp.pi, hi=0.5 * jnp.pi,
                    lo_open=True, hi_open=True, unit="[rad]")
        valid_in = valid_in & (jnp.abs(slope) < 0.5 * jnp.pi) & jnp.isfinite(slope)
        normal, grade = load * jnp.cos(slope), load * jnp.sin(slope)
    w = jnp.where(valid_in, normal, 1.0)
    s = jnp.where(valid_in, slip, 0.0)

    h = thrust(soil, track, w, s)
    z = sinkage(soil, track, w, s)
    rc = compaction_resistance(soil, track, w, s)
    rb = bulldozing_resistance(soil, track, z) if track.bulldozing else jnp.zeros_like(rc)
    dp = h - (rc + rb) - grade
    te = tractive_efficiency(dp, h, s, 1.0)
    torque = h * track.sprocket_radius

    shape = jnp.broadcast_shapes(jnp.shape(h), jnp.shape(dp), jnp.shape(z), jnp.shape(te))
    fields = [jnp.broadcast_to(v, shape) for v in (z, w, dp, torque, h, rc + rb, te)]
    finite = jnp.all(jnp.stack([jnp.isfinite(v) for v in fields]), axis=0)
    ok = jnp.broadcast_to(valid_in, shape) & finite
    z, w_out, dp, torque, h, mr, te = [jnp.where(ok, v, 0.0) for v in fields]
    code = jnp.where(z > 0.5 * track.length, _status.BURIED, _status.CONVERGED)
    code = jnp.where(ok, code, _status.INVALID).astype(jnp.int32)
    zero = jnp.zeros(shape, dtype=z.dtype)
    return OperatingPoint(
        sinkage=z,
        entry_angle=zero,
        exit_angle=zero,
        vertical_force=w_out,
        drawbar_pull=dp,
        torque=torque,
        thrust=h,
        motion_resistance=mr,
        tractive_efficiency=te,
        slip=jnp.broadcast_to(slip, shape).astype(z.dtype),
        load=jnp.broadcast_to(load, shape).astype(z.dtype),
        status=code,
    )


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class TrackModel(ContactModel):
    """The track equations above as a contact model: the default for a :class:`Track`.

    The vertical equilibrium is closed-form (uniform pressure W / A), so
    :func:`jaxterra.steady_state` calls :meth:`steady_state` instead of a sinkage solve.
    """

    closed_form = True

    def steady_state(self, soil, gear, load, slip, slope=None, **options):
        """:func:`track_steady_state` (``options`` of the wheel solve are ignored)."""
        return track_steady_state(soil, gear, load, slip, slope)

    def forces(self, soil, gear, sinkage, slip, rule=None, *, previous_sinkage=None):
        """Not defined: a track's sinkage follows from its load (use :meth:`steady_state`)."""
        raise ValueError("TrackModel.forces: a track's sinkage is set by its load; call "
                         "jaxterra.steady_state(soil, track, load, slip)")
