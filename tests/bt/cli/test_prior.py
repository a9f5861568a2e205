"""``asppomdp prior`` and ``asppomdp kb`` describe the world ``asppomdp run`` searches at the
same seed."""

from __future__ import annotations

import json

import pytest

from bt.cli.main import main
from bt.knowledge import build_kb, world_prior
from bt.runner import RunOptions, build_run
from robot.scenario.load import load_scenario


@pytest.mark.parametrize("seed", [7, 11])
def test_prior_and_kb_read_the_runs_world(seed, capsys):
    scenario = load_scenario("office")
    world = build_run(scenario, RunOptions(sim="grid", seed=seed)).world
    assert main(["prior", "office", "--seed", str(seed), "--json"]) == 0
    printed = json.loads(capsys.readouterr().out)
    facts, prior = world_prior(scenario, world, None)
    assert printed == {"target": world.target.name, "step": facts.step, **prior.as_json()}
    assert main(["kb", "office", "--seed", str(seed), "--json"]) == 0
    atoms = json.loads(capsys.readouterr().out)["atoms"]
    kb = build_kb(scenario, world, None)
    try:
        assert sorted(atoms) == sorted(str(a) for a in kb.symbols())
    finally:
        kb.close()


def test_worlds_differ_between_seeds(capsys):
    """The check above can fail: two seeds give two different knowledge bases."""
    outs = []
    for seed in (7, 11):
        assert main(["kb", "office", "--seed", str(seed), "--json"]) == 0
        outs.append(sorted(json.loads(capsys.readouterr().out)["atoms"]))
    assert outs[0] != outs[1]
