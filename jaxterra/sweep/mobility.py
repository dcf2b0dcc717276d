"""Mobility metrics of one running gear on one sampled soil, load and slope.

:class:`Mobility` is the physics model of a sweep: called on one sample (a dict of scalars
named after the fields of :class:`~jaxterra.Soil`, of the running gear, ``load`` and ``slope``)
it solves :func:`jaxterra.steady_state` at the requested slips and returns the metrics below.
It is ``vmap``-ed over samples by :func:`jaxterra.sweep.run_sweep`.

Definitions (W the vehicle weight carried by the running gear [N], alpha the slope angle [rad]):

* the running gear is solved in steady state under the load normal to the slope,
  N = W cos(alpha), giving the drawbar pull DP(i) parallel to the slope at slip i;
* ``drawbar_pull_coefficient`` = DP(i) / W [-] at each of ``slips``;
* ``peak_drawbar_pull_coefficient`` = max over the slip grid ``peak_slips`` of DP(i) / W [-]
  (resolved to the grid), and ``peak_slip`` the grid slip where it occurs;
* ``go`` (go/no-go on the slope): the simple force criterion peak DP/W > sin(alpha), i.e. the
  largest net pull parallel to the slope exceeds the weight's downhill component W sin(alpha).
  Sustained power, dynamics and obstacles are not considered;
* ``required_slip`` i*: the smallest slip on the grid (linearly interpolated between grid
  points) at which DP(i)/W = sin(alpha); when the first grid slip already gives enough pull,
  i* is that first slip (an upper bound); 1 where no-go;
* ``speed_made_good`` = v_max (1 - i*) where go, 0 where no-go [m/s]: the travel speed up the
  slope at the wheel's free-rolling speed v_max = omega r (``speed``), slowed by the slip needed
  to climb;
* ``sinkage`` [m], ``tractive_efficiency`` [-] and ``torque`` [N m] at each of ``slips``;
* ``side_slope_capacity`` [rad] at each of ``slips`` (wheels and tires): the steepest side slope
  the running gear holds with the weight W, crabbing at most ``max_slip_angle``
  (:func:`side_slope_capacity`; the sample's ``slope`` does not enter it);
* ``status``: the worst (largest) :mod:`jaxterra.status` code of all the sample's solves;
  ``INVALID`` where a sampled input lies outside its valid domain (e.g. a normal distribution
  that drew a negative cohesion): those samples are computed on a placeholder soil and are
  excluded from the summaries.

Soil laws: by default the sample's soil is a plain :class:`~jaxterra.Soil` (Bekker's
pressure-sinkage law, Janosi-Hanamoto shear). ``Mobility(soil=template)`` runs every sample on
a copy of the template soil instead: its laws (``pressure_sinkage``, ``shear``, e.g. a user's
own law) and the fields the sweep does not sample come from the template, and the sampled soil
fields replace the template's. A law's own parameters are inputs by dotted name, like any soil
field (``"pressure_sinkage.m"``, ``"shear.residual_ratio"``): sampled or fixed in the
:class:`~jaxterra.sweep.SampleSpec`, or left at the template's value. Their valid domain is
the law's where :data:`LAW_DOMAINS` lists it (Wong's residual ratio in (0, 1], the
slip-sinkage coefficient a > -1), otherwise any finite value; a sample outside it is
``INVALID`` and runs on the template's value. The template's values are constants of the
compiled program (a new template compiles anew; a sampled value does not).

For :func:`jaxterra.sweep.sensitivities` the indicator ``go`` is replaced by the logistic
sigmoid((peak DP/W - sin alpha) / ``go_smoothing``), whose pathwise gradient exists;
``speed_made_good`` jumps to 0 at the go/no-go boundary and is reported as not differentiable.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .. import status as _status
from .._math import atan2, safe_div

__all__ = ["Mobility", "METRICS", "SOIL_FIELDS", "GEARS", "LAW_DOMAINS", "law_inputs",
           "side_slope_capacity"]

#: fields of :class:`~jaxterra.Soil` that a sweep may sample
SOIL_FIELDS = ("c", "phi", "k_c", "k_phi", "n", "K", "k_c_reece", "k_phi_reece",
               "unit_weight", "k_unload")

#: fields of :class:`~jaxterra.Soil` that hold its law objects (sampled by their parameters)
LAW_FIELDS = ("pressure_sinkage", "shear")

#: gear type (config name) -> (module, class name)
GEARS = {"rigid_wheel": ("jaxterra", "RigidWheel"),
         "flexible_tire": ("jaxterra", "FlexibleTire"),
         "track": ("jaxterra", "Track")}

#: metric name -> (unit, description, per slip?)
METRICS = {
    "drawbar_pull_coefficient": ("[-]", "DP/W at each slip", True),
    "sinkage": ("[m]", "sinkage at each slip", True),
    "tractive_efficiency": ("[-]", "tractive efficiency at each slip", True),
    "torque": ("[N m]", "driving torque at each slip", True),
    "peak_drawbar_pull_coefficient": ("[-]", "max DP/W over the slip grid", False),
    "peak_slip": ("[-]", "grid slip of the peak DP/W", False),
    "go": ("[bool]", "peak DP/W > sin(slope)", False),
    "required_slip": ("[-]", "slip needed to climb the slope (1 if no-go)", False),
    "speed_made_good": ("[m/s]", "v_max (1 - i*) where go, else 0", False),
    "side_slope_capacity": ("[rad]", "steepest side slope held at each slip", True),
}
_PEAK_METRICS = ("peak_drawbar_pull_coefficient", "peak_slip", "go", "required_slip",
                 "speed_made_good")

# placeholder inputs for samples outside the valid domain (a firm loam-like soil)
_PLACEHOLDER = {"c": 1.0e3, "phi": 0.5, "k_c": 1.0e3, "k_phi": 1.0e6, "n": 1.0, "K": 0.02,
                "k_c_reece": 0.0, "k_phi_reece": 0.0, "unit_weight": 0.0, "k_unload": 0.0,
                "radius": 0.5, "width": 0.3, "inflation_pressure": 1.0e5,
                "carcass_pressure": 0.0, "length": 3.0, "sprocket_radius": 0.3,
                "load": 1.0e3, "slope": 0.0}
# (lo, hi, lo_open, hi_open) valid domains of sampled inputs; None = unbounded
_DOMAIN = {"c": (0.0, None, False, False), "phi": (0.0, math.pi / 2, False, True),
           "n": (0.0, None, True, False), "K": (0.0, None, True, False),
           "k_c_reece": (0.0, None, False, False), "k_phi_reece": (0.0, None, False, False),
           "unit_weight": (0.0, None, False, False), "k_unload": (0.0, None, False, False),
           "radius": (0.0, None, True, False), "width": (0.0, None, True, False),
           "inflation_pressure": (0.0, None, False, False),
           "carcass_pressure": (0.0, None, False, False),
           "length": (0.0, None, True, False), "sprocket_radius": (0.0, None, False, False),
           "load": (0.0, None, True, False),
           "slope": (-math.pi / 2, math.pi / 2, True, True)}


#: (law class name, parameter) -> (lo, hi, lo_open, hi_open): valid domains of the built-in
#: laws' own parameters (others: any finite value)
LAW_DOMAINS = {("WongHump", "residual_ratio"): (0.0, 1.0, True, False),
               ("SlipSinkageRatio", "a"): (-1.0, None, True, False),
               ("InterfaceShear", "friction_ratio"): (0.0, 1.0, True, False),
               ("InterfaceShear", "adhesion_ratio"): (0.0, 1.0, False, False)}


def law_inputs(soil) -> tuple[str, ...]:
    """Dotted names ``"<law field>.<parameter>"`` of the own parameters of ``soil``'s laws
    (the non-static dataclass fields of ``soil.pressure_sinkage`` and ``soil.shear``)."""
    if soil is None:
        return ()
    return tuple(f"{field}.{f.name}" for field in LAW_FIELDS
                 for f in dataclasses.fields(getattr(soil, field))
                 if not f.metadata.get("static", False))


def with_law_parameter(soil, name: str, value):
    """A copy of ``soil`` whose law parameter ``name`` ("pressure_sinkage.m") is ``value``."""
    field, param = name.split(".")
    law = dataclasses.replace(getattr(soil, field), **{param: value})
    return dataclasses.replace(soil, **{field: law})


def domain(name: str, soil=None):
    """``(lo, hi, lo_open, hi_open)`` of input ``name``, or None (any finite value)."""
    if "." in name and soil is not None:
        field, param = name.split(".")
        return LAW_DOMAINS.get((type(getattr(soil, field)).__name__, param))
    return _DOMAIN.get(name)


def _in_domain(name, x, soil=None):
    dom = domain(name, soil)
    if dom is None:
        return jnp.isfinite(x)
    lo, hi, lo_open, hi_open = dom
    ok = jnp.isfinite(x)
    if lo is not None:
        ok &= (x > lo) if lo_open else (x >= lo)
    if hi is not None:
        ok &= (x < hi) if hi_open else (x <= hi)
    return ok


def gear_class(gear: str):
    """The running-gear class for a config name (``rigid_wheel``, ``flexible_tire``)."""
    import importlib

    if gear not in GEARS:
        raise ValueError(f"gear.type = {gear!r} is not known; choose one of {sorted(GEARS)}")
    mod, cls = GEARS[gear]
    return getattr(importlib.import_module(mod), cls)


def gear_fields(gear: str) -> tuple[str, ...]:
    return tuple(f.name for f in dataclasses.fields(gear_class(gear)))


@dataclasses.dataclass(frozen=True)
class Mobility:
    """Mobility metrics of a running gear (hashable, static: one compiled program per value).

    Parameters
    ----------
    gear : running-gear type, ``"rigid_wheel"``, ``"flexible_tire"`` (:mod:`jaxterra.gear`)
        or ``"track"`` (:class:`jaxterra.track.Track`: length [m], width [m],
        sprocket_radius [m]); its fields are read from the sample by name
    slips : slips [-] in [-1, 1] at which per-slip metrics are reported
    peak_slips : ascending slip grid [-] in [-1, 1] for the peak DP/W, go/no-go, required slip
        and speed made good (empty: those metrics are not available)
    speed : v_max, free-rolling speed omega r of the vehicle [m/s], > 0
    metrics : names from :data:`METRICS` to compute
    go_smoothing : width of the logistic that smooths ``go`` for sensitivities [-], > 0
    steady_state_options : ``(name, value)`` pairs passed to :func:`jaxterra.steady_state`
        as keyword arguments (e.g. a cheaper quadrature ``rule``); values must be hashable
    soil : a template :class:`~jaxterra.Soil` with scalar leaves, or None (module docstring):
        its laws, and its values of the soil fields and law parameters the sweep does not
        sample; with a template no soil field is required of the samples
    max_slip_angle : the largest slip angle [rad] in (0, pi/2) of ``side_slope_capacity``
    """

    gear: str = "rigid_wheel"
    slips: tuple[float, ...] = (0.1, 0.2, 0.3)
    peak_slips: tuple[float, ...] = ()
    speed: float = 1.0
    metrics: tuple[str, ...] = ("drawbar_pull_coefficient",)
    go_smoothing: float = 0.01
    steady_state_options: tuple[tuple[str, Any], ...] = ()
    soil: Any = None
    max_slip_angle: float = math.radians(30.0)

    def __post_init__(self) -> None:
        object.__setattr__(self, "slips", tuple(float(s) for s in self.slips))
        object.__setattr__(self, "peak_slips", tuple(float(s) for s in self.peak_slips))
        object.__setattr__(self, "metrics", tuple(self.metrics))
        object.__setattr__(self, "steady_state_options", tuple(
            (str(k), v) for k, v in self.steady_state_options))
        object.__setattr__(self, "soil", _template(self.soil))
        gear_class(self.gear)
        self._check_slips()
        self._check_metrics()

    def _check_slips(self) -> None:
        from .._checks import check_range

        for s in self.slips:
            check_range("Mobility", "slips", s, lo=-1.0, hi=1.0, unit="[-]")
        for s in self.peak_slips:
            check_range("Mobility", "peak_slips", s, lo=-1.0, hi=1.0, unit="[-]")
        if any(b <= a for a, b in zip(self.peak_slips, self.peak_slips[1:])):
            raise ValueError(f"Mobility.peak_slips = {list(self.peak_slips)} must be ascending")
        check_range("Mobility", "speed", self.speed, lo=0.0, lo_open=True, unit="[m/s]")
        check_range("Mobility", "go_smoothing", self.go_smoothing, lo=0.0, lo_open=True,
                    unit="[-]")
        check_range("Mobility", "max_slip_angle", self.max_slip_angle, lo=0.0,
                    hi=0.5 * math.pi, lo_open=True, hi_open=True, unit="[rad]")

    def _check_metrics(self) -> None:
        if not self.metrics:
            raise ValueError("Mobility.metrics is empty; choose from " + str(list(METRICS)))
        for m in self.metrics:
            if m not in METRICS:
                raise ValueError(
                    f"Mobility.metrics: {m!r} is not a known metric; choose from {list(METRICS)}"
                )
            if m in _PEAK_METRICS and len(self.peak_slips) < 2:
                raise ValueError(
                    f"Mobility.metrics: {m!r} needs a slip grid peak_slips of at least 2 slips"
                )
            if METRICS[m][2] and not self.slips:
                raise ValueError(f"Mobility.metrics: {m!r} needs at least one slip in slips")

    def __repr__(self) -> str:
        # the dataclass form; ``soil`` only when given (the fingerprint of a sweep on the
        # plain soil is the same as before templates existed)
        shown = [f.name for f in dataclasses.fields(self)
                 if (f.name != "soil" or self.soil is not None)
                 and (f.name != "max_slip_angle" or "side_slope_capacity" in self.metrics)]
        return f"Mobility({', '.join(f'{n}={getattr(self, n)!r}' for n in shown)})"

    # ------------------------------------------------------------------ protocol
    @property
    def input_names(self) -> tuple[str, ...]:
        """Sample variables this model reads (soil fields, the template's law parameters,
        gear fields, load, slope)."""
        return SOIL_FIELDS + law_inputs(self.soil) + gear_fields(self.gear) + ("load", "slope")

    @property
    def required_inputs(self) -> tuple[str, ...]:
        g = tuple(f.name for f in dataclasses.fields(gear_class(self.gear))
                  if f.default is dataclasses.MISSING)
        soil = ("c", "phi", "k_c", "k_phi", "n", "K") if self.soil is None else ()
        return soil + g + ("load",)

    def domain(self, name: str):
        """``(lo, hi, lo_open, hi_open)`` of input ``name``, or None (any finite value)."""
        return domain(name, self.soil)

    def placeholder(self, name: str) -> float:
        """The value an input takes in a sample outside the valid domain."""
        if "." in name:
            field, param = name.split(".")
            return getattr(getattr(self.soil, field), param)
        return _PLACEHOLDER.get(name, 1.0)

    def make_soil(self, values: dict[str, Any]):
        """The soil of one sample: the template (or a plain Soil) with ``values`` (soil fields
        and dotted law parameters) replacing its own."""
        from ..soil import Soil

        fields = {k: values[k] for k in SOIL_FIELDS if k in values}
        soil = Soil(**fields) if self.soil is None else dataclasses.replace(self.soil, **fields)
        for name in law_inputs(self.soil):
            if name in values:
                soil = with_law_parameter(soil, name, values[name])
        return soil

    #: outputs whose pathwise gradient is not reported by sensitivities
    nondifferentiable = ("speed_made_good", "peak_slip", "required_slip", "status")

    def describe(self) -> dict[str, str]:
        """Output column -> unit and description."""
        out = {m: f"{METRICS[m][0]} {METRICS[m][1]}" for m in self.metrics}
        out["status"] = "[-] worst jaxterra.status code of the sample's solves"
        return out

    def __call__(self, x: dict[str, Any], *, smooth: bool = False) -> dict[str, Any]:
        """Metrics of one sample ``x`` (dict of scalars). ``smooth``: logistic ``go``."""
        from ..steady import steady_state  # looked up at call time (tests replace it)

        dtype = jnp.result_type(float)
        safe, valid = self._safe_inputs(x, dtype)
        soil = self.make_soil(safe)
        gcls = gear_class(self.gear)
        gear = gcls(**{k: safe[k] for k in gear_fields(self.gear) if k in safe})
        weight = safe["load"]
        alpha = safe.get("slope", jnp.zeros((), dtype))
        normal_load = weight * jnp.cos(alpha)

        need_slips = any(METRICS[m][2] for m in self.metrics)
        need_peak = any(m in _PEAK_METRICS for m in self.metrics)
        slips = (self.slips if need_slips else ()) + (self.peak_slips if need_peak else ())
        opts = dict(self.steady_state_options)
        slip_arr = jnp.asarray(slips, dtype=dtype)
        # one slip after the other (lax.map): vmapped over samples, every array of the solve
        # is then samples-long; a slip axis inside a sample would be the minor axis (3 wide
        # on CPU, measured 5 times slower)
        op = jax.lax.map(lambda s: steady_state(soil, gear, normal_load, s, **opts), slip_arr)
        dpw = op.drawbar_pull / weight
        ns = len(self.slips) if need_slips else 0
        out: dict[str, Any] = {}
        per_slip = {"drawbar_pull_coefficient": dpw, "sinkage": op.sinkage,
                    "tractive_efficiency": op.tractive_efficiency, "torque": op.torque}
        if "side_slope_capacity" in self.metrics:
            per_slip["side_slope_capacity"] = jax.lax.map(lambda s: side_slope_capacity(
                soil, gear, weight, s, max_slip_angle=self.max_slip_angle, **opts), slip_arr[:ns])
        for m in self.metrics:
            if METRICS[m][2]:
                out[m] = per_slip[m][:ns]
        if need_peak:
            values = self._slope_metrics(dpw[ns:], alpha, smooth, dtype)
            for m in self.metrics:
                if m in values:
                    out[m] = values[m]
        st = jnp.max(op.status).astype(jnp.int32)
        out["status"] = jnp.where(valid, st, jnp.int32(_status.INVALID))
        return out

    def _safe_inputs(self, x, dtype):
        """The sample's inputs, every one replaced by its placeholder where any input lies
        outside its domain (double-where: finite values and gradients), and that validity."""
        valid = jnp.asarray(True)
        safe = {}
        for name in self.input_names:
            if name not in x:
                continue
            v = jnp.asarray(x[name], dtype=dtype)
            ok = _in_domain(name, v, self.soil)
            valid &= ok
            safe[name] = v
        for name in safe:
            safe[name] = jnp.where(valid, safe[name], self.placeholder(name))
        return safe, valid

    def _slope_metrics(self, g, alpha, smooth, dtype):
        """Peak DP/W, go/no-go, required slip and speed made good from DP/W ``g`` on the
        ``peak_slips`` grid at slope ``alpha`` (module docstring)."""
        grid = jnp.asarray(self.peak_slips, dtype=dtype)
        peak = jnp.max(g)
        sin_a = jnp.sin(alpha)
        margin = g - sin_a
        enough = margin > 0
        go = jnp.any(enough)
        j = jnp.argmax(enough)  # first grid slip that climbs
        jm = jnp.maximum(j - 1, 0)
        frac = jnp.clip(safe_div(-margin[jm], margin[j] - margin[jm]), 0.0, 1.0)
        istar = jnp.where(j == 0, grid[0], grid[jm] + frac * (grid[j] - grid[jm]))
        istar = jnp.where(go, istar, 1.0)
        return {
            "peak_drawbar_pull_coefficient": peak,
            "peak_slip": grid[jnp.argmax(g)],
            "go": (jax.nn.sigmoid((peak - sin_a) / self.go_smoothing) if smooth else go),
            "required_slip": istar,
            "speed_made_good": jnp.where(go, self.speed * (1.0 - istar), 0.0),
        }


def _template(soil):
    """The template soil with every leaf a Python float (hashable, a stable repr), or None."""
    if soil is None:
        return None
    from ..soil import Soil

    if not isinstance(soil, Soil):
        raise ValueError(f"Mobility.soil = {soil!r} is not a jaxterra.Soil (a template soil)")

    def scalar(x):
        arr = np.asarray(x)
        if arr.ndim or not np.issubdtype(arr.dtype, np.number):
            raise ValueError(f"Mobility.soil: every value of the template soil must be a "
                             f"scalar number (samples vary them), got {x!r}")
        return float(arr)

    return jax.tree_util.tree_map(scalar, soil)


def side_slope_capacity(soil, gear, load, slip, *, max_slip_angle, distribution=None,
                        iterations: int = 5, **options):
    """The steepest side slope alpha* [rad] a wheel holds at slip i while crabbing at most
    ``max_slip_angle`` (lateral capacity).

    On a side slope alpha, with the wheel heading along the contour, the weight W splits into
    the load N = W cos(alpha) normal to the slope and W sin(alpha) down the slope along the
    axle, which the soil's lateral force F_y (:func:`jaxterra.steady_state` with
    ``slip_angle``) must carry: the wheel holds the slope at slip angle beta when
    F_y(W cos alpha, i, beta) >= W sin alpha. F_y rises with beta, so the capacity is the root
    of g(alpha) = F_y(W cos alpha*, i, beta_max) / W - sin alpha* = 0, found by ``iterations``
    secant steps from alpha = 0 and the fixed-point guess arcsin(F_y(W) / W) (a static count:
    it vmaps and differentiates).

    Parameters
    ----------
    soil, gear : as for :func:`jaxterra.steady_state` (a wheel or tire)
    load : W, the weight on the wheel [N]
    slip : i [-]
    max_slip_angle : beta_max [rad], in (0, pi/2)
    distribution : the contact model (default: the gear's; a
        :class:`jaxterra.contact.steering.Steering` sets the bulldozing parameters)
    options : other keyword arguments of :func:`jaxterra.steady_state`

    Returns
    -------
    alpha* [rad], in [0, pi/2] (pi/2 when F_y >= W even on a vertical wall)
    """
    from .._checks import check_range
    from ..steady import steady_state

    check_range("side_slope_capacity", "max_slip_angle", max_slip_angle, lo=0.0,
                hi=math.pi / 2, lo_open=True, hi_open=True, unit="[rad]")
    weight = jnp.asarray(load)

    def gap(alpha):
        op = steady_state(soil, gear, weight * jnp.cos(alpha), slip, slip_angle=max_slip_angle,
                          distribution=distribution, **options)
        return op.lateral_force / weight - jnp.sin(alpha)

    a0 = jnp.zeros(jnp.shape(weight), dtype=jnp.result_type(weight, float))
    g0 = gap(a0)
    g0c = jnp.clip(g0, 0.0, 1.0 - 1e-9)
    alpha = atan2(g0c, jnp.sqrt(1.0 - g0c * g0c))  # the fixed-point guess arcsin(g0)
    for _ in range(int(iterations)):
        g = gap(alpha)
        den = g - g0
        ok = jnp.abs(den) > 1e-12
        step = jnp.where(ok, g * (alpha - a0) / jnp.where(ok, den, 1.0), 0.0)
        a0, g0 = alpha, g
        alpha = jnp.clip(alpha - step, 0.0, 0.5 * math.pi - 1e-9)
    return alpha

