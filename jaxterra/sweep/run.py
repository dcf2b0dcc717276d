"""Execution of a sweep: chunked ``vmap``, sharding over devices, resumable results.

The sweep's definition is :class:`~jaxterra.sweep.SweepSpec` (:mod:`jaxterra.sweep.spec`);
pathwise sensitivities are in :mod:`jaxterra.sweep.pathwise` (re-exported here).
"""

from __future__ import annotations

import concurrent.futures
import dataclasses
import math
import os
import sys
import time
from collections.abc import Callable
from typing import Any

import jax
import jax.numpy as jnp
import numpy as np
from jax.sharding import Mesh, PartitionSpec

from .. import status as _status
from .._xla import fast_compile_options
from . import store
from .mobility import METRICS, Mobility
from .pathwise import Sensitivities as Sensitivities
from .pathwise import sensitivities as sensitivities
from .sampling import SampleSpec
from .spec import _CACHE, SweepSpec, _call_model, _model_name, _structure_key
from .stats import summarize

__all__ = ["SweepSpec", "SweepResult", "Sensitivities", "run_sweep", "sensitivities",
           "load_results"]

_AXIS = "samples"


@dataclasses.dataclass
class SweepResult:
    """Results of a sweep: columns (NumPy, first axis the samples) and the manifest.

    Attributes
    ----------
    columns : dict name -> array; ``index`` (global sample index), every sampled input
        variable, every model output and ``status``
    manifest : the manifest dict (see :mod:`jaxterra.sweep.store`)
    out_dir : the results directory, or None for an in-memory sweep
    """

    columns: dict[str, np.ndarray]
    manifest: dict[str, Any]
    out_dir: str | None = None

    def __getitem__(self, name: str) -> np.ndarray:
        return self.columns[name]

    def __len__(self) -> int:
        return len(self.columns["index"])

    @property
    def inputs(self) -> list[str]:
        return [k for k, v in self.manifest["columns"].items() if v["role"] == "input"]

    @property
    def outputs(self) -> list[str]:
        return [k for k, v in self.manifest["columns"].items() if v["role"] == "output"]

    def status_counts(self) -> dict[str, int]:
        return _status.count(self.columns["status"])

    def summary(self, confidence: float = 0.95) -> dict[str, Any]:
        """:func:`~jaxterra.sweep.summarize` of the outputs, vector metrics labelled by slip."""
        labels = {}
        slips = self.manifest.get("slips")
        if slips:
            for k in self.outputs:
                if METRICS.get(k, (0, 0, False))[2]:
                    labels[k] = [f"i={s:g}" for s in slips]
        names = [k for k in self.outputs if k != "status"]
        return summarize(self.columns, names=names, confidence=confidence, labels=labels)


def load_results(out_dir: str, *, allow_partial: bool = False) -> SweepResult:
    """Read a results directory written by :func:`run_sweep` (NumPy only)."""
    cols, m = store.load_columns(out_dir, allow_partial=allow_partial)
    return SweepResult(cols, m, out_dir)


# ---------------------------------------------------------------------------- execution
# ---------------------------------------------------------------------------- execution
def _mesh(devices) -> Mesh:
    return Mesh(np.asarray(devices), (_AXIS,))


#: A sweep of at most this many samples compiles its chunk function with
#: :func:`jaxterra._xla.fast_compile_options` (LLVM at -O0, no MLIR fusion emitters). Measured on
#: the example configuration (``jaxterra.sweep.config.example_config``), one core of a 2-core
#: x86_64 CPU, in separate runs: compile about 10 s with XLA's defaults, 2.4-3.3 s with them;
#: a sample then costs about 220 us instead of 20 us. At this size at most 1.8 s is lost for the
#: 7 s saved (``jaxterra demo``'s 4,096 samples: the chunk's compile 12.6 s -> 2.4 s).
FAST_COMPILE_SAMPLES = 8192


