"""Helpers shared by the subcommands of the ``jaxterra`` command line.

Argument types that refuse what no subcommand can use (a NaN speed, a zero count) at parse
time, checks of input files and output paths that name the path and say what is wrong before
any work starts, and the writers of CSV tables whose every column header carries its unit
(``name [unit]``; ``[-]`` dimensionless).
"""

from __future__ import annotations

import argparse
import csv
import io
import math
import os
import sys

#: largest input file read by any subcommand [bytes]; a traction test or config is far smaller
MAX_INPUT_BYTES = 64 * 2**20


def headless_matplotlib() -> None:
    """Select matplotlib's non-interactive Agg backend: the subcommands only save figures."""
    import matplotlib

    matplotlib.use("Agg")


def finite_float(text: str) -> float:
    """argparse type: a finite float (refuses nan and inf)."""
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
    return v


def bounded(kind, lo=None, hi=None, lo_open=False, unit=""):
    """argparse type: ``kind`` (int or float, finite) within [lo, hi] (``lo_open``: lo excluded)."""

    def parse(text: str):
        if kind is int:
            try:
                v = int(text)
            except ValueError:
                raise argparse.ArgumentTypeError(f"{text!r} is not an integer") from None
        else:
            v = finite_float(text)
        low_bad = lo is not None and (v <= lo if lo_open else v < lo)
        if low_bad or (hi is not None and v > hi):
            left = "(" if lo_open else "["
            rng = f"{left}{'-inf' if lo is None else lo:g}, {'inf' if hi is None else hi:g}]"
            raise argparse.ArgumentTypeError(
                f"{text} is outside the valid range {rng}{(' ' + unit) if unit else ''}")
        return v

    parse.__name__ = kind.__name__
    return parse


def input_file(path: str, option: str = "file", max_bytes: int = MAX_INPUT_BYTES) -> str:
    """``path`` if it is a readable regular file of at most ``max_bytes``; else ValueError."""
    if path == "-":
        raise ValueError(f"{option} '-': give a file path (standard input is not read)")
    if not os.path.exists(path):
        raise ValueError(f"{option} {path!r} does not exist")
    if os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a directory, not a file")
    size = os.path.getsize(path)
    if size > max_bytes:
        raise ValueError(f"{option} {path!r} is {size / 2**20:.0f} MiB; at most "
                         f"{max_bytes / 2**20:.0f} MiB is read")
    return path


def output_file(path: str | None, option: str) -> str | None:
    """``path`` if a file can be written there (its folder exists, it is not a folder)."""
    if path is None or path == "-":
        return path
    if os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a directory; give a file name")
    parent = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(parent):
        raise ValueError(f"{option} {path!r}: folder {parent!r} does not exist")
    if not os.access(parent, os.W_OK) or (os.path.exists(path) and not os.access(path, os.W_OK)):
        raise ValueError(f"{option} {path!r} is not writable")
    return path


def output_dir(path: str, option: str) -> str:
    """``path`` if it is, or can be made, a writable folder (created here)."""
    if os.path.exists(path) and not os.path.isdir(path):
        raise ValueError(f"{option} {path!r} is a file, not a folder")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"{option} {path!r}: cannot create the folder ({exc.strerror})") from None
    if not os.access(path, os.W_OK):
        raise ValueError(f"{option} {path!r} is not writable")
    return path


def csv_text(header: list[str], rows: list[list]) -> str:
    """A CSV table as text: ``header`` (each ``name [unit]``) then ``rows`` (numbers written
    with 6 significant digits; None and NaN as an empty cell, i.e. missing)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    for row in rows:
        w.writerow([_cell(v) for v in row])
    return buf.getvalue()


def _cell(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return int(v)
    if isinstance(v, float) or hasattr(v, "dtype"):
        f = float(v)
        return "" if not math.isfinite(f) else f"{f:.6g}"
    return v


def write_text(path: str, text: str) -> None:
    """Write ``text`` to ``path`` ('-': standard output)."""
    if path == "-":
        sys.stdout.write(text)
        return
    with open(path, "w", newline="", encoding="utf-8") as fh:
        fh.write(text)


def fmt(value, unit: str = "", digits: int = 4) -> str:
    """A number with its unit for a human ("1.53e+06 N/m^(n+2)", "n/a" for None/NaN)."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    return f"{value:.{digits}g}" + (f" {unit}" if unit and unit != "-" else "")


#: the soil options shared by ``curve`` and ``simulate``: (flag, Soil field, help) in SI units
SOIL_OPTIONS = (("--c", "c", "cohesion [Pa]"), ("--phi-deg", "phi", "friction angle [deg]"),
                ("--k-c", "k_c", "cohesive modulus k_c [N/m^(n+1)]"),
                ("--k-phi", "k_phi", "frictional modulus k_phi [N/m^(n+2)]"),
                ("--n", "n", "sinkage exponent [-]"),
                ("--K", "K", "shear deformation modulus [m]"))


def add_soil_options(group) -> None:
    """Add ``--c --phi-deg --k-c --k-phi --n --K`` (finite floats, SI; phi in degrees)."""
    for flag, _, text in SOIL_OPTIONS:
        group.add_argument(flag, type=finite_float, help=text)
