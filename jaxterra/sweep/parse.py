"""Validation of a sweep's JSON config (format: :mod:`jaxterra.sweep.config`) into the fields of
a :class:`~jaxterra.sweep.SweepSpec`, every check before any work starts.

Errors name the field: ``soil.c.std = -1.0 is outside the valid range [0, inf)``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._checks import check_range
from .distributions import Fixed, distribution_from_config
from .mobility import (
    METRICS,
    SOIL_FIELDS,
    Mobility,
    domain,
    gear_class,
    gear_fields,
    law_inputs,
    with_law_parameter,
)
from .sampling import SampleSpec

__all__ = ["spec_fields"]

_TOP = {"n_samples", "seed", "chunk_size", "soil", "correlation", "gear", "load", "slope",
        "slips", "peak_slips", "speed", "metrics", "go_smoothing", "steady_state",
        "max_slip_angle", "description"}
_REQUIRED_SOIL = ("c", "phi", "k_c", "k_phi", "n", "K")
_STEADY_OPTIONS = ("rule", "newton_steps", "rtol")


def _int(cfg, name, default, lo):
    v = cfg.get(name, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ValueError(f"{name} = {v!r} must be an integer >= {lo}")
    return v


def _seed(cfg) -> int:
    v = cfg.get("seed", 0)
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError(f"seed = {v!r} is not an integer; valid range [0, 2**64 - 1]")
    if not 0 <= v <= 2**64 - 1:
        raise ValueError(f"seed = {v!r} is outside the valid range [0, 2**64 - 1]")
    return v


def _float(where, v, **rng):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{where} = {v!r} is not a number")
    check_range(*where.rsplit(".", 1), float(v), **rng) if "." in where else \
        check_range("config", where, float(v), **rng)
    return float(v)


def _check_domain(where: str, name: str, dist, soil=None) -> None:
    """A fixed value must lie in the input's domain; a random one must have its mean there.
    A law parameter's value must also pass the law's own checks."""
    v = float(dist.value) if isinstance(dist, Fixed) else float(dist.expected_value())
    what = "value" if isinstance(dist, Fixed) else "mean of the distribution"
    if "." in name and soil is not None:
        try:
            with_law_parameter(soil, name, v)
        except ValueError as exc:
            raise ValueError(f"{where}: the {what} {v!r} is refused by the law ({exc})") from None
    dom = domain(name, soil)
    if dom is None:
        return
    lo, hi, lo_open, hi_open = dom
    try:
        check_range(where, "value", v, lo=lo, hi=hi, lo_open=lo_open, hi_open=hi_open)
    except ValueError as exc:
        raise ValueError(f"{where}: the {what} {v!r} is outside the valid domain "
                         f"({str(exc).split('valid range ')[-1]})") from None


def _slip_list(where: str, v) -> tuple[float, ...]:
    if isinstance(v, dict):
        unknown = sorted(set(v) - {"start", "stop", "num"})
        if unknown or not {"start", "stop", "num"} <= set(v):
            raise ValueError(f"{where} must be a list or {{\"start\", \"stop\", \"num\"}}")
        num = v["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 2:
            raise ValueError(f"{where}.num = {num!r} must be an integer >= 2")
        start = _float(f"{where}.start", v["start"], lo=-1.0, hi=1.0)
        stop = _float(f"{where}.stop", v["stop"], lo=-1.0, hi=1.0)
        return tuple(np.linspace(start, stop, num).tolist())
    if not isinstance(v, list):
        raise ValueError(f"{where} = {v!r} must be a list of slips")
    return tuple(_float(where, s, lo=-1.0, hi=1.0, unit="[-]") for s in v)


def _soil_variables(config, soil) -> dict:
    """Distributions of the config's ``soil`` object (soil fields; with a template soil also
    its law parameters by dotted name, and no field required)."""
    section = config.get("soil")
    if not isinstance(section, dict):
        raise ValueError("soil must be an object of soil parameters")
    known = SOIL_FIELDS + law_inputs(soil)
    bad = sorted(set(section) - set(known))
    if bad:
        raise ValueError(f"soil: unknown parameter(s) {bad}; known: {list(known)}")
    missing = [k for k in _REQUIRED_SOIL if k not in section] if soil is None else []
    if missing:
        raise ValueError(f"soil: missing parameter(s) {missing}")
    variables = {}
    for k, v in section.items():
        variables[k] = distribution_from_config(f"soil.{k}", v)
        _check_domain(f"soil.{k}", k, variables[k], soil)
    return variables


def _gear_variables(config) -> tuple[str, dict]:
    """``(gear type, distributions of its fields)`` of the config's ``gear`` object."""
    gear = config.get("gear", {"type": "rigid_wheel"})
    if not isinstance(gear, dict):
        raise ValueError("gear must be an object with a type and the gear's parameters")
    gtype = gear.get("type", "rigid_wheel")
    gear_class(gtype)
    fields = gear_fields(gtype)
    bad = sorted(set(gear) - {"type", *fields})
    if bad:
        raise ValueError(f"gear: unknown parameter(s) {bad} for {gtype!r}; known: {list(fields)}")
    variables = {}
    for k, v in gear.items():
        if k != "type":
            variables[k] = distribution_from_config(f"gear.{k}", v)
            _check_domain(f"gear.{k}", k, variables[k])
    return gtype, variables


def _load_and_slope(config) -> dict:
    if "load" not in config:
        raise ValueError("load (the weight W carried by the running gear [N]) is missing")
    variables = {}
    for k, v in (("load", config["load"]), ("slope", config.get("slope", 0.0))):
        variables[k] = distribution_from_config(k, v)
        _check_domain(k, k, variables[k])
    return variables


