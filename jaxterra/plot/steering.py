"""Figures for a steered wheel: drawbar pull F_x and lateral force F_y against the slip angle.

Matplotlib's object API; every function returns the :class:`matplotlib.figure.Figure`.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["forces_against_slip_angle"]


def forces_against_slip_angle(grid, slip_angles, slips, *, measured=None, normalise=True,
                              title=None) -> Figure:
    """F_x and F_y (over the load by default) against the slip angle [deg], one curve per slip.

    Points whose solve did not converge are left out and counted in the title.

    Parameters
    ----------
    grid : a :class:`jaxterra.OperatingPoint` of shape (len(slips), len(slip_angles)), from
        ``jaxterra.performance_curve(..., slips, slip_angle=slip_angles)``
    slip_angles : beta [rad], 1-D
    slips : i [-], 1-D (one curve each)
    measured : optional dict with arrays ``slip_angle`` [rad], ``slip`` [-], ``drawbar_pull``
        [N], ``lateral_force`` [N] and ``load`` [N] of measured points, drawn as markers in the
        colour of the nearest model slip
    normalise : plot F / W [-] (True) or F [N]
    title : optional figure title
    """
    from .. import status

    deg = np.degrees(np.asarray(slip_angles, dtype=float))
    slips = np.asarray(slips, dtype=float)
    load = np.asarray(grid.load, dtype=float)
    ok = np.asarray(grid.status) == status.CONVERGED
    scale = load if normalise else np.ones_like(load)
    fig = Figure(figsize=(10.0, 4.0), layout="constrained")
    axes = fig.subplots(1, 2, sharex=True)
    colours = [f"C{k % 10}" for k in range(len(slips))]
    for ax, name, label in ((axes[0], "drawbar_pull", "F_x"),
                            (axes[1], "lateral_force", "F_y")):
        value = np.asarray(getattr(grid, name), dtype=float) / scale
        for k, s in enumerate(slips):
            y = np.where(ok[k], value[k], np.nan)
            ax.plot(deg, y, color=colours[k], label=f"model, i = {s:.2f}")
        if measured is not None:
            m_slip = np.asarray(measured["slip"], dtype=float)
            nearest = np.argmin(np.abs(m_slip[:, None] - slips[None, :]), axis=1)
            m_val = np.asarray(measured[name], dtype=float)
            if normalise:
                m_val = m_val / np.asarray(measured["load"], dtype=float)
            m_deg = np.degrees(np.asarray(measured["slip_angle"], dtype=float))
            for k in range(len(slips)):
                sel = nearest == k
                if np.any(sel):
                    ax.plot(m_deg[sel], m_val[sel], "o", color=colours[k], ms=4, alpha=0.7,
                            label="measured" if k == 0 else None)
        ax.axhline(0.0, color="0.6", lw=0.8)
        ax.set_xlabel("slip angle $\\beta$ [deg]")
        ax.set_ylabel(f"${label}$ / W [-]" if normalise else f"${label}$ [N]")
    axes[1].legend(fontsize="small")
    failed = int(ok.size - ok.sum())
    note = f" ({failed} of {ok.size} points not converged)" if failed else ""
    fig.suptitle((title or "steered wheel: drawbar pull and lateral force") + note)
    return fig
