"""The conflict policy as a pure function (reasoning/conflicts.py), over small check tables."""

from __future__ import annotations

from collections.abc import Collection, Sequence

import pytest

from reasoning.conflicts import NoAnswerSetError, ToldFact, resolve
from reasoning.facts import holds_in


def fact(obj: str, room: str, confidence: float, seq: int) -> ToldFact:
    return ToldFact(holds_in(obj, room, 2), "sensor", confidence, seq, "t")


def table_check(clashes: Collection[frozenset], whole_core: bool = False):
    """A check over ``clashes`` (sets of atoms with no answer set together); with
    ``whole_core`` it answers with every told atom as the core (not minimal)."""
    calls: list[list] = []

    def check(atoms: Sequence) -> set | None:
        calls.append(list(atoms))
        told = set(atoms)
        for clash in clashes:
            if clash <= told:
                return told if whole_core else set(clash)
        return None

    return check, calls


def test_the_less_confident_fact_loses_and_the_other_is_kept() -> None:
    a, b, c = fact("o", "lab", 0.9, 1), fact("o", "office", 0.5, 2), fact("p", "lab", 1.0, 3)
    check, _ = table_check([frozenset({a.atom, b.atom})])
    (conflict,) = resolve({f.atom: [f] for f in (a, b, c)}, check)
    assert conflict.retracted is b and conflict.kept == (a,)
    assert "lower confidence" in conflict.reason


def test_equal_confidence_the_older_loses() -> None:
    a, b = fact("o", "lab", 0.8, 1), fact("o", "office", 0.8, 2)
    check, _ = table_check([frozenset({a.atom, b.atom})])
    (conflict,) = resolve({f.atom: [f] for f in (a, b)}, check)
    assert conflict.retracted is a and "equal confidence, older" in conflict.reason


def test_a_core_that_is_not_minimal_is_shrunk_before_choosing() -> None:
    """The check names every told atom; deletion keeps only the clashing pair, so the weakest
    fact outside the clash (c, confidence 0.1) is not retracted."""
    a, b, c = fact("o", "lab", 0.9, 1), fact("o", "office", 0.5, 2), fact("p", "lab", 0.1, 3)
    check, calls = table_check([frozenset({a.atom, b.atom})], whole_core=True)
    (conflict,) = resolve({f.atom: [f] for f in (a, b, c)}, check)
    assert conflict.retracted is b
    assert len(calls) > 2  # the first check, the shrinking ones, the check after retracting


def test_the_strongest_report_speaks_for_an_atom() -> None:
    """An atom told twice is as strong as its most confident report."""
    weak, strong = fact("o", "lab", 0.3, 1), fact("o", "lab", 0.95, 3)
    other = fact("o", "office", 0.6, 2)
    check, _ = table_check([frozenset({weak.atom, other.atom})])
    (conflict,) = resolve({weak.atom: [weak, strong], other.atom: [other]}, check)
    assert conflict.retracted is other and conflict.kept == (strong,)


def test_two_conflicts_are_resolved_one_after_the_other() -> None:
    a, b = fact("o", "lab", 0.9, 1), fact("o", "office", 0.5, 2)
    c, d = fact("p", "lab", 0.4, 3), fact("p", "hall", 0.7, 4)
    check, _ = table_check([frozenset({a.atom, b.atom}), frozenset({c.atom, d.atom})])
    conflicts = resolve({f.atom: [f] for f in (a, b, c, d)}, check)
    assert [x.retracted for x in conflicts] == [b, c]


def test_a_core_without_told_atoms_is_an_error() -> None:
    a = fact("o", "lab", 0.9, 1)
    with pytest.raises(NoAnswerSetError):
        resolve({a.atom: [a]}, lambda atoms: set())
