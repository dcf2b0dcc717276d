"""The two entry points of fitting: :func:`fit_soil` (one test or several jointly) and
:func:`fit_batch` (many independent curves in one vmapped call)."""

from __future__ import annotations

import dataclasses
import math

import jax
import jax.numpy as jnp
import numpy as np

from ._data import MeasuredTest, stack_tests
from ._transforms import typical_scale
from .plausibility import SOIL_TYPES
from .problem import SOIL_PARAMETERS, _setup, _start_points, _start_values, inside_bounds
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
             callback=None, priors=None, prior_noise=None, intervals="auto",
             soil_type="") -> FitResult:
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
    priors : Gaussian priors ``{name: (mean, sd)}`` on free parameters, in their physical
        units (from a plate test, a catalogue soil or the user): each adds the residual
        w (x - mean) / sd, w the data's noise level
    prior_noise : w, the standard deviation of one scaled residual (DP/W...) [-]; default
        estimated by a first fit without the priors (s = sqrt(RSS / (m - p)))
    intervals : "auto" (default: "trials" where any test has trial ids, else "readings"),
        "readings" (readings independent) or "trials" (the scatter between trials, see
        :mod:`jaxterra.fit._uncertainty`)
    soil_type : the declared soil type for the plausibility report (one of
        :data:`jaxterra.fit.plausibility.SOIL_TYPES`, "" for none)

    Returns
    -------
    :class:`FitResult` with a :mod:`jaxterra.status` code. Ctrl-C (KeyboardInterrupt) during
    the fit returns the best point of the last completed chunk with status INTERRUPTED.
    ``summary()`` says whether the optimiser converged and, separately, whether the fit
    describes the data and its soil is plausible.
    """
    _check_soil_type(soil_type)
    chunk = _default_chunk(chunk, max_iter, progress, callback)
    common = (tests, free, start, model, bounds, weights, quantities)
    problem, g_tests, base, _ = _setup(*common, intervals=intervals)
    notes = _moved_notes(problem, base)
    if priors and prior_noise is None:  # the data's noise level from a fit without priors
        u0 = _start_points(problem, base, starts, n_starts, key, spread)
        first = _run(problem, method, learning_rate, False, u0, g_tests, base, max_iter,
                     chunk, progress, callback)
        dof = max(int(first.n_points) - len(problem.names), 1)
        prior_noise = math.sqrt(max(2.0 * float(first.cost) / dof, 1e-30))
        base, starts, n_starts = first.params, (), 1
        notes += (f"priors weighted by the data's noise level {prior_noise:.3g} (scaled "
                  "residual sd of a first fit without them)",)
    if priors:
        problem, g_tests, _, _ = _setup(*common, priors=priors, noise=prior_noise,
                                        intervals=intervals)
    u0 = _start_points(problem, base, starts, n_starts, key, spread)
    result = _run(problem, method, learning_rate, False, u0, g_tests, base, max_iter, chunk,
                  progress, callback)
    return dataclasses.replace(result, soil_type=soil_type, notes=notes)


def _check_soil_type(soil_type):
    if soil_type and soil_type not in SOIL_TYPES:
        raise ValueError(f"fit: soil_type = {soil_type!r}; expected one of "
                         f"{sorted(SOIL_TYPES)} or ''")


def _moved_notes(problem, base) -> tuple:
    """Notes on free parameters whose start sat on a one-sided bound (moved inside it)."""
    _, moved = inside_bounds(problem, _start_values(problem, base))
    notes = []
    for nm in moved:
        b = problem.bounds[problem.names.index(nm)]
        edge = b.lo if b.kind == "log" else b.hi
        notes.append(f"{nm} started on its bound ({edge:g}), where the fit cannot move it; "
                     f"started {typical_scale(nm, b):g} inside it instead")
    return tuple(notes)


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
              callback=None, priors=None, prior_noise=None, intervals="auto",
              soil_type="") -> FitResult:
    """Many independent fits in one vmapped call: one fit per curve.

    Parameters
    ----------
    tests : a batched :class:`MeasuredTest` (leading axis B, see :func:`stack_tests`), or a
        sequence of tests of one gear type (stacked here); or a tuple of batched tests, fitted
        jointly within each batch element (e.g. two widths per soil)
    start : the start and fixed values, shared (leaves scalar) or per curve (leaves of leading
        size B), e.g. a Soil whose n differs per curve
    priors : as :func:`fit_soil`, with ``prior_noise`` required (one noise level for the batch)
    other parameters : as :func:`fit_soil`

    Returns
    -------
    A :class:`FitResult` whose arrays have a leading axis B; ``result[i]`` is fit i.
    """
    _check_soil_type(soil_type)
    if priors and prior_noise is None:
        raise ValueError("fit_batch: priors need prior_noise= (the sd of one scaled residual); "
                         "fit_soil estimates it per fit")
    tests, B = _batched_tests(tests)
    problem, tests, base, _ = _setup(tests, free, start, model, bounds, weights, quantities,
                                     batched=True, priors=priors,
                                     noise=1.0 if prior_noise is None else prior_noise,
                                     intervals=intervals)

    def per_curve(x):  # leaves of leading size B are per curve; others are shared
        x = jnp.asarray(x, jnp.result_type(float))
        if x.ndim and x.shape[0] == B:
            return x
        return jnp.broadcast_to(x, (B,) + x.shape)

    base = jax.tree_util.tree_map(per_curve, base)
    u0 = _start_points(problem, base, starts, n_starts, key, spread)
    chunk = _default_chunk(chunk, max_iter, progress, callback)
    result = _run(problem, method, learning_rate, True, u0, tests, base, max_iter, chunk,
                  progress, callback)
    return dataclasses.replace(result, soil_type=soil_type)
