"""The documentation builds with Sphinx and warnings as errors (``-W``): a broken docstring,
reference or notebook fails the suite."""

from __future__ import annotations

import pathlib
import sys
import textwrap

import pytest

sphinx_build = pytest.importorskip("sphinx.cmd.build")
pytest.importorskip("myst_nb")

# Sphinx 9 deprecates an autodoc interface napoleon still uses; not a warning of our documents
pytestmark = pytest.mark.filterwarnings("ignore:The mapping interface for autodoc options")

DOCS = pathlib.Path(__file__).resolve().parent.parent / "docs"


def _build(src, out) -> int:
    return sphinx_build.build_main(["-W", "--keep-going", "-q", "-b", "html", "-d",
                                    str(out / "doctrees"), str(src), str(out / "html")])


def test_documentation_builds_without_warnings(tmp_path):
    assert _build(DOCS, tmp_path) == 0
    html = tmp_path / "html"
    api = (html / "api" / "soil_and_laws.html").read_text()
    assert "Soil" in api and "catalogue" in api  # autodoc read the docstrings
    page = (html / "notebooks" / "01_soil_laws.html").read_text()
    assert "<img" in page  # the gallery shows the committed figures
    assert (html / "tour.html").exists() and (html / "cli.html").exists()


GOOD = '''
def area(width, length):
    """Area of a patch.

    Parameters
    ----------
    width : patch width b [m]
    length : patch length l [m]

    Returns
    -------
    b l [m^2]
    """
    return width * length
'''
BROKEN = GOOD.replace("    Returns\n    -------", "    Returns\n        -------\n  *unclosed")


@pytest.mark.parametrize("source, fails", [(GOOD, False), (BROKEN, True)])
def test_a_broken_docstring_fails_the_build(tmp_path, monkeypatch, source, fails):
    src = tmp_path / "src"
    src.mkdir()
    (tmp_path / "tinymod_docs.py").write_text(textwrap.dedent(source))
    (src / "conf.py").write_text("extensions = ['sphinx.ext.autodoc', 'sphinx.ext.napoleon']\n")
    (src / "index.rst").write_text("Tiny\n====\n\n.. automodule:: tinymod_docs\n   :members:\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    sys.modules.pop("tinymod_docs", None)
    assert (_build(src, tmp_path / "out") != 0) == fails
