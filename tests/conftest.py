"""Suite-wide fixtures: a clean py_trees blackboard per test and the bundled scenarios."""

from __future__ import annotations

import importlib.util
import os
from pathlib import Path
from types import ModuleType

import pytest

REPO = Path(__file__).resolve().parent.parent
SCENARIOS = REPO / "scenarios"


def files_of(folder: Path) -> dict[str, tuple[bytes, int]]:
    """Every file and folder under ``folder``: a file's bytes and modification time (what a
    refused command must leave as it was; a new folder shows too)."""
    return {
        p.relative_to(folder).as_posix(): (p.read_bytes(), p.stat().st_mtime_ns)
        if p.is_file()
        else (b"", 0)
        for p in sorted(folder.rglob("*"))
    }


def load_script(name: str, folder: str = "scripts") -> ModuleType:
    """``scripts/NAME.py`` (or ``FOLDER/NAME.py``) as a module: the scripts and benchmarks
    are not packages."""
    spec = importlib.util.spec_from_file_location(name, REPO / folder / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(autouse=True)
def _clear_blackboard():
    """py_trees keeps blackboard storage on the class; clear it so tests don't leak state."""
    try:
        import py_trees
    except ImportError:  # pragma: no cover
        yield
        return
    py_trees.blackboard.Blackboard.clear()
    yield
    py_trees.blackboard.Blackboard.clear()


@pytest.fixture
def office_path() -> Path:
    return SCENARIOS / "office.toml"


def pytest_configure(config):
    """The asppomdp plugin (asppomdp/pytest_plugin.py) comes from its pytest11 entry point once the
    package is installed; with entry points off (PYTEST_DISABLE_PLUGIN_AUTOLOAD) it is
    registered here, so the scenario files' [[expect]] tables are still collected."""
    import asppomdp.pytest_plugin as plugin

    pm = config.pluginmanager
    if not pm.is_registered(plugin) and not pm.is_blocked("asppomdp"):
        pm.register(plugin, "asppomdp")


MAX_WORKERS = 4


def pytest_xdist_auto_num_workers(config):
    """``-n auto``: one worker a core this process may use, at most ``MAX_WORKERS`` (each
    worker builds PyBullet worlds and, on a cold cache, fits the models it needs itself)."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    return max(1, min(MAX_WORKERS, cores))
