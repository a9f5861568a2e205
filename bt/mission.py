"""A mission: the state the behaviour tree works on, and the steps it takes.

:class:`Mission` binds the KB (:mod:`bt.knowledge`), the POMDPs (:mod:`pomdp`) and a robot
backend (:mod:`robot.backend`). Each method is one stage of DESIGN 8 and is called by exactly one
kind of behaviour in :mod:`bt.behaviours`; the arithmetic lives in ``pomdp`` and ``reasoning``,
and the jobs the stages hand on have their own homes: the search state and its rebasing
(:class:`pomdp.search_state.SearchState`), a scene's processing (:class:`bt.scene.SceneRun`),
asking a human (:class:`bt.human.Asking`), telling the KB (:class:`bt.knowledge.MissionKB`),
an experiment's additions (a :class:`MissionHook`).

Time (DESIGN 6): a VS action costs 1 unit plus ``travel_cost`` per cell driven plus the cost of
the SP operators it ran; a question costs 2 units. What one action or question teaches (objects
seen, a closed door, an answer) is told to the KB as one batch at a new KB step
(:class:`bt.knowledge.MissionKB`).
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
import numpy.typing as npt

from asppomdp.grid import Cell
from asppomdp.settings import MissionSettings
from bt.human import Asking
from bt.knowledge import KBFacts, MissionKB
from bt.room_search import PlanRecord, RoomSearch
from bt.scene import SceneRun, placed_objects
from bt.streams import RandomStreams
from pomdp.existence import termination
from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.human import Answer, HumanRates, Question, SimulatedHuman
from pomdp.policies import NoActionError, Policy, make_policy
from pomdp.scene_context import expected_objects_per_state
from pomdp.search_state import SearchState
from pomdp.sensing import SensingModel
from pomdp.sp_pomdp import (
    SceneProcessor,
    SPConfig,
)
from pomdp.visibility import VSAction
from pomdp.vs_pomdp import TimeModel, VSObservation
from reasoning.priors import Prior
from robot.backend import Backend, Navigation, NavStatus
from robot.floorplan import FloorPlan
from robot.world import World


@dataclass(frozen=True)
class MissionConfig(MissionSettings):
    """Knobs of one mission: the settings declared in :mod:`asppomdp.settings` (defaults DESIGN
    6's) and the human's answer rates."""

    human_rates: HumanRates = field(default_factory=HumanRates)


@dataclass(frozen=True)
class Ending:
    """What decides a mission is over beyond what every mission shares (the target found, the
    time limit, no viewpoint left): its existence strategy, and whether the time limit claims
    the target absent."""

    existence: str
    absent_at_time_limit: bool


@dataclass(frozen=True)
class EndState:
    """What the outcome document reads of a mission once it ended (:meth:`Mission.end_state`);
    ``at_s`` is when (``time.perf_counter``)."""

    ending: Ending
    outcome: str | None
    claimed_cell: Cell | None
    time_units: float
    operator_units: float
    path_length_m: float
    human_queries: int
    kb_revisions: int
    kb_conflicts: int
    decisions: int
    planning_s: float
    p_absent: float
    belief_max: float
    events: tuple[dict[str, Any], ...]
    threshold_range: tuple[float, float]
    at_s: float


class MissionHook(Protocol):
    """What an experiment adds to a mission (:attr:`Mission.hooks`, e.g.
    :class:`bt.hooks.KnowledgeAdditions`)."""

    def after_look(self, mission: Mission) -> None:
        """Called after each look's update, once what the look taught is queued for the KB."""
        ...


class Mission:
    """One search for ``world.target`` by ``backend``, with the KB in ``kb``; ``hooks`` are
    an experiment's additions."""

    def __init__(
        self,
        world: World,
        backend: Backend,
        kb: MissionKB,
        sensing: SensingModel,
        config: MissionConfig,
        streams: RandomStreams,
        hooks: Sequence[MissionHook] = (),
    ) -> None:
        self.world = world
        self.backend = backend
        self.kb = kb
        self.sensing = sensing
        self.config = config
        self.streams = streams
        self.hooks = tuple(hooks)
        self.target = world.target
        self.plan = world.floorplan
        self.time_model = TimeModel(travel_cost=config.travel_cost)
        self.policy: Policy = make_policy(config.policy, streams.policy)
        self.sp_config = SPConfig.from_sensing(sensing.sp)
        self.asking = Asking(SimulatedHuman(config.human_rates, streams.human, self.plan.rooms))
        self.inaccessible: frozenset[str] = frozenset()
        self.search = SearchState(
            self._grid(), sensing, self.time_model, config.merge, config.existence
        )
        self.facts: KBFacts | None = None
        self.prior: Prior | None = None
        self.kb_dirty = False
        # bookkeeping for the outcome
        self.time_units = 0.0
        self.operator_units = 0.0
        self.path_length_m = 0.0
        self.robot_path: list[Cell] = [backend.robot_cell()]
        self.human_queries = 0
        self.decisions = 0
        self.planning_s = 0.0
        self.failed_steps = 0
        self.steps = 0
        self.outcome: str | None = None
        self.claimed_cell: Cell | None = None
        self.ending = Ending(config.existence, config.absent_at_time_limit)
        # how the mission would have ended under other endings (:meth:`watch`): those still
        # open, and the states of those that ended
        self._watching: list[Ending] = []
        self.ended: dict[Ending, EndState] = {}
        self.events: list[dict[str, Any]] = []
        self.action: VSAction | None = None
        self.nav: Navigation | None = None
        self._nav_start_m = 0.0
        # the scene being processed, and the SP of the last one (the viewer shows its decision)
        self.scene: SceneRun | None = None
        self.sp: SceneProcessor | None = None
        self._info_value = self.sp_config.info_value
        self.rooms = RoomSearch(self.plan) if config.planner == "asp" else None

    # ------------------------------------------------------------------ grid and accessibility
    def _grid(self) -> SearchGrid:
        # the robot believes doors open (walls alone occlude) until it finds them closed
        return search_grid(self.plan, self.plan.walls, self.inaccessible)

    def _set_inaccessible(self, rooms: frozenset[str]) -> None:
        """Rebase the search when the set of inaccessible rooms changes."""
        if rooms == self.inaccessible:
            return
        self.inaccessible = rooms
        self.search.rebase(self._grid())
        self.events.append({"step": self.kb.step, "event": "rooms", "inaccessible": sorted(rooms)})

    # ------------------------------------------------------------------ KB, prior, merge
    def query_kb(self) -> KBFacts:
        self.facts = self.kb.snapshot()
        self._set_inaccessible(self.facts.inaccessible)
        return self.facts

    def generate_prior(self) -> Prior:
        assert self.facts is not None
        self.prior = self.kb.prior(
            self.facts, self.target.cls, self.world.hierarchy, self.plan.rooms
        )
        self.kb_dirty = False
        return self.prior

    def merge_prior(self) -> None:
        assert self.prior is not None
        self.search.merge(self.prior.dirichlet, self.prior.alpha0, self.prior.p_absent)
        self.asking.merged(self.search.room_belief())

    # ------------------------------------------------------------------ human feedback
    def look_for_human(self) -> bool:
        """Whether a human is near for this search step: the simulation's draw (the human
        stream), made once a step by its own node so the condition that reads it draws
        nothing. The presence probability, entropy threshold and re-ask bound are read here and
        in :meth:`need_human` only: experiments take one mission's row for trials alike but
        for them (:meth:`bt.human.Asking.decides_as`, bt/experiments/trials.py)."""
        return self.asking.look(self.streams.human, self.config.human_presence_prob)

    def need_human(self, present: bool) -> bool:
        """The entropy trigger (DESIGN 6) with the re-ask rule (:class:`bt.human.Asking`);
        ``present`` is what :meth:`look_for_human` drew."""
        c, s = self.config, self.search
        closed = self.kb.closed_rooms_seen
        return self.asking.need(
            present, s.belief, s.room_belief(), closed, c.entropy_threshold, c.reask_tv
        )

    def ask_human(self) -> tuple[Question, Answer]:
        """Ask, charge the question's time and tell the KB the answer (at a new KB step)."""
        s = self.search
        room_prior = self.prior.dirichlet if self.prior is not None else None
        q = self.asking.question(s.belief, s.grid, self.kb.closed_rooms_seen, room_prior)
        a = self.asking.human.answer(q, self._truth(q))
        self.time_units += self.time_model.question_units
        self.human_queries += 1
        self.kb.advance()
        c = self.config
        told, event = self.asking.take_in(
            self.kb, a, s.room_belief(), c.human_confidence, c.fixed_kb
        )
        self.kb_dirty = self.kb_dirty or told
        self.events.append(event)
        return q, a

    def _truth(self, q: Question) -> str | bool | None:
        """What the simulated human knows, from the simulator (declared :class:`Backend`
        queries): the target's room (None if absent), or whether the room's doors are open."""
        if q.kind == "where":
            return self.backend.object_room(self.target.name)
        assert q.room is not None
        return self.backend.is_room_open(q.room)

    # ------------------------------------------------------------------ acting
    def plan_rooms(self) -> PlanRecord | None:
        """Replan the rooms if the KB revised or the current room's search ended (with
        ``planner = "asp"``); the new plan's record (also in :attr:`events`), or None."""
        if self.rooms is None:
            return None
        t0 = time.perf_counter()
        record = self.rooms.update(self, self.kb.step)
        self.planning_s += time.perf_counter() - t0
        if record is not None:
            self.events.append(record.as_json())
        return record

    def select_action(self, room: str | None = None) -> VSAction | None:
        """The policy's next action; with ``room``, among the views into it (the belief the
        policy weighs is the room's part of the belief)."""
        t0 = time.perf_counter()
        belief = self.search.belief
        if room is not None:
            inside = self.search.grid.state_room == self.search.grid.room_names.index(room)
            total = float(belief[inside].sum())
            if total > 0.0:
                belief = np.where(inside, belief, 0.0) / total
        try:
            action = self.policy.choose(belief, self.backend.robot_cell(), self.search.vs)
        except NoActionError:
            action = None
        self.planning_s += time.perf_counter() - t0
        self.decisions += 1
        self.action = action
        if action is not None:
            self._info_value = self.search.nat_value(action.index, self.backend.robot_cell())
        if action is None:
            self.events.append({"step": self.kb.step, "event": "no-action"})
            self._decide_without_action()
        return action

    def _decide_without_action(self) -> None:
        """No reachable viewpoint is left: judge the target absent (what is left can't be seen)."""
        self.outcome = "absent"

    def start_navigation(self, goal: Cell) -> None:
        """Start driving to ``goal`` (the chosen action's viewpoint, read from the blackboard)."""
        self._nav_start_m = self.path_length_m
        self.nav = self.backend.navigate(goal, self.inaccessible)

    def step_navigation(self) -> NavStatus:
        assert self.nav is not None
        status = self.nav.step()
        self.path_length_m = self._nav_start_m + status.path_length_m
        if self.robot_path[-1] != status.cell:
            self.robot_path.append(status.cell)
        if status.state == "blocked" and status.blocked_room is not None:
            self.kb.tell_door_closed(status.blocked_room)
            self.kb_dirty = True
            self.events.append(
                {"step": self.kb.step, "event": "door-closed", "room": status.blocked_room}
            )
        elif status.state in ("stuck", "unreachable"):
            self.events.append({"step": self.kb.step, "event": status.state, "at": status.cell})
        return status

    def end_navigation(self, cancelled: bool = False) -> None:
        if self.nav is None:
            return
        if cancelled:
            self.nav.cancel()
        driven_cells = (self.path_length_m - self._nav_start_m) / self.plan.cell_size_m
        self.time_units += self.config.travel_cost * driven_cells
        self.nav = None

    def start_scene(self, viewpoint: Cell, look_at: Cell) -> None:
        """Face ``look_at`` from ``viewpoint`` (the action on the blackboard) and start the SP."""
        self.search.mark_taken(viewpoint, look_at)
        self.scene = SceneRun.start(
            self.backend,
            look_at,
            self.plan,
            self.search,
            self.sp_config,
            self._info_value,
            self._expected_objects(),
        )
        self.sp = self.scene.sp

    def _expected_objects(self) -> tuple[FloatArray, FloatArray]:
        """Expected siblings and other objects per state, from where the KB places them."""
        locations = self.facts.locations if self.facts is not None else {}
        t, grid = self.target, self.search.grid
        counts = placed_objects(self.kb.classes, locations, t.name, t.cls, grid)
        prior = self.prior.dirichlet if self.prior is not None else None
        return expected_objects_per_state(grid, *counts, class_prior=prior)

    def step_scene(self) -> bool:
        """One SP step: apply the next operator, or reach the terminal decision (True)."""
        assert self.scene is not None
        return self.scene.step(self.target.cls, self.target.name)

    def abandon_scene(self) -> None:
        """Drop a scene whose processing was interrupted: no decision, no evidence from it."""
        self.scene = None
        self.sp = None

    def scene_feedback(self) -> str:
        return "" if self.scene is None else self.scene.feedback()

    def update_beliefs(self, k: int) -> VSObservation:
        """Update with the scene's decision for VS action ``k`` (the blackboard's action)."""
        assert self.scene is not None
        obs = self.scene.observation(self.config.sharpen)
        self.search.sibling_log_odds += self.scene.sibling_evidence()
        self.search.observe(k, obs)
        cost = self.scene.sp.cost_units
        self.time_units += self.time_model.action_units + cost
        self.operator_units += cost
        self.steps += 1
        self.kb.advance()
        if not self.config.fixed_kb:
            seen = self.scene.scene.seen_objects()
            if self.kb.tell_seen(seen, self.plan.room_of, self.streams.sensing):
                self.kb_dirty = True
        for hook in self.hooks:
            hook.after_look(self)
        self.scene = None
        return obs

    def note_failed_step(self) -> None:
        """A step that ended early (blocked, stuck, no viewpoint) still spent an action's time."""
        self.failed_steps += 1
        self.time_units += self.time_model.action_units

    # ------------------------------------------------------------------ termination
    @property
    def p_absent(self) -> float:
        return self.search.p_absent

    def check_termination(self) -> str | None:
        """Decide found / absent / timeout (DESIGN 6), for this mission's ending and every one
        it watches; the outcome, or None to go on."""
        if self.outcome is not None:  # decided before the check (no viewpoint left)
            self._end_watched(self.outcome)
            return self.outcome
        mine = self._decision(self.ending)
        theirs = [(e, self._decision(e)) for e in self._watching]
        for e, d in theirs:  # before the KB hears of a find
            if d is not None and d[0] != "found":
                self._end(e, *d[:2])
        if mine is not None:
            self.outcome, self.claimed_cell, probability = mine
            if self.outcome == "found" and self.claimed_cell is not None:
                self._tell_found(self.claimed_cell, probability)
        for e, d in theirs:
            if d is not None and d[0] == "found":
                if self.outcome == "found" or self.config.fixed_kb:
                    self._end(e, *d[:2])  # the KB heard what its own mission would tell it
                else:  # its find would tell the KB what this one's does not: not recorded
                    self._watching.remove(e)
        return self.outcome

    def _decision(self, ending: Ending) -> tuple[str, Cell | None, float] | None:
        """The outcome, the claimed cell and its belief a mission with ``ending`` decides now,
        or None to go on."""
        c, s = self.config, self.search
        t = termination(
            s.belief, s.p_absent_of(ending.existence), c.found_threshold, c.absent_threshold,
            s.grid,
        )  # fmt: skip
        if t is not None:
            return t.outcome, t.cell, t.probability
        limit = c.time_limit_units is not None and self.time_units >= c.time_limit_units
        if not limit and self.steps + self.failed_steps < c.max_steps:
            return None
        if ending.absent_at_time_limit:
            return "absent", None, 0.0
        cell = s.grid.cell_of_state(int(np.argmax(s.belief))) if s.belief.size else None
        return "timeout", cell, 0.0

    # ------------------------------------------------------------------ other endings
    def watch(self, endings: Iterable[Ending]) -> None:
        """Also decide, at every check, how a mission with each of ``endings`` would end (the
        rest is the same mission: the existence strategy only tracks p(¬E) and is read only
        here), and keep the state it would end in (:attr:`ended`) until this one ends. Call it
        before the first tick."""
        for e in endings:
            if e != self.ending and e not in self._watching and e not in self.ended:
                self.search.track(e.existence)
                self._watching.append(e)

    def give_up(self, outcome: str) -> None:
        """End the mission with ``outcome`` unless it has one (the run's tick bound), and every
        watched ending still open with ``outcome`` too."""
        self.outcome = self.outcome or outcome
        self._end_watched(outcome)

    def _end_watched(self, outcome: str) -> None:
        """Every watched ending still open ends now with ``outcome``, claiming no cell (as
        its own mission would: no viewpoint left, the tick bound)."""
        for e in list(self._watching):
            self._end(e, outcome, None)

    def _end(self, ending: Ending, outcome: str, cell: Cell | None) -> None:
        self._watching.remove(ending)
        self.ended[ending] = self.end_state(ending, outcome, cell)

    def end_state(
        self, ending: Ending | None = None, outcome: str | None = None, cell: Cell | None = None
    ) -> EndState:
        """The mission as it stands, ended with ``outcome`` claiming ``cell`` under ``ending``
        (by default its own ending, outcome and claim)."""
        if ending is None:
            ending, outcome, cell = self.ending, self.outcome, self.claimed_cell
        b = self.search.belief
        return EndState(
            ending=ending,
            outcome=outcome,
            claimed_cell=cell,
            time_units=self.time_units,
            operator_units=self.operator_units,
            path_length_m=self.path_length_m,
            human_queries=self.human_queries,
            kb_revisions=self.kb.revisions,
            kb_conflicts=len(self.kb.conflicts),
            decisions=self.decisions,
            planning_s=self.planning_s,
            p_absent=self.search.p_absent_of(ending.existence),
            belief_max=float(b.max()) if b.size else 0.0,
            events=tuple(dict(e) for e in self.events),
            threshold_range=self.asking.threshold_range(),
            at_s=time.perf_counter(),
        )

    def _tell_found(self, cell: Cell, probability: float) -> None:
        """The KB learns where the target was found (a later mission starts from it)."""
        room = self.plan.room_of(cell)
        if room is not None and not self.config.fixed_kb:
            self.kb.tell_location(self.target.name, room, "sensor", float(min(1.0, probability)))

    # ------------------------------------------------------------------ views for the tree
    def belief_map(self) -> FloatArray:
        return self.search.grid.to_map(self.search.belief)


def search_grid(
    plan: FloorPlan, opaque: npt.NDArray[np.bool_], inaccessible: Iterable[str] = ()
) -> SearchGrid:
    """The VS-POMDP's search space of ``plan``: door cells count as passable, ``opaque`` says
    what blocks the camera, and the rooms named ``inaccessible`` hold no states."""
    return SearchGrid.from_arrays(
        plan.room_index,
        opaque,
        plan.passable | plan.door_mask,
        plan.cell_size_m,
        plan.rooms,
        inaccessible=sorted(inaccessible),
    )
