"""A small world for the expectation tests: two 3x3 rooms above a hallway (grid missions of
a few hundredths of a second), and a helper that writes it with ``[[expect]]`` tables."""

from __future__ import annotations

from pathlib import Path

WORLD = '''# Two rooms above a hallway; the monitor is the target.
[scenario]
name = "tiny"
seed = 1
time_limit = 40

[map]
cell_size_m = 1.0
grid = """
#########
#aaa#bbb#
#aaa#bbb#
#aaa#bbb#
##+###+##
.........
"""
rooms = { a = "lab", b = "office" }

[classes]
computing = ["laptop", "monitor"]

[[objects]]
name = "laptop1"
class = "laptop"
cell = [1, 7]

[[objects]]
name = "monitor1"
class = "monitor"
cell = [2, 6]

[knowledge]
known = ["laptop1"]

[robot]
start = [5, 0]

[[targets]]
object = "monitor1"

[human]
presence_prob = 0.0
'''

#: finds the monitor on every seed tried (1-8), within one cell
PASSING = """
[[expect]]
name = "finds the monitor"
sim = "grid"
seeds = [1, 2]
outcome = "found"
max_error_cells = 1
"""

#: a look costs one unit and the robot has to drive to one: no mission takes under 1 unit
FAILING = """
[[expect]]
name = "too fast"
sim = "grid"
seeds = "1-2"
max_time_units = 1
"""


def write_world(folder: Path, *tables: str, name: str = "tiny.toml") -> Path:
    path = folder / name
    path.write_text(WORLD + "".join(tables), encoding="utf-8")
    return path
