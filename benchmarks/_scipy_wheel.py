"""Plain NumPy/SciPy Wong-Reece wheel model: the reference the benchmarks time jaxterra against.

Written the way a researcher would write it from the Wong-Reece formulas: the stresses as
Python functions of one angle, ``scipy.integrate.quad`` over the two pieces of the contact patch
(split at the stress peak theta_m), and ``scipy.optimize.brentq`` for the sinkage at which the
vertical force equals the load. The optional ``limit_pressure`` caps the normal stress at
P' = Pi + Pc (flexible tire, as :mod:`jaxterra.tire`).

Parameters of every function are plain floats in SI units: cohesion c [Pa], friction angle phi
[rad], k_c [N/m^(n+1)], k_phi [N/m^(n+2)], n [-], K [m], radius and width [m], sinkage [m],
slip [-], load [N].
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

__all__ = ["stresses", "forces", "steady_state", "SoilParams"]

SoilParams = tuple  # (c, phi, k_c, k_phi, n, K)


def stresses(theta, soil, radius, width, sinkage, slip, c1=0.43, c2=0.32, theta2=0.0,
             limit_pressure=None):
    """Wong-Reece normal and shear stress [Pa] at one angle theta [rad]."""
    c, phi, k_c, k_phi, n, K = soil
    theta1 = math.acos(1.0 - sinkage / radius)
    theta_m = (c1 + c2 * slip) * theta1
    if theta < theta_m:
        theta_eq = theta1 - (theta - theta2) / (theta_m - theta2) * (theta1 - theta_m)
    else:
        theta_eq = theta
    depth = radius * (math.cos(theta_eq) - math.cos(theta1))
    sigma = (k_c / width + k_phi) * max(depth, 0.0) ** n
    if limit_pressure is not None:
        sigma = min(sigma, limit_pressure)
    j = radius * ((theta1 - theta) - (1.0 - slip) * (math.sin(theta1) - math.sin(theta)))
    if limit_pressure is not None:  # flat zone [tb, tf]: the tread slides along the chord
        zp = (limit_pressure / (k_c / width + k_phi)) ** (1.0 / n)
        xf = math.cos(theta1) + zp / radius
        tf = min(max(math.acos(xf) if xf < 1.0 else 0.0, theta_m), theta1)
        tb = theta2 + (theta1 - tf) / (theta1 - theta_m) * (theta_m - theta2)
        lo = min(max(theta, tb), tf)
        j -= radius * ((tf - lo) - (math.sin(tf) - math.sin(lo)))
    x = j / K
    mobilised = 1.0 - math.exp(-x) if x >= 0 else math.exp(x) - 1.0
    tau = (c + sigma * math.tan(phi)) * mobilised
    return sigma, tau


def forces(soil, radius, width, sinkage, slip, c1=0.43, c2=0.32, theta2=0.0,
           limit_pressure=None, epsrel=1.49e-8):
    """W, DP, T [N, N, N m] at a given sinkage: quad on [theta2, theta_m] and [theta_m, theta1]."""
    theta1 = math.acos(1.0 - sinkage / radius)
    theta_m = (c1 + c2 * slip) * theta1
    args = (soil, radius, width, sinkage, slip, c1, c2, theta2, limit_pressure)

    def integral(f):
        total = 0.0
        for a, b in ((theta2, theta_m), (theta_m, theta1)):
            total += quad(f, a, b, epsrel=epsrel, limit=200)[0]
        return total

    def w_integrand(t):
        s, tau = stresses(t, *args)
        return s * math.cos(t) + tau * math.sin(t)

    def dp_integrand(t):
        s, tau = stresses(t, *args)
        return tau * math.cos(t) - s * math.sin(t)

    def t_integrand(t):
        return stresses(t, *args)[1]

    rb = radius * width
    return (rb * integral(w_integrand), rb * integral(dp_integrand),
            rb * radius * integral(t_integrand))


def steady_state(soil, radius, width, load, slip, c1=0.43, c2=0.32, theta2=0.0,
                 limit_pressure=None, epsrel=1.49e-8, xtol=1e-12):
    """Sinkage z [m] with W(z) = load by brentq on (1e-9 r, r), then W, DP, T there.

    Returns a dict with sinkage, vertical_force, drawbar_pull, torque (NaN if the load cannot
    be carried with the rim sunk less than its radius).
    """
    def residual(z):
        w = forces(soil, radius, width, z, slip, c1, c2, theta2, limit_pressure, epsrel)[0]
        return w - load

    lo, hi = 1e-9 * radius, radius
    if residual(hi) < 0:
        return {"sinkage": math.nan, "vertical_force": math.nan, "drawbar_pull": math.nan,
                "torque": math.nan}
    z = brentq(residual, lo, hi, xtol=xtol, rtol=4 * np.finfo(float).eps)
    w, dp, t = forces(soil, radius, width, z, slip, c1, c2, theta2, limit_pressure, epsrel)
    return {"sinkage": z, "vertical_force": w, "drawbar_pull": dp, "torque": t}
