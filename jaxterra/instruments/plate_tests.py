"""Plate-sinkage tests of real data: trials, cleaning that reports what it removed, and the
Bekker moduli with intervals from a bootstrap over trials.

Real plate tests repeat each plate several times; the soil differs from one trial to the next
(preparation, density, moisture), so readings of one trial share a deviation and the scatter
between trials, not that of the readings about a curve, sets what is known (std of log p
between trials is commonly 0.2-0.5). :func:`plate_reduction` therefore

1. cleans each trial (:func:`clean_trial`: repeated readouts, glitches, the unloading branch,
   a zero offset of the sinkage readout) and lists what it removed;
2. fits p = (k_c/b + k_phi) z^n to all cleaned readings (Gauss-Newton on log p, as
   :func:`jaxterra.instruments.bevameter`);
3. resamples whole trials with replacement within each plate width (the bootstrap over
   clusters [1]), refits, and takes percentile 95 % intervals;
4. calls k_c determined only when its bootstrap interval excludes 0 and k_c/b_max is at least
   ``min_share`` of k_phi, and flags negative moduli (no soil has them: the plates do not
   separate k_c from k_phi).

Units are checked: sinkage beyond 1 m (mm passed as m) or pressures all below 200 Pa (kPa
passed as Pa) raise a ValueError that says so; :func:`check_moduli_units` does the same for
moduli given in kN units.

References
----------
.. [1] Davison, A. C. and Hinkley, D. V. (1997). Bootstrap Methods and their Application.
       Cambridge University Press, section 3.8 (hierarchical data: resample the top level).
.. [2] Bekker, M. G. (1969). Introduction to Terrain-Vehicle Systems. Univ. of Michigan Press.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from .._checks import check_range
from ..laws.pressure_sinkage import bekker

__all__ = ["PlateTrial", "plate_trials", "remove_zero_offset", "remove_glitches",
           "remove_repeated_readouts", "loading_branch", "clean_trial", "plate_reduction",
           "PlateReduction", "check_moduli_units"]


@dataclasses.dataclass(frozen=True)
class PlateTrial:
    """One plate-sinkage trial: readings in the order they were taken.

    Attributes
    ----------
    width : plate width b [m] (Bekker's smaller dimension; a circular plate's radius or
        diameter, consistently)
    sinkage : z [m] per reading; pressure : p [Pa] per reading
    trial : the trial's id (label)
    """

    width: float
    sinkage: np.ndarray
    pressure: np.ndarray
    trial: object = 0

    def keep(self, mask) -> PlateTrial:
        return dataclasses.replace(self, sinkage=self.sinkage[mask], pressure=self.pressure[mask])


def _check_units(z, p, where="plate test"):
    if np.nanmax(np.abs(z)) > 1.0:
        raise ValueError(f"{where}: sinkage up to {np.nanmax(np.abs(z)):.4g} m: plate tests "
                         "sink centimetres, not metres; is the sinkage in mm? Pass it in m")
    if np.nanmax(p) < 200.0:
        raise ValueError(f"{where}: pressures all below 200 Pa (max {np.nanmax(p):.4g}): is the "
                         "pressure in kPa? Pass it in Pa")


def plate_trials(width, sinkage, pressure, trial) -> list[PlateTrial]:
    """Readings grouped into trials (by ``trial`` id, each trial one plate width), in the
    order of first appearance; arrays of equal length (a scalar width or trial applies to
    every reading), SI units (checked: sinkage [m], pressure [Pa], width [m])."""
    z, p = (np.asarray(a, float).ravel() for a in (sinkage, pressure))
    b = np.broadcast_to(np.asarray(width, float), np.shape(z)).ravel() \
        if np.ndim(width) == 0 else np.asarray(width, float).ravel()
    ids = np.asarray(trial).ravel() if np.ndim(trial) else np.full(z.size, trial)
    if not (b.size == z.size == p.size == ids.size):
        raise ValueError(f"plate_trials: width, sinkage, pressure and trial have lengths "
                         f"{b.size}, {z.size}, {p.size}, {ids.size}; they must be equal")
    check_range("plate_trials", "width", b, lo=0.0, lo_open=True, unit="[m]")
    if not (np.all(np.isfinite(z)) and np.all(np.isfinite(p))):
        raise ValueError("plate_trials: sinkage and pressure must be finite")
    _check_units(z, p, "plate_trials")
    out = []
    for t in dict.fromkeys(ids.tolist()):
        sel = ids == t
        widths = np.unique(b[sel])
        if widths.size != 1:
            raise ValueError(f"plate_trials: trial {t!r} has several plate widths {widths}")
        out.append(PlateTrial(float(widths[0]), z[sel], p[sel], t))
    return out


# ----------------------------------------------------------------------------- cleaning
def remove_repeated_readouts(trial: PlateTrial) -> tuple[PlateTrial, list[str]]:
    """Drop readings whose sinkage repeats the previous reading's exactly (a readout that
    did not update; the first of each run is kept)."""
    z = trial.sinkage
    rep = np.concatenate([[False], z[1:] == z[:-1]])
    notes = ([f"trial {trial.trial}: {int(rep.sum())} repeated readouts removed"]
             if rep.any() else [])
    return trial.keep(~rep), notes


def remove_glitches(trial: PlateTrial, factor: float = 8.0) -> tuple[PlateTrial, list[str]]:
    """Drop readings whose sinkage leaves the running median of 5 by more than ``factor``
    times the median step (plus 1 mm): single-reading jumps of the readout."""
    z = trial.sinkage
    n = z.size
    if n < 5:
        return trial, []
    pad = np.pad(z, 2, mode="edge")
    med = np.median(np.lib.stride_tricks.sliding_window_view(pad, 5), axis=1)
    step = np.median(np.abs(np.diff(z))) if n > 1 else 0.0
    bad = np.abs(z - med) > factor * step + 1e-3
    notes = ([f"trial {trial.trial}: {int(bad.sum())} glitches removed (sinkage off the "
              f"running median by up to {np.max(np.abs(z - med)[bad]) * 1e3:.0f} mm)"]
             if bad.any() else [])
    return trial.keep(~bad), notes


def loading_branch(trial: PlateTrial) -> tuple[PlateTrial, list[str]]:
    """Keep the loading branch: readings up to the largest pressure, each deeper than every
    earlier one (unloading and rebound removed)."""
    p, z = trial.pressure, trial.sinkage
    k = int(np.argmax(p))
    keep = np.arange(z.size) <= k
    deeper = np.concatenate([[True], z[1:] > np.maximum.accumulate(z)[:-1]])
    keep &= deeper & (p > 0)
    notes = ([f"trial {trial.trial}: {int((~keep).sum())} readings off the loading branch "
              "removed"] if (~keep).any() else [])
    return trial.keep(keep), notes


def _line_rss(log_z, log_p):
    A = np.stack([np.ones_like(log_z), log_z], 1)
    coef, *_ = np.linalg.lstsq(A, log_p, rcond=None)
    return float(np.sum((log_p - A @ coef) ** 2)), coef


def remove_zero_offset(trial: PlateTrial, tol: float = 5e-4) -> tuple[PlateTrial, list[str]]:
    """Remove a zero offset z_0 of the sinkage readout: the z_0 for which log p is most
    nearly linear in log(z - z_0) (a power law from the true surface), found by golden
    section on [-z_max, 0.95 z_min]; applied when ``|z_0|`` > ``tol`` [m]. Readings at or above
    the surface after the shift are dropped."""
    z, p = trial.sinkage, trial.pressure
    ok = p > 0
    if ok.sum() < 4:
        return trial, []
    zz, lp = z[ok], np.log(p[ok])

    def rss(z0):
        d = zz - z0
        if np.any(d <= 0):
            return math.inf
        return _line_rss(np.log(d), lp)[0]

    a, b = -float(np.max(zz)), 0.95 * float(np.min(zz))
    g = (math.sqrt(5.0) - 1.0) / 2.0
    c, d = b - g * (b - a), a + g * (b - a)
    for _ in range(80):
        if rss(c) < rss(d):
            b, d = d, c
            c = b - g * (b - a)
        else:
            a, c = c, d
            d = a + g * (b - a)
    z0 = 0.5 * (a + b)
    if abs(z0) <= tol or rss(z0) >= rss(0.0):
        return trial, []
    shifted = dataclasses.replace(trial, sinkage=z - z0)
    shifted = shifted.keep(shifted.sinkage > 0)
    return shifted, [f"trial {trial.trial}: zero offset of {z0 * 1e3:.2f} mm removed from the "
                     "sinkage"]


def clean_trial(trial: PlateTrial) -> tuple[PlateTrial, list[str]]:
    """All cleaning steps in order (repeated readouts, glitches, loading branch, zero offset)
    and the list of what each removed."""
    notes: list[str] = []
    for step in (remove_repeated_readouts, remove_glitches, loading_branch, remove_zero_offset):
        trial, n = step(trial)
        notes += n
    return trial, notes


# ----------------------------------------------------------------------------- reduction
def _solve(inv_b, log_z, log_p, steps=30):
    """(k_c, k_phi, n) minimising sum (log p - log(k_c/b + k_phi) - n log z)^2: the linear
    two-step start (one log k per width, then k_j = k_c/b_j + k_phi), then Levenberg-Marquardt
    in (k_c/k_s, k_phi/k_s, n), k_s the start's mean modulus. NaN when k <= 0 throughout."""
    widths = np.unique(inv_b)
    onehot = (inv_b[:, None] == widths[None, :]).astype(float)
    coef, *_ = np.linalg.lstsq(np.concatenate([onehot, log_z[:, None]], 1), log_p, rcond=None)
    k_j = np.exp(coef[:-1])
    (kc, kphi), *_ = np.linalg.lstsq(np.stack([widths, np.ones_like(widths)], 1), k_j,
                                     rcond=None)
    ks = float(np.mean(k_j))
    th = np.array([kc / ks, kphi / ks, coef[-1]])

    def resid(t):
        k = t[0] * inv_b + t[1]
        return log_p - np.log(np.maximum(k, 1e-300)) - t[2] * log_z - math.log(ks), k

    lam = 1e-3
    r, k = resid(th)
    if np.any(k <= 0):
        th = np.array([0.0, 1.0, coef[-1]])
        r, k = resid(th)
    for _ in range(steps):
        J = -np.stack([inv_b / k, 1.0 / k, log_z], 1)
        A = J.T @ J
        step = np.linalg.solve(A + lam * np.diag(np.diag(A) + 1e-12), -J.T @ r)
        r_new, k_new = resid(th + step)
        if np.all(k_new > 0) and np.sum(r_new**2) < np.sum(r**2):
            th, r, k, lam = th + step, r_new, k_new, lam * 0.3
        else:
            lam *= 10.0
    return np.array([th[0] * ks, th[1] * ks, th[2]]), r


