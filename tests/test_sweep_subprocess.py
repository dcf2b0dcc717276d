"""Sweeps in real subprocesses: sharded over 4 forced CPU devices, and killed then resumed."""

import json
import os
import signal
import subprocess
import sys
import textwrap
import time

import numpy as np

import jaxterra.sweep as sw

SHARDED = textwrap.dedent(r"""
    import json, sys
    import jax, numpy as np
    import jaxterra.sweep as sw
    from jaxterra.sweep import run as R
    assert len(jax.devices()) == 4, jax.devices()
    cfg = json.loads(sys.argv[1])
    spec = sw.spec_from_config(cfg)
    one = [jax.devices()[0]]
    out = {"max_rel": 0.0, "equal": True}
    for cs in (10,):  # 10 samples per chunk: padded to 12, 3 per device
        s = spec.replace(chunk_size=cs)
        a = sw.run_sweep(s, progress=False)                 # all 4 local devices
        b = sw.run_sweep(s, progress=False, devices=one)    # unsharded
        for k in a.columns:
            x, y = np.asarray(a[k], float), np.asarray(b[k], float)
            out["equal"] &= bool(np.array_equal(x, y))
            d = np.max(np.abs(x - y) / np.maximum(np.abs(y), 1.0)) if x.size else 0.0
            out["max_rel"] = max(out["max_rel"], float(d))
        out[f"n_{cs}"] = len(a)
    # the sharded chunk function really splits the samples over the 4 devices
    mesh = R._mesh(jax.devices())
    fn = R._chunk_function(spec.samples, spec.model, mesh)
    chol = spec.samples.cholesky()
    x, y = fn(jax.random.PRNGKey(0), spec.samples.distributions(), chol,
              jax.numpy.arange(12, dtype=jax.numpy.uint32))
    out["devices"] = len(y["drawbar_pull_coefficient"].sharding.device_set)
    out["shards"] = [s.data.shape[0] for s in y["status"].addressable_shards]
    print(json.dumps(out))
""")

CFG = {
    "n_samples": 30, "seed": 11,
    "soil": {"c": {"dist": "uniform", "low": 500.0, "high": 1500.0},
             "phi": {"dist": "normal", "mean": 0.45, "std": 0.03}, "k_c": 990.0,
             "k_phi": {"dist": "lognormal", "mu": 14.2, "sigma": 0.2}, "n": 1.1, "K": 0.025},
    "gear": {"type": "rigid_wheel", "radius": 0.5, "width": 0.3},
    "load": {"dist": "uniform", "low": 2000.0, "high": 3000.0},
    "slope": {"dist": "uniform", "low": 0.0, "high": 0.3},
    "slips": [0.2], "peak_slips": [0.1, 0.4],
    "metrics": ["drawbar_pull_coefficient", "go"],
}


def _env(**extra):
    env = dict(os.environ, JAX_PLATFORMS="cpu")
    env.pop("XLA_FLAGS", None)
    env.update(extra)
    return env


