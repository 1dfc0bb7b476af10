"""The public API: every name of shadekit.__all__ is documented in docs/api.rst, in the same order, and nothing else is
(entries of submodules, `shadekit.x.name`, document those modules and are not flat names)."""

from __future__ import annotations

import re
from pathlib import Path

import shadekit as sk


def test_the_api_reference_documents_every_public_name():
    api = (Path(__file__).parents[1] / "docs" / "api.rst").read_text()
    documented = set(re.findall(r"^\.\. (?:autofunction|autoclass|autodata|data):: (\w+)\s*$", api, flags=re.M))
    assert sorted(set(sk.__all__) - documented) == []
    assert sorted(documented - set(sk.__all__)) == []


def test_all_is_grouped_as_the_api_reference_groups_it():
    api = (Path(__file__).parents[1] / "docs" / "api.rst").read_text()
    documented = re.findall(r"^\.\. (?:autofunction|autoclass|autodata|data):: (\w+)\s*$", api, flags=re.M)
    assert list(sk.__all__) == documented


def test_importing_the_metrics_loads_no_vtk_renderer():
    import subprocess
    import sys

    code = "import sys, shadekit.metrics; print(sorted(m for m in sys.modules if 'OpenGL2' in m))"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.strip() == "[]", out.stdout + out.stderr
