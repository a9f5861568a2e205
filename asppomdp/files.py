"""Writing a file so that a reader never sees it half written, even when several processes
(experiment workers, test workers) build the same cache entry at once: each writer fills its own
temporary file beside the target, then renames it over the target (atomic on POSIX)."""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


# new files get the mode ``open`` would give them (mkstemp's own is 0600)
_NEW_FILE_MODE = 0o666 & ~_umask()


def write_atomic(path: Path, data: bytes | str) -> Path:
    """Write ``data`` (text as UTF-8) to ``path`` through a temporary file of this writer's own
    in the same folder, then rename it over ``path``; return ``path``. Concurrent writers of the
    same path each succeed, and the last rename wins whole. A file that is replaced keeps its
    permission bits; a new one gets the umask's."""
    raw = data.encode("utf-8") if isinstance(data, str) else data
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as f:
            try:
                mode = path.stat().st_mode & 0o7777
            except FileNotFoundError:
                mode = _NEW_FILE_MODE
            os.fchmod(f.fileno(), mode)
            f.write(raw)
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise
    return path


__all__ = ["write_atomic"]
