"""The rolling program (reasoning/kbrolling.py, RollingProgram): a KB that is set to each new
step by externals answers as the per-step program does, for every read, conflict,
retraction and answer set; it grounds no step; a closed KB's program serves the next one."""

from __future__ import annotations

from typing import Any

import clingo
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from reasoning import kbprogram, kbrolling
from reasoning.facts import holds_accessible, holds_exists, holds_in
from reasoning.kb import KnowledgeBase
from reasoning.kbatoms import Statics
from reasoning.kbrolling import RollingProgram, rolling_fits
from tests.reasoning.test_kb_window import (
    HIERARCHY,
    KNOWN,
    OBJECTS,
    ROOMS,
    conflicts,
    make,
    random_fact,
    reads,
    run_script,
)


@pytest.fixture(autouse=True)
def _empty_pool() -> Any:
    """Each test starts and ends with an empty pool (so a test sees its own programs)."""
    kbrolling._POOL.clear()
    yield
    kbrolling._POOL.clear()


def mission_script(kb: KnowledgeBase, seed: int, steps: int = 30) -> list:
    """What a mission tells: objects seen at each new step (now and then one seen somewhere
    else), doors found shut or open, a human placing the target, one read of the priors' three
    kinds per step; now and then two facts of one step that contradict each other."""
    rng = np.random.default_rng(seed)
    log: list = []
    for step in range(2, steps + 2):
        facts = [
            holds_in(str(rng.choice(sorted(OBJECTS))), str(rng.choice(ROOMS)), step)
            for _ in range(int(rng.integers(0, 3)))
        ]
        if rng.random() < 0.2:
            facts.append(holds_accessible(str(rng.choice(ROOMS)), step, negated=rng.random() < 0.5))
        if rng.random() < 0.1:
            facts.append(holds_in("printer2", str(rng.choice(ROOMS)), step, negated=True))
        if not facts:
            kb.advance(step)
        else:
            confidence = float(rng.choice([0.6, 0.9, 1.0]))
            log.append(conflicts(kb.tell(*facts, confidence=confidence)))
        log.append(reads(kb, step))
    log.append(sorted(kb.answer_set()))
    log.append([f.text for f in kb.facts])
    return log


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), window=st.sampled_from([1, 3, 16]))
def test_a_rolling_kb_answers_as_the_whole_history_does(seed: int, window: int) -> None:
    """test_kb_window.py's scripts (late facts, retractions, reads before the window: the KB
    leaves the rolling program for a per-step one and comes back at the next new step)."""
    assert run_script(seed, window, rolling=True) == run_script(seed, None)


@pytest.mark.parametrize("seed", range(6))
def test_a_mission_on_the_rolling_program_answers_as_the_per_step_one(seed: int) -> None:
    rolling, per_step = make(16, rolling=True), make(None)
    assert isinstance(rolling._program, RollingProgram)
    assert mission_script(rolling, seed) == mission_script(per_step, seed)


def jump_script(kb: KnowledgeBase, seed: int, jumps: int = 8) -> list:
    """Jumps over steps told nothing, then facts at the new step and late ones (often at the
    jumped steps), a retraction now and then, reads now and at an earlier step."""
    rng = np.random.default_rng(seed)
    log: list = []
    told: list[clingo.Symbol] = []
    step = 1
    for _ in range(jumps):
        step += int(rng.integers(2, 12))
        kb.advance(step)
        log.append(reads(kb, step))
        facts = [random_fact(rng, step) for _ in range(int(rng.integers(0, 2)))]
        late = int(rng.integers(2, step))  # a step or two the jump passed
        facts += [random_fact(rng, late + int(rng.integers(2))) for _ in range(rng.integers(3))]
        for fact in facts:  # one tell each: a late one at a time
            log.append(conflicts(kb.tell(fact, confidence=float(rng.choice([0.6, 1.0])))))
            told.append(fact)
            log.append(reads(kb, step))
        if told and rng.random() < 0.2:
            victim = told[int(rng.integers(len(told)))]
            log.append(("retract", str(victim), kb.retract(victim)))
        log.append(reads(kb, int(rng.integers(1, step + 1))))
    log.append(sorted(kb.answer_set()))
    log.append([f.text for f in kb.facts])
    return log


@settings(max_examples=10, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31 - 1), window=st.sampled_from([3, 16]))
def test_a_kb_jumping_steps_answers_as_the_whole_history_does(seed: int, window: int) -> None:
    """A jump sets the program step by step until the carried state repeats, then to the new
    step on it; facts told later at the jumped steps ground a window from the first of them on
    the state the jump saw. Every read, conflict, retraction and the answer set as the whole
    history's."""
    assert jump_script(make(window, rolling=True), seed) == jump_script(make(None), seed)


def test_late_facts_after_a_jump_ground_nothing(monkeypatch: pytest.MonkeyPatch) -> None:
    """benchmarks/kb.py's history: a jump from step 1 to 30 and facts at steps 10, 20, 25 told
    after it, nothing told after each: the rolling program is set back to the fact's step on the
    state the jump saw and goes on to step 30 again, grounding no step; every read as the
    whole history's."""
    kb, whole = make(16, rolling=True), make(None)
    built: list[int] = []
    real = kbprogram.PerStepProgram.build
    monkeypatch.setattr(
        kbprogram.PerStepProgram,
        "build",
        lambda self, *a, **k: built.append(1) or real(self, *a, **k),
    )
    for k in (kb, whole):
        k.advance(30)
    built.clear()
    late = [
        holds_accessible("kitchen", 10, negated=True),
        holds_exists("printer", "office", 20, negated=True),
        holds_in("printer2", "office", 25),
    ]
    for fact in late:
        kb.tell(fact, source="human", confidence=0.7)
        assert isinstance(kb._program, RollingProgram) and kb.current_step == 30 and not built
        whole.tell(fact, source="human", confidence=0.7)
        assert reads(kb, 30) == reads(whole, 30)
    assert reads(kb, 12) == reads(whole, 12)  # a read of the past: the history, as ever
    assert sorted(kb.answer_set()) == sorted(whole.answer_set())


def test_a_late_fact_before_later_ones_grounds_a_window_from_its_step() -> None:
    """A fact at a step a jump passed, with facts told after it: a window from its step on the
    state the jump saw, not the history from step 1."""
    kb, whole = make(16, rolling=True), make(None)
    for k in (kb, whole):
        k.advance(30)
        k.tell(holds_in("printer2", "lab", 30))
        k.tell(holds_in("laptop1", "office", 10))
    assert (kb._program.start, kb._program.horizon) == (10, 30)
    assert reads(kb, 30) == reads(whole, 30) and reads(kb, 10) == reads(whole, 10)
    assert sorted(kb.answer_set()) == sorted(whole.answer_set())


def test_the_rolling_program_grounds_no_step(monkeypatch: pytest.MonkeyPatch) -> None:
    """After its one ground call, new steps, reads and tells at the current step set externals
    and solve: no ground call, and one solve a step (the tell's check, whose model also holds
    what the next step carries)."""
    kb = make(16, rolling=True)
    program = kb._program
    assert isinstance(program, RollingProgram)
    calls = {"ground": 0, "solve": 0}
    ground, solve = program.control.ctl.ground, program.control.ctl.solve

    def count(name: str, real: Any) -> Any:
        def spy(*args: Any, **kwargs: Any) -> Any:
            calls[name] += 1
            return real(*args, **kwargs)

        return spy

    monkeypatch.setattr(program.control.ctl, "ground", count("ground", ground))
    monkeypatch.setattr(program.control.ctl, "solve", count("solve", solve))
    for step in range(2, 12):
        kb.tell(holds_in("printer2", ROOMS[step % 4], step), holds_in("laptop1", "hall", step))
        assert kb.known_locations(step)["printer2"] == ROOMS[step % 4]
        kb.known_absent(step), kb.inaccessible_rooms(step)
    assert calls == {"ground": 0, "solve": 10}
    kb.tell(holds_in("scanner1", "lab", 11))  # a second tell at the current step
    assert kb.known_locations(11)["scanner1"] == "lab"
    assert calls == {"ground": 0, "solve": 11}
    assert kb._program is program


def test_a_conflict_is_resolved_on_the_per_step_program() -> None:
    """Two reports of one step that cannot both hold: the KB resolves them as a per-step KB
    does (the same retraction), and goes on rolling at the next step."""
    results = []
    for rolling in (True, False):
        kb = make(16, rolling=rolling)
        kb.tell(holds_in("printer2", "lab", 2))
        found = kb.tell(
            holds_in("printer2", "office", 3), source="sensor", confidence=0.9
        ) + kb.tell(holds_in("printer2", "kitchen", 3), source="human", confidence=0.6)
        after = kb.known_locations(3)
        kb.tell(holds_in("laptop1", "hall", 4))
        results.append((conflicts(found), after, kb.known_locations(4)))
        if rolling:
            assert isinstance(kb._program, RollingProgram)
    assert results[0] == results[1]
    assert results[0][0] and results[0][1]["printer2"] == "office"


def test_a_closed_kbs_program_serves_the_next_kb() -> None:
    """close() returns the program to the pool with every external false: the next KB over the same
    statics gets that control, and answers as a KB on a fresh program does."""
    first = make(16, rolling=True)
    control = first._program.control.ctl
    for step in range(2, 9):
        first.tell(holds_in("printer2", ROOMS[step % 4], step), holds_in("laptop1", "lab", step))
        first.tell(holds_accessible("hall", step, negated=True))
        first.known_locations(step)
    first.close()
    second = make(16, rolling=True)
    assert second._program.control.ctl is control
    fresh = make(16, rolling=True)
    assert fresh._program.control.ctl is not control  # the pool had one
    assert mission_script(second, 2) == mission_script(fresh, 2) == mission_script(make(None), 2)


def test_a_closed_kb_still_answers() -> None:
    """Read after close(): the KB grounds a per-step program on the state it had."""
    kb, reference = make(16, rolling=True), make(None)
    for k in (kb, reference):
        k.tell(holds_in("printer2", "kitchen", 2))
        k.tell(holds_exists("printer", "lab", 3, negated=True))
    kb.close()
    assert not isinstance(kb._program, RollingProgram)
    assert reads(kb, 3) == reads(reference, 3)
    assert sorted(kb.answer_set()) == sorted(reference.answer_set())


