"""Pathwise sensitivities of a sweep: gradients of each metric's sample mean with respect to
every distribution parameter (:func:`sensitivities`)."""

from __future__ import annotations

import dataclasses
import math
import sys
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import status as _status
from .spec import _CACHE, _call_model, _structure_key

__all__ = ["Sensitivities", "sensitivities"]


@dataclasses.dataclass
class Sensitivities:
    """Pathwise gradients of sample means with respect to distribution parameters.

    Attributes
    ----------
    mean : metric -> sample mean over the converged samples (array for per-slip metrics)
    gradient : metric -> variable -> parameter -> d mean / d parameter (same shape as the mean)
    n_used : number of converged samples the means are over
    not_differentiable : metrics left out, with the reason
    parameters : variable -> parameter -> the parameter's value
    """

    mean: dict[str, np.ndarray]
    gradient: dict[str, dict[str, dict[str, np.ndarray]]]
    n_used: int
    not_differentiable: dict[str, str]
    parameters: dict[str, dict[str, float]]
    kinds: dict[str, str] = dataclasses.field(default_factory=dict)

    def scale(self, variable: str, parameter: str) -> float:
        """Factor turning d mean / d parameter into the change of the mean for a 100 %
        relative change of the parameter: ``|value|``, except for a log-normal's mu, whose
        derivative already is per relative change of the median exp(mu) (scale 1); 0 for an
        infinite value (an open truncation bound)."""
        if self.kinds.get(variable) == "lognormal" and parameter == "mu":
            return 1.0
        val = self.parameters[variable][parameter]
        return abs(val) if math.isfinite(val) else 0.0

    def rows(self, scaled: bool = False) -> list[dict[str, Any]]:
        """Flat rows ``{"metric", "variable", "parameter", "value"}`` (``scaled``: gradient
        times :meth:`scale`, the change of the mean per relative change)."""
        out = []
        for m, per_var in self.gradient.items():
            for v, per_p in per_var.items():
                for p, g in per_p.items():
                    g = np.asarray(g) * (self.scale(v, p) if scaled else 1.0)
                    out.append({"metric": m, "variable": v, "parameter": p,
                                "value": g.tolist()})
        return out


