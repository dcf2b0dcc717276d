"""Marginal distributions for Monte-Carlo sweeps, written as transforms of a standard normal.

Every distribution maps a standard normal variate ``z`` to a sample ``x = transform(z)``. This
makes the sampler a Gaussian copula (correlations act on the ``z``; see
:class:`jaxterra.sweep.SampleSpec`) and makes every sample a differentiable function of the
distribution's parameters (the pathwise or reparameterisation gradient used by
:func:`jaxterra.sweep.sensitivities`).

All distributions are frozen dataclass pytrees whose numeric parameters are leaves, so
``jax.grad`` can differentiate a sample mean with respect to them. Concrete parameters are
validated at construction (``ValueError`` naming the field, the value and the valid range).

==================== ===================== ===================================================
name (config)        parameters            transform of z ~ N(0, 1)
==================== ===================== ===================================================
``fixed``            value                 x = value
``normal``           mean, std             x = mean + std z
``lognormal``        median, cv            x = exp(mu + sigma z), mu = log(median),
                                           sigma = sqrt(log(1 + cv^2)) (cv = std/mean of x)
                     or mean, std          of x itself: sigma^2 = log(1 + (std/mean)^2),
                                           mu = log(mean) - sigma^2/2
                     or mu, sigma          of log x (the underlying normal)
``uniform``          low, high             x = low + (high - low) Phi(z)
``truncated_normal`` mean, std, low, high  x = mean + std Phi^-1(Phi(a) + Phi(z)(Phi(b) - Phi(a))),
                                           a = (low - mean)/std, b = (high - mean)/std
==================== ===================== ===================================================

Phi is the standard normal distribution function (``jax.scipy.special.ndtr``) and Phi^-1 its
inverse (``ndtri``). The truncated normal is sampled by the inverse-CDF method in the tail that
is further from the mean (by symmetry), which keeps float32 accuracy for truncation points a few
standard deviations out.

A log-normal is asked in the terms one measures: its median and coefficient of variation
(``{"dist": "lognormal", "median": 1.5e6, "cv": 0.3}``), or the mean and standard deviation of
x itself; ``mu`` and ``sigma`` of log x are still accepted. A normal's spread may also be given
as a coefficient of variation (``{"dist": "normal", "mean": 1000.0, "cv": 0.4}``, std = cv
``|mean|``). The object always holds ``mu`` and ``sigma`` (``to_config`` writes those), so the three
forms of one distribution describe the same sweep.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
from jax.scipy.special import ndtr, ndtri

from .._checks import check_range, is_concrete

__all__ = [
    "Distribution",
    "Fixed",
    "Normal",
    "LogNormal",
    "Uniform",
    "TruncatedNormal",
    "DISTRIBUTIONS",
    "distribution_from_config",
]


class Distribution:
    """Base class: ``transform(z)`` maps a standard normal variate to a sample."""

    #: name used in JSON configs
    kind: str = ""
    #: whether the sample depends on the latent normal (False only for :class:`Fixed`)
    random: bool = True

    def transform(self, z):  # pragma: no cover - abstract
        raise NotImplementedError

    def params(self) -> dict[str, Any]:
        """The numeric parameters by name (the pytree leaves)."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}

    def to_config(self) -> dict[str, Any]:
        """A JSON-able dict that :func:`distribution_from_config` turns back into this object."""
        if self.kind == "fixed":
            return float(self.value)
        out: dict[str, Any] = {"dist": self.kind}
        for k, v in self.params().items():
            v = float(v)
            out[k] = v if math.isfinite(v) else ("inf" if v > 0 else "-inf")
        return out

    def expected_value(self):
        """The distribution's mean (closed form)."""
        raise NotImplementedError  # pragma: no cover


