"""Figures of slip sinkage: DP/W and sinkage against slip, plain vs slip-sinkage model."""

from __future__ import annotations

from collections.abc import Sequence

import jax.numpy as jnp
import numpy as np

from .. import catalogue
from ..contact.slip_sinkage import DingSlipSinkage, SlipSinkageCoefficient
from ..gear import RigidWheel
from ..soil import check_range
from ..steady import performance_curve

__all__ = ["slip_sinkage_curves"]


def slip_sinkage_curves(
    soil_name: str = "lete_sand",
    K: float = 0.0115,
    radius: float = 0.3,
    width: float = 0.15,
    loads: Sequence[float] = (1500.0,),
    n1: Sequence[float] = (0.2, 0.5),
    slip_sinkage: Sequence[float] = (1.0,),
    slips=None,
):
    """DP/W and sinkage against slip of a rigid wheel on a catalogue soil: the plain
    Wong-Reece model beside :class:`jaxterra.slip_sinkage.DingSlipSinkage` (n(i) = n0 + n1 ``|i|``,
    Ding et al. 2011) and :class:`jaxterra.slip_sinkage.SlipSinkageCoefficient`
    (K_s = 1 + a ``|i|``).

    Parameters
    ----------
    soil_name : :mod:`jaxterra.catalogue` entry (default Wong's LETE sand)
    K : shear deformation modulus [m] (the catalogue publishes none for Wong's entries)
    radius, width : rigid wheel r, b [m]
    loads : W [N], > 0: one curve per load and model (solid, dashed, ... by load)
    n1 : values of the Ding exponent slope n1 [-] to draw
    slip_sinkage : values of the slip-sinkage coefficient a [-] to draw
    slips : slips [-] (default 0 to 0.9)

    Returns
    -------
    matplotlib.figure.Figure with two axes, DP/W and sinkage [mm] against slip [%].
    """
    from matplotlib.figure import Figure

    loads = np.atleast_1d(np.asarray(loads, float))
    check_range("slip_sinkage_curves", "loads", loads, lo=0.0, lo_open=True, unit="[N]")
    soil = catalogue.soil(soil_name, K=K, width=width)
    gear = RigidWheel(radius=radius, width=width)
    slips = jnp.linspace(0.0, 0.9, 46) if slips is None else jnp.asarray(slips)
    w = jnp.asarray(loads)
    curves = [("plain Wong-Reece", performance_curve(soil, gear, w, slips), "k")]
    for k, v in enumerate(n1):
        curves.append((f"Ding n1 = {v:g}",
                       performance_curve(soil.replace(n1=v), gear, w, slips,
                                         distribution=DingSlipSinkage()), f"C{k}"))
    for k, v in enumerate(slip_sinkage):
        curves.append((f"K_s = 1 + {v:g}|i|",
                       performance_curve(soil.replace(slip_sinkage=v), gear, w, slips,
                                         distribution=SlipSinkageCoefficient()),
                       f"C{len(n1) + k}"))
    fig = Figure(figsize=(9.6, 4.0), layout="constrained")
    ax_dp, ax_z = fig.subplots(1, 2)
    pct = 100 * np.asarray(slips)
    styles = ("-", "--", ":", "-.")
    from ._units import failed_note

    for label, op, color in curves:
        ok = np.asarray(op.status) == 0
        note = failed_note(op.status)
        label = f"{label} ({note})" if note else label
        dp = np.where(ok, np.asarray(op.drawbar_pull) / loads[:, None], np.nan)
        z = np.where(ok, 1e3 * np.asarray(op.sinkage), np.nan)
        for j, load in enumerate(loads):
            lab = label if len(loads) == 1 else f"{label}, W = {load:g} N"
            ls = styles[j % len(styles)]
            ax_dp.plot(pct, dp[j], ls=ls, color=color, label=lab)
            ax_z.plot(pct, z[j], ls=ls, color=color, label=lab)
    ax_dp.set_xlabel("slip [%]")
    ax_dp.set_ylabel("drawbar pull / load DP/W [-]")
    ax_z.set_xlabel("slip [%]")
    ax_z.set_ylabel("sinkage [mm]")
    ax_dp.axhline(0.0, color="0.7", lw=0.8)
    ax_dp.legend(fontsize="small")
    fig.suptitle(f"{soil_name}, rigid wheel r = {radius:g} m, b = {width:g} m")
    return fig
