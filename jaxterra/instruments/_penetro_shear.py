"""Penetro-Shear apparatus: stresses (Chang & Baker 1973, eqs. 16-17) and c', phi'
(interval method and references: :mod:`jaxterra.instruments`)."""

from __future__ import annotations

import dataclasses
import math

import jax.numpy as jnp
import numpy as np

from ._stats import _covariance, t_quantile_975

__all__ = ['penetro_shear_stresses', 'ShearStrengthFit', 'penetro_shear_strength']


# ------------------------------------------------------------------ Penetro-Shear, eqs. 16-17
def penetro_shear_stresses(thrust, plate_force, plate_radius, shaft_radius, helix_angle):
    """Shear and normal stress under the Penetro-Shear plate, eqs. (16)-(17) of [1]_.

    The thrust F_t on the helically grooved shaft splits into the vertical force F' that reaches
    the plate and a part that turns the shaft: T = r (F_t - F') cot theta. With a uniform shear
    stress over the plate, T = (2/3) pi R^3 s_h, so

        s_h = (3 r / (2 pi R^3)) cot(theta) (F_t - F')            (16)
        f = F' / (pi R^2)                                          (17)

    (The OCR leaves eq. 17's force symbol unclear; the normal stress on the soil is the force
    measured at the plate, F', since F_t - F' is spent on the helix.)

    Parameters
    ----------
    thrust : F_t, vertical thrust applied to the shaft [N]
    plate_force : F', vertical force measured at the plate [N]
    plate_radius : R [m]
    shaft_radius : r, radius of the helical shaft [m]
    helix_angle : theta, helix angle of the groove [rad]

    Returns
    -------
    (shear, normal) : s_h [Pa], f [Pa]
    """
    shear = 3.0 * shaft_radius / (2.0 * jnp.pi * plate_radius**3) / jnp.tan(helix_angle) * (
        thrust - plate_force)
    normal = plate_force / (jnp.pi * plate_radius**2)
    return shear, normal


@dataclasses.dataclass(frozen=True)
class ShearStrengthFit:
    """Linear fit s = c + f tan(phi) of shear against normal stress.

    Attributes
    ----------
    c : cohesion (developed c' for Penetro-Shear data) [Pa]
    phi : friction angle (developed phi') [rad]
    c_stderr : [Pa]; tan_phi_stderr : [-]
    c_ci95, phi_ci95 : 95 % intervals [Pa], [rad]
    residuals : s_measured - s_fitted [Pa]
    rms : root mean square residual [Pa]
    """

    c: float
    phi: float
    c_stderr: float
    tan_phi_stderr: float
    c_ci95: tuple
    phi_ci95: tuple
    residuals: np.ndarray
    rms: float

    def __str__(self) -> str:
        return (f"c = {self.c:.4g} Pa [{self.c_ci95[0]:.4g}, {self.c_ci95[1]:.4g}], "
                f"phi = {math.degrees(self.phi):.2f} deg "
                f"[{math.degrees(self.phi_ci95[0]):.2f}, {math.degrees(self.phi_ci95[1]):.2f}], "
                f"rms residual {self.rms:.3g} Pa")


def penetro_shear_strength(normal, shear) -> ShearStrengthFit:
    """c' and phi' from Penetro-Shear (or any) shear-normal stress pairs, least squares.

    Parameters
    ----------
    normal : f [Pa], at least 3 points
    shear : s_h [Pa]
    """
    f = np.asarray(normal, dtype=float).ravel()
    s = np.asarray(shear, dtype=float).ravel()
    if f.size != s.size or f.size < 3:
        raise ValueError(f"penetro_shear_strength needs >= 3 (normal, shear) pairs, got {f.size}")
    jac = np.stack([np.ones_like(f), f], axis=1)
    coef, *_ = np.linalg.lstsq(jac, s, rcond=None)
    resid = s - jac @ coef
    cov, dof, rss = _covariance(jac, resid, 2)
    t = t_quantile_975(dof)
    se = np.sqrt(np.diag(cov))
    c, tphi = float(coef[0]), float(coef[1])
    return ShearStrengthFit(
        c=c, phi=math.atan(tphi), c_stderr=float(se[0]), tan_phi_stderr=float(se[1]),
        c_ci95=(c - t * se[0], c + t * se[0]),
        phi_ci95=(math.atan(tphi - t * se[1]), math.atan(tphi + t * se[1])),
        residuals=resid, rms=math.sqrt(rss / f.size))


