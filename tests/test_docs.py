"""The docs hold together: every "DESIGN n" names a section of docs/DESIGN.md, and no file
points outside the repository."""

from __future__ import annotations

import os
import re
import subprocess
from pathlib import Path

from tests.conftest import REPO

DESIGN = Path("docs") / "DESIGN.md"
CITING = (".py", ".md", ".lp", ".toml")
# folders that are not the repository's own files: anywhere, and at the top
SKIPPED_DIRS = {
    ".git", ".venv", "venv", "node_modules", "__pycache__", ".mypy_cache", ".ruff_cache",
    ".pytest_cache", ".hypothesis", ".tox",
}  # fmt: skip
SKIPPED_TOP = {"build", "dist", "env", "runs"}

# "DESIGN 6", "DESIGN §6", "DESIGN 6.2", "DESIGN 3 and 9", "DESIGN 3, 6"; the number may
# follow on the next line of a comment or docstring
_NUMBER = r"§?[ \t]*\d{1,2}(?:\.\d{1,2})?(?!\d|\.\d)"
_BREAK = r"[ \t]*(?:\n[ \t]*(?:#+|%+)?[ \t]*)?"
REFERENCE = re.compile(
    rf"\bDESIGN{_BREAK}(?P<first>{_NUMBER})(?P<more>(?:[ \t]*(?:,|and|&){_BREAK}{_NUMBER})*)"
)
SECTION = re.compile(r"^##[ \t]+(\d+)\.[ \t]", re.M)
SUBSECTION = re.compile(r"^###[ \t]+(\d+\.\d+)[ \t.]", re.M)
# a relative path that climbs (``../x``), to be resolved against its file's folder
CLIMBING = re.compile(r"(?<![\w.~/-])(?:\.\./)+[\w.-]+")
# folders a checkout may sit in beside unrelated files: an absolute path into them says nothing
SYSTEM_FOLDERS = {"/", "/tmp", "/var/tmp"}


def repository_files(root: Path) -> list[Path]:
    """The repository's files, relative to ``root``: tracked, and untracked ones git does not
    ignore (``git ls-files``); without git, every file. Either way none under
    :data:`SKIPPED_DIRS`, :data:`SKIPPED_TOP` or an ``.egg-info`` folder."""

    def skipped(rel: Path) -> bool:
        parts = rel.parts
        return (
            bool(set(parts[:-1]) & SKIPPED_DIRS)
            or (len(parts) > 1 and parts[0] in SKIPPED_TOP)
            or any(part.endswith(".egg-info") for part in parts[:-1])
        )

    try:
        done = subprocess.run(
            ["git", "ls-files", "-z", "--cached", "--others", "--exclude-standard"],
            cwd=root, capture_output=True, check=True, timeout=60,
        )  # fmt: skip
        listed = [Path(p) for p in done.stdout.decode("utf-8").split("\0") if p]
    except (OSError, subprocess.SubprocessError):
        listed = []
        for folder, dirs, files in os.walk(root):
            listed += [(Path(folder) / f).relative_to(root) for f in files]
            dirs[:] = [d for d in dirs if not skipped(Path(folder, d, "x").relative_to(root))]
    return sorted({p for p in listed if not skipped(p) and (root / p).is_file()})


def text_of(path: Path) -> str | None:
    """The file's text, or None for a binary file."""
    data = path.read_bytes()
    if b"\0" in data[:8192]:
        return None
    return data.decode("utf-8", errors="replace")


def _is_this_file(path: Path) -> bool:
    """This file: its examples cite missing sections and name the patterns it looks for."""
    return path.resolve() == Path(__file__).resolve()


def design_headings(text: str) -> set[str]:
    """The section numbers (``"6"``) and subsection numbers (``"6.2"``) of the design page."""
    return set(SECTION.findall(text)) | set(SUBSECTION.findall(text))


def design_references(text: str) -> list[tuple[int, str]]:
    """``(line, number)`` of every section a text cites as "DESIGN n" or "DESIGN n.m"."""
    out = []
    for m in REFERENCE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        numbers = re.findall(r"\d{1,2}(?:\.\d{1,2})?", m.group("first") + m.group("more"))
        out += [(line, n) for n in numbers]
    return out


