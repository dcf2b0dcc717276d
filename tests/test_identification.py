"""Identification honest about repeated trials: intervals from the scatter between trials
(coverage over 200 synthetic draws against the readings-as-independent intervals), the
cluster-robust covariance against an independent NumPy computation, Gaussian priors against
the closed-form linear-Gaussian posterior, starts on a bound, float32 uncertainty, and the
plausibility report."""

from __future__ import annotations

import dataclasses
import math

import jax.numpy as jnp
import numpy as np
import pytest

from jaxterra.fit import MeasuredTest, Prediction, fit_batch, fit_soil
from jaxterra.fit._uncertainty import t975

pytestmark = pytest.mark.usefixtures("x64")  # double precision (conftest)


SLIPS = np.array([0.05, 0.1, 0.2, 0.4, 0.7])
W = 1000.0
TRUTH = {"mu": 0.6, "ks": 0.12}


@dataclasses.dataclass(frozen=True)
class Curve:
    """A cheap traction model DP = W mu (1 - exp(-i / ks)) (the shape of Janosi-Hanamoto's
    thrust over slip), so 200 fits run in a second."""

    def __call__(self, p, test):
        dp = test.load * p["mu"] * (1.0 - jnp.exp(-test.slip / p["ks"]))
        return Prediction(dp, jnp.nan, jnp.nan)


@dataclasses.dataclass(frozen=True)
class Line:
    """A linear model DP/W = a + b i (closed-form checks)."""

    def __call__(self, p, test):
        return Prediction(test.load * (p["a"] + p["b"] * test.slip), jnp.nan, jnp.nan)


BOUNDS = {"mu": (0.0, None), "ks": (0.0, None)}


def _draws(n_draws=200, n_trials=16, between=0.08, within=0.005, seed=0):
    """Batched trials: trial g of draw d has mu_dg = mu exp(between z_dg) (a deviation shared
    by its readings) and reading noise of sd ``within`` in DP/W."""
    rng = np.random.default_rng(seed)
    f = 1.0 - np.exp(-SLIPS / TRUTH["ks"])
    tests = []
    for g in range(n_trials):
        mu = TRUTH["mu"] * np.exp(between * rng.standard_normal((n_draws, 1)))
        dp = W * (mu * f + within * rng.standard_normal((n_draws, SLIPS.size)))
        ones = np.ones(n_draws)  # per-draw residual scales of a batched test
        tests.append(MeasuredTest(slip=np.broadcast_to(SLIPS, dp.shape), drawbar_pull=dp,
                                  load=W, trial=g, sinkage_scale=ones, length_scale=ones))
    return tuple(tests)


@pytest.fixture(scope="module")
def coverage():
    tests = _draws()
    out = {}
    for method in ("trials", "readings"):
        res = fit_batch(tests, ("mu", "ks"), start={"mu": 0.5, "ks": 0.1}, model=Curve(),
                        bounds=BOUNDS, intervals=method, max_iter=30)
        lo, hi = np.asarray(res.ci_low), np.asarray(res.ci_high)
        truth = np.array([TRUTH["mu"], TRUTH["ks"]])
        out[method] = (np.mean((lo <= truth) & (truth <= hi), axis=0), res)
    return out


def test_intervals_from_trials_hold_the_truth(coverage, record):
    cov_t, res = coverage["trials"]
    cov_r, _ = coverage["readings"]
    assert np.all(np.asarray(res.status) == 0)
    assert np.all(np.asarray(res.n_trials) == 16)
    for k, name in enumerate(("mu", "ks")):
        record(f"identification.coverage_trials.{name}", cov_t[k] * 100, unit="%",
               what=f"95 % intervals from the scatter between 16 trials holding the true {name} "
                    "(200 synthetic draws)", target="90-98")
        record(f"identification.coverage_readings.{name}", cov_r[k] * 100, unit="%",
               what=f"the same with readings taken as independent ({name})",
               target="far below 95")
    assert np.all((cov_t >= 0.90) & (cov_t <= 0.98)), cov_t
    # readings taken as independent: the deviation a trial's 5 readings share is counted as
    # 5 independent pieces of information (mu); ks, which the deviation does not move, gets
    # intervals too wide instead: wrong both ways
    assert cov_r[0] < cov_t[0] - 0.2, (cov_r, cov_t)
    assert cov_r[1] > 0.98, (cov_r, cov_t)


