"""`asppomdp check --record`: the measured outcomes go into the file as bounds, with the margin
asked for, every other line kept; recorded files then pass `check`."""

from __future__ import annotations

import json

import pytest
import tomllib

from bt.check.record import error_bound, rewrite, share_bound, time_bound
from bt.cli.main import main
from tests.bt.check.worlds import FAILING, PASSING, WORLD, write_world

COMMENTED = """
# the team's note on this expectation: keep it
[[expect]]   # a header comment
name = "fast enough"
sim = "grid"
seeds = "1-3"            # three seeds
max_time_units = 1       # too tight on purpose
outcome = "absent"
kb_holds = [
  "in(monitor1,office)",   # what it learns
]

# a comment that belongs to the next table
[sensing]
model = "default"
"""


def _times(tmp_path, capsys, world) -> list[float]:
    assert main(["check", str(world), "--no-artifacts", "--json"]) in (0, 1)
    doc = json.loads(capsys.readouterr().out)
    return [r["time_units"] for r in doc["expectations"][0]["runs"]]


def test_record_round_trip_keeps_comments(tmp_path, capsys):
    """A failing table is re-recorded with the margin; every other line and comment stays, and
    `check` then passes on the same seeds."""
    world = write_world(tmp_path, COMMENTED)
    before = world.read_text()
    assert main(["check", str(world), "--no-artifacts"]) == 1
    capsys.readouterr()
    assert main(["check", "--record", str(world), "--margin", "0.1", "--no-artifacts"]) == 0
    assert f"recorded 1 expectation(s) in {world}" in capsys.readouterr().out
    after = world.read_text()
    changed = [ln for ln in before.splitlines() if ln not in after.splitlines()]
    assert changed == ["max_time_units = 1       # too tight on purpose", 'outcome = "absent"']
    assert "max_time_units = " in after and "# too tight on purpose" in after
    raw_before, raw_after = tomllib.loads(before), tomllib.loads(after)
    assert {k: v for k, v in raw_before.items() if k != "expect"} == {
        k: v for k, v in raw_after.items() if k != "expect"
    }
    table = raw_after["expect"][0]
    assert table["outcome"] == "found" and table["seeds"] == "1-3"
    assert table["kb_holds"] == ["in(monitor1,office)"]
    worst = max(_times(tmp_path, capsys, world))
    assert worst <= table["max_time_units"] <= worst * 1.1 + 0.1
    assert table["min_success"] == 0.9
    assert "max_error_cells" not in table  # the table did not bound it: still not bounded
    assert main(["check", str(world), "--no-artifacts"]) == 0


def test_record_new_expectation_with_seeds(tmp_path, capsys):
    """`--record --seeds` adds a table with every bound to a file that had none; it passes."""
    world = write_world(tmp_path)
    assert main(["check", str(world), "--no-artifacts"]) == 2  # no tables yet
    capsys.readouterr()
    argv = ["check", "--record", str(world), "--seeds", "1-4", "--target", "*", "--margin", "0"]
    assert main([*argv, "--no-artifacts"]) == 0
    capsys.readouterr()
    text = world.read_text()
    assert text.startswith(WORLD)  # the file as it was, then the new table
    table = tomllib.loads(text)["expect"][0]
    assert table["sim"] == "grid" and table["seeds"] == "1-4" and table["target"] == "*"
    assert set(table) == {
        "sim", "seeds", "target", "outcome", "max_error_cells", "max_time_units", "min_success"
    }  # fmt: skip
    assert table["min_success"] == 1.0  # margin 0: every run meets the exact worst
    assert "# recorded by asppomdp check --record, margin 0" in text
    assert main(["check", str(world), "--no-artifacts"]) == 0
    capsys.readouterr()
    # re-recording with a margin keeps the table and says so on its header
    assert main(["check", "--record", str(world), "--no-artifacts"]) == 0
    text = world.read_text()
    assert text.count("[[expect]]") == 1 and "margin 0.2" in text


