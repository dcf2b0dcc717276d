"""On-disk results of a sweep: one checked ``.npz`` per chunk and a JSON manifest (format 2).

Layout of a results directory::

    OUT/
      manifest.json          what the sweep is (written before the first chunk)
      writer.lock            lock of the writing process (its pid and host inside)
      writer.<p>.lock        with several processes: one per process rank p
      chunks/
        chunk_00000000.npz   samples [0, chunk_size)
        chunk_00000001.npz   samples [chunk_size, 2 chunk_size)
        ...
      quarantine/            chunk files that failed their check, moved aside (kept, never read)

``manifest.json`` holds ``format`` (``"jaxterra.sweep"``), ``format_version`` (2),
``n_samples``, ``chunk_size``, ``n_chunks``, ``seed``, ``dtype`` (of the floating columns),
``config`` (the sweep's JSON config, or null for a sweep built in Python), ``fingerprint`` (a
hash of everything that determines the samples and the model: a resumed sweep must match it),
``model`` (a description of the model), ``columns`` (for each column its ``dtype``, its
per-sample ``shape`` (``[]`` for a scalar, ``[3]`` for a metric at three slips), ``role``
(``"input"``, ``"output"`` or ``"index"``), ``unit`` and description where known) and
``checksum``: ``"sha256:<hex>"`` of the manifest's canonical JSON (keys sorted, separators
``","`` and ``":"``) without the ``checksum`` key.

Each chunk file is a NumPy ``.npz`` (uncompressed) with one array per column, its first axis
the samples of that chunk, ``index`` (the global sample indices, int64) and ``_jaxterra_chunk``:
the chunk's identity record, UTF-8 JSON stored as a uint8 array, with ``fingerprint`` and
``seed`` (of the sweep that wrote it), ``chunk`` (its number), ``start`` and ``stop`` (its
samples ``[start, stop)``) and ``checksum``: ``"sha256:<hex>"`` over the columns in sorted name
order, each contributing the JSON ``[name, dtype.str, shape]`` and then its C-order bytes
(:func:`columns_checksum`).

Checks: a chunk file is used only if it reads as an ``.npz``, its identity record names this
sweep's fingerprint, its own chunk number and sample range, its checksum matches its content,
its columns, dtypes and shapes are the manifest's, and its ``index`` is ``start, ..., stop - 1``
(:func:`check_chunk`). A resumed sweep checks every chunk it finds; one that fails (a truncated
or altered file, a chunk renamed, copied or taken from another sweep) is moved into
``quarantine/`` with a warning naming it and is computed again. :func:`load_columns` runs the
same checks and never writes: a bad chunk counts as missing.

Writes: every file is written to a temporary name in its folder, flushed with ``fsync``,
renamed with :func:`os.replace` (atomic on POSIX filesystems) and the folder is then synced, so
a file that exists is complete and a rename survives a power loss. A writer holds
:class:`DirectoryLock` (``fcntl.flock``, released when the process exits, however it exits);
a second writer is refused with :class:`SweepLockedError`. A directory that needs no write
(a finished sweep) opens read-only: the manifest is rewritten only when it changed.

Versions: this module writes format 2 and reads 1 and 2; a version-1 folder (no checksums) is
read with a warning, its chunks checked for their columns and sample ranges only.

Read results with :func:`load_results` (NumPy only; no JAX needed), or directly::

    m = json.load(open("OUT/manifest.json"))
    cols = [np.load(f"OUT/chunks/chunk_{c:08d}.npz") for c in range(m["n_chunks"])]
"""

from __future__ import annotations

import errno
import glob
import hashlib
import json
import os
import socket
import tempfile
import warnings
from typing import Any

import numpy as np

try:
    import fcntl
except ImportError:  # pragma: no cover - not POSIX
    fcntl = None

__all__ = ["FORMAT", "FORMAT_VERSION", "META", "SweepLockedError", "ManifestError",
           "CorruptChunkWarning", "DirectoryLock", "chunk_path", "write_manifest",
           "read_manifest", "write_chunk", "read_chunk", "check_chunk", "columns_checksum",
           "completed_chunks", "quarantine", "load_columns", "is_writable"]

