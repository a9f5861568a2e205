"""The mission's behaviours: thin py_trees wrappers over :class:`bt.mission.Mission`.

Lifecycle (STYLE, from py_trees): ``__init__`` takes a name only, so the tree renders offline;
``setup(mission=...)`` receives the mission (KB, POMDPs, backend); ``initialise`` starts the
work; ``update`` never blocks, sets ``feedback_message`` and returns a status; ``terminate``
cleans up. The work itself is done by the mission's methods.

Blackboard keys (declared per behaviour with their access): ``belief`` (HxW map), ``prior``,
``p_absent``, ``human_near``, ``question``, ``answer``, ``action``, ``nav``, ``scene``,
``observation``, ``time_units``, ``kb_step``, ``kb_revisions``, ``outcome``, ``targets`` (each
target's outcome so far, in the order given). Each behaviour writes its own keys, from what
its mission method returned or the mission exposes. The step's data flows through it:
"Select VS action" WRITEs ``action`` (viewpoint, look-at cell, action index); "Navigate",
"Process scene" and "Update beliefs" READ it and hand it to the mission.
"Look for a human" WRITEs ``human_near`` and the condition "No need to ask?" READs it, so no
condition draws a random number. With ``--planner asp``, "Plan rooms" WRITEs ``plan`` (the rooms
in order, the current one, the doors to ask open, the expected cost) and "Select VS action"
READs it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import py_trees
from py_trees.common import Access, Status

if TYPE_CHECKING:
    from bt.mission import Mission


class MissionBehaviour(py_trees.behaviour.Behaviour):
    """Base: holds the mission given to :meth:`setup` and a blackboard client."""

    reads: tuple[str, ...] = ()
    writes: tuple[str, ...] = ()

    def __init__(self, name: str) -> None:
        super().__init__(name)
        self.mission: Mission | None = None
        self.bb = self.attach_blackboard_client(name=name)
        for key in self.reads:
            self.bb.register_key(key, access=Access.READ)
        for key in self.writes:
            self.bb.register_key(key, access=Access.WRITE)

    def setup(self, **kwargs: Any) -> None:
        mission = kwargs.get("mission")
        if mission is None:
            raise KeyError(f"{self.name}: setup() needs mission=...")
        self.mission = mission

    @property
    def m(self) -> Mission:
        assert self.mission is not None, f"{self.name}: tree not set up"
        return self.mission

    # what several behaviours write, projected from the mission the same way by each
    def write_search(self) -> None:
        """``belief`` (the HxW map) and ``p_absent``."""
        self.bb.belief = self.m.belief_map()
        self.bb.p_absent = self.m.p_absent

    def write_time(self) -> None:
        self.bb.time_units = round(self.m.time_units, 6)

    def write_outcome(self) -> None:
        self.bb.outcome = self.m.outcome
        self.bb.targets = {ts.target.name: ts.outcome for ts in self.m.targets}


class QueryKB(MissionBehaviour):
    """Solve the KB at the current step and read what the prior needs."""

    writes = ("kb_step", "kb_revisions")

    def update(self) -> Status:
        facts = self.m.query_kb()
        self.bb.kb_step = self.m.kb.step
        self.bb.kb_revisions = self.m.kb.revisions
        self.feedback_message = f"{len(facts.locations)} known locations at step {facts.step}"
        return Status.SUCCESS


class GeneratePrior(MissionBehaviour):
    """Postulates 1-3: Dirichlet and Beta priors from the answer set."""

    writes = ("prior",)

    def update(self) -> Status:
        prior = self.m.generate_prior()
        self.bb.prior = prior.as_json()
        best = prior.rooms[int(prior.dirichlet.argmax())]
        self.feedback_message = f"most likely room {best}, p(not E)={prior.p_absent:.2f}"
        return Status.SUCCESS


class MergePrior(MissionBehaviour):
    """Merge the ASP prior into the VS belief (dividing out what was merged before)."""

    writes = ("belief", "p_absent")

    def update(self) -> Status:
        self.m.merge_prior()
        self.write_search()
        self.feedback_message = f"merged ({self.m.config.merge})"
        return Status.SUCCESS


class KBUnchanged(MissionBehaviour):
    """Condition: SUCCESS while the KB has not been revised since the prior was generated."""

    def update(self) -> Status:
        return Status.FAILURE if self.m.kb_dirty else Status.SUCCESS


class LookForHuman(MissionBehaviour):
    """Whether a human is near for this step (the simulation draws it); always SUCCESS."""

    writes = ("human_near",)

    def update(self) -> Status:
        near = self.m.look_for_human()
        self.bb.human_near = near
        self.feedback_message = "a human is near" if near else "no human near"
        return Status.SUCCESS


class NoNeedToAsk(MissionBehaviour):
    """Condition: SUCCESS unless a human is near and the belief's normalized entropy is high.
    It draws nothing: whether a human is near is read from the blackboard."""

    reads = ("human_near",)

    def update(self) -> Status:
        need = self.m.need_human(bool(self.bb.human_near))
        self.feedback_message = self.m.asking.reason
        return Status.FAILURE if need else Status.SUCCESS


class AskHuman(MissionBehaviour):
    """Ask "Where is the target?" or "Is room accessible?" and tell the KB the answer."""

    writes = ("question", "answer", "time_units")

    def update(self) -> Status:
        q, a = self.m.ask_human()
        self.bb.question = f"{q.kind}:{q.room}"
        self.bb.answer = "unknown" if a.unknown else (a.room or a.accessible)
        self.write_time()
        self.feedback_message = f"{q} -> {a}"
        return Status.SUCCESS


class PlanRooms(MissionBehaviour):
    """With ``--planner asp``: replan the order of the rooms when the KB revised or the current
    room's search ended (:class:`bt.room_search.RoomSearch`); always SUCCESS."""

    writes = ("plan",)

    def update(self) -> Status:
        record = self.m.plan_rooms()
        rooms = self.m.rooms
        plan = rooms.plan if rooms is not None else None
        self.bb.plan = (
            None
            if plan is None
            else {
                "rooms": list(plan.rooms),
                "current": plan.order[0] if plan.order else None,
                "asks": sorted(plan.asks),
                "expected_cost": round(plan.expected_cost, 4),
            }
        )
        if record is not None:
            self.feedback_message = f"replanned ({record.reason}): {' > '.join(record.rooms)}"
        else:
            self.feedback_message = "plan stands" if plan is not None else "no plan"
        return Status.SUCCESS


