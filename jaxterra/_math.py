"""Gradient-safe elementary functions (the double-``where`` pattern).

``where(x > 0, x**n, 0)`` has a NaN gradient at x = 0 because the untaken branch is still
differentiated; these helpers first replace the unsafe argument by a harmless one.
"""

from __future__ import annotations

import jax.numpy as jnp

__all__ = ["safe_pow", "pos_pow", "safe_sqrt", "safe_arccos", "safe_log", "safe_exp", "safe_div"]


def safe_pow(x, n):
    """x**n for x > 0 and 0 for x <= 0, with finite value and gradient everywhere.

    At x = 0 the gradient with respect to x is 0 (the one-sided limit is infinite for n < 1;
    0 is the convention that keeps contact laws differentiable where contact closes).
    """
    pos = x > 0
    xs = jnp.where(pos, x, 1.0)
    return jnp.where(pos, xs**n, 0.0)


def pos_pow(x, n):
    """x^n for x > 0, 0 for x <= 0 (finite gradients), as exp(n log x).

    The same values as :func:`safe_pow` to rounding; written with exp and log because XLA's CPU
    ``pow`` costs several times as much per element. Every pressure-sinkage power law uses it.
    """
    pos = x > 0
    xs = jnp.where(pos, x, 1.0)
    return jnp.where(pos, jnp.exp(n * jnp.log(xs)), 0.0)


def safe_sqrt(x):
    """sqrt(max(x, 0)) with a zero gradient at and below 0."""
    pos = x > 0
    xs = jnp.where(pos, x, 1.0)
    return jnp.where(pos, jnp.sqrt(xs), 0.0)


def safe_arccos(x, eps=1e-12):
    """arccos(clip(x, -1, 1)) with a finite gradient at |x| = 1."""
    inside = jnp.abs(x) < 1.0 - eps
    xs = jnp.where(inside, x, 0.0)
    edge = jnp.where(x >= 0, 0.0, jnp.pi)
    return jnp.where(inside, jnp.arccos(xs), edge)


def safe_log(x, tiny=1e-30):
    """log(max(x, tiny)), finite everywhere."""
    return jnp.log(jnp.maximum(x, tiny))


def safe_exp(x, hi=80.0):
    """exp(min(x, hi)): no overflow to inf in float32."""
    return jnp.exp(jnp.minimum(x, hi))


def safe_div(num, den, tiny=1e-30):
    """num/den with the denominator kept away from 0 (sign preserved)."""
    den = jnp.where(jnp.abs(den) < tiny, jnp.where(den < 0, -tiny, tiny), den)
    return num / den
