"""Pressure-sinkage laws [Pa] as functions of sinkage z [m].

Two forms of each law: a plain function of explicit parameters (``bekker(z, width, k_c, k_phi,
n)``, pvlib style) and a law object of the :class:`~jaxterra.laws.base.PressureSinkageLaw`
interface (``Bekker()(soil, width, z, slip)``) that the contact models call; the object's
``__call__`` is the function, so each law is written once. Law objects: :class:`Bekker` (the
default of every :class:`jaxterra.Soil`), :class:`Reece`, :class:`SelaEhrlich`, :class:`Ding`
(slip-dependent exponent) and :class:`SlipSinkageRatio` (slip-sinkage coefficient).

All functions are pure, broadcast over their arguments, return 0 for z <= 0 and have finite
values and gradients at z = 0 (see :mod:`jaxterra._math`).

References
----------
.. [1] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. Univ. of Michigan Press.
.. [2] Reece, A. R. (1965). Principles of soil-vehicle mechanics. Proc. Inst. Mech. Eng. 180(2A).
.. [3] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, sections 2.2-2.3.
.. [4] Sela, A. D. and Ehrlich, I. R. (1971). Load support capability of flat plates of various
       shapes in soils. SAE Paper 710178; as quoted in Miszklevitz (1973), Davidson Laboratory
       report R-1689, eq. (2).
"""

from __future__ import annotations

import dataclasses

import jax.numpy as jnp

from .._checks import check_range
from .._math import pos_pow, safe_div, safe_pow
from .base import PressureSinkageLaw, law

__all__ = ["bekker", "bekker_modulus", "bekker_sinkage", "reece", "sela_ehrlich", "unloading",
           "wong_unloading_stiffness", "Bekker", "Reece", "SelaEhrlich", "Ding",
           "SlipSinkageRatio"]


def bekker_modulus(width, k_c, k_phi):
    """Bekker's combined modulus k = k_c / b + k_phi [N/m^(n+2)] for a width b [m]."""
    return k_c / width + k_phi


def bekker(z, width, k_c, k_phi, n):
    """Bekker's pressure-sinkage law p = (k_c/b + k_phi) z^n, eq. (1) of Chang & Baker (1973).

    Parameters
    ----------
    z : sinkage [m]; p = 0 for z <= 0
    width : smaller dimension b of the loading area [m], > 0
    k_c : cohesive modulus [N/m^(n+1)]
    k_phi : frictional modulus [N/m^(n+2)]
    n : sinkage exponent [-]

    Returns
    -------
    p : pressure [Pa]
    """
    return bekker_modulus(width, k_c, k_phi) * pos_pow(z, n)


def bekker_sinkage(p, width, k_c, k_phi, n):
    """Inverse of :func:`bekker`: z = (p / k)^(1/n), eq. (4) of Chang & Baker (1973) [m]."""
    return safe_pow(p / bekker_modulus(width, k_c, k_phi), 1.0 / n)


def _power_law(k, n):
    """z -> k z^n (0 for z <= 0): a law's curve at one width and slip (``at``)."""
    return lambda z: k * pos_pow(z, n)


def reece(z, width, c, unit_weight, k_c_reece, k_phi_reece, n):
    """Reece's pressure-sinkage law p = (c k_c' + gamma b k_phi') (z/b)^n (Reece 1965).

    Parameters
    ----------
    z : sinkage [m]
    width : plate or wheel width b [m]
    c : cohesion [Pa]
    unit_weight : gamma [N/m^3]
    k_c_reece, k_phi_reece : dimensionless moduli k_c', k_phi' [-]
    n : sinkage exponent [-]
    """
    return _reece_modulus(width, c, unit_weight, k_c_reece, k_phi_reece) * pos_pow(z / width, n)


def _reece_modulus(width, c, unit_weight, k_c_reece, k_phi_reece):
    """Reece's k' = c k_c' + gamma b k_phi' [Pa] at the width b."""
    return c * k_c_reece + unit_weight * width * k_phi_reece


