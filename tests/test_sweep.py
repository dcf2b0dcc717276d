"""Sweeps: distributions, sampling, configs, statistics, storage and sensitivities.

The machinery is tested against a cheap stand-in model defined here; the physics model
(:class:`jaxterra.sweep.Mobility`) is checked against direct :func:`jaxterra.steady_state` calls
in ``test_sweep_mobility.py``.
"""

import json
import math
from typing import NamedTuple

import jax

jax.config.update("jax_enable_x64", True)

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import scipy.stats as st  # noqa: E402

import jaxterra  # noqa: E402
from jaxterra import status  # noqa: E402
from jaxterra import sweep as sw  # noqa: E402


def stand_in(x):
    """A cheap smooth model of two inputs, a vector output, a boolean and a status."""
    a, b = x["a"], x["b"]
    return {
        "y": a**2 + jnp.sin(b),
        "v": jnp.stack([a * b, jnp.exp(0.1 * a)]),
        "flag": a > b,
        "status": jnp.where(a > 1.8, status.INVALID, status.CONVERGED).astype(jnp.int32),
    }


def make_spec(n=200, chunk=64, seed=3, corr=0.6):
    samples = sw.SampleSpec(
        {"a": sw.Normal(1.0, 0.5), "b": sw.Uniform(-1.0, 2.0), "c0": sw.Fixed(2.0),
         "d": sw.TruncatedNormal(0.5, 1.0, 0.0, 1.5), "e": sw.LogNormal(-1.0, 0.3)},
        correlated=("a", "b"), correlation=[[1.0, corr], [corr, 1.0]])
    return sw.SweepSpec(samples, model=stand_in, n_samples=n, chunk_size=chunk, seed=seed)


