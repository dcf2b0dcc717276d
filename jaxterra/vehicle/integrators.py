"""Fixed-step integrators for ``lax.scan``: classical RK4 and Hamming's predictor-corrector.

Both work on any pytree state. Miszklevitz (1973) [1]_ integrates the vehicle by "the Hamming
Predictor-Corrector Method" (section IV.C); the modified Hamming method [2, 3] is

    predictor (Milne):  p_{n+1} = y_{n-3} + (4h/3)(2 f_n - f_{n-1} + 2 f_{n-2})
    modifier:           m_{n+1} = p_{n+1} - (112/121)(p_n - c_n)
    corrector:          c_{n+1} = (9 y_n - y_{n-2})/8
                                  + (3h/8)(f(t_{n+1}, m_{n+1}) + 2 f_n - f_{n-1})
    final value:        y_{n+1} = c_{n+1} + (9/121)(p_{n+1} - c_{n+1})

fourth order, two evaluations of f per step (f(m_{n+1}), and f_{n+1} at the start of the next
step), against four for RK4. It needs three back values: the first three steps are RK4 steps
(the usual start [2]_) and the first modifier uses p_0 - c_0 = 0.

:class:`HammingCarry` holds the back values; :func:`hamming_step` takes the step index (not
batched, e.g. the counter of a ``lax.scan``) and switches between the RK4 start and the
predictor-corrector stage by stage with ``lax.cond`` (a real branch, even under ``vmap``).

References
----------
.. [1] Miszklevitz, S. L. (1973). Davidson Laboratory report R-1689, section IV.C.
.. [2] Hamming, R. W. (1959). Stable predictor-corrector methods for ordinary differential
       equations. J. ACM 6(1), 37-47.
.. [3] Ralston, A. and Rabinowitz, P. (1978). A First Course in Numerical Analysis, 2nd ed.,
       section 5.9 (the modified Hamming method).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp

__all__ = ["rk4_step", "HammingCarry", "hamming_init", "hamming_step", "integrate", "METHODS"]

METHODS = ("rk4", "hamming")

_tm = jax.tree_util.tree_map


def _axpy(y, h, *terms):
    """y + h * sum(c_k * f_k) for terms (c_k, f_k) over pytrees."""
    def one(y_, *fs):
        acc = 0.0
        for (coef, _), f_ in zip(terms, fs):
            acc = acc + coef * f_
        return y_ + h * acc
    return _tm(one, y, *[f for _, f in terms])


_RK4_A = (0.0, 0.5, 0.5, 1.0)
_RK4_B = (1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0)


def rk4_step(f, t, y, h, k1=None):
    """One classical Runge-Kutta step of y' = f(t, y) (f returns a pytree like y).

    ``k1 = f(t, y)`` may be passed if already computed. The four stages run in a
    ``lax.fori_loop``, so ``f`` is traced (and compiled) once, not four times.
    """
    a = jnp.asarray(_RK4_A)
    b = jnp.asarray(_RK4_B)
    start = 0
    if k1 is None:
        k1 = _tm(jnp.zeros_like, y)
    else:
        start = 1
    acc0 = _tm(lambda y_, k_: y_ + (h * _RK4_B[0]) * k_, y, k1) if start else y

    def stage(i, carry):
        k_prev, acc = carry
        ai = a[i]
        yi = _tm(lambda y_, k_: y_ + (ai * h) * k_, y, k_prev)
        k = f(t + ai * h, yi)
        return k, _tm(lambda s_, k_: s_ + (b[i] * h) * k_, acc, k)

    return jax.lax.fori_loop(start, 4, stage, (k1, acc0))[1]


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class HammingCarry:
    """Back values of Hamming's method: y_{n-1}, y_{n-2}, y_{n-3}, f_{n-1}, f_{n-2}, p_n - c_n."""

    y1: Any
    y2: Any
    y3: Any
    f1: Any
    f2: Any
    pc: Any


def hamming_init(y) -> HammingCarry:
    """An empty carry (zeros) for a state shaped like ``y``."""
    z = _tm(jnp.zeros_like, y)
    return HammingCarry(y1=z, y2=z, y3=z, f1=z, f2=z, pc=z)