def sela_ehrlich(z, hydraulic_radius, p0, p1, k0, k1, n, compaction=0.0):
    """Sela & Ehrlich's (1971) modification of Bekker's law, eq. (2) of Miszklevitz (1973).

    p = (p0 + p1 / R_h) + (k0 + k1 / R_h) (z + I)^n   for z > 0, else 0

    The OCR of eq. (2) is damaged; this reading keeps the paper's list of symbols: an initial
    bearing capacity independent of plate shape (p0 [Pa]) and one that scales with the plate's
    shape through its hydraulic radius R_h = area / perimeter (p1 [Pa m]), a strength modulus
    independent of shape (k0 [N/m^(n+2)]) and one dependent on it (k1 [N/m^(n+1)]), and a degree
    of compaction I [m] from previous loads, entered as an offset of sinkage. With
    p0 = p1 = I = 0 it reduces to Bekker's law on a long strip (R_h = b/2):
    ``sela_ehrlich(z, b/2, 0, 0, k_phi, k_c/2, n) == bekker(z, b, k_c, k_phi, n)``.

    Parameters
    ----------
    z : sinkage [m]
    hydraulic_radius : R_h = A / P of the plate [m] (b/2 for a long strip of width b)
    p0 : [Pa], p1 : [Pa m], k0 : [N/m^(n+2)], k1 : [N/m^(n+1)], n : [-], compaction : I [m]
    """
    inv_rh = 1.0 / hydraulic_radius
    pressure = (p0 + p1 * inv_rh) + (k0 + k1 * inv_rh) * pos_pow(z + compaction, n)
    return jnp.where(z > 0, pressure, 0.0)


def wong_unloading_stiffness(z_max, k0, A_u):
    """Wong's unloading/reloading stiffness k_u = k0 + A_u z_u [N/m^3] (Wong 2008, eq. 2.39)."""
    return k0 + A_u * z_max


def unloading(z, z_max, p_max, k_unload):
    """Pressure on unloading or reloading below a previous maximum sinkage (Wong 2008).

    p = p_u - k_u (z_u - z) for z < z_u (clipped at 0: soil carries no tension); for
    z >= z_u the caller continues on the virgin loading law. ``k_unload = 0`` models a rut that
    does not rebound at all: pressure falls to zero at once when the wheel rises.

    Parameters
    ----------
    z : current sinkage [m], measured from the original surface
    z_max : previous maximum sinkage z_u [m]
    p_max : pressure p_u reached at z_u [Pa]
    k_unload : unloading/reloading stiffness k_u [N/m^3] (>= 0)

    Returns
    -------
    p : pressure [Pa] (valid for z <= z_max)
    """
    elastic = p_max - k_unload * (z_max - z)
    rebounding = k_unload > 0
    return jnp.where(rebounding & (z > 0), jnp.maximum(elastic, 0.0), 0.0)


