"""A vehicle for ``jaxterra simulate`` from a JSON file: the M151A1-like base with overrides.

Format (SI units; every key optional)::

    {"base": "m151a1", "flexible": false,
     "hull_mass": 950.0, "pitch_inertia": 1500.0,                       [kg], [kg m^2]
     "axle_x": [1.1, -1.06], "axle_z": [-0.35, -0.35],                  [m] from the CG
     "unsprung_mass": [90.0, 90.0], "spring_stiffness": [6e4, 6e4],     [kg], [N/m]
     "damping": [4e3, 4e3], "wheel_inertia": 8.0,                       [N s/m], [kg m^2]
     "front_wheel": {"radius": 0.37, "width": 0.18},                    [m]
     "rear_wheel": {"radius": 0.37, "width": 0.18, "inflation_pressure": 1.4e5,
                    "carcass_pressure": 2e4}}                           [Pa]: a flexible tire

The powertrain is the base's. ``jaxterra simulate --vehicle-example FILE`` writes the base in
this format.
"""

from __future__ import annotations

import json

_ARRAYS = ("axle_x", "axle_z", "unsprung_mass", "spring_stiffness", "damping")
_SCALARS = ("hull_mass", "pitch_inertia", "wheel_inertia")
_WHEEL_KEYS = ("radius", "width", "inflation_pressure", "carcass_pressure")


def _number(path, key, v):
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ValueError(f"{path}: {key} = {v!r} is not a number")
    return float(v)


def _wheel(path, key, cfg, base):
    from ..gear import FlexibleTire, RigidWheel

    if not isinstance(cfg, dict):
        raise ValueError(f"{path}: {key} must be an object with radius, width [m]")
    unknown = sorted(set(cfg) - set(_WHEEL_KEYS))
    if unknown:
        raise ValueError(f"{path}: {key}: unknown key(s) {unknown}; known: {list(_WHEEL_KEYS)}")
    vals = {k: _number(path, f"{key}.{k}", v) for k, v in cfg.items()}
    r = vals.get("radius", float(base.radius))
    b = vals.get("width", float(base.width))
    if "inflation_pressure" in vals or hasattr(base, "inflation_pressure"):
        pi = vals.get("inflation_pressure", float(getattr(base, "inflation_pressure", 1.4e5)))
        pc = vals.get("carcass_pressure", float(getattr(base, "carcass_pressure", 0.0)))
        return FlexibleTire(radius=r, width=b, inflation_pressure=pi, carcass_pressure=pc)
    return RigidWheel(radius=r, width=b)


def vehicle_from_json(path: str):
    """The vehicle described by the JSON file at ``path`` (format in the module docstring)."""
    import numpy as np

    from .. import vehicle as jv
    from .sweep import read_config

    cfg = read_config(path)
    if not isinstance(cfg, dict):
        raise ValueError(f"{path}: must hold a JSON object")
    known = {"base", "flexible", "front_wheel", "rear_wheel", *_ARRAYS, *_SCALARS}
    unknown = sorted(set(cfg) - known)
    if unknown:
        raise ValueError(f"{path}: unknown key(s) {unknown}; known: {sorted(known)}")
    if cfg.get("base", "m151a1") != "m151a1":
        raise ValueError(f"{path}: base = {cfg['base']!r}; the only base is 'm151a1'")
    base = jv.m151a1(flexible=bool(cfg.get("flexible", False)))
    changes = {}
    for k in _SCALARS:
        if k in cfg:
            changes[k] = _number(path, k, cfg[k])
    for k in _ARRAYS:
        if k in cfg:
            v = cfg[k]
            if not (isinstance(v, list) and len(v) == 2):
                raise ValueError(f"{path}: {k} must be a list of 2 numbers (front, rear)")
            changes[k] = np.array([_number(path, f"{k}[{i}]", x) for i, x in enumerate(v)])
    for k in ("front_wheel", "rear_wheel"):
        if k in cfg:
            changes[k] = _wheel(path, k, cfg[k], getattr(base, k))
    return base.replace(**changes)


def vehicle_json(flexible: bool = False) -> str:
    """The base vehicle in the JSON format of :func:`vehicle_from_json`."""
    import numpy as np

    from .. import vehicle as jv

    v = jv.m151a1(flexible=flexible)
    out = {"base": "m151a1", "flexible": flexible}
    out.update({k: float(getattr(v, k)) for k in _SCALARS})
    out.update({k: [float(x) for x in np.asarray(getattr(v, k))] for k in _ARRAYS})
    for k in ("front_wheel", "rear_wheel"):
        w = getattr(v, k)
        out[k] = {f: float(getattr(w, f)) for f in _WHEEL_KEYS if hasattr(w, f)}
    return json.dumps(out, indent=1)
