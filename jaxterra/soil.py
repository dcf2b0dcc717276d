"""The :class:`Soil` pytree: terrain parameters in SI units, validation and imperial converters.

Symbols (used once here, then freely in formulas):

================ ===================== ====================================================
field            unit                  meaning
================ ===================== ====================================================
c                [Pa]                  cohesion (Mohr-Coulomb)
phi              [rad]                 angle of internal shearing resistance, in [0, pi/2)
k_c              [N/m^(n+1)]           Bekker cohesive modulus of deformation
k_phi            [N/m^(n+2)]           Bekker frictional modulus of deformation
n                [-]                   sinkage exponent, > 0
K                [m]                   Janosi-Hanamoto shear deformation modulus, > 0
k_c_reece        [-]                   Reece's dimensionless cohesive modulus k_c' (optional)
k_phi_reece      [-]                   Reece's dimensionless frictional modulus k_phi' (optional)
unit_weight      [N/m^3]               soil unit weight gamma (optional; Reece, bulldozing)
k_unload         [N/m^3]               unloading/reloading stiffness k_u of Wong's law (optional)
n1               [-]                   slip-sinkage exponent slope, n(i) = n + n1 ``|i|`` (optional;
                                       Ding et al. 2011, :mod:`jaxterra.slip_sinkage`)
slip_sinkage     [-]                   slip-sinkage coefficient a, sinkage ratio 1 + a ``|i|``
                                       (optional; :mod:`jaxterra.slip_sinkage`), > -1
pressure_sinkage                       the pressure-sinkage law object (default
                                       :class:`jaxterra.laws.Bekker`); its own parameters
                                       are leaves, fitted by name as
                                       ``"pressure_sinkage.<field>"``
shear                                  the shear law object (default
                                       :class:`jaxterra.laws.JanosiHanamoto`)
================ ===================== ====================================================

Every contact model (rigid wheel, flexible tire, track, the vehicle's wheels) computes its
normal stress with ``soil.pressure_sinkage`` and its shear stress with ``soil.shear`` (see
:mod:`jaxterra.laws.base`), so a soil with another law runs on every running gear unchanged.

Optional fields default to ``0.0``, which every law that needs them documents as "not given"
(Reece with k_c' = k_phi' = 0 gives zero pressure; ``k_unload = 0`` means a rut that does not
rebound; ``n1 = slip_sinkage = 0`` makes every slip-sinkage model the plain one). Concrete
values are validated at construction; traced values (inside ``jit``, ``vmap`` or ``grad``)
pass through unchecked, as the package's two-level error convention requires.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ._checks import Range, check_fields, check_range, in_domain, is_concrete
from ._pytree import pytree_dataclass
from .laws.base import PressureSinkageLaw, ShearLaw
from .laws.pressure_sinkage import Bekker, bekker_modulus
from .laws.shear import JanosiHanamoto

__all__ = ["Soil", "SOIL_DOMAIN", "LB_PER_IN2_TO_PA", "INCH", "POUND_FORCE", "is_concrete"]

#: one inch [m]
INCH = 0.0254
#: one pound-force [N]
POUND_FORCE = 4.4482216152605
#: one psi [Pa]
LB_PER_IN2_TO_PA = POUND_FORCE / INCH**2


#: the documented domain of every numeric field of :class:`Soil` (checked at construction for
#: concrete values, and as a traced mask by every solver: outside it a result is INVALID)
SOIL_DOMAIN = {
    "c": Range(lo=0.0, unit="[Pa]"),
    "phi": Range(lo=0.0, hi=math.pi / 2, hi_open=True, unit="[rad] (0 to 90 deg, 90 excluded)"),
    "k_c": Range(unit="[N/m^(n+1)]"),
    "k_phi": Range(unit="[N/m^(n+2)]"),
    "n": Range(lo=0.0, lo_open=True, unit="[-]"),
    "K": Range(lo=0.0, lo_open=True, unit="[m]"),
    "k_c_reece": Range(unit="[-]"),
    "k_phi_reece": Range(unit="[-]"),
    "unit_weight": Range(lo=0.0, unit="[N/m^3]"),
    "k_unload": Range(lo=0.0, unit="[N/m^3]"),
    "n1": Range(unit="[-]"),
    "slip_sinkage": Range(lo=-1.0, lo_open=True, unit="[-]"),
}


@pytree_dataclass
@dataclasses.dataclass(frozen=True)
class Soil:
    """Terrain parameters (SI). See the module docstring for units and symbols.

    Parameters
    ----------
    c : cohesion [Pa], >= 0
    phi : internal friction angle [rad], in [0, pi/2)
    k_c : Bekker cohesive modulus [N/m^(n+1)]
    k_phi : Bekker frictional modulus [N/m^(n+2)]
    n : sinkage exponent [-], > 0
    K : shear deformation modulus [m], > 0
    k_c_reece, k_phi_reece : Reece's dimensionless moduli [-] (optional, default 0)
    unit_weight : soil unit weight [N/m^3] (optional, default 0)
    k_unload : unloading/reloading stiffness [N/m^3] (optional, default 0: no rebound)
    n1 : slip-sinkage exponent slope [-] (optional, default 0; n + n1 > 0)
    slip_sinkage : slip-sinkage coefficient [-] (optional, default 0; > -1)
    pressure_sinkage : a :class:`jaxterra.laws.base.PressureSinkageLaw` (default Bekker)
    shear : a :class:`jaxterra.laws.base.ShearLaw` (default Janosi-Hanamoto)

    Examples
    --------
    >>> Soil(c=1.04e3, phi=0.4887, k_c=0.99e3, k_phi=1528.43e3, n=1.1, K=0.025)  # doctest: +SKIP
    """

    c: Any
    phi: Any
    k_c: Any
    k_phi: Any
    n: Any
    K: Any
    k_c_reece: Any = 0.0
    k_phi_reece: Any = 0.0
    unit_weight: Any = 0.0
    k_unload: Any = 0.0
    n1: Any = 0.0
    slip_sinkage: Any = 0.0
    pressure_sinkage: Any = Bekker()
    shear: Any = JanosiHanamoto()

    def __post_init__(self) -> None:
        if not isinstance(self.pressure_sinkage, PressureSinkageLaw):
            raise ValueError(f"Soil.pressure_sinkage = {self.pressure_sinkage!r} is not a "
                             "pressure-sinkage law (a jaxterra.laws.base.PressureSinkageLaw)")
        if not isinstance(self.shear, ShearLaw):
            raise ValueError(f"Soil.shear = {self.shear!r} is not a shear law (a "
                             "jaxterra.laws.base.ShearLaw)")
        check_fields("Soil", self, SOIL_DOMAIN)
        if is_concrete(self.n) and is_concrete(self.n1):
            check_range("Soil", "n + n1", np.asarray(self.n, float) + np.asarray(self.n1, float),
                        lo=0.0, lo_open=True, unit="[-] (the exponent at full slip)")

    def in_domain(self, width=None):
        """Traced: True where every field is finite and in its documented domain
        (:data:`SOIL_DOMAIN`, n + n1 > 0), where the laws accept the soil and, given a loading
        width b [m], where the pressure-sinkage law is positive (Bekker: k_c/b + k_phi > 0)."""
        ok = in_domain(self, SOIL_DOMAIN) & (self.n + self.n1 > 0)
        ok = ok & self.pressure_sinkage.valid(self, width) & self.shear.valid(self)
        for leaf in jax.tree_util.tree_leaves((self.pressure_sinkage, self.shear)):
            ok = ok & jnp.isfinite(leaf)
        return ok

    # ------------------------------------------------------------------ helpers
    def replace(self, **changes: Any) -> Soil:
        """A copy with some fields changed (validated like the constructor)."""
        return dataclasses.replace(self, **changes)

    def modulus(self, width: Any) -> Any:
        """Bekker's combined modulus k = k_c/b + k_phi [N/m^(n+2)] for plate/wheel width b [m]."""
        return bekker_modulus(width, self.k_c, self.k_phi)

    @property
    def phi_deg(self) -> Any:
        """phi in degrees [deg]."""
        return self.phi * (180.0 / math.pi)

    @classmethod
    def from_imperial(
        cls,
        *,
        c_psi: float,
        phi_deg: float,
        k_c: float,
        k_phi: float,
        n: float,
        K_in: float,
        unit_weight_pcf: float = 0.0,
        k_c_reece: float = 0.0,
        k_phi_reece: float = 0.0,
        k_unload_pci: float = 0.0,
        n1: float = 0.0,
        slip_sinkage: float = 0.0,
    ) -> Soil:
        """Build a soil from values printed in imperial units, as the seed papers print them.

        Parameters
        ----------
        c_psi : cohesion [psi]
        phi_deg : friction angle [deg]
        k_c : [lb/in^(n+1)]
        k_phi : [lb/in^(n+2)]
        n : sinkage exponent [-]
        K_in : shear deformation modulus [in]
        unit_weight_pcf : unit weight [lb/ft^3]
        k_unload_pci : unloading stiffness [lb/in^3]
        n1, slip_sinkage : slip-sinkage coefficients [-] (dimensionless, passed unchanged)
        """
        check_range("Soil", "n", n, lo=0.0, lo_open=True, unit="[-]")
        return cls(
            c=c_psi * LB_PER_IN2_TO_PA,
            phi=math.radians(phi_deg),
            k_c=k_c * POUND_FORCE / INCH ** (n + 1.0),
            k_phi=k_phi * POUND_FORCE / INCH ** (n + 2.0),
            n=n,
            K=K_in * INCH,
            k_c_reece=k_c_reece,
            k_phi_reece=k_phi_reece,
            unit_weight=unit_weight_pcf * POUND_FORCE / (12 * INCH) ** 3,
            k_unload=k_unload_pci * POUND_FORCE / INCH**3,
            n1=n1,
            slip_sinkage=slip_sinkage,
        )

    def to_imperial(self) -> dict[str, float]:
        """The inverse of :meth:`from_imperial` (concrete values only): a dict of floats."""
        n = float(self.n)
        return {
            "c_psi": float(self.c) / LB_PER_IN2_TO_PA,
            "phi_deg": math.degrees(float(self.phi)),
            "k_c": float(self.k_c) * INCH ** (n + 1.0) / POUND_FORCE,
            "k_phi": float(self.k_phi) * INCH ** (n + 2.0) / POUND_FORCE,
            "n": n,
            "K_in": float(self.K) / INCH,
            "unit_weight_pcf": float(self.unit_weight) * (12 * INCH) ** 3 / POUND_FORCE,
            "k_c_reece": float(self.k_c_reece),
            "k_phi_reece": float(self.k_phi_reece),
            "k_unload_pci": float(self.k_unload) * INCH**3 / POUND_FORCE,
            "n1": float(self.n1),
            "slip_sinkage": float(self.slip_sinkage),
        }
