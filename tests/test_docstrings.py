"""Every docstring example of the package runs and prints what it shows (numpydoc ``Examples``)."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import shadekit

MODULES = [*sorted(name for _, name, _ in pkgutil.walk_packages(shadekit.__path__, "shadekit.")), "pytest_shadekit"]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)  # examples that write files write them here
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE, report=True)
    assert result.failed == 0, capsys.readouterr().out
