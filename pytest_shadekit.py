"""shadekit's pytest plugin (registered through the ``pytest11`` entry point).

A module of its own beside the ``shadekit`` package, so that pytest sessions in every environment
where shadekit is installed load only this file: shadekit (and numba, VTK, pyvista) is imported
when a test first uses one of its fixtures, not before. The user's guide is docs/testing.md
("Testing your renders").

It adds

- the fixture ``shadekit_plotter``: an offscreen ``pyvista.Plotter`` as the session's PyVista
  theme makes it (anti-aliasing included), closed after the test;
- the fixture ``shadekit_crosscheck``: a function ``check(plotter_or_scene, **options)`` that
  runs :func:`shadekit.crosscheck` (a plotter's screenshot against shadekit's prediction; with
  ``expected=...`` against the expected lighting, as ``shadekit.testing.assert_lighting_matches``),
  returns the report when every threshold passes and fails the test with the measurements otherwise;
- the automatic mode, the fixture ``shadekit_verify`` or the marker ``@pytest.mark.shadekit``:
  every plotter the test renders (``show()``, ``screenshot()``, ``render()``) is cross-checked
  when it closes (PyVista's ``before_close_callback``), or when the test ends if it is still
  open, and the test fails with the measurements of each plotter that failed;
- the option ``--shadekit-out DIR``: every check's report (passed or not) under
  ``DIR/<test folder>/check-<n>``, one folder per test node written as a unit when the test
  ends, and ``DIR/index.html``, one page of all checks of the session (written by the main
  process, also under pytest-xdist). DIR holds one session: the earlier session's folders are
  removed when the session starts; a DIR holding files shadekit did not write is refused.

Every fixture skips its test, saying why, where VTK cannot start an OpenGL context.

Example tests::

    import pytest
    import pyvista as pv

    def test_my_pipeline_lights_as_vtk(shadekit_crosscheck):
        plotter = pv.Plotter(off_screen=True, window_size=(160, 120))
        plotter.add_mesh(pv.Sphere(), specular=0.5, smooth_shading=True)
        shadekit_crosscheck(plotter, shadings=("phong",))

    @pytest.mark.shadekit
    def test_my_figure():
        plotter = pv.Plotter(off_screen=True, window_size=(160, 120))
        plotter.add_mesh(pv.Sphere(), smooth_shading=True)
        plotter.show()  # cross-checked as it closes; the test fails if shadekit's bars fail
"""

from __future__ import annotations

import functools
import hashlib
import re
import shutil
import tempfile
import weakref
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import pytest

#: The name of the marker of the automatic mode, and the key of a test's report folder in its user_properties.
MARKER, OUT_PROPERTY = "shadekit", "shadekit_out"
_CHECK = re.compile(r"^check-\d+$")
_NODE_CHECKS = pytest.StashKey["_NodeChecks"]()
_VERIFIER = pytest.StashKey["_Verifier"]()
_SESSION = pytest.StashKey["_Session"]()


def pytest_addoption(parser: Any) -> None:
    group = parser.getgroup("shadekit")
    group.addoption(
        "--shadekit-out",
        default=None,
        metavar="DIR",
        help="save the report of every shadekit cross-check under DIR (a folder per test and check) and "
        "DIR/index.html, one page of them all; DIR is emptied of an earlier session's reports first",
    )


def pytest_configure(config: Any) -> None:
    config.addinivalue_line(
        "markers",
        f"{MARKER}(**options): cross-check every PyVista plotter the test renders against shadekit's prediction "
        "when it closes (the options of the shadekit_crosscheck fixture: shadings=, expected=, tolerance=); the "
        "test fails with the measurements of each plotter that fails",
    )
    root = getattr(config, "workerinput", {}).get(OUT_PROPERTY) or config.getoption("--shadekit-out", default=None)
    session = _Session(config, None if root is None else Path(root).expanduser().resolve())
    config.stash[_SESSION] = session
    config.pluginmanager.register(session, "shadekit-session")
    if session.root is not None and _is_main(config):
        from shadekit._files import output_folder
        from shadekit.errors import ValidationError

        try:  # refused before any test runs, not at the end
            output_folder(session.root, "--shadekit-out", _owned_in_root(session.root))
        except ValidationError as err:
            raise pytest.UsageError(str(err)) from None


