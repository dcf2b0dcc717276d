"""The one reader of the CSV tables packaged in ``jaxterra/data``.

Every table there is plain CSV in UTF-8: a header row, then one row per record, with any number
of ``#`` comment lines (the source, units and doubts about the transcription) and blank lines,
which are skipped. Values come back as strings, exactly as printed in the file (an empty cell is
``""``); the modules that use a table convert its columns themselves.
"""

from __future__ import annotations

import csv
from importlib import resources

__all__ = ["read_table"]


def read_table(name: str) -> list[dict[str, str]]:
    """Rows of the packaged table ``jaxterra/data/<name>`` as dicts of strings, keyed by header.

    Parameters
    ----------
    name : file name inside ``jaxterra/data``, e.g. ``"upadhyaya1993_soils.csv"``

    Raises
    ------
    FileNotFoundError : no such table in the package (the message names the file and lists
        the tables there)
    ValueError : the file has no header row
    """
    data = resources.files("jaxterra").joinpath("data")
    path = data.joinpath(name)
    if not path.is_file():
        have = sorted(p.name for p in data.iterdir() if p.name.endswith(".csv"))
        raise FileNotFoundError(
            f"packaged table jaxterra/data/{name} does not exist; tables: {', '.join(have)}")
    text = path.read_text(encoding="utf-8")
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise ValueError(f"packaged table jaxterra/data/{name} has no header row")
    return list(csv.DictReader(lines))
