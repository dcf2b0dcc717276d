"""Every notebook in notebooks/ runs top to bottom and shows its figures as images.

A "figure cell" is a code cell that calls a figure helper of :mod:`jaxterra.plot` or builds a
``Figure``: after execution it must carry an ``image/png`` output, and no cell may show a bare
``<Figure size ...>`` text instead of the picture. The committed notebooks (the rendered
gallery of the documentation) are checked the same way without running them.

The run sets ``JAXTERRA_NOTEBOOK_TEST=1``: a notebook whose full size is slow to run (the
Monte-Carlo sweep) reads it as its ``QUICK`` flag and runs smaller (fewer samples), every cell
and figure still executed; the committed outputs are those of the full size.
"""

from __future__ import annotations

import pytest
from _notebooks import NOTEBOOKS, figure_problems, run_and_check

nbformat = pytest.importorskip("nbformat")

pytestmark = pytest.mark.long_module  # about 75 s: handed out first (conftest)
RUN_HERE = NOTEBOOKS[0::2]  # the others run in tests/test_notebooks_runs.py


@pytest.mark.parametrize("path", RUN_HERE, ids=[p.name for p in RUN_HERE])
def test_notebook_runs_and_shows_its_figures(path, tmp_path, monkeypatch):
    run_and_check(path, tmp_path, monkeypatch)


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_committed_notebook_shows_its_figures(path):
    # the documentation renders the committed outputs: each figure must be in them
    nb = nbformat.read(path, as_version=4)
    if not any(c.get("outputs") for c in nb.cells if c.cell_type == "code"):
        pytest.skip(f"{path.name} is committed without outputs")
    assert not figure_problems(nb), figure_problems(nb)


def test_figure_check_can_fail():
    # a figure cell that shows only the text repr is caught
    nb = nbformat.v4.new_notebook()
    cell = nbformat.v4.new_code_cell("fig = pressure_sinkage()\nfig")
    cell.outputs = [nbformat.v4.new_output("execute_result", {"text/plain": "<Figure size 640x440"
                                                              " with 1 Axes>"},
                                           execution_count=1)]
    nb.cells.append(cell)
    assert len(figure_problems(nb)) == 2


def test_helpers_display_inline_in_ipython():
    # the formatter jaxterra.plot registers turns a Figure into PNG bytes in an IPython shell
    pytest.importorskip("IPython")
    from IPython.core.interactiveshell import InteractiveShell

    from jaxterra.plot import enable_inline
    from jaxterra.plot.soil import pressure_sinkage

    shell = InteractiveShell.instance()
    assert enable_inline(shell)
    data, _ = shell.display_formatter.format(pressure_sinkage(names=("dry_sand",), points=5))
    assert data["image/png"][:4] == b"\x89PNG"


def test_there_are_notebooks():
    # The tutorial set: soil laws, stress under a wheel, fitting, Monte-Carlo, vehicle dynamics.
    assert len(NOTEBOOKS) >= 5, "notebooks missing"