def _is_main(config: Any) -> bool:
    """Whether this is the process that writes the session's page (not a pytest-xdist worker)."""
    return not hasattr(config, "workerinput")


# ----------------------------------------------------------------------------- the output folder


class _Session:
    """The ``--shadekit-out`` folder of this session (a plugin object, so that its hooks see the config).

    The main process empties the folder when the session starts, notes each test's folder as
    the test's reports arrive (from pytest-xdist's workers too) and writes the page at the end.
    """

    def __init__(self, config: Any, root: Path | None) -> None:
        self.config, self.root = config, root
        self.folders: dict[str, str] = {}  # test folder -> node id

    def _writes(self) -> bool:
        return self.root is not None and _is_main(self.config) and not self.config.option.collectonly

    @pytest.hookimpl(tryfirst=True)
    def pytest_sessionstart(self) -> None:
        """Remove the earlier session's reports (before any pytest-xdist worker starts)."""
        if self.root is not None and self._writes():
            from shadekit._files import replace_folder

            replace_folder(self.root, lambda tmp: None, _owned_in_root(self.root))

    @pytest.hookimpl(optionalhook=True)
    def pytest_configure_node(self, node: Any) -> None:
        """Give each pytest-xdist worker the folder as the main process resolved it."""
        if self.root is not None:
            node.workerinput[OUT_PROPERTY] = str(self.root)

    def pytest_runtest_logreport(self, report: Any) -> None:
        if report.when == "teardown":
            self.folders.update((value, report.nodeid) for key, value in report.user_properties if key == OUT_PROPERTY)

    @pytest.hookimpl(trylast=True)
    def pytest_sessionfinish(self) -> None:
        """Write the page of every check of this session, in the order of the tests' node ids."""
        if self.root is None or not self._writes():
            return
        import json

        from shadekit._files import write_atomic
        from shadekit.report_html import summary_page

        reports, captions = {}, {}
        for folder, nodeid in sorted(self.folders.items(), key=lambda item: item[1]):
            found = (self.root / folder).glob("check-*/report.json")
            for saved in sorted(found, key=lambda path: int(path.parent.name.removeprefix("check-"))):
                name = saved.parent.relative_to(self.root).as_posix()
                reports[name] = json.loads(saved.read_text())
                captions[name] = f"{nodeid} ({saved.parent.name})"
        page = summary_page(reports, title="shadekit cross-checks of this test session", captions=captions)
        write_atomic(self.root / "index.html", page.encode())


def _folder_of(nodeid: str) -> str:
    """A test's folder under ``--shadekit-out``: its node id made safe, and a hash of it that keeps it unique.

    Two node ids that differ only in characters a file name cannot hold, or in case, still get
    two folders, and a long parametrisation stays within the file system's name length.

    >>> _folder_of("tests/test_a.py::test_b[x y]")
    'tests_test_a.py_test_b_x_y-a1e8ff05'
    """
    safe = re.sub(r"[^A-Za-z0-9_.-]+", "_", nodeid).strip("_")[:120]
    return f"{safe}-{hashlib.sha256(nodeid.encode()).hexdigest()[:8]}"


def _is_report_folder(path: Path) -> bool:
    """Whether ``path`` is a folder holding only a saved report's files (:meth:`CrossCheckReport.save`)."""
    from shadekit.report import _owned

    owned = _owned(path)
    return path.is_dir() and not path.is_symlink() and all(p.is_file() and owned(p.name) for p in path.iterdir())


def _owned_in_test_folder(folder: Path) -> Callable[[str], bool]:
    """What a test's folder may hold: ``check-<n>`` report folders, and folders shadekit is writing."""
    from shadekit._files import _STAGING

    return lambda name: bool(_STAGING.match(name)) or (bool(_CHECK.match(name)) and _is_report_folder(folder / name))


def _owned_in_root(root: Path) -> Callable[[str], bool]:
    """What ``--shadekit-out`` may hold: the session's page, test folders, and folders shadekit is writing."""
    from shadekit._files import _STAGING

    def owned(name: str) -> bool:
        path = root / name
        if name == "index.html" or _STAGING.match(name):
            return True
        if not path.is_dir() or path.is_symlink():
            return False
        inside = _owned_in_test_folder(path)
        return all(inside(p.name) for p in path.iterdir())

    return owned


