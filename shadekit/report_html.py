"""The page of a cross-check report: ``index.html`` beside its pictures, self-contained.

:func:`report_section` gives one report as an HTML fragment (metrics table, each
measurement's side-by-side view, heat map and pixel mask, the scene, versions and
OpenGL, what was not checked and why); :func:`report_page` wraps it in a page with
its style sheet inline. Pictures are linked by relative paths, nothing comes from
the network, and every text is escaped (:func:`html.escape`); a summary page of
several reports can put several sections on one page with :data:`STYLE`.

Examples
--------
>>> import numpy as np, shadekit as sk
>>> cells = np.zeros((1, 2), int)
>>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
>>> page = report_page(sk.CrossCheckReport((m,), {}, {}, {}), {"flat-gbuffer-mask": "flat-gbuffer-mask.png"})
>>> page.startswith("<!DOCTYPE html>"), 'src="flat-gbuffer-mask.png"' in page
(True, True)
"""

from __future__ import annotations

import html
from collections.abc import Mapping
from typing import Any, Protocol
from urllib.parse import quote

from .measurement import Measurement


class CrossCheckReport(Protocol):
    """What a page shows of a :class:`shadekit.CrossCheckReport` (this module renders; it does not import it)."""

    @property
    def measurements(self) -> tuple[Measurement, ...]: ...

    @property
    def scene(self) -> dict: ...

    @property
    def gl(self) -> dict: ...

    @property
    def seconds(self) -> dict: ...

    @property
    def passed(self) -> bool: ...

    @property
    def shadings(self) -> tuple[str, ...]: ...

    def failures(self) -> list[str]: ...

    def caveats(self) -> list[tuple[str, str]]: ...

    def versions(self) -> dict[str, str]: ...


#: The page's style sheet (inline: the page loads nothing else).
STYLE = """
body { font: 14px/1.45 system-ui, -apple-system, "Segoe UI", sans-serif; color: #1d1d1f; margin: 0;
       background: #f4f5f7; }
main { max-width: 1320px; margin: 0 auto; padding: 16px 24px 48px; }
section.shadekit-report { background: #fff; border: 1px solid #d0d4da; border-radius: 6px; padding: 4px 20px 20px;
                          margin-bottom: 24px; }
h1 { font-size: 22px; margin: 16px 0 4px; }
h2 { font-size: 19px; border-bottom: 1px solid #d0d4da; padding-bottom: 4px; margin-top: 28px; }
h3 { font-size: 16px; margin: 22px 0 6px; }
.verdict { display: inline-block; padding: 1px 10px; border-radius: 4px; color: #fff; font-weight: 600; }
.pass { background: #1f7a3a; } .fail { background: #b3261e; }
td.ok { color: #1f7a3a; } td.bad, li.bad { color: #b3261e; }
table { border-collapse: collapse; margin: 6px 0 10px; }
th, td { border: 1px solid #d0d4da; padding: 3px 6px; vertical-align: top; text-align: left; }
th { background: #eef0f3; font-weight: 600; }
.scroll { overflow-x: auto; max-width: 100%; }
td.bars span { display: inline-block; white-space: nowrap; }
td.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
tr.failed td { background: #fdecea; }
figure { margin: 8px 0 14px; }
figure img { max-width: 100%; height: auto; border: 1px solid #c4c8ce; background: #fff; }
figcaption { color: #555; font-size: 13px; }
.pair { display: flex; flex-wrap: wrap; gap: 16px; align-items: flex-start; }
.pair figure { flex: 1 1 40%; min-width: 280px; }
.muted { color: #666; }
code { font-size: 13px; }
"""

_METRIC_COLUMNS = ("max_abs", "mean_abs", "within_1", "pixels", "silhouette px", "discontinuity px", "coverage", "ids")


def _e(value: Any) -> str:
    return html.escape(str(value), quote=True)


def _fmt(value: Any) -> str:
    """A value of the scene summary as short text: floats to 4 significant digits, sequences in parentheses."""
    if isinstance(value, bool) or value is None:
        return str(value)
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, (list, tuple)):
        return "(" + ", ".join(_fmt(v) for v in value) + ")"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_fmt(v)}" for k, v in value.items())
    return str(value)


