"""Inline display of the package's figures in Jupyter and IPython.

The helpers of :mod:`jaxterra.plot` build figures with Matplotlib's object API
(:class:`matplotlib.figure.Figure`, never ``pyplot``), so that they neither open windows nor
leak in scripts. IPython shows such a figure inline only once a PNG formatter is registered for
the ``Figure`` type, which Matplotlib's inline backend does only when ``pyplot`` is imported
(and not at all under ``MPLBACKEND=Agg``); without one a notebook shows
``<Figure size 640x440 with 1 Axes>``. :func:`enable_inline` registers that formatter (a PNG
rendered with ``bbox_inches="tight"``, as the inline backend does) whenever an IPython shell is
running; importing :mod:`jaxterra.plot` calls it. Outside IPython it does nothing.
"""

from __future__ import annotations

import io

__all__ = ["enable_inline", "figure_png"]


def figure_png(fig, dpi: float = 100.0) -> bytes:
    """The PNG bytes of a Matplotlib figure (rendered by Agg, cropped to its artists)."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi, bbox_inches="tight")
    return buf.getvalue()


def enable_inline(shell=None) -> bool:
    """Register a PNG display formatter for :class:`matplotlib.figure.Figure` in IPython.

    Parameters
    ----------
    shell : the IPython shell (default: the running one, if any)

    Returns
    -------
    True if a formatter is registered now or was already registered, False outside IPython.
    """
    if shell is None:
        try:
            from IPython import get_ipython
        except ImportError:
            return False
        shell = get_ipython()
    formatter = getattr(getattr(shell, "display_formatter", None), "formatters", {}).get(
        "image/png")
    if formatter is None:
        return False
    from matplotlib.figure import Figure

    try:
        formatter.lookup_by_type(Figure)
        return True  # matplotlib's inline backend (or an earlier call) registered one
    except KeyError:
        pass
    formatter.for_type(Figure, figure_png)
    return True