def _chunk_function(samples: SampleSpec, model, mesh: Mesh | None, fast: bool = False):
    key = ("chunk",) + _structure_key(samples, model, mesh.devices.ravel().tolist()) + (fast,)
    fn = _CACHE.get(key)
    if fn is None:
        fn = _CACHE[key] = _build_chunk_function(samples, model, mesh, fast)
    return fn


def _build_chunk_function(samples: SampleSpec, model, mesh: Mesh | None, fast: bool = False):
    def per_sample(key, dists, chol, index):
        x = samples.sample_one(key, index, dists, chol)
        return x, _call_model(model, x, smooth=False)

    f = jax.vmap(per_sample, in_axes=(None, None, None, 0))
    if mesh is not None and mesh.size > 1:
        P = PartitionSpec
        f = jax.shard_map(f, mesh=mesh, in_specs=(P(), P(), P(), P(_AXIS)), out_specs=P(_AXIS))
    return jax.jit(f, compiler_options=fast_compile_options() if fast else None)


class _Progress:
    def __init__(self, enabled: bool, total_chunks: int, total_samples: int, stream=None):
        self.enabled = enabled
        self.total_chunks = total_chunks
        self.total = total_samples
        self.stream = stream or sys.stderr
        self.t0 = time.perf_counter()
        self.last = -math.inf
        self.done_samples = 0
        self.done_chunks = 0
        self.new_samples = 0
        self.t_first = None
        self.n_first = 0

    def start(self, done_chunks, done_samples, todo_chunks):
        self.done_chunks, self.done_samples = done_chunks, done_samples
        if self.enabled:
            msg = f"sweep: {self.total} samples in {self.total_chunks} chunks"
            if done_chunks:
                msg += f"; resuming, {done_chunks} chunks already done"
            print(msg + f"; {todo_chunks} to run", file=self.stream, flush=True)

    def update(self, n: int, final: bool = False):
        self.done_chunks += 1
        self.done_samples += n
        self.new_samples += n
        now = time.perf_counter()
        if not self.enabled or (now - self.last < 0.5 and not final and self.t_first is not None):
            return
        self.last = now
        el = now - self.t0
        if self.t_first is None:  # the first chunk includes compilation: rate from then on
            self.t_first, self.n_first = now, self.new_samples
            rate = self.new_samples / el if el > 0 else math.inf
        else:
            dt = now - self.t_first
            rate = (self.new_samples - self.n_first) / dt if dt > 0 else math.inf
        left = self.total - self.done_samples
        eta = left / rate if rate > 0 else math.inf
        print(f"sweep: chunk {self.done_chunks}/{self.total_chunks}, "
              f"{self.done_samples}/{self.total} samples, {rate:,.0f} samples/s, "
              f"elapsed {el:.1f} s, eta {eta:.1f} s", file=self.stream, flush=True)


def _column_schema(spec: SweepSpec, fn, key, dists, chol, width: int) -> dict[str, dict]:
    idx = jax.ShapeDtypeStruct((width,), jnp.uint32)
    x, y = jax.eval_shape(fn, key, dists, chol, idx)
    cols = {"index": {"dtype": "int64", "shape": [], "role": "index",
                      "unit": "[-]", "description": "global sample index"}}
    described = spec.model.describe() if isinstance(spec.model, Mobility) else {}
    for k, v in x.items():
        cols[k] = {"dtype": str(v.dtype), "shape": list(v.shape[1:]), "role": "input",
                   "description": spec.samples.variables[k].to_config()}
    for k, v in y.items():
        if k in cols or k == store.META:
            raise ValueError(f"model output {k!r} has the name of a sampled input or of "
                             "the chunk files' identity record")
        cols[k] = {"dtype": str(v.dtype), "shape": list(v.shape[1:]), "role": "output",
                   "description": described.get(k, "")}
    return cols


