"""Validation of concrete inputs: :func:`check_range` raises a ``ValueError`` naming the field,
its value and the valid range; traced values (inside ``jit``, ``vmap``, ``grad``) pass unchecked.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np

__all__ = ["is_concrete", "check_range", "Range", "check_fields", "in_domain"]


def is_concrete(x: Any) -> bool:
    """True if ``x`` is a concrete number or array (not a JAX tracer or a placeholder)."""
    if isinstance(x, jax.core.Tracer):
        return False
    if isinstance(x, (int, float, np.ndarray, np.number)):
        return True
    if isinstance(x, jax.Array):
        try:
            np.asarray(x)
        except Exception:  # pragma: no cover - abstract arrays
            return False
        return True
    return False


def _real_array(owner, name, value, rng):
    """The value as a float array, None for traced values and placeholders; a ``ValueError``
    for values that are not real numbers."""
    not_real = f"{owner}.{name} = {value!r} is not a real number; valid range {rng}"
    if isinstance(value, (str, bytes, complex)) or (
            isinstance(value, (np.ndarray, np.number)) and np.iscomplexobj(value)):
        raise ValueError(not_real)
    if isinstance(value, (list, tuple)):
        try:
            return np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ValueError(not_real) from None
    if not is_concrete(value):
        return None
    if isinstance(value, jax.Array) and jax.numpy.iscomplexobj(value):
        raise ValueError(not_real)
    return np.asarray(value, dtype=float)


def check_range(
    owner: str,
    name: str,
    value: Any,
    *,
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    hi_open: bool = False,
    unit: str = "",
) -> None:
    """Raise ``ValueError`` naming ``owner.name``, the value and the valid range.

    Does nothing for traced values (and for ``None`` or other placeholders JAX may pass). NaN
    and inf are always refused, and so are strings, complex numbers and sequences that are not
    numbers.
    """
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    rng = f"{left}{lo_s}, {hi_s}{right}"
    unit_s = f" {unit}" if unit else ""
    arr = _real_array(owner, name, value, f"{rng}{unit_s}")
    if arr is None:
        return
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{owner}.{name} = {value!r} is not finite; valid range {rng}{unit_s}")
    bad = np.zeros(arr.shape, dtype=bool)
    if lo is not None:
        bad |= (arr <= lo) if lo_open else (arr < lo)
    if hi is not None:
        bad |= (arr >= hi) if hi_open else (arr > hi)
    if np.any(bad):
        shown = arr[bad].ravel()[0] if arr.ndim else float(arr)
        raise ValueError(
            f"{owner}.{name} = {shown!r} is outside the valid range {rng}{unit_s}"
        )


@dataclasses.dataclass(frozen=True)
class Range:
    """The documented domain of one field: (lo, hi) with open or closed ends, and its unit."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False
    hi_open: bool = False
    unit: str = ""

    def check(self, owner: str, name: str, value) -> None:
        """Concrete check (:func:`check_range`)."""
        check_range(owner, name, value, lo=self.lo, hi=self.hi, lo_open=self.lo_open,
                    hi_open=self.hi_open, unit=self.unit)

    def mask(self, value):
        """Traced check: True where ``value`` is finite and inside the range."""
        x = jnp.asarray(value)
        ok = jnp.isfinite(x)
        if self.lo is not None:
            ok &= (x > self.lo) if self.lo_open else (x >= self.lo)
        if self.hi is not None:
            ok &= (x < self.hi) if self.hi_open else (x <= self.hi)
        return ok


def check_fields(owner: str, obj, domain: dict[str, Range]) -> None:
    """Concrete check of every field of ``obj`` named in ``domain``."""
    for name, rng in domain.items():
        rng.check(owner, name, getattr(obj, name))


def in_domain(obj, domain: dict[str, Range]):
    """Traced mask: every field of ``obj`` named in ``domain`` is finite and in its range."""
    ok = True
    for name, rng in domain.items():
        ok = ok & rng.mask(getattr(obj, name))
    return ok
