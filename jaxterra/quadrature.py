"""Static quadrature rules for contact-patch integrals inside ``jit``.

A :class:`Rule` holds nodes and weights on the unit interval [0, 1] as Python tuples, so it is
hashable (a valid ``static_argnames`` value) and its arrays are compile-time constants. The limits
of integration may be traced: :meth:`Rule.points` maps the nodes to [a, b] with ``a`` and ``b``
computed inside ``jit`` (for example entry and exit angles of a wheel), broadcasting over any
leading batch shape.

Closed Newton-Cotes rules [1]_ (exact for polynomials of degree d, composite error O(h^p)):

=========== ====== ======= =========
rule        points degree  order p
=========== ====== ======= =========
trapezoid   2      1       2
simpson     3      3       4
simpson_38  4      3       4
boole       5      5       6
=========== ====== ======= =========

Gauss-Legendre with m points is exact to degree 2m - 1 (order 2m on composite panels) [1]_.
Boole's rule is the 5-point Newton-Cotes rule of Miszklevitz's shear-stress integrals [2]_.

References
----------
.. [1] Abramowitz, M. and Stegun, I. A. (1964). Handbook of Mathematical Functions, 25.4.
.. [2] Miszklevitz (1973), Davidson Laboratory R-1689, Table 1 (5-point Newton-Cotes on the
       shear-stress integrals of a wheel).
"""

from __future__ import annotations

import dataclasses
import math
from fractions import Fraction

import jax
import jax.numpy as jnp
import numpy as np

__all__ = [
    "Rule",
    "newton_cotes",
    "trapezoid",
    "simpson",
    "simpson_38",
    "boole",
    "gauss_legendre",
    "composite",
    "graded",
    "integrate",
    "map_nodes",
    "sum_over_nodes",
    "DEFAULT_PATCH_RULE",
]

# Closed Newton-Cotes weights on [0, 1] (exact rationals).
_NC_WEIGHTS = {
    2: (Fraction(1, 2), Fraction(1, 2)),
    3: (Fraction(1, 6), Fraction(4, 6), Fraction(1, 6)),
    4: (Fraction(1, 8), Fraction(3, 8), Fraction(3, 8), Fraction(1, 8)),
    5: (Fraction(7, 90), Fraction(32, 90), Fraction(12, 90), Fraction(32, 90), Fraction(7, 90)),
}
_NC_NAMES = {2: "trapezoid", 3: "simpson", 4: "simpson_38", 5: "boole"}
_NC_DEGREE = {2: 1, 3: 3, 4: 3, 5: 5}


@dataclasses.dataclass(frozen=True)
class Rule:
    """A quadrature rule on [0, 1]: ``sum(w_k f(x_k)) ~ integral_0^1 f``.

    Attributes
    ----------
    name : str, a readable description
    nodes : tuple of float, in [0, 1], increasing
    weights : tuple of float, summing to 1
    degree : int, highest polynomial degree integrated exactly
    """

    name: str
    nodes: tuple[float, ...]
    weights: tuple[float, ...]
    degree: int

    def __post_init__(self) -> None:
        if len(self.nodes) != len(self.weights) or len(self.nodes) == 0:
            raise ValueError(
                f"Rule.nodes and Rule.weights must have the same, non-zero length; got "
                f"{len(self.nodes)} and {len(self.weights)}"
            )

    @property
    def size(self) -> int:
        """Number of nodes."""
        return len(self.nodes)

    def node_array(self, dtype=None) -> jnp.ndarray:
        """Nodes on [0, 1] as a constant array."""
        return jnp.asarray(np.asarray(self.nodes), dtype=dtype)

    def weight_array(self, dtype=None) -> jnp.ndarray:
        """Weights (summing to 1) as a constant array."""
        return jnp.asarray(np.asarray(self.weights), dtype=dtype)

    def points(self, a, b, *, leading: bool = False):
        """Nodes and weights mapped to [a, b]: the package's one mapping of a rule onto a patch.

        ``a`` and ``b`` may be traced and may have any (broadcast-compatible) shape S; the result
        has shape S + (size,) for both nodes and weights (``leading=True``: (size,) + S, the
        layout of the contact-patch integrals, where per-point arrays broadcast unchanged), and
        ``sum(w * f(x), axis)`` approximates the integral over [a, b] (negative when b < a).
        """
        a = jnp.asarray(a)
        b = jnp.asarray(b)
        dtype = jnp.result_type(a, b, float)
        t = self.node_array(dtype)
        w = self.weight_array(dtype)
        if leading:
            shape = (self.size,) + (1,) * jnp.ndim(a - b)
            return map_nodes(a, b - a, t.reshape(shape), w.reshape(shape))
        return map_nodes(a[..., None], (b - a)[..., None], t, w)

    def __call__(self, f, a, b):
        """Integral of ``f`` over [a, b]; ``f`` maps an array of nodes to an array of that shape."""
        x, w = self.points(a, b)
        return jnp.sum(w * f(x), axis=-1)


def map_nodes(a, h, t, w):
    """Nodes t of a rule on [0, 1] (weights w) mapped onto [a, a + h]: (a + h t, h w), the one
    mapping :meth:`Rule.points` and the contact patches' node loops use (arrays broadcast)."""
    return a + h * t, h * w


