"""The page of a report (shadekit.report_html): self-contained, with the table, every picture and the scene."""

from __future__ import annotations

import re
from html.parser import HTMLParser

import numpy as np
import pytest

from shadekit.measurement import measure
from shadekit.report import CrossCheckReport
from shadekit.report_html import report_page, report_section


class Links(HTMLParser):
    """Every ``src`` and ``href`` of a page, and its tags."""

    def __init__(self):
        super().__init__()
        self.links, self.tags = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        self.links += [value for name, value in attrs if name in ("src", "href")]


@pytest.fixture
def report():
    cells = np.zeros((30, 40), int)
    vtk = np.random.default_rng(0).integers(0, 200, (30, 40, 3)).astype(np.uint8)
    ms = (
        measure(
            "flat",
            "raster",
            "flat <b>raster</b>",
            vtk,
            vtk / 255.0,
            (cells, cells),
            (cells, cells),
            bars=(("max_abs", "<=", 1.0),),
        ),
        measure(
            "flat",
            "textbook",
            "textbook & more",
            vtk,
            np.clip(vtk / 255.0 + 0.05, 0, 1),
            (cells, cells),
            (cells, cells),
        ),
    )
    scene = {
        "window_size": [40, 30],
        "background": [1.0, 1.0, 1.0],
        "camera": {"position": [0.0, 0.0, 4.0], "view_angle": 30.0},
        "meshes": [{"points": 5002, "cells": 10000, "scalars": False, "material": {"diffuse": 0.7}}],
        "lights": [{"type": "DirectionalLight", "direction": [1.0, 0.0, 0.0], "intensity": 0.7}],
    }
    gl = {"backend": "OpenGL2", "renderer": "llvmpipe", "vtk_version": "9.7.2"}
    return CrossCheckReport(ms, scene, gl, {"total": 0.5}, not_checked=(("shadows", "VTK draws none"),))


def test_the_saved_page_is_self_contained_and_shows_every_file(report, tmp_path):
    files = report.save(tmp_path / "out")
    page = (tmp_path / "out" / "index.html").read_text()
    assert "http://" not in page and "https://" not in page
    parser = Links()
    parser.feed(page)
    assert "script" not in parser.tags and "link" not in parser.tags  # no JavaScript, no external style sheet
    for link in parser.links:
        assert "/" not in link and (tmp_path / "out" / link).is_file(), link
    pictures = {name for name, path in files.items() if path.endswith(".png")}
    assert len(pictures) == 6 and {f"{name}.png" for name in pictures} <= set(parser.links)
    assert "report.json" in parser.links


def test_the_page_holds_the_table_scene_versions_and_what_was_not_checked(report):
    page = report_page(report, {})
    rows = re.findall(r"<tr[^>]*>(.*?)</tr>", page, re.S)
    assert any("<td>flat</td>" in r and ">raster</td>" in r and "max_abs &lt;= 1" in r for r in rows)
    assert any(">textbook</td>" in r and "none (informative)" in r for r in rows)
    assert "flat &lt;b&gt;raster&lt;/b&gt;" in page and "<b>raster</b>" not in page  # descriptions are escaped
    for text in (
        "DirectionalLight",
        "direction (1, 0, 0)",
        "view_angle",
        "10000",
        "llvmpipe",
        "9.7.2",
        "numpy",
        "<b>shadows</b>: VTK draws none",
        "no threshold",
        "gouraud shading</b>: not asked for",
    ):
        assert text in page, text
    assert "<title>shadekit vs VTK cross-check: PASS</title>" in page


def test_the_section_is_a_fragment_for_other_pages(report):
    section = report_section(report, {"flat-raster-mask": "run1/flat-raster-mask.png"}, level=3)
    assert section.startswith('<section class="shadekit-report">') and section.endswith("</section>")
    assert "<html" not in section and "<style" not in section and "<h3>" in section
    assert 'src="run1/flat-raster-mask.png"' in section
    assert "flat-raster-heatmap" not in section  # a picture not given is left out


def test_a_summary_page_shows_each_saved_report_with_its_pictures_the_failed_first(report, tmp_path):
    import json

    from shadekit.report_html import summary_page

    report.save(tmp_path / "a<1>")
    passed = json.loads((tmp_path / "a<1>" / "report.json").read_text())
    failed = dict(passed, passed=False, failures=["flat raster: max_abs <= 1 (got 3 over 1200 px)"])
    page = summary_page(
        {"a<1>": passed, "b": failed, "c": report.to_dict()},
        title="all",
        captions={"a<1>": "test_a.py::test_x[<1>] (check-0)"},
    )
    assert "2 of 3 passed every threshold" in page and "http" not in page
    parser = Links()
    parser.feed(page)
    # the table links every report; the saved ones follow with their thresholded measurement's picture
    assert [link for link in parser.links if link.endswith("index.html")] == [
        "a%3C1%3E/index.html",
        "b/index.html",
        "c/index.html",
        "b/index.html",
        "a%3C1%3E/index.html",
    ]
    assert [link for link in parser.links if link.endswith(".png")] == [
        "b/flat-raster-side-by-side.png",
        "a%3C1%3E/flat-raster-side-by-side.png",
    ]  # the informative textbook measurement is on the report's own page only
    assert (tmp_path / "a<1>" / "flat-raster-side-by-side.png").is_file()
    assert "test_a.py::test_x[&lt;1&gt;] (check-0)" in page and "[<1>]" not in page
    assert "max_abs &lt;= 1: 0 ok" in page and "(got 3 over 1200 px)" in page
    assert "No cross-check ran" in summary_page({})
