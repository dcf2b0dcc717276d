"""Published soil parameter sets with their sources (as pvlib's TEMPERATURE_MODEL_PARAMETERS).

:data:`SOIL_PARAMETERS` maps a snake_case name to a dict of SI values and metadata, from Wong's
table [1]_, Chang & Baker's Table 1 [2]_ and Upadhyaya & Wulfsohn's Tables 1-3 [3]_:

=============== ====================== ==================================================
key             unit                   meaning
=============== ====================== ==================================================
description     str                    what the terrain is, as the source names it
c               [Pa]                   cohesion
phi             [rad]                  friction angle
k_c             [N/m^(n+1)]            Bekker cohesive modulus (None: not in Bekker form)
k_phi           [N/m^(n+2)]            Bekker frictional modulus (None: not in Bekker form)
n               [-]                    sinkage exponent
K               [m] or None            Janosi-Hanamoto modulus; None where not published
k1, k2          [Pa/m^n], [Pa/m^(n+1)] width-linear modulus k = k1 + k2 b (Upadhyaya only)
moisture_pct    [%] or None            moisture content as printed
source          str                    full citation and table
notes           str                    what is doubtful, converted or missing
=============== ====================== ==================================================

Use :func:`soil` to get a :class:`~jaxterra.soil.Soil`: it refuses (``ValueError`` naming the
entry) to build a soil whose K was not published unless you give one, so no value is invented
silently. :func:`names`, :func:`entry` and :func:`table` list and describe the entries.

References
----------
.. [1] Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed. Wiley, Hoboken NJ. Table 2.3,
       "Values of terrain parameters" (Table 2.2 in some editions and printings).
.. [2] Chang, B.-S. and Baker, W. J. (1973). Application of the Penetro-Shear apparatus to the
       prediction of traction. J. Terramechanics 9(2), 13-31. Table 1.
.. [3] Upadhyaya, S. K. and Wulfsohn, D. (1993). Traction prediction using soil parameters
       obtained with an instrumented analog device. J. Terramechanics 30(2), 85-100. Tables 1-3.
"""

from __future__ import annotations

import copy
import math
from typing import Any

from ._tables import read_table
from .soil import Soil

__all__ = ["SOIL_PARAMETERS", "TABLE_COLUMNS", "names", "entry", "soil", "table"]

_WONG_SOURCE = (
    "Wong, J. Y. (2008). Theory of Ground Vehicles, 4th ed., Wiley, Table 2.3 'Values of terrain "
    "parameters' (Table 2.2 in some editions); printed in kN/m^(n+1), kN/m^(n+2), kPa and deg"
)
_WONG_NOTE = (
    "Converted from the printed kN/m^(n+1), kN/m^(n+2), kPa by 1e3. The table gives no "
    "shear deformation modulus K, so K is not published here: pass K to catalogue.soil(). "
    "Values cross-checked against an independent transcription of the same table."
)

