"""BehaviorTree.CPP in tests: its bindings (or a skip saying why), a factory with stub leaves,
the XML BT.CPP itself writes, a Groot2 client, and a .btlog reader written from the format
(independent of bt.record.btlog's)."""

from __future__ import annotations

import gc
import socket
import struct
import time
import xml.etree.ElementTree as ET
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest

SKIP_REASON = (
    "behaviortreepy (BehaviorTree.CPP v4's bindings) does not import here: it ships a CPython 3.11 "
    "manylinux x86_64 wheel only, so the BT.CPP and Groot2 tests cannot run here"
)


def behaviortreepy() -> Any:
    """The bindings, or skip the test with the reason."""
    return pytest.importorskip("behaviortreepy", reason=SKIP_REASON, exc_type=ImportError)


def factory_for(bt: Any, xml: str, status: Callable[[Any], Any]) -> Any:
    """A factory with every node type of ``xml``'s TreeNodesModel registered, each a stub
    returning ``status(node)`` (and nothing else registered)."""
    factory = bt.BehaviorTreeFactory()
    models = ET.fromstring(xml).find("TreeNodesModel")
    assert models is not None
    for model in models:
        node_id = model.get("ID")
        if model.tag == "Action":
            factory.register_simple_stateful_action(node_id, status, status)
        elif model.tag == "Condition":
            factory.register_simple_condition(node_id, status)
        elif model.tag == "Decorator":
            factory.register_simple_decorator(node_id, lambda _child, node: status(node))
    return factory


def file_logger_bytes(bt: Any, tree: Any, path: Path, tick: Callable[[], None]) -> bytes:
    """The .btlog BT.CPP's FileLogger2 writes for ``tree`` while ``tick()`` runs."""
    logger = bt.FileLogger(tree, str(path))
    tick()
    time.sleep(0.05)  # its writer thread drains its queue every 10 ms
    logger.flush()
    del logger
    gc.collect()
    return path.read_bytes()


@dataclass
class Log:
    magic: bytes
    protocol: int
    xml_length: int
    xml: str
    start_us: int
    records: list[tuple[int, int, int]]
    size: int


def read_log(data: bytes) -> Log:
    """FileLogger2's layout: 18-byte magic, protocol byte, int32 length, XML, int64 start µs,
    9-byte records (6-byte µs, uint16 uid, uint8 status), little-endian."""
    magic, protocol = data[:18], data[18]
    (n,) = struct.unpack("<i", data[19:23])
    xml = data[23 : 23 + n].decode()
    (start,) = struct.unpack("<q", data[23 + n : 31 + n])
    body = data[31 + n :]
    assert len(body) % 9 == 0, len(body)
    records = [
        (int.from_bytes(body[i : i + 6], "little"), *struct.unpack("<HB", body[i + 6 : i + 9]))
        for i in range(0, len(body), 9)
    ]
    return Log(magic, protocol, n, xml, start, records, len(data))


def main_tree_nodes(xml: str) -> list[tuple[str, str, str | None]]:
    """(element, name, _uid) of every node of the XML's first BehaviorTree, in document order."""
    tree = ET.fromstring(xml).find("BehaviorTree")
    assert tree is not None
    return [(el.tag, el.get("name", ""), el.get("_uid")) for el in tree.iter() if el is not tree]


def free_port_pair() -> int:
    """A port whose next one is free too (Groot2's publisher binds both)."""
    for _ in range(50):
        with socket.socket() as a:
            a.bind(("127.0.0.1", 0))
            port = a.getsockname()[1]
            if port >= 65535:
                continue
            with socket.socket() as b:
                try:
                    b.bind(("127.0.0.1", port + 1))
                except OSError:
                    continue
            return port
    raise RuntimeError("no free pair of ports")


class GrootClient:
    """Groot2's side of the protocol: a ZMQ REQ socket sending 6-byte request headers
    (protocol 2, request type, uint32 id) and reading multipart replies."""

    def __init__(self, port: int) -> None:
        import zmq

        self.ctx = zmq.Context()
        self.sock = self.ctx.socket(zmq.REQ)
        self.sock.setsockopt(zmq.RCVTIMEO, 5000)
        self.sock.setsockopt(zmq.LINGER, 0)
        self.sock.connect(f"tcp://127.0.0.1:{port}")
        self.next_id = 1000

    def request(self, kind: str) -> tuple[bytes, list[bytes]]:
        self.next_id += 1
        self.sock.send(struct.pack("<BBI", 2, ord(kind), self.next_id))
        header, *payload = self.sock.recv_multipart()
        assert len(header) == 22  # the request's 6 bytes and the tree's 16-byte id
        protocol, kind_back, unique_id = struct.unpack("<BBI", header[:6])
        assert (protocol, chr(kind_back), unique_id) == (2, kind, self.next_id)
        return header, payload

    def statuses(self) -> dict[int, int]:
        """uid -> status of the STATUS reply (3 bytes a node; 10 + s: IDLE after s)."""
        _, (buf,) = self.request("S")
        return {struct.unpack("<H", buf[i : i + 2])[0]: buf[i + 2] for i in range(0, len(buf), 3)}

    def close(self) -> None:
        self.sock.close()
        self.ctx.term()
