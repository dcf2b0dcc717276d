"""The seed's qualitative validation (Miszklevitz 1973, section V, Tables 2-3).

Soil of the paper: c = 0, n = 1, K = 0.2 in, tan(phi) = 0.28 (as read), k_phi = 30, 40, 50
lb/in^3 on a 15 % slope, and k_phi = 40 on 15, 17.5 and 20 % slopes; the vehicle starts at
60 in/s and climbs for 3 s. Three values are not in the seed: k_c (illegible), the
rebound/reload modulus k_u of the rut (Figs. 12-13 give the behaviour, no number) and the
suspension damping. ``jaxterra.vehicle.seed_soil`` uses k_c = 20 lb/in^2 and k_u = 6e8 N/m^3,
the best point (rms 2.5 in/s) of a 3 x 5 grid (k_c in {0, 20, 50} lb/in^2, k_u in {none, 1e9,
6e8, 4e8, 3e8} N/m^3) against the k_phi = 40, 15 % column; ``jaxterra.vehicle.seed_vehicle``
damps the wheel heave by 3e4 N s/m per axle, the best of {2, 2.5, 3, 4, 6} x 1e4 against all
five columns together (worst rms 4.9, 4.6, 4.6, 6.6, 9.9 in/s).

The velocity is the signed speed of the CG along the slope (a vehicle sliding back counts as
negative), on a 1 cm rut grid (3 s velocities within 3.5 in/s of a 5 mm grid).
"""

from __future__ import annotations

import jax
import jax.numpy as jnp
import numpy as np
import pytest

import jaxterra as jt
from jaxterra import vehicle as jv
from jaxterra.miszklevitz import validation_tables
from jaxterra.soil import INCH

CASES = [  # (k_phi [lb/in^3], grade, column)
    (30.0, 0.15, "v_kphi30"),
    (40.0, 0.15, "v_kphi40"),
    (50.0, 0.15, "v_kphi50"),
    (40.0, 0.175, "v_slope17_5"),
    (40.0, 0.20, "v_slope20"),
]
TABLE2 = ("v_kphi30", "v_kphi40", "v_kphi50")        # velocity rises with k_phi
TABLE3 = ("v_kphi40", "v_slope17_5", "v_slope20")    # and falls as the slope steepens
SAVE = 10            # steps of 1 ms between saved points: 0.01 s
RMS_LIMIT = 6.0      # [in/s] over the printed times 0-3 s
FINAL_FRACTION = 0.8  # of the printed velocity at 3 s
TRANSIENT = 1.5      # [s] start-up transient (the seed's words)
STALL = 6.0          # [in/s] a run that falls below 10 % of its 60 in/s start has stalled


def _simulate_runs(vehicle):
    """(5, 301) signed velocity along the slope [in/s] every 0.01 s, and the statuses."""
    def run(k_phi, grade):
        soil = jv.seed_soil(k_phi)
        terrain = jv.Terrain.slope(soil, grade, length=12.0, spacing=0.01, start=-3.0)
        s0 = jv.rest_state(vehicle, terrain, x=0.0, speed=60.0 * INCH)
        tr = jv.simulate(vehicle, terrain, s0, 1e-3, 3000, save_every=SAVE, method="hamming")
        c, s = jnp.cos(jnp.arctan(grade)), jnp.sin(jnp.arctan(grade))
        return (tr.state.vx * c + tr.state.vz * s) / INCH, tr.status
    k_phi = jnp.array([c[0] for c in CASES])
    grade = jnp.array([c[1] for c in CASES])
    v, status = jax.jit(jax.vmap(run))(k_phi, grade)
    return np.asarray(v), np.asarray(status)


