"""What the distribution installs: its packages, the URDFs as package data, its entry points."""

from __future__ import annotations

import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
import tomllib

from robot.bullet.assets import urdf_dir
from robot.bullet.paths import packaged_urdf_dir
from tests.conftest import REPO

PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text(encoding="utf-8"))
TOP_LEVEL = ("asppomdp", "reasoning", "pomdp", "robot", "bt", "scenarios")


def _package_folders() -> set[str]:
    found = set()
    for top in TOP_LEVEL:
        for init in (REPO / top).rglob("__init__.py"):
            found.add(".".join(init.parent.relative_to(REPO).parts))
    return found


def test_the_package_list_names_every_package_folder():
    """pyproject.toml lists its packages by hand (to map asppomdp.urdf): none is left out."""
    listed = set(PYPROJECT["tool"]["setuptools"]["packages"])
    assert listed == _package_folders() | {"asppomdp.urdf"}
    assert PYPROJECT["tool"]["setuptools"]["package-dir"] == {"asppomdp.urdf": "urdf"}


def test_no_data_files_and_the_entry_points_are_the_projects():
    setuptools = PYPROJECT["tool"]["setuptools"]
    assert "data-files" not in setuptools
    assert PYPROJECT["project"]["entry-points"]["pytest11"] == {
        "asppomdp": "asppomdp.pytest_plugin"
    }
    assert PYPROJECT["project"]["scripts"] == {"asppomdp": "bt.cli.main:main"}


def test_the_urdfs_are_read_as_package_data():
    assert packaged_urdf_dir() == (REPO / "urdf").resolve()
    assert urdf_dir() == packaged_urdf_dir()


def test_a_source_checkout_on_the_path_reads_its_own_urdf_folder(monkeypatch):
    """With the checkout's own ``asppomdp/`` first on the path (``python -m pytest`` in the
    repository beside a non-editable install), ``asppomdp.urdf`` does not import: the
    checkout's ``urdf/`` is read instead."""
    import importlib.resources

    def missing(name):
        raise ModuleNotFoundError(f"No module named {name!r}")

    monkeypatch.setattr(importlib.resources, "files", missing)
    assert packaged_urdf_dir() == (REPO / "urdf").resolve()
    assert (packaged_urdf_dir() / "robot.urdf").is_file()


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "-w", str(out), str(REPO)],
        check=True,
        capture_output=True,
    )
    (whl,) = out.glob("asppomdp-*.whl")
    return whl


def test_the_wheel_ships_models_assets_and_encodings(wheel):
    """A built wheel holds every URDF and mesh, the viewer's assets, the ASP encoding, the
    sensing model and the bundled scenarios, and installs only the project's top-level names."""
    names = set(zipfile.ZipFile(wheel).namelist())
    urdfs = {f"asppomdp/urdf/objects/{p.name}" for p in (REPO / "urdf" / "objects").iterdir()}
    assert urdfs and urdfs <= names
    assert "asppomdp/urdf/robot.urdf" in names
    for needed in (
        "bt/record/viewer_assets/viewer.html",
        "reasoning/asp/kb.lp",
        "scenarios/office.toml",
        "asppomdp/py.typed" if (REPO / "asppomdp" / "py.typed").exists() else "asppomdp/api.py",
    ):
        assert needed in names, needed
    assert any(n.startswith("pomdp/data/") and n.endswith(".json") for n in names)
    tops = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert tops == set(TOP_LEVEL)
