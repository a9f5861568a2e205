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
from bt.scene import JointScene, SceneRun, placed_objects
from bt.streams import RandomStreams
from pomdp.existence import termination
from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.human import Answer, HumanRates, Question, SimulatedHuman
from pomdp.policies import SINGLE_TARGET_POLICIES, NoActionError, Policy, make_policy
from pomdp.scene_context import expected_objects_per_state
from pomdp.search_state import SearchState
from pomdp.sensing import SensingModel
from pomdp.sp_pomdp import (
    SceneProcessor,
    SPConfig,
)
from pomdp.visibility import VSAction
from pomdp.vs_pomdp import TimeModel, VSObservation, entropy
from reasoning.priors import Prior
from robot.backend import Backend, Navigation, NavStatus
from robot.floorplan import FloorPlan
from robot.world import Target, World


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


@dataclass
class TargetSearch:
    """One target of a mission: its search state (VS belief, evidence, p(¬E)), its prior, its
    questions' state, and how and when it was decided."""

    target: Target
    search: SearchState
    asking: Asking
    prior: Prior | None = None
    outcome: str | None = None
    claimed_cell: Cell | None = None
    decided_units: float | None = None  # the mission's time when it was decided

    @property
    def decided(self) -> bool:
        return self.outcome is not None


@dataclass(frozen=True)
class TargetEnd:
    """How one target of a mission ended (the outcome document's ``targets`` entry)."""

    target: str
    outcome: str | None
    claimed_cell: Cell | None
    time_units: float
    p_absent: float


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
    targets: tuple[TargetEnd, ...] = ()


class MissionHook(Protocol):
    """What an experiment adds to a mission (:attr:`Mission.hooks`, e.g.
    :class:`bt.hooks.KnowledgeAdditions`)."""

    def after_look(self, mission: Mission) -> None:
        """Called after each look's update, once what the look taught is queued for the KB."""
        ...


