"""The README reads in minutes and holds together: its length, its sections, the test command CI
runs, its package map, and the relative links of the docs a newcomer reads."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.conftest import REPO

README = REPO / "README.md"
MAX_WORDS = 1000
HEADINGS = ("## Package map", "## Read first", "## Fast test loop")
# rewritten elsewhere, with links of their own
NOT_CHECKED = {"docs/EXPERIMENTS.md", "docs/experiments-log.md"}
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
CODE = re.compile(r"^```.*?^```", re.M | re.S)


def linked_docs() -> list[Path]:
    """README.md, CONTRIBUTING.md and docs/*.md, but for the ones rewritten elsewhere."""
    docs = [REPO / "README.md", REPO / "CONTRIBUTING.md", *sorted((REPO / "docs").glob("*.md"))]
    return [p for p in docs if p.relative_to(REPO).as_posix() not in NOT_CHECKED]


def relative_links(text: str) -> list[str]:
    """The targets of the Markdown links and images outside code blocks, without anchors, that
    are neither URLs nor anchors within the page."""
    targets = LINK.findall(CODE.sub("", text))
    out = []
    for target in targets:
        if re.match(r"^[a-z][a-z0-9+.-]*:", target) or target.startswith("#"):
            continue
        out.append(target.split("#", 1)[0])
    return out


def section(text: str, heading: str) -> str:
    """The text under ``heading`` up to the next heading of its level or higher."""
    level = heading.split()[0]
    start = text.index(heading + "\n") + len(heading) + 1
    end = re.compile(rf"^#{{1,{len(level)}}} ", re.M).search(text, start)
    return text[start : end.start() if end else len(text)]


def package_map_paths(text: str) -> list[str]:
    """The paths in backticks of the package map's first and last columns: each folder and the
    file to open first in it."""
    rows = [line for line in section(text, "## Package map").splitlines() if line.startswith("|")]
    cells = [row.strip().strip("|").split("|") for row in rows[2:]]
    return [
        p for row in cells for cell in (row[0], row[-1]) for p in re.findall(r"`([^`]+)`", cell)
    ]


def bash_commands(text: str) -> list[str]:
    """The lines of the ```bash blocks, comments and blank lines left out."""
    blocks = re.findall(r"^```bash\n(.*?)^```", text, re.M | re.S)
    lines = [line.strip() for block in blocks for line in block.splitlines()]
    return [line for line in lines if line and not line.startswith("#")]


def ci_test_command() -> str:
    """The test command .ci/run runs: its one line that installs the test extra and runs pytest."""
    lines = (REPO / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    found = [ln.strip() for ln in lines if "pip install" in ln and "pytest" in ln]
    assert len(found) == 1, found
    return found[0]


def test_the_readme_is_at_most_1000_words():
    """A newcomer reads it in minutes: at most 1,000 words, counted as whitespace-split tokens."""
    words = len(README.read_text(encoding="utf-8").split())
    assert words <= MAX_WORDS, f"README.md has {words} words (at most {MAX_WORDS})"


@pytest.mark.parametrize("heading", HEADINGS)
def test_the_readme_has_the_section(heading):
    """The package map, the read-first path and the fast test loop each have their heading."""
    lines = README.read_text(encoding="utf-8").splitlines()
    assert heading in lines, f"README.md has no line {heading!r}"


def test_the_quick_start_test_command_is_the_one_ci_runs():
    """The README's quick-start test command is, character for character, the one .ci/run runs."""
    ci = ci_test_command()
    quick_start = section(README.read_text(encoding="utf-8"), "## Quick start")
    commands = [c for c in bash_commands(quick_start) if "pytest" in c]
    assert commands == [ci], f"README's quick start: {commands}; .ci/run: {ci!r}"


def test_every_path_of_the_package_map_exists():
    """Each folder and file the README's package map names is in the repository."""
    paths = package_map_paths(README.read_text(encoding="utf-8"))
    assert len(paths) >= 19 * 2, paths
    missing = [p for p in paths if not (REPO / p).exists()]
    assert not missing, f"README.md's package map names missing paths: {missing}"


@pytest.mark.parametrize("doc", linked_docs(), ids=lambda p: p.relative_to(REPO).as_posix())
def test_every_relative_link_points_to_a_file(doc):
    """Every relative link and image of the page points to a file or folder that exists."""
    links = relative_links(doc.read_text(encoding="utf-8"))
    missing = [t for t in links if not (doc.parent / t).exists()]
    assert not missing, f"{doc.relative_to(REPO)} links to missing files: {missing}"


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("[d](docs/DESIGN.md), ![p](docs/viewer.png)", ["docs/DESIGN.md", "docs/viewer.png"]),
        ("[a](https://example.org/x.md) [b](#layers) [c](mailto:x@y.z)", []),
        ("[sec](DESIGN.md#2-layout)", ["DESIGN.md"]),
        ("```\n[not a link](missing.md)\n```\n[one](ok.md)", ["ok.md"]),
    ],
)
def test_relative_links_are_found(text, expected):
    """The link parser keeps relative targets and skips URLs, anchors and code blocks."""
    assert relative_links(text) == expected
