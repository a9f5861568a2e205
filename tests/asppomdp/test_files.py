"""write_atomic: whole files for readers, and writers of one path that do not trip each other
(the model, label and studio caches are built by several workers at once on a cold cache)."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import pytest

from asppomdp.files import write_atomic


def test_writes_text_and_bytes_and_leaves_no_temporary_file(tmp_path):
    a = write_atomic(tmp_path / "sub" / "a.txt", "λ = 0.5\n")
    assert a.read_text(encoding="utf-8") == "λ = 0.5\n"
    write_atomic(a, b"\x00\x01")
    assert a.read_bytes() == b"\x00\x01"
    assert sorted(p.name for p in a.parent.iterdir()) == ["a.txt"]


def test_a_new_file_gets_the_umask_mode_and_a_replaced_one_keeps_its_own(tmp_path):
    mask = os.umask(0o022)
    try:
        import importlib

        import asppomdp.files as files

        importlib.reload(files)  # the module reads the umask once, at import
        new = files.write_atomic(tmp_path / "new.txt", "x")
        assert new.stat().st_mode & 0o777 == 0o644
        old = tmp_path / "old.txt"
        old.write_text("x")
        old.chmod(0o600)
        files.write_atomic(old, "y")
        assert old.stat().st_mode & 0o777 == 0o600 and old.read_text() == "y"
    finally:
        os.umask(mask)
        importlib.reload(files)


def test_concurrent_writers_of_one_path_all_succeed(tmp_path):
    path = tmp_path / "cache" / "entry.bin"
    errors: list[BaseException] = []
    start = threading.Barrier(8)

    def writer(k: int) -> None:
        start.wait()
        try:
            for _ in range(50):
                write_atomic(path, bytes([k]) * 4096)
        except BaseException as e:  # collected: an assert in a thread would be lost
            errors.append(e)

    threads = [threading.Thread(target=writer, args=(k,)) for k in range(8)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    data = path.read_bytes()
    assert len(data) == 4096 and len(set(data)) == 1  # one writer's whole file
    assert [p.name for p in path.parent.iterdir()] == ["entry.bin"]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    path = tmp_path / "a.txt"
    path.write_text("old")
    with pytest.raises(TypeError):
        write_atomic(path, 3)  # type: ignore[arg-type]
    assert path.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["a.txt"]


def test_label_textures_built_at_once_by_many_writers(tmp_path, monkeypatch):
    """The cold-cache race a parallel test run hit: writers of one label PNG used one temporary
    name, so all but the first rename failed."""
    from robot.bullet.labels import label_texture_path, model_of

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    model = model_of("scanner", 0)
    errors: list[BaseException] = []
    paths: list[Path] = []

    def build(name: str, start: threading.Barrier) -> None:
        start.wait()
        try:
            paths.append(label_texture_path(name, model))
        except BaseException as e:
            errors.append(e)

    for k in range(12):  # a fresh label each round: every round races on an empty entry
        start = threading.Barrier(6)
        threads = [
            threading.Thread(target=build, args=(f"scanner-race-{k}", start)) for _ in range(6)
        ]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
    assert errors == [] and len(set(paths)) == 12
    import cv2

    assert all(cv2.imread(str(p)) is not None for p in set(paths))
    assert sorted(p.name for p in paths[0].parent.iterdir()) == sorted({p.name for p in paths})
