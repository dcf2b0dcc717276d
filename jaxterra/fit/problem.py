"""The least-squares problem of a fit: named leaves, the model, the scaled residuals, set-up.

The problem: find the free parameters x (a subset of the named leaves of a pytree such as a
:class:`~jaxterra.Soil`) minimising 0.5 ||r(x)||^2, with residuals scaled per quantity

    r = (DP_model - DP) / W,   (z_model - z) / z_scale,   (T_model - T) / (W r),

over every measured slip of every test in the fit. Parameters are bounded through smooth maps
x = x(u) (:mod:`jaxterra.fit._transforms`); the optimisers (:mod:`jaxterra.fit.solvers`) work
on unconstrained u.

A leaf is named by its path of fields and keys joined by dots: ``"c"``, ``"soil.phi"``,
``"distribution.n1"``, and a soil law's own parameter ``"pressure_sinkage.m"`` or
``"shear.residual_ratio"`` (the law objects are fields of :class:`~jaxterra.Soil`).
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable
from typing import Any, NamedTuple

import jax
import jax.numpy as jnp
import numpy as np

from .._xla import fast_compile_options
from ..soil import Soil
from ._data import QUANTITIES, MeasuredTest
from ._transforms import bound_for, typical_scale

__all__ = ["Prediction", "SteadyModel", "steady_model", "residual_function", "get_leaf",
           "set_leaf", "SOIL_PARAMETERS"]

#: the six classical soil parameters (the default ``free`` of a fit)
SOIL_PARAMETERS = ("c", "phi", "k_c", "k_phi", "n", "K")


class Prediction(NamedTuple):
    """Model output for one test: arrays over its slips (S,). ``lateral_force`` [N] is None
    (absent) for a model that does not predict it; fitting a measured lateral force with such
    a model is refused."""

    drawbar_pull: Any
    sinkage: Any
    torque: Any
    status: Any = 0
    lateral_force: Any = None


@dataclasses.dataclass(frozen=True, eq=False)
class SteadyModel:
    """The default model: :func:`jaxterra.steady_state` of the test's running gear at its load
    and slips. ``params`` is a :class:`Soil`, or a dict with key ``"soil"`` and optionally
    ``"distribution"`` (fitted leaves of a stress-distribution pytree); ``options`` are passed
    on to ``steady_state`` (e.g. ``distribution=``, ``rule=``). A test's ``slip_angle`` is
    passed as ``slip_angle=`` only when it is given (a straight-running test calls
    ``steady_state`` exactly as before); the lateral force is read from the operating point's
    ``lateral_force`` where it has one."""

    options: tuple = ()
    #: ``steady_state`` broadcasts: a group of tests is evaluated in one call (no ``vmap``)
    broadcasts = True

    def __call__(self, params, test: MeasuredTest) -> Prediction:
        from ..steady import steady_state  # looked up at call time (tests replace it)
        kw = dict(self.options)
        if isinstance(params, dict):
            soil = params["soil"]
            if "distribution" in params:
                kw["distribution"] = params["distribution"]
        else:
            soil = params
        if getattr(test, "slip_angle", None) is not None:
            kw["slip_angle"] = test.slip_angle
        op = steady_state(soil, test.gear, test.load, test.slip, **kw)
        return Prediction(op.drawbar_pull, op.sinkage, op.torque, op.status,
                          getattr(op, "lateral_force", None))


@functools.cache
def steady_model(**options) -> SteadyModel:
    """A cached :class:`SteadyModel` (same options -> same object -> no recompilation)."""
    return SteadyModel(tuple(sorted(options.items())))


# ----------------------------------------------------------------------------- named leaves
def _split(obj, name):
    parts = name.split(".")
    if not isinstance(obj, Soil) and isinstance(obj, dict) and parts[0] not in obj \
            and "soil" in obj:
        parts = ["soil"] + parts
    return parts


def get_leaf(obj, name: str):
    """The leaf ``name`` ("c", "soil.phi", "distribution.n1", "pressure_sinkage.m") of a pytree
    of dataclasses and dicts; a bare soil name inside a dict with key "soil" refers to that
    soil."""
    for p in _split(obj, name):
        if isinstance(obj, dict):
            if p not in obj:
                raise ValueError(f"fit: parameter {name!r}: no key {p!r}")
            obj = obj[p]
        else:
            if not hasattr(obj, p):
                raise ValueError(f"fit: parameter {name!r}: {type(obj).__name__} has no "
                                 f"field {p!r}")
            obj = getattr(obj, p)
    return obj


def set_leaf(obj, name: str, value):
    """A copy of ``obj`` with leaf ``name`` replaced (see :func:`get_leaf`)."""
    def rec(o, parts):
        if not parts:
            return value
        p, rest = parts[0], parts[1:]
        if isinstance(o, dict):
            return {**o, p: rec(o[p], rest)}
        return dataclasses.replace(o, **{p: rec(getattr(o, p), rest)})
    return rec(obj, _split(obj, name))


def _check_leaf(obj, name: str) -> None:
    """Raise unless ``name`` names a numeric leaf of ``obj`` (not a law or another pytree)."""
    leaf = get_leaf(obj, name)  # raises for unknown names
    if dataclasses.is_dataclass(leaf):
        fields = [f.name for f in dataclasses.fields(leaf) if not f.metadata.get("static")]
    elif isinstance(leaf, dict):
        fields = list(leaf)
    else:
        return
    hint = (f"; name one of its parameters: {', '.join(f'{name}.{f}' for f in fields)}"
            if fields else "; it has no parameters of its own")
    raise ValueError(f"fit: parameter {name!r} is a {type(leaf).__name__}, not a number" + hint)


# ----------------------------------------------------------------------------- the problem
@dataclasses.dataclass(frozen=True)
class _Problem:
    names: tuple
    bounds: tuple
    model: Callable
    quantities: tuple
    weights: tuple
    jacobian: str = "fwd"
    #: Gaussian priors ((index of the parameter, mean, sd, weight), ...): residual rows
    #: weight (x_k - mean) / sd appended after the data (weight: the data's noise level)
    priors: tuple = ()
    #: "readings" (independent readings) or "trials" (cluster-robust by trial id)
    intervals: str = "readings"

    def prior_residuals(self, u):
        x = self.to_x(u) if self.priors else None
        return [w * (x[..., k] - m) / sd for k, m, sd, w in self.priors]

    def build(self, u, base):
        obj = base
        for k, (name, b) in enumerate(zip(self.names, self.bounds)):
            obj = set_leaf(obj, name, b.to_x(u[..., k]))
        return obj

    def to_x(self, u):
        return jnp.stack([b.to_x(u[..., k]) for k, b in enumerate(self.bounds)], -1)

    def dx_du(self, u):
        return jnp.stack([b.dx_du(u[..., k]) for k, b in enumerate(self.bounds)], -1)

    def to_u(self, x):
        return jnp.stack([b.to_u(x[..., k]) for k, b in enumerate(self.bounds)], -1)


def _scale(test, q):
    """Residual scale of quantity q, shaped like the test's slips."""
    shape = jnp.shape(test.slip)

    def per_test(x):  # (G,) -> (G, 1)
        return jnp.reshape(x, jnp.shape(x) + (1,) * (len(shape) - jnp.ndim(x)))
    if q in ("drawbar_pull", "lateral_force"):
        return test.load
    if q == "sinkage":
        return jnp.broadcast_to(per_test(test.sinkage_scale), shape)
    return test.load * per_test(test.length_scale)