def sum_over_nodes(body, size: int):
    """The sums ``body`` accumulates over the nodes k = 0 .. size - 1 of a rule.

    ``body(k, acc)`` returns the tuple ``acc`` plus node k's terms (``acc`` None: the terms
    alone). Every node runs inside one ``lax.fori_loop`` from zero accumulators, their shapes
    from :func:`jax.eval_shape`: a first node peeled off the loop to set them compiles to
    kernels of its own outside it, costlier than the loop's, most of all under differentiation.
    Under reverse-mode differentiation the body is rematerialised but for what
    :func:`_saveable` stores: trigonometric results (in a node loop these act on per-point
    angles such as the soil's phi, so JAX hoists them out of the loop and stores one array per
    point), and, while an array holds at most :data:`SAVE_POINTS` points, the other
    transcendental results (exp, log, pow, expm1, ...), one array per node each (the default
    patch: 9 per node, 360 bytes per point in float32).
    """
    zeros = tuple(_zeros(a) for a in jax.eval_shape(body, 0, None))
    return jax.lax.fori_loop(0, size, jax.checkpoint(body, policy=_saveable), zeros)


_TRANSCENDENTAL = frozenset({"exp", "exp2", "log", "expm1", "log1p", "pow", "tan", "sin", "cos",
                             "sqrt", "rsqrt", "atan2", "asin", "acos", "tanh", "logistic"})
_TRIGONOMETRIC = frozenset({"tan", "sin", "cos", "atan2", "asin", "acos"})

#: Under reverse-mode differentiation a node loop stores its per-node transcendental results
#: while an array holds at most this many points, and recomputes them beyond (:func:`_saveable`).
#: Measured, soil gradient of the default steady state over a forward pass, one core: storing,
#: 1.55 at 20,000 points, 1.53 at 40,000, 1.90 at 60,000 and 1.88 at 100,000; recomputing, 1.59,
#: 1.60, 1.61 and 1.62-1.69. Beyond about 50,000 points the stored arrays (with the rest of the
#: program's temporaries, 62 MB at 100,000 points) exceed the 32 MB above which glibc's malloc
#: maps fresh pages for every call: 15,000 page faults, 36 ms of system time per gradient.
SAVE_POINTS = 32768


def _saveable(prim, *avals, **__):
    """``jax.checkpoint`` policy of the node loops: store trigonometric results (per-point angles
    in a node loop, hoisted out of it by JAX), and the other transcendental results while the
    arrays hold at most :data:`SAVE_POINTS` points; recompute the rest of a node."""
    if prim.name in _TRIGONOMETRIC:
        return True
    points = max((math.prod(a.shape) for a in avals if hasattr(a, "shape")), default=1)
    return prim.name in _TRANSCENDENTAL and points <= SAVE_POINTS


def _zeros(struct):
    """Zeros of a :class:`jax.ShapeDtypeStruct`, varying over the manual mesh axes it varies
    over inside ``shard_map`` (a loop's carry must keep its type)."""
    z = jnp.zeros(struct.shape, struct.dtype)
    varying = getattr(getattr(struct, "manual_axis_type", None), "varying", None)
    return jax.lax.pcast(z, tuple(sorted(varying)), to="varying") if varying else z


def newton_cotes(points: int) -> Rule:
    """Closed Newton-Cotes rule with 2 (trapezoid), 3 (Simpson), 4 (3/8) or 5 (Boole) points."""
    if points not in _NC_WEIGHTS:
        raise ValueError(f"newton_cotes points = {points!r} is not supported; valid: 2, 3, 4, 5")
    m = points - 1
    nodes = tuple(k / m for k in range(points))
    weights = tuple(float(w) for w in _NC_WEIGHTS[points])
    return Rule(_NC_NAMES[points], nodes, weights, _NC_DEGREE[points])


def trapezoid() -> Rule:
    """The 2-point trapezoid rule (degree 1)."""
    return newton_cotes(2)


def simpson() -> Rule:
    """Simpson's 3-point rule (degree 3)."""
    return newton_cotes(3)


def simpson_38() -> Rule:
    """Simpson's 3/8 4-point rule (degree 3)."""
    return newton_cotes(4)


def boole() -> Rule:
    """Boole's 5-point rule (degree 5), the "5-point Newton-Cotes" of Miszklevitz (1973)."""
    return newton_cotes(5)


def gauss_legendre(points: int) -> Rule:
    """Gauss-Legendre rule with ``points`` nodes on [0, 1] (degree 2 points - 1)."""
    if not isinstance(points, int) or points < 1:
        raise ValueError(f"gauss_legendre points = {points!r} must be an integer >= 1")
    x, w = np.polynomial.legendre.leggauss(points)
    return Rule(f"gauss_legendre({points})", tuple(0.5 * (x + 1.0)), tuple(0.5 * w), 2 * points - 1)


