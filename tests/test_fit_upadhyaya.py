"""A fast version of the Upadhyaya & Wulfsohn (1993) back-calculation: one Table 4 test per soil."""

import jax

jax.config.update("jax_enable_x64", True)

import importlib.util  # noqa: E402
import math  # noqa: E402
import pathlib  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from jaxterra import steady_state  # noqa: E402
from jaxterra.seeds.upadhyaya import (  # noqa: E402
    CASE_A_CLASSES,
    SelfPropelledSlip,
    case_a_diagnosis,
    upadhyaya_study,
    upadhyaya_tests,
)

ROOT = pathlib.Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.long_module  # about 95 s: handed out first (conftest)

SELECT = (3, 12, 24)  # tests 4 (moist tilled), 13 (dry tilled), 25 (dry firm)
SLIPS = np.arange(0.0, 61.0, 10.0)


@pytest.fixture(scope="module")
def study():
    return upadhyaya_study(gear="rigid", select=SELECT, slips_pct=SLIPS, max_iter=40, n_starts=1)


def test_measurements_are_the_table_4_curves():
    tests, rows = upadhyaya_tests(select=(0,), slips_pct=[0.0, 30.0, 60.0])
    t, r = tests[0], rows[0]
    assert r["test"] == "1" and float(r["W_kN"]) == 14.42
    W = 14.42e3
    # NT/W = a (1 - exp(-c i)), i in percent, a = 0.7388, c = 0.0770 (Table 4, test 1)
    np.testing.assert_allclose(np.asarray(t.drawbar_pull) / W,
                               0.7388 * (1 - np.exp(-0.0770 * np.array([0, 30, 60]))))
    np.testing.assert_allclose(np.asarray(t.torque) / (W * 0.83),
                               0.8601 * (1 - 0.9254 * np.exp(-0.0693 * np.array([0, 30, 60]))))
    assert float(t.gear.inflation_pressure) == 85e3 and float(t.gear.width) == 0.467


def test_plate_law_with_k2_in_mpa_per_m_for_table_2(study):
    ps = study.plate_soils
    # dry firm: k = k1 + k2 b with k1 = -348.4 kPa, k2 = 20.8 MPa/m (read), b = 0.467 m
    assert float(ps[2].k_phi) == pytest.approx(-348.4e3 + 20.8e6 * 0.467)
    assert float(ps[1].k_phi) == pytest.approx(267.6e3 + 0.516e6 * 0.467)
    assert float(ps[0].k_phi) == pytest.approx(73.64e3 + 3058.5e3 * 0.467)  # Table 3 as printed
    assert all(float(p.k_c) == 0.0 for p in ps)


def test_reported_r2_is_that_of_the_fitted_curve(study):
    tests, _ = upadhyaya_tests("rigid", SLIPS, select=SELECT)
    for k, t in enumerate(tests):
        for res in (study.fit_a, study.fit_b):
            op = steady_state(res[k].params, t.gear, t.load, t.slip)
            y = np.asarray(t.drawbar_pull) / np.asarray(t.load)
            yhat = np.asarray(op.drawbar_pull) / np.asarray(t.load)
            r2 = 1 - np.sum((y - yhat) ** 2) / np.sum((y - y.mean()) ** 2)
            assert float(res[k].r2("drawbar_pull")) == pytest.approx(r2, abs=1e-9)


def test_six_free_fit_is_at_least_as_good_and_flags_what_dp_cannot_determine(study):
    ra = np.asarray(study.fit_a.r2("drawbar_pull"))
    rb = np.asarray(study.fit_b.r2("drawbar_pull"))
    assert np.all(rb >= ra - 1e-6)
    assert np.all(rb > 0.95)
    for k in range(len(SELECT)):
        notes = study.fit_b[k].identifiability()
        # drawbar pull alone does not determine all six: something is at a bound or degenerate
        assert notes, k
    tab = study.table()
    assert [d["test"] for d in tab] == [4, 13, 25]
    assert all(math.isnan(d["c_b"]) == ("c" in d["at_bound_b"]) for d in tab)
    text = study.summary()
    assert "case (a)" in text and "case (b)" in text and "Tables 2-3" in text


def test_self_propelled_slip_runs_the_tables_zero_slip_at_zero_pull(study):
    tests, _ = upadhyaya_tests("rigid", SLIPS, select=SELECT)
    t, soil = tests[0], study.fit_a[0].params
    W = float(np.ravel(t.load)[0])
    model = SelfPropelledSlip()
    i0 = float(model.zero_pull_slip(soil, t.gear, W))
    assert model.grid[0] < i0 < model.grid[-1]
    # 1 - i_model = (1 - i0)(1 - i): at the table's i = 0 the model runs at i0, where its pull
    # is zero (up to the linear interpolation on the grid), and its pull rises with i
    dp = np.asarray(model(soil, t).drawbar_pull) / W
    assert float(t.slip[0]) == 0.0 and abs(dp[0]) < 0.01
    assert np.all(np.diff(dp) > 0)
    with pytest.raises(ValueError, match="slip_reference"):
        upadhyaya_study(slip_reference="hard_surface")


