"""Loaders of measured traction tests: CSV (:func:`load_csv`) and JSON (:func:`load_json`).

File formats
------------
**CSV** (``load_csv``): one test per file, one row per reading. Lines starting with ``#`` are
comments; the first non-comment line is the header. Column names (case-insensitive, any order):

============================ ========= ======================================================
column                       unit      meaning
============================ ========= ======================================================
``slip``                     [-]       slip i = 1 - v/(omega r) as a fraction (required, unless
                                       ``slip_pct`` is given)
``slip_pct``                 [%]       slip in percent (alternative to ``slip``)
``drawbar_pull``             [N]       drawbar pull / net traction DP (required, unless
                                       ``drawbar_pull_coefficient`` is given)
``drawbar_pull_coefficient`` [-]       DP/W (alternative to ``drawbar_pull``; needs ``load``)
``sinkage``                  [m]       sinkage z0 (optional)
``torque``                   [N m]     axle / sprocket torque (optional)
``lateral_force``            [N]       side force (optional)
``load``                     [N]       vertical load W of that row (required, or ``load=``)
``slip_angle``               [rad]     slip angle (optional; or ``slip_angle_deg`` [deg])
``trial``                    id        trial (run) of the row: rows with one id are repeats'
                                       readings of one run (numbers or labels; optional)
============================ ========= ======================================================

An empty cell means "not measured" at that row (stored as NaN and left out of the fit); an
``inf`` or ``nan`` written out is refused. Any other column is kept aside in
``MeasuredTest.extra`` (numbers where they parse, else NaN) and named in
``MeasuredTest.notes``, so that a typo in a column name is reported, not silently used. Files
in UTF-8 (with or without a byte-order mark) or Latin-1, with LF or CRLF line ends, are read;
a Latin-1 file is noted.

**JSON** (``load_json``): an object with arrays of equal length ``slip`` (or ``slip_pct``),
``drawbar_pull`` (or ``drawbar_pull_coefficient``), optionally ``sinkage``, ``torque``,
``lateral_force``, ``slip_angle``, ``trial`` (``null`` for not measured), ``load`` as a number
or an array, and optionally ``name``.

Any malformed file, row or value raises ``ValueError`` naming the file, the line and the column.
"""

from __future__ import annotations

import csv
import json
import math
import os

import numpy as np

from .._checks import check_range
from ._data import MeasuredTest

__all__ = ["load_csv", "load_json"]

_CSV_COLUMNS = ("slip", "slip_pct", "drawbar_pull", "drawbar_pull_coefficient", "sinkage",
                "torque", "lateral_force", "load", "slip_angle", "slip_angle_deg", "trial")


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
        raise ValueError(f"{path}, line {line}, column {column!r}: {text!r} is not finite "
                         "(leave the cell empty for 'not measured')")
    return value


def _trial_column(path, cells):
    """Trial ids from the ``trial`` cells (numbers kept, labels numbered in order of first
    appearance; empty: no trial)."""
    labels: dict = {}
    out = []
    for text, line in cells:
        text = text.strip()
        if text == "":
            out.append((math.nan, line))
            continue
        try:
            v = float(text)
            if v >= 0 and v == round(v):
                out.append((v, line))
                continue
        except ValueError:
            pass
        labels.setdefault(text, None)
        out.append((text, line))
    # labels (non-integer ids) numbered after the largest integer id
    top = max([v for v, _ in out if isinstance(v, float) and not math.isnan(v)], default=-1.0)
    ids = {lab: top + 1 + k for k, lab in enumerate(labels)}
    return [(ids[v] if isinstance(v, str) else v, line) for v, line in out]


