"""PNG plots people would rather look at than read: the mission map (belief, path, claim)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from robot.floorplan import DOOR_OPEN, FloorPlan


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_mission(
    path_png: str | Path,
    plan: FloorPlan,
    belief_map: npt.NDArray[np.float64],
    robot_path: Sequence[Cell],
    true_cell: Cell | None,
    claimed_cell: Cell | None,
    title: str,
) -> Path:
    """The floor plan with the final belief as a heat map, the robot's path, target and claim."""
    plt = _pyplot()
    rows, cols = plan.shape
    fig, ax = plt.subplots(figsize=(max(4, cols * 0.45), max(4, rows * 0.45)), dpi=110)
    walls = np.ma.masked_where(~plan.walls, np.ones(plan.shape))
    shown = np.ma.masked_where(plan.room_index < 0, belief_map)
    im = ax.imshow(shown, cmap="viridis", origin="upper", vmin=0.0)
    ax.imshow(walls, cmap="Greys", vmin=0, vmax=1.2, origin="upper")
    for d in plan.doors:
        colour = "tab:green" if plan.chars[d.cell] == DOOR_OPEN else "tab:red"
        ax.add_patch(
            plt.Rectangle((d.cell[1] - 0.5, d.cell[0] - 0.5), 1, 1, color=colour, alpha=0.6)
        )
    for k, room in enumerate(plan.rooms):
        rr, cc = np.nonzero(plan.room_index == k)
        ax.text(cc.mean(), rr.min() - 0.05, room, ha="center", va="top", fontsize=7, color="w")
    if robot_path:
        pr = [c[0] for c in robot_path]
        pc = [c[1] for c in robot_path]
        ax.plot(pc, pr, "-", color="tab:orange", lw=1.5, label="robot path")
        ax.plot(pc[0], pr[0], "o", color="tab:orange", ms=6, label="start")
    if true_cell is not None:
        ax.plot(true_cell[1], true_cell[0], "*", color="red", ms=14, label="target")
    if claimed_cell is not None:
        ax.plot(claimed_cell[1], claimed_cell[0], "x", color="white", ms=11, mew=2.5, label="claim")
    ax.set_xticks(range(cols))
    ax.set_yticks(range(rows))
    ax.tick_params(labelsize=6)
    ax.set_title(title, fontsize=9)
    ax.legend(loc="upper right", fontsize=6, framealpha=0.7)
    fig.colorbar(im, ax=ax, fraction=0.04, label="belief")
    fig.tight_layout()
    out = Path(path_png)
    fig.savefig(out)
    plt.close(fig)
    return out


__all__ = ["plot_mission"]
