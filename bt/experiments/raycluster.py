"""Reaching the Ray cluster ``RAY_ADDRESS`` names, in bounded time, or saying why not.

``ray.init`` waits for minutes on an address where nothing listens, and fails with a
traceback when the cluster refuses its token. :func:`check_cluster` first opens a TCP
connection to the address (nothing listening is refused at once), then connects as a driver
in a child process that is killed when the time is up, and turns what went wrong into one
:class:`~asppomdp.errors.AspPomdpError` naming the address and the cause: nothing listening,
no answer in time, the token missing or refused, or another Ray or Python version.
"""

from __future__ import annotations

import json
import os
import re
import socket
import subprocess
import sys
import time

from asppomdp.errors import AspPomdpError

#: ``--ray-timeout``'s default: how long a cluster may take to answer, in seconds
TIMEOUT_S = 30.0

# connect as a driver and leave: one JSON line on stdout says how it went
_PROBE = """
import json, sys
try:
    import ray
    ray.init(address=sys.argv[1], log_to_driver=False, logging_level="ERROR")
    ray.shutdown()
    print(json.dumps({"ok": True}))
except BaseException as exc:
    print(json.dumps({"error": type(exc).__name__, "message": str(exc)}))
"""


def check_cluster(address: str, timeout_s: float = TIMEOUT_S) -> None:
    """Raise an error naming ``address`` and the cause unless a Ray cluster there accepts a
    driver from this machine within ``timeout_s`` seconds."""
    if timeout_s <= 0:
        raise AspPomdpError(f"--ray-timeout: {timeout_s} is not a positive number of seconds")
    t0 = time.monotonic()
    hostport = _host_port(address)
    if hostport is not None:
        _listening(address, *hostport, timeout_s)
    left = max(0.1, timeout_s - (time.monotonic() - t0))
    try:
        done = subprocess.run(
            [sys.executable, "-c", _PROBE, address],
            capture_output=True,
            text=True,
            timeout=left,
            env=os.environ.copy(),
        )
    except subprocess.TimeoutExpired:
        raise AspPomdpError(
            f"{_where(address)}: no Ray cluster answered within {timeout_s:g} s "
            "(--ray-timeout); is it the head's GCS address (ray start --head --port)?"
        ) from None
    lines = [ln for ln in done.stdout.splitlines() if ln.startswith("{")]
    result = json.loads(lines[-1]) if lines else {"error": "exit", "message": done.stderr[-400:]}
    if not result.get("ok"):
        raise AspPomdpError(f"{_where(address)}: {cause(result['error'], result['message'])}")


def cause(kind: str, message: str) -> str:
    """What a failed ``ray.init`` (its exception's type name and message) means for a user."""
    mode = os.environ.get("RAY_AUTH_MODE", "")
    if kind == "AuthenticationError" and "has no token" in message:
        return (
            "token missing: token authentication is on and this machine has no token; copy "
            "the head's (`ray get-auth-token` there) to ~/.ray/auth_token, or set RAY_AUTH_TOKEN "
            "or RAY_AUTH_TOKEN_PATH"
        )
    if kind == "AuthenticationError" and mode == "disabled":
        return (
            "token missing: the cluster asks for a token and RAY_AUTH_MODE=disabled here; "
            "unset it and give this machine the head's token (`ray get-auth-token` there)"
        )
    if kind == "AuthenticationError":
        return (
            "token refused: the cluster's token is not this machine's (RAY_AUTH_TOKEN, "
            "RAY_AUTH_TOKEN_PATH or ~/.ray/auth_token), or the cluster runs without token "
            "authentication (then set RAY_AUTH_MODE=disabled here too)"
        )
    if "Version mismatch" in message:
        found = re.findall(r"Ray: (\S+)\s+Python: (\S+)", message)
        if len(found) == 2:
            (ray_c, py_c), (ray_h, py_h) = found
            return (
                f"version mismatch: the cluster runs Ray {ray_c} on Python {py_c}, this "
                f"machine Ray {ray_h} on Python {py_h}; install the cluster's versions here"
            )
        return "version mismatch: " + " ".join(message.split())
    first = message.strip().splitlines()[0] if message.strip() else "no message"
    return f"could not connect ({kind}: {first})"


def _where(address: str) -> str:
    return f"--executor ray: RAY_ADDRESS {address}"


def _host_port(address: str) -> tuple[str, int] | None:
    """``host:port`` of an address (``ray://`` stripped, ``[v6]:port``); None for ``auto``
    and other names Ray resolves itself."""
    text = address.split("://", 1)[-1]
    m = re.fullmatch(r"\[([^\]]+)\]:(\d+)|([^:\s]+):(\d+)", text)
    if m is None:
        return None
    host = m.group(1) or m.group(3)
    return host, int(m.group(2) or m.group(4))


def _listening(address: str, host: str, port: int, timeout_s: float) -> None:
    try:
        with socket.create_connection((host, port), timeout=timeout_s):
            return
    except ConnectionRefusedError:
        reason = (
            "nothing listening there (connection refused); start the head with `ray start --head`"
        )
    except socket.gaierror as exc:
        reason = f"cannot resolve host {host!r} ({exc.strerror})"
    except TimeoutError:
        reason = f"no answer within {timeout_s:g} s (--ray-timeout)"
    except OSError as exc:
        reason = f"cannot connect ({exc.strerror or exc})"
    raise AspPomdpError(f"{_where(address)}: {reason}")