# ----------------------------------------------------------------------------- law objects
@law
class Bekker(PressureSinkageLaw):
    """Bekker's law p = (k_c/b + k_phi) z^n on the soil's k_c, k_phi, n (:func:`bekker`).

    No parameters of its own; the default ``Soil.pressure_sinkage``. Closed-form inverse
    z = (p/k)^(1/n) and work k z^(n+1) / (n+1).
    """

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m] under a width b [m] (slip unused)."""
        return bekker(sinkage, width, soil.k_c, soil.k_phi, soil.n)

    def at(self, soil, width, slip=0.0):
        """z -> k z^n [Pa], k = k_c/b + k_phi formed once (slip unused)."""
        return _power_law(bekker_modulus(width, soil.k_c, soil.k_phi), soil.n)

    def valid(self, soil, width=None):
        """k = k_c/b + k_phi > 0 (given a width b)."""
        return True if width is None else bekker_modulus(width, soil.k_c, soil.k_phi) > 0

    def sinkage(self, soil, width, pressure, slip=0.0, **_):
        """z = (p / k)^(1/n) [m]."""
        return bekker_sinkage(pressure, width, soil.k_c, soil.k_phi, soil.n)

    def work(self, soil, width, sinkage, slip=0.0):
        """k z^(n+1) / (n+1) [N/m]."""
        k = bekker_modulus(width, soil.k_c, soil.k_phi)
        return k * pos_pow(sinkage, soil.n + 1.0) / (soil.n + 1.0)


@law
class Reece(PressureSinkageLaw):
    """Reece's law p = (c k_c' + gamma b k_phi') (z/b)^n (:func:`reece`) on the soil's c,
    ``k_c_reece``, ``k_phi_reece``, ``unit_weight`` and n. No parameters of its own."""

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m] under a width b [m] (slip unused)."""
        return reece(sinkage, width, soil.c, soil.unit_weight, soil.k_c_reece, soil.k_phi_reece,
                     soil.n)

    def at(self, soil, width, slip=0.0):
        """z -> k' (z/b)^n [Pa], k' = c k_c' + gamma b k_phi' formed once (slip unused)."""
        k, n = self._modulus(soil, width), soil.n
        return lambda z: k * pos_pow(z / width, n)

    @staticmethod
    def _modulus(soil, width):
        return _reece_modulus(width, soil.c, soil.unit_weight, soil.k_c_reece, soil.k_phi_reece)

    def valid(self, soil, width=None):
        """k' = c k_c' + gamma b k_phi' > 0 (given a width b)."""
        if width is None:
            return True
        return self._modulus(soil, width) > 0

    def sinkage(self, soil, width, pressure, slip=0.0, **_):
        """z = b (p / k')^(1/n), k' = c k_c' + gamma b k_phi' [m]."""
        return width * pos_pow(safe_div(pressure, self._modulus(soil, width)), 1.0 / soil.n)


@law
class SelaEhrlich(PressureSinkageLaw):
    """The Sela-Ehrlich law (:func:`sela_ehrlich`) on a strip of width b (R_h = b/2), with the
    soil's n.

    Parameters
    ----------
    p0 : [Pa], p1 : [Pa m], k0 : [N/m^(n+2)], k1 : [N/m^(n+1)], compaction : I [m]
        (see :func:`sela_ehrlich`; p0 = p1 = I = 0, k0 = k_phi, k1 = k_c/2 is Bekker's law)
    """

    p0: object = 0.0
    p1: object = 0.0
    k0: object = 0.0
    k1: object = 0.0
    compaction: object = 0.0

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m] under a strip of width b [m] (slip unused)."""
        return sela_ehrlich(sinkage, 0.5 * width, self.p0, self.p1, self.k0, self.k1, soil.n,
                            self.compaction)


@law
class Ding(PressureSinkageLaw):
    """Bekker's law with a slip-dependent exponent n(i) = n + n1 ``|i|`` (Ding et al. 2011).

    Ding et al. write it on Reece's dimensionless depth z/b; with the moduli at their plate
    values this is p = [k b_ref^(-n1 ``|i|``)] z^(n + n1 ``|i|``), b_ref the gear width unless
    ``reference_length`` is given (the result is then the same in any unit system). n1 = 0 is
    :class:`Bekker`.

    Parameters
    ----------
    n1 : slope of the exponent with slip magnitude [-]
    reference_length : b_ref [m] (static; ``None``: the width b)
    """

    n1: object = 0.0
    reference_length: object = dataclasses.field(default=None, metadata=dict(static=True))

    def __post_init__(self) -> None:
        check_range("Ding", "n1", self.n1, unit="[-]")
        if self.reference_length is not None:
            check_range("Ding", "reference_length", self.reference_length, lo=0.0, lo_open=True,
                        unit="[m]")

    def valid(self, soil, width=None):
        """n + n1 > 0 (the exponent at full slip) and k_c/b + k_phi > 0 (given a width b)."""
        ok = soil.n + self.n1 > 0
        return ok if width is None else ok & (bekker_modulus(width, soil.k_c, soil.k_phi) > 0)

    def _parts(self, width, soil, slip):
        b_ref = width if self.reference_length is None else self.reference_length
        dn = self.n1 * jnp.abs(slip)
        return soil.n + dn, jnp.exp(-dn * jnp.log(b_ref))

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m], width b [m] and slip i [-]."""
        n, scale = self._parts(width, soil, slip)
        return bekker(sinkage, width, soil.k_c * scale, soil.k_phi * scale, n)

    def at(self, soil, width, slip=0.0):
        """z -> k(i) z^n(i) [Pa], the modulus and exponent at slip i formed once."""
        n, scale = self._parts(width, soil, slip)
        return _power_law(bekker_modulus(width, soil.k_c * scale, soil.k_phi * scale), n)

    def sinkage(self, soil, width, pressure, slip=0.0, **_):
        """z = (p / k(i))^(1/n(i)) [m]."""
        n, scale = self._parts(width, soil, slip)
        return bekker_sinkage(pressure, width, soil.k_c * scale, soil.k_phi * scale, n)

    def work(self, soil, width, sinkage, slip=0.0):
        """k(i) z^(n(i)+1) / (n(i)+1) [N/m]."""
        n, scale = self._parts(width, soil, slip)
        k = bekker_modulus(width, soil.k_c, soil.k_phi) * scale
        return k * pos_pow(sinkage, n + 1.0) / (n + 1.0)