def dangling_references(root: Path) -> list[str]:
    """``file:line: DESIGN n`` for every citation of a section the design page lacks."""
    headings = design_headings((root / DESIGN).read_text(encoding="utf-8"))
    bad = []
    for rel in repository_files(root):
        if rel.suffix not in CITING or _is_this_file(root / rel):
            continue
        text = text_of(root / rel)
        for line, number in design_references(text or ""):
            if number not in headings:
                bad.append(f"{rel}:{line}: DESIGN {number}")
    return bad


def pointers_out(root: Path, rel: Path, text: str) -> list[tuple[int, str]]:
    """``(line, text)`` of each pointer in ``text`` (the file ``rel`` of the repository at
    ``root``) to a place outside the repository: a relative path that climbs out of it from
    the file's folder, or an absolute path into the folder that holds the checkout (where that
    folder is not a system one, such as the temporary folder)."""
    found = []
    top = root.resolve()
    for m in CLIMBING.finditer(text):
        target = Path(os.path.normpath(top / rel.parent / m.group(0)))
        if target != top and top not in target.parents:
            found.append((m.start(), m.group(0)))
    holder = str(top.parent)
    if holder not in SYSTEM_FOLDERS:
        for m in re.finditer(re.escape(holder + os.sep) + r"[\w./-]*", text):
            found.append((m.start(), m.group(0)))
    return [(text.count("\n", 0, at) + 1, what) for at, what in sorted(found)]


def outside_pointers(root: Path) -> list[str]:
    """``file:line: text`` of the first pointer outside the repository in each text file
    (with how many more it holds)."""
    bad = []
    for rel in repository_files(root):
        if _is_this_file(root / rel):
            continue
        found = pointers_out(root, rel, text_of(root / rel) or "")
        if found:
            more = f" (and {len(found) - 1} more)" if len(found) > 1 else ""
            bad.append(f"{rel}:{found[0][0]}: {found[0][1]}{more}")
    return bad


def test_every_design_reference_names_a_section():
    """Every "DESIGN n" (or "n.m", "§n") in code and docs names a heading of docs/DESIGN.md."""
    bad = dangling_references(REPO)
    assert not bad, "references to sections docs/DESIGN.md lacks:\n" + "\n".join(bad)


def test_no_file_points_outside_the_repository():
    """No file refers to a path outside the repository: no relative path climbs out of it, and
    no absolute path leads into the folder that holds it."""
    bad = outside_pointers(REPO)
    assert not bad, "pointers outside the repository:\n" + "\n".join(bad)


def test_the_design_keeps_its_numbered_sections():
    """Sections 1 to 10 exist, each once, in order: the code cites them by number."""
    numbers = SECTION.findall((REPO / DESIGN).read_text(encoding="utf-8"))
    assert numbers[:10] == [str(n) for n in range(1, 11)]
    assert len(numbers) == len(set(numbers))


def test_references_are_read_in_every_written_form():
    """The forms the code uses are all read, a number on the next comment line included."""
    text = (
        "DESIGN 6 and DESIGN §7.\n"
        "(DESIGN 3 and 9) (DESIGN 3, 6): x\n"
        "see DESIGN 6.2 here\n"
        "# defaults DESIGN\n"
        "# 5's\n"
        "DESIGN 10; DESIGN's heuristic, DESIGN.md\n"
    )
    numbers = [n for _, n in design_references(text)]
    assert numbers == ["6", "7", "3", "9", "3", "6", "6.2", "5", "10"]
    assert design_references(text)[-1] == (6, "10")


def test_a_missing_section_and_an_outside_pointer_are_caught(tmp_path: Path):
    """A citation of a section the page lacks, and a pointer outside, are both reported."""
    (tmp_path / "docs").mkdir()
    (tmp_path / DESIGN).write_text("## 1. What\n\n### 1.1 Part\n\n## 2. Layout\n")
    (tmp_path / "a.py").write_text('"""DESIGN 1, DESIGN 1.1 and DESIGN 2."""\n# DESIGN 3\n')
    up = "../" * 2
    beside = f"{tmp_path.parent}/notes.md"  # a file beside the checkout, by absolute path
    (tmp_path / "b.md").write_text(f"See DESIGN 2.4.\n\nAs in {up}notes and {beside}.\n")
    # climbing within the repository is no pointer out
    (tmp_path / "docs" / "c.md").write_text("[the a](../a.py)\n")
    assert dangling_references(tmp_path) == ["a.py:2: DESIGN 3", "b.md:1: DESIGN 2.4"]
    assert outside_pointers(tmp_path) == [f"b.md:3: {up}notes (and 1 more)"]
