"""Slip sinkage: sinkage that grows with slip, for wheels, tires and tracks.

A driven wheel or track that slips sinks deeper than a plate test at the same pressure predicts:
the soil under it is sheared while it is loaded, and sheared soil carries less load. Ignoring
this over-predicts drawbar pull (Chang & Baker [4]_: by 15-40 % for the M113 in Detroit loam).
Three models, each a *transformation of the inputs* of a plain model, so that every one reduces
exactly to the plain model when its coefficient is at its neutral value:

1. :class:`DingSlipSinkage` -- a slip-dependent sinkage exponent (Ding et al. [1]_)::

       n(i) = n0 + n1 |i|,

   with n0 = ``Soil.n`` and n1 = ``Soil.n1``. Ding et al. write it on Reece's dimensionless
   depth z/b; with the modulus fixed at its plate value this is::

       sigma = k z^n0 (z / b_ref)^(n1 |i|)  =  [k b_ref^(-n1 |i|)] z^(n0 + n1 |i|),

   i.e. Bekker's law with exponent ``n0 + n1 |i|`` and moduli k_c, k_phi scaled by
   ``b_ref^(-n1 |i|)`` (b_ref the gear width by default, so the result is the same in any unit
   system). For n1 > 0 and z < b_ref the soil is softer the more the wheel slips.

2. :class:`SlipSinkageCoefficient` -- a slip-sinkage coefficient K_s, the ratio of the sinkage at
   slip i to the static sinkage at the same pressure, the quantity Lyasko [2]_ analyses. Here it
   is taken linear in the slip magnitude::

       K_s(i) = 1 + a |i|,   a = ``Soil.slip_sinkage`` (> -1),

   and realised as slip-dependent moduli in the manner of Reece [3]_ (the pressure-sinkage
   moduli depend on the slip): sigma = k (z / K_s)^n, i.e. k_c, k_phi scaled by K_s^(-n). A plate
   or a uniformly loaded track then sinks exactly K_s times deeper than at zero slip; a rigid
   wheel (W ~ k z^(n + 1/2), Bekker's rigid-wheel sinkage) about K_s^(n / (n + 1/2)) times.
   The linear form is the first-order form of any such coefficient that is 1 at zero slip; the
   closed form Lyasko derives is not reproduced here.

3. :func:`track_slip_sinkage_steady_state` -- Chang & Baker's reduced Penetro-Shear values
   (k', n', c', phi' of their Table 1, measured by a plate that rotates while it penetrates)
   used as a slip-sinkage model of a track: at zero slip the track runs on the plate
   (Bevameter) values, and with slip it moves toward the Penetro-Shear values with the weight::

       w(i) = g(|i| L / K_s),   g(x) = 1 - (1 - e^(-x)) / x,

   the mean over the track length L of 1 - exp(-j / K_s) with the shear displacement j = i x
   (the same average as the Janosi-Hanamoto thrust, eq. 2 of [4]_); K_s [m] is a slip-sinkage
   displacement (``displacement``; by default the soil's K; infinite: the plain Bevameter
   model). Thrust, compaction
   resistance, bulldozing and sinkage are blended with this weight, (1 - w) Bevameter + w PSA.
   Thrust is linear in c and tan phi, so the blend of H is the thrust of the blended c and
   tan phi; blending the resistances and sinkage (rather than k and n, whose units depend on
   n) keeps the blend independent of the unit system.

The wheel models are static, hashable distributions with the ``forces(soil, gear, sinkage, slip,
rule)`` method of :class:`jaxterra.WongReece`, wrapping a base distribution (Wong-Reece by
default; Miszklevitz's also works), so ``jaxterra.steady_state(soil, gear, load, slip,
distribution=DingSlipSinkage())`` and ``jaxterra.performance_curve`` work unchanged, and the
coefficients are leaves of :class:`jaxterra.Soil`: they vmap and the fitting machinery
(:func:`jaxterra.fit.fit_soil`) fits them by name (``free=("n", "n1")``). The models compose:
``DingSlipSinkage(base=SlipSinkageCoefficient())``. Negative slip (braking, skid) uses ``|i|``.

Whether a data set can tell a slip-sinkage model from the plain one is answered by
:func:`compare_with_plain` (fits both, an F test on the extra coefficients, the interval of each
coefficient against its neutral value, and the fit's own identifiability notes) and
:func:`slip_sinkage_identifiability` (the same for DP only, DP + sinkage, DP + sinkage + torque).

Both wheel models are now thin wrappers over the law objects :class:`jaxterra.laws.Ding` and
:class:`jaxterra.laws.SlipSinkageRatio`, built from ``Soil.n1`` and ``Soil.slip_sinkage``: a soil
may carry those laws itself (``Soil(..., pressure_sinkage=jaxterra.laws.Ding(n1=0.3))``), which
works on every running gear without a wrapper. For a :class:`jaxterra.FlexibleTire` the rut
depth (the flat zone's sinkage) is that of the slip-dependent law.

References
----------
.. [1] Ding, L., Gao, H., Deng, Z., Nagatani, K. and Yoshida, K. (2011). Experimental study and
       analysis on driving wheels' performance for planetary exploration rovers moving in
       deformable soil. J. Terramechanics 48(1), 27-45 (n = n0 + n1 s).
.. [2] Lyasko, M. (2010). Slip sinkage effect in soil-vehicle mechanics. J. Terramechanics
       47(1), 21-31.
.. [3] Reece, A. R. (1965). Principles of soil-vehicle mechanics. Proc. Instn Mech. Engrs 180
       (Pt 2A, 2), 45-66.
.. [4] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31, eqs. (1)-(4), Table 1.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax.numpy as jnp

from .. import status as _status
from .._checks import check_range
from ..laws.pressure_sinkage import Ding, SlipSinkageRatio
from ..operating_point import OperatingPoint
from ..soil import Soil
from .base import ContactModel
from .track import slip_factor, track_steady_state
from .wong_reece import WongReece

__all__ = [
    "DingSlipSinkage",
    "SlipSinkageCoefficient",
    "ding_exponent",
    "slip_sinkage_ratio",
    "penetro_shear_weight",
    "track_slip_sinkage_steady_state",
]


def _static_number(owner, name, value, **rng):
    if value is None:
        return
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        raise ValueError(f"{owner}.{name} = {value!r} must be a Python number (static) or None")
    check_range(owner, name, value, **rng)


def _check_base(owner, base):
    if not callable(getattr(base, "forces", None)):
        raise ValueError(f"{owner}.base = {base!r} has no forces(soil, gear, sinkage, slip, rule) "
                         "method")
    try:
        hash(base)
    except TypeError as exc:
        raise ValueError(f"{owner}.base = {base!r} must be hashable (a static choice)") from exc


def ding_exponent(soil, slip):
    """n(i) = n0 + n1 ``|i|`` [-], the slip-dependent sinkage exponent of Ding et al. (2011) [1]_.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (n = n0 [-], n1 [-])
    slip : i [-]
    """
    return soil.n + soil.n1 * jnp.abs(slip)


def slip_sinkage_ratio(soil, slip):
    """K_s(i) = 1 + a ``|i|`` [-], the sinkage at slip i over the static sinkage (a: slip_sinkage).

    Parameters
    ----------
    soil : :class:`jaxterra.Soil`
    slip : i [-]
    """
    return 1.0 + soil.slip_sinkage * jnp.abs(slip)


def _replace_core(law, new):
    """``law`` with its innermost base law (under any SlipSinkageRatio) replaced by ``new``."""
    if isinstance(law, SlipSinkageRatio):
        return dataclasses.replace(law, base=_replace_core(law.base, new))
    return new


class _Wrapper(ContactModel):
    """Shared delegation of the distribution interface to ``base`` with a transformed soil."""

    def soil_at(self, soil, gear, slip):  # pragma: no cover - overridden
        raise NotImplementedError

    def forces(self, soil, gear, sinkage, slip, *args, **kwargs):
        """Soil forces at a given sinkage and slip: ``base.forces`` on :meth:`soil_at`.

        Parameters are those of the base distribution's ``forces`` (for
        :meth:`jaxterra.WongReece.forces`: ``rule``, ``previous_sinkage``), passed on unchanged,
        so the base's defaults hold.
        """
        return self.base.forces(self.soil_at(soil, gear, slip), gear, sinkage, slip, *args,
                                **kwargs)

    def vertical_force(self, soil, gear, sinkage, slip, *args, **kwargs):
        """W [N] only (what the sinkage solver evaluates)."""
        s = self.soil_at(soil, gear, slip)
        vf = getattr(self.base, "vertical_force", None)
        if vf is not None:
            return vf(s, gear, sinkage, slip, *args, **kwargs)
        return self.base.forces(s, gear, sinkage, slip, *args, **kwargs).vertical_force

    def __getattr__(self, name):
        # ``contact`` (Miszklevitz's contact forces for the vehicle equations) exists exactly
        # when the base distribution has it, and runs on the slip-dependent soil
        if name == "contact" and "base" in self.__dict__:
            contact = getattr(self.base, "contact", None)
            if contact is not None:
                def wrapped(soil, gear, sinkage, slip, *args, **kwargs):
                    return contact(self.soil_at(soil, gear, slip), gear, sinkage, slip, *args,
                                   **kwargs)
                return wrapped
        raise AttributeError(f"{type(self).__name__} has no attribute {name!r}")

    def rut_depth(self, soil, gear, sinkage, slip=0.0):
        """Rut depth [m] as the base distribution reports it, on the slip-dependent soil."""
        rut = getattr(self.base, "rut_depth", None)
        if rut is None:
            return jnp.asarray(sinkage)
        if isinstance(self.base, ContactModel):
            return rut(self.soil_at(soil, gear, slip), gear, sinkage, slip)
        return rut(soil, gear, sinkage)

    def valid(self):
        """The base model's domain mask."""
        return self.base.valid() if isinstance(self.base, ContactModel) else True

    def track_steady_state(self, soil, track, load, slip) -> OperatingPoint:
        """The same slip sinkage on a track: :func:`jaxterra.track_steady_state` (Chang & Baker
        eqs. 1-4) with the slip-dependent soil of :meth:`soil_at` (b_ref the track width).

        Parameters
        ----------
        soil : :class:`jaxterra.Soil`
        track : :class:`jaxterra.Track`
        load : W [N]
        slip : i [-]
        """
        slip = jnp.asarray(slip)
        return track_steady_state(self.soil_at(soil, track, slip), track, load, slip)


