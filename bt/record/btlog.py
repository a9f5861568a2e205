"""Groot2's replay log (``.btlog``), written as BehaviorTree.CPP 4's FileLogger2 lays it out,
and read back.

Layout (little-endian): the 18 bytes ``BTCPP4-FileLogger2``; a protocol byte (1); the XML's
length (int32) and the XML (:func:`bt.record.btcpp.tree_xml` with ``_uid`` and
``_fullpath``); the start time (int64 microseconds); then one 9-byte record per status
transition: microseconds since the start (6 bytes), the node's ``_uid`` (uint16) and its
status (uint8: 0 IDLE, 1 RUNNING, 2 SUCCESS, 3 FAILURE, 4 SKIPPED; py_trees' INVALID is IDLE).

Clock: the mission's, not the wall's, so the same seed writes the same bytes. The start time is
0 and one time unit is written as one second. After each tick, every behaviour whose status
changed since the last record gets one, and the root always does, all at the tick's time:
the mission's time units after the tick, or 1 µs after the previous tick's when the tick took
no time. So in these logs a timestamp is a tick (tick ``n`` is the ``n``-th timestamp); in a log
BT.CPP writes, each transition has its own.
"""

from __future__ import annotations

import struct
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

import py_trees
from py_trees.common import Status

from asppomdp.errors import AspPomdpError
from bt.record.btcpp import preorder, tree_xml
from bt.record.trace import TraceState

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
RECORD_BYTES = 9
STATUS_CODES = {"IDLE": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 3, "SKIPPED": 4}
STATUS_NAMES = {v: k for k, v in STATUS_CODES.items()}
_FROM_PY_TREES = {
    Status.INVALID: 0,
    Status.RUNNING: 1,
    Status.SUCCESS: 2,
    Status.FAILURE: 3,
}


class BtlogWriter:
    """Writes a ``.btlog`` as the tree ticks: call :meth:`after_tick` after each tick."""

    def __init__(self, stream: BinaryIO, root: py_trees.behaviour.Behaviour) -> None:
        self._stream = stream
        self._nodes = list(preorder(root))
        self._last = [Status.INVALID] * len(self._nodes)  # every node starts IDLE
        self._t_us = -1
        xml = tree_xml(root, uids=True).encode("utf-8")
        stream.write(MAGIC + bytes([PROTOCOL]) + struct.pack("<i", len(xml)) + xml)
        stream.write(struct.pack("<q", 0))

    def after_tick(self, root: py_trees.behaviour.Behaviour, time_units: float) -> None:
        t_us = max(round(time_units * 1_000_000), self._t_us + 1)
        self._t_us = t_us
        stamp = t_us.to_bytes(6, "little")
        out = bytearray()
        last = self._last
        for i, b in enumerate(self._nodes):
            status = b.status
            if status is not last[i] or i == 0:
                last[i] = status
                out += stamp + struct.pack("<HB", i + 1, _FROM_PY_TREES[status])
        self._stream.write(out)

    def close(self) -> None:
        self._stream.flush()


@dataclass(frozen=True)
class Btlog:
    """A ``.btlog`` read whole: its XML, start time and records ``(µs, uid, status code)``."""

    xml: str
    start_us: int
    records: list[tuple[int, int, int]]

    def nodes(self) -> list[dict[str, Any]]:
        """The main tree's nodes in XML order, as a trace lists them: id (``_uid`` - 1),
        name, type (the element), parent id and depth."""
        doc = ET.fromstring(self.xml)
        tree = doc.find("BehaviorTree")
        if tree is None:
            return []
        out: list[dict[str, Any]] = []

        def visit(el: ET.Element, parent: int | None, depth: int) -> None:
            me = int(el.get("_uid", len(out) + 1)) - 1
            out.append(
                {
                    "id": me,
                    "name": el.get("name", el.tag),
                    "type": el.tag,
                    "parent": parent,
                    "depth": depth,
                }
            )
            for child in el:
                visit(child, me, depth + 1)

        for el in tree:
            visit(el, None, 0)
        return out

    def ticks(self) -> list[tuple[int, dict[int, int]]]:
        """The records grouped by timestamp, in order: ``(µs, {uid: status code})``."""
        out: list[tuple[int, dict[int, int]]] = []
        for t, uid, code in self.records:
            if not out or out[-1][0] != t:
                out.append((t, {}))
            out[-1][1][uid] = code
        return out


def is_btlog(path: str | Path) -> bool:
    """Whether ``path`` is named ``*.btlog`` or opens with FileLogger2's header (False when
    unreadable: the trace reader then names the problem)."""
    if Path(path).suffix == ".btlog":
        return True
    try:
        with open(path, "rb") as fh:
            return fh.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


def read_btlog(path: str | Path) -> Btlog:
    """A ``.btlog`` file (errors name the file and what is wrong)."""
    p = Path(path)
    try:
        data = p.read_bytes()
    except OSError as exc:
        raise AspPomdpError(f"{p}: cannot read .btlog: {exc.strerror}") from None
    return parse_btlog(data, str(p))


def parse_btlog(data: bytes, name: str = ".btlog") -> Btlog:
    head = len(MAGIC) + 1 + 4
    if len(data) < head or not data.startswith(MAGIC):
        raise AspPomdpError(f"{name}: not a .btlog (no {MAGIC.decode()} header)")
    if data[len(MAGIC)] != PROTOCOL:
        raise AspPomdpError(f"{name}: .btlog protocol {data[len(MAGIC)]}, not {PROTOCOL}")
    (n,) = struct.unpack_from("<i", data, len(MAGIC) + 1)
    if n < 0 or len(data) < head + n + 8:
        raise AspPomdpError(f"{name}: .btlog cut short in its XML or start time")
    try:
        xml = data[head : head + n].decode("utf-8")
        ET.fromstring(xml)
    except (UnicodeDecodeError, ET.ParseError) as exc:
        raise AspPomdpError(f"{name}: the .btlog's XML does not parse: {exc}") from None
    (start,) = struct.unpack_from("<q", data, head + n)
    body = data[head + n + 8 :]
    if len(body) % RECORD_BYTES:
        raise AspPomdpError(
            f"{name}: .btlog records take {len(body)} bytes, not a multiple of {RECORD_BYTES}"
        )
    records = []
    for i in range(0, len(body), RECORD_BYTES):
        t = int.from_bytes(body[i : i + 6], "little")
        uid, code = struct.unpack_from("<HB", body, i + 6)
        records.append((t, uid, code))
    return Btlog(xml, start, records)


def btlog_state_at(path: str | Path, tick: int | None = None) -> TraceState:
    """The tree as a ``.btlog`` left it after its ``tick``-th timestamp (the last when None):
    every node's latest status, IDLE ones left out, as ``asppomdp replay`` shows a trace's."""
    log = read_btlog(path)
    ticks = log.ticks()
    if not ticks:
        raise AspPomdpError(f"{path}: the .btlog holds no transition")
    target = len(ticks) if tick is None else tick
    if not 1 <= target <= len(ticks):
        raise AspPomdpError(f"{path}: --tick {target} is outside the .btlog (1..{len(ticks)})")
    current: dict[int, int] = {}
    for _, changes in ticks[:target]:
        current.update(changes)
    statuses = {uid - 1: STATUS_NAMES.get(c, str(c)) for uid, c in current.items() if c != 0}
    return TraceState(target, log.nodes(), statuses, {})