def _table(head: tuple[str, ...], rows: list[list[str]], row_classes: list[str] | None = None) -> str:
    """An HTML table; the cells of ``rows`` are HTML already (escape them first)."""
    out = ['<div class="scroll"><table>', "<tr>" + "".join(f"<th>{_e(h)}</th>" for h in head) + "</tr>"]
    for k, row in enumerate(rows):
        cls = f' class="{row_classes[k]}"' if row_classes and row_classes[k] else ""
        out.append(f"<tr{cls}>" + "".join(row) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _metrics_table(report: CrossCheckReport) -> str:
    def num(x: Any, spec: str) -> str:
        return '<td class="num">' + ("-" if x is None else _e(format(x, spec))) + "</td>"

    rows, classes = [], []
    for m in report.measurements:
        d = m.metrics
        bars = (
            "<br>".join(
                f'<span class="{"ok" if b.passed else "bad"}">{_e(b)}: '
                f"{_e('no pixel compared' if b.pixels == 0 else format(b.value, '.4g'))} "
                f"{'ok' if b.passed else 'FAIL'}</span>"
                for b in m.bars
            )
            or '<span class="muted">none (informative)</span>'
        )
        rows.append(
            [
                f"<td>{_e(m.shading)}</td>",
                f'<td title="{_e(m.description)}">{_e(m.check)}</td>',
                num(d.max_abs, ".2f"),
                num(d.mean_abs, ".3f"),
                num(d.within_1, ".4f"),
                num(d.pixels, "d"),
                num(m.silhouette.pixels, "d"),
                num(m.discontinuity.pixels, "d"),
                num(m.coverage_agreement, ".4f"),
                num(m.id_agreement, ".4f"),
                f'<td class="bars {"ok" if m.passed else "bad"}">{bars}</td>',
            ]
        )
        classes.append("" if m.passed else "failed")
    return _table(("shading", "check", *_METRIC_COLUMNS, "thresholds"), rows, classes)


def _figure(url: str | None, alt: str, caption: str) -> str:
    if url is None:
        return ""
    return (
        f'<figure><img src="{_e(quote(url))}" alt="{_e(alt)}" loading="lazy">'
        f"<figcaption>{_e(caption)}</figcaption></figure>"
    )


def _measurements(report: CrossCheckReport, images: Mapping[str, str], level: int) -> str:
    out = []
    for shading in report.shadings:
        out.append(f"<h{level}>{_e(shading)} shading</h{level}>")
        for m in (m for m in report.measurements if m.shading == shading):
            key = f"{m.shading}-{m.check}"
            verdict = ("passed" if m.passed else "FAILED") if m.bars else "informative, no threshold"
            out.append(
                f'<h{level + 1}>{_e(shading)} / {_e(m.check)} <span class="muted">({_e(verdict)})</span></h{level + 1}>'
            )
            out.append(f"<p>{_e(m.description)}</p>")
            out.append(
                _figure(
                    images.get(f"{key}-side-by-side"),
                    f"{key}: VTK, shadekit and their difference",
                    "VTK | shadekit | absolute difference on the compared pixels (8-bit levels)",
                )
            )
            out.append(
                '<div class="pair">'
                + _figure(
                    images.get(f"{key}-heatmap"),
                    f"{key}: difference heat map",
                    "heat map of the difference, pixel for pixel; slate grey: not compared",
                )
                + _figure(
                    images.get(f"{key}-mask"),
                    f"{key}: pixel categories",
                    "pixel categories: which pixels are compared, and why the others are not",
                )
                + "</div>"
            )
    return "\n".join(out)


def _scene(report: CrossCheckReport, level: int) -> str:
    scene = report.scene
    out = [f"<h{level}>Scene</h{level}>"]
    facts = []
    if "window_size" in scene:
        facts.append(f"window {_e(' x '.join(str(x) for x in scene['window_size']))} pixels")
    if "background" in scene:
        facts.append(f"background {_e(_fmt(scene['background']))}")
    if facts:
        out.append("<p>" + "; ".join(facts) + "</p>")
    meshes = scene.get("meshes", [])
    if meshes:
        rows = [
            [
                f'<td class="num">{k}</td>',
                f'<td class="num">{_e(mesh.get("points", "?"))}</td>',
                f'<td class="num">{_e(mesh.get("cells", "?"))}</td>',
                f"<td>{_e('yes' if mesh.get('scalars') else 'no')}</td>",
                f"<td>{_e(_fmt(mesh.get('material', {})))}</td>",
            ]
            for k, mesh in enumerate(meshes)
        ]
        out.append(_table(("mesh", "points", "cells", "scalars", "material"), rows))
    lights = scene.get("lights", [])
    if lights:
        rows = [
            [
                f"<td>{_e(light.get('type', '?'))}</td>",
                f"<td>{_e(_fmt({k: v for k, v in light.items() if k != 'type'}))}</td>",
            ]
            for light in lights
        ]
        out.append(_table(("light", "parameters"), rows))
    if scene.get("camera"):
        rows = [[f"<td>{_e(k)}</td>", f"<td>{_e(_fmt(v))}</td>"] for k, v in scene["camera"].items()]
        out.append(_table(("camera", ""), rows))
    if len(out) == 1:
        out.append('<p class="muted">(no scene description in this report)</p>')
    return "\n".join(out)


def _environment(report: CrossCheckReport, level: int) -> str:
    rows = [[f"<td>{_e(k)}</td>", f"<td>{_e(v)}</td>"] for k, v in report.versions().items()]
    gl = [[f"<td>{_e(k)}</td>", f"<td>{_e(v)}</td>"] for k, v in report.gl.items() if k != "vtk_version"]
    seconds = ", ".join(f"{k} {v:.2f} s" for k, v in report.seconds.items())
    return "\n".join(
        [
            f"<h{level}>Versions and OpenGL</h{level}>",
            '<div class="pair">',
            _table(("library", "version"), rows),
            _table(("OpenGL (VTK's side)", ""), gl) if gl else "",
            "</div>",
            f"<p>time: {_e(seconds)}</p>" if seconds else "",
        ]
    )


def _not_checked(report: CrossCheckReport, level: int) -> str:
    items = report.caveats()
    body = (
        "<ul>" + "".join(f"<li><b>{_e(what)}</b>: {_e(why)}</li>" for what, why in items) + "</ul>"
        if items
        else "<p>Nothing: every measurement has its thresholds and every pixel was compared.</p>"
    )
    return f"<h{level}>Not checked, and why</h{level}>\n{body}"


def report_section(
    report: CrossCheckReport,
    images: Mapping[str, str],
    json_file: str | None = None,
    title: str | None = None,
    level: int = 2,
) -> str:
    """Return one report as an HTML fragment: a ``<section>`` whose headings start at ``<h{level}>``.

    Parameters
    ----------
    report : CrossCheckReport
    images : mapping
        ``{"flat-gbuffer-heatmap": relative URL, ...}``, the pictures' names as
        :meth:`~shadekit.CrossCheckReport.save` gives them; a missing picture is left out.
    json_file : str, optional
        Relative URL of the report's JSON, linked when given.
    title, level
        The section's heading (by default, what was compared with what) and its level (a
        summary page of many reports uses 3).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((1, 2), int)
    >>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
    >>> report_section(sk.CrossCheckReport((m,), {}, {}, {}), {}).splitlines()[0]
    '<section class="shadekit-report">'
    """
    n_bars = sum(len(m.bars) for m in report.measurements)
    failures = report.failures()
    verdict = '<span class="verdict pass">PASS</span>' if report.passed else '<span class="verdict fail">FAIL</span>'
    gl = report.gl
    summary = f"{n_bars - len(failures)} of {n_bars} thresholds passed; shadings {', '.join(report.shadings)}" + (
        f"; VTK {gl['vtk_version']} on {gl.get('renderer', '?')} ({gl.get('window', '?')})"
        if gl.get("vtk_version")
        else ""
    )
    title = title or default_title(report)
    out = ['<section class="shadekit-report">', f"<h{level}>{_e(title)} {verdict}</h{level}>", f"<p>{_e(summary)}</p>"]
    if failures:
        out.append("<ul>" + "".join(f'<li class="bad">{_e(line)}</li>' for line in failures) + "</ul>")
    diagnosis = getattr(report, "diagnosis", ())
    if diagnosis:
        out.append("<p>Where, and why:</p><ul>" + "".join(f"<li>{_e(line)}</li>" for line in diagnosis) + "</ul>")
    sub = level + 1
    out += [
        f"<h{sub}>Metrics</h{sub}>",
        '<p class="muted">Differences in 8-bit levels over the compared pixels; <i>within_1</i>: the fraction '
        "within one level; <i>coverage</i>: the fraction of all pixels where both sides agree on surface or "
        "background; <i>ids</i>: of the pixels both cover, where the mesh and cell agree.</p>",
        _metrics_table(report),
        _not_checked(report, sub),
        _measurements(report, images, sub),
        _scene(report, sub),
        _environment(report, sub),
    ]
    if json_file is not None:
        out.append(f'<p>All numbers, machine-readable: <a href="{_e(quote(json_file))}">{_e(json_file)}</a></p>')
    out.append("</section>")
    return "\n".join(out)


def default_title(report: CrossCheckReport) -> str:
    """What a report compared: a plotter's window with shadekit's prediction, or VTK's render of a scene.

    Examples
    --------
    >>> import shadekit as sk
    >>> default_title(sk.CrossCheckReport((), {}, {}, {}))
    'shadekit vs VTK cross-check'
    """
    if any(m.check == "window" for m in report.measurements):
        return "shadekit's prediction vs the plotter's screenshot"
    return "shadekit vs VTK cross-check"


def report_page(
    report: CrossCheckReport,
    images: Mapping[str, str],
    json_file: str | None = None,
    title: str | None = None,
) -> str:
    """Return a whole HTML page of one report (:func:`report_section` with the inline :data:`STYLE`).

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((1, 2), int)
    >>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
    >>> "<table>" in report_page(sk.CrossCheckReport((m,), {}, {}, {}), {})
    True
    """
    verdict = "PASS" if report.passed else "FAIL"
    title = title or default_title(report)
    return _page(f"{title}: {verdict}", report_section(report, images, json_file, title, level=1))


def summary_page(
    reports: Mapping[str, Mapping[str, Any]],
    title: str = "shadekit vs VTK: several scenes",
    captions: Mapping[str, str] | None = None,
) -> str:
    """Return an HTML page that lists several reports, each linked to its own page ``<name>/index.html``.

    ``reports`` maps each report's folder (relative to the page) to the report as JSON
    (:meth:`~shadekit.CrossCheckReport.to_dict`, or a saved ``report.json``), so that a page
    can be made from reports of other processes (``shadekit compare --jobs``, pytest-xdist).
    ``captions`` names the reports (by default their folders). A table lists them all; for
    the reports saved with their pictures (a ``report.json`` lists them), each measurement
    that has thresholds follows with its numbers and its side-by-side picture (VTK, shadekit
    and their difference), the failed reports first.

    Examples
    --------
    >>> import numpy as np, shadekit as sk
    >>> cells = np.zeros((1, 2), int)
    >>> m = sk.measure("flat", "gbuffer", "demo", np.zeros((1, 2, 3), np.uint8), np.zeros((1, 2, 3)), (cells, cells))
    >>> 'href="bunny/index.html"' in summary_page({"bunny": sk.CrossCheckReport((m,), {}, {}, {}).to_dict()})
    True
    """
    captions = captions or {}
    rows, classes = [], []
    for name, report in reports.items():
        bars = [bar for check in _checks_of(report) for bar in check.get("bars", [])]
        passed = bool(report.get("passed"))
        rows.append(
            [
                f'<td><a href="{_e(quote(name))}/index.html">{_e(captions.get(name, name))}</a></td>',
                f"<td>{_e(' '.join(report.get('shadings', {})))}</td>",
                f'<td class="num">{sum(bool(b.get("passed")) for b in bars)}/{len(bars)}</td>',
                f'<td class="{"ok" if passed else "bad"}">{"PASS" if passed else "FAIL"}</td>',
            ]
        )
        classes.append("" if passed else "failed")
    n_passed = sum(bool(r.get("passed")) for r in reports.values())
    body = [f"<h1>{_e(title)}</h1>"]
    if not reports:
        body.append("<p>No cross-check ran.</p>")
    else:
        body.append(
            f"<p>{n_passed} of {len(reports)} passed every threshold; each report (all metrics, the heat maps "
            "and pixel masks, the scene, versions and OpenGL) is on its own page.</p>"
        )
        body.append(_table(("report", "shadings", "thresholds passed", "result"), rows, classes))
    in_order = sorted(reports.items(), key=lambda item: bool(item[1].get("passed")))  # stable: failed ones first
    body += [
        _summary_section(name, captions.get(name, name), report) for name, report in in_order if "images" in report
    ]
    return _page(title, "\n".join(body))


def _checks_of(report: Mapping[str, Any]) -> list[Mapping[str, Any]]:
    """The measurements of a report's JSON, shading by shading."""
    return [check for by_check in report.get("shadings", {}).values() for check in by_check.values()]


def _summary_section(name: str, caption: str, report: Mapping[str, Any]) -> str:
    """One saved report on a summary page: its verdict, failures, and each thresholded measurement's picture."""
    passed = bool(report.get("passed"))
    verdict = '<span class="verdict pass">PASS</span>' if passed else '<span class="verdict fail">FAIL</span>'
    out = [
        '<section class="shadekit-report">',
        f'<h2>{_e(caption)} {verdict} <a class="muted" href="{_e(quote(name))}/index.html">full report</a></h2>',
    ]
    if report.get("failures"):
        out.append("<ul>" + "".join(f'<li class="bad">{_e(line)}</li>' for line in report["failures"]) + "</ul>")
    if report.get("diagnosis"):
        out.append("<ul>" + "".join(f"<li>{_e(line)}</li>" for line in report["diagnosis"]) + "</ul>")
    images, figures = report["images"], []
    for check in _checks_of(report):
        if not check.get("bars"):
            continue  # informative measurements are on the report's own page
        key = f"{check.get('shading')}-{check.get('check')}"
        numbers = ", ".join(
            f"{metric} {check[metric]:{spec}}"
            for metric, spec in (("max_abs", ".2f"), ("mean_abs", ".3f"), ("within_1", ".4f"))
            if isinstance(check.get(metric), (int, float))
        )
        bars = "; ".join(
            f"{bar.get('metric')} {bar.get('op')} {bar.get('limit'):g}: "
            + ("no pixel compared" if not bar.get("pixels") else f"{bar.get('value'):.4g}")
            + (" ok" if bar.get("passed") else " FAIL")
            for bar in check["bars"]
        )
        picture = images.get(f"{key}-side-by-side")
        figures.append(
            _figure(
                None if picture is None else f"{name}/{picture}",
                f"{caption}, {key}: VTK, shadekit and their difference",
                f"{check.get('shading')} / {check.get('check')}: {numbers} over {check.get('pixels', '?')} px; "
                f"thresholds: {bars}",
            )
            if picture is not None
            else f"<p>{_e(key)}: {_e(numbers)}; thresholds: {_e(bars)}</p>"
        )
    out += ['<div class="pair">', *figures, "</div>", "</section>"]
    return "\n".join(out)


def _page(title: str, body: str) -> str:
    """A whole self-contained HTML page: ``body`` with the inline :data:`STYLE`."""
    return (
        f'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f'<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f"<title>{_e(title)}</title>\n<style>{STYLE}</style>\n</head>\n<body>\n<main>\n"
        f"{body}\n</main>\n</body>\n</html>\n"
    )
