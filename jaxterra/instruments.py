"""Data reduction for soil-measuring instruments: Penetro-Shear apparatus, bevameter, shear tests.

Every reduction returns a small frozen dataclass that carries its estimates, standard errors,
95 % intervals and residuals. Intervals come from the least-squares Jacobian J at the solution:
cov = s^2 (J^T J)^(-1), s^2 = RSS / (N - P), half-width t_(0.975, N-P) sqrt(diag cov) (the
Student t quantile from :func:`t_quantile_975`). The Gauss-Newton iterations are plain JAX with
a fixed number of steps, so the estimates are differentiable with respect to the data.

References
----------
.. [1] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31, eqs. (16)-(17).
.. [2] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. Univ. of Michigan Press
       (plate-sinkage tests with two or more plate sizes).
.. [3] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, sections 2.2-2.4.
.. [4] Janosi, Z. and Hanamoto, B. (1961). Proc. 1st ISTVS Conf., Turin.
.. [5] Abramowitz, M. and Stegun, I. A. (1964). Handbook of Mathematical Functions, 26.7.5.
"""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from ._checks import check_range
from .laws.shear import mobilised

__all__ = [
    "penetro_shear_stresses",
    "ShearStrengthFit",
    "penetro_shear_strength",
    "BevameterFit",
    "bevameter",
    "ShearTestFit",
    "shear_test",
    "t_quantile_975",
]

_Z975 = 1.959963984540054


def t_quantile_975(dof: int) -> float:
    """Two-sided 95 % Student t quantile t_(0.975, dof), Cornish-Fisher series [5]_.

    Relative error below 5e-5 for dof >= 7; tabulated exact values for dof 1-6.
    """
    if dof < 1:
        return math.inf
    exact = {1: 12.706204736174707, 2: 4.302652729749464, 3: 3.182446305284263,
             4: 2.7764451051977987, 5: 2.5705818366147395, 6: 2.4469118487916806}
    if dof in exact:
        return exact[dof]
    z, v = _Z975, float(dof)
    return (z + (z**3 + z) / (4 * v) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * v**2)
            + (3 * z**7 + 19 * z**5 + 17 * z**3 - 15 * z) / (384 * v**3)
            + (79 * z**9 + 776 * z**7 + 1482 * z**5 - 1920 * z**3 - 945 * z) / (92160 * v**4))


def _covariance(jac, resid, n_par):
    n = resid.shape[0]
    dof = n - n_par
    rss = float(np.sum(np.asarray(resid) ** 2))
    s2 = rss / dof if dof > 0 else math.inf
    jac = np.asarray(jac, dtype=float)
    # column scaling first: the moduli and the exponent differ by many orders of magnitude
    scale = np.linalg.norm(jac, axis=0)
    scale = np.where(scale > 0, scale, 1.0)
    js = jac / scale
    cov = s2 * np.linalg.pinv(js.T @ js) / np.outer(scale, scale)
    return cov, dof, rss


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


# ------------------------------------------------------------------ bevameter plate tests
@dataclasses.dataclass(frozen=True)
class BevameterFit:
    """Bekker moduli from plate-sinkage tests of two or more plate widths.

    Attributes
    ----------
    k_c : cohesive modulus [N/m^(n+1)], or ``None`` when not determined (see below)
    k_phi : frictional modulus [N/m^(n+2)]
    n : sinkage exponent [-]
    k_c_determined : False when k_c/b_max < ``min_share`` k_phi (its effect on the widest plate
        is too small to separate it from k_phi) or its 95 % interval contains 0; then ``k_c``
        is None and the report prints "k_c not determined", never a number
    reason : why k_c was not determined ("" when it was)
    stderr : standard errors of (k_c, k_phi, n)
    ci95 : 95 % intervals of (k_c, k_phi, n) (the k_c entry is None when not determined)
    residuals : log(p_measured) - log(p_fitted) [-] (relative residuals), per point
    rms : root mean square of the residuals [-]
    dof : N - 3
    """

    k_c: float | None
    k_phi: float
    n: float
    k_c_determined: bool
    reason: str
    stderr: tuple
    ci95: tuple
    residuals: np.ndarray
    rms: float
    dof: int

    def __str__(self) -> str:
        t = t_quantile_975(self.dof)
        kc = (f"k_c = {self.k_c:.5g} +- {t * self.stderr[0]:.2g} N/m^(n+1)"
              if self.k_c_determined else f"k_c not determined ({self.reason})")
        return (f"{kc}, k_phi = {self.k_phi:.5g} +- {t * self.stderr[1]:.2g} N/m^(n+2), "
                f"n = {self.n:.4f} +- {t * self.stderr[2]:.2g} (95 %), rms relative residual "
                f"{self.rms:.2%}")


def _bevameter_residuals(theta, inv_b, log_z, log_p):
    k_c, k_phi, n = theta
    k = k_c * inv_b + k_phi
    return log_p - (jnp.log(jnp.maximum(k, 1e-30)) + n * log_z)


