"""Figures of a fit: measured vs fitted curves, and the correlation matrix of the parameters."""

from __future__ import annotations

import numpy as np

__all__ = ["plot_fit", "plot_correlation"]

_LABELS = {"drawbar_pull": "DP / W [-]", "sinkage": "sinkage [mm]", "torque": "T / (W r) [-]",
           "lateral_force": "F_y / W [-]"}


def _scaled(test, q, values):
    v = np.asarray(values, float)
    if q in ("drawbar_pull", "lateral_force"):
        return v / np.asarray(test.load, float)
    if q == "sinkage":
        return v * 1e3
    return v / (np.asarray(test.load, float) * float(test.length_scale))


def plot_fit(result, tests, *, model=None, points: int = 61, labels=None):
    """Measured points and fitted curves against slip, one panel per fitted quantity.

    Parameters
    ----------
    result : a single :class:`jaxterra.fit.FitResult`
    tests : the MeasuredTest (or sequence) that was fitted
    model : the model to draw with (default the fit's own, ``result.model``; else
        :class:`jaxterra.fit.SteadyModel`)
    points : slips on the fitted curve
    labels : one legend label per test

    Returns
    -------
    matplotlib Figure
    """
    from matplotlib.figure import Figure

    from ..fit import MeasuredTest, steady_model

    if isinstance(tests, MeasuredTest):
        tests = [tests]
    if model is None:
        model = getattr(result, "model", None)
    model = steady_model() if model is None else model
    if isinstance(model, tuple):
        model = model[0]
    qs = list(result.quantities)
    fig = Figure(figsize=(4.2 * len(qs), 3.4), layout="constrained")
    axes = fig.subplots(1, len(qs), squeeze=False)[0]
    for k, t in enumerate(tests):
        s = np.asarray(t.slip)
        lo, hi = float(np.min(s)), float(np.max(s))
        grid = np.linspace(lo, hi, points)
        load = float(np.mean(np.asarray(t.load)))
        alpha = None if t.slip_angle is None else float(np.mean(np.asarray(t.slip_angle)))
        fine = MeasuredTest(slip=grid, drawbar_pull=np.zeros(points), load=load, gear=t.gear,
                            length_scale=t.length_scale, sinkage_scale=t.sinkage_scale,
                            slip_angle=alpha)
        pred = model(result.params, fine)
        lab = labels[k] if labels is not None else (t.name or f"test {k + 1}")
        for ax, q in zip(axes, qs):
            meas = np.asarray(getattr(t, q))
            ok = np.isfinite(meas)
            line = ax.plot(grid * 100, _scaled(fine, q, getattr(pred, q)), "-", label=lab)[0]
            ax.plot(s[ok] * 100, _scaled(t, q, meas)[ok], "o", color=line.get_color(), ms=4)
    for ax, q in zip(axes, qs):
        k = qs.index(q)
        ax.set_xlabel("slip [%]")
        ax.set_ylabel(_LABELS[q])
        ax.set_title(f"{q.replace('_', ' ')}: R$^2$ = {float(np.asarray(result.r_squared)[k]):.4f}",
                     fontsize=9)
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    fig.suptitle("measured (points) and fitted (lines)", fontsize=10)
    return fig


def plot_correlation(result):
    """The correlation matrix of the fitted parameters (NaN rows: parameters at a bound).

    Returns
    -------
    matplotlib Figure
    """
    from matplotlib.figure import Figure

    corr = np.asarray(result.correlation, float)
    names = list(result.names)
    p = len(names)
    fig = Figure(figsize=(1.0 + 0.75 * p, 0.6 + 0.7 * p), layout="constrained")
    ax = fig.subplots()
    im = ax.imshow(np.ma.masked_invalid(corr), vmin=-1, vmax=1, cmap="RdBu_r")
    ax.set_xticks(range(p), names, rotation=45)
    ax.set_yticks(range(p), names)
    for i in range(p):
        for j in range(p):
            txt = "at bound" if not np.isfinite(corr[i, j]) else f"{corr[i, j]:.2f}"
            ax.text(j, i, txt if np.isfinite(corr[i, j]) or i == j else "", ha="center",
                    va="center", fontsize=7)
    fig.colorbar(im, ax=ax, label="correlation")
    ax.set_title(f"condition number {float(result.condition_number):.3g}", fontsize=9)
    return fig
