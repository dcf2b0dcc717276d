"""Bevameter plate-sinkage tests: k_c, k_phi, n by Gauss-Newton on log residuals
(interval method and references: :mod:`jaxterra.instruments`)."""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range
from ._stats import _covariance, t_quantile_975

__all__ = ['BevameterFit', 'bevameter']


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


