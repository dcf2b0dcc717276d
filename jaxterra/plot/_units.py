"""Units and meanings of the quantities the figures and the command line show.

One table for the axis labels of :mod:`jaxterra.plot` and the column headers the ``jaxterra``
command writes (``name [unit]``), and the one rule for efficiencies: a tractive efficiency
eta = DP v / (T omega) is defined only where drawbar pull and input power are positive, so it
lies in [0, 1]; anywhere else it is shown as missing (NaN), never as a negative number.
"""

from __future__ import annotations

import numpy as np

__all__ = ["UNITS", "unit_of", "label", "defined_efficiency", "failed_note"]

#: quantity name -> (unit, meaning). Units in SI; "-" dimensionless, "bool" 0/1, "" a label.
UNITS: dict[str, tuple[str, str]] = {
    "index": ("-", "global sample index"),
    "c": ("Pa", "cohesion"),
    "phi": ("rad", "internal friction angle"),
    "k_c": ("N/m^(n+1)", "Bekker cohesive modulus"),
    "k_phi": ("N/m^(n+2)", "Bekker frictional modulus"),
    "n": ("-", "sinkage exponent"),
    "K": ("m", "Janosi-Hanamoto shear deformation modulus"),
    "k_c_reece": ("-", "Reece cohesive modulus"),
    "k_phi_reece": ("-", "Reece frictional modulus"),
    "unit_weight": ("N/m^3", "soil unit weight"),
    "k_unload": ("N/m^3", "rebound (unloading) modulus"),
    "n1": ("-", "Ding slip-sinkage exponent slope"),
    "slip_sinkage": ("-", "slip-sinkage coefficient"),
    "load": ("N", "vertical load"),
    "slope": ("rad", "slope angle"),
    "radius": ("m", "wheel radius"),
    "width": ("m", "wheel or track width"),
    "inflation_pressure": ("Pa", "tire inflation pressure"),
    "carcass_pressure": ("Pa", "tire carcass stiffness pressure"),
    "length": ("m", "track contact length"),
    "drawbar_pull_coefficient": ("-", "drawbar pull / load DP/W"),
    "sinkage": ("m", "sinkage"),
    "tractive_efficiency": ("-", "tractive efficiency DP v / (T omega), where DP > 0"),
    "torque": ("N m", "driving torque"),
    "peak_drawbar_pull_coefficient": ("-", "max DP/W over the slip grid"),
    "peak_slip": ("-", "grid slip of the peak DP/W"),
    "go": ("bool", "peak DP/W > sin(slope)"),
    "required_slip": ("-", "slip needed to hold the slope (empty where no-go)"),
    "speed_made_good": ("m/s", "v_max (1 - i*) where go, else 0"),
    "side_slope_capacity": ("rad", "steepest side slope held at each slip"),
    "status": ("", "jaxterra.status of the solve"),
}


def unit_of(name: str) -> str:
    """The unit of ``name`` (its part before any ``[...]`` element label); "" if unknown."""
    base = name.split("[")[0].strip()
    return UNITS.get(base, ("", ""))[0]


def label(name: str) -> str:
    """An axis label / column header ``name [unit]`` (``name`` alone where unknown)."""
    u = unit_of(name)
    return f"{name} [{u}]" if u else name


def defined_efficiency(efficiency, drawbar_pull=None):
    """Tractive efficiency where defined (DP > 0 and 0 <= eta <= 1), NaN elsewhere."""
    eta = np.asarray(efficiency, float)
    ok = np.isfinite(eta) & (eta >= 0.0) & (eta <= 1.0)
    if drawbar_pull is not None:
        ok &= np.asarray(drawbar_pull, float) > 0.0
    return np.where(ok, eta, np.nan)


def failed_note(status, what: str = "points") -> str:
    """"" if every status is CONVERGED (0), else e.g. "3 of 21 points not converged (buried: 3)"."""
    from .. import status as _status

    st = np.ravel(np.asarray(status))
    bad = st != 0
    if not bad.any():
        return ""
    counts = _status.count(st[bad])
    detail = ", ".join(f"{k}: {v}" for k, v in counts.items())
    return f"{int(bad.sum())} of {st.size} {what} not converged ({detail})"