# ------------------------------------------------------------------ distributions
@pytest.mark.parametrize("dist, ref", [
    (sw.Normal(2.0, 0.5), st.norm(2.0, 0.5)),
    (sw.LogNormal(0.3, 0.4), st.lognorm(s=0.4, scale=math.exp(0.3))),
    (sw.Uniform(-1.0, 3.0), st.uniform(-1.0, 4.0)),
    (sw.TruncatedNormal(1.0, 2.0, 0.0, 2.5), st.truncnorm(-0.5, 0.75, loc=1.0, scale=2.0)),
    # far tail: a = 4 sd above the mean (float32 ndtri would fail without the reflection)
    (sw.TruncatedNormal(0.0, 1.0, 4.0, 6.0), st.truncnorm(4.0, 6.0)),
])
def test_transform_is_inverse_cdf_of_scipy_distribution(dist, ref):
    z = np.linspace(-3, 3, 13)
    # x = F^-1(Phi(z)): the quantile function of the marginal at the normal's probabilities
    np.testing.assert_allclose(np.asarray(dist.transform(jnp.asarray(z))),
                               ref.ppf(st.norm.cdf(z)), rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(float(dist.expected_value()), ref.mean(), rtol=1e-9)


def test_truncated_normal_stays_in_bounds_in_float32():
    f = np.float32
    d = sw.TruncatedNormal(f(0.0), f(1.0), f(3.0), f(3.5))
    x = np.asarray(d.transform(jnp.linspace(-6, 6, 101, dtype=jnp.float32)))
    assert x.dtype == np.float32 and np.all((x >= 3.0) & (x <= 3.5)) and np.all(np.diff(x) >= 0)


def test_truncated_normal_gradients_finite_with_infinite_bound():
    # one-sided truncation (c >= 0): the derivatives must not pick up inf * 0 = nan
    def x(mean, std, low):
        return sw.TruncatedNormal(mean, std, low, math.inf).transform(jnp.asarray(0.3))

    g = jax.grad(x, argnums=(0, 1, 2))(1000.0, 400.0, 0.0)
    assert all(np.isfinite(v) for v in g)
    h = 1e-3
    fd = [(x(1000.0 + h, 400.0, 0.0) - x(1000.0 - h, 400.0, 0.0)) / (2 * h),
          (x(1000.0, 400.0 + h, 0.0) - x(1000.0, 400.0 - h, 0.0)) / (2 * h),
          (x(1000.0, 400.0, h) - x(1000.0, 400.0, -h)) / (2 * h)]
    np.testing.assert_allclose(g, fd, rtol=1e-6, atol=1e-9)


def test_distribution_validation_messages():
    with pytest.raises(ValueError, match=r"Normal.std = -1.0 is outside the valid range"):
        sw.Normal(0.0, -1.0)
    with pytest.raises(ValueError, match="Uniform.high"):
        sw.Uniform(1.0, 1.0)
    with pytest.raises(ValueError, match="TruncatedNormal.std"):
        sw.TruncatedNormal(0.0, 0.0)


def test_lognormal_from_mean_std():
    d = sw.LogNormal.from_mean_std(5.0, 2.0)
    ref = st.lognorm(s=float(d.sigma), scale=math.exp(float(d.mu)))
    np.testing.assert_allclose([ref.mean(), ref.std()], [5.0, 2.0], rtol=1e-12)


# ------------------------------------------------------------------ sampling
@pytest.fixture(scope="module")
def big_sample():
    spec = make_spec(n=40000, chunk=40000)
    return spec.samples.sample(spec.seed, np.arange(spec.n_samples))


def test_marginals_and_correlation(big_sample):
    s = big_sample
    # marginal moments within ~5 standard errors (n = 40000)
    assert abs(s["a"].mean() - 1.0) < 5 * 0.5 / 200
    assert abs(s["a"].std() - 0.5) < 0.01
    assert s["b"].min() >= -1.0 and s["b"].max() <= 2.0
    assert st.kstest(s["b"], st.uniform(-1, 3).cdf).pvalue > 1e-3
    assert st.kstest(s["d"], st.truncnorm(-0.5, 1.0, loc=0.5, scale=1.0).cdf).pvalue > 1e-3
    assert np.all(s["c0"] == 2.0)
    # Gaussian copula: the latent normals of a and b have correlation 0.6; a is normal, b is
    # uniform, so Spearman's rho = 6/pi asin(0.6/2) (a property of any Gaussian copula)
    rho = st.spearmanr(s["a"], s["b"]).statistic
    assert abs(rho - 6 / math.pi * math.asin(0.3)) < 0.015
    # uncorrelated pairs
    assert abs(np.corrcoef(s["a"], s["d"])[0, 1]) < 0.02


def test_sample_k_depends_only_on_seed_and_k():
    spec = make_spec()
    idx = np.array([0, 5, 17, 199])
    one = spec.samples.sample(spec.seed, idx)
    full = spec.samples.sample(spec.seed, np.arange(200))
    for k in one:
        np.testing.assert_array_equal(one[k], full[k][idx])
    other = spec.samples.sample(spec.seed + 1, idx)
    assert not np.allclose(other["a"], one["a"])


def test_results_independent_of_chunk_size():
    a = sw.run_sweep(make_spec(n=150, chunk=150), progress=False)
    b = sw.run_sweep(make_spec(n=150, chunk=32), progress=False)
    c = sw.run_sweep(make_spec(n=150, chunk=7), progress=False)
    assert len(a) == len(b) == len(c) == 150
    for k in a.columns:
        np.testing.assert_allclose(b[k], a[k], rtol=1e-13, atol=0)
        np.testing.assert_allclose(c[k], a[k], rtol=1e-13, atol=0)
    np.testing.assert_array_equal(a["index"], np.arange(150))
    # the model's outputs are the stand-in applied to the recorded inputs
    np.testing.assert_allclose(a["y"], a["a"] ** 2 + np.sin(a["b"]), rtol=1e-12)
    assert a["v"].shape == (150, 2) and a["flag"].dtype == bool


def test_small_sweeps_compile_fast_and_agree_with_the_optimised_code(monkeypatch):
    from jaxterra.sweep import run as run_module
    from jaxterra.sweep import spec as spec_module

    spec = make_spec(n=40, chunk=40)
    assert spec.n_samples <= run_module.FAST_COMPILE_SAMPLES
    fast = sw.run_sweep(spec, progress=False)
    monkeypatch.setattr(run_module, "FAST_COMPILE_SAMPLES", 0)
    optimised = sw.run_sweep(spec, progress=False)
    flags = {k[-1] for k in spec_module._CACHE if k[0] == "chunk"}
    assert {True, False} <= flags  # one chunk function of each kind was built
    for k in fast.columns:  # the same draws and outputs, to rounding
        np.testing.assert_allclose(fast[k], optimised[k], rtol=1e-12, atol=1e-300)


def test_bad_correlation_refused():
    with pytest.raises(ValueError, match="positive definite"):
        sw.SampleSpec({"a": sw.Normal(0, 1), "b": sw.Normal(0, 1), "c": sw.Normal(0, 1)},
                      ("a", "b", "c"), [[1, 0.9, -0.9], [0.9, 1, 0.9], [-0.9, 0.9, 1]])
    with pytest.raises(ValueError, match="is fixed"):
        sw.SampleSpec({"a": sw.Normal(0, 1), "b": 3.0}, ("a", "b"), [[1, 0.5], [0.5, 1]])
    with pytest.raises(ValueError, match="not a sampled variable"):
        sw.SampleSpec({"a": sw.Normal(0, 1)}, ("a", "zz"), [[1, 0.5], [0.5, 1]])


# ------------------------------------------------------------------ statistics
def test_wilson_interval_matches_scipy():
    for k, n in [(0, 20), (3, 20), (20, 20), (481, 1000)]:
        p, lo, hi = sw.wilson_interval(k, n, 0.9)
        ci = st.binomtest(k, n).proportion_ci(confidence_level=0.9, method="wilson")
        assert p == k / n
        np.testing.assert_allclose([lo, hi], [ci.low, ci.high], rtol=1e-12, atol=1e-15)


def test_mean_interval_matches_t_free_clt():
    x = np.random.default_rng(0).normal(3.0, 2.0, size=500)
    m, lo, hi = sw.mean_interval(x, 0.95)
    half = st.norm.ppf(0.975) * x.std(ddof=1) / math.sqrt(x.size)
    np.testing.assert_allclose([m, lo, hi], [x.mean(), x.mean() - half, x.mean() + half])


def test_summary_excludes_unconverged_and_counts_status():
    r = sw.run_sweep(make_spec(n=300, chunk=150), progress=False)
    s = r.summary()
    ok = r["status"] == status.CONVERGED
    assert 0 < (~ok).sum() and s["n_used"] == ok.sum()
    assert s["status"] == {"converged": int(ok.sum()), "invalid input": int((~ok).sum())}
    np.testing.assert_allclose(s["metrics"]["y"]["mean"], r["y"][ok].mean())
    np.testing.assert_allclose(s["metrics"]["v[1]"]["mean"], r["v"][ok, 1].mean())
    assert s["metrics"]["flag"]["k"] == int(r["flag"][ok].sum())


# ------------------------------------------------------------------ storage and resumption
def test_disk_roundtrip_and_documented_format(tmp_path):
    spec = make_spec(n=80, chunk=32)
    r = sw.run_sweep(spec, str(tmp_path), progress=False)
    m = json.loads((tmp_path / "manifest.json").read_text())
    assert m["format"] == "jaxterra.sweep" and m["n_chunks"] == 3
    assert m["columns"]["v"]["shape"] == [2] and m["columns"]["a"]["role"] == "input"
    # readable with plain NumPy, chunk by chunk, as the format documents
    parts = [np.load(tmp_path / "chunks" / f"chunk_{c:08d}.npz") for c in range(3)]
    np.testing.assert_array_equal(np.concatenate([p["y"] for p in parts]), r["y"])
    assert [len(p["index"]) for p in parts] == [32, 32, 16]
    mem = sw.run_sweep(spec, progress=False)
    for k in mem.columns:
        np.testing.assert_array_equal(mem[k], r[k])


def test_interrupted_sweep_resumes_identically(tmp_path):
    spec = make_spec(n=180, chunk=32)

    class Stop(Exception):
        pass

    def stop_after_two(info):
        if info["chunk"] == 2:
            raise Stop

    with pytest.raises(Stop):
        sw.run_sweep(spec, str(tmp_path), progress=False, on_chunk=stop_after_two)
    assert len(list((tmp_path / "chunks").glob("chunk_*.npz"))) == 3
    with pytest.raises(ValueError, match="chunks are missing"):
        sw.load_results(str(tmp_path))
    (tmp_path / "chunks" / ".chunk_00000005.npz.x.tmp").write_bytes(b"partial")  # killed write
    seen = []
    r = sw.run_sweep(spec, str(tmp_path), progress=False, on_chunk=lambda i: seen.append(i))
    assert [i["chunk"] for i in seen] == [3, 4, 5]  # only the missing chunks ran
    assert not list((tmp_path / "chunks").glob(".*.tmp"))
    one = sw.run_sweep(spec, progress=False)
    for k in one.columns:
        np.testing.assert_array_equal(r[k], one[k])


def test_different_sweep_in_same_directory_refused(tmp_path):
    sw.run_sweep(make_spec(n=50, chunk=32), str(tmp_path), progress=False)
    with pytest.raises(ValueError, match="different sweep"):
        sw.run_sweep(make_spec(n=50, chunk=32, seed=9), str(tmp_path), progress=False)
    r = sw.run_sweep(make_spec(n=50, chunk=32, seed=9), str(tmp_path), progress=False,
                     overwrite=True)
    assert r.manifest["seed"] == 9


def test_processes_split_chunks_and_match_single_process(tmp_path):
    spec = make_spec(n=170, chunk=32)
    out = str(tmp_path)
    seen = {0: [], 1: []}
    # process 1 alone writes its chunks; process 0 then writes its own and loads everything
    with pytest.raises(TimeoutError):
        sw.run_sweep(spec, out, progress=False, process_index=1, process_count=2,
                     wait_timeout=0.0, on_chunk=lambda i: seen[1].append(i["chunk"]))
    r = sw.run_sweep(spec, out, progress=False, process_index=0, process_count=2,
                     on_chunk=lambda i: seen[0].append(i["chunk"]))
    assert seen == {0: [0, 2, 4], 1: [1, 3, 5]}
    one = sw.run_sweep(spec, progress=False)
    for k in one.columns:
        np.testing.assert_array_equal(r[k], one[k])


def test_progress_on_stderr(capsys):
    sw.run_sweep(make_spec(n=64, chunk=32), progress=True)
    err = capsys.readouterr().err
    assert "sweep: 64 samples in 2 chunks" in err and "64/64 samples" in err


# ------------------------------------------------------------------ sensitivities
def test_sensitivities_match_finite_differences_of_sample_means():
    spec = make_spec(n=400, chunk=150)
    sens = sw.sensitivities(spec)
    assert set(sens.gradient) == {"y", "v"} and "flag" in sens.not_differentiable

    def means(variables):
        s = spec.replace(samples=sw.SampleSpec(variables, spec.samples.correlated,
                                               spec.samples.correlation))
        r = sw.run_sweep(s, progress=False)
        ok = r["status"] == 0  # the converged mask is held fixed, as sensitivities documents
        return r["y"], r["v"], ok

    y0, v0, ok0 = means(spec.samples.variables)
    np.testing.assert_allclose(sens.mean["y"], y0[ok0].mean(), rtol=1e-12)
    checked = 0
    for var, d in spec.samples.variables.items():
        for p, val in d.params().items():
            h = 1e-6 * max(1.0, abs(float(val)))
            vals = []
            for sign in (1, -1):
                kw = {q: float(w) for q, w in d.params().items()}
                kw[p] = float(val) + sign * h
                vs = dict(spec.samples.variables)
                vs[var] = type(d)(**kw)
                y, v, _ = means(vs)  # common random numbers: same seed, same latent z
                vals.append((y[ok0].mean(), v[ok0].mean(axis=0)))
            fd_y = (vals[0][0] - vals[1][0]) / (2 * h)
            fd_v = (vals[0][1] - vals[1][1]) / (2 * h)
            np.testing.assert_allclose(sens.gradient["y"][var][p], fd_y, rtol=1e-6, atol=1e-8)
            np.testing.assert_allclose(sens.gradient["v"][var][p], fd_v, rtol=1e-6, atol=1e-8)
            checked += 1
    assert checked == 11
    # a and b drive y; the others do not
    assert abs(sens.gradient["y"]["a"]["mean"]) > 0.5
    assert sens.gradient["y"]["e"]["mu"] == 0.0


def test_public_surface():
    assert jaxterra.sweep is sw
    assert jaxterra.run_sweep is sw.run_sweep and jaxterra.SweepSpec is sw.SweepSpec


def test_sensitivity_scale():
    s = sw.Sensitivities(mean={}, gradient={}, n_used=0, not_differentiable={},
                         parameters={"K": {"mu": -3.7, "sigma": 0.2},
                                     "c": {"mean": -2.0, "high": math.inf}},
                         kinds={"K": "lognormal", "c": "truncated_normal"})
    # d/dmu of a log-normal already is per relative change of its median exp(mu)
    assert s.scale("K", "mu") == 1.0 and s.scale("K", "sigma") == 0.2
    assert s.scale("c", "mean") == 2.0 and s.scale("c", "high") == 0.0


def test_no_recompile_for_new_seed_or_distribution_parameters():
    traces = []

    def counting(x):
        traces.append(1)  # runs only while JAX traces the model
        return {"y": x["a"] * x["b"]}

    def spec(seed, mean):
        return sw.SweepSpec(sw.SampleSpec({"a": sw.Normal(mean, 1.0), "b": sw.Uniform(0.0, 1.0)}),
                            model=counting, n_samples=40, chunk_size=16, seed=seed)

    r1 = sw.run_sweep(spec(0, 1.0), progress=False)
    n = len(traces)
    r2 = sw.run_sweep(spec(1, 1.0), progress=False)
    r3 = sw.run_sweep(spec(1, 2.0), progress=False)
    assert len(traces) == n  # seed and parameters are arguments of one compiled program
    assert not np.allclose(r1["a"], r2["a"])
    np.testing.assert_allclose(r3["a"], r2["a"] + 1.0, rtol=1e-12)  # same latent normals


# ------------------------------------------------------------------ soil laws in sweeps
from _laws import Stiffening  # noqa: E402  (the tests' own law)

TEMPLATE = jaxterra.Soil(c=800.0, phi=0.5, k_c=990.0, k_phi=1.5e6, n=1.1, K=0.025,
                         k_c_reece=0.3, pressure_sinkage=Stiffening(m=0.25),
                         shear=jaxterra.laws.WongHump(residual_ratio=0.7))
Z, B = 0.05, 0.3


class _Op(NamedTuple):
    drawbar_pull: object
    sinkage: object
    tractive_efficiency: object
    torque: object
    status: object


def _law_probe(soil, gear, load, slip, **_):
    """Stands in for jaxterra.steady_state: reports what the soil's laws give, so a sweep's
    outputs show the soil each sample ran on."""
    p = soil.pressure_sinkage(soil, gear.width, Z, slip)
    return _Op(drawbar_pull=p * load, sinkage=soil.k_c_reece + 0.0 * p,  # DP / W = p
               tractive_efficiency=soil.shear.residual_ratio + 0.0 * p, torque=soil.c + 0.0 * p,
               status=jnp.int32(status.CONVERGED))


def _law_spec(seed=0, template=TEMPLATE):
    model = sw.Mobility(soil=template, slips=(0.2,),
                        metrics=("drawbar_pull_coefficient", "sinkage", "tractive_efficiency",
                                 "torque"))
    samples = sw.SampleSpec({
        "c": sw.Normal(500.0, 500.0),                       # some draws < 0: INVALID
        "pressure_sinkage.m": sw.Uniform(-0.5, 2.0),        # the law's own parameter
        "shear.residual_ratio": sw.Uniform(0.5, 1.2),       # > 1 is outside WongHump's domain
        "radius": sw.Fixed(0.5), "width": sw.Fixed(B), "load": sw.Fixed(1e6)})
    return sw.SweepSpec(samples, model=model, n_samples=64, chunk_size=32, seed=seed)


@pytest.fixture
def probe_physics(monkeypatch):
    """Mobility on the stand-in physics; compiled chunk functions of it are dropped after."""
    from jaxterra.sweep import spec as spec_module

    before = set(spec_module._CACHE)
    monkeypatch.setattr(jaxterra.steady, "steady_state", _law_probe)
    yield
    for k in set(spec_module._CACHE) - before:
        del spec_module._CACHE[k]


def test_sampled_law_parameters_reach_the_soil_the_model_sees(probe_physics):
    r = sw.run_sweep(_law_spec(), progress=False)
    c, m, kr = r["c"], r["pressure_sinkage.m"], r["shear.residual_ratio"]
    valid = (c >= 0) & (kr <= 1.0)
    assert 0 < valid.sum() < len(valid) and (m < 0).any()  # both kinds; m changes sign
    # invalid-domain masking: the soil field and the law's own domain
    np.testing.assert_array_equal(r["status"], np.where(valid, status.CONVERGED,
                                                        status.INVALID))
    # valid samples: the sampled law parameter and soil field reach the soil's law objects,
    # the fields not sampled come from the template (k_c_reece = 0.3)
    p = np.asarray(jaxterra.laws.bekker(Z, B, 990.0, 1.5e6, 1.1))
    np.testing.assert_allclose(r["drawbar_pull_coefficient"][valid, 0],
                               (p * (1.0 + m * Z / B))[valid], rtol=1e-12)
    np.testing.assert_allclose(r["tractive_efficiency"][valid, 0], kr[valid], rtol=1e-12)
    np.testing.assert_allclose(r["torque"][valid, 0], c[valid], rtol=1e-12)
    np.testing.assert_allclose(r["sinkage"][:, 0], 0.3)
    # invalid samples run on the template's values (finite placeholders)
    np.testing.assert_allclose(r["tractive_efficiency"][~valid, 0], 0.7)


def test_law_parameters_in_mobility_inputs_and_soil():
    mob = sw.Mobility(soil=TEMPLATE)
    assert ("pressure_sinkage.m" in mob.input_names and "shear.residual_ratio" in mob.input_names)
    assert sw.Mobility().input_names == tuple(n for n in mob.input_names if "." not in n)
    assert "c" not in mob.required_inputs and "c" in sw.Mobility().required_inputs
    soil = mob.make_soil({"c": 100.0, "pressure_sinkage.m": 1.5})
    assert isinstance(soil.pressure_sinkage, Stiffening) and soil.pressure_sinkage.m == 1.5
    assert soil.c == 100.0 and soil.k_c_reece == 0.3 and soil.shear.residual_ratio == 0.7
    # the template is static: hashable, equal templates are one model, another is not
    assert hash(mob) == hash(sw.Mobility(soil=TEMPLATE)) and mob == sw.Mobility(soil=TEMPLATE)
    other = sw.Mobility(soil=TEMPLATE.replace(pressure_sinkage=Stiffening(m=0.3)))
    assert other != mob
    assert _law_spec(template=other.soil).fingerprint() != _law_spec().fingerprint()
    assert "soil=" not in repr(sw.Mobility())  # plain sweeps keep their fingerprint
    with pytest.raises(ValueError, match="not a jaxterra.Soil"):
        sw.Mobility(soil={"c": 1.0})
    with pytest.raises(ValueError, match="scalar"):
        sw.Mobility(soil=TEMPLATE.replace(c=np.array([1.0, 2.0])))
    with pytest.raises(ValueError, match=r"\['pressure_sinkage.q'\] are not inputs"):
        sw.SweepSpec(sw.SampleSpec({"pressure_sinkage.q": sw.Fixed(1.0), "radius": sw.Fixed(0.5),
                                    "width": sw.Fixed(0.3), "load": sw.Fixed(1.0)}),
                     model=mob)


def test_config_with_a_template_soil_names_law_parameters():
    cfg = {"n_samples": 10, "soil": {"c": 900.0, "pressure_sinkage.m": {
        "dist": "uniform", "low": 0.0, "high": 1.0}},
        "gear": {"type": "rigid_wheel", "radius": 0.5, "width": 0.3}, "load": 2000.0}
    spec = sw.spec_from_config(cfg, soil=TEMPLATE)
    assert spec.model.soil == TEMPLATE and "pressure_sinkage.m" in spec.samples.variables
    assert sw.SweepSpec.from_config(cfg, soil=TEMPLATE) == spec
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['pressure_sinkage.m'\]"):
        sw.spec_from_config(cfg)  # a plain soil's laws have no parameters
    with pytest.raises(ValueError, match=r"missing parameter\(s\) \['phi'"):
        sw.spec_from_config(dict(cfg, soil={"c": 900.0}))  # without a template, required
    bad = dict(cfg, soil={"pressure_sinkage.q": 1.0})
    with pytest.raises(ValueError, match=r"unknown parameter\(s\) \['pressure_sinkage.q'\]"):
        sw.spec_from_config(bad, soil=TEMPLATE)
    bad = dict(cfg, soil={"shear.residual_ratio": 1.5})
    with pytest.raises(ValueError, match="soil.shear.residual_ratio: the value 1.5"):
        sw.spec_from_config(bad, soil=TEMPLATE)


def test_law_sweep_does_not_recompile_for_a_new_seed(probe_physics):
    from jaxterra.sweep import spec as spec_module

    r0 = sw.run_sweep(_law_spec(seed=0), progress=False)
    n = len(spec_module._CACHE)
    fn = next(v for k, v in spec_module._CACHE.items()
              if k[0] == "chunk" and k[4] == _law_spec().model)
    size = fn._cache_size()
    r1 = sw.run_sweep(_law_spec(seed=1), progress=False)
    assert len(spec_module._CACHE) == n and fn._cache_size() == size
    assert not np.allclose(r0["pressure_sinkage.m"], r1["pressure_sinkage.m"])
