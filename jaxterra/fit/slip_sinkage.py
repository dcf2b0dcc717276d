"""Fitting slip-sinkage models, and whether data can tell them from the plain model.

The slip-sinkage physics is in :mod:`jaxterra.slip_sinkage`; this module holds what fits it:

* :class:`SlipSinkageModel` and :class:`PenetroShearTrackModel`, fitting models (``model=`` of
  :func:`jaxterra.fit.fit_soil`) for wheels, tires and tracks;
* :func:`compare_with_plain`: fits the plain and the slip-sinkage model to the same data, an F
  test on the extra coefficients, the interval of each coefficient against its neutral value
  (:data:`NEUTRAL`), and the fit's own identifiability notes;
* :func:`slip_sinkage_identifiability`: the same for each measurement combination of
  :data:`DATA_SETS` (DP only, DP + sinkage, DP + sinkage + torque).
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax.numpy as jnp
import numpy as np

from ..contact.slip_sinkage import (
    DingSlipSinkage,
    SlipSinkageCoefficient,
    track_slip_sinkage_steady_state,
)
from ..soil import Soil
from .api import fit_soil
from .problem import Prediction, get_leaf, set_leaf

__all__ = ["PenetroShearTrackModel", "SlipSinkageModel", "compare_with_plain",
           "slip_sinkage_identifiability", "NEUTRAL", "DATA_SETS"]

#: neutral value of each slip-sinkage coefficient (the plain model)
NEUTRAL = {"n1": 0.0, "slip_sinkage": 0.0}

#: the measurement combinations :func:`slip_sinkage_identifiability` examines
DATA_SETS = (("drawbar_pull",), ("drawbar_pull", "sinkage"),
             ("drawbar_pull", "sinkage", "torque"))


# ----------------------------------------------------------------------------- models
@dataclasses.dataclass(frozen=True, eq=False)
class PenetroShearTrackModel:
    """A fitting model (``model=`` of :func:`jaxterra.fit.fit_soil`) for tracks with the
    Penetro-Shear slip sinkage: ``params`` is a dict ``{"soil": Soil, "psa": Soil,
    "displacement": K_s}``, so that ``free=("psa.phi", "displacement")`` fits those leaves.
    A plain Soil as ``params`` is the plain track model."""

    def __call__(self, params, test):
        from ..contact.track import track_steady_state
        if isinstance(params, Soil):
            op = track_steady_state(params, test.gear, test.load, test.slip)
        else:
            op = track_slip_sinkage_steady_state(params["soil"], params["psa"], test.gear,
                                                 test.load, test.slip,
                                                 displacement=params["displacement"])
        return Prediction(op.drawbar_pull, op.sinkage, op.torque, op.status)


@dataclasses.dataclass(frozen=True)
class SlipSinkageModel:
    """A fitting model (``model=`` of :func:`jaxterra.fit.fit_soil`) for wheels, tires and
    tracks with a slip-sinkage distribution: wheels and tires through
    :func:`jaxterra.steady_state` with ``distribution=``, tracks through the distribution's
    :meth:`~jaxterra.slip_sinkage.DingSlipSinkage.track_steady_state` (``steady_state`` itself
    runs tracks on the plain model). ``params`` is a :class:`jaxterra.Soil`; fit its ``n1`` or
    ``slip_sinkage`` by name.

    Parameters
    ----------
    distribution : :class:`~jaxterra.slip_sinkage.DingSlipSinkage` or
        :class:`~jaxterra.slip_sinkage.SlipSinkageCoefficient` (static)
    options : further ``steady_state`` options as a tuple of (name, value) pairs (``rule``...)
    """

    distribution: Any = DingSlipSinkage()
    options: tuple = ()

    def __call__(self, params, test):
        from ..gear import Track
        from ..steady import steady_state
        soil = params["soil"] if isinstance(params, dict) else params
        if isinstance(test.gear, Track):
            op = self.distribution.track_steady_state(soil, test.gear, test.load, test.slip)
        else:
            op = steady_state(soil, test.gear, test.load, test.slip,
                              distribution=self.distribution, **dict(self.options))
        return Prediction(op.drawbar_pull, op.sinkage, op.torque, op.status)


# ----------------------------------------------------------------------------- plain vs slip
def _neutral(start, names):
    out = start
    for nm in names:
        leaf = nm.split(".")[-1]
        if leaf not in NEUTRAL:
            raise ValueError(f"compare_with_plain: {nm!r} is not a slip-sinkage coefficient; "
                             f"known: {sorted(NEUTRAL)}")
        value = get_leaf(out, nm)
        out = set_leaf(out, nm, jnp.zeros_like(jnp.asarray(value, float)) + NEUTRAL[leaf])
    return out


def _default_distribution(extra):
    """Ding's model for n1, the slip-sinkage coefficient for slip_sinkage, both composed."""
    if "n1" in extra and "slip_sinkage" in extra:
        return DingSlipSinkage(base=SlipSinkageCoefficient())
    return DingSlipSinkage() if "n1" in extra else SlipSinkageCoefficient()


