"""`asppomdp check`: exit 0 when every expectation passes, 1 when one fails, 2 on bad input
(with nothing run or written); the table, JSON and JUnit reports; run folders; --jobs."""

from __future__ import annotations

import json
import xml.etree.ElementTree as ET

import pytest

from bt.cli.main import main
from tests.bt.check.worlds import FAILING, PASSING, WORLD, write_world
from tests.conftest import REPO


def check_json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, dict]:
    status = main(["check", *argv, "--json"])
    return status, json.loads(capsys.readouterr().out)


def test_passing_expectation_exits_0_with_its_run_folders(tmp_path, capsys):
    """A table the runs meet exits 0; each seed leaves a run folder like `asppomdp run`'s."""
    world = write_world(tmp_path, PASSING)
    out = tmp_path / "runs"
    assert main(["check", str(world), "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "finds the monitor" in text and "PASS" in text
    assert "success 2/2 = 1.00 >= 1.00" in text
    assert str(out / "tiny" / "expect-0") in text
    for seed in (1, 2):
        run = out / "tiny" / "expect-0" / f"seed-{seed}"
        doc = json.loads((run / "outcome.json").read_text())
        assert doc["seed"] == seed and doc["outcome"] == "found"
        assert (run / "trace.jsonl").read_text().count("\n") == doc["ticks"] + 1
        assert (run / "mission.png").read_bytes()[:4] == b"\x89PNG"
        assert "<html" in (run / "viewer.html").read_text()[:2000].lower()


def test_failing_expectation_exits_1_and_reports_measured_against_bound(tmp_path, capsys):
    """A table the runs miss exits 1; the report gives each run's time against the bound and
    its folder, and the worst time is the one its outcome.json holds."""
    world = write_world(tmp_path, PASSING, FAILING)
    out = tmp_path / "runs"
    assert main(["check", str(world), "--out", str(out)]) == 1
    text = capsys.readouterr().out
    times = [
        json.loads((out / "tiny" / "expect-1" / f"seed-{s}" / "outcome.json").read_text())[
            "time_units"
        ]
        for s in (1, 2)
    ]
    assert f"time_units <= 1: 0/2 (max {round(max(times), 2):g})" in text
    assert "success 0/2 = 0.00 < 1.00" in text
    assert f"seed 1 (monitor1): time_units {round(times[0], 2):g} > 1" in text
    assert str(out / "tiny" / "expect-1" / "seed-1") in text
    assert "1 passed, 1 failed, 0 skipped" in text


def test_json_document(tmp_path, capsys):
    """`--json` gives every expectation's status, bounds, criteria and runs."""
    world = write_world(tmp_path, PASSING, FAILING)
    status, doc = check_json([str(world), "--no-artifacts"], capsys)
    assert status == 1
    assert doc["passed"] is False and doc["counts"] == {"pass": 1, "fail": 1, "skip": 0}
    ok, bad = doc["expectations"]
    assert ok["status"] == "pass" and ok["bounds"]["outcome"] == "found"
    assert [r["seed"] for r in ok["runs"]] == [1, 2]
    assert bad["criteria"][0]["key"] == "max_time_units" and bad["criteria"][0]["met"] == 0
    assert all(r["misses"] and not r["met"] for r in bad["runs"])


def test_min_success_is_a_share_of_the_seeds(tmp_path, capsys):
    """A bound that one seed in two misses passes at min_success 0.5 and fails above it."""
    # the monitor in the lab's top row: seed 1 finds it in 4.2 units, seed 2 in 5.6
    moved = WORLD.replace("cell = [2, 6]", "cell = [1, 6]")
    two = '\n[[expect]]\nsim = "grid"\nseeds = [1, 2]\noutcome = "found"\n'
    (tmp_path / "two.toml").write_text(moved + two, encoding="utf-8")
    _, doc = check_json([str(tmp_path / "two.toml"), "--no-artifacts"], capsys)
    t1, t2 = (r["time_units"] for r in doc["expectations"][0]["runs"])
    assert t1 != t2
    bound = (t1 + t2) / 2  # between the two seeds' times: one run meets it, one does not
    for share, want in ((0.5, 0), (0.6, 1)):
        table = (
            f'\n[[expect]]\nsim = "grid"\nseeds = [1, 2]\nmax_time_units = {bound}\n'
            f"min_success = {share}\n"
        )
        world = tmp_path / f"share{share}.toml"
        world.write_text(moved + table, encoding="utf-8")
        status, doc = check_json([str(world), "--no-artifacts"], capsys)
        assert status == want
        assert doc["expectations"][0]["success"]["met"] == 1


def test_kb_holds(tmp_path, capsys):
    """Atoms the KB learned hold after the runs (the monitor's room); others do not."""
    learned = (
        '\n[[expect]]\nsim = "grid"\nseeds = [1]\n'
        'kb_holds = ["in(monitor1,office)", "exists(monitor,office)", '
        '"holds(in(laptop1,office),1)"]\n'
    )
    unlearned = '\n[[expect]]\nsim = "grid"\nseeds = [1]\nkb_holds = ["in(monitor1,lab)"]\n'
    status, doc = check_json(
        [str(write_world(tmp_path, learned, unlearned)), "--no-artifacts"], capsys
    )
    assert status == 1
    ok, bad = doc["expectations"]
    assert ok["status"] == "pass" and all(ok["runs"][0]["kb_holds"].values())
    assert bad["status"] == "fail"
    assert bad["runs"][0]["misses"] == ["the KB does not hold in(monitor1,lab)"]


def test_junit_has_one_case_per_expectation(tmp_path, capsys):
    """The JUnit file parses with xml.etree: one testcase per table, the failure and the skip
    marked as such."""
    bullet = '\n[[expect]]\nsim = "bullet"\nseeds = [1]\noutcome = "found"\n'
    world = write_world(tmp_path, PASSING, FAILING, bullet)
    junit = tmp_path / "reports" / "check.xml"
    argv = ["check", str(world), "--sim", "grid", "--no-artifacts", "--junit", str(junit)]
    assert main(argv) == 1
    root = ET.parse(junit).getroot()
    cases = root.findall(".//testcase")
    assert [c.get("name") for c in cases] == ["finds the monitor", "too fast", "expect[2]"]
    assert root.get("tests") == "3" and root.get("failures") == "1" and root.get("skipped") == "1"
    assert cases[0].find("failure") is None and cases[0].find("skipped") is None
    failure = cases[1].find("failure")
    assert failure is not None and "success 0/2" in failure.get("message", "")
    assert "time_units" in (failure.text or "")
    assert cases[2].find("skipped") is not None
    assert "skipped (--sim)" in capsys.readouterr().out


def test_folder_collects_files_with_expectations(tmp_path, capsys):
    """A folder argument runs every *.toml under it that holds [[expect]] tables, and no other
    (hidden folders left out)."""
    write_world(tmp_path, PASSING, name="a.toml")
    (tmp_path / "sub").mkdir()
    write_world(tmp_path / "sub", FAILING, name="b.toml")
    write_world(tmp_path, name="plain.toml")  # no tables: not a check
    (tmp_path / ".venv").mkdir()
    (tmp_path / ".venv" / "broken.toml").write_text("[[expect]\n")  # hidden: not looked at
    status, doc = check_json([str(tmp_path), "--no-artifacts"], capsys)
    assert status == 1
    assert [e["file"].rsplit("/", 1)[1] for e in doc["expectations"]] == ["a.toml", "b.toml"]


def test_jobs_give_the_same_results(tmp_path, capsys):
    """Worker processes run the same missions: same seed, same run."""
    world = write_world(tmp_path, PASSING, FAILING)

    def runs(jobs: int) -> list:
        _, doc = check_json([str(world), "--no-artifacts", "--jobs", str(jobs)], capsys)
        return [[{k: v for k, v in r.items()} for r in e["runs"]] for e in doc["expectations"]]

    assert runs(2) == runs(1)


MALFORMED = [
    ('seeds = "5-1"\noutcome = "found"', "expect[0].seeds"),
    ('seeds = [1, 1]\noutcome = "found"', "expect[0].seeds"),
    ('seeds = [1, -2]\noutcome = "found"', "expect[0].seeds[1]"),
    ('seeds = 3\noutcome = "found"', "expect[0].seeds"),
    ('seeds = [1]\noutcome = "lost"', "expect[0].outcome"),
    ('seeds = [1]\noutcome = "found"\ncolour = "red"', "expect[0].colour"),
    ('seeds = [1]\nmin_success = 1.5\noutcome = "found"', "expect[0].min_success"),
    ('seeds = [1]\nmin_success = 0\noutcome = "found"', "expect[0].min_success"),
    ("seeds = [1]\nmax_error_cells = -1", "expect[0].max_error_cells"),
    ('seeds = [1]\noutcome = "absent"\nmax_error_cells = 1', "expect[0].max_error_cells"),
    ('seeds = [1]\ntarget = "ghost"\noutcome = "found"', "expect[0].target"),
    ('seeds = [1]\ntarget = "absent:sofa"\noutcome = "absent"', "expect[0].target"),
    ('seeds = [1]\nkb_holds = ["in(ghost,lab)"]', "expect[0].kb_holds[0]"),
    ('seeds = [1]\nkb_holds = ["accessible(lab, office)"]', "expect[0].kb_holds[0]"),
    ('seeds = [1]\nkb_holds = ["in(X,lab)"]', "expect[0].kb_holds[0]"),
    ('seeds = [1]\nkb_holds = ["holds(in(laptop1,lab),0)"]', "expect[0].kb_holds[0]"),
    ("seeds = [1]", "expect[0]: says nothing must hold"),
]


@pytest.mark.parametrize("body, key", MALFORMED, ids=[k for _, k in MALFORMED])
def test_malformed_expectation_exits_2_naming_the_key(body, key, tmp_path, capsys):
    """A bad [[expect]] table is refused with exit 2, naming the file and the key, before any
    mission runs or any report or run folder is written."""
    world = write_world(tmp_path, PASSING, f'\n[[expect]]\nsim = "grid"\n{body}\n')
    key = key.replace("expect[0]", "expect[1]")  # the bad table comes second
    out, junit = tmp_path / "runs", tmp_path / "check.xml"
    assert main(["check", str(world), "--out", str(out), "--junit", str(junit)]) == 2
    err = capsys.readouterr().err
    assert f"{world}: {key}" in err
    assert not out.exists() and not junit.exists()


def test_missing_sim_and_bad_arguments_exit_2(tmp_path, capsys):
    """A table without sim, a folder without tables and flags out of place are bad input."""
    world = write_world(tmp_path, '\n[[expect]]\nseeds = [1]\noutcome = "found"\n')
    assert main(["check", str(world)]) == 2
    assert "expect[0].sim: required key is missing" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    write_world(empty, name="plain.toml")
    assert main(["check", str(empty)]) == 2
    assert "no scenario file with [[expect]] tables" in capsys.readouterr().err
    assert main(["check", str(empty / "plain.toml")]) == 2
    assert "expect: the file has no [[expect]] tables" in capsys.readouterr().err
    good = write_world(tmp_path, PASSING, name="good.toml")
    for argv, needle in (
        (["--margin", "0.1"], "--margin: only with --record"),
        (["--jobs", "0"], "--jobs"),
        (["--sim", "bullet"], "no [[expect]] table with sim = 'bullet'"),
        (["--junit", str(tmp_path)], "--junit"),
    ):
        assert main(["check", str(good), "--no-artifacts", *argv]) == 2, argv
        assert needle in capsys.readouterr().err


def test_the_docs_example_passes(tmp_path, capsys):
    """The [[expect]] example of docs/SCENARIOS.md, copied into a world it fits, passes."""
    text = (REPO / "docs" / "SCENARIOS.md").read_text()
    section = text[text.index("## Expectations") :]
    example = section[
        section.index("```toml\n") + 8 : section.index("```", section.index("```toml") + 7)
    ]
    assert example.startswith("[[expect]]")
    status, doc = check_json([str(write_world(tmp_path, "\n" + example)), "--no-artifacts"], capsys)
    assert status == 0
    assert doc["expectations"][0]["bounds"]["kb_holds"] == ["in(monitor1,office)"]
