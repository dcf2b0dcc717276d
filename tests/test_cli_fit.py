"""The ``jaxterra fit`` subcommand, run in process (:mod:`_cli`)."""

import json

import numpy as np
import pytest

jax = pytest.importorskip("jax")

from _cli import run_cli  # noqa: E402


def _run(*args, cwd=None):
    return run_cli("fit", *args, cwd=cwd)


@pytest.fixture(scope="module")
def measured(tmp_path_factory):
    """A curve made by the engine itself from a known soil (the round trip the CLI must close)."""
    jax.config.update("jax_enable_x64", True)
    from jaxterra import catalogue, steady_state
    from jaxterra.gear import RigidWheel

    soil = catalogue.soil("dry_sand", K=0.02).replace(phi=0.55)
    slips = np.array([0.05, 0.15, 0.3, 0.45, 0.6])
    op = steady_state(soil, RigidWheel(radius=0.3, width=0.15), 1500.0, slips)
    d = tmp_path_factory.mktemp("cli")
    p = d / "curve.csv"
    rows = ["# measured with a 0.3 m x 0.15 m wheel", "slip,drawbar_pull,load"]
    rows += [f"{s},{float(v)!r},1500" for s, v in zip(slips, np.asarray(op.drawbar_pull))]
    p.write_text("\n".join(rows) + "\n")
    return p, soil


def test_fit_csv_recovers_phi_and_writes_json(measured, tmp_path):
    path, soil = measured
    out = tmp_path / "r.json"
    plot = tmp_path / "r.png"
    r = _run(str(path), "--wheel", "0.3", "0.15", "--start", "dry_sand", "--K", "0.02",
             "--free", "phi", "--json-out", str(out), "--plot", str(plot))
    assert r.returncode == 0, r.stderr
    assert "fit status: converged" in r.stdout and "phi" in r.stdout
    res = json.loads(out.read_text())
    assert res["parameters"]["phi"]["value"] == pytest.approx(0.55, rel=1e-4)
    assert res["r_squared_-"]["drawbar_pull"] > 0.9999
    assert plot.stat().st_size > 1000


def test_fit_with_its_defaults_reads_back_a_curve_table(tmp_path):
    # `jaxterra curve` writes a soil the default start is not (c, phi, K changed); `jaxterra
    # fit FILE --wheel R B`, nothing else, must find them again from that table as written
    # (headers with units, a status column, the load as vertical_force)
    truth = {"c": 8000.0, "phi_deg": 30.0, "K": 0.02}
    curve = run_cli(
        "curve", "--soil", "yolo_loam_dry_tilled",
        "--c", "8000", "--phi-deg", "30", "--K", "0.02", "--radius", "0.3", "--width", "0.15",
        "--load", "1500", "--slip-min", "0.05", "--slip-max", "0.6", "--slip-steps", "6",
        "--quiet", "--out", "curve.csv", cwd=tmp_path)
    assert curve.returncode == 0, curve.stderr
    r = _run("curve.csv", "--wheel", "0.3", "0.15", "--json-out", "fit.json", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert "Traceback" not in r.stderr and "fit status: converged" in r.stdout
    res = json.loads((tmp_path / "fit.json").read_text())
    p = res["parameters"]
    assert set(p) == {"c", "phi", "K"}  # the default free parameters
    assert p["c"]["value"] == pytest.approx(truth["c"], rel=1e-3)
    assert p["phi"]["deg"]["value"] == pytest.approx(truth["phi_deg"], rel=1e-4)
    assert p["K"]["value"] == pytest.approx(truth["K"], rel=1e-3)
    assert res["gear"]["radius_m"] == 0.3 and res["gear"]["width_m"] == 0.15


def test_malformed_csv_exits_non_zero_naming_line_and_column(tmp_path):
    p = tmp_path / "bad.csv"
    p.write_text("slip,drawbar_pull,load\n0.1,100,1500\n0.2,1O0,1500\n")
    r = _run(str(p), "--wheel", "0.3", "0.15")
    assert r.returncode == 2
    assert "line 3" in r.stderr and "column 'drawbar_pull'" in r.stderr and "bad.csv" in r.stderr
    assert "Traceback" not in r.stderr


def test_fit_bounds_priors_and_soil_type_in_process(measured, tmp_path, capsys):
    from jaxterra.cli import main

    path, soil = measured  # true phi 0.55 rad
    out = tmp_path / "b.json"
    base = ["fit", str(path), "--wheel", "0.3", "0.15", "--start", "dry_sand", "--K", "0.02",
            "--free", "phi", "--soil-type", "dry sand", "--json-out", str(out)]
    assert main(base + ["--bound", "phi=0.40,0.50"]) in (0, 1)
    phi = json.loads(out.read_text())["parameters"]["phi"]
    assert phi["at_bound"] and phi["value"] is None  # the truth lies beyond the bound: said so
    assert "at a bound" in capsys.readouterr().out
    # a prior weighs against the data's noise: on readings with a 2 % scatter it pulls the
    # estimate from the data's value toward its mean
    lines = path.read_text().splitlines()
    noisy = tmp_path / "noisy.csv"
    rows = [ln.split(",") for ln in lines[2:]]
    noisy.write_text("\n".join(lines[:2] + [
        f"{r[0]},{float(r[1]) * (1 + 0.02 * (-1) ** k)!r},{r[2]}" for k, r in enumerate(rows)])
        + "\n")
    noisy_base = [str(noisy) if a == str(path) else a for a in base]
    assert main(noisy_base) in (0, 1)
    free_phi = json.loads(out.read_text())["parameters"]["phi"]["value"]
    assert main(noisy_base + ["--prior", "phi=0.45,0.01"]) in (0, 1)
    phi = json.loads(out.read_text())["parameters"]["phi"]["value"]
    assert 0.45 < phi < free_phi - 4e-4, (phi, free_phi)  # pulled toward the prior's 0.45
    assert main(base + ["--bound", "c=0,1"]) == 2  # c is not fitted
    assert "--bound c: not a fitted parameter" in capsys.readouterr().err
