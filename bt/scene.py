"""One scene of the mission: the camera's view, the SP-POMDP over its regions, and the
evidence the VS belief receives from it (DESIGN 6: SP state space, the scene's likelihood).

:meth:`SceneRun.on` takes the backend's view of the chosen look, projects the search's
states into image regions (with their distance and bearing from the camera) and starts a
:class:`~pomdp.sp_pomdp.SceneProcessor` whose context comes from where the KB places the other
objects (:func:`placed_objects`, :func:`pomdp.scene_context.expected_objects_per_state`).
:meth:`SceneRun.step` runs one operator; once the SP has decided, :meth:`SceneRun.observation`
is the VS observation (the region-resolved likelihood) and :meth:`SceneRun.sibling_evidence`
what the scene says about siblings of the target.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt

from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.scene_context import scene_context
from pomdp.search_state import SearchState
from pomdp.sp_pomdp import (
    SceneProcessor,
    SPAction,
    SPConfig,
    sibling_evidence,
    sp_to_vs_observation,
    vs_to_sp_belief,
)
from pomdp.vs_pomdp import VSObservation
from robot.backend import Backend, Scene
from robot.floorplan import FloorPlan, range_bearing

Counts = tuple[FloatArray, FloatArray, int, int]


def placed_objects(
    classes: Mapping[str, str],
    locations: Mapping[str, str],
    target: str,
    target_class: str,
    grid: SearchGrid,
) -> Counts:
    """Non-target objects the KB places per room (of the target's class, of other classes,
    ``grid.room_names`` order) and how many of each it does not place."""
    n_rooms = len(grid.room_names)
    known_same = np.zeros(n_rooms)
    known_other = np.zeros(n_rooms)
    unknown_same = unknown_other = 0
    index = {name: i for i, name in enumerate(grid.room_names)}
    for name, cls in classes.items():
        if name == target:
            continue
        same = cls == target_class
        room = locations.get(name)
        if room is not None and room in index:
            (known_same if same else known_other)[index[room]] += 1
        elif same:
            unknown_same += 1
        else:
            unknown_other += 1
    return known_same, known_other, unknown_same, unknown_other


class SceneRun:
    """The processing of one camera view (``scene``) by the SP-POMDP ``sp``."""

    def __init__(
        self,
        scene: Scene,
        sp: SceneProcessor,
        region: npt.NDArray[np.int64],
        distance_m: FloatArray,
        bearing_deg: FloatArray,
        sibling_p: FloatArray,
    ) -> None:
        self.scene = scene
        self.sp = sp
        self.region = region
        self.distance_m = distance_m
        self.bearing_deg = bearing_deg
        self.sibling_p = sibling_p
        self.last: tuple[SPAction, bool] | None = None

    @classmethod
    def on(
        cls,
        scene: Scene,
        backend: Backend,
        plan: FloorPlan,
        search: SearchState,
        sp_config: SPConfig,
        info_value: float,
        expected: tuple[FloatArray, FloatArray],
    ) -> SceneRun:
        """Start the SP on ``scene``, the view the backend took of the chosen look, for the
        target ``search`` looks for; ``expected``: the expected siblings and other objects per
        state (:func:`pomdp.scene_context.expected_objects_per_state`)."""
        grid = search.grid
        region = scene.region_of_cells(grid.state_cells)
        pose = backend.robot_pose()
        dist, bearing = range_bearing(
            (pose.x, pose.y), pose.yaw, plan.cell_centers_xy(grid.state_cells)
        )
        bearing = np.abs(bearing)
        n_r = sp_config.n_regions
        b0 = vs_to_sp_belief(search.belief, region, n_r)
        context, sibling_p = scene_context(
            region, search.belief, dist, bearing, n_r, *expected, search.sibling_log_odds
        )
        sp = SceneProcessor(sp_config, b0, context, info_value=info_value)
        return cls(scene, sp, region, dist, bearing, sibling_p)

    def step(self, target_class: str, target_name: str) -> bool:
        """One SP step: apply the next operator, or reach the terminal decision (True)."""
        act = self.sp.next_action()
        if act.terminal:
            return True
        assert act.operator is not None and act.region is not None
        res = self.scene.apply(act.operator, act.region, target_class, target_name)
        self.sp.update(act, res.detected)
        self.last = (act, res.detected)
        return False

    def feedback(self) -> str:
        if self.sp.done:
            region, conf = self.sp.result()
            return f"declared {'not here' if region is None else f'region {region}'} ({conf:.2f})"
        if self.last is not None:
            act, det = self.last
            return f"{act.operator} on region {act.region}: {'+' if det else '-'}"
        return "started"

    def observation(self, sharpen: bool) -> VSObservation:
        """The decided scene as a VS observation, carrying the scene's likelihood region by
        region (it localizes by itself, so ``sharpen``, an option of the paper's binary
        observation, adds nothing to it)."""
        region, conf = self.sp.result()
        obs = sp_to_vs_observation(region, conf, self.region, sharpen)
        lik = self.sp.cell_likelihood(self.region, self.distance_m, self.bearing_deg)
        return VSObservation(obs.detected, obs.confidence, obs.region_states, lik)

    def sibling_evidence(self) -> FloatArray:
        """Log-odds increments per state that its cell holds a sibling of the target."""
        return sibling_evidence(self.region, self.sibling_p, self.sp.distractor_ratio())


class JointScene:
    """One camera view processed for several targets at once (docs/ARCHITECTURE.md, "Several
    targets"): one :class:`SceneRun` a target, all on the same scene.

    Each target's SP keeps its own exact belief over its regions' states (the target, a
    same-class object that is not it, another object, nothing), so a region holding another
    target is a distractor or another object to it. An operator is chosen for all of them: the
    unapplied pair whose summed gain over stopping, ``Σ_t (Q_t(a) + c_a - max_d Q_t(d)) - c_a``,
    is the largest and positive; its answer for every target comes from the one run on the
    region, is charged once, and updates every target's SP. When no pair gains, or the step cap
    is hit, every target's SP takes its best terminal action. With one target this is that
    target's own controller, action for action (:meth:`SceneRun.step`).
    """

    def __init__(self, runs: Sequence[tuple[str, str, SceneRun]]) -> None:
        if not runs:
            raise ValueError("a joint scene needs at least one target")
        self.runs = list(runs)  # (target name, target class, its scene run)
        self.scene = self.runs[0][2].scene
        cfg = self.runs[0][2].sp.cfg
        # each apply action's cost, in the SP's action order (operator-major)
        self._cost = np.repeat([o.cost_units for o in cfg.operators], cfg.n_regions).astype(float)
        self._cost_units = 0.0
        self._steps = 0
        self.last: tuple[SPAction, dict[str, bool]] | None = None

    @property
    def cost_units(self) -> float:
        """The operators' time, each (operator, region) charged once whatever the targets."""
        if len(self.runs) == 1:
            return self.runs[0][2].sp.cost_units
        return self._cost_units

    @property
    def done(self) -> bool:
        return all(run.sp.done for _, _, run in self.runs)

    def step(self) -> bool:
        """One joint step: run the chosen operator for every target, or (no operator gains)
        let every target's SP decide (True)."""
        if len(self.runs) == 1:
            name, cls, run = self.runs[0]
            return run.step(cls, name)
        if self.done:
            return True
        sps = [run.sp for _, _, run in self.runs]
        cfg = sps[0].cfg
        n_a = cfg.n_apply
        if self._steps < cfg.max_operator_steps:
            cost = self._cost
            gain = -cost
            for sp in sps:
                q = sp.action_values()
                gain = gain + (q[:n_a] + cost - float(q[n_a:].max()))
            k = int(np.argmax(gain))
            if np.isfinite(gain[k]) and gain[k] > 0.0:
                act = sps[0].describe(k)
                assert act.operator is not None and act.region is not None
                answers = {}
                for name, cls, run in self.runs:
                    res = self.scene.apply(act.operator, act.region, cls, name)
                    run.sp.update(act, res.detected)
                    run.last = (act, res.detected)
                    answers[name] = res.detected
                self._cost_units += float(cost[k])
                self._steps += 1
                self.last = (act, answers)
                return False
        for sp in sps:
            sp.stop()
        return True

    def feedback(self) -> str:
        if len(self.runs) == 1:
            return self.runs[0][2].feedback()
        if self.done:
            return "; ".join(f"{name}: {run.feedback()}" for name, _, run in self.runs)
        if self.last is not None:
            act, answers = self.last
            signs = ", ".join(f"{n} {'+' if d else '-'}" for n, d in answers.items())
            return f"{act.operator} on region {act.region}: {signs}"
        return "started"
