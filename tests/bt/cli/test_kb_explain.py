"""``asppomdp kb --explain``: the climb-stairs default from a scenario's rule file, bad atoms."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from bt.cli.main import main
from tests.bt.cli.test_kb import RULES, SCENARIO


@pytest.fixture
def scenario(tmp_path: Path) -> Path:
    shutil.copy(RULES, tmp_path / "climbstairs.lp")
    path = tmp_path / "two.toml"
    path.write_text(SCENARIO)
    return path


def test_explain_peoplebot_and_nao(scenario: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The default for peoplebot (as JSON), nothing for nao (as text)."""
    assert main(["kb", str(scenario), "--explain=-clmbstair(peoplebot)", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)["explain"]
    assert doc["holds"] and doc["rules"][0]["kind"] == "default"
    assert doc["rules"][0]["because"][0]["atom"] == "robot(peoplebot)"
    assert main(["kb", str(scenario), "--explain", "clmbstair(nao)"]) == 0
    assert "no rule applies" in capsys.readouterr().out


def test_explain_a_scenario_fact(scenario: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """The scenario's closed office is a told fact with source scenario."""
    assert main(["kb", str(scenario), "--explain=-holds(accessible(office),1)"]) == 0
    out = capsys.readouterr().out
    assert "is a told fact (scenario, step 1, confidence 1.00)" in out


@pytest.mark.parametrize("atom", ["a. b :- c", "X", "p("])
def test_bad_atom_exits_2(scenario: Path, atom: str, capsys: pytest.CaptureFixture[str]) -> None:
    """Program text or a variable is refused before the KB is built."""
    assert main(["kb", str(scenario), "--explain", atom]) == 2
    assert "--explain" in capsys.readouterr().err