class SelectVSAction(MissionBehaviour):
    """Pick the next VS action with the mission's policy."""

    writes = ("action",)

    def room(self) -> str | None:
        """The room to search in, or None for the whole belief."""
        return None

    def update(self) -> Status:
        action = self.m.select_action(self.room())
        self.bb.action = (
            None
            if action is None
            else {
                "look_at": action.target_cell,
                "from": action.viewpoint_cell,
                "index": action.index,
            }
        )
        if action is None:
            self.feedback_message = "no reachable viewpoint"
            return Status.FAILURE
        self.feedback_message = f"look at {action.target_cell} from {action.viewpoint_cell}"
        return Status.SUCCESS


class SelectPlannedVSAction(SelectVSAction):
    """Under a room plan, "Select VS action" chooses among the views into the current room."""

    reads = ("plan",)

    def room(self) -> str | None:
        plan = self.bb.plan
        return None if plan is None else plan["current"]


class Navigate(MissionBehaviour):
    """Drive to the chosen viewpoint; RUNNING while driving, FAILURE if blocked or stuck."""

    reads = ("action",)
    writes = ("nav", "time_units")

    def initialise(self) -> None:
        self.m.start_navigation(tuple(self.bb.action["from"]))

    def update(self) -> Status:
        status = self.m.step_navigation()
        self.bb.nav = {"state": status.state, "cell": status.cell}
        self.write_time()
        self.feedback_message = f"{status.state} at {status.cell}"
        if status.state == "running":
            return Status.RUNNING
        return Status.SUCCESS if status.state == "arrived" else Status.FAILURE

    def terminate(self, new_status: Status) -> None:
        if self.mission is not None:
            self.m.end_navigation(cancelled=new_status == Status.INVALID)


class ProcessScene(MissionBehaviour):
    """Run the SP-POMDP on the camera view: RUNNING per operator, then a terminal decision."""

    reads = ("action",)
    writes = ("scene",)

    def initialise(self) -> None:
        action = self.bb.action
        self.m.start_scene(tuple(action["from"]), tuple(action["look_at"]))

    def update(self) -> Status:
        done = self.m.step_scene()
        self.feedback_message = self.bb.scene = self.m.scene_feedback()
        return Status.SUCCESS if done else Status.RUNNING

    def terminate(self, new_status: Status) -> None:
        # interrupted (the tree stopped mid-scene): the half-processed scene is dropped; on
        # SUCCESS it stays for "Update beliefs", which uses and clears it
        if new_status == Status.INVALID and self.mission is not None:
            self.m.abandon_scene()


class UpdateBeliefs(MissionBehaviour):
    """Update the VS belief and existence with the scene's outcome; tell the KB what was seen."""

    reads = ("action",)
    writes = ("belief", "p_absent", "observation", "time_units", "kb_revisions")

    def update(self) -> Status:
        obs = self.m.update_beliefs(int(self.bb.action["index"]))
        self.write_search()
        self.bb.observation = {"detected": obs.detected, "confidence": obs.confidence}
        self.write_time()
        self.bb.kb_revisions = self.m.kb.revisions
        self.feedback_message = f"detected={obs.detected}"
        return Status.SUCCESS


class CheckTermination(MissionBehaviour):
    """Decide found / absent / timeout, target by target; SUCCESS either way (the loop reads
    ``outcome``)."""

    writes = ("outcome", "targets")

    def update(self) -> Status:
        outcome = self.m.check_termination()
        self.write_outcome()
        self.feedback_message = outcome or "continue"
        return Status.SUCCESS


class RecordFailedStep(MissionBehaviour):
    """A search step that ended early (blocked door, stuck robot, no viewpoint) still spent an
    action's time; the step ended before its own "Check termination", so decide here. SUCCESS:
    the failure is handled, and the next step starts on the next tick."""

    writes = ("time_units", "outcome", "targets")

    def update(self) -> Status:
        self.m.note_failed_step()
        outcome = self.m.check_termination()
        self.write_time()
        self.write_outcome()
        self.feedback_message = f"step {self.m.failed_steps} failed; {outcome or 'continue'}"
        return Status.SUCCESS


class SearchUntilDecided(py_trees.decorators.Decorator):
    """Repeat the search step until the mission has an outcome (found, absent or timeout).

    The decorator only repeats: a failed step is handled by the "Record failed step" node
    beside the step, so the rendered tree shows all the work.
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour) -> None:
        super().__init__(name=name, child=child)
        self.mission: Mission | None = None

    def setup(self, **kwargs: Any) -> None:
        self.mission = kwargs.get("mission")

    def update(self) -> Status:
        assert self.mission is not None
        if self.decorated.status in (Status.SUCCESS, Status.FAILURE):
            if self.mission.outcome is not None:
                self.feedback_message = self.mission.outcome
                return Status.SUCCESS
        return Status.RUNNING
