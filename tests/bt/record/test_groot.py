"""`asppomdp run --groot`: BT.CPP's Groot2 publisher mirroring the py_trees tree, answering
Groot2's requests over ZMQ on loopback."""

from __future__ import annotations

import sys

import pytest

from bt.cli.main import main
from bt.record.btcpp import preorder
from bt.runner import RunOptions, build_run, run_mission
from robot.scenario.load import load_scenario
from tests.bt.record.btcpp_tools import (
    GrootClient,
    behaviortreepy,
    free_port_pair,
    main_tree_nodes,
)

STATUS = {"INVALID": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 3}


@pytest.fixture
def mirrored():
    """A grid mission's run, its mirror serving on a free port, and a Groot2 client."""
    behaviortreepy()
    from bt.record.groot import GrootMirror

    run = build_run(load_scenario("office"), RunOptions(sim="grid", seed=3))
    port = free_port_pair()
    mirror = GrootMirror(run.tree.root, port)
    client = GrootClient(port)
    yield run, mirror, client
    client.close()
    mirror.close()


def test_the_publisher_answers_a_full_tree_request_with_the_trees_xml(mirrored):
    """A FULLTREE request ('T') is answered with the XML of our tree: our nodes, in our order,
    numbered 1.. as BT.CPP numbers them."""
    run, _, client = mirrored
    _, (xml,) = client.request("T")
    nodes = main_tree_nodes(xml.decode())
    assert [name for _, name, _ in nodes] == [b.name for b in preorder(run.tree.root)]
    assert [uid for *_, uid in nodes] == [str(i) for i in range(1, len(nodes) + 1)]


def test_a_status_request_gives_the_statuses_of_the_tick(mirrored):
    """After every tick a STATUS request ('S') gives each node py_trees ticked the status
    py_trees ended the tick with (10 + s is BT.CPP's IDLE after s, as a control resets its
    children)."""
    run, mirror, client = mirrored
    nodes = list(preorder(run.tree.root))
    before = client.statuses()
    assert set(before) == set(range(1, len(nodes) + 1)) and set(before.values()) == {0}
    seen: list[dict[int, int]] = []

    class Check:
        def after_tick(self, root, time_units):
            got = client.statuses()
            for i, b in enumerate(nodes):
                if b.status.name != "INVALID":
                    assert got[i + 1] % 10 == STATUS[b.status.name], (len(seen), b.name)
            seen.append(got)

    doc = run_mission(run, watchers=[mirror, Check()])
    assert len(seen) == doc["ticks"] > 1
    assert any(1 in s.values() for s in seen)  # a tick left a node RUNNING
    assert seen[-1][1] % 10 == STATUS[run.tree.root.status.name]


def test_run_with_groot_serves_the_mission(tmp_path, capsys):
    """`run --groot PORT` runs the mission with the mirror attached."""
    behaviortreepy()
    port = str(free_port_pair())
    argv = ["run", "office", "--sim", "grid", "--seed", "3", "--no-artifacts", "--json"]
    assert main([*argv, "--groot", port]) == 0
    assert '"outcome"' in capsys.readouterr().out


def test_without_the_extra_groot_exits_2_and_says_how_to_install(tmp_path, capsys, monkeypatch):
    """Without behaviortreepy, `--groot` is an error naming the extra, before anything is
    written."""
    monkeypatch.setitem(sys.modules, "behaviortreepy", None)  # import fails as if absent
    monkeypatch.chdir(tmp_path)
    assert main(["run", "office", "--sim", "grid", "--groot"]) == 2
    err = capsys.readouterr().err
    assert 'pip install "asppomdp[groot]"' in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []
