"""``--executor ray`` on a cluster: one that is not there, or refuses this machine's token,
exits 2 naming the address and the cause; a real two-node cluster (head and worker on
loopback, token authentication on) gives the local executor's rows."""

from __future__ import annotations

import csv
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest

from bt.cli.main import main
from bt.experiments.raycluster import cause

ray = pytest.importorskip("ray", reason="Ray is the 'ray' extra: pip install -e '.[ray]'")

ARGS = ["experiment", "merging", "--trials", "2", "--jobs", "1", "--scenario", "apartment"]
WALL = ("wall_s", "planning_s_per_decision", "same_as")


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _refused(tmp_path, capsys, monkeypatch, address: str, *extra: str) -> str:
    """Run with RAY_ADDRESS ``address``: exit 2, no traceback, nothing written; the message."""
    monkeypatch.setenv("RAY_ADDRESS", address)
    out = tmp_path / "run"
    assert main([*ARGS, "--executor", "ray", "--out", str(out), *extra]) == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    assert not (out / "trials.csv").exists()
    assert not ray.is_initialized()
    return err


def test_nothing_listening_is_refused_at_once(tmp_path, capsys, monkeypatch):
    address = f"127.0.0.1:{_free_port()}"
    t0 = time.monotonic()
    err = _refused(tmp_path, capsys, monkeypatch, address)
    assert time.monotonic() - t0 < 10
    assert f"RAY_ADDRESS {address}: nothing listening there (connection refused)" in err


def test_a_port_that_is_not_ray_times_out(tmp_path, capsys, monkeypatch):
    """Something listens but never answers as Ray does: refused after --ray-timeout."""
    monkeypatch.setenv("RAY_AUTH_TOKEN", "ab" * 32)  # a token, so the driver tries to connect
    with socket.socket() as server:
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        address = f"127.0.0.1:{server.getsockname()[1]}"
        t0 = time.monotonic()
        err = _refused(tmp_path, capsys, monkeypatch, address, "--ray-timeout", "4")
        took = time.monotonic() - t0
    assert 4 <= took < 20
    assert f"RAY_ADDRESS {address}: no Ray cluster answered within 4 s (--ray-timeout)" in err


@pytest.mark.parametrize("value", ["0", "-1", "nan"])
def test_a_timeout_that_is_not_positive_is_refused(capsys, value):
    assert main([*ARGS, "--executor", "ray", "--ray-timeout", value]) == 2
    assert "--ray-timeout:" in capsys.readouterr().err


def test_a_version_mismatch_names_both_versions():
    """Ray's own version check, as a driver meets it on a cluster of another Ray and Python."""
    from ray._private.utils import check_version_info

    with pytest.raises(RuntimeError) as info:
        check_version_info({"ray_version": "2.9.0", "python_version": "3.10.12"}, "this node")
    why = cause("RuntimeError", str(info.value))
    here = f"Ray {ray.__version__} on Python {sys.version.split()[0]}"
    assert why == (
        f"version mismatch: the cluster runs Ray 2.9.0 on Python 3.10.12, this machine {here}; "
        "install the cluster's versions here"
    )


# -- a real cluster: a head and a worker node on loopback, with token authentication


def _node_env(token: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("RAY_")}
    env.update(RAY_AUTH_MODE="token", RAY_AUTH_TOKEN=token, RAY_USAGE_STATS_ENABLED="0")
    return env


def _start_node(args: list[str], env: dict[str, str], log: Path) -> subprocess.Popen:
    """``ray start --block`` with ``args``, in a session of its own (so its processes are
    found and stopped by id, not by name: other Ray instances on the machine are left alone)."""
    ports = ["--dashboard-agent-listen-port", "--dashboard-agent-grpc-port",
             "--metrics-export-port", "--runtime-env-agent-port"]  # fmt: skip
    beside = Path(sys.executable).with_name("ray")  # this interpreter's, venv activated or not
    ray_cli = str(beside) if beside.is_file() else shutil.which("ray") or "ray"
    argv = [ray_cli, "start", "--block", "--num-cpus", "1", "--node-ip-address", "127.0.0.1",
            "--disable-usage-stats", *args]  # fmt: skip
    for flag in ports:
        argv += [flag, str(_free_port())]
    with log.open("ab") as fh:
        return subprocess.Popen(argv, env=env, stdout=fh, stderr=fh, start_new_session=True)


