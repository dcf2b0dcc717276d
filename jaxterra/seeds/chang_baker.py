"""Chang & Baker (1973): the M113 track in Detroit loam, and the paper's slip-sinkage analyses.

The M113 case (Chang & Baker [1]_, Table 1 and the tables under Figs. 8-10): a full-size M113
track (contact length L = 106 in, width b = 15 in, Fig. 7) in Detroit loam at three moistures,
loaded with W = 13 000 lb (moist, medium wet) or 3 500 lb (wet). The authors predicted DP/W
against slip from two sets of soil values, Bevameter and Penetro-Shear (PSA, reduced c', phi'
and slip-sinkage k's), and concluded that the PSA values predict less drawbar pull, closer to
the measurements. Table 1 gives no shear deformation modulus K, and the printed H and Rc are
not reproduced exactly by eqs. (2)-(3) with Table 1's values, so :func:`m113_comparison`
fits, for each curve, the K that makes eq. (2) (with H_max = A c + W tan phi from Table 1)
best match the printed H in the least-squares relative sense, and reports how close eq. (2)
and eq. (3) come to the printed H, Rc and DP/W. :func:`m113_study` fits the track model's soil
parameters to the same printed curves instead.

Table 1's two k columns are read as k_c (first) and k_phi (second), Bekker's order; in
lb/in^(n+1) and lb/in^(n+2), converted with :meth:`jaxterra.Soil.from_imperial`.

The slip-sinkage analyses of the paper (developed friction and cohesion of a plate that sinks
while it shears, eqs. 5-15, and their inversion for the Penetro-Shear apparatus) live in
:mod:`jaxterra.seeds.chang_baker_penetro_shear` and are re-exported here. The readings of the
OCR-damaged text are collected in ``docs/seed_readings.md``.

References
----------
.. [1] Chang, B.-S. and Baker, W. J. (1973). Soil parameters to predict the performance of
       off-road vehicles. J. Terramechanics 9(2), 13-31.
"""

from __future__ import annotations

import math

import jax
import jax.numpy as jnp
import numpy as np

from .._tables import read_table
from ..contact.track import (
    Track,
    compaction_resistance,
    sinkage,
    slip_factor,
    thrust,
    track_steady_state,
)
from ..fit import MeasuredTest, fit_batch
from ..soil import INCH, POUND_FORCE, Soil

__all__ = [
    "m113_track",
    "m113_soils",
    "m113_predictions",
    "fit_track_shear_modulus",
    "m113_comparison",
    "m113_curve",
    "fit_track_thrust",
    "m113_summary",
    "m113_study",
    "M113_LENGTH_IN",
    "M113_WIDTH_IN",
    "CONDITIONS",
    "DEVICES",
]

#: M113 track contact length [in] (Fig. 7 of [1]_; OCR "L = 10. in", 105-106 in for the M113)
M113_LENGTH_IN = 106.0
#: M113 track width [in] (Fig. 7 of [1]_)
M113_WIDTH_IN = 15.0
CONDITIONS = ("moist", "medium_wet", "wet")
DEVICES = ("bevameter", "psa")
#: the packaged Table 1 (soil values) and the tables under Figs. 8-10 (predicted M113 curves)
SOILS_TABLE = "chang_baker1973_detroit_loam_soils.csv"
PREDICTIONS_TABLE = "chang_baker1973_m113_predictions.csv"


def m113_track(bulldozing: bool = False) -> Track:
    """The M113 track of [1]_ (L = 106 in, b = 15 in). Bulldozing off by default: the authors
    found it negligible ("due to the trim angle and small sinkage at the front of the track")."""
    return Track(length=M113_LENGTH_IN * INCH, width=M113_WIDTH_IN * INCH, bulldozing=bulldozing)


