"""Typed facts for the knowledge base (DESIGN 5): ``holds(F, I)`` and ``-holds(F, I)`` symbols.

A told fact is a clingo symbol built from names that are valid ASP constants; nothing a user or
sensor types is ever pasted into program text. The fluents are the paper's (section 3.1):
``in(O, R)`` (object O is in room R), ``exists(C, R)`` (an instance of class C is in room R) and
``accessible(R)``; ``I`` is a step, counted from 1 as in the paper's ``step(1..end)``.

:func:`parse_atom` reads the text of one such atom (the CLI's ``--tell``, a scenario's
``knowledge.facts``, a journal row) with a strict grammar of its own and refuses anything else,
so ``holds(in(a,b),1). x :- not x`` is an error, not a program.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import clingo

from asppomdp.errors import KBError
from reasoning.signature import FLUENT_ARITY, FLUENTS, HOLDS

#: A name the KB accepts: an ASP constant (lower-case initial, then letters, digits, ``_``).
CONSTANT_RE = re.compile(r"[a-z][A-Za-z0-9_]*")
_RESERVED = frozenset({"not"})

_FLUENT_LIST = ", ".join(f"{n}/{a}" for n, a in FLUENT_ARITY.items())

_ATOM_RE = re.compile(
    r"\s*(?P<neg>-)?\s*holds\s*\(\s*(?P<fluent>[a-z][A-Za-z0-9_]*)\s*"
    r"\((?P<args>[^()]*)\)\s*,\s*(?P<step>[0-9]+)\s*\)\s*"
)


def is_constant(name: object) -> bool:
    """True when ``name`` is a string that clingo reads as a constant (symbolic atom name)."""
    return (
        isinstance(name, str) and CONSTANT_RE.fullmatch(name) is not None and name not in _RESERVED
    )


#: checked names -> their constants: a KB names the same rooms, objects and classes at every
#: build and tell, and building a symbol is a call into the library (bounded: emptied when full)
_CONSTANTS: dict[str, clingo.Symbol] = {}
_CONSTANTS_LIMIT = 1 << 16


def constant(name: object, what: str = "name") -> clingo.Symbol:
    """The constant ``name`` as a clingo symbol; :class:`KBError` if it is not an ASP constant."""
    sym = _CONSTANTS.get(name) if isinstance(name, str) else None
    if sym is not None:
        return sym
    if not is_constant(name):
        raise KBError(
            f"{what} {name!r} is not an ASP constant (expected [a-z][A-Za-z0-9_]*, not 'not')"
        )
    assert isinstance(name, str)
    if len(_CONSTANTS) >= _CONSTANTS_LIMIT:
        _CONSTANTS.clear()
    sym = _CONSTANTS[name] = clingo.Function(name)
    return sym


#: checked told atoms -> taken apart: a KB checks the same atoms at every tell and read, and
#: atoms built here are known checked (bounded: emptied when full)
_CHECKED: dict[clingo.Symbol, Fluent] = {}
_CHECKED_LIMIT = 1 << 16


def _remember(sym: clingo.Symbol, fluent: Fluent) -> Fluent:
    if len(_CHECKED) >= _CHECKED_LIMIT:
        _CHECKED.clear()
    _CHECKED[sym] = fluent
    return fluent


def _step(step: object) -> clingo.Symbol:
    if isinstance(step, bool) or not isinstance(step, int) or step < 1:
        raise KBError(f"step {step!r} is not an integer >= 1")
    return clingo.Number(step)


def _holds(fluent: clingo.Symbol, step: int, negated: bool) -> clingo.Symbol:
    return clingo.Function(HOLDS, [fluent, _step(step)], not negated)


#: told atoms built from their parts -> the symbol (a symbol is a value: the next mission's KB
#: tells the same ``holds(in(o, r), i)``); bounded like _CHECKED
_BUILT: dict[tuple[str, tuple[str, ...], int, bool], clingo.Symbol] = {}


def _built(name: str, args: tuple[str, ...], step: int, negated: bool) -> clingo.Symbol:
    """A told atom of checked parts, remembered as taken apart (:func:`check_atom` then needs
    no look at its parts, each a call into the library: ~0.1 ms an atom on a new floor)."""
    key = (name, args, step, negated)
    sym = _BUILT.get(key)
    if sym is not None:  # (check_atom takes it apart again if _CHECKED was emptied since)
        return sym
    sym = _holds(clingo.Function(name, [constant(a, w) for a, w in zip(args, FLUENTS[name])]),
                 step, negated)  # fmt: skip
    _remember(sym, Fluent(name, args, step, negated))
    if len(_BUILT) >= _CHECKED_LIMIT:
        _BUILT.clear()
    _BUILT[key] = sym
    return sym


def holds_in(obj: str, room: str, step: int, *, negated: bool = False) -> clingo.Symbol:
    """``holds(in(obj, room), step)`` (or ``-holds(...)``: the object is known not to be there)."""
    return _built("in", (obj, room), step, negated)


def holds_exists(cls: str, room: str, step: int, *, negated: bool = False) -> clingo.Symbol:
    """``holds(exists(cls, room), step)``; negated: looked in ``room`` and saw no ``cls``."""
    return _built("exists", (cls, room), step, negated)


def holds_accessible(room: str, step: int, *, negated: bool = False) -> clingo.Symbol:
    """``holds(accessible(room), step)``; negated: the room's door was found closed."""
    return _built("accessible", (room,), step, negated)


