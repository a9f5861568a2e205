"""The search settings are declared once (asppomdp.settings); the other homes derive from it."""

from __future__ import annotations

import copy
from dataclasses import fields

import pytest
import tomllib

from asppomdp.errors import ScenarioError
from asppomdp.settings import DEFAULTS, RUN_OVERRIDES, RUN_SETTINGS, SearchSettings
from bt.experiments.trials import TrialSpec, run_trial
from bt.mission import MissionConfig
from bt.runner import RunOptions, mission_config
from robot.scenario.load import load_scenario, parse_scenario, resolve_scenario_path

# the trial CSV's first columns (a contract: DESIGN 10)
TRIAL_COLUMNS = [
    "experiment", "point", "scenario", "seed", "target", "sim", "knowledge_fraction", "policy",
    "merge", "existence", "human_presence_prob", "entropy_threshold", "time_limit_units",
    "knowledge_additions_every", "random_start", "absent_at_time_limit", "fixed_kb", "reask_tv",
    "mode",
]  # fmt: skip


def _office(**search):
    raw = tomllib.loads(resolve_scenario_path("office").read_text(encoding="utf-8"))
    raw = copy.deepcopy(raw)
    raw["search"] = search
    return parse_scenario(raw, "office.toml")


def test_the_mission_config_holds_every_setting_with_its_declared_default():
    """MissionConfig extends the declaration: the same names and defaults, and the rates."""
    cfg = MissionConfig()
    for f in fields(type(DEFAULTS)):
        assert getattr(cfg, f.name) == getattr(DEFAULTS, f.name)
    assert {f.name for f in fields(MissionConfig)} - {f.name for f in fields(DEFAULTS)} == {
        "human_rates"
    }


@pytest.mark.parametrize("holder", [RunOptions, TrialSpec])
def test_runs_and_trials_name_the_settings_they_set_with_the_declared_defaults(holder):
    """A run's and a trial's settings are the declared ones: overrides default to None (the
    scenario's), the always-set ones to the declared default."""
    defaults = {f.name: f.default for f in fields(holder)}
    assert all(defaults[k] is None for k in RUN_OVERRIDES)
    assert all(defaults[k] == getattr(DEFAULTS, k) for k in RUN_SETTINGS)


def test_the_trial_csv_columns_are_unchanged():
    """TrialSpec's fields, in order, are the CSV's first columns; ``planner`` comes last, and
    only in a planned trial's row (bt/experiments/trials.py), so a flat trial's columns are the
    paper's experiments' as they were."""
    assert [f.name for f in fields(TrialSpec)] == [*TRIAL_COLUMNS, "planner"]
    row = run_trial(TrialSpec("t", "p", "apartment", seed=4, human_presence_prob=0.0))
    assert list(row)[: len(TRIAL_COLUMNS)] == TRIAL_COLUMNS and "planner" not in row


def test_an_empty_search_section_is_the_declared_defaults():
    """The bundled office sets no [search] key: its settings are the declaration's."""
    assert load_scenario("office").search == SearchSettings()


def test_the_search_section_reaches_the_mission_and_a_run_overrides_it():
    """Every [search] key is copied into the mission's config; a run's override wins, and
    None leaves the scenario's value."""
    s = _office(policy="heuristic", merge="trust", existence="exact", found_threshold=0.7,
                absent_threshold=0.95, travel_cost=0.3)  # fmt: skip
    cfg = mission_config(s, RunOptions(sim="grid"))
    for f in fields(SearchSettings):
        assert getattr(cfg, f.name) == getattr(s.search, f.name)
    assert cfg.policy == "heuristic" and cfg.travel_cost == 0.3
    cfg = mission_config(s, RunOptions(sim="grid", policy="random", reask_tv=None))
    assert cfg.policy == "random" and cfg.merge == "trust" and cfg.reask_tv is None


@pytest.mark.parametrize(
    ("search", "message"),
    [
        ({"policy": "oracle"}, "search.policy: Input should be"),
        ({"bogus": 1}, "search.bogus: unknown key"),
        ({"found_threshold": 1.0}, "search.found_threshold: Input should be less than 1"),
        ({"travel_cost": -0.1}, "search.travel_cost: Input should be greater than or equal"),
    ],
)
def test_the_declared_bounds_are_what_a_scenario_is_checked_against(search, message):
    """The bounds in the declaration's annotations refuse a bad [search] value, naming it."""
    with pytest.raises(ScenarioError, match=message):
        _office(**search)


def test_a_scenario_without_human_settings_gets_the_declared_defaults():
    """[human] left out: presence, entropy threshold and answer rates are the declaration's,
    and the simulated human's rates default to the same."""
    from asppomdp.settings import ANSWER_DEFAULTS
    from pomdp.human import HumanRates

    raw = tomllib.loads(resolve_scenario_path("office").read_text(encoding="utf-8"))
    raw.pop("human", None)
    human = parse_scenario(raw, "office.toml").human
    assert (human.presence_prob, human.entropy_threshold) == (
        DEFAULTS.human_presence_prob, DEFAULTS.entropy_threshold
    )  # fmt: skip
    assert (human.p_correct, human.p_unknown, human.p_wrong) == (
        ANSWER_DEFAULTS.correct, ANSWER_DEFAULTS.unknown, ANSWER_DEFAULTS.wrong
    )  # fmt: skip
    rates = HumanRates()
    assert (rates.correct, rates.unknown, rates.wrong) == (
        human.p_correct, human.p_unknown, human.p_wrong
    )  # fmt: skip
