"""``check``, ``scenario generate`` and ``experiment`` on bad input, as a user gives it: exit 2
naming the flag or file and what is wrong, before anything runs, every file as it was."""

from __future__ import annotations

from pathlib import Path

import pytest

from bt.cli.main import main
from tests.conftest import files_of

APARTMENT = str(Path(__file__).parents[3] / "scenarios" / "apartment.toml")
GENERATE = ["scenario", "generate", "--rooms", "3", "--size", "20x20", "--objects", "10"]


@pytest.fixture
def place(tmp_path) -> Path:
    """A folder holding a file ``afile``, a folder ``folder`` and binary and cut-off files."""
    (tmp_path / "afile").write_text("mine\n")
    (tmp_path / "folder").mkdir()
    (tmp_path / "junk.toml").write_bytes(b"\x89PNG\r\n\x1a\n\xff\x00")
    (tmp_path / "cut.toml").write_text('[scenario]\nname = "cut')
    (tmp_path / "typed.toml").write_text("scenario = 5\n")
    return tmp_path


def _refused(place: Path, capsys, argv: list[str], says: str) -> None:
    before = files_of(place)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert says in err, err
    assert "Traceback" not in err
    assert files_of(place) == before


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["{p}/none.toml"], "none.toml: file: no such scenario file"),
        (["{p}/folder"], "folder: expect: no scenario file with [[expect]] tables here"),
        (["{p}/junk.toml"], "junk.toml: file: cannot read"),
        (["{p}/cut.toml"], "cut.toml: toml: not valid TOML"),
        (["{p}/typed.toml"], "typed.toml: scenario:"),
        ([APARTMENT, "--out", "{p}/afile"], "--out: {p}/afile is a file, not a folder"),
        ([APARTMENT, "--out", "{p}/afile/runs"], "--out: {p}/afile is a file, not a folder"),
        ([APARTMENT, "--junit", "{p}/folder"], "--junit: {p}/folder is a folder; name a file"),
        ([APARTMENT, "--junit", "{p}/afile/j.xml"], "--junit: {p}/afile is a file, not a folder"),
        ([APARTMENT, "--jobs", "0"], "--jobs: 0 is not a positive number of workers"),
        ([APARTMENT, "--record", "--jobs", "0"], "--jobs: 0 is not a positive number"),
    ],
)
def test_check_refuses_bad_input_before_running(place, capsys, args, says):
    argv = ["check", *(a.format(p=place) for a in args), "--sim", "grid"]
    _refused(place, capsys, argv, says.format(p=place))


@pytest.mark.parametrize(
    ("args", "says"),
    [
        (["--out", "{p}/folder"], "--out: {p}/folder is a folder; name a file"),
        (["--out", "{p}/afile/s.toml"], "--out: {p}/afile is a file, not a folder"),
        (["--size", "99999x99999"], "--size: 99999x99999: at most 500 rows and 500 columns"),
        (["--size", "20xx"], "--size: expected ROWSxCOLS such as 15x15, got '20xx'"),
    ],
)
def test_scenario_generate_refuses_bad_input_before_drawing(place, capsys, args, says):
    argv = [*GENERATE, *(a.format(p=place) for a in args)]
    _refused(place, capsys, argv, says.format(p=place))


@pytest.mark.parametrize("resume", [[], ["--resume"]])
def test_experiment_refuses_an_out_under_a_file(place, capsys, resume):
    argv = ["experiment", "merging", "--trials", "1", "--scenario", "apartment",
            "--out", str(place / "afile" / "run"), *resume]  # fmt: skip
    _refused(place, capsys, argv, f"--out: {place / 'afile'} is a file, not a folder")
