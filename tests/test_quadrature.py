"""Quadrature rules: polynomial exactness, convergence orders, traced limits, and the measured
choice of the contact-patch rule (Miszklevitz 1973 Table 1 redone, and the Wong-Reece integrals).

The patch comparisons are written in plain NumPy here, with scipy.integrate.quad at a tight
tolerance as the converged reference, independently of the package's wheel models.
"""

from __future__ import annotations

import itertools
import math

import jax
import jax.numpy as jnp
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

from jaxterra import quadrature as q

jax.config.update("jax_enable_x64", True)

BASE = {
    "trapezoid": (q.trapezoid(), 1, 2),
    "simpson": (q.simpson(), 3, 4),
    "simpson_38": (q.simpson_38(), 3, 4),
    "boole": (q.boole(), 5, 6),
    **{f"gauss_legendre({m})": (q.gauss_legendre(m), 2 * m - 1, 2 * m) for m in (1, 2, 3, 4, 6)},
}


def _apply(rule, f, a, b):
    x = a + (b - a) * np.asarray(rule.nodes)
    w = (b - a) * np.asarray(rule.weights)
    return float(np.sum(w * f(x)))


@pytest.mark.parametrize("name", BASE)
def test_exact_up_to_degree_and_not_beyond(name):
    rule, degree, _ = BASE[name]
    assert rule.degree == degree
    a, b = -0.3, 1.7
    for d in range(degree + 2):
        exact = (b ** (d + 1) - a ** (d + 1)) / (d + 1)
        got = _apply(rule, lambda x, d=d: x**d, a, b)
        if d <= degree:
            assert got == pytest.approx(exact, rel=1e-13, abs=1e-13), d
        else:
            assert abs(got - exact) > 1e-6 * abs(exact), d  # degree + 1 is not integrated exactly


@pytest.mark.parametrize("name", ["boole", "gauss_legendre(12)"])
def test_graded_rule_exact_to_its_degree(name):
    base = q.boole() if name == "boole" else q.gauss_legendre(12)
    rule = q.graded(base)
    assert rule.degree == (base.degree - 2) // 3
    assert sum(rule.weights) == pytest.approx(1.0, rel=1e-14)
    for d in range(rule.degree + 2):
        got = _apply(rule, lambda x, d=d: x**d, 0.0, 1.0)
        if d <= rule.degree:
            assert got == pytest.approx(1.0 / (d + 1), rel=1e-13), d
        else:
            assert abs(got - 1.0 / (d + 1)) > 1e-12, d


def _smooth(x):
    return np.exp(np.sin(2.0 * x)) * np.cos(x)


_SMOOTH_EXACT = quad(_smooth, 0.0, 2.0, epsabs=0, epsrel=1e-13)[0]
# panel counts chosen so that errors stay far above rounding (1e-13) and in the asymptotic range
_PANELS = {"trapezoid": 16, "simpson": 16, "simpson_38": 16, "boole": 8,
           "gauss_legendre(1)": 16, "gauss_legendre(2)": 16, "gauss_legendre(3)": 8,
           "gauss_legendre(4)": 8}


@pytest.mark.parametrize("name", _PANELS)
def test_composite_convergence_order_matches_theory(name, record):
    rule, _, order = BASE[name]
    p = _PANELS[name]
    e1 = abs(_apply(q.composite(rule, p), _smooth, 0.0, 2.0) - _SMOOTH_EXACT)
    e2 = abs(_apply(q.composite(rule, 2 * p), _smooth, 0.0, 2.0) - _SMOOTH_EXACT)
    assert e2 > 1e-13
    measured = math.log2(e1 / e2)
    record(f"quadrature_order_{name}", measured, what=f"measured composite order of {name}",
           target=str(order))
    assert measured == pytest.approx(order, abs=0.3), (name, measured)


def test_composite_merges_shared_nodes_and_breaks():
    rule = q.composite(q.simpson(), 4)
    assert rule.size == 9
    assert sum(rule.weights) == pytest.approx(1.0)
    split = q.composite(q.gauss_legendre(3), 1, breaks=(0.3,))
    assert split.size == 6 and max(x for x in split.nodes if x < 0.3) < 0.3
    with pytest.raises(ValueError, match="breaks"):
        q.composite(q.simpson(), 2, breaks=(0.5, 0.2))
    with pytest.raises(ValueError, match="panels"):
        q.composite(q.simpson(), 0)


