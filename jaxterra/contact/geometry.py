"""Contact geometry shared by the wheel models: entry angle, the Wong-Reece rear mapping, and the
float32 sine/cosine of patch angles.

Angles theta are measured from the downward vertical through the axle, positive forward.
"""

from __future__ import annotations

import math

import jax.numpy as jnp

from .._math import safe_div

__all__ = ["entry_angle", "rear_to_front", "front_to_rear", "sincos"]


def entry_angle(radius, sinkage):
    """theta1 = arccos(1 - z0/r) = 2 arcsin(sqrt(z0 / (2 r))) [rad], 0 for z0 <= 0, pi for z0 >= 2r.

    Parameters
    ----------
    radius : r [m]
    sinkage : z0 [m]
    """
    h = jnp.asarray(sinkage) / (2.0 * radius)
    inside = (h > 0) & (h < 1)
    hs = jnp.where(inside, h, 0.25)
    return jnp.where(inside, 2.0 * jnp.arcsin(jnp.sqrt(hs)), jnp.where(h >= 1, math.pi, 0.0))


_SIN_COEFFS = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(10))
_COS_COEFFS = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(11))


def _horner(coeffs, x2):
    acc = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        acc = acc * x2 + c
    return acc


def sincos(x):
    """sin x, cos x for |x| <= pi (every angle of a contact patch).

    In float32 (sweeps, benchmarks) by their Taylor series to x^19 and x^20 (truncation below
    1e-9 on |x| <= pi): a few fused multiply-adds instead of XLA's much slower trigonometric
    calls on CPU. In float64 the library functions.
    """
    if jnp.result_type(x) == jnp.float64:
        return jnp.sin(x), jnp.cos(x)
    x2 = x * x
    return x * _horner(_SIN_COEFFS, x2), _horner(_COS_COEFFS, x2)


def rear_to_front(theta, theta1, theta_m, theta2):
    """Equivalent front angle of a rear angle (Wong-Reece)."""
    return theta1 - safe_div(theta - theta2, theta_m - theta2) * (theta1 - theta_m)


def front_to_rear(theta_f, theta1, theta_m, theta2):
    """Rear angle whose equivalent front angle is theta_f (inverse of :func:`rear_to_front`)."""
    return theta2 + safe_div(theta1 - theta_f, theta1 - theta_m) * (theta_m - theta2)
