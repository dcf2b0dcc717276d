"""The ``jaxterra`` command line.

Each subcommand lives in its own module of this package (``jaxterra.cli.curve``, ``.demo``,
``.fit``, ``.simulate``, ``.sweep``) exposing ``add_parser(subparsers)``, which registers the
subcommand and sets ``func`` on it; this module only assembles them and turns the errors a user
can cause (``ValueError``, ``FileNotFoundError``) into a message and exit code 2.
"""

from __future__ import annotations

import argparse
import sys

from . import curve, demo, fit, simulate, sweep

__all__ = ["main", "build_parser"]

_SUBCOMMANDS = (demo, curve, fit, sweep, simulate)


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of ``jaxterra`` with every subcommand registered."""
    parser = argparse.ArgumentParser(
        prog="jaxterra",
        description="Vectorised, differentiable terramechanics in JAX.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for module in _SUBCOMMANDS:
        module.add_parser(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``jaxterra`` with ``argv`` (default: ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 2
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError) as exc:
        print(f"jaxterra {args.command}: error: {exc}", file=sys.stderr)
        return 2
