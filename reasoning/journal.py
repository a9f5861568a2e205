"""The KB's SQLite journal (DESIGN 5, Persistence): every told fact with its provenance.

One row a told fact: the atom in clingo's syntax, its step, who said it (``source``), how sure
(``confidence``), when it was added, and when and why it was retracted (a conflict lost, or an
explicit retraction). Conflicts get a row of their own naming the facts kept and retracted.
Each KB change is one transaction (``with journal.transaction():``), committed before the KB
moves on; the database runs in WAL mode with ``synchronous=FULL``, so a process killed at any
moment (SIGKILL included) leaves every committed fact in the file and a file that passes
``PRAGMA integrity_check``. :meth:`active` gives the facts a reopened KB tells again.

A KB that opens a journal notes where it stood (:class:`JournalStart`: its last rows, the
journal's clock, a digest of the rows), so :func:`copy_at_start` can cut a copy back to that
state later, and refuse when the file no longer holds it.

:class:`KBJournal` is a knowledge base's side of it: which row holds each told report, the
replay on opening, and the writes of one KB change in one transaction.
"""

from __future__ import annotations

import hashlib
import json
import shutil
import sqlite3
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path

import clingo

from asppomdp.errors import KBError
from reasoning.conflicts import Conflict, ToldFact
from reasoning.facts import parse_atom

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (
    key TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS facts (
    id INTEGER PRIMARY KEY,
    atom TEXT NOT NULL,
    step INTEGER NOT NULL,
    source TEXT NOT NULL,
    confidence REAL NOT NULL CHECK (confidence >= 0.0 AND confidence <= 1.0),
    added_at TEXT NOT NULL,
    retracted_at TEXT,
    retract_reason TEXT
);
CREATE INDEX IF NOT EXISTS facts_active ON facts (retracted_at, id);
CREATE TABLE IF NOT EXISTS conflicts (
    id INTEGER PRIMARY KEY,
    step INTEGER NOT NULL,
    kept TEXT NOT NULL,
    retracted_id INTEGER NOT NULL REFERENCES facts (id),
    reason TEXT NOT NULL,
    recorded_at TEXT NOT NULL
);
"""


def utc_now() -> str:
    """The current time as an ISO 8601 UTC string (microseconds), as stored in the journal."""
    return datetime.now(timezone.utc).isoformat(timespec="microseconds")


@dataclass(frozen=True)
class JournalRow:
    id: int
    atom: str
    step: int
    source: str
    confidence: float
    added_at: str
    retracted_at: str | None
    retract_reason: str | None


@dataclass(frozen=True)
class ConflictRow:
    id: int
    step: int
    kept: tuple[int, ...]  # journal ids of the facts kept
    retracted_id: int
    reason: str
    recorded_at: str


class Journal:
    """An open journal file. Writes happen only inside :meth:`transaction`."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        try:
            self._conn = sqlite3.connect(str(self.path), isolation_level=None)
            self._conn.execute("PRAGMA journal_mode=WAL")
            self._conn.execute("PRAGMA synchronous=FULL")
            self._conn.execute("PRAGMA foreign_keys=ON")
            # executescript() would commit on its own; run the statements inside one transaction
            with self.transaction():
                self._create_schema()
        except sqlite3.DatabaseError as exc:
            raise KBError(f"KB journal {self.path}: not a usable SQLite database ({exc})") from exc
        version = self._conn.execute("SELECT value FROM meta WHERE key = 'schema'").fetchone()
        if version is None or int(version[0]) != SCHEMA_VERSION:
            raise KBError(f"KB journal {self.path}: unknown schema version {version!r}")
        self._in_transaction = False

    def _create_schema(self) -> None:
        for statement in _SCHEMA.split(";"):
            if statement.strip():
                self._conn.execute(statement)
        self._conn.execute(
            "INSERT OR IGNORE INTO meta (key, value) VALUES ('schema', ?)", (str(SCHEMA_VERSION),)
        )

    @contextmanager
    def transaction(self) -> Iterator[None]:
        """One atomic, durable change: committed on exit, rolled back on an exception."""
        self._conn.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self._conn.execute("ROLLBACK")
            raise
        self._conn.execute("COMMIT")

    def add(self, atom: str, step: int, source: str, confidence: float, added_at: str) -> int:
        """Insert a told fact; returns its journal id."""
        cur = self._conn.execute(
            "INSERT INTO facts (atom, step, source, confidence, added_at) VALUES (?, ?, ?, ?, ?)",
            (atom, step, source, confidence, added_at),
        )
        assert cur.lastrowid is not None
        return cur.lastrowid

    def retract(self, fact_id: int, reason: str, at: str) -> None:
        self._conn.execute(
            "UPDATE facts SET retracted_at = ?, retract_reason = ? "
            "WHERE id = ? AND retracted_at IS NULL",
            (at, reason, fact_id),
        )

    def add_conflict(
        self, step: int, kept: tuple[int, ...], retracted_id: int, reason: str, at: str
    ) -> int:
        cur = self._conn.execute(
            "INSERT INTO conflicts (step, kept, retracted_id, reason, recorded_at) "
            "VALUES (?, ?, ?, ?, ?)",
            (step, json.dumps(list(kept)), retracted_id, reason, at),
        )
        assert cur.lastrowid is not None
        return cur.lastrowid

    def rows(self) -> list[JournalRow]:
        """Every fact ever told, oldest first."""
        cur = self._conn.execute(
            "SELECT id, atom, step, source, confidence, added_at, retracted_at, retract_reason "
            "FROM facts ORDER BY id"
        )
        return [JournalRow(*r) for r in cur.fetchall()]

    def active(self) -> list[JournalRow]:
        """The facts not retracted, oldest first: what a reopened KB tells again."""
        return [r for r in self.rows() if r.retracted_at is None]

    def conflicts(self) -> list[ConflictRow]:
        cur = self._conn.execute(
            "SELECT id, step, kept, retracted_id, reason, recorded_at FROM conflicts ORDER BY id"
        )
        return [ConflictRow(i, s, tuple(json.loads(k)), r, why, at) for i, s, k, r, why, at in cur]

    def integrity_check(self) -> str:
        """SQLite's ``PRAGMA integrity_check``: ``"ok"`` for a sound file."""
        return "; ".join(str(r[0]) for r in self._conn.execute("PRAGMA integrity_check"))

    def close(self) -> None:
        self._conn.close()

    def __enter__(self) -> Journal:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def integrity_check(path: str | Path) -> str:
    """``PRAGMA integrity_check`` of the journal file at ``path`` (opened read-only)."""
    conn = sqlite3.connect(f"file:{Path(path)}?mode=ro", uri=True)
    try:
        return "; ".join(str(r[0]) for r in conn.execute("PRAGMA integrity_check"))
    finally:
        conn.close()


@dataclass(frozen=True)
class JournalStart:
    """Where a journal stood when a KB opened it: its last fact and conflict rows, the time it
    was opened (a retraction from then on is that KB's), and the sha256 of every row up to
    there as it was. Rows are only added and retracted afterwards, so this is enough to cut
    a copy of the file back to that state (:func:`copy_at_start`)."""

    facts: int  # the last fact row's id (0: none)
    conflicts: int  # the last conflict row's id (0: none)
    opened_at: str  # utc_now() when opened, before the KB wrote anything
    sha256: str

    @staticmethod
    def of(facts: Sequence[JournalRow], conflicts: Sequence[ConflictRow], at: str) -> JournalStart:
        return JournalStart(
            facts[-1].id if facts else 0,
            conflicts[-1].id if conflicts else 0,
            at,
            _rows_digest(facts, conflicts),
        )

    def document(self) -> dict[str, object]:
        """The outcome document's record of it (``kb_journal``, DESIGN 11), ``file`` aside."""
        return {
            "facts": self.facts,
            "conflicts": self.conflicts,
            "opened_at": self.opened_at,
            "sha256": self.sha256,
        }


def _rows_digest(facts: Sequence[JournalRow], conflicts: Sequence[ConflictRow]) -> str:
    """The sha256 of the rows' fields, as one JSON document (fact rows, then conflict rows)."""
    doc = [[list(vars(r).values()) for r in facts], [list(vars(r).values()) for r in conflicts]]
    return hashlib.sha256(json.dumps(doc).encode()).hexdigest()


def copy_at_start(path: str | Path, start: JournalStart, copy: str | Path) -> None:
    """Write to ``copy`` the journal at ``path`` as it stood at ``start``: the rows added since
    taken out, the retractions made since undone. The file at ``path`` is only read (its bytes,
    and its write-ahead log if there is one, are copied). KBError naming ``path`` when it
    cannot be cut back: missing, not a journal, rows before the start removed or changed."""
    src, dst = Path(path), Path(copy)
    if not src.is_file():
        raise KBError(f"KB journal {src}: no such file (the run started from it)")
    try:
        shutil.copyfile(src, dst)
        wal = src.with_name(src.name + "-wal")
        if wal.is_file():  # committed transactions not yet in the main file
            shutil.copyfile(wal, dst.with_name(dst.name + "-wal"))
    except OSError as exc:
        raise KBError(f"KB journal {src}: cannot be copied ({exc.strerror})") from None
    try:
        journal = Journal(dst)
    except KBError as exc:
        raise KBError(str(exc).replace(str(dst), str(src))) from None
    try:
        conn = journal._conn
        with journal.transaction():
            conn.execute("DELETE FROM conflicts WHERE id > ?", (start.conflicts,))
            conn.execute("DELETE FROM facts WHERE id > ?", (start.facts,))
            conn.execute(
                "UPDATE facts SET retracted_at = NULL, retract_reason = NULL "
                "WHERE retracted_at >= ?",
                (start.opened_at,),
            )
        facts, conflicts = journal.rows(), journal.conflicts()
    except sqlite3.DatabaseError as exc:
        raise KBError(f"KB journal {src}: not a usable SQLite database ({exc})") from None
    finally:
        journal.close()
    last = facts[-1].id if facts else 0
    if last < start.facts or len(facts) < start.facts:
        raise KBError(
            f"KB journal {src}: holds {len(facts)} of the {start.facts} facts it held when the "
            "run started (rows were removed): it cannot be cut back to the run's start"
        )
    if _rows_digest(facts, conflicts) != start.sha256:
        raise KBError(
            f"KB journal {src}: its rows up to fact {start.facts} are not those the run "
            "started from (the file was replaced or edited): it cannot be cut back to the "
            "run's start"
        )


@dataclass(frozen=True)
class Replayed:
    """A fact in force in a journal, read back to be told again."""

    atom: clingo.Symbol
    source: str
    confidence: float
    added_at: str
    row_id: int


class KBJournal:
    """A KB's journal: the row of each told report (by :attr:`ToldFact.seq`), the facts to tell
    again on opening, and each KB change written as one transaction."""

    def __init__(self, path: str | Path) -> None:
        self.journal = Journal(path)
        self._rows: dict[int, int] = {}  # ToldFact.seq -> journal row id
        opened_at = utc_now()
        self._at_open = self.journal.rows()
        self.start = JournalStart.of(self._at_open, self.journal.conflicts(), opened_at)

    def replay(self) -> list[Replayed]:
        """The facts in force when it was opened, oldest first, their atoms parsed (a bad row
        names its id)."""
        out = []
        for row in (r for r in self._at_open if r.retracted_at is None):
            try:
                atom = parse_atom(row.atom)
            except KBError as exc:
                raise KBError(f"KB journal {self.journal.path}: row {row.id}: {exc}") from exc
            out.append(Replayed(atom, row.source, row.confidence, row.added_at, row.id))
        return out

    def bind(self, fact: ToldFact, row_id: int) -> None:
        """``fact`` is the report the journal holds in row ``row_id`` (a replayed fact)."""
        self._rows[fact.seq] = row_id

    def record(
        self,
        added: Sequence[ToldFact],
        lost: Sequence[tuple[Sequence[ToldFact], str]],
        conflicts: Sequence[Conflict],
    ) -> None:
        """One transaction: the new reports, the retractions of the reports that lost (with
        their reasons) and the conflicts' records."""
        if not added and not lost and not conflicts:
            return
        now = utc_now()
        ids, journal = self._rows, self.journal
        with journal.transaction():
            for f in added:
                ids[f.seq] = journal.add(f.text, f.step, f.source, f.confidence, f.added_at)
            for reports, reason in lost:
                for f in reports:
                    journal.retract(ids[f.seq], reason, now)
            for c in conflicts:
                kept = tuple(ids[k.seq] for k in c.kept)
                journal.add_conflict(c.step, kept, ids[c.retracted.seq], c.reason, now)

    def retract(self, reports: Sequence[ToldFact], reason: str) -> None:
        """One transaction: ``reports`` (one atom's) retracted for ``reason``."""
        self.record((), [(reports, reason)], ())

    def close(self) -> None:
        self.journal.close()