def test_traced_limits_under_jit_vmap_and_grad():
    rule = q.DEFAULT_PATCH_RULE

    @jax.jit
    def area(a, b):
        return rule(jnp.cos, a, b)

    a = jnp.array([0.0, 0.1, -0.5])
    b = jnp.array([1.0, 0.2, 0.5])
    np.testing.assert_allclose(area(a, b), np.sin(b) - np.sin(a), rtol=1e-11)
    x, w = rule.points(a[:, None], b[None, :])
    assert x.shape == (3, 3, rule.size) and w.shape == x.shape
    g = jax.grad(lambda bb: area(0.0, bb))(0.7)  # d/db of sin(b) = cos(b)
    assert float(g) == pytest.approx(math.cos(0.7), rel=1e-12)
    np.testing.assert_allclose(jax.vmap(area)(a, b), np.sin(b) - np.sin(a), rtol=1e-11)


# --------------------------------------------------------------------------------------------
# Miszklevitz (1973) Table 1 redone: shear stress over a wheel patch, angles from the horizontal.
#
# The soil and wheel behind Table 1 are not stated. We use the soil of Miszklevitz's section V
# (c = 0, tan phi = 0.28, n = 1) with K = 25.4 mm and a wheel of radius r = 0.35 m (the shape of
# the integrand depends only on r/K; c = 0 makes sigma_max a common factor). Rim points enter at
# gamma1 and move to smaller gamma; the slip displacement along the rim, integrated from entry,
# is j = r[(gamma1 - gamma) + (1 - s)(cos gamma - cos gamma1)], which is >= 0 for 0 <= s <= 1
# because dj/dgamma = -r[s + (1 - s)(1 + sin gamma)] <= 0 (eq. 49 with zero pitch).
# Normal stress: the parabola of eqs. 39-41, zero at gamma1 and gamma2, sigma_max at the centre.
MISZ_R, MISZ_K, MISZ_TANPHI = 0.35, 0.0254, 0.28
SLIPS = (0.0, 0.2, 0.4, 0.6, 0.8, 1.0)
ENTRIES_DEG = (-20.0, -30.0, -40.0)
EXIT_DEG = -110.0


def _miszklevitz_shear(slip, gamma1, gamma2, r=MISZ_R, K=MISZ_K):
    gamma0 = 0.5 * (gamma1 + gamma2)
    sigma_max = 1.0e5 * (1.0 - math.cos(0.5 * (gamma1 - gamma2)))  # Bekker, n = 1, k r = 1e5 Pa

    def tau(g):
        sigma = sigma_max * (g - gamma1) * (g - gamma2) / ((gamma0 - gamma1) * (gamma0 - gamma2))
        j = r * ((gamma1 - g) + (1.0 - slip) * (np.cos(g) - np.cos(gamma1)))
        return sigma * MISZ_TANPHI * -np.expm1(-j / K)

    return tau


def test_shear_displacement_is_nonnegative_behind_entry():
    for slip, g1 in itertools.product(SLIPS, ENTRIES_DEG):
        gamma1 = math.radians(g1)
        g = np.linspace(math.radians(EXIT_DEG), gamma1, 400)
        j = MISZ_R * ((gamma1 - g) + (1 - slip) * (np.cos(g) - np.cos(gamma1)))
        assert np.all(j >= -1e-15) and np.all(np.diff(j) <= 1e-15)  # grows from the entry back


