"""Empirical tire traction equations of Upadhyaya & Wulfsohn (1993) [1]_ and their regressions.

Slip i is in PERCENT throughout this module, as the paper fits and prints it (the rest of the
package uses fractions). Regression inputs use the paper's units, named in each function:
W [kN], areas [m^2], stresses [kPa], lengths [m], tire stiffness K_t [kN/m].

- eq. (1): NT/W = a (1 - exp(-c i))                        net traction coefficient
- eq. (2): T/(r W) = a' (1 - b' exp(-c' i))                gross traction coefficient
- TE = (NT/W) / (T/(r W)) (1 - i/100)                       tractive efficiency (conclusions)
- Table 4's TE column: the average of TE over 0-30 % slip.

The traction equations (1)-(2) for radial tires are those of Upadhyaya et al. (1989) [2]_.

Regressions on soil and tire parameters (Yolo loam, 18.4R38 radial tire; valid in the tested
range only, as the authors stress):

- eq. (8):  a W = 6.675 + 0.952 A_c tau_max - 19.208 tau_max K l_w
- eq. (14): 1/c = -4.682 + 413.067 (a W / (tau_max A_c)) (K / l_c) + 41.377 a W / (K_t l_c).
  The OCR is garbled; this reading is the regression form of eq. (13),
  1/c = (1/rho)(a W / (tau_max A_c))(K / l_c) + a W / (K_t l_c), obtained by inverting
  eq. (12), a c W = rho tau_max A_c (l_c/K) / (1 + rho tau_max A_c (l_c/K) / (K_t l_c)); both
  groups are dimensionless (a W [kN], tau_max [kPa], A_c [m^2], K_t [kN/m], l_c [m]), the first
  coefficient stands for 1/rho, and the surviving fragments ("a W / (... tau_max)", "(K/l_c)",
  "a W / (K_t l_c)") and the three printed numbers fit this order.
- eq. (15): c' = 1.0213 c - 0.0152
- eq. (23): a' W = 9.021 - 18.88 (K a W / l_c) + 10.943 (a W)^2 / (K_t l_c). Reconstructed from
  eq. (21) (a' W = (a W)^2/(2 K_t l_c) + (W/(2 l_c))[delta_t + ...] + rho tau_max A_c
  (1 - a W/(K_t l_c)) - K a W / l_c) and its regression eq. (22) (a' W = 8.204 + 10.066
  (a W)^2/(K_t l_c) + 0.273 [...] W/l_c + 0.062 A_c tau_max - 19.496 K a W / l_c): eq. (23)
  keeps the two highly significant terms, the friction-loss term K a W / l_c (negative, -18.88,
  next to -19.496 in eq. 22) and the tire-strain term (a W)^2 / (K_t l_c) (10.943, next to
  10.066; the OCR's "10943" lost its decimal point).
- eq. (24): a'(1 - b') = c0 + c1 x1 + c2 x2 + 29.243 x1^2 - 20.861 x2^2 - 31.05 x1 x2,
  x1 = delta_t / l_c, x2 = delta_s / ((n + 1) l_c). The paper prints it twice: in the body
  (c0, c1, c2) = (0.522, -7.657, 5.84), in the conclusions (0.921, -13.269, 4.681), with the same
  quadratic terms. The body's version is the default (``version="body"``): it is the one the
  paper derives, reports statistics for (R^2 = 0.839) and plots (Fig. 7, a'(1 - b') from 0.02
  to 0.12); over tire and soil deflections of the size the tests imply (x1 = 0.05-0.2,
  x2 = 0.01-0.06) it stays positive (minimum 0.022; 66 % of that grid lands in Fig. 7's range
  against 7 % for the other), while the conclusions' version turns negative for
  x1 >= 0.09 (e.g. x1 = 0.1, x2 = 0.03 gives 0.112 in the body's version and -0.085 in the
  conclusions'), which no torque at zero slip can be. ``version="conclusions"`` gives the other.

References
----------
.. [1] Upadhyaya, S. K. and Wulfsohn, D. (1993). Traction prediction using soil parameters
       obtained with an instrumented analog device. J. Terramechanics 30(2), 85-100.
.. [2] Upadhyaya, S. K., Wulfsohn, D. and Jubbal, G. (1989). Traction prediction equations for
       radial ply tyres. J. Terramechanics 26(2), 149-175.
"""

from __future__ import annotations

import jax.numpy as jnp
import numpy as np

__all__ = [
    "net_traction_coefficient",
    "gross_traction_coefficient",
    "tractive_efficiency",
    "average_tractive_efficiency",
    "net_traction_a",
    "net_traction_c",
    "gross_traction_c",
    "gross_traction_a",
    "zero_slip_gross_traction",
    "EQ24_COEFFICIENTS",
]

#: eq. (24) linear coefficients (c0, c1, c2): "body" (default) and "conclusions" of [1]_
EQ24_COEFFICIENTS = {
    "body": (0.522, -7.657, 5.84),
    "conclusions": (0.921, -13.269, 4.681),
}


def net_traction_coefficient(slip_pct, a, c):
    """NT/W = a (1 - exp(-c i)) [-], eq. (1) of [1]_.

    Parameters
    ----------
    slip_pct : slip i [%]
    a : asymptotic net traction coefficient [-]
    c : rate constant [1/%]
    """
    return a * (-jnp.expm1(-c * slip_pct))


def gross_traction_coefficient(slip_pct, a2, b2, c2):
    """T/(r W) = a' (1 - b' exp(-c' i)) [-], eq. (2) of [1]_.

    Parameters
    ----------
    slip_pct : slip i [%]
    a2 : a' [-]; b2 : b' [-]; c2 : c' [1/%]
    """
    return a2 * (1.0 - b2 * jnp.exp(-c2 * slip_pct))


