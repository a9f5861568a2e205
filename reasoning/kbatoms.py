"""The KB's atoms as Python builds them: the statics, and the ``holds`` atoms each read tests.

:class:`Statics` are the sorts and static facts, checked, and the parts that ground them.
:class:`ReadAtoms` keeps what the told facts name (objects, classes, told ``in`` pairs, tellable
names, observed atoms) and, from that, the candidate atoms a read tests at a step: the
``holds``/``-holds`` atoms of one kind that can be true there, and the atoms a window carries.
Symbols are built once a process (:class:`SymbolCache`). Nothing here touches a clingo control
(that is :mod:`reasoning.kbcontrol`).
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import clingo

from asppomdp.errors import KBError
from reasoning.facts import constant
from reasoning.hierarchy import ClassHierarchy
from reasoning.signature import (
    CARRIED_KINDS,
    HOLDS,
    OBSERVED,
    OBSERVED_NOT,
    STATIC_PARTS,
    TELLABLE_BY,
    TOLD,
    Kind,
)

#: A ``#program`` part and its parameters, as ``Control.ground`` takes them.
Part = tuple[str, Sequence[clingo.Symbol]]
#: One fluent literal at a step: (fluent name, its arguments, positive?) for ``[-]holds(F, I)``.
StepAtom = tuple[str, tuple[str, ...], bool]
#: One atom a window carries from the step before it: (predicate, fluent), the predicate one
#: of :data:`reasoning.signature.CARRY_PARTS`.
Carried = tuple[str, clingo.Symbol]
#: A read's candidates: ``(key, symbol)`` pairs by kind.
Candidates = dict[Kind, list[tuple[StepAtom, clingo.Symbol]]]


@dataclass(frozen=True)
class Statics:
    """The sorts and statics, checked: every name an ASP constant, every class in the tree."""

    rooms: tuple[str, ...]
    objects: tuple[tuple[str, str], ...]  # (object, primary class)
    classes: tuple[str, ...]
    subclasses: tuple[tuple[str, str], ...]  # (child, parent)

    @classmethod
    def build(
        cls, rooms: Iterable[str], objects: Mapping[str, str], hierarchy: ClassHierarchy
    ) -> Statics:
        room_list = tuple(rooms)
        if not room_list:
            raise KBError("the KB needs at least one room")
        for r in room_list:
            constant(r, "room")
        if len(set(room_list)) != len(room_list):
            raise KBError(f"rooms {list(room_list)} name a room twice")
        for c in hierarchy.classes:
            constant(c, "class")
        for o, c in objects.items():
            constant(o, "object")
            if c not in hierarchy.children:
                raise KBError(f"object {o!r}: class {c!r} is not in the class hierarchy")
        clash = set(objects) & (set(room_list) | set(hierarchy.classes))
        if clash:
            raise KBError(f"names used both as object and room or class: {sorted(clash)}")
        return cls(
            room_list,
            tuple(objects.items()),
            hierarchy.classes,
            tuple(hierarchy.subclass_pairs()),
        )

    @cached_property
    def parent(self) -> dict[str, str]:
        """Class -> its parent class (the root has none)."""
        return dict(self.subclasses)

    @cached_property
    def room_names(self) -> frozenset[str]:
        return frozenset(self.rooms)

    @cached_property
    def object_names(self) -> frozenset[str]:
        return frozenset(o for o, _ in self.objects)

    @cached_property
    def class_names(self) -> frozenset[str]:
        return frozenset(self.classes)

    def parts(self) -> list[Part]:
        """The static parts (``room(r)``, ``class(c)``, ``object(o, c)``, ``subclass(c1, c2)``),
        one per fact."""
        rows: dict[str, Iterable[tuple[str, ...]]] = {
            "room": ((r,) for r in self.rooms),
            "class": ((c,) for c in self.classes),
            "object": self.objects,
            "subclass": self.subclasses,
        }
        assert rows.keys() == STATIC_PARTS.keys()
        return [(part, [constant(a) for a in row]) for part, rs in rows.items() for row in rs]


#: A told fact's external -> its fluent's name, and (fluent, negated).
_FLUENT_OF_TOLD: dict[str, str] = {t.external: name for (name, _), t in TOLD.items()}
KIND_OF_TOLD: dict[str, tuple[str, bool]] = {t.external: kind for kind, t in TOLD.items()}

#: A told fact's part -> the sort of the name it makes a told-fact name (its first argument).
NAMING_PARTS: dict[str, str] = {
    t.part: TELLABLE_BY[name] for (name, _), t in TOLD.items() if name in TELLABLE_BY
}


def observed_of(told: clingo.Symbol) -> Carried | None:
    """The observed atom a told external starts (told exists: ``observed``, told not-in:
    ``observed_not``), as a carried atom; None for the others."""
    name = told.name
    if name == TOLD[("exists", False)].external:
        pred = OBSERVED
    elif name == TOLD[("in", True)].external:
        pred = OBSERVED_NOT
    else:
        return None
    return (pred, clingo.Function(_FLUENT_OF_TOLD[name], told.arguments[:-1]))


class SymbolCache(dict[Hashable, clingo.Symbol]):
    """Symbols built once a process: a clingo symbol is an immutable value, so one built for a
    KB serves every later KB (the next mission of an experiment's worker reads the same
    ``holds(F, I)`` atoms), and finding one costs a fraction of building it. Emptied when it
    holds ``limit`` symbols, so memory stays bounded on long runs with many worlds."""

    def __init__(self, limit: int) -> None:
        super().__init__()
        self.limit = limit

    def add(self, key: Hashable, sym: clingo.Symbol) -> clingo.Symbol:
        if len(self) >= self.limit:
            self.clear()
        self[key] = sym
        return sym


_FLUENT_SYMBOLS = SymbolCache(20_000)  # (name, args) -> fluent
_OBSERVED_SYMBOLS = SymbolCache(20_000)  # (carried, step) -> observed/observed_not atom
_HOLDS_SYMBOLS = SymbolCache(50_000)  # (key, step) -> holds/-holds atom; ~16 MB full


def _by_kinds(names: Iterable[tuple[str, tuple[str, ...]]]) -> Candidates:
    """``(key, fluent)`` of each named fluent under both polarities, by kind; the symbols from
    the process's cache."""
    F, cache = clingo.Function, _FLUENT_SYMBOLS
    out: Candidates = {}
    for n, args in names:
        fluent = cache.get((n, args))
        if fluent is None:
            fluent = cache.add((n, args), F(n, [constant(a) for a in args]))
        for pos in (True, False):
            out.setdefault((n, pos), []).append(((n, args, pos), fluent))
    return out