@jax.jit
def _bevameter_solve(theta0, inv_b, log_z, log_p):
    """Gauss-Newton (12 steps, Levenberg damping 1e-12 relative) on log residuals, scaled."""
    scale = jnp.abs(theta0) + jnp.array([1.0, 1.0, 0.0]) * jnp.abs(theta0[1]) * 1e-3 + 1e-30

    def resid(u):
        return _bevameter_residuals(u * scale, inv_b, log_z, log_p)

    def step(_, u):
        r = resid(u)
        jac = jax.jacfwd(resid)(u)
        jtj = jac.T @ jac
        jtj = jtj + 1e-12 * jnp.trace(jtj) * jnp.eye(3)
        return u + jnp.linalg.solve(jtj, -jac.T @ r)

    u = jax.lax.fori_loop(0, 12, step, theta0 / scale)
    theta = u * scale
    jac = jax.jacfwd(lambda t: _bevameter_residuals(t, inv_b, log_z, log_p))(theta)
    return theta, _bevameter_residuals(theta, inv_b, log_z, log_p), jac


def bevameter(width, sinkage, pressure, *, min_share=0.1) -> BevameterFit:
    """k_c, k_phi and n from plate-sinkage tests, p = (k_c/b + k_phi) z^n (Bekker [2]_).

    The classical two-step reduction gives the start (a common n and one k_j per plate from a
    linear fit of log p = log k_j + n log z, then k_j = k_c/b_j + k_phi by a straight line in
    1/b_j); Gauss-Newton on the relative (log) residuals of all points then refines k_c, k_phi
    and n together, and the intervals come from its Jacobian.

    Parameters
    ----------
    width : plate width b [m] of each point (radius or diameter consistently with how the
        moduli are to be used; Bekker's b is the smaller dimension), at least two distinct values
    sinkage : z [m], > 0
    pressure : p [Pa], > 0
    min_share : k_c/b_max must reach this share of k_phi for k_c to be reported (default 10 %)

    Returns
    -------
    :class:`BevameterFit`
    """
    b = np.asarray(width, dtype=float).ravel()
    z = np.asarray(sinkage, dtype=float).ravel()
    p = np.asarray(pressure, dtype=float).ravel()
    b, z, p = np.broadcast_arrays(b, z, p)
    check_range("bevameter", "width", b, lo=0.0, lo_open=True, unit="[m]")
    check_range("bevameter", "sinkage", z, lo=0.0, lo_open=True, unit="[m]")
    check_range("bevameter", "pressure", p, lo=0.0, lo_open=True, unit="[Pa]")
    widths = np.unique(b)
    if widths.size < 2:
        raise ValueError(f"bevameter needs plates of at least two widths, got {widths.size}")
    if b.size < 4:
        raise ValueError(f"bevameter needs at least 4 points for 3 parameters, got {b.size}")
    # step 1: common n, one log k per plate (linear least squares)
    onehot = (b[:, None] == widths[None, :]).astype(float)
    design = np.concatenate([onehot, np.log(z)[:, None]], axis=1)
    coef, *_ = np.linalg.lstsq(design, np.log(p), rcond=None)
    k_plate, n0 = np.exp(coef[:-1]), coef[-1]
    # step 2: k_j = k_c / b_j + k_phi
    line = np.stack([1.0 / widths, np.ones_like(widths)], axis=1)
    (kc0, kphi0), *_ = np.linalg.lstsq(line, k_plate, rcond=None)
    if kc0 / widths.max() + kphi0 <= 0 or kc0 / widths.min() + kphi0 <= 0:
        kc0, kphi0 = 0.0, float(np.mean(k_plate))
    theta0 = jnp.asarray([kc0, kphi0, n0])
    theta, resid, jac = _bevameter_solve(theta0, jnp.asarray(1.0 / b), jnp.asarray(np.log(z)),
                                         jnp.asarray(np.log(p)))
    theta = np.asarray(theta, dtype=float)
    resid = np.asarray(resid, dtype=float)
    cov, dof, rss = _covariance(jac, resid, 3)
    se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    t = t_quantile_975(dof)
    ci = [(float(theta[j] - t * se[j]), float(theta[j] + t * se[j])) for j in range(3)]
    k_c, k_phi, n = (float(v) for v in theta)
    reasons = []
    if abs(k_c) / widths.max() < min_share * abs(k_phi):
        reasons.append(f"k_c/b_max is {abs(k_c) / widths.max() / abs(k_phi):.1%} of k_phi, "
                       f"below {min_share:.0%}")
    if ci[0][0] <= 0.0 <= ci[0][1]:
        reasons.append("its 95 % interval contains 0")
    determined = not reasons
    return BevameterFit(
        k_c=k_c if determined else None, k_phi=k_phi, n=n, k_c_determined=determined,
        reason="; ".join(reasons), stderr=tuple(float(v) for v in se),
        ci95=(ci[0] if determined else None, ci[1], ci[2]), residuals=resid,
        rms=math.sqrt(rss / resid.size), dof=dof)


