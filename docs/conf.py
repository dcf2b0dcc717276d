"""Sphinx configuration of the jaxterra documentation.

Build: ``sphinx-build -W -b html docs docs/_build/html`` (``-W``: every warning, such as a
malformed docstring, fails the build; the test suite runs this in tests/test_docs.py). The
notebooks are rendered from their committed outputs (myst-nb, not re-executed); they are
copied from ``notebooks/`` into ``docs/notebooks/`` at each build.
"""

from __future__ import annotations

import pathlib
import shutil
import sys

DOCS = pathlib.Path(__file__).resolve().parent
ROOT = DOCS.parent
sys.path.insert(0, str(ROOT))

import jaxterra  # noqa: E402

project = "jaxterra"
author = "the jaxterra authors"
copyright = "the jaxterra authors, MIT licence"
release = version = jaxterra.__version__

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.viewcode",
    "myst_nb",
]
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints", "README.md"]
myst_heading_anchors = 3

# the notebooks' committed outputs are the gallery: never executed by the docs build
nb_execution_mode = "off"
nb_merge_streams = True

autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_member_order = "bysource"
autodoc_typehints = "none"
napoleon_numpy_docstring = True
napoleon_google_docstring = False
napoleon_use_rtype = False
napoleon_use_ivar = True  # "Attributes" as fields: no duplicate object descriptions
napoleon_use_param = False  # "name : words" is prose here, not a type to cross-reference

html_theme = "alabaster"
html_title = f"jaxterra {release}"
html_static_path: list[str] = []


def _copy_notebooks() -> None:
    """notebooks/*.ipynb -> docs/notebooks/ (so they lie inside the Sphinx source folder)."""
    target = DOCS / "notebooks"
    target.mkdir(exist_ok=True)
    sources = {nb.name for nb in (ROOT / "notebooks").glob("*.ipynb")}
    for stale in target.glob("*.ipynb"):  # a notebook removed or renamed in notebooks/
        if stale.name not in sources:
            stale.unlink()
    for nb in sorted((ROOT / "notebooks").glob("*.ipynb")):
        dst = target / nb.name
        if not dst.exists() or dst.read_bytes() != nb.read_bytes():
            shutil.copyfile(nb, dst)
    # the README's figure, for the tour
    png = DOCS / "m113_dpw.png"
    if png.exists():
        (DOCS / "docs").mkdir(exist_ok=True)
        shutil.copyfile(png, DOCS / "docs" / "m113_dpw.png")


_copy_notebooks()


#: pages other parts of the project keep under docs/; linked from the index when present
PROJECT_PAGES = ("guarantees", "seed_readings")


def _add_project_pages(app, docname, source):
    if docname != "index":
        return
    present = [p for p in PROJECT_PAGES if (DOCS / f"{p}.md").exists()]
    if present:
        source[0] += ("\n```{toctree}\n:maxdepth: 1\n:caption: Guarantees and sources\n\n"
                      + "\n".join(present) + "\n```\n")


def setup(app):
    app.connect("source-read", _add_project_pages)
