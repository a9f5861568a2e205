"""``asppomdp explain``: decisions ranked by their own scores, a grid and a PyBullet run, bad
inputs."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bt.cli.main import main
from bt.explain.rerun import record_mission
from bt.runner import RunOptions
from robot.scenario.load import load_scenario

#: 50 grid missions: (scenario, seeds), each with a target drawn from its seed.
MISSIONS = [("apartment", range(0, 17)), ("wing", range(0, 17)), ("office", range(0, 16))]


@pytest.mark.parametrize(("name", "seeds"), MISSIONS, ids=[m[0] for m in MISSIONS])
def test_every_chosen_action_is_ranked_first_by_its_scores(name: str, seeds: range) -> None:
    """Each VS decision's chosen look has rank 1 among the candidates by the score the policy
    maximised, no candidate scores higher beyond the policy's tie tolerance, and each scene
    processor choice is worth at least its next best."""
    scenario = load_scenario(name)
    decisions = 0
    for seed in seeds:
        _, _, rec = record_mission(scenario, RunOptions(sim="grid", seed=seed, target="*"))
        for d in rec.decisions:
            if d.chosen is None:
                continue
            chosen = next(c for c in d.candidates if c["index"] == d.chosen)
            assert chosen["rank"] == 1, (name, seed, d.tick)
            best = max(c["score"] for c in d.candidates)
            assert chosen["score"] >= best - 1e-12 * max(1.0, abs(best))
            decisions += 1
        for step in rec.sp_steps:  # the scene processor's choice is its highest value too
            if step.next_best is not None:
                assert step.chosen["value"] >= step.next_best["value"], (name, seed, step.tick)
    assert decisions >= len(seeds)


@pytest.fixture(scope="module")
def grid_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("explain") / "run"
    assert main(["run", "office", "--sim", "grid", "--seed", "3", "--out", str(out)]) == 0
    return out


def explain_json(argv: list[str], capsys: pytest.CaptureFixture[str]) -> dict:
    capsys.readouterr()
    assert main(["explain", *argv, "--json"]) == 0
    return json.loads(capsys.readouterr().out)


def test_explain_a_grid_run(grid_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """One document: the prior's reasons, every decision with its candidates, the questions,
    the ending; a sentence for every tick that decided."""
    doc = explain_json([str(grid_run)], capsys)
    outcome = json.loads((grid_run / "outcome.json").read_text())
    assert doc["run"]["outcome"] == outcome["outcome"]
    assert len(doc["actions"]) == outcome["decisions"]
    rooms = {r["room"]: r for r in doc["prior"]["rooms"]}
    assert rooms["lab"]["reasons"] and all(x["source"]["source"] for x in rooms["lab"]["reasons"])
    first = doc["actions"][0]
    assert first["chosen"]["rank"] == 1
    assert {"info_gain", "travel_units", "look_units", "time_units", "score"} <= set(
        first["candidates"][0]
    )
    assert first["sp"] and first["sp"][0]["next_best"] is not None
    assert len([q for q in doc["questions"] if q["asked"]]) == outcome["human_queries"]
    assert doc["ending"]["outcome"] == "found" and "above the bound" in doc["ending"]["text"]
    for a in doc["actions"]:
        assert doc["sentences"][str(a["tick"])] == a["text"]


def test_explain_one_tick_and_why_not(grid_run: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """--tick keeps that tick's decision; --why-not a room and a cell say why, as text."""
    doc = explain_json([str(grid_run), "--tick", "1", "--why", "action"], capsys)
    assert [a["tick"] for a in doc["actions"]] == [1] and "prior" not in doc
    doc = explain_json([str(grid_run), "--why-not", "kitchen", "--why", "ending"], capsys)
    assert doc["why_not_room"]["room"] == "kitchen" and "prior was" in doc["why_not_room"]["text"]
    assert main(["explain", str(grid_run), "--why-not", "3,6", "--why", "ending"]) == 0
    assert "Why not" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv",
    [["--tick", "0"], ["--tick", "100000"], ["--why-not", "attic"], ["--why-not", "99,0"],
     ["--target", "nothing"]],
)  # fmt: skip
def test_bad_input_exits_2(
    grid_run: Path, argv: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    """A tick out of range, an unknown room or cell, another target: exit 2, before re-running."""
    assert main(["explain", str(grid_run), *argv]) == 2
    assert "error" in capsys.readouterr().err


def test_not_a_run_folder_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """No folder, a folder without outcome.json, an outcome that is not one: exit 2."""
    assert main(["explain", str(tmp_path / "none")]) == 2
    assert main(["explain", str(tmp_path)]) == 2
    (tmp_path / "outcome.json").write_text("{}")
    (tmp_path / "trace.jsonl").write_text("")
    assert main(["explain", str(tmp_path)]) == 2
    assert "not an outcome document" in capsys.readouterr().err


def test_a_changed_run_is_refused(grid_run: Path, tmp_path: Path) -> None:
    """A folder whose outcome the seed does not reproduce (edited here): exit 2."""
    copy = tmp_path / "run"
    shutil.copytree(grid_run, copy)
    doc = json.loads((copy / "outcome.json").read_text())
    doc["ticks"] += 1
    (copy / "outcome.json").write_text(json.dumps(doc))
    assert main(["explain", str(copy)]) == 2


@pytest.mark.slow
def test_explain_a_pybullet_run(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The same on a PyBullet run of the apartment."""
    out = tmp_path / "run"
    assert main(["run", "apartment", "--sim", "bullet", "--seed", "1", "--out", str(out)]) == 0
    doc = explain_json([str(out)], capsys)
    outcome = json.loads((out / "outcome.json").read_text())
    assert doc["run"]["sim"] == "bullet" and len(doc["actions"]) == outcome["decisions"]
    assert all(a["chosen"] is None or a["chosen"]["rank"] == 1 for a in doc["actions"])
    assert doc["ending"]["outcome"] == outcome["outcome"]


def test_explain_an_absent_target(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """An absent target (made with absent:<class>): the ending gives the path of p(absent) and
    the looks that moved it most, largest first."""
    out = tmp_path / "run"
    argv = ["run", "apartment", "--sim", "grid", "--seed", "2", "--target", "absent:tablet"]
    assert main([*argv, "--out", str(out)]) == 0
    doc = explain_json([str(out), "--why", "ending"], capsys)
    ending = doc["ending"]
    assert ending["outcome"] == "absent"
    assert len(ending["p_absent_path"]) == doc["run"]["ticks"]
    moves = [abs(m["p_absent_after"] - m["p_absent_before"]) for m in ending["moved_most"]]
    assert moves == sorted(moves, reverse=True) and len(moves) <= 3
    assert ending["text"].startswith("Judged absent: p(absent) reached")