# name: (description, origin, moisture %, n, k_c [kN/m^(n+1)], k_phi [kN/m^(n+2)], c [kPa],
#        phi [deg], extra note)
_WONG_ROWS: dict[str, tuple] = {
    "dry_sand": ("Dry sand", "Land Locomotion Lab. (LLL)", 0.0,
                 1.1, 0.99, 1528.43, 1.04, 28.0, ""),
    "sandy_loam_lll_15": ("Sandy loam", "LLL", 15.0, 0.7, 5.27, 1515.04, 1.72, 29.0, ""),
    "sandy_loam_lll_22": ("Sandy loam", "LLL", 22.0, 0.2, 2.56, 43.12, 1.38, 38.0, ""),
    "sandy_loam_11": ("Sandy loam", "Michigan (Strong, Buchele)", 11.0,
                      0.9, 52.53, 1127.97, 4.83, 20.0, ""),
    "sandy_loam_23": ("Sandy loam", "Michigan (Strong, Buchele)", 23.0,
                      0.4, 11.42, 808.96, 9.65, 35.0, ""),
    "sandy_loam_hanamoto_26": ("Sandy loam", "Hanamoto", 26.0,
                               0.3, 2.79, 141.11, 13.79, 22.0, ""),
    "sandy_loam_hanamoto_32": ("Sandy loam", "Hanamoto", 32.0,
                               0.5, 0.77, 51.91, 5.17, 11.0, ""),
    "clayey_soil_38": ("Clayey soil", "Thailand", 38.0, 0.5, 13.19, 692.15, 4.14, 13.0, ""),
    "clayey_soil_55": ("Clayey soil", "Thailand", 55.0, 0.7, 16.03, 1262.53, 2.07, 10.0, ""),
    "heavy_clay_25": ("Heavy clay", "Waterways Experiment Station (WES)", 25.0,
                      0.13, 12.70, 1555.95, 68.95, 34.0, ""),
    "heavy_clay_40": ("Heavy clay", "WES", 40.0, 0.11, 1.84, 103.27, 20.69, 6.0, ""),
    "lean_clay_22": ("Lean clay", "WES", 22.0, 0.2, 16.43, 1724.69, 68.95, 20.0, ""),
    "lean_clay_32": ("Lean clay", "WES", 32.0, 0.15, 1.52, 119.61, 13.79, 11.0,
                     " n = 0.15 as transcribed; check this digit against the printed table."),
    "lete_sand": ("LETE sand", "Wong", None, 0.79, 102.0, 5301.0, 1.3, 31.1, ""),
    "upland_sandy_loam": ("Upland sandy loam", "Wong", 51.0, 1.10, 74.6, 2080.0, 3.3, 33.7, ""),
    "rubicon_sandy_loam": ("Rubicon sandy loam", "Wong", 43.0, 0.66, 6.9, 752.0, 3.7, 29.8, ""),
    "north_gower_clayey_loam": ("North Gower clayey loam", "Wong", 46.0,
                                0.73, 41.6, 2471.0, 6.1, 26.6, ""),
    "grenville_loam": ("Grenville loam", "Wong", 24.0, 1.01, 0.06, 5880.0, 3.1, 29.8, ""),
    "snow_us": ("Snow (U.S.)", "U.S.", None, 1.6, 4.37, 196.72, 1.03, 19.7, ""),
    "snow_us_harrison": ("Snow (U.S.)", "Harrison", None, 1.6, 2.49, 245.90, 0.62, 23.2, ""),
    "snow_sweden": ("Snow (Sweden)", "Sweden", None, 1.44, 10.55, 66.08, 6.0, 20.7, ""),
}

_CHANG_BAKER_SOURCE = (
    "Chang, B.-S. and Baker, W. J. (1973). Application of the Penetro-Shear apparatus to the "
    "prediction of traction. J. Terramechanics 9(2), 13-31, Table 1 (Detroit loam; printed in "
    "lb/in^(n+1), lb/in^(n+2), psi, deg)"
)
_MOISTURE_DETROIT = {"moist": "8-9 %", "medium_wet": "13-14 %", "wet": "17-18 %"}

_UPADHYAYA_SOURCE = (
    "Upadhyaya, S. K. and Wulfsohn, D. (1993). Traction prediction using soil parameters "
    "obtained with an instrumented analog device. J. Terramechanics 30(2), 85-100, "
    "Table 2 (dry Yolo loam, firm and tilled) and Table 3 (tilled moist Yolo loam); plate sizes "
    "Table 1"
)

#: Plate widths of the sinkage tests, Table 1 of [3]_ [m]: the range over which k1 + k2 b was
#: fitted.
YOLO_PLATE_WIDTHS = (0.075, 0.085, 0.100)

_YOLO_K2_ARGUMENT = (
    "Unit of k2. Tables 2-3 print k = k1 + k2 b (b plate width) with k1 in 'kPa' (read kPa/m^n, "
    "z in m) and k2 in 'kPa/m'. Read literally, the dry firm soil (k1 = -348.4, k2 = 20.8) has "
    "k = -346.8 kPa/m^n at b = 75 mm and -346.3 at 100 mm, i.e. NEGATIVE for every plate used "
    "(75, 85, 100 mm, Table 1), which no sinkage test can produce. Reading Table 2's k2 column "
    "as MPa/m (x1000) gives k = 1211.6, 1419.6 and 1731.6 kPa/m^n for the three plates, and for "
    "an 18.4R38 tire (b = 0.467 m, r = 0.9 m) at W = 20 kN a rigid-wheel Bekker sinkage "
    "z0 = [3W/((3-n) k b sqrt(2r))]^(2/(2n+1)) of about 9 mm on the firm soil (cone index "
    "3.0 MPa) and about 10 cm on the dry tilled soil, both plausible; read literally the "
    "tilled soil would sink about 18 cm and its k2 b term (0.04 kPa/m^n) would be 0.02 % of k1, "
    "too small to have been fitted from plates 25 mm apart. Table 3's k2 = 3058.5 kPa/m "
    "(3.06 MPa/m) is of the same order as the reinterpreted Table 2 values (20.8 and "
    "0.516 MPa/m), so it is kept as printed. Adopted: Table 2's k2 in MPa/m, Table 3's in "
    "kPa/m; tests/test_catalogue.py recomputes these numbers."
)

