"""``calibrate --records`` on what is not a records file, or with an --out it cannot write:
exit 2 naming the file (and line) and what is wrong, no traceback, every file as it was."""

from __future__ import annotations

import gzip
import json
from pathlib import Path

import pytest

from bt.cli.main import main
from tests.conftest import files_of

SHIPPED = (
    Path(__file__).parents[3] / "benchmarks/results/calibration/sensing_default.records.jsonl.gz"
)


@pytest.fixture(scope="module")
def lines() -> list[str]:
    """The meta line and a few view records of the shipped model's records."""
    with gzip.open(SHIPPED, "rt", encoding="utf-8") as fh:
        return [fh.readline().rstrip("\n") for _ in range(6)]


def _changed(lines: list[str], index: int, **change) -> str:
    doc = json.loads(lines[index])
    for key, value in change.items():
        if value is None:
            del doc[key]
        else:
            doc[key] = value
    out = list(lines)
    out[index] = json.dumps(doc)
    return "\n".join(out) + "\n"


def _region(lines: list[str], **change) -> str:
    doc = json.loads(lines[3])
    return _changed(lines, 3, regions=[{**doc["regions"][0], **change}, *doc["regions"][1:]])


CASES = {
    "binary junk": (b"\x89PNG\r\n\x1a\n\xff", "r.jsonl: not UTF-8 text (byte 1)"),
    "truncated": (lambda ls: "\n".join(ls)[: len(ls[0]) + 100], "r.jsonl: line 2: not JSON"),
    "a list": (lambda ls: "[1, 2]\n", "r.jsonl: line 1: not a JSON object"),
    "not a record": (lambda ls: '{"view": 1}\n', "r.jsonl: line 1: not a calibration record"),
    "meta a number": (lambda ls: _changed(ls, 0, meta=5), "line 1: 'meta' is not an object"),
    "world a name": (lambda ls: _changed(ls, 2, world="abc"),
                     "line 3: 'world' is not a whole number"),
    "regions a name": (lambda ls: _changed(ls, 2, regions="x"),
                       "line 3: 'regions' is not a list of objects"),
    "a region's state": (lambda ls: _region(ls, state=3), "line 4: regions[0].state is not a name"),
    "a region's ops": (lambda ls: _region(ls, ops={"colour": "yes"}),
                       "line 4: regions[0].ops is not an object of operators to true/false"),
    "a region's distance": (lambda ls: _region(ls, distance_m="far"),
                            "line 4: regions[0].distance_m is not a number or null"),
    "only meta": (lambda ls: ls[0] + "\n", "r.jsonl: no calibration records"),
}  # fmt: skip


@pytest.mark.parametrize("case", sorted(CASES))
def test_records_that_are_not_records_are_refused(tmp_path, capsys, lines, case):
    content, says = CASES[case]
    data = content if isinstance(content, bytes) else content(lines).encode()
    (tmp_path / "r.jsonl").write_bytes(data)
    before = files_of(tmp_path)
    code = main(["calibrate", "--records", str(tmp_path / "r.jsonl"),
                 "--out", str(tmp_path / "out" / "s.json")])  # fmt: skip
    err = capsys.readouterr().err
    assert code == 2, err
    assert f"--records: {tmp_path}/{says}" in err or says in err
    assert str(tmp_path / "r.jsonl") in err and "Traceback" not in err
    assert files_of(tmp_path) == before and not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("name", "data", "says"),
    [
        ("r.jsonl.gz", b"not gzip", "not gzip-compressed (named .gz)"),
        ("r.jsonl.gz", SHIPPED.read_bytes()[:4000], "the gzip stream is cut off"),
    ],
)
def test_a_gz_that_is_not_gzip_is_refused(tmp_path, capsys, name, data, says):
    (tmp_path / name).write_bytes(data)
    before = files_of(tmp_path)
    assert main(["calibrate", "--records", str(tmp_path / name), "--out",
                 str(tmp_path / "s.json")]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert f"--records: {tmp_path / name}: {says}" in err
    assert files_of(tmp_path) == before


def test_records_a_folder_or_missing_is_refused(tmp_path, capsys):
    (tmp_path / "folder").mkdir()
    assert main(["calibrate", "--records", str(tmp_path / "folder")]) == 2
    assert f"--records: {tmp_path / 'folder'} is a folder" in capsys.readouterr().err
    assert main(["calibrate", "--records", str(tmp_path / "none.jsonl")]) == 2
    assert "--records: no such file" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("out", "says"),
    [
        ("folder", "folder is a folder; name a file"),
        ("afile/s.json", "afile is a file, not a folder"),
    ],
)
def test_an_out_that_cannot_be_written_is_refused_first(tmp_path, capsys, out, says):
    """Before any fit or render: nothing is written."""
    (tmp_path / "folder").mkdir()
    (tmp_path / "afile").write_text("mine\n")
    before = files_of(tmp_path)
    for extra in (["--records", str(SHIPPED)], ["--samples", "10"]):
        assert main(["calibrate", *extra, "--out", str(tmp_path / out)]) == 2
        err = capsys.readouterr().err
        assert f"--out: {tmp_path}/{says}" in err and "Traceback" not in err
    assert files_of(tmp_path) == before
