"""The mobility metrics of a sweep against direct :func:`jaxterra.steady_state` calls.

The reference side calls ``steady_state`` on whole arrays of soils (broadcasting, no vmap) and
computes the slope criterion, the required slip and the speed made good with NumPy, following
the definitions in :mod:`jaxterra.sweep.mobility`.
"""

import math

import jax

jax.config.update("jax_enable_x64", True)

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import jaxterra as jt  # noqa: E402
from jaxterra import status  # noqa: E402
from jaxterra import sweep as sw  # noqa: E402

GRID = [0.05, 0.15, 0.3, 0.5, 0.7]
CONFIG = {
    "n_samples": 24, "chunk_size": 24, "seed": 5,
    "soil": {"c": {"dist": "normal", "mean": 1500.0, "std": 1500.0},  # some draws < 0
             "phi": {"dist": "uniform", "low": 0.35, "high": 0.55},
             "k_c": 990.0,
             "k_phi": {"dist": "lognormal", "mu": 14.2, "sigma": 0.3},
             "n": {"dist": "truncated_normal", "mean": 1.0, "std": 0.1, "low": 0.7, "high": 1.3},
             "K": 0.025},
    "correlation": {"names": ["c", "phi"], "matrix": [[1.0, -0.5], [-0.5, 1.0]]},
    "gear": {"type": "rigid_wheel", "radius": 0.5, "width": {"dist": "uniform", "low": 0.25,
                                                              "high": 0.35}},
    "load": {"dist": "uniform", "low": 2000.0, "high": 3000.0},
    "slope": {"dist": "uniform", "low": 0.0, "high": 0.3},
    "slips": [0.1, 0.3], "peak_slips": GRID, "speed": 2.0,
    "metrics": ["drawbar_pull_coefficient", "sinkage", "tractive_efficiency",
                "peak_drawbar_pull_coefficient", "go", "required_slip", "speed_made_good"],
}


@pytest.fixture(scope="module")
def result():
    return sw.run_sweep(sw.spec_from_config(CONFIG), progress=False)


def _reference(r, rows):
    soil = jt.Soil(c=np.where(rows, r["c"], 1e3), phi=r["phi"], k_c=r["k_c"], k_phi=r["k_phi"],
                   n=r["n"], K=r["K"])
    wheel = jt.RigidWheel(radius=r["radius"], width=r["width"])
    normal = r["load"] * np.cos(r["slope"])
    ops = [jt.steady_state(soil, wheel, normal, s) for s in CONFIG["slips"] + GRID]
    return ops


