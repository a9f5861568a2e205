"""The rolling program: the KB's rules for one step, ground once, set to each new step by
externals instead of grounding; a pool hands a closed KB's program to the next KB.

:class:`RollingProgram` holds a :class:`reasoning.kbcontrol.KBControl` of its own, as the
per-step program (:mod:`reasoning.kbprogram`) does; the KB (:mod:`reasoning.kb`) uses one or
the other and moves between them on the same state.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable, Sequence
from typing import NamedTuple

import clingo

from asppomdp.errors import KBError
from reasoning.facts import constant
from reasoning.kbatoms import (
    KIND_OF_TOLD,
    NAMING_PARTS,
    Carried,
    Names,
    Part,
    Statics,
    StepAtom,
    observed_of,
)
from reasoning.kbcontrol import ENCODING, KBControl, no_carried_state
from reasoning.signature import (
    KINDS,
    OBSERVED,
    OBSERVED_NOT,
    PLAIN_TOLD,
    ROLLING_CARRY,
    ROLLING_CARRY_TOLD,
    STEP,
    TELLABLE_PARTS,
    TOLD,
    TOLD_PART,
    Kind,
)

__all__ = ["ROLLING_LIMIT", "RollingProgram", "rolling_fits"]

#: The step the rolling program's rules are ground at; its carried externals are at the one
#: before.
_GROUND_STEP = 1
#: The largest ``objects x rooms x rooms`` a rolling program is ground for. It grounds every
#: object in every room (rule (3) alone is ``objects x rooms x (rooms - 1)`` rules), where the
#: per-step program grounds only what was told: past this the per-step one costs less.
ROLLING_LIMIT = 6_000
_POOL_PER_KEY = 2
_POOL_KEYS = 8
_TOLD_EXTERNALS_LIMIT = 1 << 14
# statics, full, encoding -> rolling programs returned by KBs that closed, for the next KB
_POOL: dict[tuple[Statics, bool, bytes], list[RollingProgram]] = {}


def rolling_fits(statics: Statics) -> bool:
    """Whether a KB over ``statics`` may use a :class:`RollingProgram` (:data:`ROLLING_LIMIT`)."""
    return len(statics.objects) * len(statics.rooms) ** 2 <= ROLLING_LIMIT


def _encoding_key() -> bytes:
    return hashlib.blake2b(ENCODING.read_bytes(), digest_size=16).digest()


class _ToldExternal(NamedTuple):
    """A told external at the KB's step, as the rolling program sets it (:meth:`_told`)."""

    literal: int  # the external at the ground step, its program literal
    step: int  # the KB's step it is told at
    sort: str | None  # the sort of the name it makes a told-fact name, if any
    name: str  # its first argument
    pair: tuple[str, str] | None  # (object, room) of a told in-fact
    observed: Carried | None  # the observed atom it starts (told exists, told not-in)


