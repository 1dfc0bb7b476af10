"""The public API: every name of shadekit.__all__ is documented in docs/api.rst, and nothing else is."""

from __future__ import annotations

import re
from pathlib import Path

import shadekit as sk


def test_the_api_reference_documents_every_public_name():
    api = (Path(__file__).parents[1] / "docs" / "api.rst").read_text()
    documented = set(re.findall(r"^\.\. (?:autofunction|autoclass|autodata|data):: (\w+)", api, flags=re.M))
    assert sorted(set(sk.__all__) - documented) == []
    assert sorted(documented - set(sk.__all__)) == []