def _correlation(config) -> tuple:
    corr = config.get("correlation")
    if corr is None:
        return (), None
    if not isinstance(corr, dict) or set(corr) != {"names", "matrix"}:
        raise ValueError('correlation must be {"names": [...], "matrix": [[...], ...]}')
    try:
        matrix = np.asarray(corr["matrix"], dtype=float)
    except (TypeError, ValueError):
        raise ValueError("correlation.matrix must be a square list of lists") from None
    return corr["names"], matrix


def _model(config, gtype, soil) -> Mobility:
    """The :class:`Mobility` model of the config (slips, metrics, speed, solver options)."""
    slips = _slip_list("slips", config.get("slips", [0.1, 0.2, 0.3]))
    peak = _slip_list("peak_slips", config["peak_slips"]) if "peak_slips" in config else ()
    metrics = config.get("metrics", ["drawbar_pull_coefficient"])
    if not isinstance(metrics, list) or not all(isinstance(m, str) for m in metrics):
        raise ValueError(f"metrics = {metrics!r} must be a list of names from {list(METRICS)}")
    for m in metrics:
        if m not in METRICS:
            raise ValueError(f"metrics: {m!r} is not a known metric; choose from {list(METRICS)}")
    speed = _float("speed", config.get("speed", 1.0), lo=0.0, lo_open=True, unit="[m/s]")
    smoothing = _float("go_smoothing", config.get("go_smoothing", 0.01), lo=0.0, lo_open=True)
    ss = config.get("steady_state", {})
    if not isinstance(ss, dict):
        raise ValueError("steady_state must be an object of keyword options")
    opts = tuple(sorted((k, _steady_option(k, v)) for k, v in ss.items()))
    extra = {}
    if "max_slip_angle" in config:  # [rad], for the side_slope_capacity metric
        extra["max_slip_angle"] = _float("max_slip_angle", config["max_slip_angle"], lo=0.0,
                                         hi=1.5, lo_open=True, unit="[rad]")
    return Mobility(gear=gtype, slips=slips, peak_slips=peak, speed=speed,
                    metrics=tuple(metrics), go_smoothing=smoothing, steady_state_options=opts,
                    soil=soil, **extra)


def spec_fields(config: dict[str, Any], *, soil=None) -> dict[str, Any]:
    """Validate a config dict: the keyword arguments of :class:`~jaxterra.sweep.SweepSpec`.

    ``soil``: an optional template :class:`~jaxterra.Soil` (:class:`Mobility`'s ``soil``).

    Raises
    ------
    ValueError naming the field for anything invalid: unknown keys or distributions, a
    negative standard deviation, slips outside [-1, 1], a missing soil parameter, a bad
    correlation matrix, an unknown metric.
    """
    if not isinstance(config, dict):
        raise ValueError("the config must be a JSON object")
    unknown = sorted(set(config) - _TOP)
    if unknown:
        raise ValueError(f"unknown config key(s) {unknown}; known: {sorted(_TOP)}")
    n_samples = _int(config, "n_samples", 1000, 1)
    seed = _seed(config)
    chunk_size = _int(config, "chunk_size", 65536, 1)
    variables = _soil_variables(config, soil)
    gtype, gear_vars = _gear_variables(config)
    variables.update(gear_vars)
    variables.update(_load_and_slope(config))
    names, matrix = _correlation(config)
    samples = SampleSpec(variables, names, matrix)
    model = _model(config, gtype, soil)
    return dict(samples=samples, model=model, n_samples=n_samples, seed=seed,
                chunk_size=chunk_size, config=config)


def _steady_option(name: str, value):
    """JSON value -> hashable keyword for :func:`jaxterra.steady_state`.

    ``rule``: ``{"name": "gauss_legendre" | "newton_cotes", "points": m, "graded": bool,
    "panels": k}`` (graded: :func:`jaxterra.quadrature.graded`, nodes clustered at the patch
    ends); ``newton_steps``: integer >= 1; ``rtol``: relative residual accepted as converged.
    """
    from .. import quadrature

    if name not in _STEADY_OPTIONS:
        raise ValueError(f"steady_state.{name} is not a known option; known: "
                         f"{list(_STEADY_OPTIONS)}")
    if name == "newton_steps":
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ValueError(f"steady_state.newton_steps = {value!r} must be an integer >= 1")
        return value
    if name == "rtol":
        return _float("steady_state.rtol", value, lo=0.0, lo_open=True)
    if not isinstance(value, dict) or "name" not in value:
        raise ValueError('steady_state.rule must be {"name": "gauss_legendre", "points": 8}'
                         ' (optionally "graded": true, "panels": k)')
    unknown = sorted(set(value) - {"name", "points", "graded", "panels"})
    if unknown:
        raise ValueError(f"steady_state.rule: unknown key(s) {unknown}")
    rname = value["name"]
    factory = {"gauss_legendre": quadrature.gauss_legendre,
               "newton_cotes": quadrature.newton_cotes}.get(rname)
    if factory is None:
        raise ValueError(f"steady_state.rule.name = {rname!r} is not gauss_legendre or "
                         "newton_cotes")
    points = value.get("points", 8)
    if isinstance(points, bool) or not isinstance(points, int) or points < 1:
        raise ValueError(f"steady_state.rule.points = {points!r} must be an integer >= 1")
    rule = factory(points)
    if "panels" in value:
        rule = quadrature.composite(rule, int(value["panels"]))
    if value.get("graded", False):
        rule = quadrature.graded(rule)
    return rule
