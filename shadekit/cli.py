"""The ``shadekit`` command line.

``shadekit compare [SCENE_FILE] [--shading ...] [--json] [--out DIR]`` cross-checks a
scene (the built-in default scene without a file) against VTK's own lighting, prints
the metrics, writes the images and ``report.json`` to ``DIR``, and exits with

* 0 when every bar passed,
* 1 when a bar failed,
* 2 on a bad scene file, bad arguments, or when VTK's offscreen rendering cannot start.

``shadekit render [SCENE_FILE] [--shading S] [--model M] [--supersample N] [--out PNG]`` renders
a scene with shadekit's own rasterizer (no OpenGL involved) and writes a PNG.

``shadekit gallery [--out DIR] [--no-vtk]`` writes the comparison gallery's figures.

Examples
--------
>>> from shadekit.cli import main
>>> main(["compare", "no-such-scene.toml"])  # prints the error on stderr
2
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Sequence

from .reflection import MODELS
from .shading import SHADINGS

DEFAULT_OUT = "shadekit-out"


def _scene_argument(command: argparse.ArgumentParser) -> None:
    command.add_argument("scene", nargs="?", metavar="SCENE_FILE",
                         help="a TOML scene file (default: the built-in bunny scene)")


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    parser = argparse.ArgumentParser(
        prog="shadekit",
        description="Phong illumination and flat/Gouraud/Phong shading, cross-checked against VTK's own lighting.",
    )
    parser.add_argument("--version", action="version", version=f"shadekit {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    compare = commands.add_parser(
        "compare",
        help="render a scene with VTK and with shadekit and measure how far they agree",
        description=(
            "Render a scene with VTK offscreen and with shadekit, print the metrics per shading and check "
            "(gbuffer, raster, textbook), write the images and report.json, and exit 1 when a bar fails."
        ),
    )
    _scene_argument(compare)
    compare.add_argument("--shading", nargs="+", choices=SHADINGS, default=list(SHADINGS), metavar="SHADING",
                         help=f"shadings to check, any of {', '.join(SHADINGS)} (default: all three)")
    compare.add_argument("--json", action="store_true", help="print the report as JSON instead of a table")
    compare.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                         help=f"folder for index.html, the images and report.json, replaced as a whole "
                              f"(default: ./{DEFAULT_OUT})")
    render = commands.add_parser(
        "render",
        help="render a scene with shadekit's own rasterizer (no OpenGL) and write a PNG",
        description="Render a scene with shadekit's software rasterizer and write it as PNG.",
    )
    _scene_argument(render)
    render.add_argument("--shading", choices=SHADINGS, default="phong", help="shading algorithm (default: phong)")
    render.add_argument("--model", choices=MODELS, default="phong", help="reflection model (default: phong)")
    render.add_argument("--supersample", type=int, default=1, metavar="N",
                        help="N x N samples per pixel, box-filtered (default: 1)")
    render.add_argument("--out", default="shadekit-render.png", metavar="PNG",
                        help="the PNG to write (default: ./shadekit-render.png)")
    gallery = commands.add_parser(
        "gallery",
        help="write the gallery's comparison figures (one PNG per lecture concept)",
        description="Write every figure of shadekit.gallery as PNG.",
    )
    gallery.add_argument("--out", default="shadekit-gallery", metavar="DIR",
                         help="folder for the figures (default: ./shadekit-gallery)")
    gallery.add_argument("--no-vtk", action="store_true", help="skip the two figures that render with VTK")
    return parser


def _render(args: argparse.Namespace) -> int:
    from .datasets import DEFAULT_SCENE
    from .io import read_scene
    from .raster import render, save_image

    scene = read_scene(Path(args.scene) if args.scene else DEFAULT_SCENE)
    image = render(scene, shading=args.shading, model=args.model, supersample=args.supersample)
    save_image(args.out, image)
    print(f"{args.out}: {scene.window_size[0]}x{scene.window_size[1]}, {args.shading} shading, "
          f"model={args.model!r}, {image.overflow} channel values clamped")
    return 0


def _gallery(args: argparse.Namespace) -> int:
    from .gallery import build_all

    if not args.no_vtk:
        _quiet_vtk()
    figures = build_all(args.out, vtk=not args.no_vtk)
    for name, figure in figures.items():
        print(f"{name}: {figure.path}")
    return 0


def _quiet_vtk() -> None:
    """Keep VTK's log (such as the harmless warning when it falls back from X to EGL) off the terminal."""
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_ERROR)


def _compare(args: argparse.Namespace) -> int:
    from .crosscheck import crosscheck
    from .datasets import DEFAULT_SCENE
    from .io import read_scene
    from .report import prepare_output

    path = Path(args.scene) if args.scene else DEFAULT_SCENE
    scene = read_scene(path)
    out = Path(args.out)
    prepare_output(out, "--out")  # before the renders: a bad --out fails at once
    _quiet_vtk()
    report = crosscheck(scene, shadings=tuple(dict.fromkeys(args.shading)))
    files = report.save(out)
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
        return 0 if report.passed else 1
    gl = report.gl
    source = "built-in scene" if not args.scene else str(path)
    meshes = ", ".join(f"{m['cells']} cells" for m in report.scene["meshes"])
    print(f"shadekit vs VTK {gl.get('vtk_version', '?')} ({gl.get('window', '?')}, {gl.get('renderer', '?')})")
    print(f"scene: {source}: {len(report.scene['meshes'])} mesh(es) ({meshes}), "
          f"{len(report.scene['lights'])} light(s), {report.scene['window_size'][0]}x{report.scene['window_size'][1]}")
    print()
    print(report.table())
    print()
    print(f"report: {files['index']} (images and report.json beside it, {len(files)} files)")
    failures = report.failures()
    n_bars = sum(len(m.bars) for m in report.measurements)
    if failures:
        print(f"FAIL: {len(failures)} of {n_bars} bars failed")
        for line in failures:
            print(f"  {line}")
        return 1
    print(f"PASS: all {n_bars} bars passed")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``shadekit`` command; returns the exit status (see the module docstring)."""
    from .errors import ShadekitError

    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    run = {"compare": _compare, "render": _render, "gallery": _gallery}[args.command]
    try:
        return run(args)
    except (ShadekitError, OSError) as err:  # a bad file or argument, no OpenGL, an unwritable --out
        print(f"shadekit: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
