"""Terrain profile with ruts: original and current heights on a uniform grid, soil along x.

Miszklevitz's program (section IV of [1]_) stores the soil profile as coordinates, so any profile
can be used; the soil parameters can vary along it; after each step the profile is modified where
the wheels passed, and both the current and the original profile are kept. Here the profile has a
fixed number N of nodes at a uniform spacing (so a batch of terrains has one shape and a lookup is
an index computation), heights are interpolated linearly, and the soil at each node is a
:class:`jaxterra.Soil` whose fields are (N,) arrays.

Lookups for a wheel of radius r at axle abscissa x_h (:func:`local_terrain`):

- original profile: the chord through the heights at x_h - 0.3 r and x_h + 0.3 r gives the local
  ground slope theta_G and the height under the axle (eq. 42 of [1]_: a chord as ground line);
- current profile: the line through the current heights at x_b - 0.25 r and x_b - 0.5 r, with
  x_b the lowest point of the rim, i.e. the rut just behind the wheel, which gives the actual
  exit angle (Fig. 13);
- the rut depth (original minus current) at the wheel's entry point, and the soil at x_h.

Rut update (:func:`press`), after every time step, for the nodes the lowest point of each rim
passed during the step: the current height becomes min(current, z_b + Delta), z_b the height of
that lowest point as it passed the node, where Delta = p / k_u is the
rebound of Fig. 13 (p the Bekker pressure at the node's depth below the original profile, capped
at P' under a tire, whose flattened tread also keeps the rut at most (P'/k)^(1/n) deep; k_u the
reload modulus, ``Soil.k_unload`` or :data:`jaxterra.miszklevitz.STIFF_RELOAD_MODULUS`). So the
rear wheel runs in the rut the front wheel left, and a wheel that sinks deeper than an old rut
makes a new one.

References
----------
.. [1] Miszklevitz, S. L. (1973). Davidson Laboratory report R-1689, section IV, Figs. 11-13.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

from .._math import atan2, safe_sqrt
from ..contact.geometry import entry_angle
from ..contact.miszklevitz import VEHICLE_RULE, LocalTerrain, patch_forces, reload_modulus
from ..soil import Soil, check_range, is_concrete

__all__ = ["Terrain", "local_terrain", "wheel_contact", "ground_slope", "press", "soil_at",
           "UPDATE_WINDOW"]

#: nodes a rim's lowest point may pass in one step (a wheel may travel at most this many node
#: spacings per step: 2 x 2 cm per ms is 40 m/s). A wheel that stands still or backs up leaves
#: no new rut.
UPDATE_WINDOW = 2


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class Terrain:
    """A terrain profile of N nodes at uniform spacing.

    Parameters
    ----------
    start : abscissa of node 0 [m]
    spacing : node spacing dx [m], > 0
    original : (N,) original (undisturbed) heights [m]
    current : (N,) current heights, ruts included [m] (<= original)
    soil : :class:`jaxterra.Soil` with scalar or (N,) fields: the soil at each node
    """

    start: Any
    spacing: Any
    original: Any
    current: Any
    soil: Soil

    def __post_init__(self) -> None:
        check_range("Terrain", "spacing", self.spacing, lo=0.0, lo_open=True, unit="[m]")
        if not (is_concrete(self.original) and is_concrete(self.current)):
            return
        if np.ndim(self.original) < 1 or np.shape(self.original)[-1] < 2:
            raise ValueError(f"Terrain.original must be an array of >= 2 heights; got shape "
                             f"{np.shape(self.original)}")
        if np.shape(self.current) != np.shape(self.original):
            raise ValueError(f"Terrain.current has shape {np.shape(self.current)}, "
                             f"Terrain.original {np.shape(self.original)}: they must match")

    @property
    def size(self) -> int:
        """Number of nodes N (static)."""
        return int(np.shape(self.original)[-1])

    @property
    def x(self):
        """(N,) node abscissae [m]."""
        return self.start + self.spacing * jnp.arange(self.size)

    def replace(self, **changes: Any) -> Terrain:
        """A copy with some fields changed."""
        return dataclasses.replace(self, **changes)

    @classmethod
    def slope(cls, soil: Soil, grade=0.0, *, length=30.0, spacing=0.02, start=-5.0) -> Terrain:
        """A uniform slope through (0, 0) (uphill positive), virgin soil everywhere.

        Parameters
        ----------
        soil : :class:`jaxterra.Soil` (scalar fields, or (N,) fields for soil varying along x)
        grade : rise over run [-] (0.15 for a 15 % slope); may be traced
        length : profile length [m]
        spacing : node spacing [m]
        start : abscissa of the first node [m]
        """
        check_range("Terrain.slope", "length", length, lo=0.0, lo_open=True, unit="[m]")
        check_range("Terrain.slope", "spacing", spacing, lo=0.0, lo_open=True, unit="[m]")
        n = int(round(length / spacing)) + 1
        x = start + spacing * jnp.arange(n)
        z = jnp.asarray(grade) * x
        return cls(start=start, spacing=spacing, original=z, current=z, soil=soil)

    @classmethod
    def from_profile(cls, x, z, soil: Soil, *, spacing=None) -> Terrain:
        """Resample any profile (x [m] increasing, z [m]) on a uniform grid.

        Parameters
        ----------
        x, z : profile coordinates (concrete arrays)
        soil : :class:`jaxterra.Soil`, scalar fields or fields given at the resampled nodes
        spacing : node spacing [m]; default the smallest spacing of ``x``
        """
        x = np.asarray(x, dtype=float)
        z = np.asarray(z, dtype=float)
        if x.ndim != 1 or x.shape != z.shape or x.size < 2 or np.any(np.diff(x) <= 0):
            raise ValueError("Terrain.from_profile: x must be increasing and match z in shape")
        dx = float(np.min(np.diff(x))) if spacing is None else float(spacing)
        check_range("Terrain.from_profile", "spacing", dx, lo=0.0, lo_open=True, unit="[m]")
        n = int(math.floor((x[-1] - x[0]) / dx + 1e-9)) + 1
        xs = x[0] + dx * np.arange(n)
        zs = np.interp(xs, x, z)
        return cls(start=float(x[0]), spacing=dx, original=jnp.asarray(zs),
                   current=jnp.asarray(zs), soil=soil)

    def rut(self, current=None):
        """(N,) rut depth original - current [m] (of ``current`` if given)."""
        cur = self.current if current is None else current
        return self.original - cur


def _locate(terrain: Terrain, x):
    n = terrain.size
    u = (x - terrain.start) / terrain.spacing
    i = jnp.clip(jnp.floor(u), 0, n - 2).astype(jnp.int32)
    return i, u - i


def _interp(values, i, t):
    """Linear interpolation of (N,) values at (index, fraction) (extrapolates at the ends).

    Written as a sum over the two neighbours so that it compiles to a small reduction of its
    own: an XLA gather fused into the large per-wheel kernel that consumes it kept that
    kernel from being vectorised (92 ns per wheel).
    """
    pair = values[i[..., None] + jnp.arange(2)]
    return jnp.sum(pair * jnp.stack([1.0 - t, t], axis=-1), axis=-1)


@jax.tree_util.register_dataclass
@dataclasses.dataclass(frozen=True)
class SoilTable:
    """The terrain's soil by node. Every leaf of the soil (its laws' parameters included), and
    the reload modulus of :func:`jaxterra.contact.miszklevitz.reload_modulus` in place of
    ``k_unload``, is either the same at every node (kept once, in ``constants``) or given per
    node (a column of ``values``, (N, m), interpolated between nodes); ``varying`` (static)
    says which, ``structure`` (static) rebuilds the Soil."""

    values: Any
    constants: tuple
    structure: Any = dataclasses.field(metadata=dict(static=True))
    varying: tuple = dataclasses.field(metadata=dict(static=True))

    def rows(self, index):
        """The per-node columns at ``index`` (any integer array)."""
        return self.values[index]

    def soil(self, row) -> Soil:
        """The Soil of interpolated or gathered per-node columns ``row`` (..., m)."""
        cols = iter(jnp.moveaxis(jnp.asarray(row), -1, 0)) if self.values.shape[-1] else iter(())
        consts = iter(self.constants)
        leaves = [next(cols) if v else next(consts) for v in self.varying]
        soil = jax.tree_util.tree_unflatten(self.structure, leaves[:-1])
        return dataclasses.replace(soil, k_unload=leaves[-1])


def _soil_table(terrain: Terrain) -> SoilTable:
    """The :class:`SoilTable` of a terrain (per-node columns only for leaves that vary)."""
    s = terrain.soil
    n = terrain.size
    leaves, structure = jax.tree_util.tree_flatten(s)
    leaves = [jnp.asarray(x, dtype=jnp.result_type(float)) for x in
              (*leaves, reload_modulus(s.k_unload))]
    varying = tuple(jnp.ndim(x) > 0 for x in leaves)
    cols = [jnp.broadcast_to(x, (n,)) for x, v in zip(leaves, varying) if v]
    values = jnp.stack(cols, axis=-1) if cols else jnp.zeros((n, 0))
    constants = tuple(x for x, v in zip(leaves, varying) if not v)
    return SoilTable(values, constants, structure, varying)


def soil_at(table: SoilTable, i, t) -> Soil:
    """The soil interpolated at (index, fraction) from a :func:`_soil_table` (a traced Soil)."""
    if not table.values.shape[-1]:
        return table.soil(())
    return table.soil(table.rows(i) * (1.0 - t) + table.rows(i + 1) * t)


def local_terrain(terrain: Terrain, table, current, hub_x, hub_z, radius):
    """The :class:`jaxterra.miszklevitz.LocalTerrain` and the soil under a wheel.

    Parameters
    ----------
    terrain : the static profile (original heights, grid)
    table : per-node soil table (:func:`_soil_table`)
    current : (N,) current heights [m]
    hub_x, hub_z : axle position [m]
    radius : wheel radius r [m]

    Returns
    -------
    (LocalTerrain, Soil)
    """
    r = radius
    orig = terrain.original
    i_m, t_m = _locate(terrain, hub_x - 0.3 * r)
    i_p, t_p = _locate(terrain, hub_x + 0.3 * r)
    zo_m = _interp(orig, i_m, t_m)
    zo_p = _interp(orig, i_p, t_p)
    slope_o = atan2(zo_p - zo_m, 0.6 * r)
    zo = 0.5 * (zo_m + zo_p)
    # entry point on the original line (as in wheel_soil_forces) for the rut depth ahead
    cg = jnp.cos(slope_o)
    pen = r - (hub_z - zo) * cg
    a_o = entry_angle(r, pen)
    psi1 = slope_o - 0.5 * math.pi + a_o
    i_e, t_e = _locate(terrain, hub_x + r * jnp.cos(psi1))
    rut_ahead = jnp.maximum(_interp(orig, i_e, t_e) - _interp(current, i_e, t_e), 0.0)
    # current line just behind the lowest point of the rim
    x_b = hub_x + r * jnp.sin(slope_o)
    x1, x2 = x_b - 0.25 * r, x_b - 0.5 * r
    i1, t1 = _locate(terrain, x1)
    i2, t2 = _locate(terrain, x2)
    zc1 = _interp(current, i1, t1)
    zc2 = _interp(current, i2, t2)
    slope_c = atan2(zc1 - zc2, x1 - x2)
    i_h, t_h = _locate(terrain, hub_x)
    soil = soil_at(table, i_h, t_h)
    lt = LocalTerrain(x=x1, original_height=zo + jnp.tan(slope_o) * (x1 - hub_x),
                      original_slope=slope_o, current_height=zc1, current_slope=slope_c,
                      rut_ahead=rut_ahead, reload_modulus=soil.k_unload)
    return lt, soil


def ground_slope(terrain: Terrain, hub_x, radius):
    """Chord of the original profile through x_h -/+ 0.3 r: (rise, run 0.6 r, height at x_h) [m].

    The slope is theta_G = atan2(rise, run) (eq. 42 of [1]_); one gather for any shape of x_h.
    """
    r = radius
    u = jnp.stack([hub_x - 0.3 * r, hub_x + 0.3 * r])
    i, t = _locate(terrain, u)
    z = _interp(terrain.original, i, t)
    return z[1] - z[0], 0.6 * r, 0.5 * (z[0] + z[1])


def _chord_cos_sin(rise, run):
    """(cos, sin) of the slope of a chord (rise, run) [m], without an arctangent."""
    length = jnp.sqrt(rise * rise + run * run)
    return run / length, rise / length


def wheel_contact(terrain: Terrain, table, current, gear, hub, velocity, spin, pitch_cs, *,
                  rule=VEHICLE_RULE):
    """Soil forces on the wheels at hubs (x_h, z_h) over the terrain, and their ground slope.

    The lookups of :func:`local_terrain` and the patch of
    :func:`jaxterra.contact.miszklevitz.wheel_soil_forces`, fused: the chord slopes are used by
    their sine and cosine (no arctangent then cosine again), the entry angle is located once
    and the profile is read with one gather per stage. Any leading shape (a wheel per element,
    ``gear`` fields broadcast against it).

    Parameters
    ----------
    terrain, table, current : as for :func:`local_terrain`
    gear : the wheels (``RigidWheel`` or ``FlexibleTire``, fields broadcasting with the hubs)
    hub, velocity : (x, z) of each axle [m] and its velocity [m/s]
    spin : omega [rad/s]; pitch_cs : (cos theta, sin theta) of the hull pitch

    Returns
    -------
    (:class:`jaxterra.contact.miszklevitz.ContactForces`, (cos theta_G, sin theta_G))
    """
    hub_x, hub_z = hub
    r = gear.radius
    half_pi = 0.5 * math.pi
    rise, run, zo = ground_slope(terrain, hub_x, r)
    cg, sg = _chord_cos_sin(rise, run)
    tg = atan2(rise, run)
    sink = r - (hub_z - zo) * cg                   # the rim's lowest point below the chord
    hs = jnp.clip(sink / (2.0 * r), 0.0, 1.0)
    a_o = entry_angle(r, sink)
    psi1 = tg - half_pi + a_o
    ca, sa = 1.0 - 2.0 * hs, 2.0 * safe_sqrt(hs * (1.0 - hs))   # cos, sin of a_o
    c1, s1 = sg * ca + cg * sa, sg * sa - cg * ca                 # cos, sin of psi1
    # the entry point (rut ahead) and the current line just behind the lowest point, one gather
    x_b = hub_x + r * sg
    xs = jnp.stack([hub_x + r * c1, x_b - 0.25 * r, x_b - 0.5 * r])
    i, t = _locate(terrain, xs)
    zc = _interp(current, i, t)
    rut_ahead = jnp.maximum(_interp(terrain.original, i[0], t[0]) - zc[0], 0.0)
    dzc, dxc = zc[1] - zc[2], xs[1] - xs[2]
    lc = jnp.sqrt(dzc * dzc + dxc * dxc)
    tc = atan2(dzc, dxc)
    # the current line's height at the hub, and the rim's penetration below it
    exit_pen = r - (hub_z - zc[1] - dzc / dxc * (hub_x - xs[1])) * (dxc / lc)
    psi2 = tc - half_pi - entry_angle(r, exit_pen)
    i_h, t_h = _locate(terrain, hub_x)
    soil = soil_at(table, i_h, t_h)
    cf = patch_forces(gear, soil, psi1, psi2, a_o, c1, s1, sink, exit_pen, cg, rut_ahead,
                      soil.k_unload, spin, velocity, pitch_cs, rule=rule)
    return cf, (cg, sg)


def press(terrain: Terrain, table, current, hub_old, hub_new, gear, slope=0.0, *,
          window: int = UPDATE_WINDOW, slope_cs=None):
    """The current profile after a wheel moved from ``hub_old`` to ``hub_new`` in one step.

    Every node that the rim's lowest point x_b = x_h + r sin(slope) passed during the step
    (x_b,old < x_j <= x_b,new) gets min(current, z_b + Delta): z_b the height of the lowest point
    when it passed the node (linear in between the two ends of the step), Delta = p / k_u the
    rebound of Fig. 13 (p the Bekker pressure at that depth below the original profile, capped at
    P' under a tire, whose flat tread also keeps the rut at most (P'/k)^(1/n) deep). Writing the
    value at the crossing, not at the end of the step, keeps the rut a continuous function of
    the trajectory (and so of every parameter: finite differences and autodiff agree).

    Parameters
    ----------
    terrain : the static profile
    table : per-node soil table
    current : (N,) current heights [m]
    hub_old, hub_new : (x, z) of the axle at the start and end of the step [m]; any leading
        shape (several wheels pressed at once)
    gear : the wheel (radius, width; a tire's limit pressure), fields broadcasting with them
    slope : local slope of the original profile [rad]
    window : static number of nodes a wheel may pass in one step
    slope_cs : (cos, sin) of the slope, used in place of ``slope`` if given

    Returns
    -------
    (N,) new current heights [m]
    """
    n = terrain.size
    r = gear.radius
    cs, sn = (jnp.cos(slope), jnp.sin(slope)) if slope_cs is None else slope_cs
    xb0, zb0 = hub_old[0] + r * sn, hub_old[1] - r * cs
    xb1, zb1 = hub_new[0] + r * sn, hub_new[1] - r * cs
    first = jnp.floor((xb0 - terrain.start) / terrain.spacing).astype(jnp.int32) + 1
    idx = first[..., None] + jnp.arange(window, dtype=jnp.int32)
    gi = jnp.clip(idx, 0, n - 1)
    xj = terrain.start + terrain.spacing * gi
    xb0, zb0, xb1, zb1 = (jnp.asarray(v)[..., None] for v in (xb0, zb0, xb1, zb1))
    crossed = (idx >= 0) & (idx < n) & (xj > xb0) & (xj <= xb1)
    span = xb1 - xb0
    frac = jnp.where(crossed, (xj - xb0) / jnp.where(span > 0, span, 1.0), 0.0)
    zb = zb0 + (zb1 - zb0) * frac
    zo = terrain.original[gi]
    soil = table.soil(table.rows(gi))  # the soil of each crossed node
    gear_ = jax.tree_util.tree_map(lambda v: jnp.asarray(v)[..., None], gear)
    b = gear_.width
    law = soil.pressure_sinkage
    p = law(soil, b, zo - zb)
    if hasattr(gear, "inflation_pressure"):
        p_lim = gear_.inflation_pressure + getattr(gear_, "carcass_pressure", 0.0)
        p = jnp.minimum(p, p_lim)
        zb = jnp.maximum(zb, zo - law.sinkage(soil, b, p_lim))
    # min with the current heights: a scatter-min, so that wheels pressing the same node in
    # one step compose as the sequence of their presses
    new = zb + p / soil.k_unload
    return current.at[jnp.where(crossed, gi, n).ravel()].min(new.ravel(), mode="drop")