# ------------------------------------------------------------------ shear tests
@dataclasses.dataclass(frozen=True)
class ShearTestFit:
    """c, phi and K from shear stress-displacement curves at several normal stresses.

    Attributes
    ----------
    c : cohesion [Pa]; phi : friction angle [rad]; K : shear deformation modulus [m]
    stderr : standard errors of (c [Pa], tan phi [-], K [m])
    ci95 : 95 % intervals of (c [Pa], phi [rad], K [m])
    residuals : tau_measured - tau_fitted [Pa], per point
    rms : root mean square residual [Pa]
    dof : N - 3
    """

    c: float
    phi: float
    K: float
    stderr: tuple
    ci95: tuple
    residuals: np.ndarray
    rms: float
    dof: int

    def __str__(self) -> str:
        return (f"c = {self.c:.4g} Pa, phi = {math.degrees(self.phi):.2f} deg, "
                f"K = {self.K * 1e3:.3g} mm, rms residual {self.rms:.3g} Pa")


def _shear_residuals(theta, j, sigma, tau):
    c, tan_phi, log_k = theta
    return tau - (c + sigma * tan_phi) * mobilised(j / jnp.exp(log_k))


@jax.jit
def _shear_solve(theta0, j, sigma, tau):
    """Levenberg-Marquardt, 30 fixed steps, on (c/scale, tan phi, log K)."""
    tscale = jnp.maximum(jnp.max(jnp.abs(tau)), 1e-30)

    def resid(u):
        return _shear_residuals(jnp.array([u[0] * tscale, u[1], u[2]]), j, sigma, tau) / tscale

    def step(_, state):
        u, lam = state
        r = resid(u)
        jac = jax.jacfwd(resid)(u)
        jtj = jac.T @ jac
        delta = jnp.linalg.solve(jtj + lam * jnp.diag(jnp.diag(jtj) + 1e-12), -jac.T @ r)
        better = jnp.sum(resid(u + delta) ** 2) < jnp.sum(r**2)
        return (jnp.where(better, u + delta, u), jnp.where(better, lam * 0.3, lam * 10.0))

    u0 = jnp.array([theta0[0] / tscale, theta0[1], theta0[2]])
    u, _ = jax.lax.fori_loop(0, 30, step, (u0, jnp.asarray(1e-3, dtype=u0.dtype)))
    theta = jnp.array([u[0] * tscale, u[1], u[2]])
    jac = jax.jacfwd(lambda t: _shear_residuals(t, j, sigma, tau))(theta)
    return theta, _shear_residuals(theta, j, sigma, tau), jac


def shear_test(displacement, normal, shear) -> ShearTestFit:
    """c, phi, K from shear tests, tau = (c + sigma tan phi)(1 - exp(-j/K)) (Janosi-Hanamoto [4]_).

    Start: the largest shear stress of each normal stress against sigma (straight line, c and
    tan phi), K from the displacement at which tau reaches 63 % of that maximum; then
    Levenberg-Marquardt on all points in (c, tan phi, log K).

    Parameters
    ----------
    displacement : shear displacement j [m], >= 0
    normal : normal stress sigma [Pa] of each point; at least two distinct values
    shear : measured shear stress tau [Pa]
    """
    j = np.asarray(displacement, dtype=float).ravel()
    sig = np.asarray(normal, dtype=float).ravel()
    tau = np.asarray(shear, dtype=float).ravel()
    j, sig, tau = np.broadcast_arrays(j, sig, tau)
    check_range("shear_test", "displacement", j, lo=0.0, unit="[m]")
    levels = np.unique(sig)
    if levels.size < 2:
        raise ValueError(f"shear_test needs at least two normal stresses, got {levels.size}")
    tmax = np.array([tau[sig == s].max() for s in levels])
    (c0, tphi0), *_ = np.linalg.lstsq(np.stack([np.ones_like(levels), levels], 1), tmax, rcond=None)
    k_guesses = []
    for s, tm in zip(levels, tmax):
        sel = sig == s
        jj, tt = j[sel], tau[sel]
        above = jj[tt >= 0.632 * tm]
        if above.size:
            k_guesses.append(above.min())
    k0 = max(float(np.median(k_guesses)) if k_guesses else float(j.max()) / 3, 1e-6)
    theta, resid, jac = _shear_solve(jnp.asarray([c0, tphi0, math.log(k0)]), jnp.asarray(j),
                                     jnp.asarray(sig), jnp.asarray(tau))
    theta = np.asarray(theta, dtype=float)
    resid = np.asarray(resid, dtype=float)
    c, tan_phi, log_k = theta
    K = math.exp(log_k)
    # covariance in (c, tan phi, K): chain rule on the log K column
    jac = np.asarray(jac, dtype=float) / np.array([1.0, 1.0, K])
    cov, dof, rss = _covariance(jac, resid, 3)
    se = np.sqrt(np.maximum(np.diag(cov), 0.0))
    t = t_quantile_975(dof)
    return ShearTestFit(
        c=float(c), phi=math.atan(tan_phi), K=K, stderr=tuple(float(v) for v in se),
        ci95=((c - t * se[0], c + t * se[0]),
              (math.atan(tan_phi - t * se[1]), math.atan(tan_phi + t * se[1])),
              (K - t * se[2], K + t * se[2])),
        residuals=resid, rms=math.sqrt(rss / resid.size), dof=dof)
