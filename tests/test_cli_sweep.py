"""``jaxterra sweep CONFIG`` run in process (:mod:`_cli`): a tiny sweep, resumption, bad configs."""

import json
import re

import numpy as np
import pytest
from _cli import run_cli

import jaxterra.sweep as sw

TINY = {
    "n_samples": 12, "chunk_size": 6, "seed": 4,
    "soil": {"c": 1000.0, "phi": {"dist": "uniform", "low": 0.4, "high": 0.5}, "k_c": 990.0,
             "k_phi": {"dist": "lognormal", "mu": 14.2, "sigma": 0.2}, "n": 1.1, "K": 0.025},
    "gear": {"type": "rigid_wheel", "radius": 0.5, "width": 0.3},
    "load": 2500.0, "slope": {"dist": "uniform", "low": 0.0, "high": 0.3},
    "slips": [0.2], "peak_slips": [0.1, 0.4],
    "metrics": ["drawbar_pull_coefficient", "go"],
}


def cli(*args, cwd=None):
    return run_cli("sweep", *args, cwd=cwd)


def test_cli_runs_resumes_and_summarises(tmp_path):
    cfg = tmp_path / "tiny.json"
    cfg.write_text(json.dumps(TINY))
    out = tmp_path / "res"
    p = cli(str(cfg), "--out", str(out), "--plots")
    assert p.returncode == 0, p.stderr
    # stdout is a compact table (a header, one line per metric, the files); the full summary
    # is OUT/summary.json
    summary = json.loads((out / "summary.json").read_text())
    assert summary["n_samples"] == 12 and summary["status"] == {"converged": 12}
    lines = p.stdout.splitlines()
    assert lines[0].startswith("sweep: 12 samples, 12 converged")
    assert len(lines) == len(summary["metrics"]) + 3, p.stdout
    for key in summary["metrics"]:
        assert any(ln.split()[:1] == [key] for ln in lines), (key, p.stdout)
    assert "summary.json" in lines[-1] and "results.csv" in lines[-1]
    go = summary["metrics"]["go"]
    assert 0.0 <= go["ci_low"] <= go["probability"] <= go["ci_high"] <= 1.0
    assert "sweep: chunk 2/2" in p.stderr  # progress on stderr
    r = sw.load_results(str(out))
    np.testing.assert_allclose(summary["metrics"]["drawbar_pull_coefficient[i=0.2]"]["mean"],
                               r["drawbar_pull_coefficient"].mean(), rtol=1e-6)
    assert (out / "histograms.png").stat().st_size > 0 and (out / "go_probability.png").exists()
    # running again finds every chunk done and computes nothing
    p2 = cli(str(cfg), "--out", str(out), "--quiet", "--json")
    assert p2.returncode == 0 and json.loads(p2.stdout)["metrics"] == summary["metrics"]
    assert "sweep: chunk" not in p2.stderr


@pytest.mark.parametrize("change, message", [
    ({"soil": dict(TINY["soil"], phi={"dist": "weibull", "k": 2})},
     "soil.phi.dist = 'weibull' is not a known distribution"),
    ({"soil": dict(TINY["soil"], c={"dist": "normal", "mean": 1000.0, "std": -5.0})},
     r"soil.c.std = -5.0 is outside the valid range \[0, inf\)"),
    ({"slips": [0.2, 1.5]}, r"slips = 1.5 is outside the valid range \[-1, 1\]"),
])
def test_bad_config_refused_before_any_work(tmp_path, change, message):
    cfg = tmp_path / "bad.json"
    cfg.write_text(json.dumps(dict(TINY, **change)))
    p = cli(str(cfg), "--out", str(tmp_path / "res"))
    assert p.returncode == 2
    assert re.search(message, p.stderr), p.stderr
    assert not (tmp_path / "res").exists()  # nothing was started


def test_bad_configs_in_process_name_the_field():
    # the same checks through the config reader, for the remaining refusals
    base = json.loads(json.dumps(TINY))
    for change, message in [
        ({"unknown_key": 1}, "unknown config key"),
        ({"metrics": ["pull"]}, "metrics: 'pull' is not a known metric"),
        ({"chunk_size": 0}, "chunk_size = 0 must be an integer >= 1"),
        ({"soil": dict(base["soil"], phi=2.0)}, "soil.phi: the value 2.0 is outside the valid"),
        ({"soil": dict(base["soil"], c={"dist": "normal", "mean": 1.0})},
         r"soil.c: dist 'normal' needs key\(s\) \['std'\]"),
        ({"soil": {"c": 1.0}}, "soil: missing parameter"),
        ({"peak_slips": [0.4, 0.1]}, "must be ascending"),
        ({"load": -3.0}, "load: the value -3.0 is outside"),
        ({"gear": {"type": "hovercraft"}}, "gear.type = 'hovercraft' is not known"),
        ({"correlation": {"names": ["phi", "k_phi"], "matrix": [[1, 2], [2, 1]]}},
         "entries must lie in"),
        ({"soil": dict(base["soil"], K={"dist": "uniform", "low": 1.0, "high": 0.5})},
         "soil.K.high = 0.5 must be greater than soil.K.low = 1.0"),
    ]:
        with pytest.raises(ValueError, match=message):
            sw.spec_from_config(dict(base, **change))


def test_example_config_is_valid():
    spec = sw.spec_from_config(sw.example_config())
    assert spec.n_samples > 0 and "go" in spec.model.metrics


def test_invalid_json(tmp_path):
    cfg = tmp_path / "broken.json"
    cfg.write_text("{not json")
    p = cli(str(cfg))
    assert p.returncode == 2 and "not valid JSON" in p.stderr
