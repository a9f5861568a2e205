"""The SQLite journal: provenance, retractions, conflicts, reopening, and surviving SIGKILL."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from asppomdp.errors import KBError
from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.journal import Journal, integrity_check
from reasoning.kb import KnowledgeBase

ROOMS = ("lab", "office", "kitchen")
HIERARCHY = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})
OBJECTS = {f"printer{i}": "printer" for i in range(1, 21)} | {"scanner1": "scanner"}


def open_kb(path: Path) -> KnowledgeBase:
    return KnowledgeBase.open(path, ROOMS, OBJECTS, HIERARCHY)


def test_told_facts_are_journaled_with_provenance(tmp_path: Path) -> None:
    """Each told fact is a row with its atom, step, source, confidence and time added."""
    kb = open_kb(tmp_path / "kb.sqlite")
    kb.tell(holds_in("printer1", "lab", 1), source="initial")
    kb.tell(holds_exists("scanner", "kitchen", 3, negated=True), source="sensor", confidence=0.8)
    rows = kb.journal.rows()  # type: ignore[union-attr]
    assert [(r.atom, r.step, r.source, r.confidence) for r in rows] == [
        ("holds(in(printer1,lab),1)", 1, "initial", 1.0),
        ("-holds(exists(scanner,kitchen),3)", 3, "sensor", 0.8),
    ]
    assert all(r.added_at.endswith("+00:00") and r.retracted_at is None for r in rows)
    kb.close()


def test_reopened_kb_knows_what_was_told(tmp_path: Path) -> None:
    """Reopening the journal tells every fact not retracted again; retracted ones stay out."""
    path = tmp_path / "kb.sqlite"
    kb = open_kb(path)
    kb.tell(holds_in("printer1", "lab", 1))
    kb.tell(holds_in("printer2", "office", 2))
    kb.tell(holds_accessible("kitchen", 3, negated=True), source="sensor")
    kb.retract(holds_in("printer2", "office", 2), reason="misread label")
    before = kb.answer_set()
    kb.close()
    again = open_kb(path)
    assert again.answer_set() == before
    assert again.revisions == 0
    assert [f.text for f in again.facts] == [
        "holds(in(printer1,lab),1)",
        "-holds(accessible(kitchen),3)",
    ]
    retracted = [r for r in again.journal.rows() if r.retracted_at]  # type: ignore[union-attr]
    assert [(r.atom, r.retract_reason) for r in retracted] == [
        ("holds(in(printer2,office),2)", "misread label")
    ]
    again.close()


def test_conflicts_are_journaled(tmp_path: Path) -> None:
    """A conflict retracts the loser's row, with the reason, and adds a conflict row."""
    path = tmp_path / "kb.sqlite"
    kb = open_kb(path)
    kb.tell(holds_in("printer1", "kitchen", 3), source="human", confidence=0.6)
    (c,) = kb.tell(holds_in("printer1", "lab", 3), source="sensor", confidence=0.9)
    kb.close()
    with Journal(path) as journal:
        rows = {r.atom: r for r in journal.rows()}
        (conflict,) = journal.conflicts()
    lost = rows["holds(in(printer1,kitchen),3)"]
    assert lost.retracted_at is not None and lost.retract_reason == c.reason
    assert conflict.retracted_id == lost.id
    assert conflict.kept == (rows["holds(in(printer1,lab),3)"].id,)
    assert conflict.step == 3
    assert open_kb(path).known_locations(3) == {"printer1": "lab"}


def test_from_facts_with_a_journal_does_not_repeat_initial_facts(tmp_path: Path) -> None:
    """A second mission from the same journal does not journal its initial facts again."""
    path = tmp_path / "kb.sqlite"
    for _ in range(2):
        kb = KnowledgeBase.from_facts(
            ROOMS, OBJECTS, HIERARCHY, {"printer1": "lab"}, journal_path=path
        )
        kb.close()
    with Journal(path) as journal:
        assert [r.atom for r in journal.rows()] == ["holds(in(printer1,lab),1)"]


def test_not_a_database_is_a_kb_error(tmp_path: Path) -> None:
    """A file that is not an SQLite journal is refused with a KBError naming it."""
    bad = tmp_path / "kb.sqlite"
    bad.write_bytes(b"this is not sqlite, just text" * 100)
    with pytest.raises(KBError, match=r"kb\.sqlite"):
        open_kb(bad)


def test_tampered_atom_in_journal_is_refused(tmp_path: Path) -> None:
    """A journal row whose atom is program text is refused on reopening, not run."""
    path = tmp_path / "kb.sqlite"
    open_kb(path).close()
    conn = sqlite3.connect(path)
    conn.execute(
        "INSERT INTO facts (atom, step, source, confidence, added_at) "
        "VALUES ('holds(in(printer1,lab),1). x :- not x', 1, 'evil', 1.0, 'now')"
    )
    conn.commit()
    conn.close()
    with pytest.raises(KBError, match="row 1"):
        open_kb(path)


WRITER = textwrap.dedent(
    """
    import sys
    from reasoning.facts import holds_in
    from reasoning.hierarchy import ClassHierarchy
    from reasoning.kb import KnowledgeBase

    rooms = ("lab", "office", "kitchen")
    h = ClassHierarchy.from_mapping({"electronics": ["printer", "scanner"]})
    objects = {f"printer{i}": "printer" for i in range(1, 21)} | {"scanner1": "scanner"}
    kb = KnowledgeBase.open(sys.argv[1], rooms, objects, h)
    i = 0
    while True:
        obj = f"printer{i % 20 + 1}"
        kb.tell(holds_in(obj, rooms[i % 3], i + 1), source="sensor", confidence=0.9)
        print(i, flush=True)  # after the tell returned: its transaction is committed
        i += 1
    """
)


def test_sigkill_loses_nothing_committed(tmp_path: Path) -> None:
    """Kill a process telling facts with SIGKILL: the reopened KB has every committed fact and
    the file passes SQLite's integrity check."""
    path = tmp_path / "kb.sqlite"
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).parents[2]))
    proc = subprocess.Popen(
        [sys.executable, "-c", WRITER, str(path)], stdout=subprocess.PIPE, text=True, env=env
    )
    assert proc.stdout is not None
    reported = -1
    for line in proc.stdout:
        reported = int(line)
        if reported >= 25:
            break
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    assert reported >= 25
    assert integrity_check(path) == "ok"
    kb = open_kb(path)
    rows = kb.journal.rows()  # type: ignore[union-attr]
    assert len(rows) > reported  # every fact reported committed, maybe one more
    rooms = ("lab", "office", "kitchen")
    expected = [f"holds(in(printer{i % 20 + 1},{rooms[i % 3]}),{i + 1})" for i in range(len(rows))]
    assert [r.atom for r in rows] == expected
    told = {f.text for f in kb.facts}
    assert set(expected) <= told
    assert kb.journal.integrity_check() == "ok"  # type: ignore[union-attr]
    kb.close()
