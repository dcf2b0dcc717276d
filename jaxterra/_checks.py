"""Validation of concrete inputs: :func:`check_range` raises a ``ValueError`` naming the field,
its value and the valid range; traced values (inside ``jit``, ``vmap``, ``grad``) pass unchecked.
"""

from __future__ import annotations

from typing import Any

import jax
import numpy as np

__all__ = ["is_concrete", "check_range"]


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


def _check_finite(name: str, value: Any) -> np.ndarray | None:
    if not is_concrete(value):
        return None
    arr = np.asarray(value, dtype=float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"Soil.{name} = {value!r} is not finite; it must be a finite number")
    return arr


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

    Does nothing for traced values. NaN and inf are always refused.
    """
    if not is_concrete(value):
        return
    arr = np.asarray(value, dtype=float)
    lo_s = "-inf" if lo is None else f"{lo:g}"
    hi_s = "inf" if hi is None else f"{hi:g}"
    left = "(" if lo_open or lo is None else "["
    right = ")" if hi_open or hi is None else "]"
    rng = f"{left}{lo_s}, {hi_s}{right}"
    unit_s = f" {unit}" if unit else ""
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
