"""Fitting machinery on a closed-form model defined here (independent of the wheel code).

The model is Bekker's track on level soil (eqs. 1-4 of Chang & Baker 1973): thrust
H = (A c + W tan phi)[1 - K/(iL)(1 - exp(-iL/K))], sinkage z = (p/k)^(1/n), compaction resistance
Rc = b k z^(n+1)/(n+1), DP = H - Rc, sprocket torque T = H r. Every one of c, phi, k_c, k_phi, n, K
enters, and with two widths and two loads all six are identifiable.
"""

import jax

jax.config.update("jax_enable_x64", True)

import dataclasses  # noqa: E402
import json  # noqa: E402
import types  # noqa: E402

import jax.numpy as jnp  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402

from jaxterra import RigidWheel, Soil, steady_state  # noqa: E402
from jaxterra import fit as jfit  # noqa: E402
from jaxterra import status as jaxterra_status  # noqa: E402
from jaxterra.fit import (  # noqa: E402
    Bound,
    MeasuredTest,
    Prediction,
    fit_batch,
    fit_soil,
    load_csv,
    load_json,
    stack_tests,
)

NAMES = ("c", "phi", "k_c", "k_phi", "n", "K")


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Plate:
    width: float
    length: float
    radius: float


def track_model(soil, t):
    g = t.gear
    W, i = t.load, t.slip
    A = g.width * g.length
    k = soil.k_c / g.width + soil.k_phi
    z = (W / A / k) ** (1.0 / soil.n)
    x = i * g.length / soil.K
    H = (A * soil.c + W * jnp.tan(soil.phi)) * (1.0 - (1.0 - jnp.exp(-x)) / x)
    Rc = g.width * k * z ** (soil.n + 1.0) / (soil.n + 1.0)
    return Prediction(H - Rc, z, H * g.radius)


TRUTH = Soil(c=5e3, phi=0.5, k_c=3e4, k_phi=8e5, n=0.9, K=0.02)
START = Soil(c=2e3, phi=0.4, k_c=1e4, k_phi=5e5, n=1.0, K=0.01)
SLIPS = np.linspace(0.05, 0.6, 8)


def make_tests(truth=TRUTH, noise=0.0, seed=0, widths=(0.1, 0.3), loads=(5e3, 15e3)):
    rng = np.random.default_rng(seed)
    out = []
    for b in widths:
        for W in loads:
            g = Plate(b, 1.0, 0.3)
            p = track_model(truth, MeasuredTest(slip=SLIPS, drawbar_pull=0 * SLIPS, load=W,
                                                gear=g))

            def f(a):
                a = np.asarray(a)
                return a * (1 + noise * rng.standard_normal(a.shape))
            out.append(MeasuredTest(slip=SLIPS, drawbar_pull=f(p.drawbar_pull),
                                    sinkage=f(p.sinkage), torque=f(p.torque), load=W, gear=g))
    return out


@pytest.fixture(scope="module")
def exact_fit():
    return fit_soil(make_tests(), start=START, model=track_model)


@pytest.fixture(scope="module")
def noisy_fit():
    tests = make_tests(noise=0.01, seed=3)
    return tests, fit_soil(tests, start=START, model=track_model)


# ----------------------------------------------------------------------------- loaders
def test_csv_round_trip(tmp_path):
    p = tmp_path / "t.csv"
    p.write_text("# a comment\nslip_pct,drawbar_pull,sinkage,torque,load\n"
                 "10,100.5,0.02,30,1000\n20,200,,40,1000\n")
    t = load_csv(p, gear=Plate(0.1, 1.0, 0.3))
    np.testing.assert_allclose(t.slip, [0.1, 0.2])
    np.testing.assert_allclose(t.drawbar_pull, [100.5, 200])
    assert np.isnan(t.sinkage[1]) and t.sinkage[0] == 0.02  # empty cell: not measured
    np.testing.assert_allclose(t.load, [1000, 1000])
    assert float(t.length_scale) == 0.3 and t.name == "t.csv"


