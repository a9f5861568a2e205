"""Reading the viewer's DOM (as headless Chromium dumps it) in tests."""

from __future__ import annotations

from html.parser import HTMLParser

import pytest

from bt.record.browser import find_chromium

_VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source"}

needs_chromium = pytest.mark.skipif(
    find_chromium() is None,
    reason="no Chromium on PATH (Debian's chromium; .ci/run installs it when it runs as root "
    "with apt-get): the viewer's browser tests cannot run",
)


class _Element(HTMLParser):
    """Text and attributes of the first element with id ``wanted`` (or the first ``<tag>`` for
    ``"<tag>"``), its nested elements' text included."""

    def __init__(self, wanted: str) -> None:
        super().__init__(convert_charrefs=True)
        self.wanted = wanted
        self.depth = 0
        self.found = False
        self.attrs: dict[str, str | None] = {}
        self.parts: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        if self.depth:
            if tag not in _VOID:
                self.depth += 1
            return
        hit = f"<{tag}>" == self.wanted or dict(attrs).get("id") == self.wanted
        if hit and not self.found:
            self.found = True
            self.attrs = dict(attrs)
            self.depth = 0 if tag in _VOID else 1

    def handle_endtag(self, tag: str) -> None:
        if self.depth and tag not in _VOID:
            self.depth -= 1

    def handle_data(self, data: str) -> None:
        if self.depth:
            self.parts.append(data)


def element(dom: str, element_id: str) -> tuple[str, dict[str, str | None]]:
    """``(text, attributes)`` of the element ``id=element_id`` in ``dom``; fails the test when
    there is none."""
    p = _Element(element_id)
    p.feed(dom)
    assert p.found, f"no element #{element_id} in the page"
    return "".join(p.parts), p.attrs


def text(dom: str, element_id: str) -> str:
    return element(dom, element_id)[0]


def body_attrs(dom: str) -> dict[str, str | None]:
    return element(dom, "<body>")[1]
