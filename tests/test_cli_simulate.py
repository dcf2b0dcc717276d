"""``jaxterra simulate`` run in process (:mod:`_cli`), including bad input."""

from __future__ import annotations

import csv

from _cli import run_cli


def _run(*args, tmp_path):
    return run_cli("simulate", *args, cwd=tmp_path)


def test_simulate_writes_csv_and_plot(tmp_path):
    out = tmp_path / "traj.csv"
    png = tmp_path / "traj.png"
    p = _run("--duration", "0.2", "--dt", "2e-3", "--save-every", "10", "--out", str(out),
             "--plot", str(png), tmp_path=tmp_path)
    assert p.returncode == 0, p.stderr
    with out.open() as fh:
        rows = list(csv.DictReader(fh))
    assert len(rows) == 11  # --save-every 10 of 100 steps
    assert float(rows[0]["speed [m/s]"]) > 1.5 and float(rows[-1]["x [m]"]) > 0.2
    assert png.stat().st_size > 1000
    assert "distance" in p.stderr


def test_simulate_bad_input(tmp_path):
    p = _run("--dt", "-1", tmp_path=tmp_path)
    assert p.returncode == 2
    assert "dt" in p.stderr and "Traceback" not in p.stderr
    p = _run("--n", "0", "--duration", "0.1", tmp_path=tmp_path)
    assert p.returncode == 2 and "Soil.n" in p.stderr
