"""``jaxterra soils``: list the soil catalogue with units and sources.

Prints one row per entry in the units the sources print (n [-], k_c [kN/m^(n+1)],
k_phi [kN/m^(n+2)], k1 [kPa/m^n] and k2 [kPa/m^(n+1)] for width-dependent moduli, c [kPa],
phi [deg], K [mm]; "-" where the source gives no value). K, the shear deformation modulus, is
published only for some entries: for the others pass ``--K`` [m] to ``curve`` or let ``fit``
fit it. ``--csv FILE`` writes the table (headers ``name [unit]``) with the full citation of each
entry; ``NAME`` prints one entry in SI with its source and notes.

Example::

    jaxterra soils
    jaxterra soils lete_sand
"""

from __future__ import annotations

import argparse
import math

from ._common import csv_text, output_file, write_text

_SHORT = {"n": "n [-]", "k_c_kN/m^(n+1)": "k_c [kN/m^(n+1)]",
          "k_phi_kN/m^(n+2)": "k_phi [kN/m^(n+2)]", "k1_kPa/m^n": "k1 [kPa/m^n]",
          "k2_kPa/m^(n+1)": "k2 [kPa/m^(n+1)]", "c_kPa": "c [kPa]", "phi_deg": "phi [deg]",
          "K_mm": "K [mm]"}
_SI = (("c", "Pa", 1.0), ("phi", "deg", 180 / math.pi), ("k_c", "N/m^(n+1)", 1.0),
       ("k_phi", "N/m^(n+2)", 1.0), ("k1", "Pa/m^n", 1.0), ("k2", "Pa/m^(n+1)", 1.0),
       ("n", "-", 1.0), ("K", "m", 1.0))


def add_parser(sub) -> None:
    p = sub.add_parser("soils", help="list the soil catalogue with units and sources",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("name", nargs="?", help="show one entry in SI with its source and notes")
    p.add_argument("--csv", metavar="FILE", help="write the table as CSV ('-': stdout)")
    p.set_defaults(func=run)


def _short_source(src: str) -> str:
    return src.split(").")[0] + ")" if ")." in src else src[:40]


def run(args) -> int:
    from .. import catalogue

    if args.name:
        e = catalogue.entry(args.name)
        print(f"{args.name}: {e['description']}")
        for key, unit, factor in _SI:
            v = e.get(key)
            if key in e:
                txt = "not published" if v is None else f"{v * factor:.6g} {unit}"
                print(f"  {key:6s} {txt}")
        print(f"  source: {e['source']}")
        print(f"  notes:  {e['notes']}")
        return 0
    rows = catalogue.table()
    if args.csv:
        output_file(args.csv, "--csv")
        header = ["name", "description", *(_SHORT[k] for k in catalogue.TABLE_COLUMNS),
                  "source"]
        body = [[r["name"], r["description"], *(r[k] for k in catalogue.TABLE_COLUMNS),
                 r["source"]] for r in rows]
        write_text(args.csv, csv_text(header, body))
        if args.csv == "-":
            return 0
    cols = list(catalogue.TABLE_COLUMNS)
    head = f"{'name':33s} " + " ".join(f"{_SHORT[k]:>12s}" for k in cols) + "  source"
    print(head)
    for r in rows:
        cells = " ".join(f"{'-' if r[k] is None else format(r[k], '.6g'):>12s}" for k in cols)
        print(f"{r['name']:33s} {cells}  {_short_source(r['source'])}")
    with_k = sum(r["K_mm"] is not None for r in rows)
    print(f"{len(rows)} entries; K published for {with_k} (others: pass --K [m] or fit it). "
          "Full sources: jaxterra soils NAME, or --csv FILE.")
    return 0