def _table1_errors():
    """Relative error of each candidate against the converged reference, per (slip, gamma1)."""
    candidates = {
        "boole_whole_patch": lambda f, a, b: _apply(q.boole(), f, a, b),
        "trapezoid_5deg": lambda f, a, b: _apply(
            q.composite(q.trapezoid(), round(math.degrees(b - a) / 5)), f, a, b),
        "composite_boole_4": lambda f, a, b: _apply(q.composite(q.boole(), 4), f, a, b),
        "gauss_legendre_8": lambda f, a, b: _apply(q.gauss_legendre(8), f, a, b),
        "gauss_legendre_16": lambda f, a, b: _apply(q.gauss_legendre(16), f, a, b),
        "default": lambda f, a, b: _apply(q.DEFAULT_PATCH_RULE, f, a, b),
    }
    errors = {k: [] for k in candidates}
    gamma2 = math.radians(EXIT_DEG)
    for slip, g1 in itertools.product(SLIPS, ENTRIES_DEG):
        gamma1 = math.radians(g1)
        f = _miszklevitz_shear(slip, gamma1, gamma2)
        ref = quad(f, gamma2, gamma1, epsabs=0, epsrel=1e-13, limit=200)[0]
        for k, rule in candidates.items():
            errors[k].append(abs(rule(f, gamma2, gamma1) - ref) / ref)
    return {k: np.array(v) for k, v in errors.items()}


def test_table1_patch_rule_comparison(record):
    err = _table1_errors()
    for k, v in err.items():
        record(f"table1_worst_{k}", v.max(), what=f"Miszklevitz Table 1 integrand, worst rel. "
               f"error of {k} (r = 0.35 m, K = 25.4 mm)")
    # A single 5-point Newton-Cotes over the whole patch is the worse of the seed's two rules
    # at every slip and entry angle (measured 0.9-1.4 % vs 0.17-0.29 %).
    assert np.all(err["boole_whole_patch"] > 2.0 * err["trapezoid_5deg"])
    assert 0.005 < err["boole_whole_patch"].max() < 0.03
    assert 0.001 < err["trapezoid_5deg"].max() < 0.005
    # The same nodes spent better: composite Boole (17 nodes) < 1e-3, Gauss-Legendre far below.
    assert err["composite_boole_4"].max() < 1e-3
    assert err["gauss_legendre_8"].max() < 1e-4
    assert err["gauss_legendre_16"].max() < 1e-10
    assert err["default"].max() < 1e-4  # the contact integrals' target, on one piece


# --------------------------------------------------------------------------------------------
# The Wong-Reece integrals (DESIGN.md), the patch split at the stress peak theta_m: the rule
# used on each piece is DEFAULT_PATCH_RULE; it must give 1e-4 on W, DP and T.


def _wong_reece(n, slip, z0_over_r, K, r=0.3, b=0.15, k_c=990.0, k_phi=1.5e6, c=1e3, phi=0.5236):
    theta1 = math.acos(1.0 - z0_over_r)
    theta_m = (0.43 + 0.32 * slip) * theta1
    theta2 = 0.0
    k = k_c / b + k_phi

    def sigma(t):
        equivalent = theta1 - (t - theta2) / (theta_m - theta2) * (theta1 - theta_m)
        front = np.where(t >= theta_m, t, equivalent)
        d = np.cos(front) - np.cos(theta1)
        return k * r**n * np.where(d > 0, np.abs(d), 0.0) ** n

    def tau(t):
        x = r * ((theta1 - t) - (1.0 - slip) * (np.sin(theta1) - np.sin(t))) / K
        return (c + sigma(t) * math.tan(phi)) * np.where(x >= 0, -np.expm1(-x), np.expm1(x))

    integrands = {
        "W": lambda t: r * b * (sigma(t) * np.cos(t) + tau(t) * np.sin(t)),
        "DP": lambda t: r * b * (tau(t) * np.cos(t) - sigma(t) * np.sin(t)),
        "T": lambda t: r * r * b * tau(t),
    }
    # error scale: the integral of the absolute integrand (DP and T cross zero with slip)
    scales = {
        "W": lambda t: r * b * (np.abs(sigma(t) * np.cos(t)) + np.abs(tau(t) * np.sin(t))),
        "DP": lambda t: r * b * (np.abs(tau(t) * np.cos(t)) + np.abs(sigma(t) * np.sin(t))),
        "T": lambda t: r * r * b * np.abs(tau(t)),
    }
    return (theta2, theta_m, theta1), integrands, scales