def m113_soils(K_in: float = 1.0) -> dict:
    """Table 1 of [1]_ as :class:`jaxterra.Soil` objects, keyed by (condition, device).

    Parameters
    ----------
    K_in : shear deformation modulus [in] to put in every soil (Table 1 gives none)
    """
    out = {}
    for r in read_table(SOILS_TABLE):
        out[(r["condition"], r["device"])] = Soil.from_imperial(
            c_psi=float(r["c_psi"]), phi_deg=float(r["phi_deg"]), k_c=float(r["k_c"]),
            k_phi=float(r["k_phi"]), n=float(r["n"]), K_in=K_in)
    return out


def m113_predictions() -> dict:
    """The authors' predicted tables (Figs. 8-10 of [1]_), keyed by (condition, device).

    Each value is a dict of numpy arrays: slip_pct, H_lb, DP_lb, DP_over_W, and scalars W_lb,
    Rc_lb.
    """
    rows = read_table(PREDICTIONS_TABLE)
    out = {}
    for key in dict.fromkeys((r["condition"], r["device"]) for r in rows):  # in file order
        sel = [r for r in rows if (r["condition"], r["device"]) == key]
        out[key] = {
            "W_lb": float(sel[0]["W_lb"]),
            "Rc_lb": float(sel[0]["Rc_lb"]),
            **{f: np.array([float(r[f]) for r in sel])
               for f in ("slip_pct", "H_lb", "DP_lb", "DP_over_W")},
        }
    return out


@jax.jit
def _fit_log_k(soil, track, load, slip, h_obs):
    def loss(log_k):
        h = thrust(soil.replace(K=jnp.exp(log_k)), track, load, slip)
        return jnp.sum((h / h_obs - 1.0) ** 2)

    grid = jnp.linspace(math.log(1e-4), math.log(2.0), 241)
    u = grid[jnp.argmin(jax.vmap(loss)(grid))]
    d1, d2 = jax.grad(loss), jax.grad(jax.grad(loss))

    def newton(_, u):
        h2 = d2(u)
        return jnp.where(h2 > 0, u - d1(u) / jnp.where(h2 > 0, h2, 1.0), u)

    return jax.lax.fori_loop(0, 8, newton, u)


def fit_track_shear_modulus(soil: Soil, track: Track, load, slip, thrust_measured):
    """K [m] that best fits eq. (2) to thrust-slip data, least squares on relative residuals.

    A log-spaced grid (K from 0.1 mm to 2 m) picks the start, then 8 Newton steps on log K with
    JAX derivatives refine it (one compiled function). H_max = A c + W tan phi is kept from
    ``soil``.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (its K is ignored)
    track : :class:`Track`
    load : W [N]
    slip : i [-], array
    thrust_measured : H [N], array like ``slip``

    Returns
    -------
    K : [m] (float)
    """
    u = _fit_log_k(soil, track, jnp.asarray(load), jnp.asarray(slip),
                   jnp.asarray(thrust_measured))
    return float(jnp.exp(u))


@jax.jit
def _fit_hmax_log_k(length, slip, h_obs, log_k0):
    def resid(u):
        h_max, log_k = u
        x = slip * length / jnp.exp(log_k)
        return h_max * slip_factor(x) / h_obs - 1.0

    # H is linear in H_max: for each K the best H_max is closed-form (variable projection)
    def best_hmax(log_k):
        g = slip_factor(slip * length / jnp.exp(log_k)) / h_obs
        return jnp.sum(g) / jnp.sum(g * g)

    def step(_, u):
        r = resid(u)
        jac = jax.jacfwd(resid)(u)
        jtj = jac.T @ jac + 1e-12 * jnp.eye(2)
        return u - jnp.linalg.solve(jtj, jac.T @ r)

    u0 = jnp.stack([best_hmax(log_k0), log_k0])
    return jax.lax.fori_loop(0, 20, step, u0)


