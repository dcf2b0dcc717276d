"""Contact geometry shared by the wheel models: entry angle, the Wong-Reece rear mapping, and
1 - cos and x - sin of patch angles without cancellation.

Angles theta are measured from the downward vertical through the axle, positive forward.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp

from .._math import atan2, horner, safe_div

__all__ = ["entry_angle", "rear_to_front", "front_to_rear", "vers_xms", "cos_sin"]


def entry_angle(radius, sinkage):
    """theta1 = arccos(1 - z0/r) = 2 arcsin(sqrt(z0 / (2 r))) [rad], 0 for z0 <= 0, pi for z0 >= 2r.

    Parameters
    ----------
    radius : r [m]
    sinkage : z0 [m]

    Evaluated as 2 atan2(sqrt(h), sqrt(1 - h)), h = z0 / 2r (:func:`jaxterra._math.atan2`).
    """
    h = jnp.asarray(sinkage) / (2.0 * radius)
    inside = (h > 0) & (h < 1)
    hs = jnp.where(inside, h, 0.25)
    angle = 2.0 * atan2(jnp.sqrt(hs), jnp.sqrt(1.0 - hs))  # 2 arcsin(sqrt(h))
    return jnp.where(inside, angle, jnp.where(h >= 1, math.pi, 0.0))


def rear_to_front(theta, theta1, theta_m, theta2):
    """Equivalent front angle of a rear angle (Wong-Reece)."""
    return theta1 - safe_div(theta - theta2, theta_m - theta2) * (theta1 - theta_m)


def front_to_rear(theta_f, theta1, theta_m, theta2):
    """Rear angle whose equivalent front angle is theta_f (inverse of :func:`rear_to_front`)."""
    return theta2 + safe_div(theta1 - theta_f, theta1 - theta_m) * (theta_m - theta2)


# 1 - cos x = x^2 V(x^2) and x - sin x = x^3 S(x^2). In float32, V and S are degree-5
# polynomials in u = x^2 fitted for least maximum relative error on 0 <= u <= pi^2 (Lawson's
# iteration on 600 Chebyshev points): truncation 1.4e-8 and 2.3e-9 relative, below float32
# rounding; evaluated in float32 both stay within 2.5e-7 (4 ulp) of the float64 values on
# |x| <= pi, as the 10-term Taylor sums did (tests/test_geometry.py), at 6 multiply-adds
# instead of 10. Float64: 1 - cos x = 2 sin^2(x/2) and the Taylor sum of x - sin x, 14 terms
# (below 1e-16 on |x| <= pi).
_VERS_COEFFS = (0.49999999307098181, -0.041666622201394464, 0.0013888407435301709,
                -2.4782018052048684e-05, 2.7190218764931781e-07, -1.7624835828073316e-09)
_XMS_COEFFS = (0.16666666627778617, -0.0083333306907043009, 0.0001984097190899884,
               -2.7544841854474292e-06, 2.4812716754267302e-08, -1.3904083573540608e-10)
_XMS_COEFFS_64 = tuple((-1.0) ** k / math.factorial(2 * k + 3) for k in range(14))


@jax.custom_jvp
def vers_xms(x):
    """(1 - cos x, x - sin x) for |x| <= pi, both without cancellation at small x.

    Differences of these between two angles of a patch are what the stresses need: the rim's
    depth below its entry surface, r (cos theta - cos theta1) = r (vers theta1 - vers theta),
    and the shear displacement's (theta1 - theta) - (sin theta1 - sin theta) =
    xms theta1 - xms theta; written with cosines and sines they cancel (in float32, cos theta1
    rounds to 1 at z0/r below about 1e-7). cos x = 1 - vers x, sin x = x - xms x.

    Derivatives by the identities d vers = sin x dx, d xms = vers x dx (two products, where
    differentiating the series would cost three times the series).
    """
    x2 = x * x
    if jnp.result_type(x) == jnp.float64:
        h = jnp.sin(0.5 * x)
        return 2.0 * h * h, x * x2 * horner(_XMS_COEFFS_64, x2)
    return x2 * horner(_VERS_COEFFS, x2), x * x2 * horner(_XMS_COEFFS, x2)


@vers_xms.defjvp
def _vers_xms_jvp(primals, tangents):
    (x,), (dx,) = primals, tangents
    vers, xms = vers_xms(x)
    return (vers, xms), ((x - xms) * dx, vers * dx)


#: 2 pi in two parts for the range reduction of :func:`cos_sin` (Cody and Waite): the first has
#: 9 significant bits, so k times it is exact in float32 for |k| < 2^15
_TWO_PI_HI, _TWO_PI_LO = 6.28125, 2.0 * math.pi - 6.28125


def cos_sin(x):
    """(cos x, sin x) of any angle x [rad]; in float32 from :func:`vers_xms` after reducing x to
    [-pi, pi] (cos = 1 - vers, sin = x - xms), in float64 ``jnp.cos`` and ``jnp.sin``.

    XLA's CPU ``sin`` and ``cos`` in float32 are not vectorised where they stand alone: 5 ns per
    element for the pair on 1,000-element arrays, 9.6 ns on 1e6 (2-core AVX2 machine), against
    0.5 ns for the polynomials. Within 8e-7 of the float64 values for |x| <= 100 (about 3 ulp of
    pi, where the reduced angle nears +-pi and x - xms cancels), and sin keeps
    its relative accuracy at small angles (tests/test_geometry.py); the derivative is that of
    :func:`vers_xms`.
    """
    x = jnp.asarray(x)
    if jnp.result_type(x) != jnp.float32:
        return jnp.cos(x), jnp.sin(x)
    k = jnp.round(x * (0.5 / math.pi))
    r = (x - k * _TWO_PI_HI) - k * _TWO_PI_LO
    vers, xms = vers_xms(r)
    return 1.0 - vers, r - xms