@dataclasses.dataclass
class _Plan:
    """What every chunk of one run shares: the compiled function, its arguments, the width."""

    spec: SweepSpec
    fn: Any
    key: Any
    dists: Any
    chol: Any
    width: int
    manifest: dict

    def dispatch(self, c: int):
        """Start chunk c (asynchronous)."""
        cs = self.spec.chunk_size
        idx = np.arange(c * cs, c * cs + self.width, dtype=np.int64) % (2**32)
        return self.fn(self.key, self.dists, self.chol, jnp.asarray(idx.astype(np.uint32)))

    def columns(self, c: int, fut) -> dict[str, np.ndarray]:
        """The columns of chunk c from its (finished) result, padding dropped."""
        x, y = jax.device_get(fut)
        n = _chunk_len(self.spec, c)
        start = c * self.spec.chunk_size
        cols = {"index": np.arange(start, start + n, dtype=np.int64)}
        for k, v in x.items():
            cols[k] = np.asarray(v)[:n]
        for k, v in y.items():
            cols[k] = np.asarray(v)[:n]
        return cols


def _plan(spec: SweepSpec, devices) -> _Plan:
    """Compile (or reuse) the chunk function for ``devices`` and describe the results."""
    mesh = _mesh(devices)
    ndev = len(devices)
    cs = spec.chunk_size
    # samples computed per call: the chunk (or the whole sweep if smaller), padded to a
    # multiple of the device count
    width = -(-min(cs, spec.n_samples) // ndev) * ndev
    fn = _chunk_function(spec.samples, spec.model, mesh,
                         fast=spec.n_samples <= FAST_COMPILE_SAMPLES)
    key = spec.key()
    dists = spec.samples.distributions()
    dtype = jnp.result_type(float)
    chol = jnp.asarray(spec.samples.cholesky(), dtype=dtype)
    schema = _column_schema(spec, fn, key, dists, chol, width)
    manifest = {
        "format": store.FORMAT, "format_version": store.FORMAT_VERSION,
        "n_samples": spec.n_samples, "chunk_size": cs, "n_chunks": spec.n_chunks,
        "seed": spec.seed, "dtype": str(jnp.dtype(dtype)), "config": spec.config,
        "fingerprint": spec.fingerprint(), "model": _model_name(spec.model),
        "slips": list(spec.model.slips) if isinstance(spec.model, Mobility) else None,
        "columns": schema,
    }
    return _Plan(spec, fn, key, dists, chol, width, manifest)


def _read_old_manifest(out_dir: str, overwrite: bool, writable: bool, pidx: int) -> dict | None:
    """The manifest on disk if it can be trusted; a corrupt one is moved aside (the chunks
    carry their own identity), another format refused unless ``overwrite``."""
    try:
        return store.read_manifest(out_dir)
    except FileNotFoundError:
        return None
    except store.ManifestError as exc:
        if writable and pidx == 0:
            store.quarantine(out_dir, os.path.join(out_dir, "manifest.json"), str(exc),
                             then="written again")
        return None
    except ValueError as exc:
        if not overwrite:
            raise ValueError(f"{exc}; use another directory or overwrite=True") from None
        return {"fingerprint": None, "format_version": None}


def _resume(out_dir: str, manifest: dict, overwrite: bool, pidx: int, pcount: int,
            writable: bool) -> set[int]:
    """Chunks of this sweep already on disk, each checked (:func:`store.check_chunk`); a bad
    one is quarantined (to be recomputed). A different sweep's results are refused, or removed
    with ``overwrite``. Process 0 writes the manifest, only if it changed."""
    fp = manifest["fingerprint"]
    old = _read_old_manifest(out_dir, overwrite, writable, pidx)
    if old is not None and (old["fingerprint"] != fp
                            or old["format_version"] != store.FORMAT_VERSION):
        if not overwrite:
            what = ("a different sweep (fingerprint "
                    f"{str(old['fingerprint'])[:12]} != {fp[:12]})"
                    if old["fingerprint"] != fp else
                    f"this sweep in format_version {old['format_version']} (no checksums; "
                    "load_results reads it)")
            raise ValueError(f"{out_dir} holds the results of {what}; use another directory "
                             "or overwrite=True")
        if pidx == 0:  # remove the other sweep's chunks, never this sweep's (other processes')
            for c in store.completed_chunks(out_dir):
                if store.chunk_fingerprint(out_dir, c) != fp:
                    os.unlink(store.chunk_path(out_dir, c))
        old = None
    if pidx == 0 and writable:
        if old != store.with_checksum(manifest):
            store.write_manifest(out_dir, manifest)
        store.remove_stale_temporaries(out_dir)
    elif writable:
        store.remove_stale_temporaries(out_dir, owns=lambda c: c % pcount == pidx,
                                       manifest=False)
    done: set[int] = set()
    for c in sorted(store.completed_chunks(out_dir)):
        if c % pcount != pidx:
            continue
        if c < manifest["n_chunks"]:
            reason = store.check_chunk(out_dir, c, manifest)[1]
        else:
            reason = f"this sweep has only {manifest['n_chunks']} chunks"
        if reason is None:
            done.add(c)
        elif writable:
            store.quarantine(out_dir, store.chunk_path(out_dir, c), reason)
        else:
            raise PermissionError(f"{store.chunk_path(out_dir, c)}: {reason}; {out_dir} is "
                                  "not writable, so it cannot be moved aside and recomputed")
    return done


def _run_chunks(plan: _Plan, todo: list[int], out_dir, prog, on_chunk) -> dict:
    """Run the chunks ``todo``: chunk c computes while chunk c-1 is copied to the host and
    written by a writer thread (or kept in memory). A chunk is reported (progress,
    ``on_chunk``) once its file is complete; on any exit, an interruption included, the write
    in flight is finished before this returns, so a computed chunk handed to the writer is
    never lost."""
    spec = plan.spec
    memory: dict[int, dict[str, np.ndarray]] = {}
    stored: list = []  # [(chunk, n, write future or None)], at most one not yet reported

    def report():
        c, n, write = stored.pop()
        if write is not None:
            write.result()  # re-raises a failed write
        prog.update(n, final=(c == todo[-1]))
        if on_chunk is not None:
            on_chunk({"chunk": c, "start": c * spec.chunk_size,
                      "stop": c * spec.chunk_size + n, "done": prog.done_samples,
                      "total": spec.n_samples})

    with concurrent.futures.ThreadPoolExecutor(1, "jaxterra-sweep-writer") as writer:
        def finish(c, fut):
            cols = plan.columns(c, fut)
            if stored:
                report()
            write = None
            if out_dir is not None:
                write = writer.submit(store.write_chunk, out_dir, c, cols, plan.manifest)
            else:
                memory[c] = cols
            stored.append((c, len(cols["index"]), write))

        pending = None
        for c in todo:  # a loop over chunks; each chunk is one compiled vmap call
            fut = plan.dispatch(c)  # asynchronous where the device allows
            if pending is not None:
                finish(*pending)
            pending = (c, fut)
        if pending is not None:
            finish(*pending)
        if stored:
            report()
    return memory


def _wait_for_all(out_dir: str, n_chunks: int, wait_timeout: float) -> None:
    """With several processes: wait until every chunk of the sweep is on disk."""
    t0 = time.perf_counter()
    while len(store.completed_chunks(out_dir)) < n_chunks:
        if time.perf_counter() - t0 > wait_timeout:
            raise TimeoutError(f"{out_dir}: other processes' chunks did not appear")
        time.sleep(0.5)


def run_sweep(
    spec: SweepSpec,
    out_dir: str | None = None,
    *,
    devices=None,
    progress: bool = True,
    on_chunk: Callable[[dict], None] | None = None,
    overwrite: bool = False,
    process_index: int | None = None,
    process_count: int | None = None,
    wait_timeout: float = 3600.0,
) -> SweepResult:
    """Run a Monte-Carlo sweep chunk by chunk, sharded over devices, resumable on disk.

    Sample ``k`` is drawn from ``fold_in(spec.key(), k)`` (the key of the full 64-bit seed,
    :meth:`SweepSpec.key`; see :mod:`jaxterra.sweep.sampling`), so results do not depend on
    ``chunk_size``, on the devices or on resumption. Each chunk of ``chunk_size`` samples is
    one compiled ``vmap`` call, split evenly over ``devices`` with ``jax.shard_map`` on a
    one-axis ``Mesh`` (the chunk is padded to a multiple of the device count; padded samples
    are computed and dropped).

    Parameters
    ----------
    spec : the sweep
    out_dir : results directory (see :mod:`jaxterra.sweep.store`); None keeps results in
        memory only. Resuming the same sweep, its chunks are checked and skipped; one that
        fails is moved into ``OUT/quarantine/`` (a ``CorruptChunkWarning``) and recomputed;
        another sweep's results: ``ValueError`` unless ``overwrite``. The run holds the
        directory's lock; a finished sweep in a read-only directory is loaded unwritten
    devices : devices to shard each chunk over (default ``jax.local_devices()``); pass one
        device for an unsharded run
    progress : print progress lines to stderr
    on_chunk : called after each chunk is stored with ``{"chunk", "start", "stop", "done",
        "total"}``
    overwrite : replace the results of a different sweep found in ``out_dir`` (the sweep is
        recognised by :meth:`SweepSpec.fingerprint`; for a custom model function only its
        qualified name enters it, so change the name or the directory when you change the code)
    process_index, process_count : this process's rank and the number of processes (default
        ``jax.process_index()``, ``jax.process_count()``, as set by
        ``jax.distributed.initialize``). Process p runs the chunks c with c % count == p on its
        local devices; all processes share ``out_dir``
    wait_timeout : with several processes, how long [s] to wait for the others' chunks before
        loading the whole table

    Returns
    -------
    :class:`SweepResult` (with several processes: the whole table once every process's chunks
    are on disk)

    Raises
    ------
    :class:`~jaxterra.sweep.store.SweepLockedError` (an ``OSError``) naming the lock file and
    its holder if another process writes to ``out_dir``; ``PermissionError`` if chunks remain
    to compute in a read-only ``out_dir``; ``ValueError`` for another sweep's results.
    """
    pidx = jax.process_index() if process_index is None else int(process_index)
    pcount = jax.process_count() if process_count is None else int(process_count)
    if not 0 <= pidx < pcount:
        raise ValueError(f"process_index = {pidx} is outside [0, {pcount})")
    if pcount > 1 and out_dir is None:
        raise ValueError("a sweep over several processes needs a shared out_dir")
    devices = list(jax.local_devices() if devices is None else devices)
    plan = _plan(spec, devices)
    prog = _Progress(progress, spec.n_chunks, spec.n_samples)
    mine = [c for c in range(spec.n_chunks) if c % pcount == pidx]
    if out_dir is None:
        prog.start(0, 0, len(mine))
        memory = _run_chunks(plan, mine, None, prog, on_chunk)
        return SweepResult({k: np.concatenate([memory[c][k] for c in sorted(memory)])
                            for k in plan.manifest["columns"]}, plan.manifest, None)
    if not os.path.isdir(os.path.join(out_dir, "chunks")):
        store.makedirs(os.path.join(out_dir, "chunks"))
    with store.DirectoryLock(out_dir, pidx, pcount):
        done = _resume(out_dir, plan.manifest, overwrite, pidx, pcount,
                       store.is_writable(out_dir))
        _run_rest(plan, [c for c in mine if c not in done], done, out_dir, prog, on_chunk)
        if pcount > 1:
            _wait_for_all(out_dir, spec.n_chunks, wait_timeout)
        return load_results(out_dir)


def _run_rest(plan: _Plan, todo: list[int], done: set[int], out_dir: str, prog, on_chunk):
    """Run the chunks still to compute (refused in a read-only directory)."""
    spec = plan.spec
    if todo and not store.is_writable(out_dir):
        raise PermissionError(f"{out_dir} is not writable and {len(todo)} of "
                              f"{spec.n_chunks} chunks are still to compute")
    prog.start(len(done), sum(_chunk_len(spec, c) for c in done), len(todo))
    _run_chunks(plan, todo, out_dir, prog, on_chunk)


def _chunk_len(spec: SweepSpec, c: int) -> int:
    return min(spec.chunk_size, spec.n_samples - c * spec.chunk_size)