def test_sharded_equals_unsharded_on_four_cpu_devices():
    env = _env(XLA_FLAGS="--xla_force_host_platform_device_count=4")
    p = subprocess.run([sys.executable, "-c", SHARDED, json.dumps(CFG)], env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    out = json.loads(p.stdout.strip().splitlines()[-1])
    assert out["devices"] == 4 and out["shards"] == [3, 3, 3, 3]
    assert out["n_10"] == 30
    # the same numbers: per-sample computations do not depend on the partition. Each per-device
    # batch size is its own XLA program, whose fusion (and so float32 rounding) may differ: the
    # columns (coefficients of order 1 or less, flags, slips) agree to 1e-6 absolute, relative
    # above 1 (a sample taken from the wrong row or device would be off by orders more)
    assert out["max_rel"] <= 1e-6, out


SLOW = textwrap.dedent(r"""
    import sys, time
    import jax.numpy as jnp, numpy as np
    import jaxterra.sweep as sw

    def stand_in(x):
        return {"y": jnp.sin(x["a"]) * x["b"], "v": jnp.stack([x["a"], x["a"] * x["b"]])}

    spec = sw.SweepSpec(sw.SampleSpec({"a": sw.Normal(0.0, 1.0), "b": sw.Uniform(1.0, 2.0)}),
                        model=stand_in, n_samples=200, chunk_size=10, seed=8)
    mode = sys.argv[1]
    if mode == "slow":   # pauses after each chunk so that the parent can kill it mid-run
        sw.run_sweep(spec, sys.argv[2], progress=False, on_chunk=lambda i: time.sleep(0.15))
    else:                # resume the killed sweep; run a fresh one; compare
        a = sw.run_sweep(spec, sys.argv[2], progress=True)
        b = sw.run_sweep(spec, sys.argv[3], progress=False)
        same = all(np.array_equal(a[k], b[k]) for k in b.columns) and len(a) == 200
        print("IDENTICAL" if same else "DIFFERENT")
""")


def test_killed_sweep_resumes_to_identical_results(tmp_path):
    killed, fresh = tmp_path / "killed", tmp_path / "fresh"
    log = open(tmp_path / "slow.log", "wb")
    proc = subprocess.Popen([sys.executable, "-c", SLOW, "slow", str(killed)], env=_env(),
                            stdout=subprocess.DEVNULL, stderr=log)
    chunks = killed / "chunks"
    t0 = time.time()
    while time.time() - t0 < 120:
        if chunks.exists() and len(list(chunks.glob("chunk_*.npz"))) >= 3:
            break
        assert proc.poll() is None, (tmp_path / "slow.log").read_text()
        time.sleep(0.02)
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    log.close()
    assert proc.returncode == -signal.SIGKILL
    n_done = len(list(chunks.glob("chunk_*.npz")))
    assert 3 <= n_done < 20  # killed mid-run
    m = json.loads((killed / "manifest.json").read_text())
    assert m["n_chunks"] == 20
    p = subprocess.run([sys.executable, "-c", SLOW, "finish", str(killed), str(fresh)],
                       env=_env(), capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert f"resuming, {n_done} chunks already done" in p.stderr
    assert p.stdout.strip() == "IDENTICAL"
    # and the files on disk agree, read with NumPy
    a, b = sw.load_results(str(killed)), sw.load_results(str(fresh))
    for k in b.columns:
        np.testing.assert_array_equal(a[k], b[k])


MULTI = textwrap.dedent(r"""
    import sys
    import jax
    pid, port, out = int(sys.argv[1]), sys.argv[2], sys.argv[3]
    jax.distributed.initialize(coordinator_address=f"localhost:{port}", num_processes=2,
                               process_id=pid)
    import jax.numpy as jnp, numpy as np
    import jaxterra.sweep as sw

    def stand_in(x):
        return {"y": jnp.sin(x["a"]) * x["b"]}

    spec = sw.SweepSpec(sw.SampleSpec({"a": sw.Normal(0.0, 1.0), "b": sw.Uniform(1.0, 2.0)}),
                        model=stand_in, n_samples=100, chunk_size=10, seed=8)
    mine = []
    r = sw.run_sweep(spec, out, progress=False, on_chunk=lambda i: mine.append(i["chunk"]))
    assert jax.process_count() == 2 and len(r) == 100
    print(" ".join(map(str, mine)))
""")


def test_two_processes_with_jax_distributed_share_the_chunks(tmp_path):
    import socket

    with socket.socket() as s:
        s.bind(("localhost", 0))
        port = str(s.getsockname()[1])
    out = str(tmp_path / "shared")
    procs = [subprocess.Popen([sys.executable, "-c", MULTI, str(pid), port, out], env=_env(),
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for pid in (0, 1)]
    outs = [p.communicate(timeout=240) for p in procs]
    for p, (so, se) in zip(procs, outs):
        assert p.returncode == 0, se
    assert outs[0][0].split() == ["0", "2", "4", "6", "8"]  # chunk c runs on process c % 2
    assert outs[1][0].split() == ["1", "3", "5", "7", "9"]
    r = sw.load_results(out)
    a, b = r["a"].astype(float), r["b"].astype(float)
    np.testing.assert_allclose(r["y"], np.sin(a) * b, rtol=1e-6)
    np.testing.assert_array_equal(r["index"], np.arange(100))
