"""shadekit.gallery's page: index.html shows every figure with its title and caption; a rerun leaves no stale file."""

from __future__ import annotations

import html
from html.parser import HTMLParser
from pathlib import Path

import pytest

import shadekit as sk
from shadekit import gallery

SIZE = (48, 48)


class _Links(HTMLParser):
    """Every URL the page would load or link to, and the tags that could reach the network."""

    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.links: list[str] = []
        self.tags: set[str] = set()

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.tags.add(tag)
        found = dict(attrs)
        if tag == "img":
            self.images.append(found["src"])
        if tag == "a":
            self.links.append(found["href"])


def _read(page: Path) -> tuple[str, _Links]:
    text = page.read_text(encoding="utf-8")
    parser = _Links()
    parser.feed(text)
    return text, parser


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> tuple[Path, dict[str, gallery.GalleryFigure]]:
    """The gallery without VTK's figures, written once for the module's tests."""
    out = tmp_path_factory.mktemp("gallery")
    return out, gallery.build_all(out, window_size=SIZE, vtk=False)


def test_the_page_shows_every_figure_with_its_title_and_caption(built):
    out, figures = built
    text, page = _read(out / gallery.INDEX)
    assert page.images == [f"{name}.png" for name in figures]  # in the lecture's order
    for name, fig in figures.items():
        assert f"<h2>{html.escape(fig.title)}</h2>" in text
        assert html.escape(gallery.caption(name)) in text
    for url in page.images + page.links:  # every link is relative and its file (or anchor) is there
        assert "://" not in url and not url.startswith(("/", "//")), url
        if url.startswith("#"):
            assert f'id="{url[1:]}"' in text
        else:
            assert (out / url).is_file(), url
    assert not page.tags & {"script", "link", "iframe", "object", "embed"}  # self-contained: inline style only
    assert "url(" not in text and "@import" not in text


def test_every_figure_has_a_caption_from_its_docstring():
    for name, make in gallery.FIGURES.items():
        text = gallery.caption(name)
        assert len(text) > 60 and not text.startswith("Draw ")
        assert "``" not in text and ":func:" not in text and ":class:" not in text, name
        assert text.split(". ")[0].split()[-1] in make.__doc__.split("\n")[0], name
    with pytest.raises(sk.ValidationError, match="no gallery figure 'nope'"):
        gallery.caption("nope")


@pytest.mark.slow
def test_a_second_run_replaces_the_first_and_keeps_other_files(tmp_path):
    out = tmp_path / "gallery"
    out.mkdir()
    (out / "notes.txt").write_text("a user's file")
    (out / "mine.png").write_bytes(b"not the gallery's")
    first = gallery.build_all(out, window_size=SIZE)  # with VTK's figures
    assert set(gallery.VTK_FIGURES) <= set(first)
    second = gallery.build_all(out, window_size=SIZE, vtk=False)
    names = sorted(p.name for p in out.iterdir())
    assert names == sorted([gallery.INDEX, "notes.txt", "mine.png"] + [f"{name}.png" for name in second])
    assert (out / "notes.txt").read_text() == "a user's file"
    _, page = _read(out / gallery.INDEX)
    assert page.images == [f"{name}.png" for name in second]
    assert not list(out.glob(".*.tmp"))  # no temporary file of the atomic writes


def test_write_index_refuses_figures_it_cannot_link(tmp_path):
    with pytest.raises(sk.ValidationError, match="no gallery figure 'nope'"):
        gallery.write_index(tmp_path, {"nope": "t"})
    with pytest.raises(sk.ValidationError, match=r"mach_bands\.png' does not exist"):
        gallery.write_index(tmp_path, {"mach_bands": "t"})
    assert list(tmp_path.iterdir()) == []
