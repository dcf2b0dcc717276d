"""Helpers shared by the subcommands of the ``jaxterra`` command line."""

from __future__ import annotations


def headless_matplotlib() -> None:
    """Select matplotlib's non-interactive Agg backend: the subcommands only save figures."""
    import matplotlib

    matplotlib.use("Agg")