class _NodeChecks:
    """The reports of one test's checks, numbered in order, saved where ``--shadekit-out`` asks."""

    def __init__(self, item: Any, root: Path | None, tmp_path: Path | None) -> None:
        self.item, self.tmp_path = item, tmp_path
        self.count = 0
        self.staging: Path | None = None  # this test's reports until its folder is written
        self.folder = None if root is None else root / _folder_of(item.nodeid)

    def record(self, report: Any) -> str | None:
        """Keep ``report`` as this test's next check; return where its page is or will be (``None``: nowhere)."""
        name = f"check-{self.count}"
        self.count += 1
        if self.folder is not None:
            if self.staging is None:
                self.staging = Path(tempfile.mkdtemp(prefix="shadekit-test-"))
            report.save(self.staging / name)
            return f"{self.folder / name / 'index.html'} (written when the test ends)"
        if report.passed or self.tmp_path is None:
            return None
        from shadekit.errors import ValidationError

        try:
            report.save(self.tmp_path / f"shadekit-{name}")
        except (OSError, ValidationError) as err:
            return f"none: the report could not be saved ({err})"
        return str(self.tmp_path / f"shadekit-{name}" / "index.html")

    def write(self) -> None:
        """Write this test's folder as one unit (an earlier run's folder of the same test is replaced)."""
        if self.folder is None or self.staging is None:
            return
        from shadekit._files import replace_folder

        staging, folder = self.staging, self.folder

        def write(tmp: Path) -> None:
            for saved in sorted(staging.iterdir()):
                shutil.move(str(saved), str(tmp / saved.name))

        try:
            replace_folder(folder, write, _owned_in_test_folder(folder))
        finally:
            shutil.rmtree(staging, ignore_errors=True)
            self.staging, self.count = None, 0  # a test run again (a re-run plugin) starts at check-0
        self.item.user_properties.append((OUT_PROPERTY, folder.name))


def _node_checks(request: Any) -> _NodeChecks:
    """The checks of the test of ``request`` (one count for the fixture and the automatic mode)."""
    item = request.node
    if _NODE_CHECKS not in item.stash:
        root = request.config.stash[_SESSION].root
        item.stash[_NODE_CHECKS] = _NodeChecks(item, root, None if root else request.getfixturevalue("tmp_path"))
    return item.stash[_NODE_CHECKS]


@pytest.hookimpl(wrapper=True)
def pytest_runtest_teardown(item: Any, nextitem: Any) -> Iterator[None]:
    """Once the test's fixtures are torn down (their checks made), write its ``--shadekit-out`` folder."""
    try:
        return (yield)
    finally:
        checks = item.stash.get(_NODE_CHECKS, None)
        if checks is not None:
            checks.write()


# ----------------------------------------------------------------------------- checks


@functools.lru_cache(maxsize=1)
def _no_gl() -> str | None:
    """Why VTK cannot start an OpenGL context in this process, or ``None`` when it can (asked once)."""
    from shadekit.errors import RenderError
    from shadekit.vtk_bridge import gl_info

    try:
        gl_info()
    except RenderError as err:
        return str(err)
    return None


def _skip_without_gl() -> None:
    """Skip the test, saying why, where no OpenGL context can start (a render there would crash VTK)."""
    why = _no_gl()
    if why is not None:
        pytest.skip(f"shadekit: no OpenGL context can start here, so this render test cannot run: {why}")


def _failure_text(report: Any, what: str, saved: str | None) -> str:
    """The message of a failed check: shadekit.testing's (the failed thresholds, diagnosis, notes, table)."""
    from shadekit.testing import assert_report_passed

    try:
        assert_report_passed(report, headline=f"{what}:")
    except AssertionError as err:
        text = str(err)
    else:  # pragma: no cover - called for failed reports only
        text = what
    return text + (f"\nreport and difference images: {saved}" if saved else "")


