"""`asppomdp run --btlog`: Groot2's replay log, laid out as BT.CPP's FileLogger2 writes it."""

from __future__ import annotations

import contextlib
import io
import json

import pytest

from bt.cli.main import main
from bt.record.btcpp import preorder, tree_xml
from bt.record.trace import read_trace
from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario
from tests.bt.record.btcpp_tools import (
    behaviortreepy,
    factory_for,
    file_logger_bytes,
    main_tree_nodes,
    read_log,
)

STATUS = {"INVALID": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 3}
RUN = ["run", "office", "--sim", "grid", "--seed", "3", "--no-artifacts", "--json"]


@pytest.fixture(scope="module")
def logged(tmp_path_factory):
    """One grid mission run with --btlog and --trace: (btlog path, trace path, outcome)."""
    folder = tmp_path_factory.mktemp("btlog")
    log, trace = folder / "run.btlog", folder / "trace.jsonl"
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        assert main([*RUN, "--btlog", str(log), "--trace", str(trace)]) == 0
    return log, trace, json.loads(out.getvalue())


def test_the_log_reads_back_from_its_format(logged):
    """Header, protocol byte, XML of its length with every node's _uid, the start time, and
    9-byte records whose uids are all in the XML."""
    log_path, _, doc = logged
    log = read_log(log_path.read_bytes())
    assert (log.magic, log.protocol) == (b"BTCPP4-FileLogger2", 1)
    nodes = main_tree_nodes(log.xml)
    assert [name for _, name, _ in nodes] == [b.name for b in preorder(_root())]
    uids = {int(uid) for _, _, uid in nodes if uid is not None}
    assert uids == set(range(1, len(nodes) + 1))
    assert log.start_us == 0
    assert log.records and {uid for _, uid, _ in log.records} <= uids
    assert doc["artifacts"]["btlog"] == str(log_path)


def test_the_log_follows_the_trace_tick_by_tick(logged):
    """Tick n of the trace is the log's n-th timestamp; after it, every node the trace saw
    visited has the status the trace gives it (uid = trace id + 1)."""
    log_path, trace_path, doc = logged
    log = read_log(log_path.read_bytes())
    _, ticks = read_trace(trace_path)
    stamps: list[int] = []
    for t, _, _ in log.records:
        if not stamps or stamps[-1] != t:
            stamps.append(t)
    assert len(stamps) == len(ticks) == doc["ticks"]
    assert stamps == sorted(set(stamps))
    # the last tick's time is the mission's time units (one unit a second)
    assert stamps[-1] == max(round(doc["time_units"] * 1e6), stamps[-2] + 1)
    current: dict[int, int] = {}
    records = iter(log.records)
    pending = next(records)
    for stamp, tick in zip(stamps, ticks):
        while pending is not None and pending[0] == stamp:
            current[pending[1]] = pending[2]
            pending = next(records, None)
        for node_id, status in tick["statuses"].items():
            assert current.get(int(node_id) + 1, 0) == STATUS[status], (tick["tick"], node_id)


def test_the_same_seed_writes_the_same_bytes(logged, tmp_path, capsys):
    """The log's clock is the mission's, so a second run of the seed writes the same file."""
    log_path, _, _ = logged
    again = tmp_path / "again.btlog"
    assert main([*RUN, "--btlog", str(again)]) == 0
    capsys.readouterr()
    assert again.read_bytes() == log_path.read_bytes()


def test_replay_reads_a_btlog_as_it_reads_a_trace(logged, capsys):
    """`replay LOG --tick N` shows, for the nodes tick N visited, the trace's statuses."""
    log_path, trace_path, _ = logged
    assert main(["replay", str(log_path), "--tick", "5", "--json"]) == 0
    from_log = json.loads(capsys.readouterr().out)
    assert main(["replay", str(trace_path), "--tick", "5", "--json"]) == 0
    from_trace = json.loads(capsys.readouterr().out)
    assert from_log["tick"] == from_trace["tick"] == 5
    visited = {k: v for k, v in from_trace["statuses"].items() if v is not None}
    assert visited and {k: from_log["statuses"][k] for k in visited} == visited
    assert main(["replay", str(log_path)]) == 0
    assert capsys.readouterr().out.startswith("tick ")


@pytest.mark.parametrize(
    ("cut", "message"),
    [
        (lambda d: d[:10], "not a .btlog"),
        (lambda d: d[:18] + b"\x07" + d[19:], "protocol 7"),
        (lambda d: d[:40], "cut short"),
        (lambda d: d[:-4], "not a multiple of 9"),
    ],
)
def test_a_broken_btlog_is_named_with_exit_status_2(logged, tmp_path, capsys, cut, message):
    """A log cut short, or of another protocol, is an error naming the file, exit status 2."""
    bad = tmp_path / "bad.btlog"
    bad.write_bytes(cut(logged[0].read_bytes()))
    assert main(["replay", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"{bad}: " in err and message in err


def test_the_layout_matches_bt_cpps_own_file_logger(logged, tmp_path):
    """BT.CPP's FileLogger2, on the tree BT.CPP builds from our XML and ticked as py_trees
    ticked the mission, writes the same magic, protocol byte and length fields, and an XML
    with the same nodes under the same _uids."""
    bt = behaviortreepy()
    ours = read_log(logged[0].read_bytes())
    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=3))
    nodes = list(preorder(run.tree.root))
    codes = {1: bt.NodeStatus.RUNNING, 2: bt.NodeStatus.SUCCESS, 3: bt.NodeStatus.FAILURE}
    now: dict[int, object] = {}
    xml = tree_xml(run.tree.root)
    factory = factory_for(bt, xml, lambda node: now.get(node.uid(), bt.NodeStatus.SKIPPED))
    tree = factory.create_tree_from_text(xml)

    class Mirror:
        def after_tick(self, root, time_units):
            now.clear()
            for i, b in enumerate(nodes):
                if b.status.name != "INVALID":
                    now[i + 1] = codes[STATUS[b.status.name]]
            tree.tick_exactly_once()

    theirs = read_log(
        file_logger_bytes(
            bt, tree, tmp_path / "bt.btlog", lambda: run_mission(run, watchers=[Mirror()])
        )
    )
    assert (theirs.magic, theirs.protocol) == (ours.magic, ours.protocol)
    for log in (ours, theirs):
        assert log.xml_length == len(log.xml.encode())
        assert log.size == 18 + 1 + 4 + log.xml_length + 8 + 9 * len(log.records)
    assert main_tree_nodes(theirs.xml) == main_tree_nodes(ours.xml)
    assert theirs.records
    assert {uid for _, uid, _ in theirs.records} <= {int(u) for *_, u in main_tree_nodes(ours.xml)}


def _root():
    from bt.tree import build_tree

    return build_tree()
