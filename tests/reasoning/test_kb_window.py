"""The KB's sliding window: a KB that grounds only its last steps answers like one that grounds
the whole history, for every read, conflict and retraction, and its cost stays flat."""

from __future__ import annotations

import clingo
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from asppomdp.errors import KBError
from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.hierarchy import ClassHierarchy
from reasoning.kb import KnowledgeBase

ROOMS = ("lab", "office", "kitchen", "hall")
HIERARCHY = ClassHierarchy.from_mapping(
    {"electronics": ["imaging", "computing"], "imaging": ["printer", "scanner"]}
)
OBJECTS = {
    "printer1": "printer", "printer2": "printer", "scanner1": "scanner", "laptop1": "computing"
}  # fmt: skip
KNOWN = {"printer1": "lab", "scanner1": "office"}


def make(window: int | None, rolling: bool = False) -> KnowledgeBase:
    """The per-step program's window by default; ``rolling``: the rolling program where it
    can (test_kb_rolling.py)."""
    return KnowledgeBase.from_facts(
        ROOMS, OBJECTS, HIERARCHY, KNOWN, tellable=["printer2"], window=window, rolling=rolling
    )


def random_fact(rng: np.random.Generator, step: int) -> clingo.Symbol:
    room = str(rng.choice(ROOMS))
    kind = int(rng.integers(6))
    if kind <= 1:
        return holds_in(str(rng.choice(sorted(OBJECTS))), room, step, negated=kind == 1)
    if kind <= 3:
        return holds_exists(str(rng.choice(["printer", "imaging", "scanner"])), room, step,
                            negated=kind == 3)  # fmt: skip
    return holds_accessible(room, step, negated=kind == 5)


def reads(kb: KnowledgeBase, step: int) -> tuple:
    return (
        sorted(kb.known_locations(step).items()),
        sorted(kb.known_absent(step)),
        sorted(kb.known_present(step)),
        sorted(kb.accessible_rooms(step)),
        sorted(kb.inaccessible_rooms(step)),
        kb._fluents_at(step, "in", False),  # no public read: what carries "not here" on
    )


def conflicts(found) -> list[tuple]:
    return [(c.step, c.retracted.text, tuple(k.text for k in c.kept)) for c in found]


def run_script(seed: int, window: int | None, steps: int = 40, rolling: bool = False) -> list:
    """A mission-like sequence: a tell or two per step (sources of mixed confidence), a few
    late facts and retractions, reads at the current step and sometimes an earlier one."""
    rng = np.random.default_rng(seed)
    kb = make(window, rolling)
    log: list = []
    told: list[clingo.Symbol] = []
    for step in range(2, steps + 2):
        facts = [random_fact(rng, step) for _ in range(int(rng.integers(1, 3)))]
        if rng.random() < 0.1:  # a late fact, told after its step (a delayed report)
            facts.append(random_fact(rng, int(rng.integers(1, step))))
        confidence = float(rng.choice([0.6, 0.9, 1.0]))
        log.append(conflicts(kb.tell(*facts, confidence=confidence)))
        told += facts
        if rng.random() < 0.1:
            victim = told[int(rng.integers(len(told)))]
            log.append(("retract", str(victim), kb.retract(victim)))
        log.append(reads(kb, step))
        if rng.random() < 0.1:
            log.append(reads(kb, int(rng.integers(1, step + 1))))
    log.append(sorted(kb.answer_set()))
    log.append([f.text for f in kb.facts])
    return log


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), window=st.sampled_from([1, 2, 3, 5, 16]))
def test_a_windowed_kb_answers_as_the_whole_history_does(seed: int, window: int) -> None:
    """Same reads, conflicts, retractions, facts and final answer set (compared as sorted
    sets), with and without a window."""
    assert run_script(seed, window) == run_script(seed, None)


def test_the_window_bounds_the_ground_program() -> None:
    """After 60 steps a windowed KB grounds at most its window of steps (having slid many
    times); the whole-history KB grounds all of them. A read before the window grounds the
    history again, and is right."""
    windowed, whole = make(4), make(None)
    for kb in (windowed, whole):
        for step in range(2, 62):
            kb.tell(holds_in("printer2", ROOMS[step % 4], step))
            kb.known_locations(step)
    assert windowed._program.horizon - windowed._program.start + 1 <= 4
    assert windowed._program.start > 50
    assert whole._program.start == 1
    assert windowed.known_locations(5) == whole.known_locations(5) == {
        "printer1": "lab", "scanner1": "office", "printer2": ROOMS[1]
    }  # fmt: skip
    assert windowed._program.start == 1  # the history was ground again for that read


def test_user_rule_files_keep_the_whole_history(tmp_path) -> None:
    """Rules of a user's file may look back more than one step: such a KB has no window."""
    rules = tmp_path / "r.lp"
    rules.write_text("#program step(t).\nseen_twice(O) :- holds(in(O,R),t), holds(in(O,R),t-5).\n")
    kb = KnowledgeBase.from_facts(ROOMS, OBJECTS, HIERARCHY, KNOWN, rule_files=[rules], window=2)
    for step in range(2, 20):
        kb.advance(step)
    assert kb._program.start == 1
    assert "seen_twice(printer1)" in kb.answer_set()


def test_window_must_be_positive() -> None:
    with pytest.raises(KBError, match="window"):
        make(0)


def _from_answer_set(kb: KnowledgeBase, step: int) -> tuple:
    """The reads of ``reads`` (bar the last) taken from the whole answer set's atoms."""
    found: dict[tuple[str, bool], set[tuple[str, ...]]] = {}
    for sym in kb.symbols(step):
        if sym.name == "holds" and sym.arguments[1].number == step:
            fl = sym.arguments[0]
            found.setdefault((fl.name, sym.positive), set()).add(
                tuple(a.name for a in fl.arguments)
            )
    get = lambda kind: found.get(kind, set())  # noqa: E731
    return (
        sorted((o, r) for o, r in get(("in", True))),
        sorted(get(("exists", False))),
        sorted(get(("exists", True))),
        sorted(r for (r,) in get(("accessible", True))),
        sorted(r for (r,) in get(("accessible", False))),
    )


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_reads_are_the_answer_sets_atoms(seed: int) -> None:
    """Each read tests only the atoms that can hold (told pairs for locations, classes at or
    below a told one for absences): what it returns is every such atom of the answer set, also
    after the window slides and for a superclass told absent long before."""
    rng = np.random.default_rng(seed)
    kb = make(6)
    kb.tell(holds_exists("electronics", "hall", 2, negated=True))
    for step in range(3, 25):
        kb.tell(random_fact(rng, step))
        for at in {step, int(rng.integers(1, step + 1))}:
            got = reads(kb, at)[:5]
            assert got == _from_answer_set(kb, at), at
