"""Chang & Baker (1973), slip-sinkage analyses: developed friction and cohesion under combined
motion (the theory behind the Penetro-Shear apparatus).

A traction element that sinks while it shears drags a rigid soil prism (rectangular plate,
eqs. 5-11) or cone (rotating-penetrating circular plate of the Penetro-Shear apparatus,
eqs. 12-15) whose sides are slip surfaces at beta = 45 deg + phi/2 from the horizontal. Because
the soil's shear strength s = p tan phi (or c_u) on those sides is spent partly on the vertical
and partly on the horizontal component of the motion, the contact develops a reduced friction
tan phi' < tan phi and cohesion c' < c, which Chang & Baker [1]_ use in the thrust equation.

Symbols: p passive pressure on the slip surface [Pa]; phi friction angle [rad]; beta wedge angle
[rad]; Omega = atan(u / v) the motion angle from the vertical of the rectangular plate (u
horizontal, v vertical velocity; eq. 6); a = R omega / v = tan theta'_max for the circular plate
of radius R rotating at omega and penetrating at v (eqs. 12-15).

Reading of the OCR-damaged equations (the only available text of [1]_ is an OCR scan; the
readings are collected with the other seed papers' in ``docs/seed_readings.md``):

- eq. (5): f = p (1 + tan phi tan beta), vertical contact pressure without shear.
- eq. (7): f' = (p / cos beta)(cos beta + tan phi cos Omega sin beta)
  = p (1 + tan phi tan beta cos Omega); reduces to eq. (5) at Omega = 0.
- eq. (8): s_h = p tan phi sin beta sin Omega. The OCR keeps "p tan phi sin . sin ."; this
  reading (a) gives tan phi'/tan phi <= sin beta < 1, (b) gives the values of Fig. 4(a) (for
  phi = 45 deg, phi' = 37, 29, 20 deg at Omega = 85, 75, 60 deg, where the figure labels its
  curves at about 40, 30 and 15-20 deg), and (c) maps onto eq. (11) under p tan phi -> c_u. The
  alternative p tan phi sin Omega / cos beta (horizontal friction over the side area
  1/cos beta per unit plate area) gives tan phi' > tan phi for small phi, contradicting Fig. 4.
- tan phi' = s_h / f' (the paper's definition).
- eqs. (9)-(11), phi = 0 (beta = 45 deg): f = p + c_u; f' = p + c_u tan beta cos Omega;
  c'_u = c_u sin beta sin Omega.
- eqs. (12)-(14), circular plate, per segment R^2 dpsi/2 of the plate: on the cone's slip
  surface at slant distance z' from the apex (0..L, L = R / cos beta, radius rho = R z'/L) the
  shear direction makes angle theta with the dip, tan theta = a sin beta z'/L. Integrating,
  with c = a sin beta,

      S_v = (p R^2 dpsi / (2 cos beta)) tan phi * 2 (sqrt(1 + c^2) - 1) / (a^2 sin beta)   (13)
      F'  = (p R^2 dpsi / (2 cos beta))
            [cos beta + 2 tan phi (sqrt(1 + c^2) - 1)/(a^2 sin beta)]                      (14)
      S_h = (p R^2 dpsi tan phi / (2 a)) [sqrt(1 + c^2) - asinh(c) / c]   (12)

  Eq. (14) is exactly the OCR's form and reduces to eq. (5) at a -> 0; eq. (13) as printed lacks
  the factor 2 that makes F' = normal part + S_v. Eq. (12) as printed has the prefactor
  1/(2 cos beta a sin beta), which with eq. (14) gives tan phi'/tan phi -> 1/cos beta > 1 at
  large a, contradicting Fig. 4. The prefactor 1/(2 a) used here is that one times
  sin beta cos beta, the same horizontal weighting as the rectangular reading of eq. (8); it
  reproduces Fig. 4(a)'s circular-plate curves (phi = 45 deg: phi' = 32, 21, 13 deg at
  theta = 85, 75, 60 deg) and, at phi = 0, gives exactly the structure that survives in the OCR
  of eq. (15) (factor sqrt(2)/2, argument sqrt(1 + a^2/2)):
- eq. (15): c'_u / c_u = (sqrt(2)/2) [ (sqrt(2)/a) sqrt(1 + a^2/2)
  - (2/a^2) ln(a/sqrt(2) + sqrt(1 + a^2/2)) ], which tends to sin 45 deg = 0.707 at large a, the
  rectangular plate's limit. Check against the paper: Fig. 6(c) gives PSA c' = 0.40 psi and a
  "computed" c = 0.56 psi for the moist Detroit loam; 0.40 / 0.707 = 0.566.

References
----------
.. [1] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31, eqs. (5)-(15), Figs. 1-4 and 6.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp

__all__ = [
    "wedge_angle",
    "rectangular_contact_pressure",
    "rectangular_contact_shear",
    "rectangular_friction_ratio",
    "rectangular_cohesion_ratio",
    "rectangular_frictionless_pressure",
    "circular_plate_forces",
    "circular_friction_ratio",
    "circular_cohesion_ratio",
    "developed_friction",
    "motion_ratio",
    "true_friction",
    "true_cohesion",
]


def wedge_angle(phi):
    """beta = pi/4 + phi/2 [rad]: inclination of the prism's sides (assumption 3 of [1]_)."""
    return jnp.pi / 4 + phi / 2


