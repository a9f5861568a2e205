"""A run's rows as they land, so that a stopped experiment resumes where it stopped.

``experiment --out DIR`` appends every finished trial to ``DIR/checkpoint.jsonl``, one JSON
object a line (``{"spec": {...}, "row": {...}}``, the row without the fields it shares with
the spec), flushed at once; ``experiment --resume --out
DIR`` reads it back and runs only the trials it lacks. A line stands for a trial when every
field of the trial's :class:`~bt.experiments.trials.TrialSpec` is equal in both, so a row of a
run with other settings (another seed, point or scenario) is never taken for one of this run.

A run stopped mid-write leaves a partial last line: it is dropped (that trial runs again), and
cut from the file when the resumed run appends its first row. Any other line that is not a row
(not UTF-8, not JSON, not a trial) or is a trial of another run (another experiment, seed or
setting) is an error naming the file and the line, and the file is left as it was: removing
the checkpoint at the end would lose that run's rows. The checkpoint is removed once the run's
CSV, summaries and plots are written.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Sequence
from dataclasses import asdict, astuple, fields
from pathlib import Path
from typing import Any, TextIO

from asppomdp.errors import AspPomdpError
from asppomdp.jsonio import plain
from bt.experiments.trials import TrialSpec

FILE = "checkpoint.jsonl"
_SPEC_FIELDS = tuple(f.name for f in fields(TrialSpec))


def spec_key(spec: TrialSpec) -> str:
    """The identity of a trial: every field of its spec, as JSON."""
    return json.dumps(astuple(spec))


def _key(spec: dict[str, Any]) -> str:
    return json.dumps([spec[name] for name in _SPEC_FIELDS])


class Checkpoint:
    """The rows of one run folder's checkpoint: read what an earlier run left, append new ones."""

    def __init__(self, folder: Path) -> None:
        self.path = folder / FILE
        self._fh: TextIO | None = None
        self._torn_at: int | None = None  # where a partial last row begins (load found one)

    def exists(self) -> bool:
        """Whether an earlier run left rows here (an error when the name is a folder's)."""
        if self.path.is_dir():
            raise AspPomdpError(f"{self.path}: a folder, not a checkpoint file")
        return self.path.is_file() and self.path.stat().st_size > 0

    def load(self, specs: Sequence[TrialSpec]) -> dict[str, dict[str, Any]]:
        """The rows of ``specs`` the checkpoint holds, by :func:`spec_key`. A line that is not
        a row, or a row of a trial not in ``specs``, raises an error naming the line."""
        if not self.exists():
            return {}
        wanted = {spec_key(s) for s in specs}
        done: dict[str, dict[str, Any]] = {}
        data = self.path.read_bytes()
        lines = data.splitlines(keepends=True)
        offset = 0
        for number, raw in enumerate(lines, start=1):
            entry = self._parse(raw, number, last=number == len(lines))
            if entry is None and number == len(lines) and not raw.endswith(b"\n"):
                self._torn_at = offset  # cut when this run appends (a row must start a line)
            offset += len(raw)
            if entry is None:
                continue
            key = _key(entry["spec"])
            if key not in wanted:
                raise AspPomdpError(f"{self.path}:{number}: {_not_this_run(entry['spec'], specs)}")
            row = {**entry["spec"], **entry["row"]}
            for name in entry["absent"]:
                row.pop(name, None)
            done[key] = row
        return done

    def _parse(self, raw: bytes, number: int, last: bool) -> dict[str, Any] | None:
        torn = last and not raw.endswith(b"\n")
        try:
            line = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            if torn:
                self._dropped(number)
                return None
            raise AspPomdpError(
                f"{self.path}:{number}: not UTF-8 text (byte {exc.start + 1} of the line); "
                "the file was left as it is"
            ) from None
        if not line.strip():
            return None
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            if torn:
                self._dropped(number)
                return None
            raise AspPomdpError(
                f"{self.path}:{number}: not a JSON row ({exc.msg}); the file was left as it is"
            ) from None
        spec = row.get("spec") if isinstance(row, dict) else None
        if not isinstance(spec, dict) or not isinstance(row.get("row"), dict):
            raise AspPomdpError(f"{self.path}:{number}: not a trial (no 'spec' and 'row')")
        missing = [n for n in _SPEC_FIELDS if n not in spec]
        if missing:
            raise AspPomdpError(f"{self.path}:{number}: spec has no {', '.join(missing[:3])}")
        absent = row.get("absent", [])
        if not isinstance(absent, list) or not all(isinstance(n, str) for n in absent):
            raise AspPomdpError(f"{self.path}:{number}: 'absent' is not a list of field names")
        return {"spec": spec, "row": row["row"], "absent": absent}

    def _dropped(self, number: int) -> None:
        print(f"{self.path}:{number}: partial last row dropped (the run stopped while writing "
              "it); that trial runs again", file=sys.stderr)  # fmt: skip

    def append(self, spec: TrialSpec, row: dict[str, Any]) -> None:
        """Add one finished trial, on disk before this returns."""
        if self._fh is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            if self._torn_at is not None:
                os.truncate(self.path, self._torn_at)
                self._torn_at = None
            self._fh = self.path.open("a", encoding="utf-8")
            if self._fh.tell() > 0 and not _ends_a_line(self.path):
                self._fh.write("\n")  # a whole last row that lost only its newline
        fields_ = asdict(spec)
        # the row repeats the spec's fields: keep only what the trial added or changed, and
        # name the fields it leaves out (a setting at its default, as the paper's rows have it)
        own = {k: v for k, v in row.items() if k not in fields_ or fields_[k] != v}
        line: dict[str, Any] = {"spec": fields_, "row": own}
        absent = [k for k in fields_ if k not in row]
        if absent:
            line["absent"] = absent
        self._fh.write(json.dumps(line, default=plain) + "\n")
        self._fh.flush()

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def remove(self) -> None:
        self.close()
        self.path.unlink(missing_ok=True)


def _ends_a_line(path: Path) -> bool:
    with path.open("rb") as fh:
        fh.seek(-1, os.SEEK_END)
        return fh.read(1) == b"\n"


def _not_this_run(spec: dict[str, Any], specs: Sequence[TrialSpec]) -> str:
    """Why a checkpoint row's spec is none of ``specs``: the first field whose value no trial
    of this run has."""
    for name in _SPEC_FIELDS:
        values = {json.dumps(getattr(s, name)) for s in specs}
        if json.dumps(spec[name]) not in values:
            ours = sorted(values)
            shown = ", ".join(ours[:4]) + (", ..." if len(ours) > 4 else "")
            return (
                f"a trial of another run ({name} {json.dumps(spec[name])}; this run's: {shown}); "
                "resume with the settings that run started with, or choose another --out"
            )
    return "a trial of another run (its settings match no trial of this one)"


def ordered(
    specs: Sequence[TrialSpec],
    done: dict[str, dict[str, Any]],
    remaining: Sequence[TrialSpec],
    new: Sequence[dict[str, Any]],
) -> list[dict[str, Any]]:
    """Every spec's row in spec order: from the checkpoint (``done``), or this run's rows
    ``new`` of the specs ``remaining``."""
    rows = dict(done)
    rows.update((spec_key(s), r) for s, r in zip(remaining, new, strict=True))
    return [rows[spec_key(s)] for s in specs]