class RollingProgram:
    """The KB's rules for one step, ground once, and set to each new step by externals instead
    of grounding (a window of one step that never grounds again).

    Its step part is ground with a told-fact external for every fluent, and with the atoms of
    the step before it that inertia reads (:data:`reasoning.signature.CARRIED_KINDS`) as
    externals too (parts ``rolling_carry`` and ``rolling_carry_told``). A *plain* one holds only
    what a history of located objects and doors needs (told ``in`` and ``accessible`` facts,
    carried locations and doors: what missions tell), half the program, half a solve; a KB
    told anything else moves to a full one (:data:`reasoning.signature.PLAIN_TOLD`).

    Once set to a step (:attr:`has_step`), the ground step stands for the KB's step
    :attr:`horizon`: told facts at that step are its told externals, and :meth:`set_next_step`
    sets it to the next step, setting the carried externals true for the atoms of the last
    answer set at the current one (read from the model of the solve that answered for it) and
    the told ones false. The encoding looks back one step only, so its answer set over the step
    is the whole history's (as for a window).

    Grounding every name in every room costs more than one step of the per-step program, so it
    pays over a KB's steps, and over the KBs of a process: a KB that closes returns its program
    to a pool (:meth:`return_to_pool`: every external false again, the program as ground) for
    the next KB over the same statics and encoding (:meth:`from_pool`). Only for KBs without
    rule files (which may look back further) and within :data:`ROLLING_LIMIT`.

    Steps are the KB's: the told externals and reads it is asked about carry the current
    step's number, mapped to the ground one; anything about another step is the KB's to handle
    with a per-step program (:class:`reasoning.kb.KnowledgeBase` does).
    """

    def __init__(self, statics: Statics, full: bool = True) -> None:
        self.control = KBControl(statics)
        self.full = full
        self.horizon = 0
        self.start = 1
        N = clingo.Number
        parts: list[Part] = [("base", []), *statics.parts()]
        if full:
            parts += [(TELLABLE_PARTS["object"], [constant(o)]) for o, _ in statics.objects]
            parts += [(TELLABLE_PARTS["class"], [constant(c)]) for c in statics.classes]
            parts += [(ROLLING_CARRY_TOLD, [N(_GROUND_STEP - 1)])]
        else:  # told in-facts only: each one's external, as a fact at a new step brings it
            told_in = TOLD[("in", False)].part
            parts += [(told_in, [constant(o), constant(r), N(_GROUND_STEP)])
                      for o, _ in statics.objects for r in statics.rooms]  # fmt: skip
        parts += [(ROLLING_CARRY, [N(_GROUND_STEP - 1)]), (STEP, [N(_GROUND_STEP)])]
        self.control.ground(parts)
        self._pool_key: tuple[Statics, bool, bytes] | None = None
        self.has_step = False  # whether the ground step stands for the KB's step `horizon`
        # externals by program literal (setting one by its symbol costs ~10x as much)
        self._free_told: dict[int, None] = {}  # told externals not false now
        self._true_carried: dict[int, Carried] = {}  # carried externals true now
        # told external at the KB's step -> how it is set at the ground step
        self._told_externals: dict[clingo.Symbol, _ToldExternal] = {}
        self._carried_literals: dict[Carried, int] = {}  # at the step before the ground one

    @classmethod
    def from_pool(
        cls,
        statics: Statics,
        horizon: int,
        tellable: tuple[Iterable[str], Iterable[str]],
        names: Names | None = None,
        full: bool = True,
    ) -> RollingProgram:
        """A rolling program (``full``, or plain) for a KB at step ``horizon``, not yet set to a
        step (the KB's next step comes with :meth:`set_next_step`): one a closed KB returned
        to the pool if there is one, else a new one. Its reads test the atoms the ``names``
        of the KB's program name too."""
        key = (statics, full, _encoding_key())
        pool = _POOL.get(key)
        prog = pool.pop() if pool else cls(statics, full)
        prog._pool_key = key
        prog.horizon = prog.start = horizon
        prog.has_step = False
        prog.control.forget_reads()
        objects, classes = (frozenset(t) for t in tellable)
        atoms = prog.control.atoms
        atoms.set_tellable(objects, classes)
        atoms.note_names(set(objects), set(classes), set())
        if names is not None:
            atoms.add_names(names)
        return prog

    def return_to_pool(self) -> None:
        """Every external false again (the program as ground), and the program kept for the
        next KB over the same statics; this object must not be used after."""
        assign = self.control.ctl.assign_external
        for lit in [*self._free_told, *self._true_carried]:
            assign(lit, False)
        self._free_told, self._true_carried = {}, {}
        self.control.invalidate()
        if len(self._told_externals) > _TOLD_EXTERNALS_LIMIT:
            self._told_externals = {}  # kept for the next KB (its atoms are the same), bounded
        self.has_step = False
        if self._pool_key is None:
            return
        if self._pool_key not in _POOL and len(_POOL) >= _POOL_KEYS:
            _POOL.clear()
        pool = _POOL.setdefault(self._pool_key, [])
        if len(pool) < _POOL_PER_KEY:
            pool.append(self)
        self._pool_key = None

    @property
    def tellable_objects(self) -> frozenset[str]:
        return self.control.atoms.tellable_objects

    @property
    def tellable_classes(self) -> frozenset[str]:
        return self.control.atoms.tellable_classes

    def names(self) -> Names:
        return self.control.atoms.names()

    # -- steps ----------------------------------------------------------------------------------

    def set_next_step(self, carried: Iterable[Carried]) -> None:
        """Set the program to the KB's next step: ``carried`` are the atoms of the current one
        that inertia reads (:meth:`carried_state`; none before step 1); the told externals go
        false."""
        self.set_step(self.horizon + 1, carried)

    def set_step(self, step: int, carried: Iterable[Carried]) -> None:
        """Set the program to the KB's ``step``, on ``carried``, the atoms of the step before it
        that inertia reads (as :meth:`set_next_step`, for any step: a KB telling facts late on
        a state a jump kept): the carried externals of ``carried`` true, the others and the told
        externals false."""
        assign = self.control.ctl.assign_external
        for lit in self._free_told:
            assign(lit, False)
        self._free_told = {}
        new = {self._carried_literal(c): c for c in carried}
        self.control.atoms.note_observed(
            c for c in new.values() if c[0] in (OBSERVED, OBSERVED_NOT)
        )
        for lit in new.keys() - self._true_carried.keys():
            assign(lit, True)
        for lit in self._true_carried.keys() - new.keys():
            assign(lit, False)
        self._true_carried = new
        self.horizon = self.start = step
        self.has_step = True
        self.control.invalidate()

    def keep_state_to(self, step: int) -> None:
        """Set the program to ``step``, later than :attr:`horizon`, on the carried atoms it is
        set on: for a KB that saw this step carry them on unchanged, told nothing (each step
        between would then have carried them too: a step's answer reads only the step before
        and what is told at it)."""
        if not self.has_step or step < self.horizon or self._free_told:
            raise KBError(f"internal: the rolling program at step {self.horizon} kept its state")
        self.horizon = self.start = step
        self.control.invalidate()

    def carried_into_horizon(self) -> list[Carried]:
        """The carried atoms the program is set on: those of the step before :attr:`horizon`."""
        return list(self._true_carried.values())

    def _carried_literal(self, carried: Carried) -> int:
        lit = self._carried_literals.get(carried)
        if lit is None:
            pred, fluent = carried
            positive = not pred.startswith("-")
            at = clingo.Number(_GROUND_STEP - 1)
            sym = clingo.Function(pred.lstrip("-"), [fluent, at], positive)
            lit = self._carried_literals[carried] = self.control.literal(sym)
        return lit

    def _ground_step_of(self, step: int) -> int:
        """The ground step that stands for the KB's ``step``, which must be :attr:`horizon`."""
        if not self.has_step or step != self.horizon:
            raise KBError(
                f"internal: step {step} asked of the rolling program at step {self.horizon}"
            )
        return _GROUND_STEP

    def _told(self, sym: clingo.Symbol) -> _ToldExternal:
        """How the told external ``sym`` (at the KB's current step) is set at the ground step."""
        told = self._told_externals.get(sym)
        if told is None:
            name, args = sym.name, sym.arguments
            if not self.full and KIND_OF_TOLD[name] not in PLAIN_TOLD:
                raise KBError(f"internal: {sym} told to a plain rolling program")
            at = clingo.Function(name, [*args[:-1], clingo.Number(_GROUND_STEP)])
            sort = NAMING_PARTS.get(TOLD_PART[name])
            pair = (args[0].name, args[1].name) if name == TOLD[("in", False)].external else None
            told = self._told_externals[sym] = _ToldExternal(
                self.control.literal(at),
                args[-1].number,
                sort,
                args[0].name,
                pair,
                observed_of(sym),
            )
        self._ground_step_of(told.step)
        return told

    # -- told facts, at the current step --------------------------------------------------------

    def has_external(self, sym: clingo.Symbol) -> bool:
        # every name's told externals are ground, at the one step (a plain one's: in, doors)
        if not self.has_step or sym.arguments[-1].number != self.horizon:
            return False
        return self.full or KIND_OF_TOLD[sym.name] in PLAIN_TOLD

    def literal(self, sym: clingo.Symbol) -> int:
        return self._told(sym).literal

    def set_told(self, sym: clingo.Symbol, value: bool | None) -> None:
        """Free (``None``: assumed true at solves), or fix a told external's truth value."""
        told = self._told(sym)
        self.control.set_external(told.literal, value)
        if value is False:
            self._free_told.pop(told.literal, None)
            return
        self._free_told[told.literal] = None
        atoms = self.control.atoms
        if told.sort is not None:
            named = {told.name}
            atoms.note_names(
                named if told.sort == "object" else set(),
                named if told.sort == "class" else set(),
                {told.pair} if told.pair is not None else set(),
            )
        if told.observed is not None and not atoms.is_observed(told.observed):
            atoms.note_observed((told.observed,))

    # -- reading, at the current step -----------------------------------------------------------

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried]:
        """What the KB's next step carries from ``step`` (:meth:`KBControl.carried_state`)."""
        state = self.control.carried_state(self._ground_step_of(step), assumptions)
        if state is None:
            raise no_carried_state(step)
        return state

    def check(
        self, assumptions: Sequence[int], read: int | None = None, kinds: Iterable[Kind] = KINDS
    ) -> tuple[set[int] | None, set[StepAtom] | None]:
        """:meth:`KBControl.check` at the KB's step ``read``, always keeping the carried atoms
        of the model (for the next :meth:`set_next_step`). Before the first step, the statics
        alone, which have an answer set."""
        if not self.has_step:
            return None, (set() if read is not None else None)
        at = self._ground_step_of(read) if read is not None else None
        return self.control.check(assumptions, at, kinds, carry=True)

    def true_step_atoms(
        self, step: int, assumptions: Sequence[int], cautious: bool, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        """What of ``kinds`` holds at the KB's ``step`` (the program has one answer set, so
        ``cautious`` changes nothing)."""
        if not self.has_step and step == self.horizon:
            return set()
        self._ground_step_of(step)
        core, found = self.check(assumptions, step, kinds)
        return found if core is None else None
