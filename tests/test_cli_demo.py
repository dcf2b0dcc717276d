"""``jaxterra demo`` (the README's main job) end to end, run in process (:mod:`_cli`; the
process itself is tested by ``tests/test_cli_help.py``)."""

from __future__ import annotations

import json

import numpy as np
from _cli import run_cli

from jaxterra import cases


def demo(*args, cwd):
    return run_cli("demo", *args, cwd=cwd)


def test_demo_writes_figures_and_summary(tmp_path):
    res = demo("--out", "out", "--samples", "512", cwd=tmp_path)
    assert res.returncode == 0, res.stderr
    out = tmp_path / "out"
    for name in ("m113_dpw.png", "tire_yolo_loam.png", "fit_test1.png",
                 "sweep_go_probability.png"):
        data = (out / name).read_bytes()
        assert data[:4] == b"\x89PNG" and len(data) > 5000, name
    summary = json.loads((out / "summary.json").read_text())
    # progress is shown, stage by stage
    assert "[1/5]" in res.stderr and "[4/5]" in res.stderr
    # the M113 section carries the paper's conclusion and the same numbers as the library
    assert summary["m113"]["penetro_shear_predicts_less_drawbar_pull"] is True
    lines = cases.m113_summary()
    got = {(d["condition"], d["device"]): d["K_in"] for d in summary["m113"]["per_case"]}
    for d in lines:
        np.testing.assert_allclose(got[(d["condition"], d["device"])], d["K_in"], rtol=1e-6)
    # the flexible tire sinks less than the rigid wheel on the tilled soil
    z = summary["tire"]["sinkage_at_20pct_slip_m"]
    assert 0 < z["flexible"] < z["rigid"]
    # the fit reports values and standard errors for c, phi, K
    fit = summary["fit"]
    assert set(fit["values"]) == {"c", "phi", "K"}
    for name in fit["values"]:
        if fit["at_bound"][name]:  # reported as at bound, never as a number
            assert fit["values"][name] is None and fit["std_errors"][name] is None
        else:
            assert fit["values"][name] > 0 and fit["std_errors"][name] >= 0
    assert not all(fit["at_bound"].values())
    assert fit["r_squared"]["drawbar_pull"] > 0.5
    assert summary["sweep"]["summary"]


def test_demo_bad_input_exits_nonzero(tmp_path):
    res = demo("--out", "out", "--samples", "0", cwd=tmp_path)
    assert res.returncode == 2
    assert "--samples" in res.stderr and "Traceback" not in res.stderr
