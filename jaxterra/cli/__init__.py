"""The ``jaxterra`` command line.

Each subcommand lives in its own module of this package (``jaxterra.cli.curve``, ``.demo``,
``.fit``, ``.simulate``, ``.soils``, ``.sweep``) exposing ``add_parser(subparsers)``, which
registers the subcommand and sets ``func`` on it; this module only assembles them.

Errors: every error a user can cause (a bad argument, a missing, unreadable or malformed file,
an output path that cannot be written, a full disk, a request too large to run) is printed as
one line ``jaxterra COMMAND: error: ...`` naming the option or path, with exit code 2, never a
traceback. Exit code 1 means the command ran but its result is not trustworthy (a fit that did
not converge); 130 an interrupt. Set ``JAXTERRA_DEBUG=1`` to get the traceback of an
unexpected error.
"""

from __future__ import annotations

import argparse
import errno
import json
import os
import sys

from . import curve, demo, fit, simulate, soils, sweep

__all__ = ["main", "build_parser"]

_SUBCOMMANDS = (demo, curve, fit, sweep, simulate, soils)


class _Parser(argparse.ArgumentParser):
    """An ArgumentParser whose errors are one line (no usage block) and exit with code 2."""

    def error(self, message: str):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def _version() -> str:
    from .. import __version__

    return __version__


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``jaxterra`` with every subcommand registered."""
    parser = _Parser(
        prog="jaxterra",
        description="Vectorised, differentiable terramechanics in JAX. Every subcommand's "
                    "--help gives its file formats and an example that runs as printed.",
    )
    parser.add_argument("--version", action="version", version=f"jaxterra {_version()}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for module in _SUBCOMMANDS:
        module.add_parser(sub)
    return parser


def _message(exc: BaseException) -> tuple[str, int]:
    """One line for an exception a user can cause, and its exit code."""
    if isinstance(exc, UnicodeDecodeError):
        return (f"a file is not UTF-8 text ({exc.reason} at byte {exc.start}); save it as "
                "UTF-8", 2)
    if isinstance(exc, json.JSONDecodeError):
        return f"not valid JSON ({exc})", 2
    if isinstance(exc, (ValueError, KeyError)):
        text = str(exc.args[0]) if isinstance(exc, KeyError) and exc.args else str(exc)
        return text, 2
    if isinstance(exc, OSError):
        where = f"{exc.filename}: " if exc.filename else ""
        if exc.errno in (errno.ENOSPC, errno.EDQUOT):
            return f"{where}no space left on the device", 2
        return f"{where}{exc.strerror or exc}", 2
    if isinstance(exc, RecursionError):
        return "input nested too deeply to read", 2
    if isinstance(exc, MemoryError):
        return "not enough memory for this request; make it smaller", 2
    return f"unexpected {type(exc).__name__}: {exc} (set JAXTERRA_DEBUG=1 for details)", 1


def main(argv: list[str] | None = None) -> int:
    """Run ``jaxterra`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except BrokenPipeError:  # the reader of our output closed it (``| head``): not an error
        try:
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except OSError:
            pass
        return 0
    except KeyboardInterrupt:
        print(f"jaxterra {args.command}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # every error is one line; JAXTERRA_DEBUG=1 shows the traceback
        if os.environ.get("JAXTERRA_DEBUG"):
            raise
        text, code = _message(exc)
        text = " ".join(str(text).split())  # one line, whatever the message held
        print(f"jaxterra {args.command}: error: {text}", file=sys.stderr)
        return code
