"""Sweep folders: every chunk checked on resume and on load, quarantined and recomputed when bad;
one writer at a time; finished sweeps open read-only; seeds at their full 64-bit width.

The reference for every repaired folder is an uninterrupted run of the same sweep: the repaired
table must equal it bit for bit.
"""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import textwrap

import jax
import jax.numpy as jnp
import numpy as np
import pytest

from jaxterra import sweep as sw
from jaxterra.sweep import store
from jaxterra.sweep.spec import prng_key

N, CS = 100, 20  # five chunks


def stand_in(x):
    return {"y": jnp.sin(x["a"]) * x["b"], "v": jnp.stack([x["a"], x["a"] * x["b"]])}


def make_spec(seed=8, n=N):
    samples = sw.SampleSpec({"a": sw.Normal(0.0, 1.0), "b": sw.Uniform(1.0, 2.0)})
    return sw.SweepSpec(samples, model=stand_in, n_samples=n, chunk_size=CS, seed=seed)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """An uninterrupted run on disk, its table, and a run of another seed (same layout)."""
    base = tmp_path_factory.mktemp("ref")
    ref = sw.run_sweep(make_spec(), str(base / "ref"), progress=False)
    sw.run_sweep(make_spec(seed=9), str(base / "other_seed"), progress=False)
    return base, ref


def _fresh(reference, tmp_path):
    base, _ = reference
    out = tmp_path / "out"
    shutil.copytree(base / "ref", out)
    return out


def _chunk(out, c):
    return out / "chunks" / f"chunk_{c:08d}.npz"