def sensitivities(
    spec,
    *,
    n_samples: int | None = None,
    chunk_size: int | None = None,
    metrics: list[str] | None = None,
    variables: list[str] | None = None,
    progress: bool = False,
) -> Sensitivities:
    """Gradients of each metric's sample mean with respect to every distribution parameter.

    The pathwise (reparameterisation) estimator: every sample is a differentiable function
    x = F(z; theta) of the distribution parameters theta at fixed latent normals z (see
    :mod:`jaxterra.sweep.distributions`), so d/dtheta (1/N) sum_k m(x_k) =
    (1/N) sum_k dm/dx dx/dtheta, computed by forward-mode AD (``jax.jacfwd``, one tangent per
    parameter, which for the dozen or so parameters of a soil model compiles faster than
    reverse mode) through the sampler and the model (for :class:`~jaxterra.sweep.Mobility`,
    through :func:`jaxterra.steady_state` and its implicit sinkage derivative), chunk by chunk.
    It is the exact derivative of the sample mean with common random numbers, and an
    unbiased estimate of the derivative of the expectation for metrics that are continuous in
    the inputs. The go/no-go indicator is replaced by its logistic smoothing (see
    :class:`~jaxterra.sweep.Mobility`); metrics with jumps (``speed_made_good``) and integer
    outputs are left out. Means are over converged samples (the mask is held fixed).

    Parameters
    ----------
    spec : the sweep (its model and distributions; ``n_samples`` and ``chunk_size`` unless
        given here)
    n_samples : samples to average over (default ``spec.n_samples``)
    chunk_size : samples per compiled batch (default ``spec.chunk_size``)
    metrics : which outputs (default: every differentiable floating output)
    variables : which variables' parameters to differentiate with respect to (default all,
        fixed ones included: the derivative with respect to a fixed value)
    progress : print one line per chunk to stderr
    """
    n = spec.n_samples if n_samples is None else int(n_samples)
    cs = min(spec.chunk_size if chunk_size is None else int(chunk_size), n)
    samples, model = spec.samples, spec.model
    key = spec.key()
    dists = samples.distributions()
    dtype = jnp.result_type(float)
    chol = jnp.asarray(samples.cholesky(), dtype=dtype)
    names, nondiff = _differentiable_outputs(samples, model, key, dists, chol, metrics)
    wrt = list(dists) if variables is None else list(variables)
    for v in wrt:
        if v not in dists:
            raise ValueError(f"sensitivities: variable {v!r} is not sampled; known {list(dists)}")
    theta = {v: {p: jnp.asarray(val, dtype) for p, val in dists[v].params().items()}
             for v in wrt}
    const = {v: d for v, d in dists.items() if v not in wrt}
    types = {v: type(d) for v, d in dists.items()}
    jac = _jacobian(samples, model, names, wrt, types)
    total_s = total_g = None
    used = 0
    for c in range(-(-n // cs)):
        idx = np.arange(c * cs, (c + 1) * cs, dtype=np.int64)
        w = idx < n
        g, (s, k) = jac(theta, const, key, chol, jnp.asarray(idx.astype(np.uint32)), jnp.asarray(w))
        g, s, k = jax.device_get((g, s, k))
        used += int(k)
        total_s = s if total_s is None else jax.tree.map(np.add, total_s, s)
        total_g = g if total_g is None else jax.tree.map(np.add, total_g, g)
        if progress:
            print(f"sensitivities: chunk {c + 1}/{-(-n // cs)}", file=sys.stderr, flush=True)
    denom = max(used, 1)
    mean = {k: np.asarray(v) / denom for k, v in total_s.items()}
    grad: dict[str, dict[str, dict[str, np.ndarray]]] = {}
    for m in names:
        grad[m] = {}
        for var, per_p in total_g[m].items():
            grad[m][var] = {p: np.asarray(val) / denom for p, val in per_p.items()}
    params = {v: {p: float(val) for p, val in dists[v].params().items()} for v in wrt}
    return Sensitivities(mean, grad, used, nondiff, params, {v: dists[v].kind for v in wrt})


def _differentiable_outputs(samples, model, key, dists, chol, metrics):
    """``(names, not_differentiable)``: the floating outputs to differentiate (``metrics`` or
    all) and the left-out outputs with the reason."""
    nondiff = dict.fromkeys(getattr(model, "nondifferentiable", ("status",)),
                            "not differentiable (jumps or integer)")
    probe = jax.eval_shape(
        jax.vmap(lambda i: _call_model(model, samples.sample_one(key, i, dists, chol), True)),
        jax.ShapeDtypeStruct((1,), jnp.uint32))
    names = []
    for k, v in probe.items():
        if k in nondiff or (metrics is not None and k not in metrics):
            continue
        if not jnp.issubdtype(v.dtype, jnp.floating):
            nondiff[k] = "not a floating output"
            continue
        names.append(k)
    nondiff.pop("status", None)
    nondiff = {k: v for k, v in nondiff.items() if k in probe}
    return names, nondiff


def _jacobian(samples, model, names, wrt, types):
    """The compiled forward-mode Jacobian of the chunk sums of ``names`` with respect to the
    parameters of the distributions of ``wrt`` (cached by structure)."""
    def sums(th, const, key, chol, idx, w):
        # distributions rebuilt from plain dicts of (traced) parameters: gradients come back
        # as plain dicts, never as (validated) distribution objects
        d = {v: (types[v](**th[v]) if v in th else const[v]) for v in types}
        y = jax.vmap(lambda i: _call_model(model, samples.sample_one(key, i, d, chol), True))(idx)
        ok = (y["status"] == _status.CONVERGED) & w
        s = {}
        for k in names:
            okk = ok.reshape(ok.shape + (1,) * (y[k].ndim - 1))
            s[k] = jnp.sum(jnp.where(okk, y[k], 0.0), axis=0)
        return s, (s, jnp.sum(ok))

    ckey = (("sens", tuple(names), tuple(wrt), tuple(types.items()))
            + _structure_key(samples, model, ()))
    jac = _CACHE.get(ckey)
    if jac is None:
        jac = _CACHE[ckey] = jax.jit(jax.jacfwd(sums, has_aux=True))
    return jac
