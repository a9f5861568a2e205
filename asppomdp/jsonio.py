"""The ``default=`` of ``json.dump`` for the project's exact JSON (command output, checkpoints):
NumPy scalars and arrays become plain numbers and lists, sets and tuples lists; anything else is
refused. (The trace, which summarises arrays, has its own: ``bt.record.trace``.)"""

from __future__ import annotations

from typing import Any

import numpy as np


def plain(obj: Any) -> Any:
    """``obj`` as JSON-ready Python, or ``TypeError``."""
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, (set, frozenset, tuple)):
        return list(obj)
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")