class Names(NamedTuple):
    """What a program's reads test beyond the statics (:meth:`ReadAtoms.names`): the names
    with told externals, the told ``in`` pairs, the tellable names."""

    named_objects: frozenset[str]
    named_classes: frozenset[str]
    told_in: frozenset[tuple[str, str]]
    tellable_objects: frozenset[str]
    tellable_classes: frozenset[str]


class ReadAtoms:
    """The atoms a program's reads test, from what its told facts name.

    A read of one kind at one step tests the ``holds``/``-holds`` atoms of that kind that can be
    true there (:meth:`step_symbols`): built from the statics, the names told facts speak of
    and the tellable names, and built again only for the kinds a new name changes. Steps are the
    ground program's (the rolling program's one ground step, or the per-step program's).
    ``has_rules``: user rule files may derive any atom, so the lists narrowed to what told facts
    can make true (absences, positive locations) are not narrowed.
    """

    def __init__(self, statics: Statics, has_rules: bool) -> None:
        self.statics = statics
        self.has_rules = has_rules
        self.tellable_objects: frozenset[str] = frozenset()
        self.tellable_classes: frozenset[str] = frozenset()
        # the fluents of statics each read tests, by kind (_fluents_of); never change
        self._static_fluents: dict[str, Candidates] = {}
        self.forget()

    def forget(self) -> None:
        """Forget what the told facts named (the names, the candidate atoms built from them),
        as for a program told nothing; the tellable names stay."""
        # names of objects and classes with told-fact externals (tellable, or told)
        self._named_objects: set[str] = set()
        self._named_classes: set[str] = set()
        self._told_in: set[tuple[str, str]] = set()  # (object, room) of every told in-fact
        # carried observed/observed_not atoms that can hold: their fluents were told, or carried
        # in (an observed(exists(C,R)) comes from a told exists-fact and inertia alone, an
        # observed_not(in(O,R)) from a told not-in fact)
        self._observed: set[Carried] = set()
        # the fluents each read tests, by kind (_fluents_of); None: to be built again
        self._in_fluents: Candidates | None = None
        self._absent_fluents: Candidates | None = None
        self._told_in_fluents: Candidates | None = None
        self._step_symbols: dict[tuple[int, Kind], list[tuple[StepAtom, clingo.Symbol]]] = {}
        self._candidates_changed()

    def _candidates_changed(self) -> None:
        """Called before the candidate tables change: the carried candidates are built again."""
        self._carried: tuple[int, list[tuple[Carried, clingo.Symbol]]] | None = None

    # -- names ----------------------------------------------------------------------------------

    def names(self) -> Names:
        return Names(
            frozenset(self._named_objects), frozenset(self._named_classes),
            frozenset(self._told_in), self.tellable_objects, self.tellable_classes,
        )  # fmt: skip

    def add_names(self, names: Names) -> None:
        """Test what another program over the same KB tests (its names: :meth:`names`)."""
        self.note_names(set(names.named_objects), set(names.named_classes), set(names.told_in))

    def set_tellable(self, objects: frozenset[str], classes: frozenset[str]) -> None:
        self.tellable_objects, self.tellable_classes = objects, classes

    def note_parts(
        self, parts: Iterable[Part], objects: frozenset[str], classes: frozenset[str]
    ) -> None:
        """``parts`` were ground, making ``objects`` and ``classes`` tellable: note the names
        their told facts speak of."""
        named = {"object": set(objects), "class": set(classes)}
        told_in = set()
        for name, args in parts:
            sort = NAMING_PARTS.get(name)
            if sort is not None:
                named[sort].add(args[0].name)
            if name == TOLD[("in", False)].part:
                told_in.add((args[0].name, args[1].name))
        self.note_names(named["object"], named["class"], told_in, objects)
        self.tellable_objects |= objects
        self.tellable_classes |= classes

    def note_names(
        self,
        named_objects: set[str],
        named_classes: set[str],
        told_in: set[tuple[str, str]],
        tellable_objects: frozenset[str] = frozenset(),
    ) -> None:
        """Names that told facts (or their externals) now speak of: the reads test more atoms
        (:meth:`_fluents_of`)."""
        more_classes = not named_classes <= self._named_classes
        more_names = more_classes or not named_objects <= self._named_objects
        more_told = not (told_in <= self._told_in and tellable_objects <= self.tellable_objects)
        if more_names or more_told:
            self._candidates_changed()
        if more_names:
            # more can hold now: read them too (absences depend on the classes alone; the
            # positive in-atoms on the names only with rule files, see _fluents_of)
            self._in_fluents = None
            self._forget_steps(("in", False), *([("in", True)] if self.has_rules else []))
            if more_classes:
                self._absent_fluents = None
                self._forget_steps(("exists", False))
            self._named_objects |= named_objects
            self._named_classes |= named_classes
        if more_told:
            lists = self._told_in_fluents
            if lists is not None and tellable_objects <= self.tellable_objects:
                # a pair or two more (each step of a mission): the lists grow, as built
                new = sorted(p for p in told_in - self._told_in
                             if p[0] not in self.tellable_objects)  # fmt: skip
                self._extend_steps(lists, _by_kinds([("in", p) for p in new]), ("in", True))
            else:
                self._told_in_fluents = None
                self._forget_steps(("in", True))
            self._told_in |= told_in

    def note_observed(self, observed: Iterable[Carried]) -> None:
        """Observed atoms that can hold now (told, or carried in): the carried state tests them."""
        new = set(observed) - self._observed
        if new:
            self._candidates_changed()
            self._observed |= new

    def is_observed(self, carried: Carried) -> bool:
        return carried in self._observed

    # -- candidate atoms ------------------------------------------------------------------------

    def step_symbols(self, step: int, kind: Kind) -> list[tuple[StepAtom, clingo.Symbol]]:
        """The ``holds``/``-holds`` atoms of ``kind`` that can be true at ``step``, as symbols;
        built once per step and kind (they depend on the fluents only, not on what is ground)."""
        cached = self._step_symbols.get((step, kind))
        if cached is None:
            cached = self._step_symbols[(step, kind)] = self._holds_atoms(
                step, self._fluents_of(kind)
            )
        return cached

    def carried_candidates(self, step: int) -> list[tuple[Carried, clingo.Symbol]]:
        """``(carried, atom)`` of every atom of ``step`` that a carried state tests: the step's
        holds atoms, as every read builds them, and the observed atoms that can hold. Built
        again only when the step or the names change."""
        if self._carried is not None and self._carried[0] == step:
            return self._carried[1]
        candidates: list[tuple[Carried, clingo.Symbol]] = []
        for pred, kind in CARRIED_KINDS:
            if pred in (HOLDS, "-" + HOLDS):
                atoms, fluents = self.step_symbols(step, kind), self._fluents_of(kind)
                candidates += [((pred, fl), sym) for (_, fl), (_, sym) in zip(fluents, atoms)]
        F, cache = clingo.Function, _OBSERVED_SYMBOLS
        for carried in self._observed:
            atom = cache.get((carried, step))
            if atom is None:
                atom = cache.add((carried, step), F(carried[0], [carried[1], clingo.Number(step)]))
            candidates.append((carried, atom))
        self._carried = (step, candidates)
        return candidates

    def _extend_steps(self, lists: Candidates, more: Candidates, kind: Kind) -> None:
        """Add ``more`` fluents to ``lists`` (a candidate table of :meth:`_fluents_of`), and
        their atoms to the step symbols built for ``kind`` from it."""
        for k, items in more.items():
            lists.setdefault(k, []).extend(items)
        added = more.get(kind, [])
        for (step, k), cached in self._step_symbols.items():
            if k == kind:
                cached.extend(self._holds_atoms(step, added))

    @staticmethod
    def _holds_atoms(
        step: int, fluents: Iterable[tuple[StepAtom, clingo.Symbol]]
    ) -> list[tuple[StepAtom, clingo.Symbol]]:
        """``(key, holds/-holds atom at step)`` of ``(key, fluent)`` pairs."""
        F, number, cache = clingo.Function, clingo.Number(step), _HOLDS_SYMBOLS
        out = []
        for key, fl in fluents:
            # keyed by the atom's names (the key holds the polarity), not by the fluent's
            # symbol: hashing a clingo symbol is a call into the library
            sym = cache.get((key, step))
            if sym is None:
                sym = cache.add((key, step), F(HOLDS, [fl, number], key[2]))
            out.append((key, sym))
        return out

    def _forget_steps(self, *kinds: Kind) -> None:
        """Drop the step symbols built for ``kinds`` (their fluents changed)."""
        self._step_symbols = {k: v for k, v in self._step_symbols.items() if k[1] not in kinds}

    def _fluents_of(self, kind: Kind) -> list[tuple[StepAtom, clingo.Symbol]]:
        """Every fluent of ``kind`` that can hold at some step, as ``(key, fluent)``:

        * ``exists/2`` of every class and ``accessible/1`` of every room (each built once, when
          first read);
        * for ``-holds(exists(C,R),I)`` without rule files, only the classes at or below a named
          one (a negative exists-atom comes from a told one, the contrapositive of rule (2)
          and inertia alone), in every room: the mission reads this kind at every step, and
          on a 60x60 floor it was 900 of a step's 1,100 candidate symbols while missions tell
          no absence;
        * ``in/2`` of the objects that can have in-atoms (named by a told external, or of a
          class below one), in every room, for ``-holds(in(O,R),I)``;
        * for ``holds(in(O,R),I)`` without rule files, only the pairs told (a positive in-atom
          comes from a told fact and inertia alone) and the tellable objects in every room: on
          a floor of 300 objects and 30 rooms a fortieth of the first list, and this is the kind
          every step reads. With rule files, which may derive in-atoms, the first list.
        """
        name, positive = kind
        if kind == ("exists", False) and not self.has_rules:
            if self._absent_fluents is None:
                rooms = self.statics.rooms
                self._absent_fluents = _by_kinds(
                    [("exists", (c, r)) for c in self._classes_under_named() for r in rooms]
                )
            return self._absent_fluents.get(kind, [])
        if name != "in":
            built = self._static_fluents.get(name)
            if built is None:  # built per fluent: a mission reads no exists/2 but absences
                st = self.statics
                args = (
                    [(c, r) for c in st.classes for r in st.rooms]
                    if name == "exists"
                    else [(r,) for r in st.rooms]
                )
                built = self._static_fluents[name] = _by_kinds([(name, a) for a in args])
            return built.get(kind, [])
        if positive and not self.has_rules:
            if self._told_in_fluents is None:
                pairs = set(self._told_in) | {
                    (o, r) for o in self.tellable_objects for r in self.statics.rooms
                }
                self._told_in_fluents = _by_kinds([("in", p) for p in sorted(pairs)])
            return self._told_in_fluents.get(kind, [])
        if self._in_fluents is None:
            st = self.statics
            below = set(self._classes_under_named())
            objects = [o for o, c in st.objects if o in self._named_objects or c in below]
            self._in_fluents = _by_kinds([("in", (o, r)) for o in objects for r in st.rooms])
        return self._in_fluents.get(kind, [])

    def _classes_under_named(self) -> list[str]:
        """The classes at or below one named by a told external, in the statics' order."""
        return [c for c in self.statics.classes if self._has_named_ancestor(c)]

    def _has_named_ancestor(self, cls: str) -> bool:
        parent = self.statics.parent
        node: str | None = cls
        while node is not None:
            if node in self._named_classes:
                return True
            node = parent.get(node)
        return False
