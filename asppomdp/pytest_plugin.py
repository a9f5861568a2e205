"""A pytest plugin: every ``[[expect]]`` table of a scenario file is a test item.

Registered through the ``pytest11`` entry point ``asppomdp`` (so ``pip install asppomdp`` brings
it). It collects the ``*.toml`` files that hold ``[[expect]]`` tables under the folders named by
the ini option ``asppomdp_scenarios`` (relative to the ini file), and any such file named on the
command line. When pytest runs its ``testpaths`` (no paths given), those folders are collected
too, even outside the testpaths. An item runs its expectation's seeds as ``asppomdp check``
does (``bt/check``) and writes its run folders under pytest's temporary folder, or under
``--asppomdp-out DIR``; a failure reports each bound against what was measured, the runs that
missed and their folders. PyBullet expectations are marked ``slow``.

Only the standard library and pytest are imported until a scenario file is collected, so the
plugin costs nothing to a suite that has none.
"""

from __future__ import annotations

import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

import pytest

INI = "asppomdp_scenarios"
_OUT_KEY = pytest.StashKey[Path]()


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addini(
        INI,
        "folders whose scenario files' [[expect]] tables are collected as tests",
        type="paths",
        default=[],
    )
    group = parser.getgroup("asppomdp", "asppomdp scenario expectations")
    group.addoption(
        "--asppomdp-out",
        metavar="DIR",
        help="write the expectations' run folders here (default: pytest's temporary folder)",
    )


def _folders(config: pytest.Config) -> list[Path]:
    return [Path(p).resolve() for p in config.getini(INI)]


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "slow: long PyBullet missions (asppomdp expectations)")
    source = getattr(config, "args_source", None)
    if source != pytest.Config.ArgsSource.TESTPATHS:
        return
    args = [Path(a).resolve() for a in config.args]
    for folder in _folders(config):
        inside = any(a == folder or a in folder.parents for a in args)
        if folder.is_dir() and not inside:
            config.args.append(str(folder))


def pytest_collect_file(file_path: Path, parent: pytest.Collector) -> pytest.Collector | None:
    if file_path.suffix != ".toml":
        return None
    path = file_path.resolve()
    named = parent.session.isinitpath(file_path)
    if not named and not any(f in path.parents for f in _folders(parent.config)):
        return None
    try:
        text = file_path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return ScenarioFile.from_parent(parent, path=file_path)  # reports the error
    if "expect" not in text:  # cheap: most files of a scenario folder hold no tables
        return None
    return ScenarioFile.from_parent(parent, path=file_path)


class ScenarioFile(pytest.File):
    """A scenario file: checked when collected (a bad table is a collection error naming its
    key), one item per ``[[expect]]`` table."""

    def collect(self) -> Any:
        import tomllib

        from asppomdp.errors import AspPomdpError
        from bt.check.runs import load_files

        try:
            raw = tomllib.loads(self.path.read_text(encoding="utf-8"))
            if "expect" not in raw:
                return
            (sf,) = load_files([str(self.path)])
        except tomllib.TOMLDecodeError as exc:
            raise self.CollectError(f"{self.path}: toml: not valid TOML: {exc}") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise self.CollectError(f"{self.path}: file: cannot read: {exc}") from None
        except AspPomdpError as exc:
            raise self.CollectError(str(exc)) from None
        for e in sf.scenario.expectations:
            item = ExpectationItem.from_parent(self, name=e.label, scenario_file=sf, expectation=e)
            if e.sim == "bullet":
                item.add_marker(pytest.mark.slow)
            yield item


class ExpectationFailed(Exception):
    """An expectation that its runs did not meet (the report is the result's)."""

    def __init__(self, result: Any) -> None:
        super().__init__(result.success_text())
        self.result = result


class ExpectationItem(pytest.Item):
    """One ``[[expect]]`` table: its seeds run in this process, then it is judged."""

    def __init__(self, *, scenario_file: Any, expectation: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.scenario_file = scenario_file
        self.expectation = expectation

    def runtest(self) -> None:
        from bt.check.runs import Plan, execute

        sf = replace(self.scenario_file, out_dir=self._out_dir())
        (result,) = execute(Plan([sf], [(sf, self.expectation, True)]))
        self.user_properties.append(("run_folder", result.run_dir))
        self.user_properties.append(("measured", result.measured_text()))
        if result.status == "fail":
            raise ExpectationFailed(result)

    def _out_dir(self) -> Path:
        config = self.config
        base = config.stash.get(_OUT_KEY, None)
        if base is None:
            given = config.getoption("asppomdp_out")
            if given:
                base = Path(given)
            else:  # pytest's own temporary folder, kept for its last three sessions
                factory = getattr(config, "_tmp_path_factory", None)
                if factory is not None:
                    base = factory.mktemp("asppomdp-runs", numbered=True)
                else:
                    base = Path(tempfile.mkdtemp(prefix="asppomdp-runs-"))
            config.stash[_OUT_KEY] = base
        rel = self.path.resolve()
        try:
            rel = rel.relative_to(config.rootpath.resolve())
        except ValueError:
            pass
        return base / "-".join(rel.with_suffix("").parts[-3:])

    def repr_failure(self, excinfo: pytest.ExceptionInfo[BaseException], style: Any = None) -> Any:
        if isinstance(excinfo.value, ExpectationFailed):
            from bt.check.report import failure_text

            return failure_text(excinfo.value.result)
        return super().repr_failure(excinfo, style=style)

    def reportinfo(self) -> tuple[Path, int | None, str]:
        e = self.expectation
        return self.path, None, f"{self.path.name}::{e.label} ({e.sim}, seeds {e.seeds_text})"
