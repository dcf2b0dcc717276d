"""Whether a fit describes its data, and whether the soil it found exists.

"Converged" (the optimiser stopped at a stationary point) and "describes the data" (the model
reproduces the measurements) are different statements; a soil that reproduces them can still
be one that does not exist (c = 6 kPa with phi = 0 for a dry sand). :func:`plausibility`
collects, in words:

* fit quality (:func:`fit_quality_notes`): a fitted quantity with R^2 below ``r2_min``
  (default 0.8), model evaluations that did not converge;
* parameters at a bound (the bound, not the data, set them);
* a fitted value outside the range of its declared soil type (:data:`SOIL_TYPES`) or of any
  soil (:data:`ANY_SOIL`);
* a fitted value more than 3 prior standard deviations from a Gaussian prior's mean.

The ranges are deliberately broad: they span the measured terrain values collected by Wong
(2008), Table 2.3 (LLL dry sand c = 1.04 kPa, phi = 28 deg; sandy loams c 1.7-3.3 kPa, phi
22-29 deg; clayey soils c 4-14 kPa, phi 13-22 deg; heavy clay c 69 kPa) with a wide margin,
and flag values no soil of that type has been measured with, not values merely unusual.

References
----------
.. [1] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, Table 2.3.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["plausibility", "fit_quality_notes", "SOIL_TYPES", "ANY_SOIL"]

_DEG = math.pi / 180.0

#: plausible range (lo, hi) of each soil parameter for any soil (SI: Pa, rad, m, -)
ANY_SOIL = {"phi": (0.0, 55 * _DEG), "n": (0.2, 2.0), "K": (1e-4, 0.1), "c": (0.0, 2e5)}

#: plausible ranges by declared soil type (SI), on top of :data:`ANY_SOIL`
SOIL_TYPES = {
    "dry sand": {"c": (0.0, 2e3), "phi": (20 * _DEG, 50 * _DEG), "n": (0.3, 1.6)},
    "sand": {"c": (0.0, 1e4), "phi": (10 * _DEG, 50 * _DEG), "n": (0.3, 1.6)},
    "sandy loam": {"c": (0.0, 2e4), "phi": (10 * _DEG, 45 * _DEG)},
    "loam": {"c": (0.0, 6e4), "phi": (5 * _DEG, 45 * _DEG)},
    "clay": {"c": (5e2, 2e5), "phi": (0.0, 35 * _DEG)},
    "snow": {"c": (0.0, 2e4), "phi": (5 * _DEG, 40 * _DEG)},
}


def _show(name, x):
    key = name.split(".")[-1]
    if key == "phi":
        return f"{math.degrees(x):.3g} deg"
    if key == "c":
        return f"{x / 1e3:.3g} kPa"
    if key == "K":
        return f"{x * 1e3:.3g} mm"
    return f"{x:.4g}"


def fit_quality_notes(result, r2_min: float = 0.8) -> list[str]:
    """Notes on the fit's description of its data: R^2 < ``r2_min`` per quantity, model
    failures (empty: it describes the data)."""
    notes = []
    for k, q in enumerate(result.quantities):
        r2 = float(np.asarray(result.r_squared)[k])
        if not r2 >= r2_min:
            notes.append(f"R^2({q}) = {r2:.3g} is below {r2_min:g}: the fitted model does not "
                         f"describe the measured {q.replace('_', ' ')}")
    if int(result.model_failures):
        notes.append(f"the model did not converge at {int(result.model_failures)} points")
    return notes


def _range_notes(result, soil_type) -> list[str]:
    if soil_type and soil_type not in SOIL_TYPES:
        raise ValueError(f"soil_type = {soil_type!r}; expected one of {sorted(SOIL_TYPES)}")
    ranges = dict(ANY_SOIL)
    ranges.update(SOIL_TYPES.get(soil_type, {}))
    notes = []
    at_b = np.asarray(result.at_bound)
    for k, nm in enumerate(result.names):
        key = nm.split(".")[-1]
        if key not in ranges or "pressure_sinkage." in nm or "shear." in nm:
            continue
        x = float(np.asarray(result.values)[k])
        lo, hi = ranges[key]
        if not lo <= x <= hi:
            what = f"a {soil_type}" if soil_type and key in SOIL_TYPES[soil_type] else "any soil"
            bound = " (at its bound)" if at_b[k] else ""
            notes.append(f"{nm} = {_show(nm, x)}{bound} is implausible for {what} (expected "
                         f"{_show(nm, lo)} to {_show(nm, hi)})")
    return notes


def _prior_notes(result, priors) -> list[str]:
    notes = []
    for name, (mean, sd) in (priors or {}).items():
        if name in result.names:
            x = float(np.asarray(result.values)[result.names.index(name)])
            if abs(x - mean) > 3 * sd:
                notes.append(f"{name} = {_show(name, x)} is {abs(x - mean) / sd:.1f} prior sd "
                             f"from its prior {_show(name, mean)}: data and prior disagree")
    return notes


def plausibility(result, soil_type: str = "", *, r2_min: float = 0.8, priors=None) -> list[str]:
    """Plain-language notes on what is implausible about a single fit (empty: nothing found).

    Parameters
    ----------
    result : a single :class:`~jaxterra.fit.FitResult`
    soil_type : one of :data:`SOIL_TYPES` ("dry sand", "sand", "sandy loam", "loam", "clay",
        "snow") or "" (only the ranges of any soil)
    r2_min : R^2 below which a quantity counts as not described
    priors : ``{name: (mean, sd)}``; flags a value more than 3 sd from its prior's mean
    """
    if result.batch_shape:
        raise ValueError("plausibility() describes one fit; index the batch first")
    notes = fit_quality_notes(result, r2_min)
    for k, nm in enumerate(result.names):
        if bool(np.asarray(result.at_bound)[k]):
            notes.append(f"{nm} is at a bound: the bound, not the data, sets it")
    notes += _range_notes(result, soil_type)
    if priors is None:
        priors = {result.names[k]: (m, sd) for k, m, sd, _ in result.priors}
    notes += _prior_notes(result, priors)
    return notes