def _flip_in_column(path, values, bit=3):
    """Flip one bit in the middle of a column's stored bytes (located in the file)."""
    raw = bytearray(path.read_bytes())
    at = raw.find(np.ascontiguousarray(values).tobytes())
    assert at > 0
    raw[at + values.nbytes // 2] ^= 1 << bit
    path.write_bytes(bytes(raw))


def _swap(out, base):
    a, b = _chunk(out, 1), _chunk(out, 3)
    tmp = out / "x.npz"
    os.replace(a, tmp), os.replace(b, a), os.replace(tmp, b)
    return {1, 3}


def _duplicate(out, base):
    shutil.copyfile(_chunk(out, 1), _chunk(out, 3))
    return {3}


def _foreign_seed(out, base):
    shutil.copyfile(_chunk(base / "other_seed", 2), _chunk(out, 2))
    return {2}


def _truncate(out, base):
    p = _chunk(out, 2)
    p.write_bytes(p.read_bytes()[: p.stat().st_size // 2])
    return {2}


def _bit_flip(out, base):
    y = sw.load_results(str(base / "ref"))["y"][2 * CS:3 * CS]
    _flip_in_column(_chunk(out, 2), y)
    return {2}


def _rewritten(out, base):
    """A valid zip, its identity record intact, one value changed: only the checksum sees it."""
    with open(_chunk(out, 2), "rb") as fh, np.load(fh) as z:
        arrays = {k: z[k] for k in z.files}
    arrays["y"] = arrays["y"].copy()
    arrays["y"][7] = np.nextafter(arrays["y"][7], np.inf)
    np.savez(_chunk(out, 2), **arrays)
    return {2}


CASES = {"swap": (_swap, "holds chunk"), "duplicate": (_duplicate, "holds chunk 1"),
         "foreign_seed": (_foreign_seed, "another sweep .seed 9"),
         "truncation": (_truncate, "unreadable"), "bit_flip": (_bit_flip, "CRC|checksum"),
         "rewritten": (_rewritten, "checksum does not match")}


@pytest.mark.parametrize("case", list(CASES))
def test_corrupted_chunk_detected_quarantined_recomputed(reference, tmp_path, case):
    base, ref = reference
    out = _fresh(reference, tmp_path)
    damage, reason = CASES[case]
    bad = damage(out, base)
    # on load: detected, named, never used, nothing written
    with pytest.raises(ValueError, match="fail their check") as exc:
        sw.load_results(str(out))
    assert f"chunk_{min(bad):08d}.npz" in str(exc.value)
    with pytest.warns(store.CorruptChunkWarning) as rec:
        part = sw.load_results(str(out), allow_partial=True)
    assert any(re.search(reason, str(w.message)) for w in rec), [str(w.message) for w in rec]
    assert len(part) == N - CS * len(bad)
    # on resume: quarantined (with a warning naming the file), recomputed, bit-identical
    ran = []
    with pytest.warns(store.CorruptChunkWarning) as rec:
        r = sw.run_sweep(make_spec(), str(out), progress=False,
                         on_chunk=lambda i: ran.append(i["chunk"]))
    named = sorted(str(w.message).split(":")[0] for w in rec)
    assert named == [str(_chunk(out, c)) for c in sorted(bad)]
    assert set(ran) == bad
    assert sorted(p.name for p in (out / "quarantine").iterdir()) == \
        sorted(f"chunk_{c:08d}.npz" for c in bad)
    for res in (r, sw.load_results(str(out))):
        assert set(res.columns) == set(ref.columns)
        for k in ref.columns:
            assert res[k].dtype == ref[k].dtype and np.array_equal(res[k], ref[k]), k


def test_no_single_bit_flip_goes_unnoticed(reference, tmp_path):
    """A bit flipped in every third byte of a chunk file (bit = position mod 8): detected, or
    the checked columns are exactly the original ones (zip timestamps and the like)."""
    base, ref = reference
    src = _chunk(base / "ref", 1)
    raw = src.read_bytes()
    m = store.read_manifest(str(base / "ref"))
    good, reason = store.check_chunk(str(base / "ref"), 1, m)
    assert reason is None
    out = tmp_path
    (out / "chunks").mkdir()
    data_regions = [(raw.find(good[k].tobytes()), good[k].nbytes) for k in good]
    detected = harmless = 0
    for pos in range(0, len(raw), 3):
        b = bytearray(raw)
        b[pos] ^= 1 << (pos % 8)
        _chunk(out, 1).write_bytes(bytes(b))
        cols, why = store.check_chunk(str(out), 1, m)
        if why is not None:
            detected += 1
            continue
        harmless += 1
        assert all(np.array_equal(cols[k], good[k]) and cols[k].dtype == good[k].dtype
                   for k in good), pos
        assert not any(a <= pos < a + n for a, n in data_regions), pos
    assert detected > 0.8 * (detected + harmless), (detected, harmless)


def test_corrupt_manifest_on_load_and_on_resume(reference, tmp_path):
    base, ref = reference
    out = _fresh(reference, tmp_path)
    p = out / "manifest.json"
    text = p.read_text().replace(f'"n_samples": {N}', f'"n_samples": {N - 1}')
    assert text != p.read_text()
    p.write_text(text)
    with pytest.raises(store.ManifestError, match="checksum"):
        sw.load_results(str(out))
    ran = []
    with pytest.warns(store.CorruptChunkWarning, match="manifest.json"):
        r = sw.run_sweep(make_spec(), str(out), progress=False,
                         on_chunk=lambda i: ran.append(i["chunk"]))
    assert ran == []  # the chunks carry their own identity: all kept
    assert (out / "quarantine" / "manifest.json").exists()
    for k in ref.columns:
        assert np.array_equal(r[k], ref[k])


def test_version_one_folder_read_with_warning_and_not_resumed(reference, tmp_path):
    base, ref = reference
    out = _fresh(reference, tmp_path)
    m = json.loads((out / "manifest.json").read_text())
    m["format_version"] = 1
    del m["checksum"]
    (out / "manifest.json").write_text(json.dumps(m))
    for c in range(N // CS):  # the version-1 chunk: columns only
        cols = store.read_chunk(str(out), c)
        np.savez(_chunk(out, c), **cols)
    with pytest.warns(UserWarning, match="format_version 1"):
        old = sw.load_results(str(out))
    for k in ref.columns:
        assert np.array_equal(old[k], ref[k])
    with pytest.raises(ValueError, match="format_version 1"):
        sw.run_sweep(make_spec(), str(out), progress=False)
    m["format_version"] = 3
    (out / "manifest.json").write_text(json.dumps(m))
    with pytest.raises(ValueError, match="format_version 3; this jaxterra reads 1, 2"):
        sw.load_results(str(out))


# ---------------------------------------------------------------------------- one writer
def test_second_writer_refused_while_first_runs(reference, tmp_path):
    out = str(tmp_path / "out")
    refused = []

    def second_writer(info):  # runs while the first run_sweep holds the lock
        if info["chunk"] == 1:
            with pytest.raises(store.SweepLockedError) as exc:
                sw.run_sweep(make_spec(seed=9), out, progress=False, overwrite=True)
            refused.append(str(exc.value))

    r = sw.run_sweep(make_spec(), out, progress=False, on_chunk=second_writer)
    assert len(refused) == 1
    assert os.path.join(out, "writer.lock") in refused[0] and f"pid {os.getpid()}" in refused[0]
    for k in reference[1].columns:  # the first sweep's table is its own
        assert np.array_equal(r[k], reference[1][k])


HOLDER = textwrap.dedent(r"""
    import sys, time
    from jaxterra.sweep import store
    with store.DirectoryLock(sys.argv[1]):
        print("locked", flush=True)
        time.sleep(120)
""")


def test_lock_held_by_another_process_names_it_and_dies_with_it(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    env = dict(os.environ, JAX_PLATFORMS="cpu")
    proc = subprocess.Popen([sys.executable, "-c", HOLDER, str(out)], env=env,
                            stdout=subprocess.PIPE, text=True)
    try:
        assert proc.stdout.readline().strip() == "locked"
        with pytest.raises(store.SweepLockedError, match=f"writer.lock is held by pid "
                                                          f"{proc.pid} on "):
            sw.run_sweep(make_spec(n=20), str(out), progress=False)
        assert not (out / "manifest.json").exists()  # refused before anything was written
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
        proc.stdout.close()
    r = sw.run_sweep(make_spec(n=20), str(out), progress=False)  # released by the kill
    assert len(r) == 20


def test_lock_of_a_multi_process_sweep(tmp_path):
    out = str(tmp_path)
    with store.DirectoryLock(out, 0, 2), store.DirectoryLock(out, 1, 2):
        for idx, count in ((0, 1), (0, 2), (1, 2), (0, 3)):
            with pytest.raises(store.SweepLockedError, match="writer"):
                with store.DirectoryLock(out, idx, count):
                    pass
    with store.DirectoryLock(out) as lk:
        assert lk.locked


# ---------------------------------------------------------------------------- read-only
def _snapshot(folder):
    out = {}
    for root, dirs, files in os.walk(folder):
        for n in dirs + files:
            p = os.path.join(root, n)
            st = os.stat(p)
            out[p] = (st.st_ino, st.st_mtime_ns, st.st_size)
    return out


def test_finished_sweep_is_not_rewritten(reference, tmp_path):
    out = _fresh(reference, tmp_path)
    sw.run_sweep(make_spec(), str(out), progress=False)  # creates its lock file
    before = _snapshot(out)
    sw.load_results(str(out))
    ran = []
    sw.run_sweep(make_spec(), str(out), progress=False, on_chunk=ran.append)
    after = _snapshot(out)
    lock = str(out / "writer.lock")  # the lock file alone is written (the holder's pid)
    assert ran == [] and lock in after
    assert {k: v for k, v in after.items() if k != lock} == \
        {k: v for k, v in before.items() if k != lock}


READER = textwrap.dedent(r"""
    import os, sys
    import jax.numpy as jnp, numpy as np
    import jaxterra.sweep as sw

    def stand_in(x):
        return {"y": jnp.sin(x["a"]) * x["b"], "v": jnp.stack([x["a"], x["a"] * x["b"]])}

    spec = sw.SweepSpec(sw.SampleSpec({"a": sw.Normal(0.0, 1.0), "b": sw.Uniform(1.0, 2.0)}),
                        model=stand_in, n_samples=100, chunk_size=20, seed=8)
    mode, out = sys.argv[1], sys.argv[2]
    if mode == "write":
        sw.run_sweep(spec, out, progress=False)
        sys.exit(0)
    assert not os.access(out, os.W_OK)
    a = sw.load_results(out)
    b = sw.run_sweep(spec, out, progress=False)
    assert all(np.array_equal(a[k], b[k]) for k in a.columns) and len(a) == 100
    try:
        sw.run_sweep(spec, out + "_partial", progress=False)
    except PermissionError as exc:
        print("REFUSED", exc)
    print("READ-ONLY OK")
""")


def test_read_only_folder_opens(tmp_path):
    """A finished sweep in a folder this process cannot write: loaded and re-run without a
    write; a folder that needs work says so (as root, the reader runs without the
    capabilities that override file permissions)."""
    root = tempfile.mkdtemp(dir="/tmp")
    try:
        os.chmod(root, 0o755)
        out = os.path.join(root, "out")
        env = dict(os.environ, JAX_PLATFORMS="cpu", PYTHONDONTWRITEBYTECODE="1")
        w = subprocess.run([sys.executable, "-c", READER, "write", out], env=env,
                           capture_output=True, text=True, timeout=120)
        assert w.returncode == 0, w.stderr
        shutil.copytree(out, out + "_partial")
        os.unlink(os.path.join(out + "_partial", "chunks", "chunk_00000004.npz"))
        for folder in (out, out + "_partial"):
            for r, ds, fs in os.walk(folder):
                for n in fs:
                    os.chmod(os.path.join(r, n), 0o444)
                os.chmod(r, 0o555)
        cmd = [sys.executable, "-c", READER, "read", out]
        if os.geteuid() == 0:  # root without the capabilities that bypass permissions
            if shutil.which("setpriv") is None:
                pytest.skip("running as root without setpriv: permissions do not apply")
            cmd = ["setpriv", "--bounding-set=-dac_override,-dac_read_search,-fowner"] + cmd
        before = _snapshot(root)
        p = subprocess.run(cmd, env=env, cwd=root, capture_output=True, text=True,
                           timeout=120)
        assert p.returncode == 0, p.stderr
        assert "READ-ONLY OK" in p.stdout
        assert "REFUSED" in p.stdout and "is not writable" in p.stdout, p.stdout
        assert _snapshot(root) == before
    finally:
        for r, ds, fs in os.walk(root):
            os.chmod(r, 0o755)
        shutil.rmtree(root)


# ---------------------------------------------------------------------------- seeds
def test_seeds_use_their_full_width():
    lo = sw.run_sweep(make_spec(seed=5, n=40), progress=False)
    hi = sw.run_sweep(make_spec(seed=5 + 2**32, n=40), progress=False)
    assert not np.array_equal(lo["a"], hi["a"])  # no aliasing of seed mod 2**32
    assert make_spec(seed=5).fingerprint() != make_spec(seed=5 + 2**32).fingerprint()
    # the key is threefry's 64-bit seed split [hi, lo]: below 2**32 exactly PRNGKey's
    for s in (0, 5, 2**31, 2**32 - 1):
        assert np.array_equal(np.asarray(prng_key(s)), np.asarray(jax.random.PRNGKey(s)))
    assert np.asarray(prng_key(5 + 2**32)).tolist() == [1, 5]
    assert np.asarray(prng_key(2**64 - 1)).tolist() == [2**32 - 1, 2**32 - 1]
    assert make_spec(seed=np.uint64(2**64 - 1)).seed == 2**64 - 1


@pytest.mark.parametrize("seed, why", [(-1, "outside"), (2**64, "outside"),
                                       (1.0, "not an integer"), ("3", "not an integer"),
                                       (True, "not an integer")])
def test_bad_seed_is_a_value_error(seed, why):
    with pytest.raises(ValueError, match=f"seed = .* {why}.*2\\*\\*64 - 1"):
        make_spec(seed=seed)
    cfg = sw.config.example_config()
    cfg["seed"] = seed
    with pytest.raises(ValueError, match=f"^seed = .* {why}"):
        sw.spec_from_config(cfg)
