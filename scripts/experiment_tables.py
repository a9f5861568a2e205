"""The Markdown tables of docs/EXPERIMENTS.md, from a run folder's summaries.

    python scripts/experiment_tables.py RUN_DIR [EXPERIMENT ...]

``RUN_DIR`` is an ``asppomdp experiment ... --out`` folder (one sub-folder per experiment with
its ``summary.json``) or a folder of summaries named ``EXPERIMENT*.json`` (docs/figures/runs).
Prints, per experiment, its trials a point, the wall time and the table.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from bt.experiments.report import markdown_table


def _summaries(folder: Path, names: list[str]) -> list[tuple[Path, dict]]:
    found = sorted(folder.glob("*/summary.json")) or sorted(folder.glob("*.json"))
    docs = [(p, json.loads(p.read_text(encoding="utf-8"))) for p in found]
    docs = [(p, d) for p, d in docs if isinstance(d, dict) and "experiment" in d]
    return [(p, d) for p, d in docs if not names or d["experiment"] in names]


def main(argv: list[str]) -> int:
    if not argv or not Path(argv[0]).is_dir():
        print(__doc__, file=sys.stderr)
        return 2
    docs = _summaries(Path(argv[0]), argv[1:])
    if not docs:
        print(f"{argv[0]}: no experiment summaries", file=sys.stderr)
        return 2
    for path, doc in docs:
        print(f"## {doc['experiment']} ({path})\n")
        print(f"{doc.get('trials_per_point')} trials a point, wall {doc.get('wall_s')} s\n")
        print(markdown_table(doc) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
