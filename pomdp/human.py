"""Asking a human: when (normalized entropy), what (target room or room accessibility), and a
simulated human that answers with a scenario's rates (paper section 3.5, DESIGN 6).

Templates (paper): "Where is the [object]?" — "In [room]." / "I do not know."; "Is [room]
accessible?" — "Yes." / "No." / "I do not know." A question costs ``TimeModel.question_units``.

Trigger: a human is near and ``H(B) / ln N`` exceeds the threshold, ``N`` the number of states
(normalized entropy in [0, 1]; 0 for ``N ≤ 1``).

Question: "is [room] accessible?" when a room of doubtful accessibility (unknown, or its door
found closed) holds at least as much prior mass as the likeliest accessible room, since the
target is then as likely behind it as anywhere the robot can search; otherwise "where is it?".

Simulated answers: correct, "I do not know" or wrong with the scenario's rates; a wrong "where"
names another room drawn uniformly, a wrong accessibility answer is the opposite. For an absent
target the correct "where" answer is "I do not know" (the template has no other).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np
import numpy.typing as npt

from asppomdp.settings import ANSWER_DEFAULTS
from pomdp.grid_model import FloatArray, SearchGrid
from pomdp.vs_pomdp import entropy

QuestionKind = Literal["where", "accessible"]


def normalized_entropy(belief: npt.ArrayLike) -> float:
    """H(B) / ln N in [0, 1] over the ``N`` entries of the belief."""
    b = np.asarray(belief, dtype=np.float64)
    if b.size <= 1:
        return 0.0
    total = b.sum()
    if not total > 0:
        return 0.0
    return float(min(1.0, max(0.0, entropy(b / total) / math.log(b.size))))


def should_ask(belief: npt.ArrayLike, human_present: bool, threshold: float) -> bool:
    """Ask when a human is near and the normalized entropy exceeds ``threshold``."""
    return bool(human_present) and normalized_entropy(belief) > threshold


@dataclass(frozen=True)
class Question:
    kind: QuestionKind
    room: str | None = None


@dataclass(frozen=True)
class Answer:
    """A human's answer: a room ("where"), a yes/no ("accessible"), or ``unknown``.

    ``correct`` is what the simulator knows and the robot does not (for logging experiments).
    """

    question: Question
    unknown: bool
    room: str | None = None
    accessible: bool | None = None
    correct: bool | None = None


def choose_question(
    belief: FloatArray,
    grid: SearchGrid,
    doubtful_rooms: Iterable[str] = (),
    room_prior: npt.ArrayLike | None = None,
) -> Question:
    """The question to ask (module docstring). ``room_prior`` is the ASP room distribution,
    which alone covers rooms the belief cannot (inaccessible ones hold no states)."""
    doubtful = [r for r in doubtful_rooms if r in grid.room_names]
    if doubtful and room_prior is not None:
        prior = np.asarray(room_prior, dtype=np.float64)
        acc = np.array(grid.accessible, dtype=bool)
        best_doubt = max(doubtful, key=lambda r: prior[grid.room_names.index(r)])
        best_acc = float(np.max(prior[acc & ~np.isin(grid.room_names, doubtful)], initial=0.0))
        if prior[grid.room_names.index(best_doubt)] >= best_acc:
            return Question("accessible", best_doubt)
    return Question("where")


@dataclass(frozen=True)
class HumanRates:
    """Probabilities of a correct, "I do not know" and wrong answer (they must sum to one)."""

    correct: float = ANSWER_DEFAULTS.correct
    unknown: float = ANSWER_DEFAULTS.unknown
    wrong: float = ANSWER_DEFAULTS.wrong

    def __post_init__(self) -> None:
        p = (self.correct, self.unknown, self.wrong)
        if min(p) < 0 or not math.isclose(sum(p), 1.0, abs_tol=1e-9):
            raise ValueError(f"answer rates must be non-negative and sum to 1, got {p}")


class SimulatedHuman:
    """Answers questions about the true world with :class:`HumanRates`."""

    def __init__(self, rates: HumanRates, rng: np.random.Generator, rooms: Sequence[str]) -> None:
        self.rates = rates
        self.rng = rng
        self.rooms = tuple(rooms)

    def _kind(self) -> str:
        r = self.rates
        return str(
            self.rng.choice(["correct", "unknown", "wrong"], p=[r.correct, r.unknown, r.wrong])
        )

    def answer(self, question: Question, truth: str | bool | None) -> Answer:
        """``truth``: the target's room (``None`` if absent) for "where", a bool otherwise."""
        kind = self._kind()
        if kind == "unknown":
            return Answer(question, True, correct=None)
        if question.kind == "where":
            if not (truth is None or isinstance(truth, str)):
                raise ValueError("the truth of a 'where' question is a room name or None")
            if kind == "correct":
                return Answer(question, truth is None, room=truth, correct=True)
            others = [r for r in self.rooms if r != truth]
            if not others:
                return Answer(question, True, correct=None)
            return Answer(question, False, room=str(self.rng.choice(others)), correct=False)
        if not isinstance(truth, bool):
            raise ValueError("the truth of an 'accessible' question is a bool")
        value = truth if kind == "correct" else not truth
        return Answer(question, False, accessible=value, correct=kind == "correct")
