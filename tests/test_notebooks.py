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

import importlib
import pathlib
import pkgutil
import re

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")

ROOT = pathlib.Path(__file__).resolve().parent.parent
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))


def _figure_names() -> set[str]:
    import jaxterra.plot as jp

    names = {"Figure"}
    for mod in pkgutil.iter_modules(jp.__path__):
        if not mod.name.startswith("_"):
            names |= set(getattr(importlib.import_module(f"jaxterra.plot.{mod.name}"),
                                 "__all__", ()))
    return {n for n in names if n[:1].isalpha() and n != n.upper()}  # functions, not tables


def figure_problems(nb) -> list[str]:
    """Why ``nb``'s outputs do not show every figure (empty if they do)."""
    pattern = re.compile(r"\b(" + "|".join(sorted(_figure_names())) + r")\(")
    problems = []
    for k, cell in enumerate(nb.cells):
        if cell.cell_type != "code":
            continue
        outs = cell.get("outputs", [])
        has_png = any("image/png" in o.get("data", {}) for o in outs)
        for o in outs:
            text = o.get("data", {}).get("text/plain", "")
            if isinstance(text, list):
                text = "".join(text)
            if str(text).startswith("<Figure") and "image/png" not in o.get("data", {}):
                problems.append(f"cell {k}: shows {text!r} instead of the figure")
        if pattern.search(cell.source) and not has_png:
            problems.append(f"cell {k}: figure cell without an image/png output")
    return problems


@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.name for p in NOTEBOOKS])
def test_notebook_runs_and_shows_its_figures(path, tmp_path, monkeypatch):
    monkeypatch.setenv("MPLBACKEND", "Agg")  # as on CI: no inline backend to lean on
    monkeypatch.setenv("JAXTERRA_NOTEBOOK_TEST", "1")
    nb = nbformat.read(path, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=300, kernel_name="python3",
                                     resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [out for cell in nb.cells if cell.cell_type == "code"
              for out in cell.get("outputs", []) if out.get("output_type") == "error"]
    assert not errors, f"{path.name} raised: {errors[0].get('ename')}: {errors[0].get('evalue')}"
    assert not figure_problems(nb), figure_problems(nb)
    n_png = sum("image/png" in o.get("data", {}) for c in nb.cells
                for o in c.get("outputs", []))
    assert n_png >= 1, f"{path.name} shows no figure"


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