@dataclasses.dataclass(frozen=True)
class DingSlipSinkage(_Wrapper):
    """Slip-dependent sinkage exponent n(i) = n0 + n1 ``|i|`` (Ding et al. 2011 [1]_).

    A static (hashable) stress distribution: pass it as ``distribution=`` to
    :func:`jaxterra.steady_state` or :func:`jaxterra.performance_curve`. n0 is ``Soil.n``, n1
    is ``Soil.n1`` (0: the base distribution exactly).

    Parameters
    ----------
    base : the stress distribution that receives the slip-dependent soil (default
        :class:`jaxterra.WongReece`)
    reference_length : b_ref [m] of the dimensionless depth z / b_ref on which the exponent
        change acts (static; ``None``, the default: the gear width b, as in Reece's law that
        Ding et al. use). 1.0 applies n(i) to Bekker's law in SI units literally.
    """

    base: Any = WongReece()
    reference_length: float | None = None

    def __post_init__(self) -> None:
        _check_base("DingSlipSinkage", self.base)
        _static_number("DingSlipSinkage", "reference_length", self.reference_length, lo=0.0,
                       lo_open=True, unit="[m]")

    def soil_at(self, soil, gear, slip):
        """The plain-law soil at slip i: n' = n0 + n1 ``|i|``, (k_c, k_phi) b_ref^(-n1 ``|i|``).

        Parameters
        ----------
        soil : :class:`jaxterra.Soil`
        gear : running gear (its width is b_ref unless ``reference_length`` is set)
        slip : i [-]
        """
        law = Ding(n1=soil.n1, reference_length=self.reference_length)
        return dataclasses.replace(soil, pressure_sinkage=_replace_core(soil.pressure_sinkage, law))


