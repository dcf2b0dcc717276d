"""Shear tests: c, phi, K from Janosi-Hanamoto curves
(interval method and references: :mod:`jaxterra.instruments`)."""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range
from ..laws.shear import mobilised
from ._stats import _covariance, t_quantile_975

__all__ = ['ShearTestFit', 'shear_test']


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
