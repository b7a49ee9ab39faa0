"""The examples in the docstrings run and show what they say (issue #17 item 7).

Every module of nolds_sc and sim (the numba kernels aside) goes through doctest; a module whose
examples fail is named with the failure. Two examples had drifted unnoticed before this test:
Rosenstein's Hénon estimate (0.41 since the mean statistic, shown as 0.42) and the RQA of a sine
whose delay did not make a circle (DET 0.976, shown as 1.0).
"""
from __future__ import annotations

import doctest
import importlib

import pytest

from tests.package_modules import package_modules

MODULES = package_modules()


def test_the_examples_are_found():
    found = sum(len([e for t in doctest.DocTestFinder().find(importlib.import_module(m))
                     for e in t.examples]) for m in MODULES)
    assert found >= 20  # rosenstein, embed, corrdim, recurrence, divergence


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples_run(name):
    module = importlib.import_module(name)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out = []
    for test in doctest.DocTestFinder().find(module):
        runner.run(test, out=out.append)
    assert runner.failures == 0, "".join(out)
