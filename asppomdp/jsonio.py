"""The ``default=`` of ``json.dump`` for the project's exact JSON (command output, checkpoints):
NumPy scalars and arrays become plain numbers and lists, sets and tuples lists; anything else is
refused. (The trace, which summarises arrays, has its own: ``bt.record.trace``.) And the reading
of a JSON-lines file a user names (traces, calibration records)."""

from __future__ import annotations

import json
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

from asppomdp.errors import AspPomdpError


def plain(obj: Any) -> Any:
    """``obj`` as JSON-ready Python, or ``TypeError``."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (set, frozenset, tuple)):
        return list(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


def json_lines(lines: Iterable[str], where: str) -> Iterator[tuple[int, Any]]:
    """``(line number, value)`` of each line that is not blank; a line that is not JSON raises
    :class:`AspPomdpError` ``"{where}: line N: not JSON: ..."``."""
    for i, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            yield i, json.loads(line)
        except json.JSONDecodeError as exc:
            raise AspPomdpError(f"{where}: line {i}: not JSON: {exc.msg}") from None
