"""Shared test configuration.

``record`` fixture: tests that check the package against the source papers record the numbers
they measured. With ``JAXTERRA_RECORD=path.json`` set, the numbers of the whole run are written
to that file at the end of the session; ``benchmarks/make_readme.py`` turns them into the README's
validation table. Without the variable, recording is a no-op.
"""

from __future__ import annotations

import json
import os

import jax
import pytest

os.environ.setdefault("MPLBACKEND", "Agg")

_RECORDED: dict[str, dict] = {}


@pytest.fixture
def record(request):
    """``record(key, value, *, what, target=None, unit="")``: keep a measured validation number."""

    def _record(key: str, value, *, what: str, target: str | None = None, unit: str = ""):
        _RECORDED[key] = {
            "value": float(value),
            "what": what,
            "target": target,
            "unit": unit,
            "test": request.node.nodeid,
        }

    return _record


def pytest_sessionfinish(session, exitstatus):
    path = os.environ.get("JAXTERRA_RECORD")
    if not path or not _RECORDED:
        return
    existing = {}
    if os.path.exists(path):
        with open(path) as fh:
            existing = json.load(fh)
    existing.update(_RECORDED)
    with open(path, "w") as fh:
        json.dump(dict(sorted(existing.items())), fh, indent=1)
        fh.write("\n")


@pytest.fixture(scope="module")
def x64():
    """Double precision for one module's tests, restoring the setting it found."""
    previous = jax.config.jax_enable_x64
    jax.config.update("jax_enable_x64", True)
    yield
    jax.config.update("jax_enable_x64", previous)