@dataclasses.dataclass(frozen=True)
class PlateReduction:
    """Bekker moduli from repeated plate tests with bootstrap intervals over trials.

    Attributes
    ----------
    k_c : [N/m^(n+1)], or None when not determined; k_phi : [N/m^(n+2)]; n : [-]
    estimate : (k_c, k_phi, n) as fitted (k_c even when not determined)
    ci95 : percentile 95 % intervals of (k_c, k_phi, n) from the bootstrap over trials
    k_c_determined : its interval excludes 0 and k_c/b_max >= min_share k_phi
    reason : why k_c is not determined ("" when it is)
    flags : negative moduli and other warnings, in words
    removed : what the cleaning removed, per trial, in words
    n_trials : trials per plate width, ``{width: count}``
    between_trial_sd : [-] standard deviation of the trials' mean log residual (the scatter
        between trials)
    rms : root mean square of the log residuals of all readings [-]
    boot : the bootstrap estimates, shape (n_boot, 3)
    """

    k_c: float | None
    k_phi: float
    n: float
    estimate: tuple
    ci95: tuple
    k_c_determined: bool
    reason: str
    flags: tuple
    removed: tuple
    n_trials: dict
    between_trial_sd: float
    rms: float
    boot: np.ndarray

    def __str__(self) -> str:
        kc = (f"k_c = {self.k_c:.4g} [{self.ci95[0][0]:.4g}, {self.ci95[0][1]:.4g}] N/m^(n+1)"
              if self.k_c_determined else f"k_c not determined ({self.reason})")
        lines = [f"{kc}; k_phi = {self.k_phi:.4g} [{self.ci95[1][0]:.4g}, "
                 f"{self.ci95[1][1]:.4g}] N/m^(n+2); n = {self.n:.3f} [{self.ci95[2][0]:.3f}, "
                 f"{self.ci95[2][1]:.3f}] (95 %, bootstrap over trials)",
                 f"trials per width: {self.n_trials}; scatter between trials (sd of log p) "
                 f"{self.between_trial_sd:.3f}"]
        lines += [f"flag: {f}" for f in self.flags]
        lines += [f"cleaning: {r}" for r in self.removed]
        return "\n".join(lines)