class Mission:
    """One search for ``world.targets`` by ``backend``, with the KB in ``kb``; ``hooks`` are
    an experiment's additions.

    With several targets (docs/ARCHITECTURE.md, "Several targets") each has its own
    :class:`TargetSearch`; one KB snapshot gives every prior, one look serves every target not
    yet decided, and the mission ends when each is decided or time runs out. :attr:`search`,
    :attr:`target`, :attr:`prior` are the first undecided target's (the one views of a single
    belief show), :attr:`asking` that of the last target a question was weighed for.
    """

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
        self.plan = world.floorplan
        self.time_model = TimeModel(travel_cost=config.travel_cost)
        self.policy: Policy = make_policy(config.policy, streams.policy)
        if len(world.targets) > 1 and config.policy in SINGLE_TARGET_POLICIES:
            raise ValueError(f"policy {config.policy!r} searches for one target at a time")
        self.sp_config = SPConfig.from_sensing(sensing.sp)
        human = SimulatedHuman(config.human_rates, streams.human, self.plan.rooms)
        answered: set[str] = set()
        self.inaccessible: frozenset[str] = frozenset()
        grid = self._grid()
        self.targets = [
            TargetSearch(
                t,
                SearchState(grid, sensing, self.time_model, config.merge, config.existence),
                Asking(human, answered),
            )
            for t in world.targets
        ]
        self._asked = self.targets[0]
        self.facts: KBFacts | None = None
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
        # the scene being processed (every undecided target's run), the first target's run of
        # it, and the SP of the last one (the viewer shows its decision)
        self.joint: JointScene | None = None
        self.scene: SceneRun | None = None
        self.sp: SceneProcessor | None = None
        self._info_value = self.sp_config.info_value
        self.rooms = RoomSearch(self.plan) if config.planner == "asp" else None

    # ------------------------------------------------------------------ the targets
    @property
    def focus(self) -> TargetSearch:
        """The first target not yet decided (the first target once all are)."""
        if len(self.targets) == 1:
            return self.targets[0]
        return next((ts for ts in self.targets if not ts.decided), self.targets[0])

    @property
    def search(self) -> SearchState:
        return self.focus.search

    @property
    def target(self) -> Target:
        return self.focus.target

    @property
    def prior(self) -> Prior | None:
        return self.focus.prior

    @property
    def asking(self) -> Asking:
        return self._asked.asking

    def undecided(self) -> list[TargetSearch]:
        return [ts for ts in self.targets if not ts.decided]

    def _active(self) -> list[TargetSearch]:
        """The targets the next prior, look or update is for: those not yet decided (all of
        them once every one is, as a tree ticked past its end still works on them)."""
        return self.undecided() or self.targets

    # ------------------------------------------------------------------ grid and accessibility
    def _grid(self) -> SearchGrid:
        # the robot believes doors open (walls alone occlude) until it finds them closed
        return search_grid(self.plan, self.plan.walls, self.inaccessible)

    def _set_inaccessible(self, rooms: frozenset[str]) -> None:
        """Rebase the search when the set of inaccessible rooms changes."""
        if rooms == self.inaccessible:
            return
        self.inaccessible = rooms
        grid = self._grid()
        for ts in self.targets:
            ts.search.rebase(grid)
        self.events.append({"step": self.kb.step, "event": "rooms", "inaccessible": sorted(rooms)})

    # ------------------------------------------------------------------ KB, prior, merge
    def query_kb(self) -> KBFacts:
        self.facts = self.kb.snapshot()
        self._set_inaccessible(self.facts.inaccessible)
        return self.facts

    def generate_prior(self) -> Prior:
        """Every undecided target's prior from the one snapshot; the first one's."""
        assert self.facts is not None
        h, rooms = self.world.hierarchy, self.plan.rooms
        several = len(self.targets) > 1
        for ts in self._active():
            name = ts.target.name if several else None
            ts.prior = self.kb.prior(self.facts, ts.target.cls, h, rooms, target=name)
        self.kb_dirty = False
        assert self.prior is not None
        return self.prior

    def merge_prior(self) -> None:
        for ts in self._active():
            p = ts.prior
            assert p is not None
            ts.search.merge(p.dirichlet, p.alpha0, p.p_absent)
            ts.asking.merged(ts.search.room_belief())

    # ------------------------------------------------------------------ human feedback
    def look_for_human(self) -> bool:
        """Whether a human is near for this search step: the simulation's draw (the human
        stream), made once a step by its own node so the condition that reads it draws
        nothing. The presence probability, entropy threshold and re-ask bound are read here and
        in :meth:`need_human` only: experiments take one mission's row for trials alike but
        for them (:meth:`bt.human.Asking.decides_as`, bt/experiments/trials.py)."""
        first = self.targets[0].asking
        near = first.look(self.streams.human, self.config.human_presence_prob)
        for ts in self.targets[1:]:
            ts.asking.heard_look(first)
        return near

    def need_human(self, present: bool) -> bool:
        """The entropy trigger (DESIGN 6) with the re-ask rule (:class:`bt.human.Asking`);
        ``present`` is what :meth:`look_for_human` drew. With several targets a question is
        weighed for the undecided one whose belief's entropy is the highest, with its own
        re-ask rule."""
        c = self.config
        if len(self.targets) > 1:
            self._asked = max(self.undecided() or self.targets, key=_entropy_of)
        s = self._asked.search
        closed = self.kb.closed_rooms_seen
        return self.asking.need(
            present, s.belief, s.room_belief(), closed, c.entropy_threshold, c.reask_tv
        )

    def ask_human(self) -> tuple[Question, Answer]:
        """Ask about the target :meth:`need_human` weighed, charge the question's time (once)
        and tell the KB the answer (at a new KB step)."""
        ts = self._asked
        s = ts.search
        room_prior = ts.prior.dirichlet if ts.prior is not None else None
        q = self.asking.question(s.belief, s.grid, self.kb.closed_rooms_seen, room_prior)
        a = self.asking.human.answer(q, self._truth(q, ts.target))
        self.time_units += self.time_model.question_units
        self.human_queries += 1
        self.kb.advance()
        c = self.config
        about = ts.target.name if len(self.targets) > 1 else None
        told, event = self.asking.take_in(
            self.kb, a, s.room_belief(), c.human_confidence, c.fixed_kb, target=about
        )
        self.kb_dirty = self.kb_dirty or told
        self.events.append(event)
        return q, a

    def _truth(self, q: Question, target: Target) -> str | bool | None:
        """What the simulated human knows, from the simulator (declared :class:`Backend`
        queries): ``target``'s room (None if absent), or whether the room's doors are open."""
        if q.kind == "where":
            return self.backend.object_room(target.name)
        assert q.room is not None
        return self.backend.is_room_open(q.room)

    # ------------------------------------------------------------------ acting
    def plan_rooms(self) -> PlanRecord | None:
        """Replan the rooms if the KB revised or the current room's search ended (with
        ``planner = "asp"``), and ask the human near to open a door when the plan says so; the
        new plan's record (also in :attr:`events`), or None."""
        if self.rooms is None:
            return None
        t0 = time.perf_counter()
        record = self.rooms.update(self, self.kb.step)
        self.planning_s += time.perf_counter() - t0
        if record is not None:
            self.events.append(record.as_json())
        room = self.rooms.room_to_ask(self)
        if room is not None:  # the plan asks the human near to open the current room's door
            self.time_units += self.time_model.question_units
            self.human_queries += 1
            self.kb.advance()
            told, event = self.rooms.ask_open(self, room)
            self.kb_dirty = self.kb_dirty or told
            self.events.append(event)
        return record

    def select_action(self, room: str | None = None) -> VSAction | None:
        """The policy's next action; with ``room``, among the views into it (the belief the
        policy weighs is the room's part of the belief)."""
        t0 = time.perf_counter()
        belief = self.beliefs()
        if room is not None:
            inside = self.search.grid.state_room == self.search.grid.room_names.index(room)
            total = belief[..., inside].sum(axis=-1, keepdims=True)
            if np.all(total > 0.0):
                belief = np.where(inside, belief, 0.0) / total
        try:
            action = self.policy.choose(belief, self.backend.robot_cell(), self.search.vs)
        except NoActionError:
            action = None
        self.planning_s += time.perf_counter() - t0
        self.decisions += 1
        self.action = action
        if action is not None:
            cell = self.backend.robot_cell()
            self._info_value = self.search.nat_value(action.index, cell, self.beliefs())
        if action is None:
            self.events.append({"step": self.kb.step, "event": "no-action"})
            self._decide_without_action()
        return action

    def beliefs(self) -> FloatArray:
        """The belief the policy weighs: the one target's, or a stack of the undecided
        targets' (one row each)."""
        if len(self.targets) == 1:
            return self.search.belief
        return np.stack([ts.search.belief for ts in self._active()])

    def _decide_without_action(self) -> None:
        """No reachable viewpoint is left: judge the undecided targets absent (what is left
        can't be seen)."""
        for ts in self.undecided():
            self._settle(ts, "absent", None)
        self.outcome = self._overall() if len(self.targets) > 1 else "absent"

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
        """Face ``look_at`` from ``viewpoint`` (the action on the blackboard) and start the SP,
        one run of it for every undecided target on the one view."""
        for ts in self.targets:
            ts.search.mark_taken(viewpoint, look_at)
        scene = self.backend.observe(look_at)
        runs = [
            (
                ts.target.name,
                ts.target.cls,
                SceneRun.on(
                    scene,
                    self.backend,
                    self.plan,
                    ts.search,
                    self.sp_config,
                    self._info_value,
                    self._expected_objects(ts),
                ),
            )
            for ts in self._active()
        ]
        self.joint = JointScene(runs)
        self.scene = runs[0][2]
        self.sp = self.scene.sp

    def _expected_objects(self, ts: TargetSearch) -> tuple[FloatArray, FloatArray]:
        """Expected siblings and other objects per state, from where the KB places them."""
        locations = self.facts.locations if self.facts is not None else {}
        t, grid = ts.target, ts.search.grid
        counts = placed_objects(self.kb.classes, locations, t.name, t.cls, grid)
        prior = ts.prior.dirichlet if ts.prior is not None else None
        return expected_objects_per_state(grid, *counts, class_prior=prior)

    def step_scene(self) -> bool:
        """One SP step: apply the next operator, or reach the terminal decision (True)."""
        assert self.joint is not None
        return self.joint.step()

    def abandon_scene(self) -> None:
        """Drop a scene whose processing was interrupted: no decision, no evidence from it."""
        self.joint = None
        self.scene = None
        self.sp = None

    def scene_feedback(self) -> str:
        return "" if self.joint is None else self.joint.feedback()

    def update_beliefs(self, k: int) -> VSObservation:
        """Update every target the scene was processed for with its decision for VS action
        ``k`` (the blackboard's action); the operators' time is charged once. Returns the
        first target's observation."""
        assert self.joint is not None and self.scene is not None
        first: VSObservation | None = None
        for name, _, run in self.joint.runs:
            search = next(ts.search for ts in self.targets if ts.target.name == name)
            obs = run.observation(self.config.sharpen)
            search.sibling_log_odds += run.sibling_evidence()
            search.observe(k, obs)
            if first is None:
                first = obs
        assert first is not None
        obs = first
        cost = self.joint.cost_units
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
        self.joint = None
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
        if len(self.targets) > 1:
            return self._check_targets()
        mine = self._decision(self.ending)
        theirs = [(e, self._decision(e)) for e in self._watching]
        for e, d in theirs:  # before the KB hears of a find
            if d is not None and d[0] != "found":
                self._end(e, *d[:2])
        if mine is not None:
            self.outcome, self.claimed_cell, probability = mine
            self._settle(self.targets[0], self.outcome, self.claimed_cell)
            if self.outcome == "found" and self.claimed_cell is not None:
                self._tell_found(self.target, self.claimed_cell, probability)
        for e, d in theirs:
            if d is not None and d[0] == "found":
                if self.outcome == "found" or self.config.fixed_kb:
                    self._end(e, *d[:2])  # the KB heard what its own mission would tell it
                else:  # its find would tell the KB what this one's does not: not recorded
                    self._watching.remove(e)
        return self.outcome

    def _check_targets(self) -> str | None:
        """:meth:`check_termination` with several targets: each undecided one is decided by
        its own belief and p(¬E); a find is told to the KB (a revision for the others). The
        mission ends once each is decided, or at the time limit with the rest undecided."""
        for ts in self.undecided():
            d = self._decision(self.ending, ts.search, at_limit=False)
            if d is not None:
                self._settle(ts, d[0], d[1])
                if d[0] == "found" and d[1] is not None:
                    self._tell_found(ts.target, d[1], d[2])
        left = self.undecided()
        if left and not self._at_limit():
            return None
        for ts in left:
            d = self._decision(self.ending, ts.search, at_limit=True)
            assert d is not None
            self._settle(ts, d[0], d[1])
        self.outcome = self._overall()
        self.claimed_cell = self.targets[0].claimed_cell
        return self.outcome

    def _settle(self, ts: TargetSearch, outcome: str, cell: Cell | None) -> None:
        """``ts`` is decided now: ``outcome``, claiming ``cell``."""
        ts.outcome, ts.claimed_cell, ts.decided_units = outcome, cell, self.time_units
        if len(self.targets) > 1:
            self.events.append(
                {
                    "step": self.kb.step,
                    "event": "decided",
                    "target": ts.target.name,
                    "outcome": outcome,
                    "cell": None if cell is None else list(cell),
                }
            )

    def _overall(self) -> str:
        outcomes = [ts.outcome for ts in self.targets]
        assert None not in outcomes
        return overall_outcome([str(o) for o in outcomes])

    def _at_limit(self) -> bool:
        c = self.config
        limit = c.time_limit_units is not None and self.time_units >= c.time_limit_units
        return limit or self.steps + self.failed_steps >= c.max_steps

    def _decision(
        self, ending: Ending, search: SearchState | None = None, at_limit: bool | None = None
    ) -> tuple[str, Cell | None, float] | None:
        """The outcome, the claimed cell and its belief a mission with ``ending`` decides now
        for the target of ``search`` (the first), or None to go on; ``at_limit`` says whether
        the time limit is reached (by default, read)."""
        c = self.config
        s = self.search if search is None else search
        t = termination(
            s.belief, s.p_absent_of(ending.existence), c.found_threshold, c.absent_threshold,
            s.grid,
        )  # fmt: skip
        if t is not None:
            return t.outcome, t.cell, t.probability
        if not (self._at_limit() if at_limit is None else at_limit):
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
        if len(self.targets) > 1 and any(e != self.ending for e in endings):
            raise ValueError("a mission of several targets watches no other ending")
        for e in endings:
            if e != self.ending and e not in self._watching and e not in self.ended:
                self.search.track(e.existence)
                self._watching.append(e)

    def give_up(self, outcome: str) -> None:
        """End the mission with ``outcome`` unless it has one (the run's tick bound), and every
        watched ending still open with ``outcome`` too."""
        if self.outcome is None:
            for ts in self.undecided():
                self._settle(ts, outcome, None)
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
        own = ending is None
        if ending is None:
            ending, outcome, cell = self.ending, self.outcome, self.claimed_cell
        b = self.search.belief
        targets = tuple(
            TargetEnd(
                ts.target.name,
                ts.outcome if own or len(self.targets) > 1 else outcome,
                ts.claimed_cell if own or len(self.targets) > 1 else cell,
                self.time_units if ts.decided_units is None else ts.decided_units,
                ts.search.p_absent_of(ending.existence),
            )
            for ts in self.targets
        )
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
            targets=targets,
        )

    def _tell_found(self, target: Target, cell: Cell, probability: float) -> None:
        """The KB learns where ``target`` was found (the other targets' priors, and a later
        mission, start from it)."""
        room = self.plan.room_of(cell)
        if room is not None and not self.config.fixed_kb:
            p = float(min(1.0, probability))
            if self.kb.tell_location(target.name, room, "sensor", p) and len(self.targets) > 1:
                self.kb_dirty = True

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


def overall_outcome(outcomes: Sequence[str]) -> str:
    """A mission's outcome over its targets' (DESIGN 11): theirs when they share one, else
    ``decided`` (each found or absent) or ``timeout`` (one was not decided in time)."""
    kinds = set(outcomes)
    if len(kinds) == 1:
        return kinds.pop()
    return "timeout" if "timeout" in kinds else "decided"


def _entropy_of(ts: TargetSearch) -> float:
    return entropy(ts.search.belief)
