"""The optimisers of a fit and the compiled loop that runs them.

Levenberg-Marquardt (default): the damped Gauss-Newton step
(J^T J + lambda diag(J^T J)) du = -J^T r, accepted when the cost falls, with Nielsen's update
of lambda [1]; a fixed number of iterations per compiled chunk (``lax.fori_loop``), so the whole
fit ``vmap``-s over starting points and over independent curves. optax's Adam and L-BFGS are
offered for comparison.

:func:`_run` drives the compiled chunks: progress lines, a callback after each chunk, Ctrl-C
(the best point of the last completed chunk, status INTERRUPTED), the choice of the best start
and the status of the fit (:mod:`jaxterra.status`).

References
----------
.. [1] Madsen, K., Nielsen, H. B. and Tingleff, O. (2004). Methods for Non-Linear Least Squares
       Problems, 2nd ed., IMM, DTU, Algorithm 3.16.
"""

from __future__ import annotations

import dataclasses
import functools
import math
import time
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .._xla import fast_compile_options
from ..status import CONVERGED, DIVERGED, INTERRUPTED, ITERATION_LIMIT
from .problem import _residuals, _value_and_jac
from .result import FitResult, _finalize

__all__: list[str] = []


# ----------------------------------------------------------------------------- LM
@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class _LMState:
    u: Any
    r: Any
    J: Any
    cost: Any
    lam: Any
    nu: Any
    it: Any
    done: Any
    failures: Any


def _tols(dtype):
    eps = float(jnp.finfo(dtype).eps)
    return max(1e-10, 100 * eps), max(1e-8, math.sqrt(eps))


def _lm_init(problem, u, m, lam0):
    """A state whose first step evaluates the start itself (J = 0 gives a zero step and an
    infinite cost accepts it), so the model is traced once, in the step."""
    p = u.shape[-1]
    return _LMState(u=u, r=jnp.zeros((m,), u.dtype), J=jnp.zeros((m, p), u.dtype),
                    cost=jnp.asarray(jnp.inf, u.dtype), lam=jnp.asarray(lam0, u.dtype),
                    nu=jnp.asarray(2.0, u.dtype), it=jnp.zeros((), jnp.int32),
                    done=jnp.zeros((), bool), failures=jnp.zeros((), jnp.int32))


