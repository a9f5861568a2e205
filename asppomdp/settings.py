"""The search's settings, declared once: names, types, bounds, defaults and what they mean.

- :class:`SearchSettings` is a scenario's ``[search]`` section (DESIGN 3, 6):
``robot.scenario.load``
  validates the TOML table as this dataclass (pydantic reads the bounds in the annotations; a
  key not declared here is refused) and the scenario carries it as ``Scenario.search``.
- :class:`MissionSettings` adds what a mission reads beyond the section; ``bt.mission``'s
  ``MissionConfig`` extends it with the human's answer rates (a ``pomdp`` type).
- :data:`RUN_OVERRIDES` and :data:`RUN_SETTINGS` name the settings a run (``bt.runner``'s
  ``RunOptions``) and an experiment's trial (``TrialSpec``, whose fields are the trial CSV's
  columns) set: copies between them go by these names (``dataclasses.fields``), and their
  defaults are read from here.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated

from pydantic import Field

from asppomdp.names import ExistenceName, MergeName, PlannerName, PolicyName

Probability = Annotated[float, Field(ge=0, le=1)]


@dataclass(frozen=True)
class SearchSettings:
    """A scenario's ``[search]`` section (defaults DESIGN 6's)."""

    # the VS policy (pomdp.policies.make_policy)
    policy: PolicyName = "info-gain"
    # how the ASP prior is merged into the belief (pomdp.merging.make_merger)
    merge: MergeName = "bayesian"
    # p(¬E) tracking: the paper's equations, exact Bayes, or none (pomdp.existence)
    existence: ExistenceName = "paper"
    # found when one cell's belief exceeds this, absent when p(¬E) exceeds that (paper §3.4)
    found_threshold: Annotated[float, Field(gt=0, lt=1)] = 0.8
    absent_threshold: Annotated[float, Field(gt=0, lt=1)] = 0.9
    # time units per cell driven; a look costs 1 unit besides (pomdp.vs_pomdp.TimeModel)
    travel_cost: Annotated[float, Field(ge=0)] = 0.1


@dataclass(frozen=True)
class MissionSettings(SearchSettings):
    """Every plain setting of one mission: the ``[search]`` section's and these."""

    # the scenario's ``[scenario] time_limit``; None: no limit
    time_limit_units: float | None = 100.0
    # ask a human when one is near and H(B)/ln N exceeds this (``[human] entropy_threshold``)
    entropy_threshold: Probability = 0.6
    # a human is near after each action with this probability (``[human] presence_prob``)
    human_presence_prob: Probability = 0.5
    # confidence of a human's answer told to the KB
    human_confidence: float = 0.7
    # let the SP region sharpen the binary VS observation (DESIGN 6 option); the mission
    # updates with the scene's likelihood, which is region-resolved already
    sharpen: bool = False
    # a safety net when there is no time limit
    max_steps: int = 400
    # every ``knowledge_additions_every`` actions the KB is told the rooms of
    # ``knowledge_additions_count`` objects it did not know (learning from elsewhere, paper §4;
    # bt.hooks.KnowledgeAdditions, a hook the runner adds)
    knowledge_additions_every: int = 0
    knowledge_additions_count: int = 2
    # a "where" question already answered is not asked again until the belief over rooms has
    # moved this far (total variation) from what it was once the answer was taken in; None
    # asks whenever the entropy trigger fires (the paper's rule)
    reask_tv: float | None = 0.3
    # the H3 baseline without existence tracking claims "absent" when the time limit passes
    # without a find, as the paper's does
    absent_at_time_limit: bool = False
    # the KB learns no object locations during the mission (seen objects, knowledge added,
    # the found target; a door found closed is still told, it shapes the search space)
    fixed_kb: bool = False
    # the search over rooms: "none", the flat VS-POMDP (the paper's); "asp", an ASP plan of the
    # rooms, the VS policy searching the plan's current room (bt.room_search)
    planner: PlannerName = "none"


@dataclass(frozen=True)
class AnswerRates:
    """A simulated human's probabilities of a correct, "I do not know" and wrong answer (the
    scenario's ``[human.answers]``; they must sum to one)."""

    correct: Probability = 0.7
    unknown: Probability = 0.2
    wrong: Probability = 0.1


# settings a run or trial may set over its scenario's; None there means "the scenario's"
RUN_OVERRIDES = (
    "policy",
    "merge",
    "existence",
    "entropy_threshold",
    "time_limit_units",
    "human_presence_prob",
    "knowledge_additions_every",
)
# settings a run or trial always sets (None is a value: reask_tv=None is the paper's rule)
RUN_SETTINGS = ("absent_at_time_limit", "fixed_kb", "reask_tv")

DEFAULTS = MissionSettings()
ANSWER_DEFAULTS = AnswerRates()
