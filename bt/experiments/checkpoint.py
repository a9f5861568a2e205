"""A run's rows as they land, so that a stopped experiment resumes where it stopped.

``experiment --out DIR`` appends every finished trial to ``DIR/checkpoint.jsonl``, one JSON
object a line (``{"spec": {...}, "row": {...}}``, the row without the fields it shares with
the spec), flushed at once; ``experiment --resume --out
DIR`` reads it back and runs only the trials it lacks. A line stands for a trial when every
field of the trial's :class:`~bt.experiments.trials.TrialSpec` is equal in both, so a row of a
run with other settings (another seed, point or scenario) is never taken for one of this run.

A run stopped mid-write leaves a partial last line: it is dropped (that trial runs again). Any
other line that is not a row is an error naming the file and the line. The checkpoint is
removed once the run's CSV, summaries and plots are written.
"""

from __future__ import annotations

import json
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

    def exists(self) -> bool:
        return self.path.is_file() and self.path.stat().st_size > 0

    def load(self, specs: Sequence[TrialSpec]) -> dict[str, dict[str, Any]]:
        """The rows of ``specs`` the checkpoint holds, by :func:`spec_key`; rows of other trials
        are left out (and counted on stderr)."""
        if not self.path.is_file():
            return {}
        wanted = {spec_key(s) for s in specs}
        done: dict[str, dict[str, Any]] = {}
        other = 0
        lines = self.path.read_text(encoding="utf-8").splitlines(keepends=True)
        for number, line in enumerate(lines, start=1):
            entry = self._parse(line, number, last=number == len(lines))
            if entry is None:
                continue
            key = _key(entry["spec"])
            if key in wanted:
                done[key] = {**entry["spec"], **entry["row"]}
            else:
                other += 1
        if other:
            print(f"{self.path}: {other} rows of other trials left out", file=sys.stderr)
        return done

    def _parse(self, line: str, number: int, last: bool) -> dict[str, dict[str, Any]] | None:
        if not line.strip():
            return None
        try:
            row = json.loads(line)
        except json.JSONDecodeError as exc:
            if last and not line.endswith("\n"):
                print(f"{self.path}:{number}: partial last row dropped (the run stopped while "
                      "writing it); that trial runs again", file=sys.stderr)  # fmt: skip
                return None
            raise AspPomdpError(f"{self.path}:{number}: not a JSON row ({exc.msg})") from None
        spec = row.get("spec") if isinstance(row, dict) else None
        if not isinstance(spec, dict) or not isinstance(row.get("row"), dict):
            raise AspPomdpError(f"{self.path}:{number}: not a trial (no 'spec' and 'row')")
        missing = [n for n in _SPEC_FIELDS if n not in spec]
        if missing:
            raise AspPomdpError(f"{self.path}:{number}: spec has no {', '.join(missing[:3])}")
        return {"spec": spec, "row": row["row"]}

    def append(self, spec: TrialSpec, row: dict[str, Any]) -> None:
        """Add one finished trial, on disk before this returns."""
        if self._fh is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            self._fh = self.path.open("a", encoding="utf-8")
        fields_ = asdict(spec)
        # the row repeats the spec's fields: keep only what the trial added or changed
        own = {k: v for k, v in row.items() if k not in fields_ or fields_[k] != v}
        line = {"spec": fields_, "row": own}
        self._fh.write(json.dumps(line, default=plain) + "\n")
        self._fh.flush()

    def close(self) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None

    def remove(self) -> None:
        self.close()
        self.path.unlink(missing_ok=True)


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
