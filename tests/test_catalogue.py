"""Soil catalogue: every entry sourced, published numbers reproduced, no K invented."""

from __future__ import annotations

import math

import numpy as np
import pytest

from jaxterra import catalogue
from jaxterra.soil import INCH, POUND_FORCE, Soil


def test_every_entry_has_source_notes_and_valid_values():
    assert len(catalogue.names()) >= 30
    for name in catalogue.names():
        assert name == name.lower() and " " not in name
        e = catalogue.entry(name)
        assert len(e["source"]) > 40, name
        assert "Table" in e["source"] and ("(19" in e["source"] or "(20" in e["source"]), name
        assert e["notes"], name
        assert e["c"] >= 0 and 0 <= e["phi"] < math.pi / 2 and e["n"] > 0, name
        assert e["K"] is None or e["K"] > 0, name


def test_expected_names_present():
    expected = {
        "dry_sand", "sandy_loam_11", "sandy_loam_23", "clayey_soil_38", "clayey_soil_55",
        "heavy_clay_25", "heavy_clay_40", "lean_clay_22", "lean_clay_32", "lete_sand",
        "upland_sandy_loam", "rubicon_sandy_loam", "north_gower_clayey_loam", "grenville_loam",
        "snow_us", "snow_sweden", "yolo_loam_dry_firm", "yolo_loam_dry_tilled",
        "yolo_loam_moist_tilled",
        *(f"detroit_loam_{m}_{d}" for m in ("moist", "medium_wet", "wet")
          for d in ("bevameter", "psa")),
    }
    assert expected <= set(catalogue.names())


def test_dry_sand_against_wongs_printed_values():
    # Wong (2008), Table 2.3, dry sand (LLL): n = 1.1, k_c = 0.99 kN/m^(n+1),
    # k_phi = 1528.43 kN/m^(n+2), c = 1.04 kPa, phi = 28 deg.
    s = catalogue.soil("dry_sand", K=0.025)
    assert isinstance(s, Soil)
    assert s.n == 1.1
    assert s.k_c == pytest.approx(990.0, rel=1e-12)
    assert s.k_phi == pytest.approx(1528430.0, rel=1e-12)
    assert s.c == pytest.approx(1040.0, rel=1e-12)
    assert math.degrees(s.phi) == pytest.approx(28.0, rel=1e-12)
    assert s.K == 0.025


def test_detroit_loam_against_chang_baker_printed_values():
    # Chang & Baker (1973) Table 1, moist Detroit loam, Bevameter: k_c = 7.00 lb/in^(n+1),
    # k_phi = 2.00 lb/in^(n+2), n = 0.98, c = 0.20 psi, phi = 32 deg.
    e = catalogue.entry("detroit_loam_moist_bevameter")
    n = 0.98
    assert e["k_c"] == pytest.approx(7.00 * POUND_FORCE / INCH ** (n + 1), rel=1e-12)
    assert e["k_phi"] == pytest.approx(2.00 * POUND_FORCE / INCH ** (n + 2), rel=1e-12)
    assert e["c"] == pytest.approx(0.20 * 6894.757293168, rel=1e-9)
    assert math.degrees(e["phi"]) == pytest.approx(32.0)
    psa = catalogue.entry("detroit_loam_wet_psa")
    assert psa["imperial"] == {"k_c": 1.20, "k_phi": 0.52, "n": 1.22, "c_psi": 0.40,
                               "phi_deg": 19.0}
    # PSA (reduced) friction angles are below the Bevameter ones at every moisture
    for m in ("moist", "medium_wet", "wet"):
        assert (catalogue.entry(f"detroit_loam_{m}_psa")["phi"]
                < catalogue.entry(f"detroit_loam_{m}_bevameter")["phi"])


@pytest.mark.parametrize("name", ["dry_sand", "lete_sand", "detroit_loam_wet_psa", "snow_us"])
def test_unpublished_K_is_never_invented(name):
    assert catalogue.entry(name)["K"] is None
    with pytest.raises(ValueError, match=name) as info:
        catalogue.soil(name)
    assert "K" in str(info.value)
    assert catalogue.soil(name, K=0.01).K == 0.01


def test_unknown_name():
    with pytest.raises(ValueError, match="no_such_soil"):
        catalogue.soil("no_such_soil")


def test_entry_is_a_copy():
    e = catalogue.entry("dry_sand")
    e["n"] = 99.0
    assert catalogue.entry("dry_sand")["n"] == 1.1


# Yolo loam: k = k1 + k2 b (Upadhyaya & Wulfsohn 1993 Tables 2-3), K published.
PLATES = (0.075, 0.085, 0.100)  # Table 1 [m]


def test_yolo_loam_published_values_and_k2_reading():
    e = catalogue.entry("yolo_loam_dry_firm")
    assert e["k1"] == pytest.approx(-348.4e3) and e["n"] == 0.65
    assert e["K"] == pytest.approx(0.0141) and math.degrees(e["phi"]) == pytest.approx(40.0)
    assert e["c"] == pytest.approx(15.36e3)
    # Read literally (k2 = 20.8 kPa/m) the modulus would be negative on every plate used:
    assert all(-348.4 + 20.8 * b < 0 for b in PLATES)
    # the adopted reading (MPa/m) makes it positive on every plate:
    assert all(e["k1"] + e["k2"] * b > 0 for b in PLATES)
    assert e["k2"] == pytest.approx(20.8e6)
    assert catalogue.entry("yolo_loam_moist_tilled")["k2"] == pytest.approx(3058.5e3)
    assert catalogue.entry("yolo_loam_moist_tilled")["K"] == pytest.approx(0.013)