@dataclasses.dataclass(frozen=True)
class SlipSinkageCoefficient(_Wrapper):
    """Slip-sinkage coefficient K_s = 1 + a ``|i|`` as slip-dependent moduli k K_s^(-n) (module doc,
    model 2; Lyasko [2]_, Reece [3]_). a is ``Soil.slip_sinkage`` (0: the base distribution).

    Parameters
    ----------
    base : the stress distribution that receives the slip-dependent soil (default Wong-Reece)
    """

    base: Any = WongReece()

    def __post_init__(self) -> None:
        _check_base("SlipSinkageCoefficient", self.base)

    def soil_at(self, soil, gear, slip):
        """The soil at slip i: k_c, k_phi scaled by K_s(i)^(-n), K_s = 1 + a ``|i|``.

        Parameters
        ----------
        soil : :class:`jaxterra.Soil`
        gear : running gear (unused; kept for the common interface)
        slip : i [-]
        """
        law = SlipSinkageRatio(a=soil.slip_sinkage, base=soil.pressure_sinkage)
        return dataclasses.replace(soil, pressure_sinkage=law)


# ----------------------------------------------------------------------------- tracks
def penetro_shear_weight(track, slip, displacement):
    """Weight w(i) = g(``|i|`` L / K_s) of the Penetro-Shear values at slip i [-] (module doc).

    Parameters
    ----------
    track : :class:`jaxterra.Track` (contact length L [m])
    slip : i [-]
    displacement : K_s, slip-sinkage displacement [m], > 0; ``inf`` gives w = 0 (plain)

    Returns
    -------
    w in [0, 1): 0 at zero slip, rising like ``|i|`` L / (2 K_s), toward 1 when ``|i|`` L >> K_s.
    """
    k = jnp.asarray(displacement)
    finite = jnp.isfinite(k) & (k > 0)
    x = jnp.where(finite, jnp.abs(slip) * track.length / jnp.where(finite, k, 1.0), 0.0)
    return slip_factor(x)