def _failures(v, ref):
    """Every way the runs ``v`` (from :func:`_simulate_runs`) miss Tables 2-3; [] if none."""
    fails = []
    printed = v[:, ::100 // SAVE]  # at the printed times 0, 0.1, ..., 3 s
    times = ref["time_s"][:31]
    for i, (_, _, col) in enumerate(CASES):
        r = ref[col][:31]
        ok = np.isfinite(r)
        rms = float(np.sqrt(np.mean((printed[i][ok] - r[ok]) ** 2)))
        if not rms < RMS_LIMIT:
            fails.append(f"{col}: rms {rms:.1f} in/s >= {RMS_LIMIT}")
        if not v[i, -1] >= FINAL_FRACTION * r[-1]:
            fails.append(f"{col}: {v[i, -1]:.1f} in/s at 3 s < {FINAL_FRACTION:.0%} of {r[-1]}")
        if not np.min(v[i]) > STALL:
            fails.append(f"{col}: stalls (min velocity {np.min(v[i]):.1f} in/s)")
    col = {c: i for i, (_, _, c) in enumerate(CASES)}
    late = times >= TRANSIENT - 1e-9
    for table, sign in ((TABLE2, 1.0), (TABLE3, -1.0)):
        for lo, hi in zip(table[:-1], table[1:]):
            d = sign * (printed[col[hi]] - printed[col[lo]])
            bad = times[late & ~(d > 0)]
            if bad.size:
                fails.append(f"order {lo} vs {hi} broken at t = {bad.tolist()} s")
    return fails


@pytest.fixture(scope="module")
def runs():
    return _simulate_runs(jv.seed_vehicle())


def test_printed_tables_have_the_orders_checked():
    """The orders the test asks of the model hold in the seed's own tables."""
    ref = validation_tables()
    late = ref["time_s"][:31] >= TRANSIENT - 1e-9
    for table, sign in ((TABLE2, 1.0), (TABLE3, -1.0)):
        for lo, hi in zip(table[:-1], table[1:]):
            d = sign * (ref[hi][:31] - ref[lo][:31])
            assert np.all(d[late & np.isfinite(d)] > 0), (lo, hi)


def test_runs_match_tables(runs, record):
    v, status = runs
    assert np.all(status == jt.status.CONVERGED)
    ref = validation_tables()
    for i, (_, _, col) in enumerate(CASES):
        r = ref[col][:31]
        ok = np.isfinite(r)
        rms = float(np.sqrt(np.mean((v[i, ::100 // SAVE][ok] - r[ok]) ** 2)))
        record(f"miszklevitz_v3_{col}", v[i, -1], what=f"velocity after 3 s, {col}",
               target=f">= {FINAL_FRACTION:.0%} of {r[-1]:.2f}", unit="in/s")
        record(f"miszklevitz_rms_{col}", rms, what=f"rms velocity error over 0-3 s, {col}",
               target=f"< {RMS_LIMIT:g}", unit="in/s")
        record(f"miszklevitz_vmin_{col}", np.min(v[i]), what=f"lowest velocity over 0-3 s, "
               f"{col}", target=f"> {STALL:g} (no stall)", unit="in/s")
    assert _failures(v, ref) == []


def test_criterion_rejects_the_hopping_vehicle():
    """The same check fails the under-damped vehicle, which stalls on the 20 % slope."""
    v, status = _simulate_runs(jv.m151a1())
    assert np.all(status == jt.status.CONVERGED)
    fails = _failures(v, validation_tables())
    assert any(f.startswith("v_slope20: stalls") for f in fails), fails
    assert any(f.startswith("v_slope20:") and "at 3 s" in f for f in fails), fails


def test_criterion_on_the_printed_tables():
    """The check passes the seed's own velocities, and fails them with one run stalled."""
    ref = validation_tables()
    t = np.arange(301) * 0.01
    v = np.stack([np.interp(t, ref["time_s"][np.isfinite(ref[c])], ref[c][np.isfinite(ref[c])])
                  for _, _, c in CASES])
    assert _failures(v, ref) == []
    stalled = v.copy()
    stalled[4] = np.minimum(v[4], np.maximum(60.0 - 25.0 * t, 0.0))  # stops at 2.4 s
    fails = _failures(stalled, ref)
    assert any(f.startswith("v_slope20: stalls") for f in fails), fails
    assert any(f.startswith("v_slope20: 0.0 in/s at 3 s") for f in fails), fails
    slow = v.copy()
    slow[3] *= 0.78  # 17.5 %: too slow at 3 s, and below the 20 % run after 1.5 s
    fails = _failures(slow, ref)
    assert any(f.startswith("v_slope17_5:") and "at 3 s" in f for f in fails), fails