def hamming_step(f, t, y, h, carry: HammingCarry, step):
    """One step of the modified Hamming method (RK4 for steps 0, 1, 2).

    Both kinds of step run in one ``lax.fori_loop`` of four stages, so ``f`` has one call site
    (it is traced and compiled once; the vehicle's right-hand side is most of its program).
    Stage i evaluates f under a ``lax.cond`` that is true for all four stages of an RK4 step
    and for the first two of a predictor-corrector step, f_n = f(t_n, y_n) and
    f(t_{n+1}, m_{n+1}); the stages a step does not use cost a branch each. With ``step`` not
    batched the branch is a real one under ``vmap``.

    Parameters
    ----------
    f : right-hand side f(t, y) -> pytree like y
    t, y : time [s] and state at step n
    h : step [s]
    carry : :class:`HammingCarry` of the back values
    step : n, an integer not batched under vmap (the scan counter)

    Returns
    -------
    (y_{n+1}, new carry)
    """
    start = step < 3
    a = jnp.asarray(_RK4_A)
    b = jnp.asarray(_RK4_B)
    where = jnp.where

    def predictor(fn):
        return _tm(lambda y3, u, v, w: y3 + (4.0 * h / 3.0) * (2.0 * u - v + 2.0 * w),
                   carry.y3, fn, carry.f1, carry.f2)

    def stage(i, c):  # c = (the last stage's f, f_n, the RK4 sum)
        k_prev, fn, acc = c
        ai = a[i]
        # the stage's point: RK4's y + a_i h k_{i-1}; Hamming's y_n, then m_{n+1}
        mod = _tm(lambda p_, pc: p_ - (112.0 / 121.0) * pc, predictor(fn), carry.pc)
        point = _tm(lambda y_, k_, m_: where(start, y_ + (ai * h) * k_, where(i == 0, y_, m_)),
                    y, k_prev, mod)
        ti = t + where(start, ai, i.astype(ai.dtype)) * h

        def evaluate(c_):
            k = f(ti, point)
            return (k, _tm(lambda u, v: where(i == 0, u, v), k, c_[1]),
                    _tm(lambda s_, k_: s_ + (b[i] * h) * k_, c_[2], k))
        return jax.lax.cond(start | (i < 2), evaluate, lambda c_: c_, c)

    zeros = _tm(jnp.zeros_like, y)
    # fm: f at m_{n+1}, the last stage a predictor-corrector step evaluates
    fm, fn, y_rk4 = jax.lax.fori_loop(0, 4, stage, (zeros, zeros, y))
    p = predictor(fn)
    corr = _tm(lambda y0, y2, u, v, w: (9.0 * y0 - y2) / 8.0 + (3.0 * h / 8.0) * (u + 2.0 * v - w),
               y, carry.y2, fm, fn, carry.f1)
    y_new = _tm(lambda r, c_, p_: where(start, r, c_ + (9.0 / 121.0) * (p_ - c_)), y_rk4, corr, p)
    pc = _tm(lambda p_, c_: where(start, 0.0 * p_, p_ - c_), p, corr)
    new = HammingCarry(y1=y, y2=carry.y1, y3=carry.y2, f1=fn, f2=carry.f1, pc=pc)
    return y_new, new


def integrate(f, y0, h, n_steps: int, method: str = "rk4", t0=0.0):
    """Integrate y' = f(t, y) with ``n_steps`` fixed steps of size h; returns y(t0 + n h).

    A small driver for tests and for smooth problems (the vehicle has its own loop in
    :func:`jaxterra.vehicle.simulate`, which also updates the terrain between steps).
    """
    if method not in METHODS:
        raise ValueError(f"integrate method = {method!r} is not one of {METHODS}")

    if method == "rk4":
        def body(y, k):
            return rk4_step(f, t0 + k * h, y, h), None
        y, _ = jax.lax.scan(body, y0, jnp.arange(n_steps))
        return y

    def body_h(c, k):
        y, hc = c
        y, hc = hamming_step(f, t0 + k * h, y, h, hc, k)
        return (y, hc), None
    (y, _), _ = jax.lax.scan(body_h, (y0, hamming_init(y0)), jnp.arange(n_steps))
    return y
