"""The exact JSON default shared by command output and experiment checkpoints."""

from __future__ import annotations

import json

import numpy as np
import pytest

from asppomdp.jsonio import plain


def test_numpy_and_containers_become_plain_json():
    doc = {"n": np.int64(3), "x": np.float32(0.5), "a": np.arange(3), "s": {2}, "t": (1, 2)}
    back = json.loads(json.dumps(doc, default=plain))
    assert back == {"n": 3, "x": 0.5, "a": [0, 1, 2], "s": [2], "t": [1, 2]}
    assert type(back["n"]) is int


def test_anything_else_is_refused():
    with pytest.raises(TypeError, match="not JSON serialisable: object"):
        json.dumps({"o": object()}, default=plain)