def motion_ratio(radius, rotation_rate, penetration_rate):
    """a = R omega / v = tan theta'_max [-] of the rotating-penetrating plate (eqs. 12-15).

    Parameters
    ----------
    radius : plate radius R [m]
    rotation_rate : omega [rad/s]
    penetration_rate : v, vertical velocity [m/s], > 0
    """
    return radius * rotation_rate / penetration_rate


# ------------------------------------------------------------------ rectangular plate, eqs. 5-11
def rectangular_contact_pressure(p, phi, omega):
    """Vertical contact pressure f' [Pa] of the rectangular plate, eq. (7) (eq. (5) at Omega = 0).

    f' = p (1 + tan phi tan beta cos Omega)

    Parameters
    ----------
    p : passive pressure on the prism sides [Pa]
    phi : friction angle [rad]
    omega : motion angle Omega from the vertical [rad], eq. (6)
    """
    beta = wedge_angle(phi)
    return p * (1.0 + jnp.tan(phi) * jnp.tan(beta) * jnp.cos(omega))


def rectangular_contact_shear(p, phi, omega):
    """Horizontal contact shear s_h [Pa] of the rectangular plate, eq. (8) (reading: module doc).

    s_h = p tan phi sin beta sin Omega
    """
    beta = wedge_angle(phi)
    return p * jnp.tan(phi) * jnp.sin(beta) * jnp.sin(omega)


def rectangular_friction_ratio(phi, omega):
    """tan phi' / tan phi [-] of the rectangular plate, s_h / f' from eqs. (7)-(8).

    = sin beta sin Omega / (1 + tan phi tan beta cos Omega), in (0, sin beta] for Omega in
    (0, 90 deg]; at phi = 0 the limit sin(45 deg) sin Omega.

    Parameters
    ----------
    phi : friction angle [rad], in [0, pi/2)
    omega : motion angle Omega [rad], in (0, pi/2]
    """
    beta = wedge_angle(phi)
    return jnp.sin(beta) * jnp.sin(omega) / (1.0 + jnp.tan(phi) * jnp.tan(beta) * jnp.cos(omega))


def rectangular_frictionless_pressure(p, c_u, omega):
    """Limiting vertical pressure f' [Pa] for phi = 0, eq. (10) (eq. (9), p + c_u, at Omega = 0)."""
    beta = math.pi / 4
    return p + c_u * math.tan(beta) * jnp.cos(omega)


def rectangular_cohesion_ratio(omega):
    """c'_u / c_u = sin beta sin Omega [-] (beta = 45 deg), eq. (11) of [1]_."""
    return math.sin(math.pi / 4) * jnp.sin(omega)


# ------------------------------------------------------------------ circular plate, eqs. 12-15
def _shear_bracket(c):
    """(1/c) [sqrt(1 + c^2) - asinh(c)/c] [-], 2c/3 at small c (series below c = 0.1)."""
    small = c < 0.1
    cs = jnp.where(small, 1.0, c)
    closed = (jnp.sqrt(1.0 + cs**2) - jnp.arcsinh(cs) / cs) / cs
    c2 = c * c
    series = c * (2.0 / 3.0 - c2 * (1.0 / 5.0 - c2 * (3.0 / 28.0)))
    return jnp.where(small, series, closed)


def _vertical_bracket(c):
    """(sqrt(1 + c^2) - 1)/c^2 [-], 1/2 at c = 0 (series below c = 0.1)."""
    small = c < 0.1
    cs = jnp.where(small, 1.0, c)
    closed = (jnp.sqrt(1.0 + cs**2) - 1.0) / cs**2
    c2 = c * c
    series = 0.5 - c2 * (1.0 / 8.0 - c2 / 16.0)
    return jnp.where(small, series, closed)


