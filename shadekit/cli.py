"""The ``shadekit`` command line.

``shadekit compare [SCENE_FILE ...] [--shading ...] [--jobs N] [--json] [--out DIR]`` cross-checks
scenes (the built-in default scene without a file) against VTK's own lighting, prints the
metrics (one summary table for several scenes), writes the images and ``report.json`` to
``DIR`` (``DIR/<scene name>/`` for several scenes), and exits with

* 0 when every bar passed,
* 1 when a bar failed,
* 2 on a bad scene file, bad arguments, or when VTK's offscreen rendering cannot start.

``shadekit render [SCENE_FILE] [--shading S] [--model M] [--supersample N] [--out PNG]`` renders
a scene with shadekit's own rasterizer (no OpenGL involved) and writes a PNG.

``shadekit bake MESH_OR_SCENE --out FILE [--shading flat|gouraud] [--model M]`` bakes the
lighting into cell or point colours and writes PLY, VTP or glTF (:mod:`shadekit.rig`).

``shadekit gallery [--out DIR] [--no-vtk] [--jobs N]`` writes the comparison gallery's figures.

``shadekit info [--json]`` prints the versions, VTK's OpenGL, the kernels' threads and the kernel
cache; ``shadekit warmup`` fills the kernel cache (before a CI test run, say).

Every error is one line on stderr and exit status 2 (``--debug`` shows the traceback);
work of several steps shows a progress bar on stderr when stderr is a terminal, and a
command that will compile shadekit's kernels says so first.

Examples
--------
>>> from shadekit.cli import main
>>> main(["compare", "no-such-scene.toml"])  # prints the error on stderr
2
"""

from __future__ import annotations

import argparse
import gc
import json
import multiprocessing
import os
import sys
import traceback
from collections.abc import Callable, Sequence
from concurrent.futures import Executor, ProcessPoolExecutor
from pathlib import Path
from typing import Any, NoReturn

from ._validate import MAX_WINDOW_SIDE
from .kernel_cache import compiling_beside, kernel_cache, warmup
from .raster.shaders import MAX_SUPERSAMPLE
from .reflection import MODELS
from .rig import BAKE_FORMATS
from .shading import SHADINGS

DEFAULT_OUT = "shadekit-out"
MAX_JOBS = 64
COMPILING = "compiling shadekit's kernels (first run, about 10 s)"


def _scene_argument(command: argparse.ArgumentParser, many: bool = False) -> None:
    command.add_argument(
        "scene",
        nargs="*" if many else "?",
        metavar="SCENE_FILE",
        help="TOML scene file(s) (default: the built-in bunny scene)"
        if many
        else "a TOML scene file (default: the built-in bunny scene)",
    )


def _window_argument(command: argparse.ArgumentParser, what: str) -> None:
    command.add_argument(
        "--window-size",
        nargs=2,
        type=int,
        metavar=("W", "H"),
        help=f"{what}, 1..{MAX_WINDOW_SIDE} pixels each (default: the scene's)",
    )


def _jobs_argument(command: argparse.ArgumentParser, what: str) -> None:
    command.add_argument(
        "--jobs",
        type=int,
        default=1,
        metavar="N",
        help=f"run the {what} in N worker processes, 1..{MAX_JOBS} (default: 1, in this process)",
    )