def fit_track_thrust(length, slip, thrust_measured, K0=0.1):
    """H_max [same unit as the data] and K [m] fitting eq. (2) to thrust-slip data with both
    free (relative least squares, Gauss-Newton from H_max's closed-form best value at ``K0``).

    Shows how well eq. (2)'s shape alone can follow a printed H curve, whatever Table 1 says.

    Parameters
    ----------
    length : track contact length L [m]
    slip : i [-], array
    thrust_measured : H, array like ``slip``
    K0 : starting K [m]
    """
    u = _fit_hmax_log_k(jnp.asarray(length), jnp.asarray(slip), jnp.asarray(thrust_measured),
                        jnp.log(jnp.asarray(K0)))
    return float(u[0]), float(jnp.exp(u[1]))


def m113_comparison() -> list[dict]:
    """The M113 predictions of [1]_ recomputed with eqs. (1)-(4), side by side with the paper.

    For each (condition, device) the K of eq. (2) is fitted to the printed H
    (:func:`fit_track_shear_modulus`); Rc comes from eq. (3) with Table 1's values; bulldozing
    is left out, as the authors did.

    Returns
    -------
    list of dicts, one per printed slip value, with keys: condition, device, slip_pct, W_lb,
    K_in (fitted), H_lb / H_paper_lb, Rc_lb / Rc_paper_lb, sinkage_in, DP_over_W (eqs. 1-4,
    this K), DP_over_W_paper, DP_over_W_paper_Rc (our H with the authors' Rc), H_rel_error;
    and H_max_free_lb, K_free_in, H_rel_error_free of eq. (2) with H_max free too
    (:func:`fit_track_thrust`).
    """
    soils = m113_soils()
    preds = m113_predictions()
    track = m113_track()
    rows = []
    for cond in CONDITIONS:
        for dev in DEVICES:
            pr = preds[(cond, dev)]
            soil = soils[(cond, dev)]
            w = pr["W_lb"] * POUND_FORCE
            slip = pr["slip_pct"] / 100.0
            K = fit_track_shear_modulus(soil, track, w, slip, pr["H_lb"] * POUND_FORCE)
            h_max_free, k_free = fit_track_thrust(track.length, slip, pr["H_lb"], K0=K)
            h_free = h_max_free * np.asarray(slip_factor(jnp.asarray(slip) * track.length / k_free))
            s = soil.replace(K=K)
            h = np.asarray(thrust(s, track, w, jnp.asarray(slip))) / POUND_FORCE
            rc = float(compaction_resistance(s, track, w)) / POUND_FORCE
            z = float(sinkage(s, track, w)) / INCH
            for j, sp in enumerate(pr["slip_pct"]):
                rows.append({
                    "condition": cond, "device": dev, "slip_pct": float(sp),
                    "W_lb": pr["W_lb"], "K_in": K / INCH,
                    "H_lb": float(h[j]), "H_paper_lb": float(pr["H_lb"][j]),
                    "H_rel_error": float(h[j] / pr["H_lb"][j] - 1.0),
                    "H_max_free_lb": h_max_free, "K_free_in": k_free / INCH,
                    "H_rel_error_free": float(h_free[j] / pr["H_lb"][j] - 1.0),
                    "Rc_lb": rc, "Rc_paper_lb": pr["Rc_lb"], "sinkage_in": z,
                    "DP_over_W": float((h[j] - rc) / pr["W_lb"]),
                    "DP_over_W_paper": float(pr["DP_over_W"][j]),
                    "DP_over_W_paper_Rc": float((h[j] - pr["Rc_lb"]) / pr["W_lb"]),
                })
    return rows


def m113_curve(condition: str, device: str, K_in: float, slip_pct) -> np.ndarray:
    """DP/W [-] of the M113 track from eqs. (1)-(4) at any slips [%], Table 1's soil values and
    shear modulus ``K_in`` [in] (e.g. the fitted ``K_in`` of :func:`m113_comparison`)."""
    soil = m113_soils(K_in=K_in)[(condition, device)]
    w_lb = 3500.0 if condition == "wet" else 13000.0
    op = track_steady_state(soil, m113_track(), w_lb * POUND_FORCE,
                            jnp.asarray(slip_pct) / 100.0)
    return np.asarray(op.drawbar_pull) / (w_lb * POUND_FORCE)


