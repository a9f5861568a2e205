"""``asppomdp view`` on what is not a run's trace: exit 2 naming the file and what is wrong,
no traceback, and every file left as it was (no page written)."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bt.cli.main import main
from tests.conftest import files_of


@pytest.fixture(scope="module")
def run_dir(tmp_path_factory) -> Path:
    """A real run's folder (the apartment on the grid)."""
    out = tmp_path_factory.mktemp("run") / "good"
    assert main(["run", "apartment", "--sim", "grid", "--out", str(out), "--json"]) == 0
    return out


def _lines(run_dir: Path) -> list[dict]:
    return [json.loads(x) for x in (run_dir / "trace.jsonl").read_text().splitlines()]


def _write(folder: Path, records: list) -> None:
    (folder / "trace.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))


def _tick(records, **change):
    first = {**records[1], **change}
    return [records[0], {k: v for k, v in first.items() if v is not None}, *records[2:]]


def _tree(records, **change):
    return [{**records[0], **change}, *records[1:]]


def _plan(records, **change):
    world = records[0]["world"]
    return [{**records[0], "world": {**world, "plan": {**world["plan"], **change}}}, *records[1:]]


CASES = {
    "binary junk": (lambda d, r: (d / "trace.jsonl").write_bytes(b"\x89PNG\r\n\x1a\n\xff\x00"),
                    "trace.jsonl: not a trace (not UTF-8 text)"),
    "truncated JSON": (lambda d, r: (d / "trace.jsonl").write_text(json.dumps(r[0])[:200]),
                       "trace.jsonl: line 1: not JSON"),
    "a list, not a record": (lambda d, r: _write(d, [[1, 2]]), "line 1: not a trace record"),
    "no tree record": (lambda d, r: _write(d, r[1:]), "no tree record: not an asppomdp trace"),
    "nodes of the wrong type": (lambda d, r: _write(d, _tree(r, nodes=5)),
                                "the tree record: 'nodes' is not a list of nodes"),
    "a node without an id": (lambda d, r: _write(d, _tree(r, nodes=[{"name": "x"}])),
                             "the tree record's node 0: needs an int 'id', 'name' and 'depth'"),
    "tick not a number": (lambda d, r: _write(d, _tick(r, tick="x")),
                          "tick record 1: 'tick' is not a whole number"),
    "tick without changes": (lambda d, r: _write(d, _tick(r, changed=None)),
                             "tick record 1: 'changed' is not an object of blackboard keys"),
    "statuses a list": (lambda d, r: _write(d, _tick(r, statuses=["SUCCESS"])),
                        "tick record 1: 'statuses' is not an object of node ids"),
    "viewer a number": (lambda d, r: _write(d, _tick(r, viewer=3)),
                        "tick record 1: 'viewer' is not an object"),
    "plan a string": (lambda d, r: _write(d, [{**r[0], "world": {"plan": "x"}}, *r[1:]]),
                      "the tree record's world: 'plan' is not an object"),
    "rows not text": (lambda d, r: _write(d, _plan(r, rows=[1, 2])),
                      "the world's plan: 'rows' is not a list of text rows"),
    "cell size not positive": (lambda d, r: _write(d, _plan(r, cell_size_m=-1)),
                               "the world's plan: 'cell_size_m' is not a positive number"),
    "outcome not JSON": (lambda d, r: (d / "outcome.json").write_text('{"a": '),
                         "outcome.json: not JSON"),
    "outcome not UTF-8": (lambda d, r: (d / "outcome.json").write_bytes(b"\xff\xfe"),
                          "outcome.json: cannot read outcome"),
    "outcome a list": (lambda d, r: (d / "outcome.json").write_text("[]"),
                       "outcome.json: not an outcome document"),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_broken_run_folder_is_refused_and_kept(tmp_path, capsys, run_dir, case):
    spoil, says = CASES[case]
    folder = tmp_path / "run"
    shutil.copytree(run_dir, folder)
    (folder / "viewer.html").unlink()  # a page written now would show
    spoil(folder, _lines(run_dir))
    before = files_of(tmp_path)
    assert main(["view", str(folder)]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
    assert f"{folder}" in err
    assert files_of(tmp_path) == before


@pytest.mark.parametrize(
    ("make", "says"),
    [
        (lambda t: t / "missing.jsonl", "missing.jsonl: no such file or folder"),
        (lambda t: (t / "empty").mkdir() or t / "empty", "no trace.jsonl in this folder"),
    ],
)
def test_a_path_that_is_no_trace_is_refused(tmp_path, capsys, make, says):
    path = make(tmp_path)
    before = files_of(tmp_path)
    assert main(["view", str(path)]) == 2
    assert says in capsys.readouterr().err
    assert files_of(tmp_path) == before


@pytest.mark.parametrize(
    ("out", "says"),
    [
        ("folder", "folder: a folder; name the page's file"),
        ("afile/page.html", "afile/page.html: "),
        ("nowhere/page.html", "folder"),
    ],
)
def test_an_out_that_cannot_be_written_is_refused(tmp_path, capsys, run_dir, out, says):
    (tmp_path / "folder").mkdir()
    (tmp_path / "afile").write_text("mine\n")
    folder = tmp_path / "run"
    shutil.copytree(run_dir, folder)
    before = files_of(tmp_path)
    assert main(["view", str(folder), "--out", str(tmp_path / out)]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
    if out.startswith("afile"):
        assert f"{tmp_path / 'afile'} is a file, not a folder" in err
    if out.startswith("nowhere"):
        assert f"folder {tmp_path / 'nowhere'} does not exist" in err
    assert files_of(tmp_path) == before
