"""Measured traction tests: the :class:`MeasuredTest` pytree and its CSV / JSON loaders.

File formats
------------
**CSV** (``load_csv``): one test per file, one row per slip. Lines starting with ``#`` are
comments; the first non-comment line is the header. Column names (case-insensitive, any order):

======================== ========= ==========================================================
column                   unit      meaning
======================== ========= ==========================================================
``slip``                 [-]       slip i = 1 - v/(omega r) as a fraction (required, unless
                                   ``slip_pct`` is given)
``slip_pct``             [%]       slip in percent (alternative to ``slip``)
``drawbar_pull``         [N]       drawbar pull / net traction DP (required, unless
                                   ``drawbar_pull_coefficient`` is given)
``drawbar_pull_coefficient`` [-]   DP/W (alternative to ``drawbar_pull``; needs ``load``)
``sinkage``              [m]       sinkage z0 (optional)
``torque``               [N m]     axle / sprocket torque (optional)
``load``                 [N]       vertical load W of that row (required, or ``load=`` argument)
======================== ========= ==========================================================

An empty cell means "not measured" at that slip (stored as NaN and left out of the fit). Any
other column is refused, so that a typo does not silently drop a quantity.

**JSON** (``load_json``): an object with arrays of equal length ``slip`` (or ``slip_pct``),
``drawbar_pull`` (or ``drawbar_pull_coefficient``), optionally ``sinkage`` and ``torque`` (``null``
for not measured), ``load`` as a number or an array, and optionally ``name``.

Any malformed file, row or value raises ``ValueError`` naming the file, the line and the column.
"""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import os
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .._checks import check_range, is_concrete

__all__ = ["MeasuredTest", "load_csv", "load_json", "stack_tests", "unstack_tests"]

QUANTITIES = ("drawbar_pull", "sinkage", "torque")


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class MeasuredTest:
    """One measured traction test: quantities against slip for one running gear and load.

    All per-slip fields are arrays of the same length S; a quantity not measured at a slip is
    NaN there (an absent quantity is NaN everywhere) and takes no part in a fit.

    Parameters
    ----------
    slip : slips i [-], shape (S,)
    drawbar_pull : DP [N], shape (S,)
    sinkage : z0 [m], shape (S,) or None (not measured)
    torque : axle or sprocket torque [N m], shape (S,) or None (not measured)
    load : vertical load W [N], scalar or shape (S,)
    gear : the running gear pytree that made the test (``RigidWheel``, ``FlexibleTire``,
        ``Track``...), or None for a model that does not need one
    sinkage_scale : scale dividing sinkage residuals [m]; default the largest measured
        |sinkage| (1 m if none), so sinkage residuals are relative like DP/W
    length_scale : length r dividing torque residuals T/(W r) [m]; default the gear's
        ``radius`` (or ``sprocket_radius``), else 1 m
    name : label for reports (static; not part of the array data)
    """

    slip: Any
    drawbar_pull: Any
    sinkage: Any = None
    torque: Any = None
    load: Any = None
    gear: Any = None
    sinkage_scale: Any = None
    length_scale: Any = None
    name: str = dataclasses.field(default="", metadata=dict(static=True))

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
            arr = jnp.asarray(value, dtype)
            try:
                arr = jnp.broadcast_to(arr, shape)
            except ValueError:
                raise ValueError(
                    f"MeasuredTest.{name} has shape {np.shape(value)}; it must match "
                    f"slip's shape {shape}") from None
            return arr

        set_(self, "drawbar_pull", per_slip("drawbar_pull", self.drawbar_pull, False))
        set_(self, "sinkage", per_slip("sinkage", self.sinkage))
        set_(self, "torque", per_slip("torque", self.torque))
        if self.load is None:
            raise ValueError("MeasuredTest.load is required: the vertical load W [N]")
        check_range("MeasuredTest", "load", self.load, lo=0.0, lo_open=True, unit="[N]")
        set_(self, "load", per_slip("load", self.load, False))
        check_range("MeasuredTest", "slip", np.asarray(self.slip), lo=-1.0, hi=1.0, unit="[-]")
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

    def measured(self, quantity: str):
        """Boolean mask of the slips where ``quantity`` was measured."""
        return jnp.isfinite(getattr(self, quantity))

    def has(self, quantity: str) -> bool:
        """True if ``quantity`` was measured anywhere (concrete tests only)."""
        return bool(np.any(np.isfinite(np.asarray(getattr(self, quantity)))))

    def replace(self, **changes: Any) -> MeasuredTest:
        return dataclasses.replace(self, **changes)