def _check_displacement(displacement):
    if isinstance(displacement, (int, float)) and math.isinf(displacement) and displacement > 0:
        return
    check_range("track_slip_sinkage_steady_state", "displacement", displacement, lo=0.0,
                lo_open=True, unit="[m] (inf: no slip sinkage)")


def track_slip_sinkage_steady_state(soil: Soil, psa: Soil, track, load, slip, *,
                                    displacement=None) -> OperatingPoint:
    """Track operating point with Chang & Baker's Penetro-Shear values as slip sinkage.

    The plain track model (:func:`jaxterra.track_steady_state`, Chang & Baker eqs. 1-4 [4]_) on
    the plate (Bevameter) soil at zero slip, moving toward the Penetro-Shear soil with the
    weight :func:`penetro_shear_weight`: thrust H, compaction plus bulldozing resistance,
    drawbar pull and sinkage are (1 - w) Bevameter + w Penetro-Shear.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` from plate and shear-ring tests (Bevameter): k_c, k_phi, n,
        c, phi, K
    psa : :class:`jaxterra.Soil` from the Penetro-Shear apparatus (k', n', c', phi'; its K is
        used for its thrust, give it the soil's K where none was measured)
    track : :class:`jaxterra.Track`
    load : W [N], > 0
    slip : i [-], in [-1, 1]
    displacement : K_s, slip-sinkage displacement [m], > 0 (traced values allowed); ``inf``
        (a Python float) gives the plain Bevameter model exactly; ``None`` (default): the
        soil's shear deformation modulus K, i.e. the soil reaches its Penetro-Shear state over
        the same shear displacement over which it mobilises its shear strength

    Returns
    -------
    :class:`jaxterra.OperatingPoint`; tractive efficiency DP (1 - i) / H of the blended
    values; status the worse of the two models' statuses.
    """
    displacement = soil.K if displacement is None else displacement
    _check_displacement(displacement)
    a = track_steady_state(soil, track, load, slip)
    b = track_steady_state(psa, track, load, slip)
    w = jnp.broadcast_to(penetro_shear_weight(track, a.slip, displacement),
                         jnp.shape(a.drawbar_pull))

    def mix(x, y):
        return (1.0 - w) * x + w * y

    h = mix(a.thrust, b.thrust)
    dp = mix(a.drawbar_pull, b.drawbar_pull)
    pos = h > 0
    te = jnp.where(pos, dp * (1.0 - a.slip) / jnp.where(pos, h, 1.0), 0.0)
    code = jnp.maximum(a.status, b.status).astype(jnp.int32)
    ok = code == _status.CONVERGED
    return dataclasses.replace(
        a, sinkage=mix(a.sinkage, b.sinkage), drawbar_pull=dp, torque=mix(a.torque, b.torque),
        thrust=h, motion_resistance=mix(a.motion_resistance, b.motion_resistance),
        tractive_efficiency=jnp.where(ok, te, 0.0), status=code)
