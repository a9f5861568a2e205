"""Helpers shared by the subcommands: JSON output and common arguments."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from asppomdp.jsonio import plain


def add_json_flag(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", action="store_true", help="print one JSON document on stdout")


def print_json(doc: Any) -> None:
    json.dump(doc, sys.stdout, indent=2, sort_keys=False, default=plain)
    sys.stdout.write("\n")