def _lm_step(problem, s: _LMState, tests, base) -> _LMState:
    ftol, xtol = _tols(s.u.dtype)
    g = s.J.T @ s.r
    A = s.J.T @ s.J
    d = jnp.diag(A)
    D = jnp.maximum(d, 1e-12 * jnp.max(d) + 1e-30)
    delta = jnp.linalg.solve(A + s.lam * jnp.diag(D), -g)
    delta = jnp.where(jnp.isfinite(delta), delta, 0.0)
    u_new = s.u + delta
    r_new, J_new, f_new = _value_and_jac(problem, u_new, tests, base)
    c_new = 0.5 * jnp.sum(r_new * r_new)
    ok = jnp.isfinite(c_new) & jnp.all(jnp.isfinite(J_new)) & (c_new < s.cost)
    pred = -(g @ delta) - 0.5 * delta @ A @ delta
    rho = (s.cost - c_new) / jnp.where(pred > 0, pred, 1e-300)
    lam_ok = s.lam * jnp.maximum(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
    small_step = jnp.linalg.norm(delta) <= xtol * (jnp.linalg.norm(s.u) + xtol)
    small_red = ok & (s.cost - c_new <= ftol * s.cost)
    tiny = s.cost <= 1e-30
    stuck = s.lam > 1e16
    conv = (small_step | small_red | tiny | stuck) & jnp.isfinite(s.cost)
    pick = lambda a, b: jnp.where(ok, a, b)  # noqa: E731
    new = _LMState(
        u=pick(u_new, s.u), r=pick(r_new, s.r), J=pick(J_new, s.J), cost=pick(c_new, s.cost),
        lam=jnp.where(ok, jnp.maximum(lam_ok, 1e-15), s.lam * s.nu),
        nu=jnp.where(ok, 2.0, 2.0 * s.nu).astype(s.nu.dtype), it=s.it + 1, done=conv,
        failures=pick(jnp.asarray(f_new, jnp.int32), s.failures))
    return jax.tree_util.tree_map(lambda old, nw: jnp.where(s.done, old, nw), s, new)


# ----------------------------------------------------------------------------- optax
@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class _OptState:
    u: Any
    opt: Any
    cost: Any
    best_u: Any
    best_cost: Any
    it: Any
    done: Any


def _optimizer(method, learning_rate):
    import optax
    if method == "adam":
        return optax.adam(learning_rate)
    if method == "lbfgs":
        return optax.lbfgs()
    raise ValueError(f"fit: method = {method!r}; expected 'lm', 'adam' or 'lbfgs'")


def _opt_init(problem, method, lr, u, tests, base):
    loss = lambda v: 0.5 * jnp.sum(_residuals(problem, v, tests, base) ** 2)  # noqa: E731
    cost = loss(u)
    opt = _optimizer(method, lr).init(u)
    return _OptState(u=u, opt=opt, cost=cost, best_u=u, best_cost=cost,
                     it=jnp.zeros((), jnp.int32), done=~jnp.isfinite(cost))


def _opt_step(problem, method, lr, s: _OptState, tests, base) -> _OptState:
    import optax
    ftol, _ = _tols(s.u.dtype)
    loss = lambda v: 0.5 * jnp.sum(_residuals(problem, v, tests, base) ** 2)  # noqa: E731
    opt = _optimizer(method, lr)
    cost, grad = jax.value_and_grad(loss)(s.u)
    if method == "lbfgs":
        upd, ost = opt.update(grad, s.opt, s.u, value=cost, grad=grad, value_fn=loss)
    else:
        upd, ost = opt.update(grad, s.opt, s.u)
    u_new = optax.apply_updates(s.u, upd)
    c_new = loss(u_new)
    better = jnp.isfinite(c_new) & (c_new < s.best_cost)
    conv = (jnp.max(jnp.abs(grad)) <= 1e-14) | (
        (method == "lbfgs") & (jnp.abs(s.cost - c_new) <= ftol * s.cost) & (s.it > 2))
    new = _OptState(u=u_new, opt=ost, cost=c_new, best_u=jnp.where(better, u_new, s.best_u),
                    best_cost=jnp.where(better, c_new, s.best_cost), it=s.it + 1,
                    done=conv | ~jnp.isfinite(c_new))
    return jax.tree_util.tree_map(lambda old, nw: jnp.where(s.done, old, nw), s, new)


# ----------------------------------------------------------------------------- compiled chunks
def _over_starts(f, in_axes):
    """``f`` mapped over the leading (starts) axis of its first argument: ``vmap``, or with a
    single start that axis squeezed off and put back, so the model is not traced through one
    more batching pass for nothing (tracing the loop of the one-start six-parameter fit of
    ``benchmarks/fit.py``: 3.3-3.9 s -> 2.7-3.1 s on one core)."""
    mapped = jax.vmap(f, in_axes=in_axes)

    @functools.wraps(f)
    def g(x, *rest):
        if jax.tree_util.tree_leaves(x)[0].shape[0] != 1:
            return mapped(x, *rest)
        one = jax.tree_util.tree_map(lambda a: a[0], x)
        return jax.tree_util.tree_map(lambda a: a[None], f(one, *rest))
    return g


def _over_curves_and_starts(f):
    """``f(state, tests, base, n)`` of a batched fit mapped over its curves (leading axis B of
    every leaf of ``state``, ``tests`` and ``base``) and starts (second axis S of ``state``) in
    one ``vmap`` over the B S pairs, each curve's tests and base repeated once per start: the
    model is traced through one batching pass, not two."""
    mapped = jax.vmap(f, in_axes=(0, 0, 0, None))

    @functools.wraps(f)
    def g(state, tests, base, n):
        b, s = jax.tree_util.tree_leaves(state)[0].shape[:2]
        flat = jax.tree_util.tree_map(lambda a: a.reshape((b * s,) + a.shape[2:]), state)
        rep = functools.partial(jax.tree_util.tree_map, lambda a: jnp.repeat(a, s, axis=0))
        out = mapped(flat, rep(tests), rep(base), n)
        return jax.tree_util.tree_map(lambda a: a.reshape((b, s) + a.shape[1:]), out)
    return g


#: A fit whose iterations are cheap compiles its loop with
#: :func:`jaxterra._xla.fast_compile_options` (LLVM's optimisations and XLA:CPU's MLIR fusion
#: emitters off). Measured on the six-parameter fit of ``benchmarks/fit.py`` (four curves, 20
#: readings, float64, one core of a 2-core CPU), the loop compiled in separate runs: one start,
#: 4.6-5.7 s with XLA's defaults, 2.1-2.3 s with them, an iteration 1.3 ms against 1.4-1.5 ms;
#: 16 starts, 4.6 s against 2.3 s, 18 ms against 20 ms; 128 starts, 8.8 s against 2.3 s, 90 ms
#: against 171 ms. About 30 us are lost per reading, start and iteration, so the loop is
#: compiled fast where readings x starts x ``max_iter`` stay under this budget (under 1 s lost
#: at worst, for the 2-6 s saved).
_FAST_COMPILE_BUDGET = 32_000


def _fast_compile(tests, u0, max_iter) -> bool:
    """Whether the fit's loop is compiled at the lowest optimisation level (see
    :data:`_FAST_COMPILE_BUDGET`): readings x starts x iterations (x curves) under the budget."""
    readings = sum(int(np.size(t.slip)) for t in tests)  # a batch's curves included
    return readings * int(np.shape(u0)[-2]) * int(max_iter) <= _FAST_COMPILE_BUDGET


@functools.lru_cache(maxsize=64)
def _compiled(problem, method, lr, batched, fast=False):
    """``(init, run, fin)`` compiled for one problem: vmapped over starting points (tests and
    base shared), then over curves if ``batched``; ``fast``: the loop at the lowest
    optimisation level (:func:`_fast_compile`)."""
    if method == "lm":
        def init(u, tests, base):
            m = sum(jnp.size(getattr(t, q)) for t in tests for q in problem.quantities) \
                + len(problem.priors)
            return _lm_init(problem, u, m, 1e-3)
        step = functools.partial(_lm_step, problem)
    else:
        init = lambda u, tests, base: _opt_init(problem, method, lr, u, tests, base)  # noqa: E731
        step = functools.partial(_opt_step, problem, method, lr)

    def run(state, tests, base, n):
        return jax.lax.fori_loop(0, n, lambda i, s: step(s, tests, base), state)

    def fin(state, u_start, tests, base):
        if method == "lm":
            r, J, nf = state.r, state.J, state.failures
            u = state.u
        else:
            u = state.best_u
            r, J, nf = _value_and_jac(problem, u, tests, base)
        fields = _finalize(problem, u, r, J, nf, u_start, tests, base)
        return dict(fields, start_values=problem.to_x(u_start))

    init_v = _over_starts(init, in_axes=(0, None, None))
    run_v = _over_starts(run, in_axes=(0, None, None, None))
    fin_v = fin
    if batched:
        init_v = jax.vmap(init_v, in_axes=(0, 0, 0))
        run_v = _over_curves_and_starts(run)
        fin_v = jax.vmap(fin, in_axes=(0, 0, 0, 0))
    # fin runs once per fit on matrices of the parameters' size: compiled for compile time,
    # its run time is negligible either way
    one_shot = fast_compile_options()
    return (jax.jit(init_v), jax.jit(run_v, compiler_options=one_shot if fast else None),
            jax.jit(fin_v, compiler_options=one_shot))


# ----------------------------------------------------------------------------- the run
def _cost_of(state, method):
    return state.cost if method == "lm" else state.best_cost


def _iterate(run, state, method, tests, base, max_iter, chunk, progress, callback):
    """Run compiled chunks until every start is done or ``max_iter``; ``(state, interrupted)``
    with the state of the last completed chunk."""
    it = 0
    t0 = time.perf_counter()
    chunk = max(1, int(chunk or max_iter))
    try:
        while it < max_iter:
            k = min(chunk, max_iter - it)
            new = run(state, tests, base, jnp.asarray(k, jnp.int32))
            jax.block_until_ready(new)
            state = new
            it += k
            best = float(np.nanmin(np.asarray(_cost_of(state, method))))
            if progress:
                print(f"fit: iteration {it}/{max_iter}, best cost {best:.6g}, "
                      f"{np.mean(np.asarray(state.done)):.0%} converged, "
                      f"{time.perf_counter() - t0:.1f} s", flush=True)
            if callback is not None:
                callback(it, best)
            if bool(np.all(np.asarray(state.done))):
                break
    except KeyboardInterrupt:
        return state, True
    return state, False


def _fit_status(done, finite, interrupted):
    """The :mod:`jaxterra.status` code of each fit from its best start's flags."""
    status = np.where(done & finite, CONVERGED, ITERATION_LIMIT)
    status = np.where(finite, status, DIVERGED)
    if interrupted:
        status = np.where(done & finite, CONVERGED, INTERRUPTED)
    return status


def _run(problem, method, lr, batched, u0, tests, base, max_iter, chunk, progress, callback):
    """Fit from the starting points ``u0`` (..., n_starts, p) and keep the best start."""
    init, run, fin = _compiled(problem, method, lr, batched, _fast_compile(tests, u0, max_iter))
    state = init(u0, tests, base)
    jax.block_until_ready(state)
    state, interrupted = _iterate(run, state, method, tests, base, max_iter, chunk, progress,
                                  callback)
    state, u0 = jax.device_get((state, u0))  # small: the best start is picked on the host
    c_all = np.asarray(_cost_of(state, method))
    c_np = np.where(np.isfinite(c_all), c_all, np.inf)
    best = np.argmin(c_np, axis=-1)  # over starts
    take = lambda a: np.take_along_axis(  # noqa: E731
        np.asarray(a), best.reshape(best.shape + (1,) * (np.ndim(a) - best.ndim)),
        axis=best.ndim).squeeze(best.ndim)
    u_start = take(u0)
    done = take(state.done)
    iters = take(state.it)
    finite = np.isfinite(np.take_along_axis(c_np, best[..., None], -1)[..., 0])
    status = _fit_status(done, finite, interrupted)
    best_state = jax.tree_util.tree_map(take, state)
    fields = fin(best_state, u_start, tests, base)
    return FitResult(**fields, status=jnp.asarray(status, jnp.int32),
                     iterations=jnp.asarray(iters), best_start=jnp.asarray(best),
                     names=problem.names, quantities=problem.quantities, bounds=problem.bounds,
                     model=problem.model, intervals=problem.intervals, priors=problem.priors)