def _group(tests, axis):
    """Tests of one kind of running gear stacked into groups along ``axis`` (0 for single
    tests, 1 for batched ones), so the model is traced once per group."""
    groups: dict = {}
    for t in tests:
        t = t.unlabelled()
        key = (jax.tree_util.tree_structure(t), np.shape(t.slip)[axis])
        groups.setdefault(key, []).append(t)
    return tuple(jax.tree_util.tree_map(lambda *xs: _stack(xs, axis), *g)
                 for g in groups.values())


def _concrete(xs) -> bool:
    return not any(isinstance(x, jax.core.Tracer) for x in xs)


def _stack(xs, axis):
    """Stacked in NumPy where every piece is concrete (the usual case: measured data), so
    that setting a fit up compiles nothing; a traced piece is stacked by JAX."""
    if _concrete(xs):
        return _as_float(np.stack([_as_float(x) for x in xs], axis))
    return jnp.stack([jnp.asarray(x) for x in xs], axis)


def _as_float(x):
    """A concrete leaf as a NumPy array, of the default float dtype where it is a Python number
    or floating: starts and tests that differ only in how their numbers were written (1500,
    1500.0, np.float64(1500.0), jnp.asarray(1500.0)) share one compiled fit. Integer and
    boolean arrays and traced leaves are kept."""
    if isinstance(x, jax.core.Tracer) or isinstance(x, bool):
        return x
    a = np.asarray(x)
    if a.dtype.kind == "f" or isinstance(x, (int, float)):
        return a.astype(jnp.result_type(float))
    return a


