"""Faults during grid missions: closed doors, wrong answers from a human, a KB kept across runs."""

from __future__ import annotations

import dataclasses
import sqlite3

import pytest

from bt.runner import RunOptions, build_run, run_mission
from pomdp.human import HumanRates
from robot.scenario.load import load_scenario
from tests.conftest import REPO

CLOSED_LAB = REPO / "tests" / "scenarios" / "closed_lab.toml"


def test_closed_door_on_likely_room_is_learned_and_mission_ends():
    """The KB points at the lab, whose door is closed: the robot finds it shut, tells the KB the
    lab is inaccessible, drops the lab from the search and still finds the target elsewhere."""
    run = build_run(load_scenario(CLOSED_LAB), RunOptions(sim="grid"))
    kb = run.mission.kb
    doc = run_mission(run)
    events = [e["event"] for e in doc["events"]]
    assert "door-closed" in events
    assert "lab" in run.mission.inaccessible
    assert any(f.text.startswith("-holds(accessible(lab)") for f in kb.facts)
    assert doc["outcome"] == "found" and doc["error_cells"] <= 1


def test_closed_door_around_the_target_ends_cleanly():
    """With the target behind the closed bedroom door the mission ends (no hang, no crash) and
    the bedroom is known inaccessible."""
    scenario = load_scenario("apartment")
    run = build_run(scenario, RunOptions(sim="grid", target="tablet1"))
    doc = run_mission(run)
    assert doc["outcome"] in ("absent", "timeout", "found")
    assert "bedroom" in run.mission.inaccessible
    assert doc["ticks"] < 5000


def test_accessibility_question_about_a_closed_room():
    """Once the lab's door is found closed, the lab (still the likeliest room) is what the robot
    asks about: "Is lab accessible?"; the answer is told to the KB with source human."""
    run = build_run(load_scenario(CLOSED_LAB), RunOptions(sim="grid"))
    m = run.mission
    # tick until the robot has met the closed door (the human is away in this scenario)
    for _ in range(500):
        run.tree.tick()
        if any(e["event"] == "door-closed" for e in m.events):
            break
    assert "lab" in m.kb.closed_rooms_seen
    m.query_kb()
    m.generate_prior()
    question, answer = m.ask_human()
    assert (question.kind, question.room) == ("accessible", "lab")
    m.kb.flush()  # what one question teaches is told as one batch
    told = [f for f in m.kb.facts if f.source == "human"]
    assert answer.unknown or (told and "accessible(lab)" in told[-1].text)
    # a room already answered for is not asked about again
    q2, _ = m.ask_human()
    assert q2.kind == "where" or answer.unknown


def test_wrong_human_answers_are_recovered_from():
    """A human who always names a wrong room is asked often; the robot still localizes."""
    scenario = load_scenario("office")
    scenario = dataclasses.replace(
        scenario,
        human=dataclasses.replace(
            scenario.human, presence_prob=1.0, p_correct=0.0, p_unknown=0.0, p_wrong=1.0
        ),
    )
    wrong = 0
    found = 0
    for seed in range(4):
        run = build_run(scenario, RunOptions(sim="grid", seed=seed, time_limit_units=200))
        doc = run_mission(run)
        wrong += sum(1 for e in doc["events"] if e["event"] == "question" and e["correct"] is False)
        found += doc["outcome"] == "found" and doc["error_cells"] <= 1
    assert wrong >= 4
    assert found >= 3


def test_kb_outlives_the_mission(tmp_path):
    """A second mission with the same --kb file starts from what the first one learned."""
    journal = tmp_path / "kb.sqlite"
    scenario = load_scenario("office")
    first = build_run(scenario, RunOptions(sim="grid", kb_path=str(journal)))
    first_doc = run_mission(first)
    assert first_doc["kb_revisions"] > 0
    with sqlite3.connect(journal) as db:
        assert db.execute("PRAGMA integrity_check").fetchone()[0] == "ok"
    second = build_run(scenario, RunOptions(sim="grid", kb_path=str(journal)))
    facts = {f.text for f in second.mission.kb.facts}
    learned = {f.text for f in first.mission.kb.facts if f.source != "initial"}
    assert learned and learned <= facts
    assert second.mission.kb.step >= first.mission.kb.step
    run_mission(second)


@pytest.mark.parametrize("policy", ["info-gain", "lookahead", "heuristic"])
def test_policies_all_run_missions(policy):
    """Every policy drives a full grid mission to a decision."""
    run = build_run(load_scenario("apartment"), RunOptions(sim="grid", policy=policy))
    doc = run_mission(run)
    assert doc["outcome"] in ("found", "absent", "timeout")
    assert doc["policy"] == policy


def test_human_rates_reach_the_simulated_human():
    """The scenario's answer rates are the simulated human's."""
    run = build_run(load_scenario("office"), RunOptions(sim="grid"))
    assert run.mission.asking.human.rates == HumanRates(0.7, 0.2, 0.1)