_YOLO = {
    # name: (row in upadhyaya1993_soils.csv, description, k2 factor to Pa/m^(n+1))
    "yolo_loam_dry_firm": ("dry_firm", "Yolo loam, dry, firm (Table 2)", 1e6),
    "yolo_loam_dry_tilled": ("dry_tilled", "Yolo loam, dry, tilled (Table 2)", 1e6),
    "yolo_loam_moist_tilled": ("moist_tilled", "Yolo loam, moist, tilled (Table 3)", 1e3),
}


def _build() -> dict[str, dict[str, Any]]:
    table: dict[str, dict[str, Any]] = {}
    for name, (desc, origin, moist, n, k_c, k_phi, c, phi_deg, extra) in _WONG_ROWS.items():
        moist_s = "" if moist is None else f", {moist:g} % moisture"
        table[name] = {
            "description": f"{desc} ({origin}){moist_s}",
            "c": c * 1e3,
            "phi": math.radians(phi_deg),
            "k_c": k_c * 1e3,
            "k_phi": k_phi * 1e3,
            "n": n,
            "K": None,
            "moisture_pct": moist,
            "source": _WONG_SOURCE,
            "notes": _WONG_NOTE + extra,
        }

    for row in read_table("chang_baker1973_detroit_loam_soils.csv"):
        cond, device = row["condition"], row["device"]
        # K is not in Table 1; a placeholder K_in = 1 lets Soil.from_imperial convert the
        # other fields, and K is then recorded as unpublished.
        converted = Soil.from_imperial(
            c_psi=float(row["c_psi"]), phi_deg=float(row["phi_deg"]), k_c=float(row["k_c"]),
            k_phi=float(row["k_phi"]), n=float(row["n"]), K_in=1.0,
        )
        dev_name = "Bevameter" if device == "bevameter" else "Penetro-Shear apparatus (PSA)"
        note = (
            f"Converted from the printed imperial values (k_c = {row['k_c']} lb/in^(n+1), "
            f"k_phi = {row['k_phi']} lb/in^(n+2), n = {row['n']}, c = {row['c_psi']} psi, "
            f"phi = {row['phi_deg']} deg) with Soil.from_imperial. Table 1 gives no K: pass K to "
            "catalogue.soil(). The OCR does not label which k column is k_c; the printed order "
            "(k_c first) is kept."
        )
        if device == "psa":
            note += (" PSA values are the reduced c', phi' and moduli measured under combined "
                     "penetration and rotation (slip sinkage included).")
        table[f"detroit_loam_{cond}_{'bevameter' if device == 'bevameter' else 'psa'}"] = {
            "description": f"Detroit loam, {cond.replace('_', ' ')} "
                           f"({_MOISTURE_DETROIT[cond]} moisture), {dev_name}",
            "c": float(converted.c),
            "phi": float(converted.phi),
            "k_c": float(converted.k_c),
            "k_phi": float(converted.k_phi),
            "n": float(converted.n),
            "K": None,
            "moisture_pct": None,
            "imperial": {k: float(row[k]) for k in ("k_c", "k_phi", "n", "c_psi", "phi_deg")},
            "source": _CHANG_BAKER_SOURCE,
            "notes": note,
        }

    rows = {r["soil"]: r for r in read_table("upadhyaya1993_soils.csv")}
    for name, (key, desc, k2_factor) in _YOLO.items():
        r = rows[key]
        table[name] = {
            "description": desc,
            "c": float(r["c_kPa"]) * 1e3,
            "phi": math.radians(float(r["phi_deg"])),
            "k_c": None,
            "k_phi": None,
            "k1": float(r["k1_kPa"]) * 1e3,
            "k2": float(r["k2_kPa_per_m"]) * k2_factor,
            "n": float(r["n"]),
            "K": float(r["K_mm"]) * 1e-3,
            "moisture_pct": float(r["moisture_pct_db"]),
            "source": _UPADHYAYA_SOURCE,
            "notes": (
                "Sinkage law p = k z^n with k = k1 + k2 b, not Bekker's k_c/b + k_phi: "
                "catalogue.soil() needs the running gear's width and returns k_c = 0, "
                "k_phi = k1 + k2 b (valid near the plate widths 75-100 mm; extrapolated beyond). "
                "Means of the published values; K standard deviation "
                f"{r['K_sd_mm']} mm. " + _YOLO_K2_ARGUMENT
            ),
        }
    return table