def circular_plate_forces(p, phi, a):
    """Forces on one segment of the Penetro-Shear plate's soil cone, eqs. (12)-(14) of [1]_.

    Per unit segment angle dpsi and per unit R^2 [N/m^2 = Pa]; multiply by R^2 dpsi for the
    force. See the module docstring for the reading of the OCR-damaged equations.

    Parameters
    ----------
    p : passive pressure on the cone surface [Pa]
    phi : friction angle [rad]
    a : R omega / v [-], >= 0

    Returns
    -------
    (S_h, S_v, F') : horizontal (circumferential) shear force, vertical shear force and limiting
        vertical force on the segment, each divided by R^2 dpsi [Pa].
    """
    beta = wedge_angle(phi)
    c = a * jnp.sin(beta)
    tan_phi = jnp.tan(phi)
    # a S_h bracket: (1/(2a))[sqrt(1+c^2) - asinh(c)/c] = (sin beta / 2) * _shear_bracket(c)
    s_h = p * tan_phi * 0.5 * jnp.sin(beta) * _shear_bracket(c)
    # S_v = p tan phi sin beta (sqrt(1+c^2)-1)/c^2 / cos beta, F' = p/2 + S_v
    s_v = p * tan_phi * jnp.sin(beta) * _vertical_bracket(c) / jnp.cos(beta)
    f_prime = 0.5 * p + s_v
    return s_h, s_v, f_prime


def circular_friction_ratio(phi, a):
    """tan phi' / tan phi = S_h / (F' tan phi) [-] of the rotating-penetrating plate, eqs. 12, 14.

    = sin beta h(c) / (1 + 2 tan phi tan beta g(c)), c = a sin beta, h(c) = (1/c)[sqrt(1+c^2)
    - asinh(c)/c], g(c) = (sqrt(1+c^2) - 1)/c^2. In (0, sin beta) for a > 0; finite at phi = 0.

    Parameters
    ----------
    phi : friction angle [rad], in [0, pi/2)
    a : R omega / v = tan theta'_max [-], > 0
    """
    beta = wedge_angle(phi)
    c = a * jnp.sin(beta)
    return (jnp.sin(beta) * _shear_bracket(c)
            / (1.0 + 2.0 * jnp.tan(phi) * jnp.tan(beta) * _vertical_bracket(c)))


def circular_cohesion_ratio(a):
    """c'_u / c_u [-] of the rotating-penetrating plate for phi = 0, eq. (15) of [1]_.

    c'_u / c_u = sin(45 deg) h(a sin 45 deg) = (1/a)[sqrt(1 + a^2/2) - (sqrt(2)/a) asinh(a/sqrt(2))]

    Parameters
    ----------
    a : R omega / v [-], > 0
    """
    s = math.sin(math.pi / 4)
    return s * _shear_bracket(a * s)


def developed_friction(phi, ratio):
    """phi' = atan(ratio tan phi) [rad] from a friction ratio tan phi'/tan phi."""
    return jnp.arctan(ratio * jnp.tan(phi))


def true_friction(phi_developed, a, iterations=60):
    """Invert eqs. (12)/(14): the soil's phi [rad] whose developed friction at ``a`` is phi'.

    The developed friction phi'(phi) = atan(tan phi circular_friction_ratio(phi, a)) rises
    with phi up to a peak (phi' of at most about 13.5 deg at theta'_max = 60 deg, 22 deg at
    75 deg, 39 deg at 85 deg), then falls as the wedge steepens; the inverse is taken on the
    rising branch: a 128-point grid locates the peak, then bisection with a fixed number of
    steps (vmappable). Where phi' exceeds what the plate can develop at this ``a`` the phi of
    the grid's peak is returned (check with :func:`developed_friction`).

    Parameters
    ----------
    phi_developed : phi' measured with the Penetro-Shear apparatus [rad]
    a : R omega / v of the apparatus [-]
    iterations : bisection steps (static)
    """
    phi_developed = jnp.asarray(phi_developed)
    shape = jnp.broadcast_shapes(jnp.shape(phi_developed), jnp.shape(a))
    a = jnp.broadcast_to(a, shape)
    grid = jnp.linspace(0.0, math.radians(89.9), 128)
    dev = developed_friction(grid, circular_friction_ratio(grid, a[..., None]))
    peak = grid[jnp.argmax(dev, axis=-1)]
    reachable = phi_developed <= jnp.max(dev, axis=-1)
    lo = jnp.zeros(shape, dtype=peak.dtype)
    hi = jnp.minimum(peak + (grid[1] - grid[0]), math.radians(89.9))

    def step(_, bounds):
        lo, hi = bounds
        mid = 0.5 * (lo + hi)
        below = developed_friction(mid, circular_friction_ratio(mid, a)) < phi_developed
        return jnp.where(below, mid, lo), jnp.where(below, hi, mid)

    lo, hi = jax.lax.fori_loop(0, iterations, step, (lo, hi))
    return jnp.where(reachable, 0.5 * (lo + hi), peak)


def true_cohesion(c_developed, a):
    """c_u = c'_u / (c'_u/c_u)(a) [Pa], inverting eq. (15) for the soil's cohesion."""
    return c_developed / circular_cohesion_ratio(a)