@law
class SlipSinkageRatio(PressureSinkageLaw):
    """A law under a slip-sinkage coefficient K_s(i) = 1 + a ``|i|``: p(z) = base(z / K_s); for
    Bekker's law (the default base) p = k (z / K_s)^n.

    K_s is the ratio of the sinkage at slip i to the static sinkage at the same pressure (the
    quantity Lyasko 2010 analyses), taken linear in the slip magnitude and realised, as Reece
    (1965) makes the moduli depend on slip, by moduli k K_s^(-n): a plate sinks exactly K_s
    times deeper than at zero slip. a = 0 is :class:`Bekker`.

    Parameters
    ----------
    a : slip-sinkage coefficient [-], > -1
    base : the law whose sinkage is stretched (default :class:`Bekker`; e.g. :class:`Ding`)
    """

    a: object = 0.0
    base: object = Bekker()

    def __post_init__(self) -> None:
        check_range("SlipSinkageRatio", "a", self.a, lo=-1.0, lo_open=True, unit="[-]")

    def valid(self, soil, width=None):
        """a > -1 and k_c/b + k_phi > 0 (given a width b)."""
        return (self.a > -1.0) & self.base.valid(soil, width)

    def ratio(self, slip):
        """K_s(i) = 1 + a ``|i|`` [-] (kept > 0)."""
        ks = 1.0 + self.a * jnp.abs(slip)
        return jnp.where(ks > 0, ks, 1.0)

    def __call__(self, soil, width, sinkage, slip=0.0):
        """p [Pa] at sinkage z [m], width b [m] and slip i [-]."""
        return self.base(soil, width, sinkage / self.ratio(slip), slip)

    def at(self, soil, width, slip=0.0):
        """z -> base(z / K_s) [Pa], the base law's curve at slip i (``base.at``)."""
        base, ks = self.base.at(soil, width, slip), self.ratio(slip)
        return lambda z: base(z / ks)

    def sinkage(self, soil, width, pressure, slip=0.0, **kwargs):
        """z = K_s z_base(p) [m]."""
        return self.ratio(slip) * self.base.sinkage(soil, width, pressure, slip, **kwargs)

    def work(self, soil, width, sinkage, slip=0.0):
        """K_s W_base(z / K_s) [N/m] (the base law's work, stretched)."""
        ks = self.ratio(slip)
        return ks * self.base.work(soil, width, sinkage / ks, slip)
