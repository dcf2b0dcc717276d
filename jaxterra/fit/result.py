"""The result of a fit: :class:`FitResult`, its identifiability notes, plausibility and report.

Uncertainty (computed in :mod:`jaxterra.fit._uncertainty`): the Gauss-Newton covariance of
independent readings, or, where the tests carry trial ids, the cluster-robust covariance from
the scatter between trials; 95 % intervals mapped through x(u) (so they respect the bounds).
Identifiability: the condition number of the column-scaled J^T J and its near-null
eigenvectors, named in parameters. Plausibility (:mod:`jaxterra.fit.plausibility`): whether
the fit describes the data and whether the soil it found exists.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import numpy as np

from ..status import CONVERGED, describe
from ._transforms import law_parameter
from ._uncertainty import _Z95
from ._uncertainty import _finalize as _finalize  # noqa: F401  (used by the solvers)

__all__ = ["FitResult"]

_UNITS = {"c": "Pa", "phi": "rad", "k_c": "N/m^(n+1)", "k_phi": "N/m^(n+2)", "n": "-", "K": "m"}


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
    n_trials : number of trials G whose scatter gave the intervals (0: independent readings)
    quantile : the interval's multiplier of se(u): 1.96, or t_(0.975, G-1) between trials
    names, quantities, bounds : static description of the fit
    model : the model the fit used (static; ``plot_fit`` redraws with it)
    intervals : "readings" or "trials" (static): how the uncertainty was estimated
    soil_type : the soil type declared for the plausibility report ("" if none; static)
    notes : what the fit changed or noticed before it ran (static), e.g. a start moved off a
        bound
    priors : the Gaussian priors of the fit, ``((index, mean, sd, weight), ...)`` (static)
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
    n_trials: Any = 0
    quantile: Any = _Z95
    names: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    quantities: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    bounds: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    model: Any = dataclasses.field(default=None, metadata=dict(static=True))
    intervals: str = dataclasses.field(default="readings", metadata=dict(static=True))
    soil_type: str = dataclasses.field(default="", metadata=dict(static=True))
    notes: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    priors: tuple = dataclasses.field(default=(), metadata=dict(static=True))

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

    @property
    def converged(self):
        """True where the optimiser stopped at a stationary point (says nothing about whether
        the model describes the data: see :meth:`plausibility`)."""
        return np.asarray(self.status) == CONVERGED

    def plausibility(self, soil_type: str | None = None, **thresholds) -> list[str]:
        """Notes on whether the fit describes the data and whether its soil exists (empty:
        nothing implausible found); see :func:`jaxterra.fit.plausibility.plausibility`."""
        from .plausibility import plausibility
        return plausibility(self, self.soil_type if soil_type is None else soil_type,
                            **thresholds)

    def describes_data(self, **thresholds) -> bool:
        """True when no fitted quantity has a low R^2 and the model ran at every point."""
        from .plausibility import fit_quality_notes
        return not fit_quality_notes(self, **thresholds)

    # -- reports
    def identifiability(self, corr_threshold: float = 0.99, eig_threshold: float = 1e-6,
                        max_terms: int = 3) -> list[str]:
        """Plain-language notes on what the data do not determine (single fits only).

        * pairs of parameters whose ``|correlation|`` >= ``corr_threshold``: "k_c and k_phi are not
          separately identifiable (``|corr|`` = 0.999)";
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
        lines.append(self._interval_line())
        for n in self.notes:
            lines.append("note: " + n)
        for n in self.identifiability():
            lines.append("identifiability: " + n)
        lines += self._plausibility_lines()
        return "\n".join(lines)

    def _interval_line(self) -> str:
        if int(self.n_trials):
            return (f"intervals: from the scatter between {int(self.n_trials)} trials "
                    f"(cluster-robust, t quantile {float(self.quantile):.3g})")
        if self.intervals == "trials":
            return ("intervals: too few trials for the scatter between them; from the "
                    "readings as if independent (too narrow where trials differ)")
        return "intervals: from the readings, taken as independent"

    def _plausibility_lines(self) -> list[str]:
        from .plausibility import fit_quality_notes, plausibility
        quality = fit_quality_notes(self)
        verdict = "no" if quality else "yes"
        conv = "converged" if bool(self.converged) else "did not converge"
        lines = [f"optimiser: {conv}; describes the data: {verdict}"]
        lines += ["plausibility: " + n for n in plausibility(self, self.soil_type)]
        return lines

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
