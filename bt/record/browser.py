"""Headless Chromium on a viewer page: the DOM after its script ran, its console, a screenshot.

Used by the viewer's tests and by ``scripts/readme_images.py``. The browser is Debian's
``chromium`` (or ``$ASPPOMDP_CHROMIUM``); each call gets a fresh profile folder, so calls can
run side by side. ``--no-sandbox`` because CI runs as root, where Chromium's sandbox refuses to
start; the page is a local file the project wrote.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from asppomdp.errors import AspPomdpError

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome", "google-chrome-stable")
# "[pid:tid:time:INFO:CONSOLE:4] "message", source: file:///... (4)" (older: "CONSOLE(4)]")
_CONSOLE = re.compile(r":CONSOLE(?:\(\d+\)|:\d+)?\]\s*(.*)")


def find_chromium() -> str | None:
    """The Chromium executable: ``$ASPPOMDP_CHROMIUM``, else the first of
    :data:`CHROMIUM_NAMES` on ``PATH``; ``None`` when there is none."""
    env = os.environ.get("ASPPOMDP_CHROMIUM")
    if env:
        return shutil.which(env)
    for name in CHROMIUM_NAMES:
        exe = shutil.which(name)
        if exe:
            return exe
    return None


@dataclass(frozen=True)
class PageLoad:
    """What headless Chromium made of a page: its DOM and its console messages."""

    dom: str
    console: list[str]


def page_url(page: Path, fragment: str = "") -> str:
    url = page.resolve().as_uri()
    return f"{url}#{fragment}" if fragment else url


def _run(args: list[str], timeout_s: float) -> subprocess.CompletedProcess[str]:
    exe = find_chromium()
    if exe is None:
        raise AspPomdpError(
            f"no Chromium found (tried {', '.join(CHROMIUM_NAMES)}; set ASPPOMDP_CHROMIUM)"
        )
    with tempfile.TemporaryDirectory(prefix="asppomdp-chromium-") as profile:
        cmd = [
            exe,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--no-first-run",
            "--disable-extensions",
            "--hide-scrollbars",
            f"--user-data-dir={profile}",
            "--enable-logging=stderr",
            "--v=0",
            *args,
        ]
        try:
            return subprocess.run(
                cmd, capture_output=True, text=True, timeout=timeout_s, check=False
            )
        except subprocess.TimeoutExpired:
            raise AspPomdpError(
                f"Chromium took more than {timeout_s:.0f} s on {args[-1]}"
            ) from None


def load_page(
    page: Path, fragment: str = "", budget_ms: int = 5000, timeout_s: float = 90.0
) -> PageLoad:
    """Open ``page`` (``#fragment``), let its scripts run for up to ``budget_ms`` of virtual
    time, and return the DOM and the console's messages."""
    done = _run(
        [f"--virtual-time-budget={budget_ms}", "--dump-dom", page_url(page, fragment)], timeout_s
    )
    if done.returncode != 0 or "<html" not in done.stdout:
        tail = done.stderr.strip().splitlines()[-3:]
        raise AspPomdpError(f"Chromium could not load {page}: {' | '.join(tail)}")
    console = [m.group(1) for m in map(_CONSOLE.search, done.stderr.splitlines()) if m]
    return PageLoad(done.stdout, console)


def screenshot(
    page: Path,
    png: Path,
    fragment: str = "",
    size: tuple[int, int] = (1600, 1250),
    budget_ms: int = 5000,
    timeout_s: float = 90.0,
) -> Path:
    """A PNG of ``page`` at ``size`` (width, height) pixels."""
    done = _run(
        [
            f"--window-size={size[0]},{size[1]}",
            f"--virtual-time-budget={budget_ms}",
            f"--screenshot={png.resolve()}",
            page_url(page, fragment),
        ],
        timeout_s,
    )
    if done.returncode != 0 or not png.is_file():
        tail = done.stderr.strip().splitlines()[-3:]
        raise AspPomdpError(f"Chromium made no screenshot of {page}: {' | '.join(tail)}")
    return png


__all__ = ["PageLoad", "find_chromium", "load_page", "page_url", "screenshot"]