def _call_model(model, obj, test, quantities=()):
    pred = model(obj, test)
    shape = jnp.shape(test.slip)
    lat = getattr(pred, "lateral_force", None)
    if lat is None:
        if "lateral_force" in quantities:
            raise ValueError("fit: the model predicts no lateral_force (Prediction."
                             "lateral_force is None); leave it out of quantities= or use a "
                             "model that predicts it")
        lat = jnp.nan
    return Prediction(*(jnp.broadcast_to(jnp.asarray(x), shape) for x in pred[:3]),
                      status=jnp.broadcast_to(jnp.asarray(pred.status, jnp.int32), shape),
                      lateral_force=jnp.broadcast_to(jnp.asarray(lat), shape))


def _broadcast_group(model, group):
    """A group of tests (leading axis G) as one test whose arrays broadcast, for a model that
    broadcasts (``model.broadcasts``): the gear's per-test scalars (G,) as (G, 1) against the
    readings' (G, S), so the model is traced once with no batching pass over the tests (the
    loop of the six-parameter fit of ``benchmarks/fit.py``, four tests in one group: traced in
    1.5 s instead of 2.7-3.1 s on one core). None (map the model over the tests) for other
    models or gear leaves of other shapes."""
    if not getattr(model, "broadcasts", False):
        return None
    g = jnp.shape(group.slip)[0]
    leaves = jax.tree_util.tree_leaves(group.gear)
    if not all(jnp.shape(x) == (g,) for x in leaves):
        return None
    gear = jax.tree_util.tree_map(lambda x: x[:, None], group.gear)
    return dataclasses.replace(group, gear=gear)


def _parts(problem, u, tests, base):
    """Per-quantity lists of (scaled residual, scaled measurement, mask, R^2 factor, trial id)
    and model statuses; ``u = None``: no model evaluation (the residual slot holds the
    measurement). Trial ids are NaN for readings without one."""
    obj = problem.build(u, base) if u is not None else None
    out = {q: [] for q in problem.quantities}
    statuses = []
    for t in tests:  # groups of tests with a leading axis (one model trace per group)
        if obj is not None:
            flat = _broadcast_group(problem.model, t)
            if flat is not None:
                pred = _call_model(problem.model, obj, flat, problem.quantities)
            else:
                pred = jax.vmap(_call_model, in_axes=(None, None, 0, None))(
                    problem.model, obj, t, problem.quantities)
            statuses.append(pred.status)
        for q, w in zip(problem.quantities, problem.weights):
            meas = getattr(t, q)
            mask = jnp.isfinite(meas)
            ms = jnp.where(mask, meas, 0.0)
            s = _scale(t, q)
            pq = jnp.where(mask, getattr(pred, q), 0.0) if obj is not None else ms
            # R^2 factor: sinkage in metres (a per-test scale would hide the between-test
            # variation); DP/W and T/(W r) as scaled
            f = s if q == "sinkage" else jnp.ones_like(s)
            trial = (jnp.full(jnp.shape(ms), jnp.nan, ms.dtype) if t.trial is None
                     else jnp.broadcast_to(t.trial, jnp.shape(ms)))
            out[q].append(((w * (pq - ms) / s).ravel(), (ms / s).ravel(), mask.ravel(),
                           f.ravel(), trial.ravel()))
    return out, statuses


def _residuals(problem, u, tests, base, with_failures=False):
    out, statuses = _parts(problem, u, tests, base)
    r = jnp.concatenate([p[0] for q in problem.quantities for p in out[q]]
                        + [jnp.reshape(v, (1,)) for v in problem.prior_residuals(u)])
    if not with_failures:
        return r
    failures = sum(jnp.sum(st != 0) for st in statuses)
    return r, failures