def _stack(trials):
    inv_b = np.concatenate([np.full(t.sinkage.size, 1.0 / t.width) for t in trials])
    log_z = np.concatenate([np.log(t.sinkage) for t in trials])
    log_p = np.concatenate([np.log(t.pressure) for t in trials])
    return inv_b, log_z, log_p


def _verdict(est, ci, widths, min_share):
    k_c, k_phi, _ = est
    reasons, flags = [], []
    if ci[0][0] <= 0.0 <= ci[0][1]:
        reasons.append("its 95 % interval over trials contains 0")
    if abs(k_c) / max(widths) < min_share * abs(k_phi):
        reasons.append(f"k_c/b_max is {abs(k_c) / max(widths) / abs(k_phi):.1%} of k_phi, "
                       f"below {min_share:.0%}")
    if k_c < 0:
        flags.append(f"k_c = {k_c:.4g} is negative: no soil has a negative modulus; the plate "
                     "widths do not separate k_c from k_phi")
    if k_phi < 0:
        flags.append(f"k_phi = {k_phi:.4g} is negative: no soil has a negative modulus")
    if ci[1][0] < 0 and k_phi >= 0:
        flags.append("the interval of k_phi reaches negative values")
    return reasons, flags


def plate_reduction(trials, *, clean=True, n_boot=400, seed=0, min_share=0.1) -> PlateReduction:
    """k_c, k_phi and n from repeated plate tests, intervals by a bootstrap over trials.

    Parameters
    ----------
    trials : :class:`PlateTrial` objects (see :func:`plate_trials`), at least two widths and
        two trials per width
    clean : apply :func:`clean_trial` to each trial first (default True)
    n_boot : bootstrap replicates (trials resampled with replacement within each width)
    seed : seed of the resampling
    min_share : k_c/b_max must reach this share of k_phi for k_c to be reported

    Returns
    -------
    :class:`PlateReduction`
    """
    trials = list(trials)
    removed: list[str] = []
    if clean:
        cleaned = []
        for t in trials:
            c, notes = clean_trial(t)
            cleaned.append(c)
            removed += notes
        trials = cleaned
    for t in trials:
        _check_units(t.sinkage, t.pressure, f"plate_reduction, trial {t.trial}")
        if t.sinkage.size < 2 or np.any(t.sinkage <= 0) or np.any(t.pressure <= 0):
            raise ValueError(f"plate_reduction: trial {t.trial} needs >= 2 readings with "
                             "sinkage > 0 and pressure > 0")
    by_width: dict = {}
    for t in trials:
        by_width.setdefault(t.width, []).append(t)
    if len(by_width) < 2 or min(len(v) for v in by_width.values()) < 2:
        raise ValueError("plate_reduction needs at least two plate widths with at least two "
                         f"trials each, got {({w: len(v) for w, v in by_width.items()})}")
    est, resid = _solve(*_stack(trials))
    rng = np.random.default_rng(seed)
    boot = np.empty((n_boot, 3))
    groups = list(by_width.values())
    for k in range(n_boot):
        sample = [g[j] for g in groups for j in rng.integers(0, len(g), len(g))]
        boot[k] = _solve(*_stack(sample))[0]
    lo, hi = np.nanpercentile(boot, [2.5, 97.5], axis=0)
    ci = tuple((float(a), float(b)) for a, b in zip(lo, hi))
    reasons, flags = _verdict(est, ci, list(by_width), min_share)
    sizes = np.cumsum([t.sinkage.size for t in trials])[:-1]
    means = [float(np.mean(r)) for r in np.split(resid, sizes)]
    determined = not reasons
    return PlateReduction(
        k_c=float(est[0]) if determined else None, k_phi=float(est[1]), n=float(est[2]),
        estimate=tuple(float(v) for v in est), ci95=ci, k_c_determined=determined,
        reason="; ".join(reasons), flags=tuple(flags), removed=tuple(removed),
        n_trials={w: len(v) for w, v in by_width.items()},
        between_trial_sd=float(np.std(means, ddof=1)),
        rms=float(np.sqrt(np.mean(resid**2))), boot=boot)


def check_moduli_units(k_c, k_phi, n, width) -> None:
    """Raise when Bekker moduli look like kN units passed as SI: the pressure at a sinkage of
    a tenth of the width, (k_c/b + k_phi) (b/10)^n, below 500 Pa (no soil carries a plate so
    little; moduli in kN/m^(n+1), kN/m^(n+2) give pressures 1000 times too small)."""
    b = float(width)
    p = float(bekker(0.1 * b, b, k_c, k_phi, n))
    if not p >= 500.0:
        raise ValueError(f"moduli k_c = {k_c!r}, k_phi = {k_phi!r} give {p:.3g} Pa at a sinkage "
                         f"of {0.1 * b:g} m under a {b:g} m plate: are they in kN/m^(n+1) and "
                         "kN/m^(n+2)? Pass them in N/m^(n+1) and N/m^(n+2)")
