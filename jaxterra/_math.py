"""Gradient-safe elementary functions (the double-``where`` pattern).

``where(x > 0, x**n, 0)`` has a NaN gradient at x = 0 because the untaken branch is still
differentiated; these helpers first replace the unsafe argument by a harmless one.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
from jax.custom_derivatives import SymbolicZero

__all__ = ["safe_pow", "pos_pow", "safe_sqrt", "safe_arccos", "safe_log", "safe_exp", "safe_div",
           "atan2", "horner", "barrier"]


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


#: atan(v) / v as a polynomial in v^2 on [0, 1] (least squares with weights iterated towards the
#: minimax of the absolute error): |error| <= 1.2e-7 rad evaluated in float32, at its rounding
_ATAN_COEFFS = (0.999999335647318, -0.33329860911008447, 0.1994656631607496,
                -0.13908630641126365, 0.09642196486783094, -0.05591228176496543,
                0.02186291032120591, -0.00405455078649454)


def horner(coeffs, x):
    """coeffs[0] + coeffs[1] x + coeffs[2] x^2 + ... (Horner's scheme; ``coeffs`` static)."""
    acc = coeffs[-1]
    for c in reversed(coeffs[:-1]):
        acc = acc * x + c
    return acc


def atan2(y, x):
    """The angle of (x, y) [rad], in (-pi, pi]: ``jnp.arctan2`` in float64; in float32 one
    division and a polynomial (:data:`_ATAN_COEFFS`, within 3.1e-7 rad of the float64 value).

    XLA's CPU ``atan2`` in float32 is not vectorised: 22-25 ns per element on a 2-core AVX2
    machine, against 0.7 ns for the polynomial; the vehicle's contact evaluates four per wheel
    and evaluation. The octant is reduced by swapping so that |y / x| <= 1 (atan(u) = sign(u) pi/2 -
    atan(1/u)); the value and its gradient are smooth through y = 0. atan2(0, 0) = 0, like
    ``jnp.arctan2``; its gradient there is 0.
    """
    y, x = jnp.asarray(y), jnp.asarray(x)
    if jnp.result_type(y, x) != jnp.float32:
        return jnp.arctan2(y, x)
    swap = jnp.abs(y) > jnp.abs(x)
    num = jnp.where(swap, x, y)
    den = jnp.where(swap, y, x)
    v = num / jnp.where(den == 0, 1.0, den)
    r = v * horner(_ATAN_COEFFS, v * v)
    half = jnp.where(y >= 0, 0.5 * math.pi, -0.5 * math.pi)
    return jnp.where(swap, half - r, jnp.where(x < 0, r + 2.0 * half, r))


@jax.custom_jvp
def barrier(tree):
    """``jax.lax.optimization_barrier`` of a pytree of arrays, whose JVP passes zero tangents
    through as symbolic zeros.

    JAX's own rule makes every tangent an array (zeros where the input does not vary) and puts
    them behind the barrier, where XLA cannot see that they are zero: under the steady state's
    nested derivative (a pass along the sinkage inside one along the soil) a contact patch's
    geometry, which does not depend on the soil, then enters the node loop with arrays of zeros
    as tangents, and the loop and its transpose compute with them. Here only the tangents that
    are not symbolic zeros go behind a (separate) barrier.
    """
    return jax.lax.optimization_barrier(tree)


def _barrier_jvp(primals, tangents):
    (tree,), (tangent,) = primals, tangents
    leaves, treedef = jax.tree_util.tree_flatten(tree)
    t_leaves = treedef.flatten_up_to(tangent)
    moving = [k for k, t in enumerate(t_leaves) if type(t) is not SymbolicZero]
    out = jax.lax.optimization_barrier(leaves)
    for k, t in zip(moving, jax.lax.optimization_barrier([t_leaves[k] for k in moving])):
        t_leaves[k] = t
    return treedef.unflatten(out), treedef.unflatten(t_leaves)


barrier.defjvp(_barrier_jvp, symbolic_zeros=True)
