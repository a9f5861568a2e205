"""``explain`` of runs that started from a KB journal (``run --kb FILE``): each is re-run from a
copy of the journal cut back to where it stood at the run's start, the journal itself only
read; a journal that cannot be cut back exits 2 naming it."""

from __future__ import annotations

import json
import shutil
import sqlite3
from pathlib import Path

import pytest

from bt.cli.main import main


def _run(out: Path, seed: int, journal: Path) -> dict:
    argv = ["run", "office", "--sim", "grid", "--seed", str(seed), "--kb", str(journal)]
    assert main([*argv, "--out", str(out)]) == 0
    return json.loads((out / "outcome.json").read_text())


@pytest.fixture(scope="module")
def journaled(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Two missions on one journal: the second starts from what the first told it (and
    retracts some of it), and both wrote to it after they started."""
    tmp = tmp_path_factory.mktemp("journal")
    first = _run(tmp / "run1", 4, tmp / "kb.sqlite")
    second = _run(tmp / "run2", 5, tmp / "kb.sqlite")
    assert first["kb_journal"]["facts"] == 0
    assert second["kb_journal"]["facts"] > 0
    with sqlite3.connect(tmp / "kb.sqlite") as conn:
        (last,) = conn.execute("SELECT max(id) FROM facts").fetchone()
        (retracted,) = conn.execute(
            "SELECT count(*) FROM facts WHERE id <= ? AND retracted_at >= ?",
            (second["kb_journal"]["facts"], second["kb_journal"]["opened_at"]),
        ).fetchone()
    conn.close()
    assert last > second["kb_journal"]["facts"]  # the second run told the journal more
    assert retracted > 0  # and retracted facts the first had told
    return tmp


def _explain(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    capsys.readouterr()
    assert main(["explain", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def _files(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in folder.iterdir() if p.is_file()}


@pytest.mark.parametrize("run", ["run1", "run2"])
def test_a_run_from_a_journal_is_explained_as_it_ran(journaled, run, capsys):
    """The re-run reproduces the outcome (``rerun`` checks it), and every explained decision
    is the action the trace recorded at its tick, from the prior the trace recorded."""
    folder = journaled / run
    doc = _explain([str(folder)], capsys)
    outcome = json.loads((folder / "outcome.json").read_text())
    ticks = [json.loads(line) for line in (folder / "trace.jsonl").read_text().splitlines()]
    changed = {t["tick"]: t["changed"] for t in ticks if t.get("kind") == "tick"}
    traced = [(n, c["action"]) for n, c in changed.items() if "action" in c]
    assert doc["run"]["outcome"] == outcome["outcome"]
    assert len(doc["actions"]) == outcome["decisions"] == len(traced)
    for a, (tick, action) in zip(doc["actions"], traced):
        assert a["tick"] == tick
        chosen = a["chosen"]
        assert [chosen["index"], chosen["viewpoint"], chosen["look_at"]] == [
            action["index"],
            action["from"],
            action["look_at"],
        ]
    prior, traced_prior = doc["prior"], changed[doc["prior"]["tick"]]
    assert prior["kb_step"] == traced_prior["kb_step"]
    weights = dict(zip(traced_prior["prior"]["rooms"], traced_prior["prior"]["p_exists_room"]))
    assert {r["room"]: round(r["weight"], 6) for r in prior["rooms"]} == weights


def test_the_users_journal_is_only_read(journaled, capsys):
    """Explaining both runs leaves the journal's folder as it was, byte for byte: no row cut,
    added or retracted, no write-ahead log left beside it."""
    before = _files(journaled)
    for run in ("run1", "run2"):
        _explain([str(journaled / run), "--why", "ending"], capsys)
    assert _files(journaled) == before


def _remove(path: Path) -> None:
    with sqlite3.connect(path) as conn:
        conn.execute("DELETE FROM facts WHERE id = 2")
    conn.close()


def _edit(path: Path) -> None:
    with sqlite3.connect(path) as conn:
        conn.execute("UPDATE facts SET source = 'human' WHERE id = 1")
    conn.close()


def _replace(path: Path) -> None:
    path.unlink()
    _run(path.parent / "other", 6, path)


def _garble(path: Path) -> None:
    path.write_bytes(b"not a database" * 100)


ALTERED = {
    "removed": (_remove, "rows were removed"),
    "edited": (_edit, "replaced or edited"),
    "replaced": (_replace, "cannot be cut back to the run's start"),
    "garbled": (_garble, "not a usable SQLite database"),
    "missing": (Path.unlink, "no such file"),
}


@pytest.mark.parametrize("how", list(ALTERED))
def test_a_journal_that_cannot_be_cut_back_exits_2(journaled, tmp_path, capsys, how):
    """The journal, named with ``--kb``, altered after the run where cutting it back cannot
    undo: exit 2 naming the file and why; the altered file is left as it is."""
    alter, reason = ALTERED[how]
    journal = tmp_path / "kb.sqlite"
    shutil.copyfile(journaled / "kb.sqlite", journal)
    alter(journal)
    before = _files(tmp_path)
    capsys.readouterr()
    assert main(["explain", str(journaled / "run2"), "--kb", str(journal)]) == 2
    err = capsys.readouterr().err
    assert f"KB journal {journal}" in err and reason in err and "Traceback" not in err
    assert _files(tmp_path) == before


def test_kb_for_a_run_without_a_journal_exits_2(journaled, tmp_path, capsys):
    assert main(["run", "office", "--sim", "grid", "--seed", "4", "--out", str(tmp_path)]) == 0
    capsys.readouterr()
    assert main(["explain", str(tmp_path), "--kb", str(journaled / "kb.sqlite")]) == 2
    assert "the run did not start from a KB journal" in capsys.readouterr().err


def test_a_journal_run_without_its_start_recorded_exits_2(journaled, tmp_path, capsys):
    """An outcome that names a --kb journal but not where it stood: exit 2, nothing re-run."""
    copy = tmp_path / "run"
    shutil.copytree(journaled / "run2", copy)
    doc = json.loads((copy / "outcome.json").read_text())
    del doc["kb_journal"]
    (copy / "outcome.json").write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["explain", str(copy)]) == 2
    err = capsys.readouterr().err
    assert "kb_journal does not record where it stood" in err and "Traceback" not in err