def negate(atom: clingo.Symbol) -> clingo.Symbol:
    """The classical complement of a ``holds``/``-holds`` atom."""
    return clingo.Function(atom.name, atom.arguments, not atom.positive)


@dataclass(frozen=True)
class Fluent:
    """A checked told atom taken apart: ``-holds(exists(printer,lab),3)`` gives
    ``Fluent("exists", ("printer", "lab"), 3, negated=True)``."""

    name: str
    args: tuple[str, ...]
    step: int
    negated: bool

    @property
    def symbol(self) -> clingo.Symbol:
        fluent = clingo.Function(self.name, [constant(a) for a in self.args])
        return _holds(fluent, self.step, self.negated)


def check_atom(atom: object) -> Fluent:
    """Take a told atom apart, refusing anything that is not ``[-]holds(F, I)`` of DESIGN 5."""
    if not isinstance(atom, clingo.Symbol):
        raise KBError(f"told fact {atom!r} is not a clingo symbol")
    known = _CHECKED.get(atom)
    return known if known is not None else _remember(atom, _check_symbol(atom))


def _check_symbol(atom: clingo.Symbol) -> Fluent:
    # each look at a clingo symbol's parts is a call into the library: check_atom caches this
    if atom.type != clingo.SymbolType.Function or atom.name != HOLDS or len(atom.arguments) != 2:
        raise KBError(f"told fact {str(atom)!r} is not holds(F, I) or -holds(F, I)")
    fluent, step = atom.arguments
    if step.type != clingo.SymbolType.Number or step.number < 1:
        raise KBError(f"told fact {str(atom)!r}: the step is not an integer >= 1")
    if (
        fluent.type != clingo.SymbolType.Function
        or not fluent.positive
        or FLUENT_ARITY.get(fluent.name) != len(fluent.arguments)
    ):
        raise KBError(f"told fact {str(atom)!r}: the fluent is not {_FLUENT_LIST}")
    args = []
    for arg in fluent.arguments:
        if arg.type != clingo.SymbolType.Function or arg.arguments or not arg.positive:
            raise KBError(f"told fact {str(atom)!r}: {str(arg)!r} is not an ASP constant")
        constant(arg.name, f"in told fact {str(atom)!r}, name")
        args.append(arg.name)
    return Fluent(fluent.name, tuple(args), step.number, not atom.positive)


def parse_atom(text: str) -> clingo.Symbol:
    """Read one told atom such as ``holds(in(printer1,lab),1)`` or ``-holds(accessible(lab),4)``.

    The grammar is exactly ``[-]holds(F(c1[,c2]), N)`` with constants ``c`` and a step ``N >= 1``
    (whitespace allowed between tokens); anything else (a second statement, a rule, variables,
    strings, arithmetic) raises :class:`KBError` naming the text.
    """
    if not isinstance(text, str):
        raise KBError(f"told fact {text!r} is not text")
    m = _ATOM_RE.fullmatch(text)
    if m is None:
        raise KBError(
            f"told fact {text!r} is not one atom holds(F,I) or -holds(F,I) "
            "(e.g. holds(in(printer1,lab),1))"
        )
    name = m["fluent"]
    if name not in FLUENT_ARITY:
        raise KBError(f"told fact {text!r}: unknown fluent {name!r} ({', '.join(FLUENTS)})")
    args = [a.strip() for a in m["args"].split(",")]
    if len(args) != FLUENT_ARITY[name]:
        raise KBError(f"told fact {text!r}: {name} takes {FLUENT_ARITY[name]} argument(s)")
    for a in args:
        constant(a, f"in told fact {text!r}, name")
    step = int(m["step"])
    if step < 1:
        raise KBError(f"told fact {text!r}: the step is not an integer >= 1")
    return Fluent(name, tuple(args), step, m["neg"] is not None).symbol
