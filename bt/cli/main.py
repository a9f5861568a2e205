"""The ``asppomdp`` command line (DESIGN 9).

Every subcommand accepts ``--json``. A user error (:class:`asppomdp.errors.AspPomdpError`) is
printed to stderr, without traceback, and the exit status is 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from asppomdp import __version__
from asppomdp.errors import AspPomdpError
from bt.cli import COMMANDS


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="asppomdp",
        description="ASP knowledge base + hierarchical POMDPs for object search on a robot.",
    )
    parser.add_argument("--version", action="version", version=f"asppomdp {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    sub.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"bt.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"bt.cli.{name}":
                raise
            continue
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on usage errors already
        return int(exc.code or 0)
    try:
        return int(args.func(args) or 0)
    except AspPomdpError as exc:
        print(f"asppomdp: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("asppomdp: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
