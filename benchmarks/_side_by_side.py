"""Timing several programs side by side, for ratios a machine's drifting speed does not skew.

The machine these benchmarks are measured on changes speed by up to 2x within minutes. A ratio
of two times taken minutes apart can then pair a call from a fast spell with one from a slow
spell. :func:`side_by_side` calls every program in turn, round after round, so that the ratios
of one round's entries compare calls that met the same speed; their median over the rounds is
the figure to quote. :class:`Worker` holds a program of another checkout (an earlier version
of jaxterra) compiled in a subprocess, so that it takes its turns beside this version's.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import jax
import numpy as np

#: the loop a worker runs once its ``setup`` code has made ``run`` (a zero-argument function)
#: and called it once: each line it reads runs ``run`` and answers with its CPU seconds
_LOOP = """
import sys, time, jax, jaxterra
jax.block_until_ready(run())
print(jaxterra.__file__, flush=True)
for _ in sys.stdin:
    c0 = time.process_time()
    jax.block_until_ready(run())
    print(time.process_time() - c0, flush=True)
"""


class Worker:
    """A subprocess that imports the jaxterra of checkout ``src``, runs ``setup`` (Python code,
    with this folder on ``sys.path``, that defines ``run()``), and warms ``run`` up. Calling the
    worker runs ``run`` there once and returns the CPU seconds it took; ``where`` is the
    package file it imported."""

    def __init__(self, src: str, setup: str):
        here = os.path.dirname(os.path.abspath(__file__))
        code = f"import sys\nsys.path.insert(0, {here!r})\n{setup}\n{_LOOP}"
        env = dict(os.environ, PYTHONPATH=os.path.abspath(src))
        self.proc = subprocess.Popen([sys.executable, "-c", code], env=env,
                                     cwd=os.path.abspath(src), text=True,
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE)
        self.where = self.proc.stdout.readline().strip()
        if not self.where:
            raise RuntimeError(f"the worker for {src} exited before it was ready")

    def __call__(self) -> float:
        self.proc.stdin.write("run\n")
        self.proc.stdin.flush()
        return float(self.proc.stdout.readline())

    def close(self) -> None:
        self.proc.stdin.close()
        self.proc.wait()


def cpu_call(fn, *args):
    """A zero-argument function making one call of ``fn(*args)`` and returning its CPU seconds
    (``fn`` is called once here first: it compiles)."""
    jax.block_until_ready(fn(*args))

    def call():
        c0 = time.process_time()
        jax.block_until_ready(fn(*args))
        return time.process_time() - c0
    return call


def side_by_side(calls: dict, rounds: int = 7) -> dict:
    """CPU seconds of each of ``calls`` (name -> zero-argument function returning its CPU
    seconds), called in turn ``rounds`` times, the order rotated by one each round: name ->
    array over the rounds."""
    names = list(calls)
    out = {k: [] for k in names}
    for r in range(rounds):
        for k in names[r % len(names):] + names[:r % len(names)]:
            out[k].append(calls[k]())
    return {k: np.asarray(v) for k, v in out.items()}