FORMAT = "jaxterra.sweep"
FORMAT_VERSION = 2
READS = (1, 2)
META = "_jaxterra_chunk"  # the identity record's name inside a chunk file
_RO_ERRNOS = (errno.EACCES, errno.EPERM, errno.EROFS)


class SweepLockedError(OSError):
    """Another process holds the lock of a results directory (``lock_path``, ``holder``)."""

    def __init__(self, message: str, lock_path: str, holder: str | None = None):
        super().__init__(message)
        self.lock_path, self.holder = lock_path, holder


class ManifestError(ValueError):
    """``manifest.json`` cannot be trusted: unreadable, not JSON, or its checksum fails."""


class CorruptChunkWarning(RuntimeWarning):
    """A chunk file failed its check and was moved into ``quarantine/`` to be recomputed."""


def chunk_path(out_dir: str, chunk: int) -> str:
    """Path of chunk number ``chunk``."""
    return os.path.join(out_dir, "chunks", f"chunk_{chunk:08d}.npz")


def _fsync_dir(d: str) -> None:
    try:
        fd = os.open(d, os.O_RDONLY)
    except OSError:  # pragma: no cover - platforms without directory handles
        return
    try:
        os.fsync(fd)
    except OSError:  # pragma: no cover - filesystems that refuse fsync on a directory
        pass
    finally:
        os.close(fd)


def makedirs(d: str) -> None:
    """``os.makedirs`` with the new entries synced into their parents."""
    if os.path.isdir(d):
        return
    makedirs(os.path.dirname(os.path.abspath(d)))
    try:
        os.mkdir(d)
    except FileExistsError:
        return
    _fsync_dir(os.path.dirname(os.path.abspath(d)))


def is_writable(out_dir: str) -> bool:
    """Whether files can be created in ``out_dir`` and its ``chunks/`` (if present)."""
    sub = os.path.join(out_dir, "chunks")
    return os.access(out_dir, os.W_OK) and (not os.path.isdir(sub) or os.access(sub, os.W_OK))


def _atomic_write_bytes(path: str, write) -> None:
    d = os.path.dirname(path)
    makedirs(d)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", suffix=".tmp", dir=d)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    _fsync_dir(d)


# ---------------------------------------------------------------------------- manifest
def _canonical(obj) -> bytes:
    return json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()


def manifest_checksum(manifest: dict[str, Any]) -> str:
    body = {k: v for k, v in manifest.items() if k != "checksum"}
    return "sha256:" + hashlib.sha256(_canonical(body)).hexdigest()


def with_checksum(manifest: dict[str, Any]) -> dict[str, Any]:
    """The manifest as stored: JSON types only, and its ``checksum``."""
    m = json.loads(_canonical({k: v for k, v in manifest.items() if k != "checksum"}))
    m["checksum"] = manifest_checksum(m)
    return m


def write_manifest(out_dir: str, manifest: dict[str, Any]) -> None:
    """Write ``manifest.json`` (with its checksum) atomically."""
    text = json.dumps(with_checksum(manifest), indent=1, sort_keys=True).encode()
    _atomic_write_bytes(os.path.join(out_dir, "manifest.json"), lambda fh: fh.write(text))


def read_manifest(out_dir: str) -> dict[str, Any]:
    """Read and check ``manifest.json``.

    Raises
    ------
    FileNotFoundError if absent; :class:`ManifestError` (a ``ValueError``) if it is not JSON
    or its checksum fails; ``ValueError`` for another format or an unknown format version.
    """
    path = os.path.join(out_dir, "manifest.json")
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        m = json.loads(raw.decode("utf-8"))
    except ValueError as exc:  # UnicodeDecodeError and JSONDecodeError
        raise ManifestError(f"{path} is corrupt: not JSON ({exc})") from None
    if not isinstance(m, dict) or m.get("format") != FORMAT:
        raise ValueError(f"{path} is not a {FORMAT} manifest")
    v = m.get("format_version")
    if v not in READS:
        raise ValueError(f"{path} has format_version {v!r}; this jaxterra reads "
                         f"{', '.join(map(str, READS))} (written by a newer jaxterra?)")
    if v >= 2 and m.get("checksum") != manifest_checksum(m):
        raise ManifestError(f"{path} is corrupt: its checksum does not match its content")
    keys = ("n_samples", "chunk_size", "n_chunks", "fingerprint", "columns")
    if any(k not in m for k in keys) or not isinstance(m["columns"], dict):
        raise ManifestError(f"{path} is corrupt: it lacks one of {list(keys)}")
    return m


