"""``asppomdp kb``: the answer set as JSON, told atoms, refused program text, the journal."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from bt.cli.main import main

RULES = Path(__file__).parents[2] / "reasoning" / "data" / "climbstairs.lp"

SCENARIO = """
[scenario]
name = "two-rooms"
seed = 3

[map]
grid = '''
.......
.##+##.
.#aaa#.
.#####.
.#bbb#.
.##+##.
.......
'''
rooms = { a = "lab", b = "office" }

[classes]
electronics = ["printer", "scanner"]

[[objects]]
name = "printer1"
class = "printer"
room = "lab"

[[objects]]
name = "scanner1"
class = "scanner"
room = "office"

[knowledge]
known = ["printer1"]
facts = ["-holds(accessible(office),1)"]
rules = ["climbstairs.lp"]

[robot]
start = [0, 0]

[[targets]]
object = "scanner1"
"""


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    shutil.copy(RULES, tmp_path / "climbstairs.lp")
    path = tmp_path / "two.toml"
    path.write_text(SCENARIO)
    return path


def run_json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_kb_prints_the_answer_set(scenario: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Without told atoms: the known object, the scenario's facts and the rule file's atoms."""
    doc = run_json(["kb", str(scenario), "--json"], capsys)
    atoms = set(doc["atoms"])
    assert doc["atoms"] == sorted(doc["atoms"])
    assert {
        "holds(in(printer1,lab),1)",
        "-holds(in(printer1,office),1)",
        "-holds(accessible(office),1)",
        "holds(exists(electronics,lab),1)",
        "is(scanner1,scanner)",
        "-clmbstair(peoplebot)",
    } <= atoms
    assert not any("scanner1,lab" in a or "scanner1,office" in a for a in atoms)
    assert doc["conflicts"] == []


def test_kb_tell_revises_the_answer_set(scenario: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The paper's example through the CLI: with the new fact printer1 leaves the lab at step 2."""
    doc = run_json(
        ["kb", str(scenario), "--tell", "holds(in(printer1,office),2)", "--json"], capsys
    )
    atoms = set(doc["atoms"])
    assert "-holds(in(printer1,lab),2)" in atoms
    assert "holds(exists(printer,office),2)" in atoms
    assert "holds(in(printer1,lab),2)" not in atoms
    without = set(run_json(["kb", str(scenario), "--step", "2", "--json"], capsys)["atoms"])
    assert {"holds(in(printer1,lab),2)", "holds(exists(printer,lab),2)"} <= without


def test_kb_conflict_is_reported(scenario: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Two rooms for one object at one step: one conflict, resolved, exit status 0."""
    doc = run_json(
        [
            "kb",
            str(scenario),
            "--tell",
            "holds(in(scanner1,lab),3)",
            "--tell",
            "holds(in(scanner1,office),3)",
            "--json",
        ],
        capsys,
    )
    (c,) = doc["conflicts"]
    assert c["retracted"]["atom"] == "holds(in(scanner1,lab),3)"
    assert [k["atom"] for k in c["kept"]] == ["holds(in(scanner1,office),3)"]
    assert "holds(in(scanner1,office),3)" in doc["atoms"]


@pytest.mark.parametrize(
    "atom", ["holds(in(a,b),1). x :- not x", "holds(in(Printer 1,lab),1)", "holds(in(lab),1)"]
)
def test_kb_refuses_program_text(
    scenario: Path, atom: str, capsys: pytest.CaptureFixture[str]
) -> None:
    """A told atom that is not one atom of the allowed shapes: exit 2, message naming it."""
    assert main(["kb", str(scenario), "--tell", atom, "--json"]) == 2
    captured = capsys.readouterr()
    assert captured.out == ""
    assert atom in captured.err and "asppomdp: error:" in captured.err


def test_kb_refused_atom_writes_no_journal(
    scenario: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A refused atom is an error before the journal file is created."""
    journal = tmp_path / "kb.sqlite"
    assert main(["kb", str(scenario), "--kb", str(journal), "--tell", "x :- y"]) == 2
    assert not journal.exists()


def test_kb_journal_carries_facts_over(
    scenario: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A fact told with --kb FILE is in the next run's answer set without being told again."""
    journal = str(tmp_path / "kb.sqlite")
    assert main(["kb", str(scenario), "--kb", journal, "--tell", "holds(in(scanner1,lab),4)"]) == 0
    assert "holds(in(scanner1,lab),4)" in capsys.readouterr().out.splitlines()
    doc = run_json(["kb", str(scenario), "--kb", journal, "--json"], capsys)
    assert "holds(in(scanner1,lab),4)" in doc["atoms"]


def test_kb_subprocess_refuses_program_text(scenario: Path) -> None:
    """The real command line: program text in --tell exits 2 with one error line, no traceback."""
    proc = subprocess.run(
        [sys.executable, "-m", "asppomdp", "kb", str(scenario), "--tell",
         "holds(in(a,b),1). x :- not x", "--json"],
        capture_output=True,
        text=True,
        timeout=60,
    )  # fmt: skip
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert "holds(in(a,b),1). x :- not x" in proc.stderr
    assert "Traceback" not in proc.stderr