def _parser() -> argparse.ArgumentParser:
    from . import __version__

    common = argparse.ArgumentParser(add_help=False)
    common.add_argument(
        "--debug", action="store_true", default=argparse.SUPPRESS, help="show the traceback of an error"
    )
    parser = argparse.ArgumentParser(
        prog="shadekit",
        description="Phong illumination and flat/Gouraud/Phong shading, cross-checked against VTK's own lighting.",
    )
    parser.add_argument("--version", action="version", version=f"shadekit {__version__}")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    compare = commands.add_parser(
        "compare",
        parents=[common],
        help="render scenes with VTK and with shadekit and measure how far they agree",
        description=(
            "Render scenes with VTK offscreen and with shadekit, print the metrics per shading and check "
            "(gbuffer, raster, textbook), write the images and report.json, and exit 1 when a bar fails."
        ),
    )
    _scene_argument(compare, many=True)
    compare.add_argument(
        "--shading",
        nargs="+",
        choices=SHADINGS,
        default=list(SHADINGS),
        metavar="SHADING",
        help=f"shadings to check, any of {', '.join(SHADINGS)} (default: all three)",
    )
    _window_argument(compare, "render every scene at this window size")
    _jobs_argument(compare, "scenes")
    compare.add_argument("--json", action="store_true", help="print the report as JSON instead of a table")
    compare.add_argument(
        "--out",
        default=DEFAULT_OUT,
        metavar="DIR",
        help=f"folder for index.html, the images and report.json, replaced as a whole; one "
        f"subfolder per scene for several "
        f"(default: ./{DEFAULT_OUT})",
    )
    render = commands.add_parser(
        "render",
        parents=[common],
        help="render a scene with shadekit's own rasterizer (no OpenGL) and write a PNG",
        description="Render a scene with shadekit's software rasterizer and write it as PNG.",
    )
    _scene_argument(render)
    render.add_argument("--shading", choices=SHADINGS, default="phong", help="shading algorithm (default: phong)")
    render.add_argument("--model", choices=MODELS, default="phong", help="reflection model (default: phong)")
    render.add_argument(
        "--supersample",
        type=int,
        default=1,
        metavar="N",
        help=f"N x N samples per pixel, box-filtered, 1..{MAX_SUPERSAMPLE} (default: 1)",
    )
    _window_argument(render, "the image size")
    render.add_argument(
        "--out", default="shadekit-render.png", metavar="PNG", help="the PNG to write (default: ./shadekit-render.png)"
    )
    bake = commands.add_parser(
        "bake",
        parents=[common],
        help="bake the lighting into a mesh's colours and write PLY, VTP or glTF",
        description=(
            "Bake a scene's lighting into cell colours (flat) or point colours (gouraud) and write the mesh: "
            ".ply keeps 8-bit colours, .vtp every shade_* array, .gltf 8-bit vertex colours. A bare mesh file "
            "is lit by the default rig, placed relative to the mesh's size (shadekit.default_lights)."
        ),
    )
    bake.add_argument(
        "source",
        metavar="MESH_OR_SCENE",
        help="a mesh file (any format pymeshlab or VTK reads) or a TOML scene file (.toml)",
    )
    bake.add_argument(
        "--out",
        required=True,
        metavar="FILE",
        help=f"the file to write; its suffix picks the format: {', '.join(BAKE_FORMATS)}",
    )
    bake.add_argument(
        "--shading",
        choices=("flat", "gouraud"),
        default="gouraud",
        help="one colour per cell (flat) or per point (gouraud, the default)",
    )
    bake.add_argument("--model", choices=MODELS, default="phong", help="reflection model (default: phong)")
    gallery = commands.add_parser(
        "gallery",
        parents=[common],
        help="write the gallery's comparison figures (one PNG per lecture concept)",
        description="Write every figure of shadekit.gallery as PNG.",
    )
    gallery.add_argument(
        "--out", default="shadekit-gallery", metavar="DIR", help="folder for the figures (default: ./shadekit-gallery)"
    )
    gallery.add_argument("--no-vtk", action="store_true", help="skip the two figures that render with VTK")
    _window_argument(gallery, "the size of every panel")
    _jobs_argument(gallery, "figures")
    info = commands.add_parser(
        "info",
        parents=[common],
        help="print the versions, VTK's OpenGL, the kernels' threads and the kernel cache",
        description="Print what shadekit runs on: versions, VTK's OpenGL backend, the number of threads of the "
        "compiled kernels, and the compiled-kernel cache (its folder and whether it is warm).",
    )
    info.add_argument("--json", action="store_true", help="print it as JSON")
    commands.add_parser(
        "warmup",
        parents=[common],
        help="compile shadekit's kernels into the cache (ahead of a test run)",
        description="Compile every kernel of shadekit into its on-disk cache by rendering and shading tiny scenes "
        "(keep the folder `shadekit info` names between CI runs).",
    )
    return parser


