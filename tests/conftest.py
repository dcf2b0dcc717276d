"""Shared test configuration.

``record`` fixture: tests that check the package against the source papers record the numbers
they measured. With ``JAXTERRA_RECORD=path.json`` set, the numbers of the whole run are written
to that file at the end of the session; ``benchmarks/make_readme.py`` turns them into the README's
validation table. Without the variable, recording is a no-op.
"""

from __future__ import annotations

import collections
import json
import os

try:
    import fcntl
except ImportError:  # not POSIX: recording is then for a run in one process
    fcntl = None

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
    # under pytest-xdist every worker ends its own session: one at a time, each adds its keys
    with open(path + ".lock", "w") as lock:
        if fcntl is not None:
            fcntl.flock(lock, fcntl.LOCK_EX)
        existing = {}
        if os.path.exists(path):
            with open(path) as fh:
                existing = json.load(fh)
        existing.update(_RECORDED)
        with open(path, "w") as fh:
            json.dump(dict(sorted(existing.items())), fh, indent=1)
            fh.write("\n")


def _memory_maps() -> tuple[int, int]:
    """(memory mappings of this process, the kernel's limit vm.max_map_count); (0, 0) where
    /proc does not tell."""
    try:
        with open("/proc/self/maps") as fh:
            count = sum(1 for _ in fh)
        with open("/proc/sys/vm/max_map_count") as fh:
            return count, int(fh.read())
    except (OSError, ValueError):
        return 0, 0


def pytest_configure(config):
    # pytest-xdist's loadfile hands out the test files ordered by their number of tests; keep
    # the order pytest_collection_modifyitems gives them instead
    if hasattr(config.option, "loadscopereorder"):
        config.option.loadscopereorder = False


def pytest_collection_modifyitems(config, items):
    """Modules marked ``long_module`` first, then the others by their number of tests, most
    first (the order pytest-xdist's loadfile would give them). Counted by tests, a long module
    of few tests (a notebook run is one test of half a minute) was handed out last: under
    ``-n auto`` on two cores, one worker then ran the 71 s of ``test_notebooks_runs.py`` while
    the other stood idle for the last 30 s of the suite. Items of one module stay together
    and in their order."""
    counts = collections.Counter(item.nodeid.split("::")[0] for item in items)
    first = {}
    for k, item in enumerate(items):
        first.setdefault(item.nodeid.split("::")[0], k)

    def key(item):
        module = item.nodeid.split("::")[0]
        return (item.get_closest_marker("long_module") is None, -counts[module], first[module])
    items.sort(key=key)


@pytest.fixture(autouse=True, scope="module")
def _release_compiled_programs():
    """After each module, drop JAX's compiled programs once they hold half the process's
    memory-mapping limit: every XLA CPU executable keeps a few mappings, and a whole suite in
    one process compiles thousands of them (past vm.max_map_count, 65530 by default, the next
    compilation aborts the process). Below the threshold nothing is cleared, so modules keep
    sharing what they compiled."""
    yield
    count, limit = _memory_maps()
    if limit and count > limit // 2:
        jax.clear_caches()


@pytest.fixture(scope="module")
def x64():
    """Double precision for one module's tests, restoring the setting it found."""
    previous = jax.config.jax_enable_x64
    jax.config.update("jax_enable_x64", True)
    yield
    jax.config.update("jax_enable_x64", previous)