def composite(rule: Rule, panels: int, breaks: tuple[float, ...] | None = None) -> Rule:
    """Repeat ``rule`` on ``panels`` equal panels of [0, 1] (shared end nodes merged).

    Parameters
    ----------
    rule : the base rule
    panels : number of equal sub-intervals, >= 1
    breaks : optional increasing interior break points in (0, 1); if given, ``panels`` equal
        panels are used on each piece between consecutive breaks (so a known kink, such as the
        stress peak under a wheel, can fall on a panel boundary when the caller maps it there).
    """
    if not isinstance(panels, int) or panels < 1:
        raise ValueError(f"composite panels = {panels!r} must be an integer >= 1")
    edges = [0.0, *(breaks or ()), 1.0]
    if any(b <= a for a, b in zip(edges[:-1], edges[1:])):
        raise ValueError(f"composite breaks = {breaks!r} must be increasing inside (0, 1)")
    acc: dict[float, float] = {}
    for lo, hi in zip(edges[:-1], edges[1:]):
        h = (hi - lo) / panels
        for p in range(panels):
            a = lo + p * h
            for t, w in zip(rule.nodes, rule.weights):
                x = round(a + t * h, 15)
                acc[x] = acc.get(x, 0.0) + w * h
    xs = sorted(acc)
    label = f"composite({rule.name}, {panels})" if not breaks else (
        f"composite({rule.name}, {panels}, breaks={tuple(breaks)})"
    )
    return Rule(label, tuple(xs), tuple(acc[x] for x in xs), rule.degree)


def graded(rule: Rule) -> Rule:
    """``rule`` after the substitution x = 3t^2 - 2t^3, which clusters nodes at both ends.

    The map has a zero derivative at t = 0 and t = 1, so an integrand that behaves like
    (x - a)^n or (b - x)^n at an end (a Bekker pressure (cos theta - cos theta1)^n with n < 1, at
    the entry and, mapped, the exit of a Wong-Reece patch) becomes ~ t^(2n+1) and the rule
    converges about twice as fast in the number of nodes (error ~ m^-(4n+4) for Gauss-Legendre
    instead of m^-(2n+2)). A polynomial of degree d becomes one of degree 3d + 2, so the graded
    rule is exact to degree (rule.degree - 2) // 3.

    Parameters
    ----------
    rule : the base rule on [0, 1]; nodes strictly inside (0, 1) keep all weights positive
    """
    t = np.asarray(rule.nodes, dtype=float)
    w = np.asarray(rule.weights, dtype=float)
    x = t * t * (3.0 - 2.0 * t)
    dxdt = 6.0 * t * (1.0 - t)
    return Rule(f"graded({rule.name})", tuple(float(v) for v in x),
                tuple(float(v) for v in w * dxdt), max((rule.degree - 2) // 3, 0))


def integrate(f, a, b, rule: Rule):
    """Integral of ``f`` over [a, b] with ``rule`` (a and b may be traced arrays)."""
    return rule(f, a, b)


#: Default rule for EACH piece of a contact patch (10 nodes per piece; a rigid wheel's patch has
#: three pieces, 30 nodes, see :mod:`jaxterra.contact.wong_reece`), chosen by measurement:
#:
#: - Wong-Reece W, DP, T of a rigid wheel, ``tests/test_quadrature.py``: 210 cases, r = 0.3 m,
#:   b = 0.15 m, c = 1 kPa, phi = 30 deg, n = 0.3 to 1.6, slip -0.5 to 0.9, z0/r = 0.01 to 0.2,
#:   K = 5 and 20 mm, against scipy.integrate.quad at rtol 1e-13; error relative to the integral
#:   of ``|integrand|``, the rule on each of the pieces [theta2, theta_m], [theta_m, theta1]:
#:   single Boole 3.5e-2, composite Boole x4 (17 nodes) 5.8e-3, Gauss-Legendre 16: 1.1e-4,
#:   32: 1.9e-5 (limited by the (theta1 - theta)^n ends at n = 0.3); graded Gauss-Legendre
#:   8: 7.5e-5, 10: 8.2e-5, 12: 1.0e-5, 16: 5.6e-6; graded 10-point on the package's three
#:   pieces (the longer piece split at its middle, or at the shear-reversal angle): 4.2e-6.
#: - The steady state on the distribution of ``benchmarks/steady_state.py`` (random soils,
#:   loads 0.5-4 kN, slips -0.3 to 0.8, float32) against a converged float64 solve, 4,000
#:   points: max ``|dDP|`` / W 1.0e-5 with graded 8-point pieces, 3.3e-6 with 9, 8e-7 with 10
#:   and 12 (the float32 floor).
#: - Miszklevitz (1973) Table 1 integrand (shear stress over a parabolic-stress patch, r/K = 13.8,
#:   slips 0-100 %, entry -20 to -40 deg): single Boole 0.9-1.4 %, trapezoid with 5 deg panels
#:   0.17-0.29 %, composite Boole x4 3.3e-4, Gauss-Legendre 8: 1.1e-5, 16: 1e-14, this rule
#:   on one piece 2.0e-5.
#:
#: Graded 10-point Gauss-Legendre is the smallest rule at the float32 floor of the steady state.
DEFAULT_PATCH_RULE = graded(gauss_legendre(10))
