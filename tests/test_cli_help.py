"""Each subcommand's ``--help`` example runs as printed (a fresh folder; every line in process
through :mod:`_cli`, and one subcommand's example in a real shell with ``python -m jaxterra``);
what the examples write carries a unit in every CSV column and JSON number, and no efficiency
outside [0, 1]."""

from __future__ import annotations

import csv
import json
import os
import re
import shlex
import subprocess
import sys

import pytest
from _cli import run_cli

from jaxterra.cli import build_parser

COMMANDS = ("soils", "curve", "fit", "sweep", "simulate")
TEXT_COLUMNS = {"status", "name", "description", "source"}
COUNT_KEYS = {"n_samples", "n_used", "k", "n", "iterations", "n_points", "n_defined",
              "confidence", "probability", "ci_low", "ci_high", "mean", "std", "q05", "q50",
              "q95", "value", "std_error", "ci95", "deg"}


def examples(command: str) -> list[str]:
    sub = build_parser()._subparsers._group_actions[0].choices[command]
    text = sub.description
    block = text.split("Example")[1].split("::", 1)[1]
    lines, cur = [], ""
    for ln in block.strip("\n").splitlines():
        if not ln.strip():
            break
        cur += ln.strip().rstrip("\\").strip() + " "
        if not ln.rstrip().endswith("\\"):
            lines.append(cur.strip())
            cur = ""
    assert lines and all(ln.startswith("jaxterra ") for ln in lines), text
    return lines


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    d = tmp_path_factory.mktemp("examples")
    results = {}
    for cmd in COMMANDS:
        out = err = ""
        for line in examples(cmd):  # like bash -e: the first failing line stops the example
            res = run_cli(*shlex.split(line)[1:], cwd=d)
            out, err = out + res.stdout, err + res.stderr
            if res.returncode:
                break
        results[cmd] = subprocess.CompletedProcess(cmd, res.returncode, out, err)
    return d, results


@pytest.mark.slow
@pytest.mark.parametrize("command", COMMANDS)
def test_help_example_runs_as_printed(ran, command):
    res = ran[1][command]
    assert res.returncode == 0, res.stderr[-2000:]
    assert "Traceback" not in res.stderr


def test_an_example_runs_in_a_real_shell(tmp_path):
    # the process itself: ``python -m jaxterra`` as the shell runs the printed lines
    env = dict(os.environ, MPLBACKEND="Agg", JAX_PLATFORMS="cpu")
    script = "\n".join(ln.replace("jaxterra ", f"{sys.executable} -m jaxterra ", 1)
                       for ln in examples("soils"))
    res = subprocess.run(["bash", "-e", "-c", script], cwd=tmp_path, env=env,
                         capture_output=True, text=True, timeout=600)
    assert res.returncode == 0, res.stderr[-2000:]
    assert "Traceback" not in res.stderr and "lete_sand" in res.stdout


def _headers_have_units(path):
    with open(path, newline="") as fh:
        header = next(csv.reader(fh))
    bad = [h for h in header if h not in TEXT_COLUMNS and not re.search(r" \[[^\]]+\]$", h)]
    assert not bad, f"{path.name}: columns without a unit: {bad}"
    return header


def _json_units(obj, where="", unit_here=False):
    """Every number sits under a key with a unit suffix, in an object with "unit", or is a
    statistic / count named in COUNT_KEYS (whose object then has a "unit")."""
    if isinstance(obj, dict):
        has_unit = "unit" in obj or unit_here
        for k, v in obj.items():
            suffixed = bool(re.search(r"_(N|m|Pa|deg|rad|s|-|m_s|kPa|mm)$", k))
            _json_units(v, f"{where}.{k}", has_unit or suffixed or k in ("correlation_-",))
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                assert suffixed or k in {"n_samples", "n_used", "k", "n", "iterations",
                                         "n_points", "n_defined", "seconds"} or has_unit, \
                    f"number without a unit at {where}.{k}"
    elif isinstance(obj, list):
        for v in obj:
            _json_units(v, where + "[]", unit_here)


@pytest.mark.slow
def test_outputs_carry_units_and_efficiencies_in_0_1(ran):
    d, _ = ran
    csvs = [d / "curve.csv", d / "traj.csv", d / "sweep_results" / "results.csv"]
    for path in csvs:
        header = _headers_have_units(path)
        with open(path, newline="") as fh:
            for row in csv.DictReader(fh):
                for h in header:
                    if h.startswith("tractive_efficiency") and row[h] != "":
                        assert 0.0 <= float(row[h]) <= 1.0, (path.name, h, row[h])
    fit = json.loads((d / "fit.json").read_text())
    _json_units(fit)
    assert fit["parameters"]["phi"]["deg"]["unit"] == "deg" and fit["fixed_parameters"]
    assert fit["gear"]["radius_m"] == 0.3
    summary = json.loads((d / "sweep_results" / "summary.json").read_text())
    for key, m in summary["metrics"].items():
        assert m["unit"], key
        if key.startswith("tractive_efficiency"):
            for s in ("mean", "q05", "q95"):
                assert m[s] is None or 0.0 <= m[s] <= 1.0, (key, s, m[s])
    _json_units(summary["metrics"])