def test_record_only_the_selected_sim(tmp_path, capsys):
    """With --sim, the other simulator's tables are left as written."""
    bullet = '\n[[expect]]\nsim = "bullet"\nseeds = [1]\nmax_time_units = 2\n'
    world = write_world(tmp_path, FAILING, bullet)
    assert main(["check", "--record", str(world), "--sim", "grid", "--no-artifacts"]) == 0
    tables = tomllib.loads(world.read_text())["expect"]
    assert tables[0]["max_time_units"] > 1
    assert tables[1]["max_time_units"] == 2


def test_record_refuses_what_it_cannot_record(tmp_path, capsys):
    """A KB atom no run holds, a bad margin or a file without tables is refused with exit 2
    and the file is left as it was."""
    never = '\n[[expect]]\nsim = "grid"\nseeds = [1]\nkb_holds = ["in(monitor1,lab)"]\n'
    world = write_world(tmp_path, PASSING, never)
    before = world.read_text()
    for argv, needle in (
        ([], "expect[1]: no run holds its kb_holds"),
        (["--margin", "1.5"], "--margin"),
        (["--target", "laptop1"], "--target: only with --seeds"),
        (["--seeds", "1-x"], "--seeds"),
    ):
        assert main(["check", "--record", str(world), "--no-artifacts", *argv]) == 2, argv
        assert needle in capsys.readouterr().err
        assert world.read_text() == before
    plain = write_world(tmp_path, name="plain.toml")
    assert main(["check", "--record", str(plain), "--no-artifacts"]) == 2
    assert "no [[expect]] tables" in capsys.readouterr().err


def test_rewrite_finds_tables_by_their_headers_only():
    """Text that looks like a table inside a multi-line string or array is not one; a new table
    goes after the last table's content, before the next table's comment."""
    text = (
        'note = """\n[[expect]]\nsim = "x"\n"""\n'
        '[[expect]]\nsim = "grid"\nseeds = [\n  1,\n  [2],\n]\noutcome = "found"\n'
        "\n# about the robot\n[robot]\nstart = [0, 0]\n"
    )
    new = rewrite(text, "t.toml", {0: ({"outcome": "absent", "min_success": 0.5}, set())},
                  [{"sim": "grid", "seeds": [3], "outcome": "found"}], "recorded")  # fmt: skip
    raw = tomllib.loads(new)
    assert raw["note"] == '[[expect]]\nsim = "x"\n'
    assert raw["expect"][0]["outcome"] == "absent" and raw["expect"][0]["min_success"] == 0.5
    assert raw["expect"][1] == {"sim": "grid", "seeds": [3], "outcome": "found"}
    assert new.index("min_success = 0.5") < new.index("[[expect]]  # recorded")
    assert new.index("[[expect]]  # recorded") < new.index("# about the robot")


def test_rewrite_refuses_inline_tables():
    """Expectations written as an inline array cannot be edited line by line: refused."""
    text = 'expect = [{ sim = "grid", seeds = [1], outcome = "found" }]\n'
    with pytest.raises(Exception, match="expect: write the expectations as"):
        rewrite(text, "t.toml", {0: ({"outcome": "absent"}, set())}, [], "recorded")


@pytest.mark.parametrize(
    "worst, margin, want",
    [(46.93, 0.2, 56.4), (46.93, 0.0, 47.0), (10.0, 0.0, 10.0), (0.01, 0.5, 0.1)],
)
def test_time_bound(worst, margin, want):
    """The worst time × (1 + margin), rounded up to 0.1."""
    assert time_bound(worst, margin) == want


@pytest.mark.parametrize(
    "worst, margin, want", [(0, 0.0, 0), (0, 0.2, 1), (2, 0.2, 3), (5, 0.0, 5), (3, 1 / 3, 4)]
)
def test_error_bound(worst, margin, want):
    """The worst error × (1 + margin), rounded up; at least one cell once there is a margin."""
    assert error_bound(worst, margin) == want


@pytest.mark.parametrize(
    "share, margin, want", [(1.0, 0.2, 0.8), (1.0, 0.0, 1.0), (0.7, 0.1, 0.63), (0.05, 0.9, 0.01)]
)
def test_share_bound(share, margin, want):
    """The share × (1 − margin), rounded down to 0.01, never 0."""
    assert share_bound(share, margin) == want