@pytest.fixture
def shadekit_plotter(request: Any) -> Iterator[Any]:
    """An offscreen ``pyvista.Plotter`` as ``pyvista.Plotter(off_screen=True)`` makes it, closed after the test.

    It has the session's PyVista theme (by default 8 multisamples, the default window size
    and lighting): the plotter a test of a user's pipeline gets. Give other arguments with
    indirect parametrisation, ``@pytest.mark.parametrize("shadekit_plotter",
    [{"window_size": (200, 150)}], indirect=True)``. The test is skipped where no OpenGL
    context can start.
    """
    _skip_without_gl()
    import pyvista as pv

    plotter = pv.Plotter(off_screen=True, **getattr(request, "param", {}))
    try:
        yield plotter
    finally:
        plotter.close()


@pytest.fixture
def shadekit_crosscheck(request: Any) -> Callable[..., Any]:
    """A function that asserts a plotter or scene renders as shadekit predicts: ``check(plotter, **options)``.

    The options go to :func:`shadekit.crosscheck` (``shadings=``, ``source=``): a plotter's
    own screenshot against shadekit's prediction by default. With ``expected=`` (lights and/or
    materials, or a Scene) or ``tolerance=`` it is the check of
    :func:`shadekit.testing.assert_lighting_matches`: the screenshot against the expected
    lighting. Returns the report when every threshold passed; fails the test with the failed
    thresholds, the diagnosis and the metrics table otherwise. With ``--shadekit-out DIR`` every check's report is saved (passed or not) under
    ``DIR/<test folder>/check-<n>``; otherwise a failing check's report goes to the test's ``tmp_path``.
    """
    _skip_without_gl()
    checks = _node_checks(request)

    def check(plotter_or_scene: Any, *args: Any, **options: Any) -> Any:
        __tracebackhide__ = True
        report = _check(plotter_or_scene, *args, **options)  # positional: shadings, as shadekit.crosscheck
        saved = checks.record(report)
        if not report.passed:
            what = "expected lighting" if options.get("expected") is not None else "cross-check"
            pytest.fail(_failure_text(report, f"shadekit's {what} failed", saved), pytrace=False)
        return report

    return check


def _check(
    target: Any, shadings: Any = None, expected: Any = None, tolerance: float | None = None, **options: Any
) -> Any:
    """:func:`shadekit.crosscheck`; with ``expected`` or ``tolerance``, the window check of ``assert_lighting_matches``."""
    if expected is None and tolerance is None:
        from shadekit.crosscheck import crosscheck

        return crosscheck(target, shadings, **options)
    from shadekit.window_check import window_crosscheck

    tolerance = 1.0 if tolerance is None else tolerance
    return window_crosscheck(target, "auto" if shadings is None else shadings, expected, tolerance, **options)