# ---------------------------------------------------------------------------- chunks
def columns_checksum(columns: dict[str, np.ndarray]) -> str:
    """``"sha256:<hex>"`` of the columns: per name in sorted order ``[name, dtype, shape]`` as
    JSON, then the array's C-order bytes."""
    h = hashlib.sha256()
    for k in sorted(columns):
        a = np.ascontiguousarray(columns[k])
        h.update(json.dumps([k, a.dtype.str, list(a.shape)]).encode())
        h.update(a.tobytes())
    return "sha256:" + h.hexdigest()


def chunk_range(manifest: dict[str, Any], chunk: int) -> tuple[int, int]:
    """Samples ``[start, stop)`` of chunk ``chunk``."""
    start = chunk * manifest["chunk_size"]
    return start, min(start + manifest["chunk_size"], manifest["n_samples"])


def write_chunk(out_dir: str, chunk: int, columns: dict[str, np.ndarray],
                manifest: dict[str, Any]) -> None:
    """Write one chunk's columns with its identity record, atomically."""
    if META in columns:
        raise ValueError(f"a column may not be named {META!r}")
    start, stop = chunk_range(manifest, chunk)
    meta = {"format": FORMAT, "format_version": FORMAT_VERSION,
            "fingerprint": manifest["fingerprint"], "seed": manifest["seed"], "chunk": chunk,
            "start": start, "stop": stop, "checksum": columns_checksum(columns)}
    arrays = dict(columns)
    arrays[META] = np.frombuffer(_canonical(meta), dtype=np.uint8)
    _atomic_write_bytes(chunk_path(out_dir, chunk), lambda fh: np.savez(fh, **arrays))