def stack_tests(tests, pad_to: int | None = None) -> MeasuredTest:
    """Stack tests of one gear type into a batched :class:`MeasuredTest` (leading axis).

    Tests with fewer slips are padded with NaN measurements (ignored by fits) at the last slip.
    """
    tests = list(tests)
    if not tests:
        raise ValueError("stack_tests needs at least one test")
    size = max(t.size for t in tests) if pad_to is None else pad_to

    def pad(t):
        k = size - t.size
        if k < 0:
            raise ValueError(f"test {t.name!r} has {t.size} slips, more than pad_to = {size}")
        if k == 0:
            return t.replace(name="")

        def ext(a, fill):
            a = jnp.asarray(a)
            return jnp.concatenate([a, jnp.full((k,), a[-1] if fill is None else fill, a.dtype)])

        return dataclasses.replace(
            t, slip=ext(t.slip, None), drawbar_pull=ext(t.drawbar_pull, jnp.nan),
            sinkage=ext(t.sinkage, jnp.nan), torque=ext(t.torque, jnp.nan),
            load=ext(t.load, None), name="")

    padded = [pad(t) for t in tests]
    defs = {jax.tree_util.tree_structure(t) for t in padded}
    if len(defs) != 1:
        raise ValueError("stack_tests: the tests use different kinds of running gear; "
                         "fit them jointly as a tuple instead")
    return jax.tree_util.tree_map(lambda *xs: jnp.stack([jnp.asarray(x) for x in xs]), *padded)


def unstack_tests(batch: MeasuredTest) -> list[MeasuredTest]:
    """The inverse of :func:`stack_tests` (padding kept)."""
    n = int(np.shape(batch.slip)[0])
    return [jax.tree_util.tree_map(lambda x, i=i: x[i], batch) for i in range(n)]


# ----------------------------------------------------------------------------- loaders
_CSV_COLUMNS = ("slip", "slip_pct", "drawbar_pull", "drawbar_pull_coefficient", "sinkage",
                "torque", "load")


def _float(path, line, column, text):
    text = text.strip()
    if text == "":
        return math.nan
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"{path}, line {line}, column {column!r}: {text!r} is not a number"
                         ) from None
    if not math.isfinite(value):
        raise ValueError(f"{path}, line {line}, column {column!r}: {text!r} is not finite")
    return value


def _assemble(path, rows, where, gear, load, name, length_scale, sinkage_scale):
    """rows: dict column -> list of (value, line); ``where`` describes lines for messages."""
    _check_columns(path, rows)
    slips = _slips(path, rows, where)
    load_arr = _loads(path, rows, where, load, len(slips))
    if rows.get("drawbar_pull") is not None:
        if rows.get("drawbar_pull_coefficient") is not None:
            raise ValueError(f"{path}: give either 'drawbar_pull' or "
                             "'drawbar_pull_coefficient', not both")
        dp = np.array([v for v, _ in rows["drawbar_pull"]])
    else:
        dp = np.array([v for v, _ in rows["drawbar_pull_coefficient"]]) * load_arr

    def opt(name_):
        c = rows.get(name_)
        return None if c is None else np.array([v for v, _ in c])
    return MeasuredTest(slip=np.array(slips), drawbar_pull=dp, sinkage=opt("sinkage"),
                        torque=opt("torque"), load=load_arr, gear=gear, name=name,
                        length_scale=length_scale, sinkage_scale=sinkage_scale)


def _check_columns(path, rows) -> None:
    """The slip (one of two forms) and drawbar pull columns are there."""
    has = {k for k, v in rows.items() if v is not None}
    if {"slip", "slip_pct"} <= has:
        raise ValueError(f"{path}: give either 'slip' or 'slip_pct', not both")
    if not has & {"slip", "slip_pct"}:
        raise ValueError(f"{path}: missing column 'slip' (or 'slip_pct')")
    if not has & {"drawbar_pull", "drawbar_pull_coefficient"}:
        raise ValueError(f"{path}: missing column 'drawbar_pull' "
                         "(or 'drawbar_pull_coefficient')")


def _slips(path, rows, where) -> list[float]:
    """The slips as fractions, each checked (at least one row)."""
    slip_col = "slip" if rows.get("slip") is not None else "slip_pct"
    factor = 1.0 if slip_col == "slip" else 0.01
    slips = []
    for value, line in rows[slip_col]:
        if math.isnan(value):
            raise ValueError(f"{path}, {where} {line}, column {slip_col!r}: slip is empty")
        s = value * factor
        if not -1.0 <= s <= 1.0:
            rng = " (as a fraction)" if factor == 1 else " (-100 to 100 %)"
            raise ValueError(f"{path}, {where} {line}, column {slip_col!r}: slip {value!r} is "
                             f"outside the valid range [-1, 1]{rng}")
        slips.append(s)
    if not slips:
        raise ValueError(f"{path}: no data rows")
    return slips


def _loads(path, rows, where, load, n) -> np.ndarray:
    """The load of each row: the ``load`` column or the ``load`` argument (not both)."""
    if rows.get("load") is not None:
        loads = []
        for value, line in rows["load"]:
            if not value > 0:
                raise ValueError(f"{path}, {where} {line}, column 'load': load {value!r} "
                                 "must be > 0 [N]")
            loads.append(value)
        if load is not None:
            raise ValueError(f"{path}: the load is given both as a column and as an argument")
        return np.array(loads)
    if load is not None:
        check_range("MeasuredTest", "load", load, lo=0.0, lo_open=True, unit="[N]")
        return np.full(n, float(load))
    raise ValueError(f"{path}: missing column 'load' (or pass load=)")