def _f_test(plain, full, n_free, q):
    """``(F, p value, RSS_plain, RSS)`` of the extra coefficients."""
    from scipy import stats

    rss0 = 2.0 * float(plain.cost)
    rss1 = 2.0 * float(full.cost)
    dof = max(int(full.n_points) - (n_free + q), 1)
    f = ((rss0 - rss1) / q) / max(rss1 / dof, 1e-300)
    return f, float(stats.f.sf(max(f, 0.0), q, dof)), rss0, rss1


def _coefficient_notes(full, nm, ident) -> list[str]:
    """Why coefficient ``nm`` does not show slip sinkage (empty: it does)."""
    k = full.names.index(nm)
    neutral = NEUTRAL[nm.split(".")[-1]]
    lo, hi = float(full.ci_low[k]), float(full.ci_high[k])
    notes = []
    if bool(np.asarray(full.at_bound)[k]):
        notes.append(f"{nm} ran to a bound: the slip-sinkage coefficient is not determined")
    elif not np.isfinite(float(full.std_errors[k])):
        notes.append(f"{nm} is not determined by the data (infinite standard error): the "
                     f"data cannot tell the slip-sinkage model from the plain one")
    elif lo <= neutral <= hi:
        notes.append(f"{nm} = {float(full.values[k]):.4g}, 95 % interval [{lo:.4g}, "
                     f"{hi:.4g}] contains its neutral value {neutral:g}: the data cannot "
                     f"tell the slip-sinkage model from the plain one")
    for line in ident:
        if nm in line:
            notes.append(f"{line} (so the data cannot tell the slip-sinkage model from the "
                         f"plain one through {nm} alone)")
    return notes


