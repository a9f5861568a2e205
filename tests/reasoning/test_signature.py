"""The signature table (reasoning/signature.py) is exactly what reasoning/asp/kb.lp declares."""

from __future__ import annotations

import re

from reasoning import signature as sig
from reasoning.kbcontrol import ENCODING


def _code() -> str:
    """kb.lp without its comments."""
    return "\n".join(line.split("%", 1)[0] for line in ENCODING.read_text().splitlines())


def test_every_part_python_grounds_is_declared_with_its_arity() -> None:
    declared = {
        name: len([p for p in params.split(",") if p.strip()])
        for name, params in re.findall(r"#program\s+(\w+)\s*\(([^)]*)\)\s*\.", _code())
    }
    declared["base"] = 0  # the implicit part of the statements before any #program
    assert declared == sig.part_arities()


def test_the_externals_are_the_tables() -> None:
    """The told facts' externals, and the carried atoms' (the rolling program's part)."""
    externals = set(re.findall(r"#external\s+(-?\w+)\s*\(", _code()))
    carried = {pred for pred, _ in sig.CARRIED_KINDS}
    assert externals == {t.external for t in sig.TOLD.values()} | carried
    in_parts = set()
    for name in (sig.ROLLING_CARRY, sig.ROLLING_CARRY_TOLD):
        part = re.search(rf"#program\s+{name}\s*\(t\)\.(.*?)#program", _code(), re.S)
        assert part is not None
        in_parts |= set(re.findall(r"#external\s+(-?\w+)\s*\((\w+)\(", part.group(1)))
    assert in_parts == {(pred, kind[0]) for pred, kind in sig.CARRIED_KINDS}


def test_every_predicate_of_the_encoding_is_in_the_table() -> None:
    """Each predicate kb.lp uses is a fluent's, a static, holds/step, or internal machinery; and
    each internal predicate the table names is used there."""
    code = re.sub(r"#program[^.]*\.", "", _code())
    used = set(re.findall(r"(?<![\w#])-?([a-z]\w*)\s*\(", code))
    known = (
        set(sig.FLUENTS) | sig.STATIC_PREDICATES | {sig.HOLDS, sig.STEP} | sig.INTERNAL_PREDICATES
    )
    assert used - known == set()
    assert sig.INTERNAL_PREDICATES <= used