def _third_break(slip, t2, tm, t1, r=0.3):
    """The package's third break, found independently: the root of the shear displacement j
    inside the patch (a braked wheel), else the middle of the longer of the two pieces."""
    def j(t):
        return (t1 - t) - (1.0 - slip) * (math.sin(t1) - math.sin(t))
    grid = np.linspace(t2, t1, 2001)[:-1]
    signs = np.sign([j(t) for t in grid])
    change = np.nonzero(signs[:-1] * signs[1:] < 0)[0]
    if slip < 0 and change.size:
        return brentq(j, grid[change[-1]], grid[change[-1] + 1])
    return 0.5 * (tm + (t2 if tm - t2 > t1 - tm else t1))


def _wong_reece_worst(rules):
    """Worst error of each rule: on the two pieces either side of theta_m (a rule's own
    accuracy), and for the default also on the package's three pieces."""
    worst = dict.fromkeys([*rules, "default_3_pieces"], 0.0)
    cases = itertools.product((0.3, 0.79, 1.6), (-0.5, -0.2, 0.0, 0.3, 0.9), (0.01, 0.2),
                              (0.005, 0.02))
    for n, slip, zr, K in cases:
        (t2, tm, t1), fs, scales = _wong_reece(n, slip, zr, K)
        third = _third_break(slip, t2, tm, t1)
        three = sorted((t2, tm, t1, third))
        for key, f in fs.items():
            ref = sum(quad(f, a, b, epsabs=0, epsrel=1e-13, limit=500)[0]
                      for a, b in ((t2, tm), (tm, t1)))
            scale = sum(quad(scales[key], a, b, epsabs=0, epsrel=1e-10, limit=500)[0]
                        for a, b in ((t2, tm), (tm, t1)))
            for name, rule in rules.items():
                got = _apply(rule, f, t2, tm) + _apply(rule, f, tm, t1)
                worst[name] = max(worst[name], abs(got - ref) / scale)
            got = sum(_apply(q.DEFAULT_PATCH_RULE, f, a, b) for a, b in zip(three, three[1:]))
            worst["default_3_pieces"] = max(worst["default_3_pieces"], abs(got - ref) / scale)
    return worst


@pytest.mark.filterwarnings("ignore::scipy.integrate.IntegrationWarning")
def test_wong_reece_patch_rule_choice(record):
    rules = {
        "boole": q.boole(),
        "composite_boole_4": q.composite(q.boole(), 4),
        "gauss_legendre_16": q.gauss_legendre(16),
        "default": q.DEFAULT_PATCH_RULE,
    }
    worst = _wong_reece_worst(rules)
    for k, v in worst.items():
        record(f"wong_reece_worst_{k}", v,
               what=f"Wong-Reece W/DP/T worst rel. error, {k} per piece")
    assert worst["default"] < 1e-4  # the target for W, DP and T, even on two pieces
    assert worst["default_3_pieces"] < worst["default"] / 2, worst  # the third piece works
    assert worst["default_3_pieces"] < worst["gauss_legendre_16"] / 3  # fewer nodes, better
    assert worst["gauss_legendre_16"] < worst["composite_boole_4"] < worst["boole"]
    assert worst["boole"] > 1e-2


def _seed_table1():
    import csv
    import io
    from importlib import resources

    text = resources.files("jaxterra").joinpath(
        "data", "miszklevitz1973_table1_quadrature.csv").read_text()
    rows = csv.DictReader(ln for ln in io.StringIO(text) if not ln.startswith("#"))
    return [(float(r["slip_pct"]) / 100, float(r["gamma1_deg"]), float(r["area_newton_cotes"]))
            for r in rows if r["area_newton_cotes"]]


def _seed_ratio_worst(r_over_K):
    rows = _seed_table1()
    full = {g1: a for s, g1, a in rows if s == 1.0}
    worst = 0.0
    for slip, g1, printed in rows:
        gamma1, gamma2 = math.radians(g1), math.radians(EXIT_DEG)
        f = [_miszklevitz_shear(s, gamma1, gamma2, r=1.0, K=1.0 / r_over_K) for s in (slip, 1.0)]
        area = [quad(fs, gamma2, gamma1, epsabs=0, epsrel=1e-12)[0] for fs in f]
        worst = max(worst, abs(area[0] / area[1] - printed / full[g1]))
    return worst