def _tiny(x):
    return jnp.finfo(jnp.result_type(x, float)).tiny


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Fixed(Distribution):
    """A constant: x = value."""

    value: Any
    kind = "fixed"
    random = False

    def __post_init__(self):
        check_range("Fixed", "value", self.value)

    def transform(self, z):
        return jnp.zeros_like(z) + self.value

    def expected_value(self):
        return self.value


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Normal(Distribution):
    """Normal distribution N(mean, std^2)."""

    mean: Any
    std: Any = 1.0
    kind = "normal"

    def __post_init__(self):
        check_range("Normal", "mean", self.mean)
        check_range("Normal", "std", self.std, lo=0.0)

    def transform(self, z):
        return self.mean + self.std * z

    def expected_value(self):
        return self.mean


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class LogNormal(Distribution):
    """Log-normal distribution: log x ~ N(mu, sigma^2); median exp(mu)."""

    mu: Any
    sigma: Any = 1.0
    kind = "lognormal"

    def __post_init__(self):
        check_range("LogNormal", "mu", self.mu)
        check_range("LogNormal", "sigma", self.sigma, lo=0.0)

    @classmethod
    def from_median_cv(cls, median: float, cv: float) -> LogNormal:
        """The log-normal with median ``median`` (> 0, units of x) and coefficient of variation
        ``cv`` = std/mean of x (>= 0, [-]): mu = log(median), sigma = sqrt(log(1 + cv^2))."""
        check_range("LogNormal", "median", median, lo=0.0, lo_open=True)
        check_range("LogNormal", "cv", cv, lo=0.0)
        return cls(mu=math.log(median), sigma=math.sqrt(math.log1p(cv**2)))

    @classmethod
    def from_mean_std(cls, mean: float, std: float) -> LogNormal:
        """The log-normal with the given mean and standard deviation of x itself."""
        check_range("LogNormal", "mean", mean, lo=0.0, lo_open=True)
        check_range("LogNormal", "std", std, lo=0.0)
        s2 = math.log1p((std / mean) ** 2)
        return cls(mu=math.log(mean) - 0.5 * s2, sigma=math.sqrt(s2))

    def transform(self, z):
        return jnp.exp(self.mu + self.sigma * z)

    def expected_value(self):
        return jnp.exp(self.mu + 0.5 * self.sigma**2)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform distribution on [low, high]."""

    low: Any
    high: Any
    kind = "uniform"

    def __post_init__(self):
        check_range("Uniform", "low", self.low)
        check_range("Uniform", "high", self.high)
        if is_concrete(self.low) and is_concrete(self.high):
            if not float(self.high) > float(self.low):
                raise ValueError(
                    f"Uniform.high = {float(self.high)!r} must be greater than "
                    f"Uniform.low = {float(self.low)!r}"
                )

    def transform(self, z):
        return self.low + (self.high - self.low) * ndtr(z)

    def expected_value(self):
        return 0.5 * (self.low + self.high)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class TruncatedNormal(Distribution):
    """Normal N(mean, std^2) truncated to [low, high] (either bound may be +-inf)."""

    mean: Any
    std: Any = 1.0
    low: Any = -math.inf
    high: Any = math.inf
    kind = "truncated_normal"

    def __post_init__(self):
        check_range("TruncatedNormal", "mean", self.mean)
        check_range("TruncatedNormal", "std", self.std, lo=0.0, lo_open=True)
        for name in ("low", "high"):
            v = getattr(self, name)
            if is_concrete(v) and math.isnan(float(v)):
                raise ValueError(f"TruncatedNormal.{name} = nan is not a number")
        if is_concrete(self.low) and is_concrete(self.high):
            if not float(self.high) > float(self.low):
                raise ValueError(
                    f"TruncatedNormal.high = {float(self.high)!r} must be greater than "
                    f"TruncatedNormal.low = {float(self.low)!r}"
                )

    def transform(self, z):
        # standardised bounds; an infinite bound stays infinite with a zero derivative (the
        # double where: (inf - mean) / std would give inf * 0 = nan in the derivatives)
        lo_fin, hi_fin = jnp.isfinite(self.low), jnp.isfinite(self.high)
        a = jnp.where(lo_fin, (jnp.where(lo_fin, self.low, 0.0) - self.mean) / self.std, -jnp.inf)
        b = jnp.where(hi_fin, (jnp.where(hi_fin, self.high, 0.0) - self.mean) / self.std, jnp.inf)
        u = ndtr(z)
        # work in the tail further from the mean: for a > 0 reflect (x -> -x) so that the
        # probabilities stay away from 1, where float32 ndtri loses all precision.
        flip = (a + b) > 0
        a2 = jnp.where(flip, -b, a)
        b2 = jnp.where(flip, -a, b)
        u2 = jnp.where(flip, 1.0 - u, u)
        pa, pb = ndtr(a2), ndtr(b2)
        p = pa + u2 * (pb - pa)
        tiny = _tiny(p)
        p = jnp.clip(p, tiny, 1.0 - jnp.finfo(jnp.result_type(p)).epsneg)
        x = ndtri(p)
        x = jnp.clip(x, a2, b2)
        x = jnp.where(flip, -x, x)
        return self.mean + self.std * x

    def expected_value(self):
        a = (self.low - self.mean) / self.std
        b = (self.high - self.mean) / self.std
        pdf = lambda t: jnp.exp(-0.5 * t**2) / math.sqrt(2 * math.pi)  # noqa: E731
        return self.mean + self.std * (pdf(a) - pdf(b)) / (ndtr(b) - ndtr(a))


#: config name -> class
DISTRIBUTIONS: dict[str, type] = {
    "fixed": Fixed,
    "normal": Normal,
    "lognormal": LogNormal,
    "uniform": Uniform,
    "truncated_normal": TruncatedNormal,
}

# config keys per distribution: (required, optional with default)
_KEYS: dict[str, tuple[tuple[str, ...], dict[str, float]]] = {
    "fixed": (("value",), {}),
    "normal": (("mean", "std"), {}),
    "lognormal": (("mu", "sigma"), {}),
    "uniform": (("low", "high"), {}),
    "truncated_normal": (("mean", "std"), {"low": -math.inf, "high": math.inf}),
}


def _number(where: str, key: str, value: Any) -> float:
    if isinstance(value, str) and value.strip().lower() in ("inf", "+inf", "-inf"):
        return float(value)
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{where}.{key} = {value!r} is not a number")
    return float(value)


# alternative parameter forms: dist -> ((keys), converter to the canonical keys)
_FORMS: dict[str, tuple[tuple[tuple[str, ...], Any], ...]] = {
    "lognormal": (
        (("median", "cv"), lambda v: {"mu": math.log(v["median"]),
                                      "sigma": math.sqrt(math.log1p(v["cv"] ** 2))}),
        (("mean", "std"), lambda v: LogNormal.from_mean_std(v["mean"], v["std"]).params()),
    ),
    "normal": ((("mean", "cv"), lambda v: {"mean": v["mean"], "std": v["cv"] * abs(v["mean"])}),),
}


def _alternative_form(where: str, kind: str, cfg: dict) -> dict | None:
    """The canonical parameters of a distribution given in one of its other forms, or None."""
    given = set(cfg) - {"dist"}
    for keys, convert in _FORMS.get(kind, ()):
        if given != set(keys):
            continue
        vals = {k: _number(where, k, cfg[k]) for k in keys}
        for k in ("median", "cv", "std", "mean"):
            if k in vals and not (kind == "normal" and k == "mean"):
                check_range(where, k, vals[k], lo=0.0, lo_open=k in ("median", "mean"))
        check_range(where, keys[0], vals[keys[0]])
        return dict(convert(vals))
    return None


def distribution_from_config(where: str, cfg: Any) -> Distribution:
    """Build a distribution from a config entry: a number (fixed) or ``{"dist": name, ...}``.

    Parameters
    ----------
    where : the config path used in error messages, e.g. ``"soil.c"``
    cfg : a number or a dict with key ``dist`` and the distribution's parameters

    Raises
    ------
    ValueError naming ``where`` for an unknown distribution, a missing or unknown key, or a
    parameter outside its valid range (e.g. a negative standard deviation).
    """
    if isinstance(cfg, (int, float)) and not isinstance(cfg, bool):
        value = float(cfg)
        check_range(where, "value", value)
        return Fixed(value)
    if not isinstance(cfg, dict):
        raise ValueError(
            f"{where} = {cfg!r} must be a number or an object {{\"dist\": ..., ...}}"
        )
    kind = cfg.get("dist")
    if kind not in DISTRIBUTIONS:
        raise ValueError(
            f"{where}.dist = {kind!r} is not a known distribution; choose one of "
            f"{sorted(DISTRIBUTIONS)}"
        )
    required, optional = _KEYS[kind]
    alt = _alternative_form(where, kind, cfg)
    if alt is not None:
        cfg = {"dist": kind, **alt}
    forms = [list(required) + list(optional)] + [list(k) for k, _ in _FORMS.get(kind, ())]
    unknown = sorted(set(cfg) - {"dist", *required, *optional})
    if unknown:
        raise ValueError(
            f"{where}: unknown key(s) {unknown} for dist {kind!r}; expected "
            + " or ".join(str(f) for f in forms)
        )
    missing = [k for k in required if k not in cfg]
    if missing:
        alt_txt = "".join(f" (or {list(k)})" for k, _ in _FORMS.get(kind, ()))
        raise ValueError(f"{where}: dist {kind!r} needs key(s) {missing}{alt_txt}")
    vals = {k: _number(where, k, cfg[k]) for k in required}
    vals.update({k: _number(where, k, cfg.get(k, d)) for k, d in optional.items()})
    # validation with the config path in the message
    for k in ("std", "sigma"):
        if k in vals:
            check_range(where, k, vals[k], lo=0.0, lo_open=(kind == "truncated_normal"))
    for k, v in vals.items():
        if k not in ("low", "high") or kind == "uniform":
            check_range(where, k, v)
    if "low" in vals and "high" in vals and not vals["high"] > vals["low"]:
        raise ValueError(
            f"{where}.high = {vals['high']!r} must be greater than {where}.low = {vals['low']!r}"
        )
    cls = DISTRIBUTIONS[kind]
    return cls(**vals)