def _value_and_jac(problem, u, tests, base):
    """Residuals r(u), Jacobian dr/du (forward mode: p tangents) and model failure count."""
    def f(v):
        r, nf = _residuals(problem, v, tests, base, with_failures=True)
        return r, (r, nf)
    if problem.jacobian == "rev":
        J, (r, nf) = jax.jacrev(f, has_aux=True)(u)
    else:
        J, (r, nf) = jax.jacfwd(f, has_aux=True)(u)
    return r, J, nf


def residual_function(tests, free, *, start, model=None, bounds=None, weights=None,
                      quantities=None):
    """``(r, to_u, to_x)``: the scaled residual vector r(u) of a fit as a plain function of the
    unconstrained coordinates u, and the maps between u and the physical values (for
    benchmarks and custom optimisers)."""
    problem, tests, base, _ = _setup(tests, free, start, model, bounds, weights, quantities)
    return (lambda u: _residuals(problem, u, tests, base)), problem.to_u, problem.to_x


# ----------------------------------------------------------------------------- set-up
def _as_obj(s):
    if isinstance(s, str):
        from .. import catalogue
        return catalogue.soil(s)
    return s


def _as_tests(tests) -> tuple:
    if isinstance(tests, MeasuredTest):
        tests = (tests,)
    tests = tuple(tests)
    if not tests:
        raise ValueError("fit: no tests given")
    for t in tests:
        if not isinstance(t, MeasuredTest):
            raise ValueError(f"fit: expected MeasuredTest objects, got {type(t).__name__}")
    return tests


def _free_names(free) -> tuple:
    if isinstance(free, str):
        free = tuple(s.strip() for s in free.split(",") if s.strip())
    free = tuple(free)
    if not free:
        raise ValueError("fit: no free parameters given")
    if len(set(free)) != len(free):
        raise ValueError(f"fit: repeated parameter in free = {free}")
    return free


def _quantities(tests, quantities) -> tuple:
    """The fitted quantities: as given (checked), or every quantity measured somewhere."""
    if quantities is None:
        return tuple(q for q in QUANTITIES if any(
            np.any(np.isfinite(np.asarray(getattr(t, q)))) for t in tests))
    quantities = tuple(quantities)
    for q in quantities:
        if q not in QUANTITIES:
            raise ValueError(f"fit: unknown quantity {q!r}; expected some of {QUANTITIES}")
    return quantities


def _weights(weights, quantities) -> tuple:
    weights = dict(weights or {})
    for q in weights:
        if q not in QUANTITIES:
            raise ValueError(f"fit: weights: unknown quantity {q!r}")
    return tuple(float(weights.get(q, 1.0)) for q in quantities)


def _priors(priors, free, bnds, noise) -> tuple:
    """((index, mean, sd, weight), ...) of Gaussian priors ``{name: (mean, sd)}`` on free
    parameters (physical units), weight = the data's noise level ``noise`` [scaled units]."""
    out = []
    for name, ms in dict(priors or {}).items():
        if name not in free:
            raise ValueError(f"fit: priors: {name!r} is not a free parameter (free = {free})")
        try:
            mean, sd = (float(v) for v in ms)
        except (TypeError, ValueError):
            raise ValueError(f"fit: priors[{name!r}] = {ms!r}: expected (mean, sd) in the "
                             "parameter's units") from None
        if not (math.isfinite(mean) and sd > 0 and math.isfinite(sd)):
            raise ValueError(f"fit: priors[{name!r}] = ({mean!r}, {sd!r}): the mean must be "
                             "finite and the sd > 0")
        out.append((free.index(name), mean, sd, float(noise)))
    return tuple(out)


def _interval_method(intervals, tests) -> str:
    """"readings" or "trials": "auto" is "trials" where any test carries trial ids."""
    if intervals == "auto":
        return "trials" if any(t.trial is not None for t in tests) else "readings"
    if intervals not in ("readings", "trials"):
        raise ValueError(f"fit: intervals = {intervals!r}; expected 'auto', 'readings' or "
                         "'trials'")
    if intervals == "trials" and not any(t.trial is not None for t in tests):
        raise ValueError("fit: intervals = 'trials' needs trial ids (MeasuredTest.trial)")
    return intervals