def _sized(scene: Any, window_size: Sequence[int] | None) -> Any:
    """``scene`` at ``--window-size`` (framed again), or as it is."""
    return scene if window_size is None else scene.replace(window_size=tuple(window_size))


def _jobs(value: int) -> int:
    from . import _validate as v

    return v.integer("--jobs", value, 1, MAX_JOBS)


def _render(args: argparse.Namespace) -> int:
    from .datasets import DEFAULT_SCENE
    from .io import read_scene
    from .raster import render, save_image

    scene = _sized(read_scene(Path(args.scene) if args.scene else DEFAULT_SCENE), args.window_size)
    _announce_compiling()
    image = render(scene, shading=args.shading, model=args.model, supersample=args.supersample)
    save_image(args.out, image)
    print(
        f"{args.out}: {scene.window_size[0]}x{scene.window_size[1]}, {args.shading} shading, "
        f"model={args.model!r}, {image.overflow} channel values clamped"
    )
    return 0


def _bake(args: argparse.Namespace) -> int:
    import numpy as np

    from .errors import ValidationError
    from .io import read_mesh, read_scene
    from .rig import bake, mesh_scene, save_baked

    source, out = Path(args.source), Path(args.out)
    if out.suffix.lower() not in BAKE_FORMATS:
        raise ValidationError(f"--out {str(out)!r}: bake writes {', '.join(BAKE_FORMATS)} files (by the suffix)")
    if not out.parent.is_dir():
        raise ValidationError(f"--out {str(out)!r}: {str(out.parent)!r} is not an existing folder")
    _quiet_vtk()  # the glTF exporter opens a VTK window
    with _Progress("baking", 3) as progress:
        is_scene = source.suffix.lower() == ".toml"
        scene = read_scene(source) if is_scene else mesh_scene(read_mesh(source))
        progress.advance()
        _announce_compiling(("shadekit._reflection_kernel",))
        baked = bake(scene, args.shading, args.model)
        progress.advance()
        save_baked(baked, out)
        progress.advance()
    where, count = ("cells", baked.n_cells) if args.shading == "flat" else ("points", baked.n_points)
    rgb = baked.cell_data["shade_rgb"] if args.shading == "flat" else baked.point_data["shade_rgb"]
    lights = "the scene's lights" if is_scene else "the default rig"
    print(
        f"{out}: {count} {where} baked ({args.shading}, model={args.model!r}, {lights}), "
        f"mean shade {float(np.mean(rgb)):.3f}, {int(baked.field_data['shade_overflow'][0])} channel values "
        f"clamped; {BAKE_FORMATS[out.suffix.lower()]}"
    )
    return 0


class _Figure:
    """One figure of the gallery, built by name through shadekit.gallery.FIGURES (picklable: a worker's task)."""

    def __init__(self, folder: Path, window_size: tuple[int, int]) -> None:
        self.folder, self.window_size = folder, window_size

    def __call__(self, name: str) -> tuple[str, str]:
        """The figure's PNG path and its title (for the gallery's page)."""
        from .gallery import FIGURES

        figure = FIGURES[name](out=self.folder / f"{name}.png", window_size=self.window_size)
        return str(figure.path), figure.title


def _gallery(args: argparse.Namespace) -> int:
    from . import _validate as v
    from .batch import run_tasks
    from .errors import ValidationError
    from .gallery import FIGURES, PANEL_SIZE, VTK_FIGURES, write_index

    folder = Path(args.out)
    if folder.exists() and not folder.is_dir():
        raise ValidationError(f"--out {str(folder)!r} exists and is not a folder")
    window_size = v.window_size("--window-size", args.window_size or PANEL_SIZE)
    jobs = _jobs(args.jobs)
    folder.mkdir(parents=True, exist_ok=True)
    names = [name for name in FIGURES if not args.no_vtk or name not in VTK_FIGURES]
    if not args.no_vtk:
        _quiet_vtk()
    _announce_compiling()
    with _Progress("gallery", len(names)) as progress, _executor(jobs, len(names)) as executor:
        made = run_tasks(_Figure(folder, window_size), names, executor, lambda i, _: progress.advance(names[i]))
    for name, (path, _) in zip(names, made):
        print(f"{name}: {path}")
    print(f"page: {write_index(folder, {name: title for name, (_, title) in zip(names, made)})}")
    return 0