def _assemble(path, rows, where, gear, load, name, length_scale, sinkage_scale, extra=(),
              notes=()):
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
    alpha = opt("slip_angle")
    if rows.get("slip_angle_deg") is not None:
        if alpha is not None:
            raise ValueError(f"{path}: give either 'slip_angle' or 'slip_angle_deg', not both")
        alpha = np.radians(opt("slip_angle_deg"))
    if alpha is not None and np.any(np.isnan(alpha)):
        raise ValueError(f"{path}: the slip angle column has empty cells")
    return MeasuredTest(slip=np.array(slips), drawbar_pull=dp, sinkage=opt("sinkage"),
                        torque=opt("torque"), lateral_force=opt("lateral_force"),
                        slip_angle=alpha, trial=opt("trial"), load=load_arr, gear=gear,
                        name=name, length_scale=length_scale, sinkage_scale=sinkage_scale,
                        extra=tuple(extra), notes=tuple(notes))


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


def _read_text(path) -> tuple[str, list]:
    """The file's text (UTF-8 with or without BOM, else Latin-1) and notes on its encoding."""
    with open(path, "rb") as fh:
        raw = fh.read()
    if b"\x00" in raw:
        raise ValueError(f"{path}: not a text file (NUL bytes; UTF-16 or binary?): save it as "
                         "UTF-8 CSV")
    try:
        return raw.decode("utf-8-sig"), []
    except UnicodeDecodeError as exc:
        text = raw.decode("latin-1")
        return text, [f"{os.path.basename(path)} is not UTF-8 (byte {exc.start}); read as "
                      "Latin-1"]


def _header(path, lineno, cells):
    header = [h.strip().lower() for h in cells]
    if len(set(header)) != len(header):
        raise ValueError(f"{path}, line {lineno}: repeated column name in the header")
    for j, h in enumerate(header):
        if h == "":
            raise ValueError(f"{path}, line {lineno}, column {j + 1}: empty column name")
    return header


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

    Returns
    -------
    :class:`MeasuredTest`; columns it does not know are in ``.extra_columns``, and ``.notes``
    says so (and names a Latin-1 encoding).

    Raises
    ------
    ValueError naming the file, the line and the column of the first malformed entry.
    """
    path = os.fspath(path)
    text, notes = _read_text(path)
    header = None
    cells_by: dict[str, list] = {}
    for k, s in enumerate(text.splitlines()):
        if not s.strip() or s.lstrip().startswith("#"):
            continue
        cells = next(csv.reader([s]))
        if header is None:
            header, header_line = _header(path, k + 1, cells), k + 1
            cells_by = {h: [] for h in header}
            continue
        if len(cells) != len(header):
            raise ValueError(f"{path}, line {k + 1}: {len(cells)} cells, expected "
                             f"{len(header)} (columns {', '.join(header)})")
        for h, cell in zip(header, cells):
            cells_by[h].append((cell, k + 1))
    if header is None:
        raise ValueError(f"{path}: empty file (no header line)")
    rows: dict[str, list] = {}
    extra = []
    for h in header:
        if h == "trial":
            rows[h] = _trial_column(path, cells_by[h])
        elif h in _CSV_COLUMNS:
            rows[h] = [(_float(path, line, h, c), line) for c, line in cells_by[h]]
        else:
            extra.append((h, tuple(_loose_float(c) for c, _ in cells_by[h])))
    if extra:
        notes.append(f"columns not used by a fit, kept in .extra: "
                     f"{', '.join(h for h, _ in extra)} (known columns: "
                     f"{', '.join(_CSV_COLUMNS)})")
    try:
        return _assemble(path, rows, "line", gear, load,
                         os.path.basename(path) if name is None else name, length_scale,
                         sinkage_scale, extra, notes)
    except ValueError as exc:
        if "missing column" not in str(exc) or not extra:
            raise
        unknown = ", ".join(f"line {header_line}, column {header.index(h) + 1} ({h!r})"
                            for h, _ in extra)
        raise ValueError(f"{exc}; unknown columns: {unknown} (a typo?)") from None


def _loose_float(text):
    try:
        return float(text)
    except ValueError:
        return math.nan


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
    text, _ = _read_text(path)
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