def test_m113_curves_fit_and_c_phi_flagged_at_one_load():
    from jaxterra.seeds.chang_baker import m113_study
    rows = m113_study()
    assert len(rows) == 6
    for d in rows:
        assert d["status"] == "converged" and d["r2"] > 0.98, d
        # H = A c + W tan(phi) at a single load: c and phi enter only through their sum
        assert any("c and phi are not separately identifiable" in n for n in d["notes"]), d


@pytest.fixture(scope="module")
def study29():
    # the 29 curves, flexible tire, cases (a) and (b) fitted once for the two tests below;
    # 40 iterations (as benchmarks/upadhyaya_case_a.py): R^2 within 1e-3 of 80 iterations
    return upadhyaya_study(gear="flexible", cases="ab", max_iter=40)


def test_all_29_tests_six_free_flexible_tire(record, study29):
    # Done-when (b): the flexible 18.4R38 model with all six parameters free (inside physical
    # bounds) fits every Table 4 drawbar-pull curve with R^2 >= 0.97.
    st = study29
    r2 = np.asarray(st.fit_b.r2("drawbar_pull"))
    assert r2.shape == (29,)
    record("upadhyaya_b_flexible_min_r2", r2.min(), what="Upadhyaya & Wulfsohn Table 4, "
           "flexible tire, six free: lowest R^2 of the 29 DP curves", target=">= 0.97")
    assert np.all(r2 >= 0.97), np.round(r2, 4)
    # what drawbar pull alone cannot determine is reported, never printed as a fitted value
    flagged = sum(bool(st.fit_b[k].identifiability()) for k in range(29))
    assert flagged >= 25


def _doc_script():
    spec = importlib.util.spec_from_file_location(
        "upadhyaya_case_a", ROOT / "benchmarks" / "upadhyaya_case_a.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_case_a_curve_by_curve(record, study29):
    # Done-when: case (a) (k, n from Tables 2-3; c, phi, K free) reaches R^2 >= 0.95 on 25 of
    # the 29 curves with phi and K inside Tables 2-3, or a note shows curve by curve what is
    # missing (docs/upadhyaya_case_a.md, generated by benchmarks/upadhyaya_case_a.py)
    # n refitted alone (k alone too in the generated page; one refit keeps the suite fast), 40
    # iterations as the study: its R^2 >= 0.994 on every refitted curve, equal to 1e-4 to 80's
    rows = case_a_diagnosis(study29, refits=("n",), max_iter=40)
    assert [d["test"] for d in rows] == list(range(1, 30))
    ok = sum(d["r2_a"] >= 0.95 for d in rows)
    counts = {k: sum(d["cls"] == k for d in rows) for k in CASE_A_CLASSES}
    what = "Upadhyaya & Wulfsohn Table 4, flexible tire, case (a) (k, n from Tables 2-3)"
    record("upadhyaya_a_flexible_r2_ge_095", ok, what=f"{what}: curves of 29 with R^2(DP) >= "
           "0.95", target=">= 25 or a curve-by-curve note")
    record("upadhyaya_a_flexible_in_tables", counts["fits"], what=f"{what}: curves of 29 with "
           "R^2 >= 0.95 and phi, K inside Tables 2-3", target=">= 25 or a curve-by-curve note")
    for k, n in counts.items():
        record(f"upadhyaya_a_class_{k}", n, what=f"{what}: curves of 29 in class {k} "
               "(docs/upadhyaya_case_a.md)")
    for d in rows:
        if d["r2_a"] >= 0.95:
            assert d["cls"] in ("fits", "K_outside", "phi_outside"), d
            assert (d["cls"] == "fits") == (d["phi_in"] and d["K_in"]), d
            continue
        # every curve below 0.95 is explained by a measured class, none left unexplained
        assert d["cls"] in ("zero_slip_pull", "six_free_only"), d
        assert d["r2_b"] >= 0.95, d
        if d["cls"] == "zero_slip_pull":
            assert d["err0"] > 0.05 and d["r2_n"] >= 0.95, d
            # the model's zero slip is not the table's: its torque there exceeds a'(1 - b')
            assert d["torque0"] > d["torque0_meas"], d
    if counts["fits"] < 25:
        # the note stands in for the claim: the generated page matches the code curve by curve
        doc = _doc_script().parse_curve_table((ROOT / "docs" / "upadhyaya_case_a.md").read_text())
        assert sorted(doc) == [d["test"] for d in rows]
        for d in rows:
            r2a, r2b, cls = doc[d["test"]]
            assert abs(r2a - d["r2_a"]) <= 5e-3, (d, doc[d["test"]])
            assert abs(r2b - d["r2_b"]) <= 5e-3, (d, doc[d["test"]])
            assert cls == d["cls"], (d, doc[d["test"]])
