"""Run the ``jaxterra`` command line in the test process, as a subprocess would.

``run_cli("curve", "--load", "3000", cwd=tmp_path)`` calls :func:`jaxterra.cli.main` with that
argv in ``cwd`` and returns a :class:`subprocess.CompletedProcess` (``returncode``, ``stdout``,
``stderr`` as text). A process pays the JAX import and every compilation again; in process the
command's behaviour (exit code, output, files) is tested at a fraction of that. Warnings go to
stderr as in a process (not raised as pytest's errors), ``argparse``'s exits become the return
code, and the double-precision setting a command changes (``fit`` turns it on) is restored.
One test per file that is about the process itself (``python -m jaxterra`` in a real shell)
keeps a real subprocess.
"""

from __future__ import annotations

import contextlib
import io
import os
import subprocess
import warnings

import jax


def run_cli(*argv: str, cwd=None, env: dict | None = None) -> subprocess.CompletedProcess:
    from jaxterra.cli import main

    argv = [str(a) for a in argv]
    out, err = io.StringIO(), io.StringIO()
    here = os.getcwd()
    x64 = jax.config.jax_enable_x64
    saved = {k: os.environ.get(k) for k in (env or {})}
    try:
        os.environ.update(env or {})
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err), \
                warnings.catch_warnings():
            warnings.simplefilter("default")
            try:
                code = main(argv)
            except SystemExit as exc:  # argparse: --help, usage errors
                code = exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 1)
    finally:
        os.chdir(here)
        jax.config.update("jax_enable_x64", x64)
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v
    return subprocess.CompletedProcess(["jaxterra", *argv], int(code or 0), out.getvalue(),
                                       err.getvalue())