def _linear_tests(rng, n_trials=6, per=4):
    tests, X, y, g = [], [], [], []
    for t in range(n_trials):
        s = np.sort(rng.uniform(0.0, 0.8, per))
        off = 0.02 * rng.standard_normal()
        dpw = 0.1 + 0.5 * s + off + 0.005 * rng.standard_normal(per)
        tests.append(MeasuredTest(slip=s, drawbar_pull=dpw * W, load=W, trial=t))
        X.append(np.stack([np.ones(per), s], 1))
        y.append(dpw)
        g += [t] * per
    return tests, np.concatenate(X), np.concatenate(y), np.array(g)


def test_cluster_covariance_matches_numpy():
    tests, X, y, g = _linear_tests(np.random.default_rng(3))
    res = fit_soil(tests, ("a", "b"), start={"a": 0.0, "b": 0.0}, model=Line(),
                   bounds={"a": (None, None), "b": (None, None)}, intervals="trials")
    beta, *_ = np.linalg.lstsq(X, y, rcond=None)
    r = y - X @ beta
    A_inv = np.linalg.inv(X.T @ X)
    B = 0.0
    for k in np.unique(g):  # the jackknife form: residuals corrected by each trial's leverage
        Xg = X[g == k]
        rg = np.linalg.solve(np.eye(len(Xg)) - Xg @ A_inv @ Xg.T, r[g == k])
        B = B + np.outer(Xg.T @ rg, Xg.T @ rg)
    G = len(np.unique(g))
    cov = (G - 1) / G * A_inv @ B @ A_inv
    # which is the leave-one-trial-out jackknife of a linear fit, exactly
    loo = np.array([np.linalg.lstsq(X[g != k], y[g != k], rcond=None)[0] for k in np.unique(g)])
    jack = (G - 1) / G * (loo - beta).T @ (loo - beta)
    np.testing.assert_allclose(cov, jack, rtol=1e-8)
    np.testing.assert_allclose(np.asarray(res.values), beta, rtol=1e-8)
    np.testing.assert_allclose(np.asarray(res.std_errors), np.sqrt(np.diag(cov)), rtol=1e-6)
    from scipy import stats
    half = stats.t.ppf(0.975, G - 1) * np.sqrt(np.diag(cov))
    np.testing.assert_allclose(np.asarray(res.ci_high) - beta, half, rtol=1e-4)
    assert "scatter between 6 trials" in res.summary()


def test_t_quantile_matches_scipy():
    from scipy import stats
    for dof in (1, 2, 5, 6, 7, 11, 30, 200):
        assert float(t975(dof)) == pytest.approx(stats.t.ppf(0.975, dof), rel=1e-4)


def test_gaussian_prior_is_the_linear_gaussian_posterior():
    rng = np.random.default_rng(5)
    tests, X, y, _ = _linear_tests(rng)
    tests = [t.replace(trial=None) for t in tests]
    noise, mean, sd = 0.02, 0.3, 0.05
    res = fit_soil(tests, ("a", "b"), start={"a": 0.0, "b": 0.0}, model=Line(),
                   bounds={"a": (None, None), "b": (None, None)}, priors={"a": (mean, sd)},
                   prior_noise=noise)
    # posterior mode of y = X beta + e, e ~ N(0, noise^2), a ~ N(mean, sd^2)
    P = np.diag([1.0 / sd**2, 0.0])
    H = X.T @ X / noise**2 + P
    beta = np.linalg.solve(H, X.T @ y / noise**2 + P @ np.array([mean, 0.0]))
    np.testing.assert_allclose(np.asarray(res.values), beta, rtol=1e-7)
    # far prior pulls a towards itself; without it a is the plain least-squares value
    plain, *_ = np.linalg.lstsq(X, y, rcond=None)
    assert abs(beta[0] - mean) < abs(plain[0] - mean)


