"""Every ```python block of every tutorial runs, in order, in one namespace per page."""
import glob
import os
import re

import pytest

from tests.conftest import ROOT

# a page that carries "<!-- tested by tests/... -->" has a dedicated test (e.g. one that runs it
# in a temporary directory) and is not run here a second time
PAGES = sorted(p for p in glob.glob(os.path.join(ROOT, "docs", "tutorials", "*.md"))
               if "<!-- tested by " not in open(p, encoding="utf-8").read())


#: Tutorials that take 10-20 s (a whole report, a Dask cluster): in the slow tier, which CI runs.
SLOW_PAGES = {"views-and-report.md", "batch-and-sweeps.md"}


@pytest.mark.parametrize("page", [pytest.param(p, marks=pytest.mark.slow)
                                  if os.path.basename(p) in SLOW_PAGES else p for p in PAGES],
                         ids=[os.path.basename(p) for p in PAGES])
def test_tutorial_runs(page, monkeypatch):
    monkeypatch.chdir(ROOT)
    text = open(page, encoding="utf-8").read()
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, f"{page} has no python blocks"
    namespace = {"__name__": "__tutorial__"}
    for i, block in enumerate(blocks):
        exec(compile(block, f"{os.path.basename(page)}[block {i}]", "exec"), namespace)