def _read_npz(path: str) -> dict[str, np.ndarray]:
    with open(path, "rb") as fh, np.load(fh, allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


def read_chunk(out_dir: str, chunk: int) -> dict[str, np.ndarray]:
    """The arrays of a chunk file, unchecked (the identity record left out)."""
    arrays = _read_npz(chunk_path(out_dir, chunk))
    arrays.pop(META, None)
    return arrays


def _identity(arrays: dict, manifest: dict, chunk: int) -> str | None:
    """Why the identity record does not match (None if it does)."""
    raw = arrays.pop(META, None)
    if raw is None:
        return "it carries no identity record"
    try:
        meta = json.loads(np.asarray(raw, dtype=np.uint8).tobytes().decode("utf-8"))
        assert isinstance(meta, dict)
    except (ValueError, AssertionError, TypeError):
        return "its identity record is unreadable"
    fp = manifest["fingerprint"]
    if meta.get("fingerprint") != fp:
        return (f"it belongs to another sweep (seed {meta.get('seed')!r}, fingerprint "
                f"{str(meta.get('fingerprint'))[:12]}; this sweep: seed {manifest.get('seed')}"
                f", fingerprint {fp[:12]})")
    start, stop = chunk_range(manifest, chunk)
    got = (meta.get("chunk"), meta.get("start"), meta.get("stop"))
    if got != (chunk, start, stop):
        return (f"it holds chunk {got[0]!r} (samples [{got[1]}, {got[2]})), not chunk {chunk} "
                f"(samples [{start}, {stop}))")
    if meta.get("checksum") != columns_checksum(arrays):
        return "its checksum does not match its content (the file was altered)"
    return None


def check_chunk(out_dir: str, chunk: int, manifest: dict[str, Any]):
    """Read and check one chunk file against ``manifest`` (see the module's Checks).

    Returns
    -------
    (columns, None) for a good chunk, (None, reason) for a bad or missing one.
    """
    path = chunk_path(out_dir, chunk)
    try:
        arrays = _read_npz(path)
    except FileNotFoundError:
        return None, "it is missing"
    except Exception as exc:  # truncated or altered zip: any error of zipfile or NumPy
        return None, f"it is unreadable ({type(exc).__name__}: {exc})"
    if manifest["format_version"] >= 2:
        reason = _identity(arrays, manifest, chunk)
        if reason is not None:
            return None, reason
    arrays.pop(META, None)
    if set(arrays) != set(manifest["columns"]):
        return None, f"its columns {sorted(arrays)} are not the manifest's"
    start, stop = chunk_range(manifest, chunk)
    for k, spec in manifest["columns"].items():
        a = arrays[k]
        if a.dtype != np.dtype(spec["dtype"]) or a.shape != (stop - start, *spec["shape"]):
            return None, (f"its column {k!r} is {a.dtype}{list(a.shape)}, not "
                          f"{spec['dtype']}{[stop - start, *spec['shape']]}")
    if not np.array_equal(arrays["index"], np.arange(start, stop)):
        return None, f"its index column is not the samples [{start}, {stop})"
    return arrays, None


def chunk_fingerprint(out_dir: str, chunk: int) -> str | None:
    """The fingerprint in a chunk file's identity record (None if unreadable)."""
    try:
        meta = json.loads(_read_npz(chunk_path(out_dir, chunk))[META].tobytes().decode())
        return meta.get("fingerprint") if isinstance(meta, dict) else None
    except Exception:
        return None


def completed_chunks(out_dir: str) -> set[int]:
    """Numbers of the chunks whose files exist (checked by :func:`check_chunk` before use)."""
    done = set()
    for p in glob.glob(os.path.join(out_dir, "chunks", "chunk_*.npz")):
        stem = os.path.basename(p)[len("chunk_"):-len(".npz")]
        if stem.isdigit():
            done.add(int(stem))
    return done


def quarantine(out_dir: str, path: str, reason: str, then: str = "recomputed") -> str:
    """Move ``path`` into ``OUT/quarantine/`` (a free name), warn naming both and saying what
    ``then`` happens to it; return the new path."""
    qdir = os.path.join(out_dir, "quarantine")
    makedirs(qdir)
    base, n = os.path.basename(path), 0
    dest = os.path.join(qdir, base)
    while os.path.exists(dest):
        n += 1
        dest = os.path.join(qdir, f"{base}.{n}")
    os.replace(path, dest)
    _fsync_dir(qdir)
    _fsync_dir(os.path.dirname(path))
    warnings.warn(f"{path}: {reason}; moved to {dest}, it will be {then}",
                  CorruptChunkWarning, stacklevel=3)
    return dest


def remove_stale_temporaries(out_dir: str, owns=lambda c: True, manifest: bool = True) -> int:
    """Delete temporary files left by a killed writer, for the chunks ``c`` with ``owns(c)``
    (and the manifest's if ``manifest``); returns how many."""
    paths = []
    for p in glob.glob(os.path.join(out_dir, "chunks", ".chunk_*.tmp")):
        stem = os.path.basename(p)[len(".chunk_"):].split(".", 1)[0]
        if stem.isdigit() and owns(int(stem)):
            paths.append(p)
    if manifest:
        paths += glob.glob(os.path.join(out_dir, ".manifest.json.*.tmp"))
    n = 0
    for p in paths:
        try:
            os.unlink(p)
            n += 1
        except FileNotFoundError:  # pragma: no cover - raced with another process
            pass
    return n


# ---------------------------------------------------------------------------- lock
class DirectoryLock:
    """Exclusive write access to a results directory, as a context manager.

    One process (``process_count == 1``) takes ``OUT/writer.lock`` exclusively. The processes
    of one multi-process sweep share ``writer.lock`` and each takes ``OUT/writer.<p>.lock``
    exclusively: they exclude any single writer, and another multi-process sweep is refused at
    its process 0. ``fcntl.flock`` locks are released when the file is closed, and so when the
    process ends, even by ``SIGKILL``; the lock files stay. A directory where the lock file
    cannot be created (read-only) is opened without a lock; ``locked`` says which.

    Raises
    ------
    :class:`SweepLockedError` on entry if another process holds the lock.
    """

    def __init__(self, out_dir: str, process_index: int = 0, process_count: int = 1):
        self.out_dir, self.index, self.count = out_dir, process_index, process_count
        self._fds: list[tuple[int, bool]] = []
        self.locked = False

    def _files(self):
        main = os.path.join(self.out_dir, "writer.lock")
        if self.count == 1:
            return [(main, True)]
        return [(main, False),
                (os.path.join(self.out_dir, f"writer.{self.index}.lock"), True)]

    def __enter__(self) -> DirectoryLock:
        if fcntl is None:  # pragma: no cover
            warnings.warn(f"{self.out_dir}: no fcntl here, the directory is not locked")
            return self
        try:
            for path, exclusive in self._files():
                self._take(path, exclusive)
        except BaseException:
            self.__exit__(None, None, None)
            raise
        self.locked = bool(self._fds)
        return self

    def _take(self, path: str, exclusive: bool) -> None:
        try:
            fd, writable = os.open(path, os.O_RDWR | os.O_CREAT, 0o644), True
        except OSError as exc:
            if exc.errno not in _RO_ERRNOS:
                raise
            try:
                fd, writable = os.open(path, os.O_RDONLY), False
            except FileNotFoundError:
                return  # read-only directory without a lock file: nobody can write here
        try:
            fcntl.flock(fd, (fcntl.LOCK_EX if exclusive else fcntl.LOCK_SH) | fcntl.LOCK_NB)
        except BlockingIOError:
            holder = os.pread(fd, 200, 0).decode("utf-8", "replace").strip() or None
            os.close(fd)
            raise SweepLockedError(
                f"{self.out_dir} is being written by another process: the lock {path} is held by "
                f"{holder or 'another process'}; wait for it to end or use another directory",
                path, holder) from None
        except OSError as exc:  # pragma: no cover - filesystems without flock
            os.close(fd)
            warnings.warn(f"{path}: cannot lock ({exc}); concurrent writers are not detected")
            return
        self._fds.append((fd, writable and exclusive))
        if writable and (exclusive or self.index == 0):
            who = f"pid {os.getpid()} on {socket.gethostname()}"
            if self.count > 1:
                who += f" (process {self.index} of {self.count})"
            os.ftruncate(fd, 0)
            os.pwrite(fd, (who + "\n").encode(), 0)

    def __exit__(self, *exc) -> None:
        for fd, clear in reversed(self._fds):
            if clear:
                os.ftruncate(fd, 0)
            os.close(fd)  # releases the flock
        self._fds.clear()
        self.locked = False


# ---------------------------------------------------------------------------- reading
def load_columns(out_dir: str, *, allow_partial: bool = False) -> tuple[dict, dict]:
    """All columns of a results directory concatenated in sample order, every chunk checked
    (:func:`check_chunk`); nothing is written.

    Returns
    -------
    columns : dict name -> array with first axis the samples (``index`` included)
    manifest : the manifest dict

    Raises
    ------
    ValueError
        if chunks are missing or fail their check (unless ``allow_partial``: then the good
        chunks only, with a warning for each bad one)
    ManifestError
        for a corrupt manifest
    """
    m = read_manifest(out_dir)
    if m["format_version"] < FORMAT_VERSION:
        warnings.warn(f"{out_dir} was written with format_version {m['format_version']}: its "
                      "chunks carry no checksum, only their columns and ranges are checked")
    done = completed_chunks(out_dir)
    parts, missing, bad = [], [], []
    for c in range(m["n_chunks"]):
        if c not in done:
            missing.append(c)
            continue
        cols, reason = check_chunk(out_dir, c, m)
        if reason is None:
            parts.append(cols)
        else:
            bad.append((c, reason))
    if (missing or bad) and not allow_partial:
        msg = f"{out_dir}: "
        if missing:
            msg += (f"{len(missing)} of {m['n_chunks']} chunks are missing (first: "
                    f"{missing[0]}); ")
        if bad:
            msg += (f"{len(bad)} chunk(s) fail their check (first: {chunk_path(out_dir, bad[0][0])}"
                    f": {bad[0][1]}); ")
        raise ValueError(msg + "run the sweep again to compute them, or pass allow_partial=True")
    for c, reason in bad:
        warnings.warn(f"{chunk_path(out_dir, c)}: {reason}; left out", CorruptChunkWarning)
    cols = {}
    for name, spec in m["columns"].items():
        if parts:
            cols[name] = np.concatenate([p[name] for p in parts], axis=0)
        else:
            cols[name] = np.zeros((0, *spec["shape"]), dtype=spec["dtype"])
    return cols, m
