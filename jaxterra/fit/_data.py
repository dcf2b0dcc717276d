"""Measured traction tests: the :class:`MeasuredTest` pytree (loaders in
:mod:`jaxterra.fit._loaders`, which documents the CSV and JSON formats).

Repeated trials: a test (or each of its readings) may carry a ``trial`` id. Readings of one
trial share whatever varied between trials (the soil preparation, the wheel's mounting, the
load): the fit then takes its uncertainty from the scatter between trials
(:mod:`jaxterra.fit.result`), not from the scatter of the readings about the curve.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range, is_concrete

__all__ = ["MeasuredTest", "stack_tests", "unstack_tests", "QUANTITIES"]

#: the measured quantities a fit can use, in the order of the residual vector
QUANTITIES = ("drawbar_pull", "sinkage", "torque", "lateral_force")

#: fields of :class:`MeasuredTest` that hold labels, not array data (cleared before stacking)
_LABELS = dict(name="", extra=(), notes=())


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class MeasuredTest:
    """One measured traction test: quantities against slip for one running gear and load.

    All per-slip fields are arrays of the same length S; a quantity not measured at a slip is
    NaN there (an absent quantity is NaN everywhere) and takes no part in a fit. An infinite
    value is refused (ValueError naming the field and the reading), never read as "not
    measured".

    Parameters
    ----------
    slip : slips i [-], shape (S,)
    drawbar_pull : DP [N], shape (S,)
    sinkage : z0 [m], shape (S,) or None (not measured)
    torque : axle or sprocket torque [N m], shape (S,) or None (not measured)
    load : vertical load W [N], scalar or shape (S,) (each reading's measured load)
    gear : the running gear pytree that made the test (``RigidWheel``, ``FlexibleTire``,
        ``Track``...), or None for a model that does not need one
    sinkage_scale : scale dividing sinkage residuals [m]; default the largest measured
        ``|sinkage|`` (1 m if none), so sinkage residuals are relative like DP/W
    length_scale : length r dividing torque residuals T/(W r) [m]; default the gear's
        ``radius`` (or ``sprocket_radius``), else 1 m
    lateral_force : side force F_y [N], shape (S,) or None (not measured); residuals F_y / W
    slip_angle : slip angle alpha [rad], scalar or shape (S,), or None (straight running; the
        default model passes it to ``steady_state`` as ``slip_angle=`` only when given)
    trial : trial id of the test or of each reading, integers >= 0, scalar or shape (S,), or
        None: readings with one id come from one trial (one run of the rig, one soil
        preparation) and share its deviation; readings without an id are independent
    name : label for reports (static; not part of the array data)
    extra : columns a loader read but no fit uses, as ``((name, values), ...)`` (static;
        :attr:`extra_columns` gives them as a dict of arrays)
    notes : what a loader noticed about the file (static), e.g. an encoding or extra columns
    """

    slip: Any
    drawbar_pull: Any
    sinkage: Any = None
    torque: Any = None
    load: Any = None
    gear: Any = None
    sinkage_scale: Any = None
    length_scale: Any = None
    lateral_force: Any = None
    slip_angle: Any = None
    trial: Any = None
    name: str = dataclasses.field(default="", metadata=dict(static=True))
    extra: tuple = dataclasses.field(default=(), metadata=dict(static=True))
    notes: tuple = dataclasses.field(default=(), metadata=dict(static=True))

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        if not (is_concrete(self.slip) or isinstance(self.slip, (list, tuple))):
            return  # traced / unflattened: leave as is
        slip = jnp.asarray(self.slip)
        if slip.ndim == 0:
            slip = slip[None]
        shape = slip.shape
        dtype = jnp.result_type(float)
        set_(self, "slip", jnp.asarray(slip, dtype))

        def per_slip(name, value, allow_none=True):
            if value is None:
                if not allow_none:
                    raise ValueError(f"MeasuredTest.{name} is required")
                return jnp.full(shape, jnp.nan, dtype)
            _no_inf(name, value)
            arr = jnp.asarray(value, dtype)
            try:
                arr = jnp.broadcast_to(arr, shape)
            except ValueError:
                raise ValueError(
                    f"MeasuredTest.{name} has shape {np.shape(value)}; it must match "
                    f"slip's shape {shape}") from None
            return arr

        for q in QUANTITIES:
            set_(self, q, per_slip(q, getattr(self, q), q != "drawbar_pull"))
        if self.load is None:
            raise ValueError("MeasuredTest.load is required: the vertical load W [N]")
        check_range("MeasuredTest", "load", self.load, lo=0.0, lo_open=True, unit="[N]")
        set_(self, "load", per_slip("load", self.load, False))
        check_range("MeasuredTest", "slip", np.asarray(self.slip), lo=-1.0, hi=1.0, unit="[-]")
        if self.slip_angle is not None:
            check_range("MeasuredTest", "slip_angle", self.slip_angle, lo=-np.pi / 2,
                        hi=np.pi / 2, unit="[rad]")
            set_(self, "slip_angle", per_slip("slip_angle", self.slip_angle, False))
        if self.trial is not None:
            set_(self, "trial", _trial_ids(self.trial, shape, dtype))
        self._scales(dtype)

    def _scales(self, dtype) -> None:
        set_ = object.__setattr__
        if self.sinkage_scale is None:
            z = np.asarray(self.sinkage)
            zmax = float(np.nanmax(np.abs(z))) if np.any(np.isfinite(z)) else 0.0
            set_(self, "sinkage_scale", jnp.asarray(zmax if zmax > 0 else 1.0, dtype))
        else:
            check_range("MeasuredTest", "sinkage_scale", self.sinkage_scale, lo=0.0,
                        lo_open=True, unit="[m]")
            set_(self, "sinkage_scale", jnp.asarray(self.sinkage_scale, dtype))
        if self.length_scale is None:
            r = getattr(self.gear, "radius", None)
            if r is None:
                r = getattr(self.gear, "sprocket_radius", None)
            ok = r is not None and is_concrete(r) and np.all(np.asarray(r) > 0)
            set_(self, "length_scale", jnp.asarray(r if ok else 1.0, dtype))
        else:
            check_range("MeasuredTest", "length_scale", self.length_scale, lo=0.0,
                        lo_open=True, unit="[m]")
            set_(self, "length_scale", jnp.asarray(self.length_scale, dtype))

    @property
    def size(self) -> int:
        """Number of slips S."""
        return int(np.shape(self.slip)[-1])

    @property
    def extra_columns(self) -> dict:
        """The loader's unused columns as ``{name: array}``."""
        return {k: np.asarray(v, float) for k, v in self.extra}

    def measured(self, quantity: str):
        """Boolean mask of the slips where ``quantity`` was measured."""
        return jnp.isfinite(getattr(self, quantity))

    def has(self, quantity: str) -> bool:
        """True if ``quantity`` was measured anywhere (concrete tests only)."""
        return bool(np.any(np.isfinite(np.asarray(getattr(self, quantity)))))

    def replace(self, **changes: Any) -> MeasuredTest:
        return dataclasses.replace(self, **changes)

    def unlabelled(self) -> MeasuredTest:
        """The test without its labels (name, extra columns, notes): array data only."""
        return dataclasses.replace(self, **_LABELS)


def _no_inf(name, value) -> None:
    """Raise for an infinite reading (NaN means "not measured"; inf is an error)."""
    if not (is_concrete(value) or isinstance(value, (list, tuple))):
        return
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return  # not numbers: the array conversion reports it
    bad = np.argwhere(np.isinf(arr))
    if bad.size:
        k = tuple(int(i) for i in bad[0])
        raise ValueError(f"MeasuredTest.{name}[{', '.join(map(str, k))}] = "
                         f"{float(arr[tuple(k)])!r} is not finite (use NaN for 'not measured')")


def _trial_ids(trial, shape, dtype):
    """Trial ids as a float array of the slips' shape (integers >= 0; NaN: no id)."""
    arr = np.asarray(trial, dtype=float) if is_concrete(trial) else None
    if arr is not None:
        ok = np.isnan(arr) | ((arr >= 0) & (arr == np.round(arr)))
        if not np.all(ok):
            bad = arr[~ok].ravel()[0]
            raise ValueError(f"MeasuredTest.trial = {bad!r}: trial ids must be integers >= 0 "
                             "(NaN: no trial)")
    try:
        return jnp.broadcast_to(jnp.asarray(trial, dtype), shape)
    except ValueError:
        raise ValueError(f"MeasuredTest.trial has shape {np.shape(trial)}; it must be a "
                         f"scalar or match slip's shape {shape}") from None


def stack_tests(tests, pad_to: int | None = None) -> MeasuredTest:
    """Stack tests of one gear type into a batched :class:`MeasuredTest` (leading axis).

    Tests with fewer slips are padded with NaN measurements (ignored by fits) at the last slip.
    Labels (name, extra columns, notes) are dropped.
    """
    tests = list(tests)
    if not tests:
        raise ValueError("stack_tests needs at least one test")
    size = max(t.size for t in tests) if pad_to is None else pad_to

    def pad(t):
        k = size - t.size
        if k < 0:
            raise ValueError(f"test {t.name!r} has {t.size} slips, more than pad_to = {size}")
        t = t.unlabelled()
        if k == 0:
            return t

        def ext(a, fill):
            if a is None:
                return None
            a = jnp.asarray(a)
            return jnp.concatenate([a, jnp.full((k,), a[-1] if fill is None else fill, a.dtype)])

        pads = {q: ext(getattr(t, q), jnp.nan) for q in QUANTITIES}
        return dataclasses.replace(
            t, slip=ext(t.slip, None), load=ext(t.load, None),
            slip_angle=ext(t.slip_angle, None), trial=ext(t.trial, None), **pads)

    padded = [pad(t) for t in tests]
    defs = {jax.tree_util.tree_structure(t) for t in padded}
    if len(defs) != 1:
        raise ValueError("stack_tests: the tests use different kinds of running gear (or some "
                         "have a slip angle or trial ids and others not); fit them jointly as "
                         "a tuple instead")
    return jax.tree_util.tree_map(lambda *xs: jnp.stack([jnp.asarray(x) for x in xs]), *padded)


def unstack_tests(batch: MeasuredTest) -> list[MeasuredTest]:
    """The inverse of :func:`stack_tests` (padding kept)."""
    n = int(np.shape(batch.slip)[0])
    return [jax.tree_util.tree_map(lambda x, i=i: x[i], batch) for i in range(n)]