def _processes_of(roots: list[int]) -> set[int]:
    """The processes started from ``roots``: their descendants and their sessions' members."""
    parent, session = {}, {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        parent[int(entry.name)], session[int(entry.name)] = int(fields[1]), int(fields[3])
    found = {p for p in roots if p in parent}
    found |= {p for p, s in session.items() if s in roots}
    grew = True
    while grew:
        more = {p for p, pp in parent.items() if pp in found and p not in found}
        found |= more
        grew = bool(more)
    return found


def _stop(nodes: list[subprocess.Popen]) -> None:
    """Stop every process of ``nodes`` (SIGTERM, then SIGKILL what is left after 10 s)."""
    pids = _processes_of([n.pid for n in nodes])
    for sig, wait_s in ((signal.SIGTERM, 10.0), (signal.SIGKILL, 5.0)):
        for pid in pids:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.monotonic() + wait_s
        while time.monotonic() < deadline:
            for n in nodes:
                n.poll()
            if not _processes_of([n.pid for n in nodes]) - {n.pid for n in nodes}:
                break
            time.sleep(0.2)
        pids = _processes_of([n.pid for n in nodes])
    for n in nodes:
        n.wait(timeout=10)


_NODES = """
import ray, sys
ray.init(address=sys.argv[1], log_to_driver=False, logging_level="ERROR")
print(sum(1 for n in ray.nodes() if n["Alive"]))
"""


def _alive(address: str, env: dict[str, str]) -> int:
    """How many nodes of the cluster at ``address`` are alive (0 while its head starts: a
    driver would wait for a GCS that does not listen yet)."""
    host, port = address.rsplit(":", 1)
    try:
        socket.create_connection((host, int(port)), timeout=2).close()
        probe = subprocess.run([sys.executable, "-c", _NODES, address], env=env,
                               capture_output=True, text=True, timeout=30)  # fmt: skip
    except (OSError, subprocess.TimeoutExpired):
        return 0
    return int(probe.stdout.split()[-1]) if probe.returncode == 0 and probe.stdout else 0


@pytest.fixture(scope="module")
def cluster():
    """A head and a worker node on 127.0.0.1 with token authentication: the address, the
    token and the log; every process of theirs is stopped afterwards, even on failure."""
    token = secrets.token_hex(32)
    env = _node_env(token)
    temp = Path(tempfile.mkdtemp(prefix="ray", dir="/tmp"))  # short: Ray's socket paths
    log = temp / "nodes.log"
    port = _free_port()
    address = f"127.0.0.1:{port}"
    nodes: list[subprocess.Popen] = []
    try:
        head = ["--head", "--port", str(port), "--include-dashboard", "false"]
        nodes.append(_start_node([*head, "--temp-dir", str(temp)], env, log))
        deadline = time.monotonic() + 120
        started_worker = False
        alive = 0
        while alive < 2 and time.monotonic() < deadline:
            time.sleep(1)
            alive = _alive(address, env)
            if alive >= 1 and not started_worker:
                nodes.append(_start_node(["--address", address], env, log))
                started_worker = True
        assert alive == 2, f"the cluster did not come up: {log.read_text()[-2000:]}"
        yield address, token, log
    finally:
        _stop(nodes)
        shutil.rmtree(temp, ignore_errors=True)


def _rows(folder: Path) -> list[dict]:
    with (folder / "trials.csv").open() as fh:
        return [{k: v for k, v in r.items() if k not in WALL} for r in csv.DictReader(fh)]


@pytest.mark.slow
@pytest.mark.xdist_group("ray-cluster")  # one cluster for the tests that need it
def test_a_two_node_cluster_gives_the_local_rows(cluster, tmp_path, capsys):
    """The trials run on the head and worker node give the rows the local executor gives."""
    address, token, _log = cluster
    local = tmp_path / "local"
    argv = ["experiment", "merging", "--trials", "3", "--jobs", "2", "--scenario", "apartment"]
    assert main([*argv, "--out", str(local), "--json"]) == 0
    capsys.readouterr()
    env = {**_node_env(token), "RAY_ADDRESS": address}
    on_ray = tmp_path / "ray"
    done = subprocess.run([sys.executable, "-m", "asppomdp", *argv, "--executor", "ray",
                           "--out", str(on_ray), "--json"], env=env, capture_output=True,
                          text=True, timeout=600)  # fmt: skip
    assert done.returncode == 0, done.stderr[-2000:]
    assert _rows(on_ray) == _rows(local)
    assert len(_rows(local)) == 12


@pytest.mark.slow
@pytest.mark.xdist_group("ray-cluster")
@pytest.mark.parametrize(
    ("auth", "says"),
    [
        ({"RAY_AUTH_TOKEN": "0" * 64}, "token refused: the cluster's token is not this machine's"),
        ({"RAY_AUTH_MODE": "token"}, "token missing: token authentication is on and this machine"),
        ({"RAY_AUTH_MODE": "disabled"}, "token missing: the cluster asks for a token"),
    ],
)
def test_a_cluster_refusing_the_token_exits_2(cluster, tmp_path, capsys, monkeypatch, auth, says):
    """A wrong token, none (no variable, no ~/.ray/auth_token) or authentication off here."""
    address, _token, _log = cluster
    for key in [k for k in os.environ if k.startswith("RAY_AUTH")]:
        monkeypatch.delenv(key)
    monkeypatch.setenv("HOME", str(tmp_path))  # no ~/.ray/auth_token
    for key, value in auth.items():
        monkeypatch.setenv(key, value)
    err = _refused(tmp_path, capsys, monkeypatch, address, "--ray-timeout", "60")
    assert f"--executor ray: RAY_ADDRESS {address}: {says}" in err