def test_seed_table1_slip_dependence_matches_r_over_K_of_5(record):
    # The seed does not state its soil and wheel. With c = 0 the areas scale with sigma_max, so
    # area(slip)/area(100 %) depends on r/K alone; r/K = 5 (e.g. r = 1, K = 0.2, the K of
    # section V) reproduces the printed slip dependence of all three entry angles within 0.7 %,
    # and clearly better than r/K = 2.5 or 10.
    worst = _seed_ratio_worst(5.0)
    record("table1_seed_ratio_worst", worst,
           what="seed Table 1 area(slip)/area(100 %) vs converged integral at r/K = 5")
    assert worst < 0.008
    assert _seed_ratio_worst(2.5) > 3 * worst
    assert _seed_ratio_worst(10.0) > 3 * worst


def test_sum_over_nodes_is_the_rule_and_differentiates():
    # the loop over a rule's nodes (every node inside the loop, zero start) gives the rule's sum
    # of a cubic over [a, a + h] exactly (4-point Gauss), and its derivative along h
    from jaxterra.quadrature import gauss_legendre, map_nodes, sum_over_nodes

    rule = gauss_legendre(4)
    t, w = jnp.asarray(rule.nodes), jnp.asarray(rule.weights)

    def sums(a, h):
        def body(k, acc):
            x, wk = map_nodes(a, h, t[k], w[k])
            terms = (wk * x**3, wk * x)
            return terms if acc is None else tuple(s + v for s, v in zip(acc, terms))
        return sum_over_nodes(body, rule.size)

    a, h = jnp.array([0.0, 1.0, -2.0]), jnp.array([1.0, 0.5, 3.0])
    cube, lin = sums(a, h)
    b = a + h
    np.testing.assert_allclose(cube, (b**4 - a**4) / 4, rtol=1e-6)
    np.testing.assert_allclose(lin, (b**2 - a**2) / 2, rtol=1e-6)
    d_h = jax.grad(lambda h_: jnp.sum(sums(a, h_)[0]))(h)
    np.testing.assert_allclose(d_h, b**3, rtol=1e-5)  # d/dh of the integral: f(a + h)


def test_large_batches_recompute_node_values_under_reverse_mode(monkeypatch):
    # above SAVE_POINTS points the node loops store no per-node transcendental results for the
    # backward pass (a smaller temporary buffer), and the soil gradient is unchanged. The policy
    # is read when a loop is traced: batch sizes of their own (37, and 38 with one point
    # repeated) give fresh traces, without clearing the caches the other tests share.
    import jaxterra as jt

    rng = np.random.default_rng(1)
    m = 37
    soils = np.stack([rng.uniform(0, 5e3, m), np.radians(rng.uniform(15, 40, m)),
                      rng.uniform(0, 2e4, m), rng.uniform(3e5, 3e6, m), rng.uniform(0.5, 1.3, m),
                      rng.uniform(0.005, 0.04, m)], axis=1)
    load, slip = rng.uniform(500, 4000, m), rng.uniform(-0.3, 0.8, m)
    wheel = jt.RigidWheel(0.3, 0.15)

    def gradient(k):  # the first m points, the last repeated up to k
        idx = np.minimum(np.arange(k), m - 1)
        p, w, s = (jnp.asarray(a[idx], jnp.float32) for a in (soils, load, slip))

        def total_dp(p):
            soil = jt.Soil(*[p[:, j] for j in range(6)])
            return jnp.sum(jt.steady_state(soil, wheel, w, s).drawbar_pull)

        compiled = jax.jit(jax.grad(total_dp)).lower(p).compile()
        return np.asarray(compiled(p))[:m], compiled.memory_analysis().temp_size_in_bytes

    monkeypatch.setattr(q, "SAVE_POINTS", m - 1)
    recomputed, recomputed_bytes = gradient(m)
    monkeypatch.undo()
    stored, stored_bytes = gradient(m + 1)
    # 9 values per node, 10 nodes, float32, no longer stored
    assert stored_bytes - recomputed_bytes >= 9 * 10 * m * 4
    scale = np.max(np.abs(stored), axis=0)
    assert np.all(scale > 0)
    np.testing.assert_allclose(recomputed / scale, stored / scale, atol=1e-6)