def test_csv_coefficient_and_load_argument(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text("slip,drawbar_pull_coefficient\n0.1,0.25\n0.3,0.4\n")
    t = load_csv(p, load=2000.0)
    np.testing.assert_allclose(t.drawbar_pull, [500.0, 800.0])


@pytest.mark.parametrize("body, where", [
    ("slip,drawbar_pull,load\n0.1,10,100\n0.2,abc,100\n", "line 3, column 'drawbar_pull'"),
    ("slip,drawbar_pul,load\n0.1,10,100\n", "line 1, column 2 ('drawbar_pul')"),
    ("slip,drawbar_pull,load\n0.1,10\n", "line 2: 2 cells"),
    ("# c\nslip,drawbar_pull,load\n1.5,10,100\n", "line 3, column 'slip'"),
    ("slip,drawbar_pull,load\n0.1,10,-5\n", "line 2, column 'load'"),
    ("slip,drawbar_pull,load\n0.1,inf,1\n", "line 2, column 'drawbar_pull'"),
])
def test_malformed_csv_names_file_line_and_column(tmp_path, body, where):
    p = tmp_path / "bad.csv"
    p.write_text(body)
    with pytest.raises(ValueError) as e:
        load_csv(p)
    assert str(p) in str(e.value) and where in str(e.value)


def test_json_round_trip_and_errors(tmp_path):
    p = tmp_path / "t.json"
    p.write_text(json.dumps({"slip": [0.1, 0.2], "drawbar_pull": [1.0, 2.0],
                             "sinkage": [None, 0.01], "load": 500.0, "name": "x"}, indent=1))
    t = load_json(p)
    assert t.name == "x" and np.isnan(t.sinkage[0])
    np.testing.assert_allclose(t.load, [500.0, 500.0])
    bad = tmp_path / "bad.json"
    bad.write_text('{\n "slip": [0.1,\n   0.2],\n "drawbar_pull": [1.0,\n  "x"],\n "load": 5}')
    with pytest.raises(ValueError, match=r"bad.json, line 5, column 'drawbar_pull'"):
        load_json(bad)
    broken = tmp_path / "broken.json"
    broken.write_text('{"slip": [0.1,\n 0.2')
    with pytest.raises(ValueError, match=r"broken.json, line 2, column \d+: invalid JSON"):
        load_json(broken)


def test_measured_test_validation():
    with pytest.raises(ValueError, match="MeasuredTest.load"):
        MeasuredTest(slip=[0.1], drawbar_pull=[1.0], load=-1.0)
    with pytest.raises(ValueError, match="shape"):
        MeasuredTest(slip=[0.1, 0.2], drawbar_pull=[1.0, 2.0, 3.0], load=1.0)


# ----------------------------------------------------------------------------- transforms
@pytest.mark.parametrize("b", [Bound(0.0, None), Bound(0.0, 1.5), Bound(0.05, 2.5),
                               Bound(None, None, 3.0), Bound(None, 2.0)])
def test_transforms_invert_and_differentiate(b):
    u = jnp.linspace(-3.0, 3.0, 7)
    np.testing.assert_allclose(b.to_u(b.to_x(u)), u, rtol=1e-9, atol=1e-9)
    h = 1e-6
    fd = (b.to_x(u + h) - b.to_x(u - h)) / (2 * h)
    np.testing.assert_allclose(b.dx_du(u), fd, rtol=1e-6)
    np.testing.assert_allclose(jax.vmap(jax.grad(b.to_x))(u), b.dx_du(u), rtol=1e-12)


# ----------------------------------------------------------------------------- fits
def test_noise_free_fit_recovers_the_truth(exact_fit):
    res = exact_fit
    assert res.status_text == "converged"
    truth = np.array([getattr(TRUTH, n) for n in NAMES])
    np.testing.assert_allclose(res.values, truth, rtol=1e-6)
    assert float(res.cost) < 1e-16
    np.testing.assert_allclose(res.r_squared, 1.0, atol=1e-10)
    assert isinstance(res.params, Soil) and float(res.params.k_c) == pytest.approx(3e4)


def test_covariance_matches_an_independent_numpy_computation(noisy_fit):
    """s^2 (J^T J)^-1 with J by central differences in PHYSICAL parameters must equal the
    delta-method covariance reported through the transforms (to first order: exactly)."""
    tests, res = noisy_fit
    x0 = np.asarray(res.values)

    def resid(x):
        soil = TRUTH.replace(**{n: float(v) for n, v in zip(NAMES, x)})
        out = []
        for q, sc in (("drawbar_pull", lambda t: t.load), ("sinkage", lambda t: t.sinkage_scale),
                      ("torque", lambda t: t.load * t.length_scale)):
            for t in tests:
                p = getattr(track_model(soil, t), q)
                out.append((np.asarray(p) - np.asarray(getattr(t, q))) / np.asarray(sc(t)))
        return np.concatenate(out)

    r0 = resid(x0)
    J = np.empty((r0.size, 6))
    for k in range(6):
        h = 1e-6 * abs(x0[k])
        e = np.zeros(6)
        e[k] = h
        J[:, k] = (resid(x0 + e) - resid(x0 - e)) / (2 * h)
    s2 = r0 @ r0 / (r0.size - 6)
    cov = s2 * np.linalg.inv(J.T @ J)
    se = np.sqrt(np.diag(cov))
    np.testing.assert_allclose(res.std_errors, se, rtol=1e-4)
    corr = cov / np.outer(se, se)
    np.testing.assert_allclose(res.correlation, corr, atol=1e-5)
    np.testing.assert_allclose(res.residuals[: 8], r0[:8], atol=1e-10)
    # the 1 % noise truth lies inside the 95 % intervals of most parameters
    truth = np.array([getattr(TRUTH, n) for n in NAMES])
    inside = (np.asarray(res.ci_low) <= truth) & (truth <= np.asarray(res.ci_high))
    assert inside.sum() >= 4


def test_single_width_reports_k_c_and_k_phi_not_separately_identifiable():
    res = fit_soil(make_tests(noise=0.01, widths=(0.2,)), start=START, model=track_model)
    notes = res.identifiability()
    assert any("k_c and k_phi are not separately identifiable" in n for n in notes), notes
    assert float(res.condition_number) > 1e10
    k = NAMES.index("k_c")
    assert not np.isfinite(float(res.std_errors[k]))
    assert "identifiability: k_c and k_phi" in res.summary()


def test_parameter_at_bound_is_reported_as_such():
    truth = TRUTH.replace(c=0.0)  # a frictional soil: c runs onto its lower bound
    res = fit_soil(make_tests(truth), ("c", "phi", "K"),
                   start=TRUTH.replace(c=2e3, phi=0.4, K=0.01), model=track_model)
    k = 0
    assert bool(res.at_bound[k]) and np.isnan(res.value("c"))
    assert "at bound" in res.summary()
    assert any(n.startswith("c ran to its bound (0)") for n in res.identifiability())
    assert res.value("phi") == pytest.approx(0.5, rel=1e-4)


def test_subset_keeps_the_rest_fixed():
    res = fit_soil(make_tests(), "phi, K", start=TRUTH.replace(phi=0.3, K=0.05),
                   model=track_model)
    assert res.names == ("phi", "K")
    np.testing.assert_allclose(res.values, [0.5, 0.02], rtol=1e-7)
    assert float(res.params.k_phi) == 8e5


def test_batched_fit_equals_individual_fits():
    curves = [make_tests(TRUTH.replace(phi=p), noise=0.01, seed=k, widths=(0.2,),
                         loads=(1e4,))[0] for k, p in enumerate((0.4, 0.6))]
    batch = fit_batch(curves, ("c", "phi", "K"), start=START, model=track_model)
    assert batch.batch_shape == (2,) and len(batch) == 2
    for k, t in enumerate(curves):
        one = fit_soil(t, ("c", "phi", "K"), start=START, model=track_model)
        np.testing.assert_allclose(batch[k].values, one.values, rtol=1e-6)
        np.testing.assert_allclose(batch[k].std_errors, one.std_errors, rtol=1e-5)


def test_joint_fit_within_each_batch_element():
    tests = make_tests(noise=0.0)
    batched = tuple(stack_tests([t, t]) for t in tests)
    res = fit_batch(batched, NAMES, start=START, model=track_model)
    truth = np.array([getattr(TRUTH, n) for n in NAMES])
    np.testing.assert_allclose(res.values, np.stack([truth, truth]), rtol=1e-6)


def test_multi_start_picks_the_lowest_cost():
    bad = Soil(c=1.0, phi=0.05, k_c=1.0, k_phi=1e3, n=2.0, K=1.0)  # hopeless start
    tests = make_tests()
    res = fit_soil(tests, start=bad, starts=[START], model=track_model, max_iter=40)
    assert int(res.best_start) == 1
    np.testing.assert_allclose(res.values, [getattr(TRUTH, n) for n in NAMES], rtol=1e-5)
    rnd = fit_soil(tests, start=START, n_starts=4, key=jax.random.PRNGKey(1), model=track_model)
    assert float(rnd.cost) < 1e-14


def test_progress_and_interrupt_keep_the_best_point(capsys):
    tests = make_tests(noise=0.01)
    start = Soil(c=500.0, phi=0.2, k_c=1e3, k_phi=1e5, n=1.4, K=0.1)
    seen = []

    def stop(it, cost):
        seen.append(cost)
        if len(seen) == 2:
            raise KeyboardInterrupt

    res = fit_soil(tests, start=start, model=track_model, chunk=1, callback=stop, max_iter=50)
    assert res.status_text == "interrupted"
    assert int(res.iterations) == 2
    assert float(res.cost) == pytest.approx(seen[-1]) and seen[1] <= seen[0]
    full = fit_soil(tests, start=start, model=track_model, progress=True, chunk=5)
    out = capsys.readouterr().out
    assert "fit: iteration 5/100" in out
    assert full.status_text == "converged" and float(full.cost) < float(res.cost)


def test_iteration_limit_and_divergence_status():
    tests = make_tests(noise=0.01)
    far = Soil(c=500.0, phi=0.2, k_c=1e3, k_phi=1e5, n=1.4, K=0.1)
    res = fit_soil(tests, start=far, model=track_model, max_iter=2)
    assert res.status_text == "not converged"  # the iteration limit (status.NOT_CONVERGED)
    assert int(res.status) == jfit.ITERATION_LIMIT == jaxterra_status.NOT_CONVERGED

    def nan_model(soil, t):
        p = track_model(soil, t)
        return p._replace(drawbar_pull=p.drawbar_pull * jnp.nan)
    res = fit_soil(tests, start=START, model=nan_model, max_iter=3)
    assert res.status_text == "diverged"
    assert int(res.status) == jfit.DIVERGED == jaxterra_status.DIVERGED


def test_fit_status_codes_are_the_package_status_codes():
    """One vocabulary: the fit's codes are jaxterra.status's, each value with one meaning."""
    assert jfit.describe_status is jaxterra_status.describe
    assert (jfit.CONVERGED, jfit.ITERATION_LIMIT, jfit.DIVERGED, jfit.INTERRUPTED) == (
        jaxterra_status.CONVERGED, jaxterra_status.NOT_CONVERGED, jaxterra_status.DIVERGED,
        jaxterra_status.INTERRUPTED)
    codes = [jaxterra_status.CONVERGED, jaxterra_status.OUT_OF_CONTACT,
             jaxterra_status.NOT_CONVERGED, jaxterra_status.INVALID, jaxterra_status.DIVERGED,
             jaxterra_status.INTERRUPTED]
    words = jaxterra_status.describe(np.asarray(codes))
    assert len(set(codes)) == len(codes) and len(set(words)) == len(words)
    assert "unknown" not in " ".join(words)


def test_optax_methods_reduce_the_cost_but_lm_needs_fewer_iterations():
    tests = make_tests(noise=0.0)
    start = TRUTH.replace(c=4e3, phi=0.45, K=0.015)
    free = ("c", "phi", "K")
    start_cost = float(fit_soil(tests, free, start=start, model=track_model, max_iter=1).cost)
    lm = fit_soil(tests, free, start=start, model=track_model)
    for method in ("adam", "lbfgs"):
        res = fit_soil(tests, free, start=start, model=track_model, method=method,
                       max_iter=200, learning_rate=0.02)
        assert float(res.cost) < 1e-2 * start_cost, method
        # Levenberg-Marquardt reaches machine-level cost in fewer iterations
        assert float(lm.cost) <= max(float(res.cost), 1e-25), method
        assert int(lm.iterations) < int(res.iterations), method


def test_extra_named_leaves_of_a_dict_start():
    """Any named leaf is fittable: here a slip-dependent exponent n(i) = n0 + n1 i carried
    in a second pytree next to the soil."""
    @jax.tree_util.register_dataclass
    @dataclasses.dataclass(frozen=True)
    class SlipSinkage:
        n1: float

    def model(params, t):
        soil = params["soil"]
        n = soil.n + params["distribution"].n1 * t.slip
        return track_model(soil.replace(n=n), t)

    truth = {"soil": TRUTH, "distribution": SlipSinkage(0.3)}
    tests = []
    for t in make_tests():
        p = model(truth, t)
        tests.append(t.replace(drawbar_pull=p.drawbar_pull, sinkage=p.sinkage, torque=p.torque))
    start = {"soil": TRUTH.replace(n=1.0), "distribution": SlipSinkage(0.0)}
    res = fit_soil(tests, ("n", "distribution.n1"), start=start, model=model)
    np.testing.assert_allclose(res.values, [0.9, 0.3], rtol=1e-6)
    assert float(res.params["distribution"].n1) == pytest.approx(0.3)
    with pytest.raises(ValueError, match="no field 'n2'"):
        fit_soil(tests, ("distribution.n2",), start=start, model=model)


# ----------------------------------------------------------------------------- laws by name
from _laws import Stiffening  # noqa: E402  (the tests' own law)


def law_model(soil, t):
    """The track of ``track_model`` at a prescribed sinkage z = 2 cm (1 + i), whose compaction
    resistance b * work(z) comes from the soil's own pressure-sinkage law (generic work)."""
    g = t.gear
    W, i = t.load, t.slip
    A = g.width * g.length
    z = 0.02 * (1.0 + i)
    x = i * g.length / soil.K
    H = (A * soil.c + W * jnp.tan(soil.phi)) * (1.0 - (1.0 - jnp.exp(-x)) / x)
    Rc = g.width * soil.pressure_sinkage.work(soil, g.width, z, i)
    return Prediction(H - Rc, z * jnp.nan, H * g.radius)


LAW_TRUTH = TRUTH.replace(pressure_sinkage=Stiffening(m=0.5))


def law_tests():
    out = []
    for t in make_tests():
        p = law_model(LAW_TRUTH, t)
        out.append(t.replace(drawbar_pull=p.drawbar_pull, sinkage=None, torque=p.torque))
    return out


def test_a_custom_law_parameter_is_fitted_by_dotted_name():
    tests = law_tests()
    start = START.replace(pressure_sinkage=Stiffening(m=0.0), k_c=TRUTH.k_c,
                          k_phi=TRUTH.k_phi, n=TRUTH.n, K=TRUTH.K)
    free = ("c", "phi", "pressure_sinkage.m")
    res = fit_soil(tests, free, start=start, model=law_model)
    assert res.status_text == "converged" and res.names == free
    np.testing.assert_allclose(res.values, [5e3, 0.5, 0.5], rtol=1e-6)
    assert res.value("pressure_sinkage.m") == pytest.approx(0.5, rel=1e-6)
    # the fitted value reaches the soil, inside the law object, which is kept
    assert isinstance(res.params.pressure_sinkage, Stiffening)
    assert float(res.params.pressure_sinkage.m) == pytest.approx(0.5, rel=1e-6)
    # not in the default table: unbounded, x = u (m may change sign)
    assert res.bounds[2] == Bound(None, None) and res.bounds[2].kind == "linear"
    assert np.isfinite(float(res.std_errors[2])) and not bool(res.at_bound[2])
    assert "pressure_sinkage.m" in res.summary() and isinstance(res.identifiability(), list)
    assert "pressure_sinkage.m=0.5" in repr(res)
    # given bounds are honoured
    bounded = fit_soil(tests, free, start=start.replace(pressure_sinkage=Stiffening(m=0.2)),
                       model=law_model, bounds={"pressure_sinkage.m": (0.0, 2.0)})
    assert bounded.bounds[2] == Bound(0.0, 2.0) and bounded.bounds[2].kind == "logistic"
    assert bounded.value("pressure_sinkage.m") == pytest.approx(0.5, rel=1e-5)
    # residual_function and a comma-separated string name it too
    r, to_u, to_x = jfit.residual_function(tests, "c, phi, pressure_sinkage.m", start=LAW_TRUTH,
                                           model=law_model)
    assert float(jnp.max(jnp.abs(r(to_u(jnp.asarray([5e3, 0.5, 0.5])))))) < 1e-9


def test_residual_function_inside_a_jit():
    """The tests, stacked in NumPy by wheel kind, are constants of the caller's trace."""
    slips = np.array([0.1, 0.3])
    tests = []
    for b in (0.1, 0.25):
        g = RigidWheel(radius=0.3, width=b)
        op = steady_state(TRUTH, g, 2000.0, slips)
        tests.append(MeasuredTest(slip=slips, drawbar_pull=op.drawbar_pull * 1.01,
                                  sinkage=op.sinkage, load=2000.0, gear=g))
    r, to_u, _ = jfit.residual_function(tests, ("phi", "K"), start=TRUTH)
    u = to_u(jnp.asarray([0.5, 0.02]))
    np.testing.assert_allclose(jax.jit(r)(u), r(u), rtol=1e-12, atol=1e-15)
    assert float(jnp.max(jnp.abs(r(u)))) > 1e-3  # the start is not the truth


@dataclasses.dataclass(frozen=True)
class _BroadcastTrack:
    """track_model, declared to broadcast over a group of tests (as the default model does)."""

    broadcasts: bool = True

    def __call__(self, soil, t):
        return track_model(soil, t)


def test_broadcast_group_matches_the_mapped_model():
    """A model that broadcasts evaluates a group of tests in one call; mapping it over the tests
    gives the same residuals and Jacobian. The default model broadcasts, and its residuals
    match too."""
    tests = make_tests(noise=0.01)
    group = jfit.problem._group(tests, 0)[0]
    flat = jfit.problem._broadcast_group(_BroadcastTrack(), group)
    assert np.shape(flat.gear.width) == (4, 1) and np.shape(flat.slip) == (4, len(SLIPS))
    assert jfit.problem._broadcast_group(_BroadcastTrack(False), group) is None
    out = []
    for model in (_BroadcastTrack(True), _BroadcastTrack(False)):
        r, to_u, _ = jfit.residual_function(tests, NAMES, start=START, model=model)
        u = to_u(jnp.asarray([getattr(START, n) for n in NAMES]))
        out.append(jax.jit(lambda u: (r(u), jax.jacfwd(r)(u)))(u))  # noqa: B023
    np.testing.assert_allclose(out[0][0], out[1][0], rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(out[0][1], out[1][1], rtol=1e-12, atol=1e-15)
    assert float(jnp.max(jnp.abs(out[0][0]))) > 1e-2  # START is not the truth
    # a gear leaf that is not one scalar per test is mapped, not broadcast
    odd = dataclasses.replace(group, gear=Plate(width=np.ones((4, 2)), length=np.ones(4),
                                                radius=np.ones(4)))
    assert jfit.problem._broadcast_group(_BroadcastTrack(), odd) is None
    # the default model: one steady_state call on the group, as mapped over its tests
    slips = np.array([0.1, 0.4])
    wheel_tests = [MeasuredTest(slip=slips, drawbar_pull=np.array([100.0, 300.0]), load=w,
                                gear=RigidWheel(radius=0.3, width=b))
                   for b, w in ((0.1, 1500.0), (0.25, 4000.0))]
    wheel_group = jfit.problem._group(wheel_tests, 0)[0]
    model = jfit.problem.steady_model()
    assert model.broadcasts
    base = Soil(c=5e3, phi=0.5, k_c=3e4, k_phi=8e5, n=0.9, K=0.02)
    call = jfit.problem._call_model
    one = jax.jit(call, static_argnums=0)(model, base,
                                          jfit.problem._broadcast_group(model, wheel_group))
    mapped = jax.jit(jax.vmap(call, in_axes=(None, None, 0)), static_argnums=0)(model, base,
                                                                                 wheel_group)
    np.testing.assert_allclose(one.drawbar_pull, mapped.drawbar_pull, rtol=1e-12)
    np.testing.assert_allclose(one.sinkage, mapped.sinkage, rtol=1e-12)


def test_fast_compile_options_leave_out_what_jaxlib_does_not_know(monkeypatch):
    from jaxterra import _xla

    known = _xla.fast_compile_options()
    assert set(known) <= {name for name, _ in _xla._FAST}
    assert known.get("xla_backend_optimization_level") == 0  # in every supported jaxlib
    monkeypatch.setattr(_xla, "_FAST", _xla._FAST + (("xla_no_such_option_here", 1),))
    _xla.fast_compile_options.cache_clear()
    try:
        assert _xla.fast_compile_options() == known
    finally:
        _xla.fast_compile_options.cache_clear()


def test_law_objects_and_law_parameter_names_are_checked():
    tests = law_tests()
    with pytest.raises(ValueError, match="is a Stiffening, not a number.*pressure_sinkage.m"):
        fit_soil(tests, ("pressure_sinkage",), start=LAW_TRUTH, model=law_model)
    with pytest.raises(ValueError, match="Bekker, not a number.*no parameters of its own"):
        fit_soil(tests, ("pressure_sinkage",), start=TRUTH, model=law_model)
    with pytest.raises(ValueError, match="Stiffening has no field 'q'"):
        fit_soil(tests, ("pressure_sinkage.q",), start=LAW_TRUTH, model=law_model)


def test_default_bounds_of_law_parameters():
    from jaxterra.fit._transforms import bound_for

    # the built-in laws' parameters by "<law field>.<parameter>"
    assert bound_for("pressure_sinkage.n1") == Bound(None, None, 0.1)
    assert bound_for("pressure_sinkage.a") == Bound(-1.0, None)
    assert bound_for("shear.residual_ratio") == Bound(0.0, 1.0)
    assert bound_for("soil.shear.residual_ratio") == Bound(0.0, 1.0)
    # a law's own parameter is not the soil's parameter of the same name
    assert bound_for("pressure_sinkage.n") == Bound(None, None)
    assert bound_for("shear.c") == Bound(None, None)
    # soil fields and other pytrees: by the last component, as before
    assert bound_for("soil.phi") == bound_for("phi") == jfit.DEFAULT_BOUNDS["phi"]
    assert bound_for("distribution.n1") == Bound(None, None, 0.1)
    assert bound_for("pressure_sinkage.m", {"pressure_sinkage.m": (0, 1)}) == Bound(0, 1)
    # the soil's law fields do not disturb the classical parameter names
    assert jfit.SOIL_PARAMETERS == ("c", "phi", "k_c", "k_phi", "n", "K")
    res = jfit.get_leaf(LAW_TRUTH, "pressure_sinkage.m")
    assert res == 0.5
    assert jfit.set_leaf(LAW_TRUTH, "pressure_sinkage.m", 0.7).pressure_sinkage == Stiffening(0.7)


def test_loss_gradient_matches_finite_differences():
    tests = make_tests(noise=0.01)
    r, to_u, to_x = jfit.residual_function(tests, NAMES, start=START, model=track_model)
    u0 = to_u(jnp.asarray([getattr(START, n) for n in NAMES]))
    loss = jax.jit(lambda u: 0.5 * jnp.sum(r(u) ** 2))
    g = jax.grad(loss)(u0)
    h = 1e-6
    fd = np.array([(loss(u0.at[k].add(h)) - loss(u0.at[k].add(-h))) / (2 * h)
                   for k in range(6)])
    np.testing.assert_allclose(g, fd, rtol=1e-5)
    np.testing.assert_allclose(to_x(u0), [getattr(START, n) for n in NAMES], rtol=1e-12)


def test_second_fit_does_not_recompile():
    tests = make_tests(noise=0.01)
    fit_soil(tests, ("c", "phi", "K"), start=START, model=track_model)
    runs = [jfit.solvers._compiled(*before_key(tests), fast)[1] for fast in (False, True)]
    n_run = [run._cache_size() for run in runs]
    assert sum(n_run) >= 1
    fit_soil(make_tests(noise=0.01, seed=9), ("c", "phi", "K"), start=START.replace(c=3e3),
             model=track_model)
    assert [run._cache_size() for run in runs] == n_run


def test_fast_compile_is_chosen_by_size_and_changes_no_result(monkeypatch):
    small = [types.SimpleNamespace(slip=np.zeros(20))]  # 20 readings
    assert jfit.solvers._fast_compile(small, np.zeros((1, 6)), 50)
    assert not jfit.solvers._fast_compile(small, np.zeros((128, 6)), 100)
    tests = make_tests(noise=0.01)
    results = []
    for budget in (0, 10**9):  # the optimised loop, then the fast-compiled one
        monkeypatch.setattr(jfit.solvers, "_FAST_COMPILE_BUDGET", budget)
        results.append(fit_soil(tests, ("c", "phi", "K"), start=START, model=track_model))
    assert jfit.solvers._fast_compile(jfit.problem._group(tests, 0), np.zeros((1, 3)), 100)
    np.testing.assert_allclose(results[0].values, results[1].values, rtol=1e-9)
    assert int(results[0].iterations) == int(results[1].iterations)


def before_key(tests):
    problem, _, _, _ = jfit.problem._setup(tests, ("c", "phi", "K"), START, track_model, None,
                                        None, None)
    return problem, "lm", 0.05, False


def test_bad_arguments_raise():
    tests = make_tests()
    with pytest.raises(ValueError, match="no free parameters"):
        fit_soil(tests, (), start=START, model=track_model)
    with pytest.raises(ValueError, match="unknown quantity"):
        fit_soil(tests, start=START, model=track_model, quantities=("slip",))
    with pytest.raises(ValueError, match="method"):
        fit_soil(tests, start=START, model=track_model, method="sgd")
    with pytest.raises(ValueError, match="hi"):
        Bound(1.0, 0.5)


def test_figures(exact_fit):
    import matplotlib
    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from jaxterra.plot.fit import plot_correlation, plot_fit
    tests = make_tests()
    fig = plot_fit(exact_fit, tests, model=track_model)
    assert isinstance(fig, Figure) and len(fig.axes) == 3
    # the fitted line passes through the noise-free points: DP/W at the first slip
    line = fig.axes[0].lines[0]
    x, y = line.get_data()
    assert x[0] == pytest.approx(5.0)
    assert y[0] == pytest.approx(float(tests[0].drawbar_pull[0] / tests[0].load[0]), rel=1e-6)
    fig2 = plot_correlation(exact_fit)
    assert isinstance(fig2, Figure)
    img = fig2.axes[0].images[0].get_array()
    np.testing.assert_allclose(np.diag(np.asarray(img)), 1.0)
