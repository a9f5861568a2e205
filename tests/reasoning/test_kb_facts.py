"""Typed fact builders and parse_atom: only single ground atoms of DESIGN 5's shapes get in."""

from __future__ import annotations

import clingo
import pytest
from hypothesis import given
from hypothesis import strategies as st

from asppomdp.errors import KBError
from reasoning.facts import (
    check_atom,
    holds_accessible,
    holds_exists,
    holds_in,
    is_constant,
    negate,
    parse_atom,
)

names = st.from_regex(r"[a-z][A-Za-z0-9_]{0,8}", fullmatch=True).filter(lambda s: s != "not")
steps = st.integers(min_value=1, max_value=10_000)


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ("holds(in(printer1,lab),1)", holds_in("printer1", "lab", 1)),
        (" holds( in( printer1 , lab ) , 12 ) ", holds_in("printer1", "lab", 12)),
        ("-holds(exists(printer,kitchen),3)", holds_exists("printer", "kitchen", 3, negated=True)),
        ("-holds(accessible(kitchen),4)", holds_accessible("kitchen", 4, negated=True)),
        ("holds(accessible(lab_2B),1)", holds_accessible("lab_2B", 1)),
    ],
)
def test_parse_atom_accepts_design_shapes(text: str, expected: clingo.Symbol) -> None:
    """The allowed shapes parse to the same symbol the typed builders make."""
    assert parse_atom(text) == expected


@pytest.mark.parametrize(
    "text",
    [
        "holds(in(a,b),1). x :- not x",
        "holds(in(a,b),1).",
        "holds(in(a,b),1) :- x",
        "holds(in(A,b),1)",
        'holds(in("lab",b),1)',
        "holds(in(a,b),1+1)",
        "holds(in(a,b),0)",
        "holds(in(a,b),-1)",
        "holds(in(a),1)",
        "holds(in(a,b,c),1)",
        "holds(near(a,b),1)",
        "holds(in(a,f(b)),1)",
        "holds(in(a,b),1);holds(in(a,c),1)",
        "in(a,b)",
        "not holds(in(a,b),1)",
        "holds(in(Printer 1,lab),1)",
        "holds(in(not,lab),1)",
        "",
        "#show.",
    ],
)
def test_parse_atom_refuses_everything_else(text: str) -> None:
    """Program text, variables, strings, arithmetic, other shapes: KBError naming the text."""
    with pytest.raises(KBError) as info:
        parse_atom(text)
    assert repr(text) in str(info.value) or text.strip() in str(info.value)


@given(names, names, steps, st.booleans())
def test_parse_round_trips_builders(obj: str, room: str, step: int, negated: bool) -> None:
    """str() of a built fact parses back to the same symbol."""
    for sym in (
        holds_in(obj, room, step, negated=negated),
        holds_exists(obj, room, step, negated=negated),
        holds_accessible(room, step, negated=negated),
    ):
        assert parse_atom(str(sym)) == sym
        assert check_atom(sym).symbol == sym


@given(st.text(max_size=12))
def test_only_constants_are_names(text: str) -> None:
    """A builder accepts a name exactly when it is an ASP constant."""
    if is_constant(text):
        assert holds_accessible(text, 1).arguments[0].arguments[0].name == text
    else:
        with pytest.raises(KBError):
            holds_accessible(text, 1)


@pytest.mark.parametrize("step", [0, -3, 1.5, True, "2"])
def test_bad_steps_are_refused(step: object) -> None:
    """Steps are integers from 1."""
    with pytest.raises(KBError, match="step"):
        holds_in("a", "b", step)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    "sym",
    [
        clingo.Function("in", [clingo.Function("a"), clingo.Function("b")]),
        clingo.Function("holds", [clingo.Function("in", [clingo.String("a")]), clingo.Number(1)]),
        clingo.Function(
            "holds",
            [clingo.Function("in", [clingo.Function("a"), clingo.Function("b")]), clingo.Number(0)],
        ),
        clingo.Number(3),
    ],
)
def test_check_atom_refuses_other_symbols(sym: clingo.Symbol) -> None:
    """check_atom refuses symbols outside the told-fact shapes."""
    with pytest.raises(KBError):
        check_atom(sym)


def test_negate_flips_the_sign() -> None:
    """negate() gives the classical complement."""
    assert negate(holds_in("a", "b", 2)) == holds_in("a", "b", 2, negated=True)
    assert str(negate(holds_accessible("b", 2))) == "-holds(accessible(b),2)"
