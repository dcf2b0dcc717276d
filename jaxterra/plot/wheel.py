"""Figures for wheels and tires: stresses under the wheel, drawbar pull against slip.

Matplotlib's object API; every function returns the :class:`matplotlib.figure.Figure`.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["stress_distribution", "drawbar_pull_curve"]


def _axes(ax, figsize):
    if ax is None:
        fig = Figure(figsize=figsize, layout="constrained")
        return fig, fig.add_subplot()
    return ax.figure, ax


def stress_distribution(soil, gear, sinkage, slip, *, c1=0.43, c2=0.32, exit_angle=0.0,
                        points=400, ax=None, label=None) -> Figure:
    """Normal stress sigma and shear stress tau [kPa] against the angle theta [deg] under a wheel.

    Wong-Reece distribution (:func:`jaxterra.wong_reece_stresses`), capped at P' for a
    :class:`jaxterra.FlexibleTire`.

    Parameters
    ----------
    soil : :class:`jaxterra.Soil` (scalar fields)
    gear : :class:`jaxterra.RigidWheel` or :class:`jaxterra.FlexibleTire`
    sinkage : z0 of the (undeflected) rim [m]
    slip : i [-]
    c1, c2, exit_angle : see :class:`jaxterra.WongReece`
    points : number of angles plotted
    ax : optional Axes to draw into
    label : optional prefix of the legend entries
    """
    import jax.numpy as jnp

    from ..contact.geometry import entry_angle
    from ..contact.wong_reece import wong_reece_stresses

    theta1 = float(entry_angle(gear.radius, sinkage))
    theta = jnp.linspace(exit_angle, theta1, points)
    sigma, tau = wong_reece_stresses(soil, gear, theta, sinkage, slip, c1=c1, c2=c2,
                                     exit_angle=exit_angle)
    fig, ax = _axes(ax, (6.0, 4.0))
    deg = np.degrees(np.asarray(theta))
    prefix = f"{label}: " if label else ""
    ax.plot(deg, np.asarray(sigma) / 1e3, label=f"{prefix}normal stress $\\sigma$")
    ax.plot(deg, np.asarray(tau) / 1e3, "--", label=f"{prefix}shear stress $\\tau$")
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("angle from the vertical $\\theta$ [deg] (rear  <-  ->  front)")
    ax.set_ylabel("stress [kPa]")
    ax.set_title(f"stress under the wheel: z0 = {1e3 * float(sinkage):.1f} mm, "
                 f"slip = {float(slip):.2f}")
    ax.legend()
    return fig


def drawbar_pull_curve(curves, *, ax=None, efficiency=False) -> Figure:
    """DP/W [-] against slip [-] for one or several performance curves.

    Points whose solve did not converge are left out and counted in the legend ("3 of 21
    points not converged (buried: 3)"). The tractive efficiency DP v / (T omega) is drawn only
    where it is defined, DP > 0 (so in [0, 1]); its axis spans [0, 1].

    Parameters
    ----------
    curves : a :class:`jaxterra.OperatingPoint` from :func:`jaxterra.performance_curve`
        (1-D along slip), or a dict {label: OperatingPoint}
    ax : optional Axes to draw into
    efficiency : also plot the tractive efficiency on a second y axis
    """
    from ._units import defined_efficiency, failed_note

    if not isinstance(curves, dict):
        curves = {None: curves}
    fig, ax = _axes(ax, (6.0, 4.0))
    ax2 = ax.twinx() if efficiency else None
    notes = []
    for label, op in curves.items():
        slip = np.asarray(op.slip)
        dpw = np.asarray(op.drawbar_pull) / np.asarray(op.load)
        ok = np.asarray(op.status) == 0
        note = failed_note(op.status)
        if note:
            notes.append(f"{label}: {note}" if label is not None else note)
            label = f"{label} ({note})" if label is not None else note
        line, = ax.plot(slip[ok], dpw[ok], "o-", ms=3, label=label)
        if ax2 is not None:
            eta = defined_efficiency(op.tractive_efficiency, op.drawbar_pull)
            ax2.plot(slip[ok], eta[ok], ":", color=line.get_color())
    ax.axhline(0.0, color="0.6", lw=0.8)
    ax.set_xlabel("slip i [-]")
    ax.set_ylabel("drawbar pull / load DP/W [-]")
    if ax2 is not None:
        ax2.set_ylabel("tractive efficiency (dotted, where DP > 0) [-]")
        ax2.set_ylim(0.0, 1.0)
    if any(label is not None for label in curves) or notes:
        ax.legend(fontsize="small")
    return fig
