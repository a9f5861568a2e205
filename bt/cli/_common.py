"""Helpers shared by the subcommands: JSON output and common arguments."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path
from typing import Any

from asppomdp.jsonio import plain


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON document on stdout")


def print_json(doc: Any) -> None:
    json.dump(doc, sys.stdout, indent=2, sort_keys=False, default=plain)
    sys.stdout.write("\n")


def unwritable(path: Path, kind: str = "file") -> str | None:
    """Why ``path`` cannot become a ``kind`` (``file`` or ``folder``) a command writes: it is
    the other kind already, or a folder it would go in is a file. None when it can."""
    if kind == "file" and path.is_dir():
        return f"{path} is a folder; name a file"
    if kind == "folder" and path.exists() and not path.is_dir():
        return f"{path} is a file, not a folder"
    for parent in path.parents:
        if parent.exists():
            return None if parent.is_dir() else f"{parent} is a file, not a folder"
    return None
