"""The pytest plugin: each [[expect]] table of a scenario file under the configured folders is a
test item; a failure reports the measured value against the bound and the run folder."""

from __future__ import annotations

import ast
import importlib.util
import json
import re
import subprocess
import sys
from importlib.metadata import entry_points
from pathlib import Path

import bt.check.record
import bt.runner
from tests.bt.check.worlds import FAILING, PASSING, write_world

pytest_plugins = ["pytester"]

# imported here, so the in-process runs below find numpy and clingo loaded: pytester drops the
# modules a run imports when it ends, and numpy cannot be loaded twice in one process
_LOADED = (bt.check.record, bt.runner)


def _project(pytester, *tables: str, ini: str = "asppomdp_scenarios = worlds") -> Path:
    pytester.makeini(f"[pytest]\n{ini}\n")
    return write_world(pytester.mkdir("worlds"), *tables)


def test_entry_point_is_registered():
    """The installed distribution declares the plugin as pytest11 entry point `asppomdp`."""
    (ep,) = [e for e in entry_points(group="pytest11") if e.name == "asppomdp"]
    assert ep.value == "asppomdp.pytest_plugin"


def test_the_entry_point_imports_nothing_of_the_project():
    """Loading the plugin, as every pytest run in the environment does, imports only pytest and
    the standard library: none of the project's packages, numpy or clingo."""
    code = (
        "import sys, asppomdp.pytest_plugin; "
        "print(sorted(m for m in sys.modules if m.split('.')[0] in "
        "{'bt', 'robot', 'pomdp', 'reasoning', 'numpy', 'clingo', 'pybullet'}))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
    assert {m for m in _modules_of("asppomdp.pytest_plugin") if m.startswith("asppomdp.")} == set()


def _modules_of(name: str) -> set[str]:
    """The modules ``name`` imports at its top level (not inside functions)."""
    tree = ast.parse(Path(importlib.util.find_spec(name).origin).read_text(encoding="utf-8"))
    found = set()
    for node in tree.body:
        if isinstance(node, ast.Import):
            found.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module)
    return found


def test_passing_and_failing_expectations(pytester):
    """One item per table: the passing one passes, the failing one fails with each bound
    against what was measured, the runs that missed and the run folder."""
    _project(pytester, PASSING, FAILING)
    result = pytester.runpytest("-v")
    result.assert_outcomes(passed=1, failed=1)
    result.stdout.fnmatch_lines(
        [
            "*worlds/tiny.toml::finds the monitor PASSED*",
            "*worlds/tiny.toml::too fast FAILED*",
            "*tiny.toml too fast (grid seeds 1-2): success 0/2 = 0.00 < 1.00",
            "*time_units <= 1: 0/2 (max *)",
            "*seed 1 (monitor1): time_units * > 1*",
            "*run folder: *",
        ]
    )
    text = result.stdout.str()
    folder = Path(re.search(r"run folder: (\S+)", text)[1])
    runs = [json.loads((folder / f"seed-{s}" / "outcome.json").read_text()) for s in (1, 2)]
    worst = max(r["time_units"] for r in runs)
    assert f"time_units <= 1: 0/2 (max {round(worst, 2):g})" in text


def test_folders_outside_testpaths_are_collected(pytester):
    """With testpaths, the configured folders are collected too; naming paths runs only them."""
    _project(pytester, PASSING, ini="testpaths = tests\nasppomdp_scenarios = worlds")
    pytester.mkdir("tests")
    pytester.makepyfile(**{"tests/test_one": "def test_one():\n    pass\n"})
    result = pytester.runpytest("--collect-only", "-q")
    result.stdout.fnmatch_lines(["tests/test_one.py::test_one", "worlds/tiny.toml::finds*"])
    result = pytester.runpytest("--collect-only", "-q", "tests")
    assert "tiny.toml" not in result.stdout.str()


def test_files_outside_the_folders_only_when_named(pytester):
    """A scenario file outside the configured folders is collected when named on the command
    line, and not otherwise."""
    pytester.makeini("[pytest]\n")
    world = write_world(pytester.path, PASSING)
    assert "tiny.toml" not in pytester.runpytest("--collect-only", "-q").stdout.str()
    result = pytester.runpytest(str(world), "--asppomdp-out", str(pytester.path / "runs"))
    result.assert_outcomes(passed=1)
    assert (pytester.path / "runs" / "tiny" / "expect-0" / "seed-2" / "outcome.json").is_file()


def test_malformed_table_is_a_collection_error_naming_the_key(pytester):
    """A bad table fails collection with the file and key, and nothing runs."""
    _project(pytester, PASSING, '\n[[expect]]\nsim = "grid"\nseeds = "5-1"\noutcome = "found"\n')
    result = pytester.runpytest()
    assert result.ret == 2
    result.stdout.fnmatch_lines(["*tiny.toml: expect[[]1[]].seeds: range '5-1' ends before*"])
    result.assert_outcomes(errors=1)


def test_bullet_expectations_are_marked_slow(pytester):
    """PyBullet tables carry the slow marker, so `-m "not slow"` leaves them out."""
    bullet = '\n[[expect]]\nname = "drives"\nsim = "bullet"\nseeds = [1]\noutcome = "found"\n'
    _project(pytester, PASSING, bullet)
    result = pytester.runpytest("--collect-only", "-q", "-m", "not slow", "--strict-markers")
    result.stdout.fnmatch_lines(["worlds/tiny.toml::finds the monitor", "*1 deselected*"])
    assert "drives" not in result.stdout.str()
