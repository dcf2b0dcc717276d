"""The other half of the notebook runs (see ``tests/_notebooks.py``): every notebook in
notebooks/ runs top to bottom and shows its figures as images."""

from __future__ import annotations

import pytest
from _notebooks import NOTEBOOKS, run_and_check

pytestmark = pytest.mark.long_module  # about 70 s: handed out first (conftest)
RUN_HERE = NOTEBOOKS[1::2]  # the others run in tests/test_notebooks.py


@pytest.mark.parametrize("path", RUN_HERE, ids=[p.name for p in RUN_HERE])
def test_notebook_runs_and_shows_its_figures(path, tmp_path, monkeypatch):
    run_and_check(path, tmp_path, monkeypatch)
