"""The result of a fit: :class:`FitResult`, its uncertainty, identifiability notes and report.

Uncertainty from the Gauss-Newton approximation at the optimum [1]: Cov(u) = s^2 (J^T J)^-1
with s^2 = 2 cost / (m - p), carried to physical units by the delta method
Cov(x) = D Cov(u) D, D = diag(dx/du); 95 % intervals are u +- 1.96 se(u) mapped through x(u)
(so they respect the bounds). Identifiability: the condition number of the column-scaled
J^T J and its near-null eigenvectors, named in parameters.

References
----------
.. [1] Bates, D. M. and Watts, D. G. (1988). Nonlinear Regression Analysis and Its
       Applications. Wiley, section 2.3.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from ..status import describe
from ._transforms import law_parameter
from .problem import _parts

__all__ = ["FitResult"]

_UNITS = {"c": "Pa", "phi": "rad", "k_c": "N/m^(n+1)", "k_phi": "N/m^(n+2)", "n": "-", "K": "m"}

_Z95 = 1.959963984540054


def _unit(name: str) -> str:
    """Unit of a fitted parameter for reports ("" for a law's own or an unknown parameter)."""
    return "" if law_parameter(name) else _UNITS.get(name.split(".")[-1], "")


# ----------------------------------------------------------------------------- result
@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class FitResult:
    """Result of :func:`fit_soil` (or, with a leading batch axis on every array, of
    :func:`fit_batch`; index it, ``result[i]``, to get one fit).

    Attributes
    ----------
    params : the fitted pytree (a :class:`Soil`, or the dict given as ``start``), free leaves at
        their optimum, the others as given
    values : fitted free parameters in physical units, shape (p,), in the order of ``names``
    std_errors : standard errors [units of each parameter], delta method through the transform;
        inf for a parameter in a direction the data do not determine, NaN at a bound
    ci_low, ci_high : 95 % intervals (u +- 1.96 se(u) mapped to x)
    correlation : correlation matrix of the free parameters (p, p); NaN rows at a bound
    at_bound : True where a parameter ran onto a bound (reported as "at bound", not fitted)
    residuals : the scaled residual vector at the optimum (m,) (0 where not measured)
    cost : 0.5 sum(residuals^2)
    r_squared : coefficient of determination per quantity (order of ``quantities``), pooled
        over the tests of the fit, on DP/W, sinkage [m] and T/(W r)
    n_points : number of measured values in the fit
    condition_number : of the column-scaled J^T J over the parameters not at a bound
    eigenvalues, eigenvectors : of the column-scaled J^T J (columns are eigenvectors)
    status : a :mod:`jaxterra.status` code: CONVERGED, NOT_CONVERGED (the iteration limit,
        also named ITERATION_LIMIT), DIVERGED or INTERRUPTED (words: :attr:`status_text`)
    iterations : optimiser iterations used by the best start
    model_failures : number of model evaluations at the optimum whose status is not 0
    best_start : index of the starting point that gave the optimum
    start_values : that starting point in physical units (p,)
    names, quantities, bounds : static description of the fit
    """

    params: Any
    values: Any
    std_errors: Any
    ci_low: Any
    ci_high: Any
    correlation: Any
    at_bound: Any
    residuals: Any
    cost: Any
    r_squared: Any
    n_points: Any
    condition_number: Any
    eigenvalues: Any
    eigenvectors: Any
    status: Any
    iterations: Any
    model_failures: Any
    best_start: Any
    start_values: Any
    names: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    quantities: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    bounds: tuple = dataclasses.field(default=(), metadata=dict(static=True))

    # -- access
    @property
    def batch_shape(self) -> tuple:
        return tuple(np.shape(self.cost))

    def __len__(self) -> int:
        if not self.batch_shape:
            raise TypeError("a single FitResult has no length")
        return self.batch_shape[0]

    def __getitem__(self, i) -> FitResult:
        return jax.tree_util.tree_map(lambda x: x[i], self)

    def value(self, name: str) -> float:
        """Fitted value of ``name`` (NaN where it ran onto a bound)."""
        k = self.names.index(name)
        return float(np.where(np.asarray(self.at_bound)[..., k], np.nan,
                              np.asarray(self.values)[..., k]))

    def r2(self, quantity: str = "drawbar_pull"):
        """R^2 of ``quantity`` (NaN if it was not fitted)."""
        if quantity not in self.quantities:
            return np.full(self.batch_shape, np.nan)
        return np.asarray(self.r_squared)[..., self.quantities.index(quantity)]

    @property
    def status_text(self):
        return describe(self.status)

    # -- reports
    def identifiability(self, corr_threshold: float = 0.99, eig_threshold: float = 1e-6,
                        max_terms: int = 3) -> list[str]:
        """Plain-language notes on what the data do not determine (single fits only).

        * pairs of parameters whose |correlation| >= ``corr_threshold``: "k_c and k_phi are not
          separately identifiable (|corr| = 0.999)";
        * near-null directions of the scaled J^T J (eigenvalue / largest < ``eig_threshold``)
          not already explained by such a pair, as combinations of parameter names;
        * parameters with no effect on the fitted data, and parameters at a bound.
        """
        if self.batch_shape:
            raise ValueError("identifiability() describes one fit; index the batch first")
        active = ~np.asarray(self.at_bound)
        notes = self._bound_notes()
        pairs, covered = _correlated_pairs(self.names, active, np.asarray(self.correlation),
                                           corr_threshold)
        notes += pairs
        notes += _null_directions(self.names, active, np.asarray(self.eigenvalues),
                                  np.asarray(self.eigenvectors), eig_threshold, max_terms,
                                  covered, [b.kind for b in self.bounds])
        se = np.asarray(self.std_errors)
        for k, nm in enumerate(self.names):
            if active[k] and not np.isfinite(se[k]) and not any(nm in n for n in notes):
                notes.append(f"{nm} is not determined by the data (infinite standard error)")
        return notes

    def _bound_notes(self) -> list[str]:
        """"c ran to its bound (0): ..." for each parameter at a bound."""
        notes = []
        at_b = np.asarray(self.at_bound)
        for k, nm in enumerate(self.names):
            if not at_b[k]:
                continue
            b = self.bounds[k]
            x = float(np.asarray(self.values)[k])
            x0 = float(np.asarray(self.start_values)[k])
            if b.lo is not None and b.hi is not None:
                side = b.lo if abs(x - b.lo) < abs(x - b.hi) else b.hi
            elif b.lo is not None:
                side = b.lo if abs(x - b.lo) < abs(x0 - b.lo) else math.inf
            else:
                side = b.hi if abs(b.hi - x) < abs(b.hi - x0) else -math.inf
            notes.append(f"{nm} ran to its bound ({side:g}): at bound, not a fitted value")
        return notes

    def summary(self) -> str:
        """A text table: value, standard error, 95 % interval per parameter; R^2; status;
        condition number; identifiability notes."""
        if self.batch_shape:
            return "\n\n".join(self[i].summary() for i in range(len(self)))
        lines = [f"fit status: {self.status_text} after {int(self.iterations)} iterations; "
                 f"{int(self.n_points)} points; cost {float(self.cost):.4g}"]
        w = max([12] + [len(nm) + 2 for nm in self.names])  # long (dotted) names widen it
        lines.append(f"{'parameter':<{w}}{'value':>14}{'std error':>14}{'95 % interval':>30}")
        for k, nm in enumerate(self.names):
            unit = _unit(nm)
            if bool(np.asarray(self.at_bound)[k]):
                lines.append(f"{nm:<{w}}{'at bound':>14}{'':>14}{'':>30}  [{unit}]")
                continue
            v, s = float(self.values[k]), float(self.std_errors[k])
            lo, hi = float(self.ci_low[k]), float(self.ci_high[k])
            lines.append(f"{nm:<{w}}{v:>14.5g}{s:>14.3g}{f'[{lo:.4g}, {hi:.4g}]':>30}"
                         f"  [{unit}]")
        r2 = ", ".join(f"{q} {float(np.asarray(self.r_squared)[k]):.4f}"
                       for k, q in enumerate(self.quantities))
        lines.append(f"R^2: {r2}")
        lines.append(f"condition number of scaled J^T J: {float(self.condition_number):.3g}")
        if int(self.model_failures):
            lines.append(f"model status not converged at {int(self.model_failures)} points")
        for n in self.identifiability():
            lines.append("identifiability: " + n)
        return "\n".join(lines)

    def __repr__(self) -> str:
        if self.batch_shape:
            return f"FitResult(batch of {self.batch_shape}, names={self.names})"
        vals = ", ".join(
            f"{n}={'at bound' if b else f'{float(v):.4g}'}"
            for n, v, b in zip(self.names, np.asarray(self.values), np.asarray(self.at_bound)))
        return f"FitResult({vals}; {self.status_text})"


def _correlated_pairs(names, active, corr, threshold):
    """Notes on pairs with |corr| >= threshold, and the set of parameters they name."""
    notes, covered = [], set()
    p = len(names)
    for i in range(p):
        for j in range(i + 1, p):
            if active[i] and active[j] and np.isfinite(corr[i, j]) \
                    and abs(corr[i, j]) >= threshold:
                notes.append(f"{names[i]} and {names[j]} are not separately identifiable "
                             f"(|corr| = {abs(corr[i, j]):.3f})")
                covered |= {i, j}
    return notes, covered


def _null_directions(names, active, lam, vec, threshold, max_terms, covered, kinds):
    """Notes on the near-null eigenvectors of the scaled J^T J not explained by a pair
    (``kinds``: each parameter's transform, which names the coordinates of the combination)."""
    notes = []
    lam_max = np.max(lam[np.sum(vec**2 * active[:, None], 0) > 0.5], initial=0.0)
    for k in np.argsort(lam):
        v = vec[:, k]
        if np.sum(v**2 * active) <= 0.5 or lam_max <= 0 or lam[k] / lam_max >= threshold:
            continue
        big = [i for i in np.argsort(-np.abs(v)) if abs(v[i]) >= 0.2 and active[i]]
        big = big[:max_terms]
        if len(big) == 1:
            notes.append(f"{names[big[0]]} is not determined by the data "
                         f"(eigenvalue ratio {lam[k] / lam_max:.1e})")
            continue
        if set(big) <= covered:
            continue
        terms = " ".join(f"{'+' if v[i] >= 0 else '-'} {abs(v[i]):.2f} {names[i]}"
                         for i in big).lstrip("+ ")
        coords = ("log / logit" if all(kinds[i] != "linear" for i in big)
                  else "the fit's unconstrained")
        notes.append(f"the combination {terms} (in {coords} coordinates) is not "
                     f"determined by the data (eigenvalue ratio {lam[k] / lam_max:.1e}); "
                     f"{', '.join(names[i] for i in big)} are not separately identifiable")
    return notes


# ----------------------------------------------------------------------------- finalize
def _finalize(problem, u, r, J, failures, u_start, tests, base):
    """Everything of a FitResult that is computed in JAX (vmappable), from the residuals r and
    Jacobian J at the optimum u (no model evaluation)."""
    out, _ = _parts(problem, None, tests, base)
    masks = jnp.concatenate([p[2] for q in problem.quantities for p in out[q]])
    cost = 0.5 * jnp.sum(r * r)
    m_eff = jnp.sum(masks)
    r2 = _r_squared(problem, r, out)
    fields = _uncertainty(problem, u, J, cost, m_eff, u_start)
    return dict(params=problem.build(u, base), residuals=r, cost=cost, r_squared=r2,
                n_points=m_eff, model_failures=failures, **fields)


def _r_squared(problem, r, out):
    """R^2 per quantity from the residuals r split in the order of ``_residuals``."""
    pos = 0
    for q in problem.quantities:
        new = []
        for (_, y, m, f) in out[q]:
            new.append((r[pos:pos + y.size], y, m, f))
            pos += y.size
        out[q] = new
    r2 = []
    for q in problem.quantities:
        ff = jnp.concatenate([p[3] for p in out[q]])
        rr = jnp.concatenate([p[0] for p in out[q]]) * ff
        yy = jnp.concatenate([p[1] for p in out[q]]) * ff
        mm = jnp.concatenate([p[2] for p in out[q]])
        w = problem.weights[problem.quantities.index(q)]
        nq = jnp.maximum(jnp.sum(mm), 1)
        mean = jnp.sum(jnp.where(mm, yy, 0.0)) / nq
        ss_tot = jnp.sum(jnp.where(mm, (yy - mean) ** 2, 0.0))
        ss_res = jnp.sum(jnp.where(mm, (rr / w) ** 2, 0.0))
        r2.append(1.0 - ss_res / jnp.where(ss_tot > 0, ss_tot, jnp.nan))
    return jnp.stack(r2)


def _scaled_eigen(problem, u, J, u_start):
    """Eigen-decomposition of the column-scaled J^T J over the parameters not at a bound."""
    p = u.shape[-1]
    at_bound = jnp.stack([b.at_bound(u[k], u_start[k]) for k, b in enumerate(problem.bounds)])
    active = ~at_bound
    Ja = J * active[None, :]
    cn = jnp.sqrt(jnp.sum(Ja**2, 0))
    cn_safe = jnp.where(cn > 0, cn, 1.0)
    Js = Ja / cn_safe
    eye = jnp.eye(p, dtype=u.dtype)
    both = active[:, None] & active[None, :]
    As = jnp.where(both, Js.T @ Js, 0.0) + jnp.where(active, 0.0, 1.0) * eye
    lam, V = jnp.linalg.eigh(As)
    lam = jnp.maximum(lam, 0.0)
    return at_bound, active, both, cn, cn_safe, lam, V


def _uncertainty(problem, u, J, cost, m_eff, u_start):
    """Standard errors, intervals, correlations and conditioning (module docstring)."""
    at_bound, active, both, cn, cn_safe, lam, V = _scaled_eigen(problem, u, J, u_start)
    w_act = jnp.sum(V**2 * active[:, None], 0) > 0.5
    lam_max = jnp.max(jnp.where(w_act, lam, 0.0))
    lam_min = jnp.min(jnp.where(w_act, lam, jnp.inf))
    cond = lam_max / jnp.maximum(lam_min, lam_max * jnp.finfo(u.dtype).eps)
    rcond = 1e3 * jnp.finfo(u.dtype).eps
    null = w_act & (lam <= rcond * lam_max)
    inv_lam = 1.0 / jnp.maximum(lam, rcond * lam_max + 1e-300)
    As_inv = (V * inv_lam) @ V.T
    dof = jnp.maximum(m_eff - jnp.sum(active), 1)
    s2 = 2.0 * cost / dof
    Cu = s2 * As_inv / jnp.outer(cn_safe, cn_safe)
    in_null = jnp.any((jnp.abs(V) > 0.1) & null[None, :], axis=1) | (cn <= 0)
    se_u = jnp.sqrt(jnp.maximum(jnp.diag(Cu), 0.0))
    se_u = jnp.where(in_null & active, jnp.inf, se_u)
    dg = jnp.sqrt(jnp.diag(As_inv))
    corr = As_inv / jnp.outer(dg, dg)
    corr = jnp.where(both, corr, jnp.nan)
    x = problem.to_x(u)
    se_x = jnp.where(active, jnp.abs(problem.dx_du(u)) * se_u, jnp.nan)
    se_x = jnp.where(active & jnp.isinf(se_u), jnp.inf, se_x)
    ci_low, ci_high = _intervals(problem, u, se_u, active)
    return dict(values=x, std_errors=se_x, ci_low=ci_low, ci_high=ci_high, correlation=corr,
                at_bound=at_bound, condition_number=cond, eigenvalues=lam, eigenvectors=V)


def _intervals(problem, u, se_u, active):
    """95 % intervals u +- 1.96 se(u) mapped to x; the admissible range where undetermined."""
    z = jnp.minimum(_Z95 * se_u, 1e3)
    lo_x = jnp.where(active, problem.to_x(u - z), jnp.nan)
    hi_x = jnp.where(active, problem.to_x(u + z), jnp.nan)
    # a decreasing map would swap them (only (None, hi) bounds)
    ci_low, ci_high = jnp.minimum(lo_x, hi_x), jnp.maximum(lo_x, hi_x)
    # an undetermined parameter: the interval is the whole admissible range
    lo_b = jnp.asarray([-jnp.inf if b.lo is None else b.lo for b in problem.bounds], u.dtype)
    hi_b = jnp.asarray([jnp.inf if b.hi is None else b.hi for b in problem.bounds], u.dtype)
    ci_low = jnp.where(jnp.isinf(se_u), lo_b, ci_low)
    ci_high = jnp.where(jnp.isinf(se_u), hi_b, ci_high)
    return ci_low, ci_high
