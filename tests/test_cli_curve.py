"""``jaxterra curve`` end to end, run in process (:mod:`_cli`; the help examples test keeps a
real subprocess)."""

from __future__ import annotations

import csv

import jax.numpy as jnp
import numpy as np
import pytest
from _cli import run_cli

from jaxterra.gear import FlexibleTire, RigidWheel
from jaxterra.soil import Soil
from jaxterra.steady import performance_curve

SOIL_ARGS = ["--c", "1000", "--phi-deg", "30", "--k-c", "5000", "--k-phi", "8e5", "--n", "1.0",
             "--K", "0.02"]


def cli(*args, cwd=None):
    return run_cli("curve", *args, cwd=cwd)


def test_curve_table_plot_and_csv(tmp_path):
    out, png = tmp_path / "curve.csv", tmp_path / "curve.png"
    res = cli(*SOIL_ARGS, "--radius", "0.4", "--width", "0.3", "--load", "3000", "--slip-min",
              "0", "--slip-max", "0.8", "--slip-steps", "5", "--inflation", "3e4", "--carcass",
              "1e4", "--out", str(out), "--plot", str(png))
    assert res.returncode == 0, res.stderr
    printed = list(csv.DictReader(res.stdout.splitlines()))
    written = list(csv.DictReader(out.read_text().splitlines()))
    assert printed == written and len(written) == 5
    assert png.stat().st_size > 5000 and png.read_bytes()[:4] == b"\x89PNG"
    soil = Soil(1000.0, np.radians(30.0), 5000.0, 8e5, 1.0, 0.02)
    op = performance_curve(soil, FlexibleTire(0.4, 0.3, 3e4, 1e4), 3000.0,
                           jnp.linspace(0.0, 0.8, 5))
    got = np.array([float(r["drawbar_pull [N]"]) for r in written])
    np.testing.assert_allclose(got, np.asarray(op.drawbar_pull), rtol=1e-4, atol=1e-3)
    np.testing.assert_allclose([float(r["sinkage [m]"]) for r in written],
                               np.asarray(op.sinkage), rtol=1e-4)
    assert all(r["status"] == "converged" for r in written)
    # the rigid wheel sinks deeper than this soft tire
    rigid = performance_curve(soil, RigidWheel(0.4, 0.3), 3000.0, jnp.linspace(0.0, 0.8, 5))
    assert np.all(np.asarray(rigid.sinkage) > np.asarray(op.sinkage))


@pytest.mark.parametrize("args, message", [
    (["--load", "-5"], "steady_state.load"),
    (["--load", "3000", "--slip-max", "1.5"], "--slip-max"),
])
def test_bad_input_fails_cleanly(args, message):
    res = cli(*SOIL_ARGS, "--radius", "0.4", "--width", "0.3", *args)
    assert res.returncode == 2
    assert message in res.stderr and "Traceback" not in res.stderr


def test_incomplete_soil_is_refused():
    res = cli("--c", "1000", "--radius", "0.4", "--width", "0.3", "--load", "3000")
    assert res.returncode == 2
    assert "soil incomplete" in res.stderr and "--k-phi" in res.stderr


def test_catalogue_soil():
    catalogue = pytest.importorskip("jaxterra.catalogue")
    if "dry_sand" not in catalogue.names():
        pytest.skip("catalogue has no dry_sand entry")
    # the entry publishes no K: the command passes --K on to the catalogue
    res = cli("--soil", "dry_sand", "--K", "0.01", "--radius", "0.4", "--width", "0.3",
              "--load", "2000", "--slip-steps", "3")
    assert res.returncode == 0, res.stderr
    rows = list(csv.DictReader(res.stdout.splitlines()))
    assert len(rows) == 3 and rows[0]["slip [-]"] == "-0.2"
    expect = performance_curve(catalogue.soil("dry_sand", K=0.01), RigidWheel(0.4, 0.3), 2000.0,
                               jnp.linspace(-0.2, 0.8, 3))
    np.testing.assert_allclose([float(r["sinkage [m]"]) for r in rows], np.asarray(expect.sinkage),
                               rtol=1e-4)
    # without K the catalogue's own message comes through
    res = cli("--soil", "dry_sand", "--radius", "0.4", "--width", "0.3", "--load", "2000")
    assert res.returncode == 2 and "K" in res.stderr and "Traceback" not in res.stderr
