"""JSON configs for sweeps (``jaxterra sweep CONFIG``), validated before any work starts.

A config is a JSON object; all values SI (angles in radians)::

    {
      "n_samples": 100000,            samples, > 0
      "seed": 0,                      PRNG seed, an integer in [0, 2**64 - 1]
      "chunk_size": 65536,            samples per compiled batch (memory bound), > 0
      "soil": {                       every Soil field: a number (fixed) or a distribution
        "c":     {"dist": "truncated_normal", "mean": 1000, "std": 300, "low": 0},
        "phi":   {"dist": "uniform", "low": 0.45, "high": 0.55},
        "k_c":   990,
        "k_phi": {"dist": "lognormal", "mu": 14.2, "sigma": 0.3},
        "n": 1.1, "K": 0.025
      },
      "correlation": {"names": ["c", "phi"], "matrix": [[1, -0.4], [-0.4, 1]]},
      "gear": {"type": "rigid_wheel", "radius": 0.5, "width": 0.3},   or flexible_tire
                                      (+ inflation_pressure, carcass_pressure [Pa]) or track
                                      (length, width, sprocket_radius [m])
      "load": {"dist": "uniform", "low": 2000, "high": 3000},     weight W [N]
      "slope": {"dist": "uniform", "low": 0.0, "high": 0.35},     slope angle [rad]
      "slips": [0.1, 0.2, 0.3],       per-slip metrics, each in [-1, 1]
      "peak_slips": {"start": 0.02, "stop": 0.6, "num": 12},      or a list; ascending
      "speed": 2.0,                   free-rolling speed v_max [m/s]
      "metrics": ["drawbar_pull_coefficient", "go", "speed_made_good"],
      "go_smoothing": 0.01,
      "steady_state": {               options of jaxterra.steady_state (wheels and tires)
        "rule": {"name": "gauss_legendre", "points": 8, "graded": true},
        "newton_steps": 4, "rtol": 1e-4
      }
    }

Distributions: ``normal`` (mean, std), ``lognormal`` (mu, sigma of log x), ``uniform``
(low, high), ``truncated_normal`` (mean, std, low, high), ``fixed`` (value) or a bare number.
Errors name the field: ``soil.c.std = -1.0 is outside the valid range [0, inf)``.

Soil laws: a config runs on Bekker's and Janosi-Hanamoto's laws unless a template soil is
given, ``spec_from_config(config, soil=template)`` (:class:`~jaxterra.sweep.Mobility`'s
``soil``): the samples then run on the template's laws, the template supplies every soil field
the config leaves out (none is required), and the ``soil`` object may name the laws' own
parameters by dotted name, ``"pressure_sinkage.m": {"dist": "uniform", "low": 0, "high": 1}``.

The checks are in :mod:`jaxterra.sweep.parse`; this module is the format and the entry points.
"""

from __future__ import annotations

import json
from typing import Any

# the spec, and the building blocks of a config (importable from here too)
from .._checks import check_range as check_range
from .distributions import Fixed as Fixed
from .distributions import distribution_from_config as distribution_from_config
from .mobility import METRICS as METRICS
from .mobility import SOIL_FIELDS as SOIL_FIELDS
from .mobility import Mobility as Mobility
from .mobility import gear_class as gear_class
from .mobility import gear_fields as gear_fields
from .sampling import SampleSpec as SampleSpec
from .spec import SweepSpec

__all__ = ["spec_from_config", "read_config", "example_config"]


def spec_from_config(config: dict[str, Any], *, soil=None) -> SweepSpec:
    """Validate a config dict and build the :class:`~jaxterra.sweep.SweepSpec`.

    Parameters
    ----------
    config : the config (format above)
    soil : optional template :class:`~jaxterra.Soil` whose laws the samples run on

    Raises
    ------
    ValueError naming the field for anything invalid: unknown keys or distributions, a
    negative standard deviation, slips outside [-1, 1], a missing soil parameter, a bad
    correlation matrix, an unknown metric.
    """
    return SweepSpec.from_config(config, soil=soil)


def read_config(path: str, *, soil=None) -> SweepSpec:
    """Read a JSON config file and build the spec (``ValueError`` for malformed JSON)."""
    return SweepSpec.from_json(path, soil=soil)


def example_config() -> dict[str, Any]:
    """The example config shipped as ``jaxterra/data/sweep_example.json``."""
    from importlib.resources import files

    return json.loads(files("jaxterra.data").joinpath("sweep_example.json").read_text())