def tractive_efficiency(slip_pct, a, c, a2, b2, c2):
    """TE = (NT/W)/(T/(r W)) (1 - i/100) [-] (a fraction), conclusions of [1]_.

    Parameters
    ----------
    slip_pct : slip i [%]
    a, c, a2, b2, c2 : Table 4 coefficients (c, c2 in [1/%])
    """
    return (net_traction_coefficient(slip_pct, a, c)
            / gross_traction_coefficient(slip_pct, a2, b2, c2) * (1.0 - slip_pct / 100.0))


def average_tractive_efficiency(a, c, a2, b2, c2, slip_max_pct=30.0, nodes=64):
    """Mean of TE over 0..slip_max [%] slip [-] (Table 4's TE column, in percent there).

    (1/i_max) ∫_0^i_max TE(i) di by ``nodes``-point Gauss-Legendre (static); broadcasts over
    the coefficients.

    Parameters
    ----------
    a, c, a2, b2, c2 : traction coefficients (c, c2 in [1/%])
    slip_max_pct : upper slip [%] (30 in the paper)
    nodes : quadrature nodes (static)
    """
    x, w = np.polynomial.legendre.leggauss(nodes)
    s = (jnp.asarray(x) + 1.0) * 0.5
    wts = jnp.asarray(w) * 0.5
    args = [jnp.asarray(v)[..., None] for v in (a, c, a2, b2, c2)]
    slip = s * jnp.asarray(slip_max_pct)[..., None]
    return jnp.sum(wts * tractive_efficiency(slip, *args), axis=-1)


def net_traction_a(load_kN, contact_area_m2, tau_max_kPa, K_m, contact_width_m):
    """a [-] from eq. (8) of [1]_: a W = 6.675 + 0.952 A_c tau_max - 19.208 tau_max K l_w.

    Parameters
    ----------
    load_kN : dynamic axle load W [kN]
    contact_area_m2 : actual contact area A_c [m^2]
    tau_max_kPa : maximum shear stress C + p tan phi [kPa]
    K_m : soil shear modulus K [m]
    contact_width_m : contact width l_w [m]
    """
    aw = (6.675 + 0.952 * contact_area_m2 * tau_max_kPa
          - 19.208 * tau_max_kPa * K_m * contact_width_m)
    return aw / load_kN


def net_traction_c(a, load_kN, contact_area_m2, tau_max_kPa, K_m, contact_length_m,
                   tire_stiffness_kN_m):
    """c [1/%] from eq. (14) of [1]_ as reconstructed (module docstring).

    1/c = -4.682 + 413.067 (a W / (tau_max A_c)) (K / l_c) + 41.377 a W / (K_t l_c)

    Parameters
    ----------
    a : net traction coefficient a [-] (measured or from :func:`net_traction_a`)
    load_kN : W [kN]; contact_area_m2 : A_c [m^2]; tau_max_kPa : [kPa]; K_m : K [m]
    contact_length_m : l_c [m]
    tire_stiffness_kN_m : tangential tire stiffness K_t [kN/m]
    """
    aw = a * load_kN
    inv_c = (-4.682 + 413.067 * aw / (tau_max_kPa * contact_area_m2) * (K_m / contact_length_m)
             + 41.377 * aw / (tire_stiffness_kN_m * contact_length_m))
    return 1.0 / inv_c


def gross_traction_c(c):
    """c' [1/%] from c [1/%], eq. (15) of [1]_: c' = 1.0213 c - 0.0152."""
    return 1.0213 * c - 0.0152


def gross_traction_a(a, load_kN, K_m, contact_length_m, tire_stiffness_kN_m):
    """a' [-] from eq. (23) of [1]_ as reconstructed (module docstring).

    a' W = 9.021 - 18.88 K a W / l_c + 10.943 (a W)^2 / (K_t l_c)

    Parameters
    ----------
    a : net traction coefficient [-]; load_kN : W [kN]; K_m : K [m]
    contact_length_m : l_c [m]; tire_stiffness_kN_m : K_t [kN/m]
    """
    aw = a * load_kN
    a2w = 9.021 - 18.88 * K_m * aw / contact_length_m + 10.943 * aw**2 / (
        tire_stiffness_kN_m * contact_length_m)
    return a2w / load_kN


def zero_slip_gross_traction(tire_deflection_m, soil_sinkage_m, n, contact_length_m,
                             version="body"):
    """a'(1 - b') [-], the gross traction coefficient at zero slip, eq. (24) of [1]_.

    a'(1 - b') = c0 + c1 x1 + c2 x2 + 29.243 x1^2 - 20.861 x2^2 - 31.05 x1 x2,
    x1 = delta_t / l_c, x2 = delta_s / ((n + 1) l_c)

    Parameters
    ----------
    tire_deflection_m : vertical tire deflection delta_t [m]
    soil_sinkage_m : vertical soil deformation delta_s [m]
    n : sinkage exponent [-]
    contact_length_m : l_c [m]
    version : static, "body" (default) or "conclusions": which printed coefficients
        (:data:`EQ24_COEFFICIENTS`; the module docstring says why the body's are the default)
    """
    if version not in EQ24_COEFFICIENTS:
        raise ValueError(f"zero_slip_gross_traction: version = {version!r} is not one of "
                         f"{sorted(EQ24_COEFFICIENTS)}")
    c0, c1, c2 = EQ24_COEFFICIENTS[version]
    x1 = tire_deflection_m / contact_length_m
    x2 = soil_sinkage_m / ((n + 1.0) * contact_length_m)
    return c0 + c1 * x1 + c2 * x2 + 29.243 * x1**2 - 20.861 * x2**2 - 31.05 * x1 * x2
