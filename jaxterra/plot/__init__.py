"""Matplotlib figures of the package (object API; every function returns a Figure).

The figures are :class:`matplotlib.figure.Figure` objects that are not registered with
``pyplot``: a script saves them with ``fig.savefig(path)``; in Jupyter a figure that ends a
cell is shown inline (importing this package registers the PNG formatter, see
:func:`jaxterra.plot.enable_inline`), and ``IPython.display.display(fig)`` shows one anywhere in
a cell. Points that did not converge are left out of every curve and counted in the figure
(legend or title); efficiencies are drawn only where they are defined (in [0, 1]).
"""

from ._display import enable_inline, figure_png

__all__ = ["enable_inline", "figure_png"]

enable_inline()