def m113_summary(rows: list[dict] | None = None) -> list[dict]:
    """One line per (condition, device) of :func:`m113_comparison`: fitted K, H residuals,
    Rc ours/paper, DP/W residuals, and whether PSA predicts less DP than Bevameter there."""
    rows = m113_comparison() if rows is None else rows
    out = []
    for cond in CONDITIONS:
        for dev in DEVICES:
            sel = [r for r in rows if r["condition"] == cond and r["device"] == dev]
            other = [r for r in rows if r["condition"] == cond and r["device"] != dev]
            herr = np.array([r["H_rel_error"] for r in sel])
            herr_free = np.array([r["H_rel_error_free"] for r in sel])
            ddp = np.array([r["DP_over_W"] - r["DP_over_W_paper"] for r in sel])
            ddp_rc = np.array([r["DP_over_W_paper_Rc"] - r["DP_over_W_paper"] for r in sel])
            psa = sel if dev == "psa" else other
            bev = other if dev == "psa" else sel
            out.append({
                "condition": cond, "device": dev, "K_in": sel[0]["K_in"],
                "H_rms_rel_error": float(np.sqrt(np.mean(herr**2))),
                "H_max_rel_error": float(np.max(np.abs(herr))),
                "H_max_free_lb": sel[0]["H_max_free_lb"], "K_free_in": sel[0]["K_free_in"],
                "H_max_rel_error_free": float(np.max(np.abs(herr_free))),
                "Rc_lb": sel[0]["Rc_lb"], "Rc_paper_lb": sel[0]["Rc_paper_lb"],
                "sinkage_in": sel[0]["sinkage_in"],
                "DP_over_W_max_abs_error": float(np.max(np.abs(ddp))),
                "DP_over_W_max_abs_error_paper_Rc": float(np.max(np.abs(ddp_rc))),
                "psa_below_bevameter": bool(all(p["DP_over_W"] < b["DP_over_W"]
                                                for p, b in zip(psa, bev))),
            })
    return out


def m113_study(free=("c", "phi", "K"), max_iter: int = 60):
    """Fit the M113 track of Chang & Baker (1973) to the authors' predicted DP/W tables
    (Figs. 8-10; the measured curves exist only as figures), one fit per (moisture, device).

    The start and the fixed values are Table 1's soil for that curve (K = 1 in, Table 1 gives
    none); the track is :func:`m113_track`, loads 13 000 lb (moist, medium wet) and 3 500 lb
    (wet). Returns a list of dicts: condition, device, R^2 of DP, fitted values (NaN at a
    bound), Table 1 values, identifiability notes, and the batched FitResult under key
    "result" of the first row.
    """
    preds = m113_predictions()
    soils = m113_soils(K_in=1.0)
    track = m113_track()
    keys = [(c, d) for c in CONDITIONS for d in DEVICES if (c, d) in preds]
    tests = []
    for key in keys:
        p = preds[key]
        W = p["W_lb"] * POUND_FORCE
        tests.append(MeasuredTest(slip=p["slip_pct"] / 100.0, drawbar_pull=p["DP_lb"] * POUND_FORCE,
                                  load=W, gear=track, name=f"{key[0]} {key[1]}"))
    start = jax.tree_util.tree_map(lambda *x: jnp.asarray(x, jnp.result_type(float)),
                                   *[soils[k] for k in keys])
    res = fit_batch(tests, free, start=start, quantities=("drawbar_pull",), max_iter=max_iter)
    out = []
    for k, key in enumerate(keys):
        one = res[k]
        d = {"condition": key[0], "device": key[1], "r2": float(one.r2("drawbar_pull")),
             "status": one.status_text, "notes": one.identifiability()}
        for name in one.names:
            d[name] = one.value(name)
            d[f"{name}_table"] = float(getattr(soils[key], name))
        out.append(d)
    if out:
        out[0]["result"] = res
    return out
