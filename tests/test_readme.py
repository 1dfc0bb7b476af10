"""The README's Python example runs as written (in a temporary folder)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

README = Path(__file__).resolve().parents[1] / "README.md"


@pytest.mark.slow
def test_the_readme_python_example_runs(tmp_path, monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.S)
    example = next(b for b in blocks if "import shadekit as sk" in b)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(example, str(README), "exec"), namespace)
    report, image = namespace["report"], namespace["image"]
    assert report.passed
    assert image.shape == (300, 400, 3)
    assert (tmp_path / "bunny.png").stat().st_size > 0 and (tmp_path / "shadekit-out" / "report.json").exists()
    assert len(namespace["mine"].actors) == 1