def _setup(tests, free, start, model, bounds, weights, quantities, batched=False, priors=None,
           noise=1.0, intervals="auto"):
    """``(problem, grouped tests, base, bounds)`` of a fit, every argument checked."""
    tests = _as_tests(tests)
    free = _free_names(free)
    base = _as_obj(start)
    for name in free:
        _check_leaf(base, name)
    base = jax.tree_util.tree_map(_as_float, base)
    bnds = tuple(bound_for(n, bounds) for n in free)
    quantities = _quantities(tests, quantities)
    w = _weights(weights, quantities)
    model = steady_model() if model is None else model
    jac = "fwd"
    if isinstance(model, tuple):  # (model, "rev")
        model, jac = model
    problem = _Problem(names=free, bounds=bnds, model=model, quantities=quantities, weights=w,
                       jacobian=jac, priors=_priors(priors, free, bnds, noise),
                       intervals=_interval_method(intervals, tests))
    return problem, _group(tests, 1 if batched else 0), base, bnds


def _start_points(problem, base, starts, n_starts, key, spread):
    """Starting points in u: the start itself, then ``starts`` (objects or catalogue names),
    then random draws around the start (normal in u with std ``spread``). A start on a
    one-sided bound (c = 0 for c > 0) is moved to one typical scale inside it, where the
    log map can move it (:func:`inside_bounds`)."""
    def u_of(obj):  # the map in JAX: NumPy's log may differ from XLA's in the last bit
        return _to_u(problem, jnp.asarray(inside_bounds(problem, _start_values(problem, obj))[0]))
    us = [u_of(base)]
    for s in starts or ():
        us.append(jnp.broadcast_to(u_of(_as_obj(s)), us[0].shape))
    u0 = _stack(us, -2)  # (..., n_given, p)
    if n_starts > len(us):
        key = jax.random.PRNGKey(0) if key is None else key
        extra = n_starts - len(us)
        noise = spread * _normal(u0.shape[:-2] + (extra, u0.shape[-1]), u0.dtype)(key)
        u0 = jnp.concatenate([u0, u0[..., :1, :] + noise], -2)
    return u0


@functools.cache
def _normal(shape, dtype):
    """``jax.random.normal`` of one shape, compiled for compile time
    (:func:`jaxterra._xla.fast_compile_options`): 0.11 s against 0.5-1.1 s on one core, the
    same draws to the last bit or two (4e-16)."""
    return jax.jit(lambda key: jax.random.normal(key, shape, dtype),
                   compiler_options=fast_compile_options())


@functools.partial(jax.jit, static_argnums=0)
def _to_u(problem, x):
    """``problem.to_u`` compiled once per problem (op by op, it dispatched a dozen small
    compilations in every first fit)."""
    return problem.to_u(x)


def _start_values(problem, obj):
    """The free parameters' values in ``obj`` (..., p): NumPy where they are concrete."""
    leaves = [get_leaf(obj, n) for n in problem.names]
    dtype = jnp.result_type(float)
    if _concrete(leaves):
        return np.stack([np.asarray(v, dtype) for v in leaves], -1)
    return jnp.stack([jnp.asarray(v, dtype) for v in leaves], -1)


def inside_bounds(problem, x):
    """``(x', moved)``: starting values with each one on (or beyond) a one-sided bound moved one
    typical scale inside it (:func:`jaxterra.fit._transforms.typical_scale`); ``moved`` names
    the parameters moved (concrete starts only). The log map x = lo + exp(u) cannot leave a
    start at lo: it would sit at exp(-200) with a zero gradient."""
    xp = np if isinstance(x, np.ndarray) else jnp
    cols, moved = [], []
    for k, (name, b) in enumerate(zip(problem.names, problem.bounds)):
        xk = x[..., k]
        if b.kind in ("log", "neglog"):
            edge = b.lo if b.kind == "log" else b.hi
            sign = 1.0 if b.kind == "log" else -1.0
            scale = typical_scale(name, b)
            on = sign * (xk - edge) <= 1e-9 * scale
            try:
                if bool(np.any(np.asarray(on))):
                    moved.append(name)
            except jax.errors.ConcretizationTypeError:  # pragma: no cover - traced start
                pass
            xk = xp.where(on, edge + sign * scale, xk)
        cols.append(xk)
    return xp.stack(cols, -1), tuple(moved)
