"""Miszklevitz (1973): the published tables of the wheeled-vehicle simulation.

The report [1]_ simulates an M151A1-like 1/4-ton truck (planar, 6 degrees of freedom) climbing a
uniform slope of deformable soil from 60 in/s, and prints its forward velocity against time:

- Table 1: the integral of the shear-stress function over the contact patch by a 5-point
  Newton-Cotes rule and by the trapezoid rule (5 deg intervals), for entry angles gamma1 of
  -20, -30, -40 deg and exit angle gamma2 = -110 deg (from the horizontal), by slip. The soil
  and wheel are not stated, so the areas cannot be recomputed; the table shows how much the two
  rules differ (< 0.5 %). :func:`quadrature_table`.
- Table 2: 15 % slope, k_phi = 30, 40 and 50 lb/in^3; Table 3: k_phi = 40 lb/in^3 on 15, 17.5
  and 20 % slopes (its 15 % column is Table 2's k_phi = 40 column). :func:`validation_tables`;
  :data:`VALIDATION_CASES` gives k_phi and slope of each column.

Soil of every run: c = 0, n = 1, K = 0.2 in, tan phi = 0.28 (an uncertain OCR reading); k_c is
not legible. The vehicle model itself, and the soil it uses for these runs
(``jaxterra.vehicle.seed_soil``), live in :mod:`jaxterra.vehicle`; how the unpublished values
(k_c and the reload modulus of the rut) were chosen is in ``docs/seed_readings.md``.

References
----------
.. [1] Miszklevitz, S. L. (1973). A dynamic simulation of soil-wheel interaction. Davidson
       Laboratory report R-1689, Stevens Institute of Technology (AD-769 637).
"""

from __future__ import annotations

import numpy as np

from .._tables import read_table

__all__ = ["validation_tables", "quadrature_table", "VALIDATION_CASES", "VELOCITY_TABLE",
           "QUADRATURE_TABLE"]

#: the packaged Tables 2-3 (velocity against time) and Table 1 (quadrature comparison)
VELOCITY_TABLE = "miszklevitz1973_tables.csv"
QUADRATURE_TABLE = "miszklevitz1973_table1_quadrature.csv"

#: column of :func:`validation_tables` -> (k_phi [lb/in^3], slope rise/run [-]) of that run
VALIDATION_CASES = {
    "v_kphi30": (30.0, 0.15),
    "v_kphi40": (40.0, 0.15),
    "v_kphi50": (50.0, 0.15),
    "v_slope15": (40.0, 0.15),
    "v_slope17_5": (40.0, 0.175),
    "v_slope20": (40.0, 0.20),
}


def _columns(name: str) -> dict[str, np.ndarray]:
    """The numeric columns of a packaged table as float arrays, empty cells NaN."""
    rows = read_table(name)
    return {key: np.asarray([float(r[key]) if r[key].strip() else np.nan for r in rows],
                            dtype=float)
            for key in rows[0]}


def validation_tables() -> dict[str, np.ndarray]:
    """Tables 2 and 3 of Miszklevitz (1973): vehicle velocity [in/s] against time [s].

    Read from the packaged ``data/miszklevitz1973_tables.csv``; keys ``time_s``, ``v_kphi30``,
    ``v_kphi40``, ``v_kphi50`` (15 % slope) and ``v_slope15``, ``v_slope17_5``, ``v_slope20``
    (k_phi = 40); cells lost in the OCR are NaN.
    """
    return _columns(VELOCITY_TABLE)


def quadrature_table() -> dict[str, np.ndarray]:
    """Table 1 of Miszklevitz (1973): Newton-Cotes against trapezoid areas of the shear function.

    Read from the packaged ``data/miszklevitz1973_table1_quadrature.csv``; keys ``slip_pct``
    [%], ``gamma1_deg`` and ``gamma2_deg`` (entry and exit angle from the horizontal [deg]),
    ``area_newton_cotes``, ``area_trapezoid`` (unstated units) and ``deviation_pct`` [%]; cells
    lost in the OCR are NaN.
    """
    return _columns(QUADRATURE_TABLE)