def _rigid_wheel_sinkage(k, n, width, radius, load):
    # Bekker's rigid-wheel sinkage z0 = [3W / ((3 - n) k b sqrt(2r))]^(2/(2n+1)), k = p/z^n
    return (3 * load / ((3 - n) * k * width * math.sqrt(2 * radius))) ** (2 / (2 * n + 1))


def test_yolo_loam_sinkage_plausible_for_an_18_4r38_tire():
    b, r, W = 0.467, 0.9, 20e3  # 18.4R38: 18.4 in section width, about 1.8 m diameter
    z = {}
    for name in ("yolo_loam_dry_firm", "yolo_loam_dry_tilled", "yolo_loam_moist_tilled"):
        s = catalogue.soil(name, width=b)
        assert s.k_c == 0.0
        z[name] = _rigid_wheel_sinkage(s.k_phi, s.n, b, r, W)
    assert 0.003 < z["yolo_loam_dry_firm"] < 0.03  # firm (cone index 3 MPa): a few mm to cm
    assert 0.03 < z["yolo_loam_dry_tilled"] < 0.2  # tilled: several cm
    assert 0.03 < z["yolo_loam_moist_tilled"] < 0.2
    assert z["yolo_loam_dry_firm"] < z["yolo_loam_dry_tilled"]


def test_yolo_loam_needs_width_and_refuses_nonpositive_modulus():
    with pytest.raises(ValueError, match="yolo_loam_dry_firm.*width"):
        catalogue.soil("yolo_loam_dry_firm")
    with pytest.raises(ValueError, match="not positive"):
        catalogue.soil("yolo_loam_dry_firm", width=0.01)


def test_table_rows_in_printed_units():
    rows = {r["name"]: r for r in catalogue.table()}
    assert set(rows) == set(catalogue.names())
    dry = rows["dry_sand"]
    # Wong (2008) Table 2.3 prints exactly these digits; the table gives them back exactly
    printed = (1.1, 0.99, 1528.43, 1.04, 28.0)
    assert (dry["n"], dry["k_c_kN/m^(n+1)"], dry["k_phi_kN/m^(n+2)"], dry["c_kPa"],
            dry["phi_deg"]) == printed
    assert dry["K_mm"] is None
    assert rows["lete_sand"]["phi_deg"] == 31.1  # not 31.099999999999998
    assert rows["yolo_loam_moist_tilled"]["K_mm"] == 13.0
    assert rows["yolo_loam_moist_tilled"]["k1_kPa/m^n"] == 73.64
    # every numeric key names its unit; the SI entry and the printed value agree to 6 digits
    for r in rows.values():
        assert set(r) == {"name", "description", "source", *catalogue.TABLE_COLUMNS}
        e = catalogue.entry(r["name"])
        if r["c_kPa"] is not None:
            assert r["c_kPa"] == pytest.approx(e["c"] / 1e3, rel=5e-6)
        assert r["phi_deg"] == pytest.approx(math.degrees(e["phi"]), rel=5e-6)
        for v in r.values():
            if isinstance(v, float):
                assert v == float(f"{v:.6g}")


def test_pressure_sinkage_figure_draws_bekker_curves():
    pytest.importorskip("matplotlib")
    from matplotlib.figure import Figure

    from jaxterra.plot.soil import pressure_sinkage

    fig = pressure_sinkage(width=0.1, names=("dry_sand", "yolo_loam_moist_tilled"),
                           max_sinkage=0.1, points=11)
    assert isinstance(fig, Figure)
    lines = fig.axes[0].get_lines()
    assert len(lines) == 2
    z_mm, p_kpa = lines[0].get_data()
    expected = (0.99 / 0.1 + 1528.43) * (np.asarray(z_mm) / 1e3) ** 1.1  # kPa, Wong's values
    np.testing.assert_allclose(p_kpa, expected, rtol=1e-5)
    with pytest.raises(ValueError, match="width"):
        pressure_sinkage(width=0.0)


def test_packaged_tables_read_by_one_reader():
    from jaxterra._tables import read_table
    from jaxterra.seeds import miszklevitz

    rows = read_table("upadhyaya1993_soils.csv")  # comment lines skipped, values as strings
    assert [r["soil"] for r in rows] == ["dry_firm", "dry_tilled", "moist_tilled"]
    assert rows[1]["cone_index_kPa"] == "" and rows[0]["k1_kPa"] == "-348.4"
    with pytest.raises(FileNotFoundError, match="jaxterra/data/no_such_table.csv"):
        read_table("no_such_table.csv")
    v = miszklevitz.validation_tables()
    assert set(miszklevitz.VALIDATION_CASES) < set(v) and v["time_s"][0] == 0.0
    np.testing.assert_array_equal(v["v_kphi40"], v["v_slope15"])  # the shared column
    q = miszklevitz.quadrature_table()
    assert np.isnan(q["area_trapezoid"][5]) and np.all(q["gamma2_deg"] == -110.0)