def test_a_program_returned_to_the_pool_is_not_used_again_by_its_kb() -> None:
    kb = make(16, rolling=True)
    program = kb._program
    assert isinstance(program, RollingProgram)
    kb.close()
    with pytest.raises(Exception, match="rolling program at step"):
        program.carried_state(1, [])


def test_large_floors_keep_the_per_step_program() -> None:
    """Every object in every room is ground once: past ROLLING_LIMIT that costs more than
    grounding what was told at each step, and the KB grounds per step."""
    rooms = [f"room{i}" for i in range(30)]
    objects = {f"printer{i}": "printer" for i in range(20)}
    big = Statics.build(rooms, objects, HIERARCHY)
    small = Statics.build(ROOMS, OBJECTS, HIERARCHY)
    assert rolling_fits(small) and not rolling_fits(big)
    kb = KnowledgeBase.from_facts(rooms, objects, HIERARCHY, {"printer1": "room3"})
    kb.tell(holds_in("printer2", "room4", 2))
    assert not isinstance(kb._program, RollingProgram)
    assert kb.known_locations(2) == {"printer1": "room3", "printer2": "room4"}


def test_rule_files_and_no_window_keep_the_per_step_program(tmp_path) -> None:
    rules = tmp_path / "r.lp"
    rules.write_text("#program step(t).\nmoved(O) :- holds(in(O,R),t), -holds(in(O,R),t-1).\n")
    with_rules = KnowledgeBase.from_facts(ROOMS, OBJECTS, HIERARCHY, KNOWN, rule_files=[rules])
    whole = make(None, rolling=True)
    for kb in (with_rules, whole):
        kb.tell(holds_in("printer2", "lab", 2))
        assert not isinstance(kb._program, RollingProgram)


def test_told_externals_of_the_last_step_are_false_at_the_next_step() -> None:
    """A fact told at one step is carried by inertia, not told again at the next: after
    printer2 is seen in the lab at step 2 and in the hall at step 3, the lab holds it at 2
    only."""
    kb = make(16, rolling=True)
    kb.tell(holds_in("printer2", "lab", 2))
    kb.tell(holds_in("printer2", "hall", 3))
    assert kb.known_locations(3)["printer2"] == "hall"
    atoms = kb.answer_set()
    assert "holds(in(printer2,lab),2)" in atoms
    assert "-holds(in(printer2,lab),3)" in atoms
    assert clingo.__version__  # the control is clingo's own


def test_a_kb_told_more_than_locations_and_doors_moves_to_a_full_program() -> None:
    """Located objects and doors: a plain rolling program (told in- and door facts only);
    a told absence at a new step moves the KB to a full one, which carries it on; an absence
    at the current step goes to the per-step program first. Each answers as the per-step KB."""
    kb, reference = make(16, rolling=True), make(None)
    log: list[list] = [[], []]
    for i, k in enumerate((kb, reference)):
        k.tell(holds_in("printer2", "lab", 2), holds_accessible("hall", 2, negated=True))
        if i == 0:
            assert isinstance(k._program, RollingProgram) and not k._program.full
        k.tell(holds_in("scanner1", "kitchen", 3))
        k.tell(holds_exists("printer", "office", 3, negated=True))  # the current step
        if i == 0:
            assert not isinstance(k._program, RollingProgram)
        k.tell(holds_exists("imaging", "kitchen", 4, negated=True))  # a new step
        if i == 0:
            assert isinstance(k._program, RollingProgram) and k._program.full
        for step in range(5, 9):
            k.tell(holds_in("printer1", ROOMS[step % 4], step))
            log[i].append(reads(k, step))
        log[i].append(sorted(k.answer_set()))
    assert log[0] == log[1]
    # imaging told absent from the kitchen at 4: its scanners stay absent (printer1 came by)
    assert reads(kb, 8)[1] == [("scanner", "kitchen")]


@settings(max_examples=8, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(first=st.integers(0, 2**31 - 1), second=st.integers(0, 2**31 - 1))
def test_a_reused_program_keeps_nothing_of_the_kb_before(first: int, second: int) -> None:
    """Any history on a rolling program (plain or full, conflicts, late facts), closed, then
    another KB on the program it returned to the pool: that KB answers as the whole history does."""
    kb = make(16, rolling=True)
    for step in range(2, 14):
        rng = np.random.default_rng(first + step)
        kb.tell(*[holds_in(str(rng.choice(sorted(OBJECTS))), str(rng.choice(ROOMS)), step)
                  for _ in range(2)], confidence=float(rng.choice([0.6, 1.0])))  # fmt: skip
        if rng.random() < 0.3:
            kb.tell(holds_exists("printer", str(rng.choice(ROOMS)), step, negated=True))
        kb.known_locations(step)
    kb.close()
    assert any(kbrolling._POOL.values())
    assert run_script(second, 16, steps=20, rolling=True) == run_script(second, None, steps=20)
