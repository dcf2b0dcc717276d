"""Tables of a sweep for people and spreadsheets: cleaned columns, CSV / Parquet, a summary.

Two metrics are cleaned before anything is written or summarised, so that no output shows a
number without meaning: a tractive efficiency outside [0, 1] (where drawbar pull is not
positive it is not defined) and the required slip of a sample that cannot climb (no-go) become
missing (NaN; an empty CSV cell), and their statistics are over the samples where they are
defined, with that count. Every column header is ``name [unit]``.
"""

from __future__ import annotations

import math
import os

import numpy as np

from ..plot._units import UNITS, defined_efficiency, unit_of

_CLEANED = ("tractive_efficiency", "required_slip")


def clean_columns(result) -> dict[str, np.ndarray]:
    """The sweep's columns with undefined efficiencies and no-go required slips as NaN."""
    cols = dict(result.columns)
    if "tractive_efficiency" in cols:
        cols["tractive_efficiency"] = defined_efficiency(cols["tractive_efficiency"])
    if "required_slip" in cols and "go" in cols:
        go = np.asarray(cols["go"]).astype(bool)
        cols["required_slip"] = np.where(go, np.asarray(cols["required_slip"], float), np.nan)
    return cols


def flat_columns(result) -> list[tuple[str, np.ndarray]]:
    """(header ``name [unit]``, 1-D array) for every column, per-slip metrics expanded."""
    from .. import status as _status

    cols = clean_columns(result)
    slips = result.manifest.get("slips") or []
    order = ["index", *result.inputs, *[k for k in result.outputs if k != "status"]]
    out = []
    for name in order:
        a = np.asarray(cols[name])
        unit = unit_of(name) or "-"
        if a.ndim == 1:
            out.append((f"{name} [{unit}]", a))
            continue
        flat = a.reshape(a.shape[0], -1)
        for j in range(flat.shape[1]):
            lab = f"i={slips[j]:g}" if len(slips) == flat.shape[1] else str(j)
            out.append((f"{name}[{lab}] [{unit}]", flat[:, j]))
    if "status" in cols:
        out.append(("status", np.asarray(_status.describe(np.asarray(cols["status"])))))
    return out


def write_csv(result, path: str) -> None:
    """All samples as CSV (6 significant digits, NaN as an empty cell, status in words)."""
    table = flat_columns(result)
    n = len(table[0][1])
    with open(path, "w", newline="", encoding="utf-8") as fh:
        fh.write(",".join(h if "," not in h else f'"{h}"' for h, _ in table) + "\n")
        step = 65536
        for lo in range(0, n, step):
            parts = []
            for h, a in table:
                seg = a[lo:lo + step]
                if seg.dtype.kind in "fc":
                    s = np.char.mod("%.6g", seg.astype(float))
                    s = np.where(np.isfinite(seg), s, "")
                elif seg.dtype == bool:
                    s = seg.astype(int).astype(str)
                else:
                    s = seg.astype(str)
                parts.append(s)
            fh.write("\n".join(",".join(r) for r in zip(*parts)) + "\n")


def write_parquet(result, path: str) -> bool:
    """All samples as Parquet with each field's unit in its metadata; False without pyarrow."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        return False
    fields, arrays = [], []
    for h, a in flat_columns(result):
        name, _, unit = h.partition(" [")
        arr = pa.array(a)
        fields.append(pa.field(name, arr.type, metadata={"unit": unit.rstrip("]")}))
        arrays.append(arr)
    pq.write_table(pa.Table.from_arrays(arrays, schema=pa.schema(fields)), path)
    return True


def summary(result) -> dict:
    """:meth:`SweepResult.summary` with a unit and meaning on every metric, and the cleaned
    metrics summarised over the samples where they are defined (``n_defined``)."""
    from ..sweep.stats import summarize

    s = result.summary()
    cols = clean_columns(result)
    used = np.asarray(cols["status"]) == 0 if "status" in cols else None
    slips = result.manifest.get("slips") or []
    for key, m in s["metrics"].items():
        base = key.split("[")[0]
        m["unit"] = unit_of(base) or "-"
        m["meaning"] = UNITS.get(base, ("", ""))[1]
        if base not in _CLEANED:
            continue
        a = np.asarray(cols[base], float)
        a = a if used is None else a[used]
        flat = a.reshape(a.shape[0], -1)
        j = 0
        if "[" in key and flat.shape[1] > 1:
            lab = key[key.index("[") + 1:-1]
            j = [f"i={x:g}" for x in slips].index(lab) if lab.startswith("i=") else int(lab)
        col = flat[:, j]
        fin = col[np.isfinite(col)]
        if fin.size:
            m.update(summarize({"x": fin}, names=["x"])["metrics"]["x"])
        else:
            m.update({k: None for k in ("mean", "ci_low", "ci_high", "std", "q05", "q50",
                                        "q95")})
        m["n_defined"] = int(fin.size)
    return s


def _f(x, digits=4) -> str:
    return "n/a" if x is None or (isinstance(x, float) and not math.isfinite(x)) else \
        f"{x:.{digits}g}"


def text(s: dict, out_dir: str, files: list[str]) -> str:
    """A compact plain-text summary (one line per metric) of :func:`summary`'s dict."""
    status = ", ".join(f"{k} {v}" for k, v in s["status"].items())
    lines = [f"sweep: {s['n_samples']} samples, {s['n_used']} converged ({status}); "
             f"{round(100 * s.get('confidence', 0.95))} % intervals"]
    if s["n_used"] < s["n_samples"]:
        lines.append(f"  {s['n_samples'] - s['n_used']} samples not converged: left out of "
                     "every statistic")
    w = max([10] + [len(k) for k in s["metrics"]])
    lines.append(f"  {'metric':<{w}}  {'unit':<5} {'mean':>10} {'interval':>22} "
                 f"{'q05':>9} {'q50':>9} {'q95':>9}")
    for key, m in s["metrics"].items():
        if "probability" in m:
            lines.append(f"  {key:<{w}}  {'P':<5} {_f(m['probability']):>10} "
                         f"{'[' + _f(m['ci_low']) + ', ' + _f(m['ci_high']) + ']':>22}  "
                         f"({m['k']} of {m['n']})")
            continue
        extra = f"  (defined for {m['n_defined']})" if "n_defined" in m else ""
        lines.append(f"  {key:<{w}}  {m['unit']:<5} {_f(m['mean']):>10} "
                     f"{'[' + _f(m['ci_low']) + ', ' + _f(m['ci_high']) + ']':>22} "
                     f"{_f(m['q05']):>9} {_f(m['q50']):>9} {_f(m['q95']):>9}{extra}")
    lines.append(f"files in {out_dir}{os.sep}: " + ", ".join(files))
    return "\n".join(lines) + "\n"