#: All catalogue entries (SI values plus ``source`` and ``notes``), by name.
SOIL_PARAMETERS: dict[str, dict[str, Any]] = _build()


def names() -> list[str]:
    """Names of all catalogue entries, sorted."""
    return sorted(SOIL_PARAMETERS)


def entry(name: str) -> dict[str, Any]:
    """A copy of the catalogue entry ``name`` (values in SI, plus ``source`` and ``notes``)."""
    try:
        return copy.deepcopy(SOIL_PARAMETERS[name])
    except KeyError:
        raise ValueError(
            f"catalogue entry {name!r} does not exist; valid names: {', '.join(names())}"
        ) from None


def soil(name: str, K: float | None = None, width: float | None = None) -> Soil:
    """The catalogue entry ``name`` as a :class:`~jaxterra.soil.Soil`.

    Parameters
    ----------
    name : entry name (see :func:`names`)
    K : shear deformation modulus [m]. Required where the source publishes none (the error says
        so); where it publishes one, a given K replaces it.
    width : running-gear width b [m]; required only for entries whose modulus is k1 + k2 b
        (Upadhyaya & Wulfsohn), which are returned as k_c = 0, k_phi = k1 + k2 b.

    Raises
    ------
    ValueError : unknown name; K unpublished and not given; width missing or giving k <= 0.
    """
    e = entry(name)
    if K is None:
        K = e["K"]
        if K is None:
            raise ValueError(
                f"catalogue entry {name!r} has no published K (shear deformation modulus); "
                f"source: {e['source']}. Pass K=... [m] from your own shear tests"
            )
    if e["k_c"] is None:
        if width is None:
            raise ValueError(
                f"catalogue entry {name!r} gives its modulus as k = k1 + k2 b; pass width=... [m] "
                "(the running gear's width b)"
            )
        k = e["k1"] + e["k2"] * width
        if not k > 0:
            raise ValueError(
                f"catalogue entry {name!r}: k = k1 + k2 b = {k:g} Pa/m^n at width = {width!r} m "
                "is not positive; valid for width > "
                f"{-e['k1'] / e['k2']:g} m"
            )
        k_c, k_phi = 0.0, k
    else:
        k_c, k_phi = e["k_c"], e["k_phi"]
    return Soil(c=e["c"], phi=e["phi"], k_c=k_c, k_phi=k_phi, n=e["n"], K=K)


#: Columns of :func:`table`: key -> (unit as the sources print it, SI value -> printed value).
TABLE_COLUMNS: dict[str, tuple[str, Any]] = {
    "n": ("-", lambda e: e["n"]),
    "k_c_kN/m^(n+1)": ("kN/m^(n+1)", lambda e: _scaled(e["k_c"], 1e-3)),
    "k_phi_kN/m^(n+2)": ("kN/m^(n+2)", lambda e: _scaled(e["k_phi"], 1e-3)),
    "k1_kPa/m^n": ("kPa/m^n", lambda e: _scaled(e.get("k1"), 1e-3)),
    "k2_kPa/m^(n+1)": ("kPa/m^(n+1)", lambda e: _scaled(e.get("k2"), 1e-3)),
    "c_kPa": ("kPa", lambda e: _scaled(e["c"], 1e-3)),
    "phi_deg": ("deg", lambda e: _scaled(math.degrees(e["phi"]), 1.0)),
    "K_mm": ("mm", lambda e: _scaled(e["K"], 1e3)),
}


def _scaled(v, factor: float, digits: int = 6):
    """``v * factor`` rounded to ``digits`` significant digits (None stays None): the unit
    conversion's binary residue (31.099999999999998) is not a digit the source printed."""
    if v is None:
        return None
    return float(f"{v * factor:.{digits}g}")


def table() -> list[dict[str, Any]]:
    """One row per entry for documentation, in the units the sources print.

    Each numeric key names its unit (see :data:`TABLE_COLUMNS`): name, description, n,
    ``k_c_kN/m^(n+1)``, ``k_phi_kN/m^(n+2)``, ``k1_kPa/m^n``, ``k2_kPa/m^(n+1)``, ``c_kPa``,
    ``phi_deg``, ``K_mm`` (None where not published: pass K to :func:`soil`), source. Values are
    rounded to 6 significant digits (the SI values in :data:`SOIL_PARAMETERS` are exact).
    """
    rows = []
    for name in names():
        e = SOIL_PARAMETERS[name]
        row: dict[str, Any] = {"name": name, "description": e["description"]}
        row.update({k: f(e) for k, (_, f) in TABLE_COLUMNS.items()})
        row["source"] = e["source"]
        rows.append(row)
    return rows
