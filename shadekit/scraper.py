"""shadekit's image scraper for sphinx-gallery: the cross-check of every PyVista plotter an example leaves open.

In a user's ``conf.py``, next to PyVista's own scraper, and *before* it::

    os.environ["PYVISTA_BUILDING_GALLERY"] = "true"  # before importing pyvista: PyVista's scraper asks for it
    sphinx_gallery_conf["image_scrapers"] = ("shadekit", "pyvista")

(or ``shadekit.scraper.Scraper(...)`` in place of ``"shadekit"``, to change its options).
After each code block, for each PyVista plotter left open, the scraper runs
:func:`shadekit.crosscheck` on the plotter (reading its meshes, lights and camera,
:meth:`Scene.from_plotter <shadekit.Scene.from_plotter>`), for the shadings the plotter
uses (:func:`plotter_shadings`), and embeds one figure (:func:`comparison_png`): per
shading VTK | shadekit | the difference heat map with its scale, and the numbers of
every check under it. PyVista's scraper then embeds the plotter's own picture. A
cross-check renders the whole scene in one shading, so a plotter that mixes flat and
smooth actors gets a row per shading, each with every mesh in that shading.

The order matters: PyVista's scraper closes every plotter (``pyvista.close_all()``),
after which nothing is left to read, so shadekit's must come first; the other order
raises a :class:`~shadekit.ValidationError` that says so, rather than embedding nothing.
Used alone (``("shadekit",)``), the scraper closes the plotters itself, as PyVista's would.

Props the scene does not hold (edges, text, translucent or textured actors, ...; see
:mod:`shadekit.plotter_import`) are listed in a note under the figure; a plotter with
nothing a scene can hold (or with subplots) gets a note saying why in place of the
figure, and one without a mesh (a chart) is passed over. Images are named by sphinx-gallery's
``image_path_iterator`` (unique per example and figure), and the scraper keeps no state
between calls, so sphinx-gallery's parallel build (``"parallel": N``) works as it does;
its worker processes do not run ``conf.py``, which is why PyVista's setting goes through
the environment (``PYVISTA_OFF_SCREEN`` too, where there is no display).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ._files import write_atomic
from .crosscheck import crosscheck, scene_and_left_out
from .errors import ShadekitError, ValidationError
from .plotter_import import predicted_shading
from .report import CrossCheckReport
from .report_images import _font, _png_of, side_by_side_png
from .shading import SHADINGS

_LINE = 15  # pixels per line of the numbers under a row


def plotter_shadings(plotter: Any) -> tuple[str, ...]:
    """Return the shadings a ``pyvista.Plotter``'s visible mesh actors use: ``"flat"`` and/or ``"phong"``.

    A flat-interpolated actor is ``"flat"``; a Gouraud- or Phong-interpolated one is
    ``"phong"``, since VTK 9.7 lights both per fragment (PyVista's ``smooth_shading=True``).

    Examples
    --------
    >>> import pyvista as pv
    >>> pl = pv.Plotter(off_screen=True)
    >>> _ = pl.add_mesh(pv.Sphere(), smooth_shading=True)
    >>> _ = pl.add_mesh(pv.Cube())
    >>> plotter_shadings(pl)
    ('flat', 'phong')
    >>> pl.close()
    """
    from vtkmodules.vtkRenderingCore import vtkActor

    used = {
        predicted_shading(prop)
        for prop in plotter.renderer.actors.values()
        if isinstance(prop, vtkActor) and prop.GetVisibility() and prop.GetMapper() is not None
    }
    return tuple(s for s in SHADINGS if s in used)


def _numbers(report: CrossCheckReport, shading: str) -> list[tuple[str, ...]]:
    """The table under a row: a header, then one row per check of ``shading`` (its metrics and thresholds)."""
    rows: list[tuple[str, ...]] = [("check", "max_abs", "mean_abs", "within 1 level", "pixels", "thresholds")]
    for m in (m for m in report.measurements if m.shading == shading):
        d = m.metrics
        bars = ", ".join(f"{b} {'ok' if b.passed else 'FAILED'}" for b in m.bars) or "none"
        rows.append(
            (m.check, f"{d.max_abs:.2f}", f"{d.mean_abs:.3f}", f"{100 * d.within_1:.2f} %", str(d.pixels), bars)
        )
    return rows


def comparison_png(report: CrossCheckReport, check: str = "raster") -> bytes:
    """Draw a cross-check as one figure: per shading, VTK | shadekit | heat map, and every check's numbers under it.

    Each row is :func:`~shadekit.report_images.side_by_side_png` of the measurement
    ``(shading, check)``; under it, one line per check of that shading (``max_abs``,
    ``mean_abs``, ``within_1``, pixels, and its thresholds, passed or not).

    Parameters
    ----------
    report : CrossCheckReport
        What :func:`shadekit.crosscheck` returned.
    check : str
        The check whose images are drawn: ``"raster"`` (shadekit's rasterizer, the default),
        ``"gbuffer"`` or ``"textbook"``.

    Returns
    -------
    bytes
        The PNG file.

    Raises
    ------
    ValidationError
        If the report has no measurement named ``check``.

    Examples
    --------
    >>> import io, shadekit as sk
    >>> from PIL import Image
    >>> report = sk.crosscheck(sk.default_scene(window_size=(80, 60)), shadings=("flat", "phong"))
    >>> Image.open(io.BytesIO(comparison_png(report))).size[1] > 2 * 60
    True
    """
    import io

    from PIL import Image, ImageDraw

    checks = {m.check for m in report.measurements}
    if check not in checks:
        raise ValidationError(f"check must be one of {', '.join(map(repr, sorted(checks)))}; got {check!r}")
    font = _font()
    rows = []
    for shading in report.shadings:
        row = Image.open(io.BytesIO(side_by_side_png(report[shading, check])))
        table = _numbers(report, shading)
        x = [4]  # the columns' left edges
        for c in range(len(table[0])):
            x.append(x[-1] + 14 + max(int(font.getlength(r[c])) for r in table))
        block = Image.new("RGB", (max(row.width, x[-1]), row.height + 8 + _LINE * len(table) + 10), "white")
        block.paste(row, (0, 0))
        draw = ImageDraw.Draw(block)
        for k, cells in enumerate(table):
            for c, text in enumerate(cells):
                draw.text((x[c], row.height + 8 + _LINE * k), text, fill="black" if k else (90, 90, 90), font=font)
        rows.append(block)
    out = Image.new(
        "RGB", (max(r.width for r in rows), sum(r.height for r in rows) + 4 * (len(rows) - 1)), (200, 200, 200)
    )  # a grey line between the rows
    y = 0
    for r in rows:
        out.paste(r, (0, y))
        y += r.height + 4
    return _png_of(out)


def _open_plotters() -> list[Any]:
    """PyVista's open plotters, as its own scraper finds them (with BUILDING_GALLERY, closed ones stay listed)."""
    import pyvista as pv

    return [plotter for plotter in list(pv.plotting.plotter._ALL_PLOTTERS.values()) if not plotter._closed]


def _position(entries: Iterable[Any], ours: Any) -> tuple[int | None, int | None]:
    """Where shadekit's scraper and PyVista's stand in ``image_scrapers`` (None where absent)."""
    mine = theirs = None
    for k, entry in enumerate(entries):
        name = entry if isinstance(entry, str) else type(entry).__module__
        if mine is None and (entry is ours or isinstance(entry, Scraper) or name.split(".")[0] == "shadekit"):
            mine = k
        elif theirs is None and name.split(".")[0] == "pyvista":
            theirs = k
    return mine, theirs


class Scraper:
    """sphinx-gallery's image scraper of shadekit: embeds the cross-check of every open PyVista plotter.

    See the module documentation for the configuration; ``"shadekit"`` in
    ``image_scrapers`` is ``Scraper()`` (sphinx-gallery calls ``shadekit._get_sg_image_scraper()``).

    Parameters
    ----------
    check : str
        The check whose images the figure shows (:func:`comparison_png`).
    max_width : int
        A plotter wider than this many pixels is cross-checked at this width (the same
        camera, the height scaled alike), which keeps the figure and the build time small.
        PyVista's default window is 1024 x 768.

    Examples
    --------
    >>> from shadekit.scraper import Scraper
    >>> conf = {"image_scrapers": (Scraper(max_width=300), "pyvista")}  # in conf.py's sphinx_gallery_conf
    >>> conf["image_scrapers"][0]
    <shadekit.scraper.Scraper check='raster' max_width=300>
    """

    def __init__(self, check: str = "raster", max_width: int = 400) -> None:
        from ._validate import integer

        if check not in ("gbuffer", "raster", "textbook"):
            raise ValidationError(f"check must be 'gbuffer', 'raster' or 'textbook'; got {check!r}")
        self.check = check
        self.max_width = integer("max_width", max_width, 16)

    def __repr__(self) -> str:
        return f"<shadekit.scraper.Scraper check={self.check!r} max_width={self.max_width}>"

    def __call__(self, block: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]) -> str:
        """Cross-check the open plotters, write one figure each, and return the reST that embeds them."""
        import pyvista as pv

        mine, theirs = _position(gallery_conf.get("image_scrapers", ()), self)
        if theirs is not None and mine is not None and theirs < mine:
            raise ValidationError(
                "shadekit's scraper must come before PyVista's in sphinx_gallery_conf['image_scrapers']: "
                "PyVista's closes every plotter, after which shadekit has nothing to read; "
                'write ("shadekit", "pyvista")'
            )
        plotters = _open_plotters()
        rst = "".join(self._one(plotter, block_vars, gallery_conf) for plotter in plotters)
        if theirs is None and plotters:  # no PyVista scraper after us to close them
            pv.close_all()
        return rst

    def _one(self, plotter: Any, block_vars: dict[str, Any], gallery_conf: dict[str, Any]) -> str:
        """The figure of one plotter (written), as reST; a note where it cannot be cross-checked."""
        from sphinx_gallery.scrapers import figure_rst

        shadings = plotter_shadings(plotter)
        if not shadings:
            return ""  # nothing lit to compare (a chart, text)
        try:
            scene, left_out = scene_and_left_out(plotter)
            w, h = scene.window_size
            if w > self.max_width:
                scene = scene.replace(window_size=(self.max_width, max(1, round(h * self.max_width / w))))
            report = crosscheck(scene, shadings=shadings)
        except ShadekitError as err:
            return f"\n.. note::\n\n   shadekit did not cross-check this plotter: {_rst_line(str(err))}\n\n"
        path = next(block_vars["image_path_iterator"])
        write_atomic(path, comparison_png(report, self.check))
        note = "; ".join(why for _, why in left_out)
        note = f"\n.. note::\n\n   shadekit left these out of the check: {_rst_line(note)}\n\n" if note else ""
        return figure_rst([path], gallery_conf["src_dir"]) + _rst_table(report, shadings) + note


def _rst_table(report: CrossCheckReport, shadings: tuple[str, ...]) -> str:
    """The numbers of the figure as a reST table under it (readable at any zoom, and searchable)."""
    size = "x".join(map(str, report.scene["window_size"]))
    verdict = "every threshold passed" if report.passed else "FAILED: " + "; ".join(report.failures())
    rows = " (each shading renders every mesh)" if len(shadings) > 1 else ""
    lines = [f".. list-table:: shadekit vs VTK at {size} px{rows}: {_rst_line(verdict)}", "   :header-rows: 1", ""]
    table = [("shading", *_numbers(report, shadings[0])[0])]
    table += [(shading, *row) for shading in shadings for row in _numbers(report, shading)[1:]]
    for cells in table:
        lines += [f"   * - {_rst_line(cells[0])}"] + [f"     - {_rst_line(c)}" for c in cells[1:]]
    return "\n" + "\n".join(lines) + "\n\n"


def _rst_line(text: str) -> str:
    """``text`` on one line, with reST's inline markup characters escaped."""
    out = " ".join(text.split())
    for c in "\\*`|_":
        out = out.replace(c, "\\" + c)
    return out
