"""[[expect]] tables of scenario files: read into Expectation values, refused naming the key."""

from __future__ import annotations

import pytest
import tomllib

from asppomdp.errors import ScenarioError
from robot.scenario.expect import parse_kb_atom, parse_seeds
from robot.scenario.load import load_scenario, parse_scenario
from tests.conftest import SCENARIOS

NAMES = {"object": {"printer1"}, "class": {"printer", "imaging"}, "room": {"lab", "office"}}


def test_bundled_scenarios_carry_grid_and_bullet_expectations():
    """Every bundled scenario states what grid runs must show; one states a PyBullet run."""
    sims = []
    for path in sorted(SCENARIOS.glob("*.toml")):
        exp = load_scenario(path).expectations
        assert any(e.sim == "grid" for e in exp), path.name
        sims += [e.sim for e in exp]
    assert "bullet" in sims


def test_tables_become_expectations():
    """Keys are read as written; min_success defaults to every seed."""
    raw = tomllib.loads((SCENARIOS / "office.toml").read_text())
    raw["expect"] = [
        {"sim": "grid", "seeds": "4-6", "outcome": "found", "max_time_units": 50},
        {"sim": "bullet", "seeds": [9, 3], "target": "absent:printer", "outcome": "absent",
         "policy": "heuristic", "merge": "none", "kb_holds": ["-exists(printer,lab)"],
         "min_success": 0.5, "name": "no printer"},
    ]  # fmt: skip
    a, b = parse_scenario(raw, "office.toml").expectations
    assert (a.seeds, a.seeds_text, a.min_success, a.label) == ((4, 5, 6), "4-6", 1.0, "expect[0]")
    assert a.bounds() == {"outcome": "found", "max_time_units": 50.0, "min_success": 1.0}
    assert (b.seeds, b.target, b.policy, b.merge, b.label) == (
        (9, 3), "absent:printer", "heuristic", "none", "no printer"
    )  # fmt: skip
    assert [k.text for k in b.kb_holds] == ["-exists(printer,lab)"]


def test_a_scenario_without_tables_has_no_expectations():
    raw = tomllib.loads((SCENARIOS / "office.toml").read_text())
    raw.pop("expect")
    assert parse_scenario(raw, "office.toml").expectations == ()


def test_two_tables_with_one_name_are_refused():
    raw = tomllib.loads((SCENARIOS / "office.toml").read_text())
    raw["expect"] = [{"sim": "grid", "seeds": [1], "outcome": "found", "name": "x"}] * 2
    with pytest.raises(ScenarioError, match=r"expect\[1\]\.name: 'x' already names expect\[0\]"):
        parse_scenario(raw, "office.toml")


@pytest.mark.parametrize(
    "value, seeds", [("3-5", (3, 4, 5)), (" 7 - 7 ", (7,)), ([2, 0, 9], (2, 0, 9))]
)
def test_seeds(value, seeds):
    """A range (both ends in) or a list, in its order."""
    assert parse_seeds(value, "f", "seeds")[0] == seeds


@pytest.mark.parametrize(
    "text, fluent, shown",
    [
        ("-accessible(lab)", True, "-accessible(lab)"),
        (" in( printer1 , office ) ", True, "in(printer1,office)"),
        ("exists(imaging,lab)", True, "exists(imaging,lab)"),
        ("holds(in(printer1,lab),1)", False, "holds(in(printer1,lab),1)"),
        ("-clmbstair(peoplebot)", False, "-clmbstair(peoplebot)"),
    ],
)
def test_kb_atoms(text, fluent, shown):
    """Fluents are checked at the KB's last step; other atoms against the answer set."""
    atom = parse_kb_atom(text, "f", "kb_holds[0]", NAMES)
    assert atom.fluent is fluent and str(atom.symbol) == shown
    if fluent:
        assert str(atom.holds_at(4)).endswith(",4)") and str(atom.holds_at(4)).count("holds") == 1


def test_seed_text_of_a_command_line():
    """``--seeds``: a range or a list; anything else is a ScenarioError naming the option."""
    from robot.scenario.expect import parse_seed_text

    assert parse_seed_text("100-102") == (100, 101, 102)
    assert parse_seed_text("3,1,2") == (3, 1, 2)
    for bad in ("1,x", "5-2", "1,1", ""):
        with pytest.raises(ScenarioError, match="--seeds"):
            parse_seed_text(bad)