def test_prior_noise_estimated_by_a_first_fit():
    tests, X, y, _ = _linear_tests(np.random.default_rng(7))
    tests = [t.replace(trial=None) for t in tests]
    res = fit_soil(tests, ("a", "b"), start={"a": 0.0, "b": 0.0}, model=Line(),
                   bounds={"a": (None, None), "b": (None, None)}, priors={"b": (0.5, 0.1)})
    assert any("noise level" in n for n in res.notes)
    with pytest.raises(ValueError, match="not a free parameter"):
        fit_soil(tests, ("a",), start={"a": 0.0, "b": 0.0}, model=Line(),
                 bounds={"a": (None, None)}, priors={"b": (0.5, 0.1)})


def test_start_on_a_bound_is_moved_and_reported():
    rng = np.random.default_rng(1)
    f = 1.0 - np.exp(-SLIPS / TRUTH["ks"])
    t = MeasuredTest(slip=SLIPS, drawbar_pull=W * (0.6 * f + 0.001 * rng.standard_normal(5)),
                     load=W)
    res = fit_soil(t, ("mu", "ks"), start={"mu": 0.0, "ks": 0.1}, model=Curve(),
                   bounds=BOUNDS)
    assert any("mu started on its bound" in n for n in res.notes)
    assert float(res.values[0]) == pytest.approx(0.6, rel=0.02)
    assert "note: mu started on its bound" in res.summary()


def test_float32_uncertainty_is_finite_where_float64_is():
    from jaxterra.fit._transforms import Bound
    from jaxterra.fit._uncertainty import _uncertainty
    from jaxterra.fit.problem import _Problem

    rng = np.random.default_rng(0)
    m = 40
    base = rng.standard_normal(m)
    # two nearly collinear columns: eigenvalue ratio of the scaled J^T J about 1e-8
    J = np.stack([base, base + 1e-4 * rng.standard_normal(m), rng.standard_normal(m)], 1)
    r = 0.01 * rng.standard_normal(m)
    prob = _Problem(names=("a", "b", "c"), bounds=(Bound(),) * 3, model=None,
                    quantities=("drawbar_pull",), weights=(1.0,))
    out = {}
    for dt in (jnp.float32, jnp.float64):
        u = jnp.zeros(3, dt)
        res = _uncertainty(prob, u, jnp.asarray(J, dt), jnp.asarray(r, dt),
                           jnp.asarray(0.5 * np.sum(r**2), dt), jnp.asarray(m, dt), u,
                           jnp.ones(m, bool), None)
        out[dt] = np.asarray(res["std_errors"], float)
    assert np.all(np.isfinite(out[jnp.float64]))
    assert np.all(np.isfinite(out[jnp.float32]))
    np.testing.assert_allclose(out[jnp.float32], out[jnp.float64], rtol=0.05)


def test_plausibility_flags_a_soil_that_does_not_exist():
    @dataclasses.dataclass(frozen=True)
    class Fake:
        def __call__(self, p, test):  # DP depends on c and phi only through their sum
            dp = test.load * (p["c"] / 1e4 + p["phi"]) * (1 - jnp.exp(-test.slip / 0.1))
            return Prediction(dp, jnp.nan, jnp.nan)

    f = 1.0 - np.exp(-SLIPS / 0.1)
    t = MeasuredTest(slip=SLIPS, drawbar_pull=W * (0.5 + 0.3) * f, load=W)
    res = fit_soil(t, ("c",), start={"c": 500.0, "phi": math.radians(5)}, model=Fake(),
                   soil_type="dry sand")
    notes = res.plausibility()
    assert any("c = " in n and "implausible for a dry sand" in n for n in notes), notes
    text = res.summary()
    assert "optimiser: converged; describes the data: yes" in text
    assert res.describes_data()
    # a model that cannot follow the data: converged, but does not describe it
    t2 = MeasuredTest(slip=SLIPS, drawbar_pull=W * np.array([0.5, -0.3, 0.6, -0.2, 0.4]),
                      load=W)
    bad = fit_soil(t2, ("mu", "ks"), start={"mu": 0.5, "ks": 0.1}, model=Curve(),
                   bounds=BOUNDS)
    assert not bad.describes_data()
    assert "describes the data: no" in bad.summary()
    with pytest.raises(ValueError, match="soil_type"):
        fit_soil(t, ("c",), start={"c": 500.0, "phi": 0.1}, model=Fake(), soil_type="sandd")
