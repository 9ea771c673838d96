"""The Examples sections of the public API run as doctests in the default test run.

Expected values in the examples come from the library itself at the stated digits and are
checked elsewhere against independent references (tests/test_roots.py, test_critical.py,
test_solution.py); here a changed digit or a broken example fails."""

import doctest
import importlib

import pytest

MODULES = ["slump", "slump.series.app.api", "slump.eigen.estimate", "slump.eigen.enclose"]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0, f"{name} has no examples"
    assert result.failed == 0