def compare_with_plain(tests, free, slip_sinkage, *, start, distribution=None, quantities=None,
                       level=0.05, **fit_options) -> dict:
    """Fit the plain and the slip-sinkage model to the same data and say whether the data can
    tell them apart.

    The plain fit frees ``free`` with the slip-sinkage coefficients at their neutral values; the
    slip-sinkage fit frees ``free + slip_sinkage``. The data distinguish the models when (a) the
    F test of the extra coefficients rejects the plain model at ``level``,
    F = [(RSS_plain - RSS) / q] / [RSS / (m - p)], and (b) no coefficient's 95 % interval
    contains its neutral value, no coefficient is at a bound or undetermined, and none is named
    in the fit's identifiability notes.

    Parameters
    ----------
    tests : a :class:`jaxterra.fit.MeasuredTest` or a sequence (fitted jointly)
    free : soil parameters fitted in both models, e.g. ``("n", "k_phi")``
    slip_sinkage : the slip-sinkage coefficients, e.g. ``("n1",)`` or ``("slip_sinkage",)``
    start : starting :class:`jaxterra.Soil` (its slip-sinkage coefficients start the
        slip-sinkage fit; a value at exactly neutral starts at 0.05 instead)
    distribution : the slip-sinkage distribution (default
        :class:`~jaxterra.slip_sinkage.DingSlipSinkage` for n1,
        :class:`~jaxterra.slip_sinkage.SlipSinkageCoefficient` for slip_sinkage), run through
        :class:`SlipSinkageModel` (wheels, tires, tracks); the plain fit uses the same model
        at the neutral coefficients, which is the plain model exactly
    quantities : which measured quantities to fit (default all measured)
    level : significance level of the F test
    fit_options : passed on to :func:`jaxterra.fit.fit_soil` (bounds, max_iter, weights, ...)

    Returns
    -------
    dict with ``plain`` and ``slip_sinkage`` (FitResult), ``f_statistic``, ``p_value``,
    ``distinguishable`` (bool), ``notes`` (list of plain-language lines).
    """
    free = tuple(free)
    extra = (slip_sinkage,) if isinstance(slip_sinkage, str) else tuple(slip_sinkage)
    if not extra:
        raise ValueError("compare_with_plain: no slip-sinkage coefficient given")
    if distribution is None:
        distribution = _default_distribution(extra)
    model = fit_options.pop("model", None) or SlipSinkageModel(distribution)
    plain = fit_soil(tests, free, start=_neutral(start, extra), model=model,
                     quantities=quantities, **fit_options)
    ss_start = plain.params
    for nm in extra:
        v = get_leaf(start, nm)
        v = 0.05 if float(np.asarray(v)) == NEUTRAL[nm.split(".")[-1]] else v
        ss_start = set_leaf(ss_start, nm, v)
    full = fit_soil(tests, free + extra, start=ss_start, model=model, quantities=quantities,
                    **fit_options)
    f, pval, rss0, rss1 = _f_test(plain, full, len(free), len(extra))
    notes = []
    ok = pval < level
    if not ok:
        notes.append(f"the data cannot tell the slip-sinkage model from the plain one: the "
                     f"extra coefficient(s) {', '.join(extra)} reduce the residual sum of "
                     f"squares by {100 * (1 - rss1 / rss0) if rss0 > 0 else 0.0:.2g} % "
                     f"(F = {f:.3g}, p = {pval:.2g} >= {level:g})")
    ident = full.identifiability()
    for nm in extra:
        why = _coefficient_notes(full, nm, ident)
        ok = ok and not why
        notes += why
    if ok:
        notes.append(f"the data distinguish the slip-sinkage model from the plain one "
                     f"(F = {f:.3g}, p = {pval:.2g}; "
                     + ", ".join(f"{nm} = {full.value(nm):.4g}" for nm in extra) + ")")
    return dict(plain=plain, slip_sinkage=full, f_statistic=f, p_value=pval,
                distinguishable=bool(ok), notes=notes, quantities=full.quantities)


def slip_sinkage_identifiability(tests, free, slip_sinkage, *, start, data_sets=DATA_SETS,
                                 **options) -> list[dict]:
    """:func:`compare_with_plain` for each measurement combination in ``data_sets`` (default
    DP only, DP + sinkage, DP + sinkage + torque), skipping combinations not measured.

    The quantities a combination leaves out are masked (set to "not measured") rather than
    dropped from the problem, so every combination runs on the same two compiled fits.

    Returns
    -------
    list of dicts: ``quantities`` (the combination) plus the entries of
    :func:`compare_with_plain`.
    """
    tests_t = (tests,) if not isinstance(tests, (list, tuple)) else tuple(tests)

    def measured(q):
        return any(np.any(np.isfinite(np.asarray(getattr(t, q)))) for t in tests_t)

    sets = [tuple(qs) for qs in data_sets if all(measured(q) for q in qs)]
    union = tuple(q for q in ("drawbar_pull", "sinkage", "torque")
                  if any(q in qs for qs in sets))
    out = []
    for qs in sets:
        masked = tuple(t.replace(**{q: None for q in union if q not in qs and q != "drawbar_pull"})
                       for t in tests_t)
        res = compare_with_plain(masked, free, slip_sinkage, start=start, quantities=union,
                                 **options)
        res["quantities"] = qs
        out.append(res)
    return out