def load_csv(path, *, gear=None, load=None, name=None, length_scale=None,
             sinkage_scale=None) -> MeasuredTest:
    """Read one measured test from a CSV file (columns in the module docstring).

    Parameters
    ----------
    path : file path
    gear : running gear pytree that made the test (``RigidWheel``, ``FlexibleTire``, ``Track``)
    load : vertical load W [N] if the file has no ``load`` column
    name : label (default the file name)
    length_scale, sinkage_scale : residual scales [m] (see :class:`MeasuredTest`)

    Raises
    ------
    ValueError naming the file, the line and the column of the first malformed entry.
    """
    path = os.fspath(path)
    with open(path, newline="") as fh:
        lines = fh.read().splitlines()
    header = None
    rows: dict[str, list] = {}
    reader_lines = [(k + 1, s) for k, s in enumerate(lines)
                    if s.strip() and not s.lstrip().startswith("#")]
    for lineno, text in reader_lines:
        cells = next(csv.reader([text]))
        if header is None:
            header = [h.strip().lower() for h in cells]
            for j, h in enumerate(header):
                if h not in _CSV_COLUMNS:
                    raise ValueError(f"{path}, line {lineno}, column {j + 1} ({h!r}): unknown "
                                     f"column; expected some of {', '.join(_CSV_COLUMNS)}")
            if len(set(header)) != len(header):
                raise ValueError(f"{path}, line {lineno}: repeated column name in the header")
            rows = {h: [] for h in header}
            continue
        if len(cells) != len(header):
            raise ValueError(f"{path}, line {lineno}: {len(cells)} cells, expected "
                             f"{len(header)} (columns {', '.join(header)})")
        for h, cell in zip(header, cells):
            rows[h].append((_float(path, lineno, h, cell), lineno))
    if header is None:
        raise ValueError(f"{path}: empty file (no header line)")
    return _assemble(path, rows, "line", gear, load,
                     os.path.basename(path) if name is None else name, length_scale,
                     sinkage_scale)


def _json_line(text, key, index):
    """Line number of the ``index``-th element of array ``key`` in a JSON text (best effort)."""
    pos = text.find(f'"{key}"')
    if pos < 0:
        return 1
    depth, k, i = 0, 0, text.find("[", pos)
    if i < 0:
        return text.count("\n", 0, pos) + 1
    start = i + 1
    j = start
    while j < len(text):
        ch = text[j]
        if ch in "[{":
            depth += 1
        elif ch in "]}":
            if depth == 0:
                break
            depth -= 1
        elif ch == "," and depth == 0:
            if k == index:
                break
            k += 1
            start = j + 1
        j += 1
    while start < len(text) and text[start] in " \t\r\n":
        start += 1
    return text.count("\n", 0, start) + 1


def load_json(path, *, gear=None, load=None, name=None, length_scale=None,
              sinkage_scale=None) -> MeasuredTest:
    """Read one measured test from a JSON file (format in the module docstring).

    Raises ``ValueError`` naming the file, the line and the key ("column") of a malformed entry.
    """
    path = os.fspath(path)
    with open(path) as fh:
        text = fh.read()
    try:
        obj = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}, line {exc.lineno}, column {exc.colno}: invalid JSON "
                         f"({exc.msg})") from None
    if not isinstance(obj, dict):
        raise ValueError(f"{path}, line 1: expected a JSON object with arrays per quantity")
    rows, load = _json_rows(path, text, obj, load)
    return _assemble(path, rows, "line", gear, load,
                     obj.get("name", os.path.basename(path)) if name is None else name,
                     length_scale, sinkage_scale)


def _json_rows(path, text, obj, load):
    """``(rows, load)`` of a JSON test: each array's values with their lines; a number
    ``load`` in the file becomes the load (not also given as an argument)."""
    allowed = set(_CSV_COLUMNS) | {"name"}
    for key in obj:
        if key not in allowed:
            raise ValueError(f"{path}, line {_json_line(text, key, -1)}, column {key!r}: "
                             f"unknown key; expected some of {', '.join(sorted(allowed))}")
    rows: dict[str, list] = {}
    for key, value in obj.items():
        if key == "name":
            continue
        if key == "load" and isinstance(value, (int, float)) and not isinstance(value, bool):
            if load is not None:
                raise ValueError(f"{path}: the load is given both in the file and as an argument")
            load = float(value)
            continue
        if not isinstance(value, list):
            raise ValueError(f"{path}, line {_json_line(text, key, -1)}, column {key!r}: "
                             "expected an array")
        rows[key] = [_json_value(path, text, key, k, v) for k, v in enumerate(value)]
    lengths = {k: len(v) for k, v in rows.items()}
    if len(set(lengths.values())) > 1:
        raise ValueError(f"{path}: arrays of different lengths {lengths}")
    return rows, load


def _json_value(path, text, key, k, v):
    """``(value, line)`` of element k of array ``key`` (null: not measured, NaN)."""
    line = _json_line(text, key, k)
    if v is None:
        return math.nan, line
    if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
        return float(v), line
    raise ValueError(f"{path}, line {line}, column {key!r} (element {k}): {v!r} "
                     "is not a finite number")