class _Verifier:
    """The automatic mode of one test: every plotter rendered during it is checked once, as it closes.

    PyVista calls ``before_close_callback(plotter)`` in ``Plotter.close`` (``show()`` closes an
    offscreen plotter itself), while the render window is still open. ``show()`` takes the
    callback from the theme; a plotter only screenshotted or rendered gets it at its first
    render. Failures are kept, never raised inside the user's ``close()``.
    """

    def __init__(self, checks: _NodeChecks, options: dict[str, Any]) -> None:
        import pyvista as pv

        self.pv, self.checks, self.options = pv, checks, options
        self.failures: list[str] = []
        self.reported = 0  # failures already raised by the call phase
        self.checked: weakref.WeakSet[Any] = weakref.WeakSet()
        self.watched: weakref.WeakSet[Any] = weakref.WeakSet()
        self.numbers: weakref.WeakKeyDictionary[Any, int] = weakref.WeakKeyDictionary()
        self.chains: list[_Chained] = []  # the plotters hold weak references to their callbacks
        self.theme_callback = pv.global_theme.before_close_callback
        self.render = pv.plotting.plotter.BasePlotter.render

    def install(self) -> None:
        verifier, render = self, self.render
        theme = self.pv.global_theme
        theme.before_close_callback = self if self.theme_callback is None else self._chain(self.theme_callback)

        @functools.wraps(render)
        def render_and_watch(plotter: Any) -> None:
            render(plotter)
            verifier.watch(plotter)

        self.pv.plotting.plotter.BasePlotter.render = render_and_watch  # type: ignore[method-assign,assignment]

    def uninstall(self) -> None:
        self.pv.plotting.plotter.BasePlotter.render = self.render  # type: ignore[method-assign]
        self.pv.global_theme.before_close_callback = self.theme_callback
        for plotter in list(self.watched):
            callback = plotter._before_close_callback
            if callback is self:
                plotter._before_close_callback = None
            elif isinstance(callback, _Chained) and callback.then is self:
                plotter._before_close_callback = callback.first

    def _chain(self, first: Callable[[Any], None]) -> _Chained:
        chain = _Chained(first, self)
        self.chains.append(chain)
        return chain

    def watch(self, plotter: Any) -> None:
        """Make sure a rendered plotter will call this verifier when it closes."""
        if not getattr(plotter, "_rendered", False) or plotter in self.checked:
            return
        if plotter not in self.numbers:
            self.numbers[plotter] = len(self.numbers) + 1
        self.watched.add(plotter)
        callback = plotter._before_close_callback
        if callback is None:
            plotter._before_close_callback = self
        elif callback is not self and not (isinstance(callback, _Chained) and callback.then is self):
            plotter._before_close_callback = self._chain(callback)

    def __call__(self, plotter: Any) -> None:
        """Check ``plotter`` (PyVista's ``before_close_callback``): once, if it was rendered, never raising."""
        if not getattr(plotter, "_rendered", False) or plotter in self.checked or plotter.render_window is None:
            return  # closed without ever being rendered: nothing was drawn, nothing to check
        self.checked.add(plotter)
        self.numbers.setdefault(plotter, len(self.numbers) + 1)
        what = f"plotter {self.numbers[plotter]} of this test ({' x '.join(map(str, plotter.window_size))} pixels)"
        try:
            report = _check(plotter, **self.options)
            saved = self.checks.record(report)
        except Exception as err:  # the user's close() goes on; the test fails with the reason
            self.failures.append(f"shadekit could not check {what}: {type(err).__name__}: {err}")
            return
        if not report.passed:
            self.failures.append(_failure_text(report, f"shadekit's check of {what} failed", saved))

    def check_open(self) -> None:
        """Check the plotters rendered and still open (the test left them open)."""
        for plotter in list(self.watched):
            if not plotter._closed:
                self(plotter)

    def new_failures(self) -> str | None:
        failures, self.reported = self.failures[self.reported :], len(self.failures)
        return "\n\n".join(failures) if failures else None


class _Chained:
    """Two ``before_close_callback`` functions, one after the other (the user's or another plugin's first)."""

    def __init__(self, first: Callable[[Any], None], then: Callable[[Any], None]) -> None:
        self.first, self.then = first, then

    def __call__(self, plotter: Any) -> None:
        try:
            self.first(plotter)
        finally:
            self.then(plotter)


@pytest.fixture
def shadekit_verify(request: Any) -> Iterator[_Verifier]:
    """Cross-check every PyVista plotter this test renders, when it closes, without changing the test's code.

    Also switched on by the marker ``@pytest.mark.shadekit(**options)``, whose options are
    those of ``shadekit_crosscheck`` (``shadings=``, ``expected=``, ``tolerance=``). A plotter left open is checked when the test ends; one closed
    without ever being rendered is not checked. The test fails with the measurements of every
    plotter that failed (in its call phase, or at teardown for plotters closed by fixtures).
    The theme's earlier ``before_close_callback`` is called first and put back afterwards.
    """
    _skip_without_gl()
    marker = request.node.get_closest_marker(MARKER)
    verifier = _Verifier(_node_checks(request), dict(marker.kwargs) if marker else {})
    request.node.stash[_VERIFIER] = verifier
    verifier.install()
    try:
        yield verifier
        verifier.check_open()
    finally:
        verifier.uninstall()
        del request.node.stash[_VERIFIER]
    failures = verifier.new_failures()
    if failures:
        pytest.fail(failures, pytrace=False)


@pytest.fixture(autouse=True)
def _shadekit_marker(request: Any) -> None:
    """The marker ``@pytest.mark.shadekit`` switches on ``shadekit_verify`` (nothing is imported otherwise)."""
    if request.node.get_closest_marker(MARKER) is not None:
        request.getfixturevalue("shadekit_verify")


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: Any) -> Iterator[None]:
    """After a test of the automatic mode ran, check the plotters it left open and fail it with the failures."""
    result = yield
    verifier = item.stash.get(_VERIFIER, None)
    if verifier is not None:
        verifier.check_open()
        failures = verifier.new_failures()
        if failures:
            pytest.fail(failures, pytrace=False)
    return result