def _worker_start(threads: int) -> None:
    """A worker process of ``--jobs``: VTK's log quiet, and ``threads`` threads for the kernels and for llvmpipe."""
    from ._jit import set_threads
    from ._jit import threads as default_threads

    _quiet_vtk()
    os.environ.setdefault("LP_NUM_THREADS", str(threads))  # Mesa's llvmpipe reads it when VTK's context starts
    set_threads(min(threads, default_threads()))


def _quiet_vtk() -> None:
    """Keep VTK's log (such as the harmless warning when it falls back from X to EGL) off the terminal."""
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_ERROR)


class _executor:
    """A context: ``None`` (work in this process) for one job or one task, else a pool of spawned workers."""

    def __init__(self, jobs: int, tasks: int) -> None:
        self.pool: ProcessPoolExecutor | None = None
        if jobs > 1 and tasks > 1:
            # spawned, not forked: a fork of a process whose VTK context started can hang
            workers = min(jobs, tasks)
            threads = max(1, (os.cpu_count() or 1) // workers)  # the cores shared out, not each worker on all
            self.pool = ProcessPoolExecutor(
                workers, mp_context=multiprocessing.get_context("spawn"), initializer=_worker_start, initargs=(threads,)
            )

    def __enter__(self) -> Executor | None:
        return self.pool

    def __exit__(self, *exc: Any) -> None:
        if self.pool is not None:
            self.pool.shutdown(wait=True, cancel_futures=True)


def _crosscheck_all(scenes: list[Any], shadings: tuple[str, ...], jobs: int) -> list[Any]:
    """crosscheck_many over the scenes, with ``jobs`` workers and a progress bar."""
    from .batch import crosscheck_many

    with _Progress("compare", len(scenes)) as progress, _executor(jobs, len(scenes)) as executor:
        return crosscheck_many(scenes, executor, shadings, on_done=lambda i, _: progress.advance())


def _scene_names(paths: list[Path]) -> list[str]:
    """A folder name per scene: the file's stem, made unique with -2, -3, ... where stems repeat."""
    names: list[str] = []
    for path in paths:
        name, k = path.stem, 1
        while name in names:
            k += 1
            name = f"{path.stem}-{k}"
        names.append(name)
    return names


def _worst(report: Any, check: str, metric: str, pick: Callable[[list[float]], float]) -> float:
    """The worst value of ``metric`` over the shadings' ``check`` measurements (NaN when none)."""
    return pick([getattr(m.metrics, metric) for m in report.measurements if m.check == check] or [float("nan")])


def _summary(reports: list[Any], paths: list[Path], out: Path, as_json: bool) -> int:
    """Several scenes: each report saved in its own subfolder of ``out``, one summary table (or JSON)."""
    from ._files import write_atomic
    from .report_html import summary_page

    names = _scene_names(paths)
    rows = [("scene", "shadings", "bars", "gbuffer max_abs", "raster within_1", "seconds", "result")]
    data = []
    for name, report in zip(names, reports):
        report.save(out / name)
        bars = [b for m in report.measurements for b in m.bars]
        rows.append(
            (
                name,
                " ".join(report.shadings),
                f"{sum(b.passed for b in bars)}/{len(bars)}",
                f"{_worst(report, 'gbuffer', 'max_abs', max):.2f}",
                f"{_worst(report, 'raster', 'within_1', min):.4f}",
                f"{report.seconds.get('total', 0.0):.2f}",
                "PASS" if report.passed else "FAIL",
            )
        )
        data.append(dict(report.to_dict(), name=name, out=str(out / name)))
    write_atomic(out / "index.html", summary_page({n: r.to_dict() for n, r in zip(names, reports)}).encode())
    passed = all(r.passed for r in reports)
    if as_json:
        print(json.dumps({"passed": passed, "scenes": data}, indent=2))
        return 0 if passed else 1
    gl = reports[0].gl
    print(f"shadekit vs VTK {gl.get('vtk_version', '?')} ({gl.get('window', '?')}, {gl.get('renderer', '?')})")
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    for k, row in enumerate(rows):
        print("  ".join(c.ljust(w) if i in (0, 1) else c.rjust(w) for i, (c, w) in enumerate(zip(row, widths))))
        if k == 0:
            print("  ".join("-" * w for w in widths))
    print()
    print(f"report: {out / 'index.html'} (one page per scene: {out}/<scene>/index.html)")
    failed = [name for name, r in zip(names, reports) if not r.passed]
    if failed:
        print(f"FAIL: {len(failed)} of {len(reports)} scenes failed a bar: {', '.join(failed)}")
        return 1
    print(f"PASS: all {len(reports)} scenes passed every bar")
    return 0


def _compare(args: argparse.Namespace) -> int:
    from .datasets import DEFAULT_SCENE
    from .io import read_scene
    from .report import prepare_output

    jobs = _jobs(args.jobs)
    _announce_compiling()
    # on a cold cache a child compiles the reflection model from here on, while this process reads the scenes
    with compiling_beside(jobs == 1 and not kernel_cache(("shadekit._reflection_kernel",))["warm"]):
        paths = [Path(p) for p in args.scene] or [DEFAULT_SCENE]
        scenes = [_sized(read_scene(path), args.window_size) for path in paths]
        out = Path(args.out)
        prepare_output(out, "--out")  # before the renders: a bad --out fails at once
        _quiet_vtk()
        reports = _crosscheck_all(scenes, tuple(dict.fromkeys(args.shading)), jobs)
    if len(reports) > 1:
        return _summary(reports, paths, out, args.json)
    report, path = reports[0], paths[0]
    files = report.save(out)
    if args.json:
        print(json.dumps(report.to_dict(), indent=2))
        return 0 if report.passed else 1
    gl = report.gl
    source = "built-in scene" if not args.scene else str(path)
    meshes = ", ".join(f"{m['cells']} cells" for m in report.scene["meshes"])
    print(f"shadekit vs VTK {gl.get('vtk_version', '?')} ({gl.get('window', '?')}, {gl.get('renderer', '?')})")
    print(
        f"scene: {source}: {len(report.scene['meshes'])} mesh(es) ({meshes}), "
        f"{len(report.scene['lights'])} light(s), {report.scene['window_size'][0]}x{report.scene['window_size'][1]}"
    )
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


#: The modules whose kernels every rendering command runs: where they are cold, the command compiles for seconds.
_EVERY_RENDER = ("shadekit._reflection_kernel", "shadekit.raster.scan")


def _announce_compiling(modules: Sequence[str] = _EVERY_RENDER) -> bool:
    """One line on stderr before work that will compile kernels (a cold cache), instead of silent seconds.

    Returns whether the kernels of ``modules`` are cold. Kernels that only some scenes run (the
    clipping of triangles across the view volume, the resolve of multisampled windows) compile
    in a fraction of a second, unannounced.
    """
    cold = not kernel_cache(modules)["warm"]
    if cold:
        print(COMPILING, file=sys.stderr, flush=True)
    return cold


def _info_data() -> dict[str, Any]:
    from importlib.metadata import version

    import numba
    import numpy
    import pyvista
    from vtkmodules.vtkCommonCore import vtkVersion

    from . import __version__
    from ._jit import threads
    from .errors import RenderError
    from .vtk_bridge import gl_info

    try:
        gl: dict[str, Any] = gl_info()
    except RenderError as err:
        gl = {"error": str(err)}
    cache = kernel_cache()
    return {
        "versions": {
            "shadekit": __version__,
            "vtk": vtkVersion.GetVTKVersion(),
            "pyvista": pyvista.__version__,
            "pymeshlab": version("pymeshlab"),
            "numpy": numpy.__version__,
            "numba": numba.__version__,
            "python": sys.version.split()[0],
        },
        "opengl": gl,
        "threads": {"kernels": threads()},
        "kernel_cache": cache,
    }


def _info(args: argparse.Namespace) -> int:
    _quiet_vtk()
    data = _info_data()
    if args.json:
        print(json.dumps(data, indent=2))
        return 0
    versions = ", ".join(f"{k} {v}" for k, v in data["versions"].items())
    gl, cache = data["opengl"], data["kernel_cache"]
    print(f"versions:     {versions}")
    if "error" in gl:
        print(f"OpenGL:       none: {gl['error']}")
    else:
        print(f"OpenGL:       {gl['backend']} via {gl['window']}: {gl['renderer']} ({gl['vendor']}, {gl['version']})")
    print(f"threads:      {data['threads']['kernels']} for the compiled kernels")
    state = (
        "warm"
        if cache["warm"]
        else (
            f"cold: {len(cache['cold'])} of {cache['kernels']} kernels not compiled "
            "yet (`shadekit warmup` compiles them)"
        )
    )
    print(f"kernel cache: {cache['folder']} ({state})")
    return 0


def _warmup(args: argparse.Namespace) -> int:
    import time

    start = time.perf_counter()
    _announce_compiling()
    cache = warmup()
    print(
        f"kernel cache: {cache['folder']} ({cache['kernels']} kernels, "
        f"{'warm' if cache['warm'] else 'still cold: ' + ', '.join(cache['cold'])}) in "
        f"{time.perf_counter() - start:.1f} s"
    )
    return 0 if cache["warm"] else 1


class _Progress:
    """A progress bar on stderr (rich), only when stderr is a terminal and there is more than one step."""

    def __init__(self, what: str, total: int) -> None:
        self.what, self.total = what, total
        self.bar: Any = None  # a rich Progress while shown

    def __enter__(self) -> _Progress:
        if self.total > 1 and sys.stderr.isatty():
            from rich.console import Console
            from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

            self.bar = Progress(
                TextColumn("{task.description}"),
                BarColumn(),
                MofNCompleteColumn(),
                TimeElapsedColumn(),
                console=Console(stderr=True),
                transient=True,
            )
            self.bar.start()
            self.task = self.bar.add_task(self.what, total=self.total)
        return self

    def advance(self, done: str | None = None) -> None:
        if self.bar is not None:
            self.bar.update(self.task, advance=1, description=f"{self.what}: {done}" if done else self.what)

    def __exit__(self, *exc: Any) -> None:
        if self.bar is not None:
            self.bar.stop()


def _one_line(err: BaseException) -> str:
    """An error as one line: an OSError as its reason and file, never ``[Errno 20] ...``."""
    if isinstance(err, OSError) and err.strerror:
        where = f" {str(err.filename)!r}" if err.filename is not None else ""
        also = f" -> {str(err.filename2)!r}" if getattr(err, "filename2", None) is not None else ""
        return f"{err.strerror.lower()}:{where}{also}" if where else err.strerror
    text = " ".join(str(err).split())
    from .errors import ShadekitError

    if isinstance(err, ShadekitError):
        return text or type(err).__name__
    return f"{type(err).__name__}: {text} (an unexpected error: --debug shows where)"


COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "compare": _compare,
    "render": _render,
    "bake": _bake,
    "gallery": _gallery,
    "info": _info,
    "warmup": _warmup,
}


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``shadekit`` command; returns the exit status (see the module docstring)."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return COMMANDS[args.command](args)
    except KeyboardInterrupt:
        print("shadekit: interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # a bad file or argument, no OpenGL, an unwritable --out, or a bug (--debug)
        if args.debug:
            traceback.print_exc()
        print(f"shadekit: error: {_one_line(err)}", file=sys.stderr)
        return 2


def run() -> NoReturn:
    """The ``shadekit`` console script: :func:`main`, then exit with its status.

    Before the interpreter shuts down, every object left is moved out of the garbage
    collector's reach (:func:`gc.freeze`): Python's collections while it shuts down
    traverse the whole heap that numba, VTK and PyVista leave, 0.2 s of a warm
    ``shadekit compare``, to free memory the system frees anyway. Exit handlers still run.
    """
    status = main()
    gc.freeze()
    sys.exit(status)


if __name__ == "__main__":  # pragma: no cover
    run()