def test_metrics_match_direct_steady_state(result):
    r = result.columns
    valid = r["c"] >= 0
    assert 0 < (~valid).sum() < len(valid)  # the test exercises both kinds of sample
    assert np.all(r["status"][~valid] == status.INVALID)
    assert np.all(r["status"][valid] == status.CONVERGED)
    ops = _reference(r, valid)
    W = r["load"]
    ns = len(CONFIG["slips"])
    for j in range(ns):
        op = ops[j]
        np.testing.assert_allclose(r["drawbar_pull_coefficient"][valid, j],
                                   (op.drawbar_pull / W)[valid], rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(r["sinkage"][valid, j], op.sinkage[valid], rtol=1e-9)
        np.testing.assert_allclose(r["tractive_efficiency"][valid, j],
                                   op.tractive_efficiency[valid], rtol=1e-9, atol=1e-12)
    dpw = np.stack([np.asarray(op.drawbar_pull) / W for op in ops[ns:]], axis=1)
    peak = dpw.max(axis=1)
    need = np.sin(r["slope"])
    go = peak > need
    np.testing.assert_allclose(r["peak_drawbar_pull_coefficient"][valid], peak[valid], rtol=1e-9)
    np.testing.assert_array_equal(r["go"][valid], go[valid])
    assert 0 < go[valid].sum() < valid.sum()  # both go and no-go occur
    for k in np.flatnonzero(valid):
        if not go[k]:
            assert r["required_slip"][k] == 1.0 and r["speed_made_good"][k] == 0.0
            continue
        j = int(np.argmax(dpw[k] > need[k]))
        if j == 0:
            istar = GRID[0]
        else:  # linear interpolation of DP/W - sin(alpha) between grid points j-1 and j
            f0, f1 = dpw[k, j - 1] - need[k], dpw[k, j] - need[k]
            istar = GRID[j - 1] + (GRID[j] - GRID[j - 1]) * (-f0) / (f1 - f0)
        np.testing.assert_allclose(r["required_slip"][k], istar, rtol=1e-9)
        np.testing.assert_allclose(r["speed_made_good"][k], 2.0 * (1 - istar), rtol=1e-9)


def test_physics_sensitivities_match_finite_differences(result):
    # the sweep of the module fixture: its compiled forward pass is reused for the differences
    cfg = CONFIG
    spec = sw.spec_from_config(cfg)
    sens = sw.sensitivities(spec, variables=["c", "phi", "k_phi", "load", "width"])
    assert set(sens.gradient["sinkage"]) == {"c", "phi", "k_phi", "load", "width"}
    used = result["status"] == status.CONVERGED
    assert sens.n_used == used.sum() and "speed_made_good" in sens.not_differentiable

    def means(change=()):
        """Sample means of a plain forward sweep at perturbed distribution parameters, with
        common random numbers (same seed: same latent normals)."""
        vs = dict(spec.samples.variables)
        for (var, p), val in change:
            kw = {q: float(w) for q, w in vs[var].params().items()}
            kw[p] = val
            vs[var] = type(vs[var])(**kw)
        samples = sw.SampleSpec(vs, spec.samples.correlated, spec.samples.correlation)
        r = sw.run_sweep(spec.replace(samples=samples), progress=False).columns
        ok = r["status"] == status.CONVERGED
        assert np.array_equal(ok, used)  # no sample crossed the valid-domain boundary
        # the smoothed go of the definition, from the peak DP/W and the slope
        smooth_go = 1.0 / (1.0 + np.exp(-(r["peak_drawbar_pull_coefficient"]
                                          - np.sin(r["slope"])) / 0.01))
        return {"drawbar_pull_coefficient": r["drawbar_pull_coefficient"][ok].mean(axis=0),
                "sinkage": r["sinkage"][ok].mean(axis=0),
                "tractive_efficiency": r["tractive_efficiency"][ok].mean(axis=0),
                "peak_drawbar_pull_coefficient": r["peak_drawbar_pull_coefficient"][ok].mean(),
                "go": smooth_go[ok].mean()}

    base = means()
    for m in base:
        np.testing.assert_allclose(sens.mean[m], base[m], rtol=1e-10)
    for var, p, h in [("c", "mean", 0.1), ("c", "std", 0.1), ("phi", "low", 1e-6),
                      ("k_phi", "mu", 1e-6), ("k_phi", "sigma", 1e-6), ("load", "high", 0.05),
                      ("width", "low", 1e-7)]:
        val = spec.samples.variables[var].params()[p]
        up, dn = means([((var, p), val + h)]), means([((var, p), val - h)])
        for m in base:
            fd = (up[m] - dn[m]) / (2 * h)
            np.testing.assert_allclose(sens.gradient[m][var][p], fd, rtol=2e-4,
                                       atol=1e-9 * (1 + abs(float(np.max(fd)))))
    # stronger friction gives more pull; a heavier load sinks deeper
    assert np.all(sens.gradient["drawbar_pull_coefficient"]["phi"]["low"] > 0)
    assert np.all(sens.gradient["sinkage"]["load"]["high"] > 0)


def test_figures(result):
    from matplotlib.figure import Figure

    from jaxterra.plot import sweep as psweep

    fig = psweep.go_probability_map(result, bins=(3, 2), min_count=1)
    assert isinstance(fig, Figure)
    mesh = fig.axes[0].collections[0]
    p = np.asarray(mesh.get_array())
    # every binned probability is a fraction of go samples
    assert np.all((p[np.isfinite(p)] >= 0) & (p[np.isfinite(p)] <= 1))
    assert fig.axes[0].get_ylabel().startswith("k_phi")  # the first sampled strength parameter
    fig = psweep.histograms(result, ["drawbar_pull_coefficient", "go"])
    assert len(fig.axes) == 3  # two slips and the go/no-go bars
    sens = sw.Sensitivities(mean={"m": np.array(1.0)},
                            gradient={"m": {"c": {"low": np.array(2.0), "high": np.array(1.0),
                                                 "mean": np.array(0.0)}}},
                            n_used=3, not_differentiable={},
                            parameters={"c": {"low": 5.0, "high": math.inf, "mean": 1.0}})
    fig = psweep.sensitivity_bars(sens)
    bars = fig.axes[0].patches
    # 2.0 x parameter value 5.0; the infinite bound and the zero gradient are left out
    assert len(bars) == 1 and bars[0].get_width() == 10.0


def test_track_sweep_matches_track_steady_state():
    from jaxterra.track import Track, track_steady_state

    cfg = {"n_samples": 8, "chunk_size": 8, "seed": 1,
           "soil": {"c": {"dist": "uniform", "low": 500.0, "high": 1500.0}, "phi": 0.45,
                    "k_c": 990.0, "k_phi": 1.5e6, "n": 1.1, "K": 0.025},
           "gear": {"type": "track", "length": 3.0, "width": 0.4},
           "load": {"dist": "uniform", "low": 40000.0, "high": 60000.0}, "slope": 0.2,
           "slips": [0.1, 0.3], "metrics": ["drawbar_pull_coefficient", "sinkage"]}
    r = sw.run_sweep(sw.spec_from_config(cfg), progress=False).columns
    soil = jt.Soil(c=r["c"], phi=0.45, k_c=990.0, k_phi=1.5e6, n=1.1, K=0.025)
    for j, s in enumerate(cfg["slips"]):
        op = track_steady_state(soil, Track(3.0, 0.4), r["load"] * np.cos(0.2), s)
        np.testing.assert_allclose(r["drawbar_pull_coefficient"][:, j],
                                   op.drawbar_pull / r["load"], rtol=1e-9)
        np.testing.assert_allclose(r["sinkage"][:, j], op.sinkage, rtol=1e-9)


def test_template_soil_with_a_neutral_law_matches_the_plain_sweep(result):
    """A template soil carrying Ding's law, its n1 fixed at 0 (Bekker's law exactly) by dotted
    name: the same samples, statuses and metrics as the plain sweep (invalid samples run on
    the template's placeholder n1 = 0.3 and are not compared)."""
    template = jt.Soil(c=1e3, phi=0.45, k_c=990.0, k_phi=1.5e6, n=1.0, K=0.025,
                       pressure_sinkage=jt.laws.Ding(n1=0.3))
    cfg = dict(CONFIG, soil=dict(CONFIG["soil"], **{"pressure_sinkage.n1": 0.0}))
    spec = sw.spec_from_config(cfg, soil=template)
    assert spec.model.soil.pressure_sinkage == jt.laws.Ding(n1=0.3)
    r = sw.run_sweep(spec, progress=False)
    np.testing.assert_array_equal(r["pressure_sinkage.n1"], 0.0)
    np.testing.assert_array_equal(r["status"], result["status"])
    valid = result["status"] == status.CONVERGED
    assert 0 < valid.sum() < len(valid)
    for k in result.columns:
        np.testing.assert_allclose(r[k][valid], result[k][valid], rtol=1e-12, atol=1e-15,
                                   err_msg=k)
