"""The two entry points of fitting: :func:`fit_soil` (one test or several jointly) and
:func:`fit_batch` (many independent curves in one vmapped call)."""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np

from ._data import MeasuredTest, stack_tests
from .problem import SOIL_PARAMETERS, _setup, _start_points
from .result import FitResult
from .solvers import _run

__all__ = ["fit_soil", "fit_batch"]


def _default_chunk(chunk, max_iter, progress, callback):
    if chunk is None:
        return 10 if (progress or callback is not None) else max_iter
    return chunk


def fit_soil(tests, free=SOIL_PARAMETERS, *, start, model=None, bounds=None, weights=None,
             quantities=None, method="lm", max_iter=100, starts=(), n_starts=1, key=None,
             spread=0.5, learning_rate=0.05, progress=False, chunk=None,
             callback=None) -> FitResult:
    """Fit the ``free`` parameters of ``start`` to one measured test or several jointly.

    Parameters
    ----------
    tests : a :class:`MeasuredTest` or a sequence of them (fitted jointly: e.g. two wheel
        widths, which is what separates k_c from k_phi; any mix of wheels, tires and tracks)
    free : names of the fitted leaves, e.g. ``("c", "phi", "K")``; any named leaf of ``start``:
        a soil law's own parameter as ``"pressure_sinkage.<field>"`` or ``"shear.<field>"``,
        "distribution.n1" for a dict start; a comma-separated string is accepted
    start : the starting point and the fixed values: a :class:`Soil` (with its laws), a
        catalogue name, or a dict ``{"soil": Soil, "distribution": ...}``
    model : ``model(params, test) -> Prediction``; default :func:`jaxterra.steady_state` of the
        test's gear (:class:`SteadyModel`). Give ``(model, "rev")`` for a model that only
        supports reverse-mode differentiation.
    bounds : ``{name: (lo, hi)}`` or :class:`Bound` overriding the defaults
        (:data:`DEFAULT_BOUNDS`: c, k_c, k_phi, K > 0; phi in (0, pi/2); n in (0.05, 2.5); a
        law parameter not listed there, such as a user's own law's, is unbounded, x = u:
        see :mod:`jaxterra.fit._transforms`)
    weights : ``{quantity: w}`` multiplying the scaled residuals (default 1)
    quantities : which of "drawbar_pull", "sinkage", "torque" to fit (default: all measured)
    method : "lm" (Levenberg-Marquardt, default), "adam" or "lbfgs" (optax)
    max_iter : iteration limit
    starts : further starting points (Soil objects or catalogue names)
    n_starts : total number of starts (random draws around ``start`` make up the rest); all
        starts run at once (``vmap``) and the lowest cost wins
    key : PRNG key for the random starts; spread : their std in the unconstrained coordinates
    learning_rate : for Adam
    progress : print progress every ``chunk`` iterations; callback : ``f(iteration, cost)``
        called after each chunk
    chunk : iterations per compiled chunk (default all at once, or 10 with progress/callback)

    Returns
    -------
    :class:`FitResult` with a :mod:`jaxterra.status` code. Ctrl-C (KeyboardInterrupt) during
    the fit returns the best point of the last completed chunk with status INTERRUPTED.
    """
    problem, tests, base, _ = _setup(tests, free, start, model, bounds, weights, quantities)
    u0 = _start_points(problem, base, starts, n_starts, key, spread)
    chunk = _default_chunk(chunk, max_iter, progress, callback)
    return _run(problem, method, learning_rate, False, u0, tests, base, max_iter, chunk,
                progress, callback)


def _batched_tests(tests) -> tuple[tuple, int]:
    """The batched tests of :func:`fit_batch` as a tuple, and their batch size B."""
    if isinstance(tests, MeasuredTest):
        tests = (tests,)
    elif isinstance(tests, (list, tuple)) and tests and \
            np.ndim(np.asarray(tests[0].slip)) == 1:
        tests = (stack_tests(tests),)
    tests = tuple(tests)
    B = int(np.shape(tests[0].slip)[0])
    for t in tests:
        if np.ndim(np.asarray(t.slip)) != 2 or np.shape(t.slip)[0] != B:
            raise ValueError("fit_batch: every batched test needs a leading axis of the same "
                             "size (see stack_tests)")
    return tests, B


def fit_batch(tests, free=SOIL_PARAMETERS, *, start, model=None, bounds=None, weights=None,
              quantities=None, method="lm", max_iter=100, starts=(), n_starts=1, key=None,
              spread=0.5, learning_rate=0.05, progress=False, chunk=None,
              callback=None) -> FitResult:
    """Many independent fits in one vmapped call: one fit per curve.

    Parameters
    ----------
    tests : a batched :class:`MeasuredTest` (leading axis B, see :func:`stack_tests`), or a
        sequence of tests of one gear type (stacked here); or a tuple of batched tests, fitted
        jointly within each batch element (e.g. two widths per soil)
    start : the start and fixed values, shared (leaves scalar) or per curve (leaves of leading
        size B), e.g. a Soil whose n differs per curve
    other parameters : as :func:`fit_soil`

    Returns
    -------
    A :class:`FitResult` whose arrays have a leading axis B; ``result[i]`` is fit i.
    """
    tests, B = _batched_tests(tests)
    problem, tests, base, _ = _setup(tests, free, start, model, bounds, weights, quantities,
                                     batched=True)

    def per_curve(x):  # leaves of leading size B are per curve; others are shared
        x = jnp.asarray(x, jnp.result_type(float))
        if x.ndim and x.shape[0] == B:
            return x
        return jnp.broadcast_to(x, (B,) + x.shape)

    base = jax.tree_util.tree_map(per_curve, base)
    u0 = _start_points(problem, base, starts, n_starts, key, spread)
    chunk = _default_chunk(chunk, max_iter, progress, callback)
    return _run(problem, method, learning_rate, True, u0, tests, base, max_iter, chunk,
                progress, callback)
