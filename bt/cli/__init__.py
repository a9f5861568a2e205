"""The ``asppomdp`` command line (DESIGN 9): :mod:`bt.cli.main`, and one module per subcommand.

Each module defines ``add_parser(subparsers)``, which adds its parser and sets
``func=<callable taking the parsed args and returning an exit status>``.
"""

COMMANDS = (
    "run", "prior", "kb", "scenario", "tree", "replay", "experiment", "calibrate", "check",
    "view", "explain",
)  # fmt: skip
