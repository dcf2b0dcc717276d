"""Figures for tracked running gear: the M113 case of Chang & Baker (1973)."""

from __future__ import annotations

import numpy as np

__all__ = ["m113_drawbar_pull"]


def m113_drawbar_pull(rows=None, fig=None):
    """M113 DP/W against slip, Bevameter vs Penetro-Shear values, three moistures (one row of
    three panels).

    Lines: eqs. (1)-(4) of Chang & Baker (1973) with Table 1's values and the per-curve fitted K
    (:func:`jaxterra.seeds.chang_baker.m113_comparison`,
    :func:`jaxterra.seeds.chang_baker.m113_curve`); markers: the authors' predicted tables.

    Parameters
    ----------
    rows : output of :func:`jaxterra.seeds.chang_baker.m113_comparison` (computed when None)
    fig : an existing :class:`matplotlib.figure.Figure` to draw into (new one when None)

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.figure import Figure

    from ..seeds.chang_baker import CONDITIONS, m113_comparison, m113_curve

    rows = m113_comparison() if rows is None else rows
    fig = Figure(figsize=(12, 4), layout="constrained") if fig is None else fig
    axes = fig.subplots(1, 3, sharey=True)
    styles = {"bevameter": ("C0", "o", "Bevameter"), "psa": ("C3", "s", "Penetro-Shear")}
    for ax, cond in zip(axes, CONDITIONS):
        for dev, (color, marker, label) in styles.items():
            sel = [r for r in rows if r["condition"] == cond and r["device"] == dev]
            slip = np.array([r["slip_pct"] for r in sel])
            fine = np.linspace(0.0, 80.0, 161)
            ax.plot(fine, m113_curve(cond, dev, sel[0]["K_in"], fine), color=color,
                    label=f"{label}: eqs. 1-4, K = {sel[0]['K_in']:.1f} in")
            ax.plot(slip, [r["DP_over_W_paper"] for r in sel], color=color, marker=marker,
                    linestyle="none", mfc="none", label=f"{label}: Chang & Baker (1973)")
        w = rows[[r["condition"] for r in rows].index(cond)]["W_lb"]
        ax.set_title(f"Detroit loam, {cond.replace('_', ' ')} (W = {w:.0f} lb)")
        ax.set_xlabel("slip i [%]")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    axes[0].set_ylabel("DP / W [-]")
    return fig
