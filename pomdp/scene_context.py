"""What the SP-POMDP knows of a scene before its first operator (DESIGN 6, SP state space).

Two pure steps, both over the VS states of a :class:`~pomdp.grid_model.SearchGrid`:

- :func:`expected_objects_per_state`: the expected number of non-target objects per state cell,
  of the target's class (*siblings*) and of other classes. Objects whose room is known stand in
  their room; the others are spread over the accessible rooms (those of the target's class by
  the class's ASP prior, Postulates 1-3; the rest evenly); a room's share is spread evenly over
  its cells.
- :func:`scene_context`: per image region, the belief-weighted distance and bearing of its
  cells, and the clutter prior (:func:`~pomdp.sp_pomdp.region_clutter_prior`) from the sibling
  probability of each cell (expected siblings, moved by the sibling evidence seen so far).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.sp_pomdp import SceneContext, region_clutter_prior, sibling_probability


def expected_objects_per_state(
    grid: SearchGrid,
    placed_same: npt.ArrayLike,
    placed_other: npt.ArrayLike,
    unplaced_same: int,
    unplaced_other: int,
    class_prior: npt.ArrayLike | None = None,
) -> tuple[FloatArray, FloatArray]:
    """Expected siblings and other objects per state.

    ``placed_same[k]`` / ``placed_other[k]``: objects of the target's class / other classes
    known to be in room ``k`` (``grid.room_names`` order); ``unplaced_*``: how many have no
    known room; ``class_prior``: the target class's prior over rooms (None: spread evenly)."""
    n_rooms = len(grid.room_names)
    room_of_state = grid.state_room
    cells_per_room = np.bincount(room_of_state, minlength=n_rooms).astype(float)
    acc = cells_per_room > 0
    spread = np.where(acc, 1.0 / max(1, int(acc.sum())), 0.0)
    # objects of the target's class the KB does not place stand where its class tends to be
    spread_same = spread
    if class_prior is not None:
        p = np.where(acc, np.asarray(class_prior)[: len(acc)], 0.0)
        if p.sum() > 0:
            spread_same = p / p.sum()
    per_cell = 1.0 / np.maximum(cells_per_room, 1.0)
    same_room = (np.asarray(placed_same) + unplaced_same * spread_same) * per_cell
    other_room = (np.asarray(placed_other) + unplaced_other * spread) * per_cell
    return same_room[room_of_state], other_room[room_of_state]


def scene_context(
    region: npt.NDArray[np.int64],
    belief: FloatArray,
    distance_m: FloatArray,
    bearing_deg: FloatArray,
    n_regions: int,
    expected_same: FloatArray,
    expected_other: FloatArray,
    sibling_log_odds: FloatArray,
) -> tuple[SceneContext, FloatArray]:
    """The SP's context for a scene whose states fall in image regions ``region`` (-1: not in
    the image), seen at ``distance_m`` and ``|bearing_deg|`` (degrees) per state; and the sibling
    probability per state it used (the scene's sibling evidence is weighed against it).

    A region's distance and bearing are its cells' weighted by the belief (2 m and 0 for a
    region no state projects into)."""
    n_r = n_regions
    inside = region >= 0
    w = belief + 1e-9
    num = np.bincount(region[inside], (w * distance_m)[inside], n_r)[:n_r]
    den = np.bincount(region[inside], w[inside], n_r)[:n_r]
    dist = np.where(den > 0, num / np.maximum(den, 1e-300), 2.0)
    num_b = np.bincount(region[inside], (w * bearing_deg)[inside], n_r)[:n_r]
    bearing = np.where(den > 0, num_b / np.maximum(den, 1e-300), 0.0)
    q = sibling_probability(expected_same, sibling_log_odds)
    return SceneContext(dist, region_clutter_prior(region, q, expected_other, n_r), bearing), q
