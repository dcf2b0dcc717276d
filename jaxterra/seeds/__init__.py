"""Reproductions of the three source papers, one module per paper, each with its data.

* :mod:`jaxterra.seeds.chang_baker` — Chang & Baker (1973): the M113 track in Detroit loam
  (Table 1 soils, the predicted curves of Figs. 8-10, their recomputation and a fit), and the
  slip-sinkage analyses of the Penetro-Shear apparatus
  (:mod:`jaxterra.seeds.chang_baker_penetro_shear`, re-exported by ``chang_baker``);
* :mod:`jaxterra.seeds.upadhyaya` — Upadhyaya & Wulfsohn (1993): the 29 traction tests of
  Table 4 as measurements, and the soil parameters back-calculated from them;
* :mod:`jaxterra.seeds.miszklevitz` — Miszklevitz (1973): the published velocity tables of the
  vehicle simulation (Tables 2-3) and the quadrature comparison (Table 1).

The packaged tables are read with :func:`jaxterra._tables.read_table`; the readings of the
damaged source texts are collected in ``docs/seed_readings.md``. These modules sit above the
physics, :mod:`jaxterra.fit` and :mod:`jaxterra.vehicle`, and nothing below imports them.
"""

from . import chang_baker as chang_baker
from . import chang_baker_penetro_shear as chang_baker_penetro_shear
from . import miszklevitz as miszklevitz
from . import upadhyaya as upadhyaya

__all__ = ["chang_baker", "chang_baker_penetro_shear", "miszklevitz", "upadhyaya"]
