"""Sinkage by excavation that saturates with slip: :class:`SaturatingSlipSinkage`.

A driven wheel in dry sand sinks deeper as it slips: it digs, carrying soil backwards from
under itself, besides compacting it. Measured slip sinkage grows fast at small slip and levels
off at large slip (Lyasko 2010 analyses the slip-sinkage ratio K_s = z(i) / z(0) at equal
load; the measured wheel data of Ding et al. 2011 show the same saturation), which a ratio
linear in slip (:class:`~jaxterra.laws.SlipSinkageRatio`) cannot follow. This law takes

    K_s(i) = 1 + a (1 - exp(-|i| / i_s))                                             (1)

rising from 1 at zero slip with slope a / i_s and saturating at 1 + a for ``|i|`` >> i_s, and
realises it as Reece (1965) makes the moduli depend on slip: Bekker's law with moduli
k K_s^(-n), p = k (z / K_s)^n, so a plate (or a wheel's rim element) sinks exactly K_s times
deeper than at zero slip under the same pressure.

Eq. (1) is an empirical saturating form chosen here to follow that observed shape (an
exponential approach to a plateau, two parameters); it is not a transcription of a published
equation, and its parameters a and i_s are fitted, not derived from soil properties.
a = 0 is :class:`~jaxterra.laws.Bekker`.

References
----------
.. [1] Lyasko, M. (2010). Slip sinkage effect in soil-vehicle mechanics. J. Terramechanics
       47(1), 21-31.
.. [2] Ding, L., Gao, H., Deng, Z. et al. (2011). Experimental study and analysis on
       driving wheels' performance for planetary exploration rovers moving in deformable soil.
       J. Terramechanics 48(1), 27-45.
.. [3] Reece, A. R. (1965). Principles of soil-vehicle mechanics. Proc. Inst. Mech. Eng.
       180(2A).
"""

from __future__ import annotations

import jax.numpy as jnp

from .._checks import check_range
from .._math import pos_pow
from .base import PressureSinkageLaw, law
from .pressure_sinkage import _power_law, bekker, bekker_modulus, bekker_sinkage

__all__ = ["SaturatingSlipSinkage"]


@law
class SaturatingSlipSinkage(PressureSinkageLaw):
    """Bekker's law under the saturating slip-sinkage ratio K_s(i) of eq. (1):
    p = k (z / K_s)^n, K_s = 1 + a (1 - exp(-``|i|`` / i_s)).

    Parameters
    ----------
    a : rise of the slip-sinkage ratio at full saturation [-], > -1 (K_s -> 1 + a)
    slip_scale : i_s, the slip over which it saturates [-], > 0
    """

    a: object = 0.0
    slip_scale: object = 0.2

    def __post_init__(self) -> None:
        check_range("SaturatingSlipSinkage", "a", self.a, lo=-1.0, lo_open=True, unit="[-]")
        check_range("SaturatingSlipSinkage", "slip_scale", self.slip_scale, lo=0.0,
                    lo_open=True, unit="[-]")

    def valid(self, soil, width=None):
        """a > -1, i_s > 0 and k_c/b + k_phi > 0 (given a width b)."""
        ok = (self.a > -1.0) & (self.slip_scale > 0)
        return ok if width is None else ok & (bekker_modulus(width, soil.k_c, soil.k_phi) > 0)

    def ratio(self, slip):
        """K_s(i) = 1 + a (1 - exp(-``|i|`` / i_s)) [-] (kept > 0), eq. (1)."""
        s = jnp.where(self.slip_scale > 0, self.slip_scale, 1.0)
        ks = 1.0 + self.a * (1.0 - jnp.exp(-jnp.abs(slip) / s))
        return jnp.where(ks > 0, ks, 1.0)

    def _scale(self, soil, slip):
        """K_s(i)^(-n) [-], the factor on both moduli."""
        return jnp.exp(-soil.n * jnp.log(self.ratio(slip)))

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m], width b [m] and slip i [-]."""
        scale = self._scale(soil, slip)
        return bekker(sinkage, width, soil.k_c * scale, soil.k_phi * scale, soil.n)

    def at(self, soil, width, slip=0.0):
        """z -> k K_s^(-n) z^n [Pa], the modulus at slip i formed once."""
        scale = self._scale(soil, slip)
        return _power_law(bekker_modulus(width, soil.k_c * scale, soil.k_phi * scale), soil.n)

    def sinkage(self, soil, width, pressure, slip=0.0, **_):
        """z = K_s (p / k)^(1/n) [m]."""
        return self.ratio(slip) * bekker_sinkage(pressure, width, soil.k_c, soil.k_phi, soil.n)

    def work(self, soil, width, sinkage, slip=0.0):
        """k K_s^(-n) z^(n+1) / (n+1) [N/m]."""
        k = bekker_modulus(width, soil.k_c, soil.k_phi)
        scale = self._scale(soil, slip)
        return k * scale * pos_pow(sinkage, soil.n + 1.0) / (soil.n + 1.0)
