"""The clingo side of the KB: one ``Control`` over ``asp/kb.lp`` and the user rule files.

:class:`KBProgram` grounds the encoding's parts with typed symbols (statics once, one
``step(t)`` part per new step), flips told-fact externals and solves under assumptions; it knows
nothing of provenance or conflicts policy (that is :mod:`reasoning.kb`).
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import NamedTuple

import clingo

from asppomdp.errors import KBError
from reasoning.facts import constant
from reasoning.hierarchy import ClassHierarchy
from reasoning.signature import (
    CARRIED_KINDS,
    CARRY_PARTS,
    HOLDS,
    INTERNAL_PREDICATES,
    KINDS,
    OBSERVED,
    OBSERVED_NOT,
    PLAIN_TOLD,
    ROLLING_CARRY,
    ROLLING_CARRY_TOLD,
    STATIC_PARTS,
    STEP,
    TELLABLE_BY,
    TELLABLE_PARTS,
    TOLD,
    TOLD_PART,
    Kind,
)

__all__ = [
    "ENCODING", "INTERNAL_PREDICATES", "KINDS", "KBProgram", "Kind", "RollingProgram", "Statics",
    "StepAtom", "rolling_fits",
]  # fmt: skip

ENCODING = Path(__file__).with_name("asp") / "kb.lp"

# --eq=0: equivalence preprocessing only costs time on these stratified programs. Also measured
# (benchmarks/kb.py, 30 steps), none a gain beyond noise, so left at clasp's defaults:
# --heuristic=None, --sat-prepro=0, --trans-ext=no, --no-init-moms, --lookahead=no, --backprop,
# --configuration=trendy/jumpy/tweety/handy. Control.enable_cleanup=False (KBProgram._new_control)
# is a gain that grows with the program: benchmarks/kb.py's windowed step 3.9 -> 3.2 ms, its
# whole-history step 20 -> 10 ms, a tell on scale.py's 60x60 floor 55 -> 35 ms. The search makes
# no choice and meets no conflict; a solve's cost is propagating the whole history, and a ground
# step's is clasp's and gringo's per-step work over the whole program, so what pays is fewer
# solves per tell (KBProgram.check) and less Python per read (KBProgram._reader).
_CLINGO_ARGS = ["--warn=none", "--eq=0"]

Part = tuple[str, Sequence[clingo.Symbol]]
#: One fluent literal at a step: (fluent name, its arguments, positive?) for ``[-]holds(F, I)``.
StepAtom = tuple[str, tuple[str, ...], bool]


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
        rows: dict[str, Iterable[tuple[str, ...]]] = {
            "room": ((r,) for r in self.rooms),
            "class": ((c,) for c in self.classes),
            "object": self.objects,
            "subclass": self.subclasses,
        }
        assert rows.keys() == STATIC_PARTS.keys()
        return [(part, [constant(a) for a in row]) for part, rs in rows.items() for row in rs]


#: One atom a window carries from the step before it: (predicate, fluent), the predicate one
#: of :data:`reasoning.signature.CARRY_PARTS`.
Carried = tuple[str, clingo.Symbol]


#: A told fact's external -> its fluent's name, and (fluent, negated).
_FLUENT_OF_TOLD: dict[str, str] = {t.external: name for (name, _), t in TOLD.items()}
_KIND_OF_TOLD: dict[str, tuple[str, bool]] = {t.external: kind for kind, t in TOLD.items()}


def _observed_of(told: clingo.Symbol) -> Carried | None:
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


#: A told fact's part -> the sort of the name it makes a told-fact name (its first argument).
_NAMING_PARTS: dict[str, str] = {
    t.part: TELLABLE_BY[name] for (name, _), t in TOLD.items() if name in TELLABLE_BY
}


def _by_kinds(
    names: Iterable[tuple[str, tuple[str, ...]]],
) -> dict[Kind, list[tuple[StepAtom, clingo.Symbol]]]:
    """``(key, fluent)`` of each named fluent under both polarities, by kind; the symbols from
    the process's table."""
    F, made = clingo.Function, _FLUENTS_MADE
    out: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] = {}
    for n, args in names:
        fluent = made.get((n, args))
        if fluent is None:
            fluent = made.put((n, args), F(n, [constant(a) for a in args]))
        for pos in (True, False):
            out.setdefault((n, pos), []).append(((n, args, pos), fluent))
    return out


def _fact_part(external: clingo.Symbol) -> Part:
    """The part declaring one told external: ``told_in(o,r,t)`` -> ``fact_in(o, r, t)``."""
    return (TOLD_PART[external.name], external.arguments)


def _check_rule_file(path: Path) -> None:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise KBError(f"rule file {path}: cannot be read ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise KBError(f"rule file {path}: not UTF-8 text") from exc
    if "#script" in text:
        raise KBError(f"rule file {path}: #script is not allowed (encodings only)")


class _Made(dict[Hashable, clingo.Symbol]):
    """Symbols built once per process: a clingo symbol is an immutable value, so one built for
    a KB serves every later KB (the next mission of an experiment's worker reads the same
    ``holds(F, I)`` atoms): building one costs ~5 us, finding it ~0.3 us. Emptied when it holds
    ``limit`` symbols, so memory stays bounded on long runs with many worlds."""

    def __init__(self, limit: int) -> None:
        super().__init__()
        self.limit = limit

    def put(self, key: Hashable, sym: clingo.Symbol) -> clingo.Symbol:
        if len(self) >= self.limit:
            self.clear()
        self[key] = sym
        return sym


_FLUENTS_MADE = _Made(20_000)
_OBSERVED_MADE = _Made(20_000)  # (carried, step) -> observed/observed_not atom
_HOLDS_MADE = _Made(50_000)  # ~16 MB full


class Names(NamedTuple):
    """What a program's reads test beyond the statics (:meth:`KBProgram.names`): the names
    with told externals, the told ``in`` pairs, the tellable names."""

    named_objects: frozenset[str]
    named_classes: frozenset[str]
    told_in: frozenset[tuple[str, str]]
    tellable_objects: frozenset[str]
    tellable_classes: frozenset[str]


class KBProgram:
    """A grounded KB program up to :attr:`horizon`, with its told-fact externals."""

    def __init__(self, statics: Statics, rule_files: Sequence[Path] = ()) -> None:
        self.statics = statics
        self.rule_files = tuple(rule_files)
        for path in self.rule_files:
            _check_rule_file(path)
        self.horizon = 0
        self.start = 1  # the first ground step (a window's: what came before is carried)
        self._built = False
        self.tellable_objects: frozenset[str] = frozenset()
        self.tellable_classes: frozenset[str] = frozenset()
        self._messages: list[str] = []
        self._literals: dict[clingo.Symbol, int] = {}
        self._cautious_mode: bool | None = None  # the solve configuration set last
        # the fluents of statics each read tests, by kind (_fluents_of)
        self._static_fluents: dict[str, dict[Kind, list[tuple[StepAtom, clingo.Symbol]]]] = {}
        self._version = 0  # bumped by every ground call and external set
        self._forget_reads()
        self._ctl = self._new_control()

    def _forget_reads(self) -> None:
        """What the reads learnt of the told facts (the names they speak of, the candidate
        atoms built from them, the last carried state read), as for a program told nothing."""
        # names of objects and classes with told-fact externals (tellable, or told)
        self._named_objects: set[str] = set()
        self._named_classes: set[str] = set()
        self._told_in: set[tuple[str, str]] = set()  # (object, room) of every told in-fact
        # carried observed/observed_not atoms that can hold: their fluents were told, or carried
        # in (an observed(exists(C,R)) comes from a told exists-fact and inertia alone, an
        # observed_not(in(O,R)) from a told not-in fact)
        self._observed: set[Carried] = set()
        # the fluents each read tests, by kind (_fluents_of); None: to be built again
        self._in_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._absent_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._told_in_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._step_symbols: dict[tuple[int, Kind], list[tuple[StepAtom, clingo.Symbol]]] = {}
        # (version, step, assumptions, the carried atoms of step) of the last model read for them
        self._state: tuple[int, int, tuple[int, ...], list[Carried]] | None = None
        self._names_grew()

    live = True  # the per-step program stands for every step it grounds

    def names(self) -> Names:
        return Names(
            frozenset(self._named_objects), frozenset(self._named_classes),
            frozenset(self._told_in), self.tellable_objects, self.tellable_classes,
        )  # fmt: skip

    def adopt(self, names: Names) -> None:
        """Read what another program over the same KB read (its names: :meth:`names`)."""
        self._note_names(set(names.named_objects), set(names.named_classes), set(names.told_in))

    def _new_control(self) -> clingo.Control:
        self._messages.clear()
        self._cautious_mode = None
        messages = self._messages

        def log(code: clingo.MessageCode, message: str) -> None:
            messages.append(message.strip())

        # The logger must not hold ``self``: a bound method would make a cycle program ->
        # control -> logger -> program, so a dropped KB's control (megabytes of clasp and gringo
        # state) would wait for Python's cyclic GC and be freed, ~3 ms at 30 steps, inside
        # whatever runs when the GC happens to trigger (the benchmark's timed tell, a mission
        # step) instead of when the KB is dropped or rebuilt.
        ctl = clingo.Control(_CLINGO_ARGS, logger=log, message_limit=20)
        # No automatic cleanup before each ground: it walks the grounder's whole domain to
        # drop what the last solve fixed, and on these programs (which no solve simplifies)
        # it costs more than it saves: a step ground after a solve took 30 -> 15 ms on a
        # 60x60 floor of 300 objects and 30 rooms; see _CLINGO_ARGS. It changes no answer of
        # the KB's own program (1,214 answer sets of random tell scripts, with and without a
        # window, identical). With rule files it stays on: their cautious consequences then
        # lost atoms (clingo 5.8: -holds(in(printer1,lab),2) after printer1 was told in the
        # office at step 2, tests/bt/test_cli_kb.py).
        ctl.enable_cleanup = bool(self.rule_files)
        ctl.load(str(ENCODING))
        for path in self.rule_files:
            try:
                ctl.load(str(path))
            except RuntimeError as exc:
                raise KBError(f"rule file {path}: {self._error_text(exc)}") from exc
        return ctl

    def _error_text(self, exc: Exception) -> str:
        text = "; ".join(m for m in self._messages if m) or str(exc)
        self._messages.clear()
        return text

    def _ground(self, parts: list[Part]) -> None:
        self._version += 1
        try:
            self._ctl.ground(parts)
        except RuntimeError as exc:
            files = ", ".join(str(p) for p in self.rule_files) or str(ENCODING)
            raise KBError(f"grounding failed ({files}): {self._error_text(exc)}") from exc

    def build(
        self,
        horizon: int,
        tellable: tuple[Iterable[str], Iterable[str]],
        facts: Iterable[clingo.Symbol] = (),
        *,
        start: int = 1,
        carried: Iterable[Carried] = (),
    ) -> None:
        """(Re)ground everything from scratch: statics, tellable names, steps
        ``start``..``horizon``, and the externals of the told ``facts`` (``told_*`` symbols, of
        those steps). Told externals start false: set the active ones with :meth:`set_told`
        afterwards.

        ``start`` > 1 grounds a *window*: what the steps before it left is ``carried`` (the
        atoms of step ``start - 1`` that step ``start``'s rules look back at, from
        :meth:`carried_state`), ground as facts. The encoding looks back one step only, so the
        window's answer set over its steps is the full program's."""
        if self._built:
            self._ctl = self._new_control()
        self._built = True
        self._literals = {}
        objects, classes = (frozenset(t) for t in tellable)
        self.tellable_objects, self.tellable_classes = frozenset(), frozenset()
        self.start = start
        self.horizon = start - 1
        parts: list[Part] = [("base", []), *self.statics.parts(), *map(_fact_part, facts)]
        at = clingo.Number(start - 1)
        carried = list(carried)
        parts += [(CARRY_PARTS[pred], [fluent, at]) for pred, fluent in carried]
        self._note_observed(c for c in carried if c[0] in (OBSERVED, OBSERVED_NOT))
        self._ground_parts(parts, horizon, objects, classes)

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried]:
        """The atoms of ``step`` that the next step's rules look back at (inertia: ``holds``
        of ``in/2`` and ``accessible/1``, ``-holds`` of ``accessible/1`` and ``exists/2``,
        ``observed/2``, ``observed_not/2``), from one solve: what a window starting at
        ``step + 1`` carries. Only for a program with one answer set (no rule files). No solve
        when the last check read them at ``step`` under the same assumptions (``carry=True``)."""
        key = tuple(assumptions)
        state = self._state
        if state is not None and state[:3] == (self._version, step, key):
            return list(state[3])
        candidates = self._carried_candidates(step)
        found: list[list[Carried]] = []

        def on_model(model: clingo.Model) -> None:
            contains = model.contains
            found[:] = [[c for c, sym in candidates if contains(sym)]]

        self._configure(cautious=False)
        result = self._ctl.solve(assumptions=list(assumptions), on_model=on_model)
        if not result.satisfiable or not found:
            raise KBError(f"the KB has no answer set at step {step} to carry into a window")
        self._state = (self._version, step, key, list(found[0]))
        return found[0]

    def _carried_candidates(self, step: int) -> list[tuple[Carried, clingo.Symbol]]:
        """``(carried, atom)`` of every atom of ``step`` that :meth:`carried_state` tests: the
        step's holds atoms, as every read builds them, and the observed atoms that can hold."""
        candidates: list[tuple[Carried, clingo.Symbol]] = []
        for pred, kind in CARRIED_KINDS:
            if pred in (HOLDS, "-" + HOLDS):
                atoms, fluents = self.step_symbols(step, kind), self._fluents_of(kind)
                candidates += [((pred, fl), sym) for (_, fl), (_, sym) in zip(fluents, atoms)]
        at = self._ground_step(step)
        F, made = clingo.Function, _OBSERVED_MADE
        for carried in self._observed:
            atom = made.get((carried, at))
            if atom is None:
                atom = made.put((carried, at), F(carried[0], [carried[1], clingo.Number(at)]))
            candidates.append((carried, atom))
        return candidates

    def _note_observed(self, observed: Iterable[Carried]) -> None:
        new = set(observed) - self._observed
        if new:
            self._names_grew()
            self._observed |= new

    def ground_to(
        self,
        horizon: int,
        objects: Iterable[str] = (),
        classes: Iterable[str] = (),
        facts: Iterable[clingo.Symbol] = (),
    ) -> None:
        """Ground steps up to ``horizon`` with the externals of ``facts`` (at those new steps),
        making ``objects``/``classes`` tellable from the first of them on."""
        if horizon <= self.horizon:
            return
        parts = [_fact_part(f) for f in facts if f.arguments[-1].number > self.horizon]
        self._ground_parts(parts, horizon, frozenset(objects), frozenset(classes))

    def _ground_parts(
        self, parts: list[Part], horizon: int, objects: frozenset[str], classes: frozenset[str]
    ) -> None:
        F = clingo.Function
        parts = list(parts)
        tell_object, tell_class = TELLABLE_PARTS["object"], TELLABLE_PARTS["class"]
        parts += [(tell_object, [F(o)]) for o in sorted(objects - self.tellable_objects)]
        parts += [(tell_class, [F(c)]) for c in sorted(classes - self.tellable_classes)]
        parts += [(STEP, [clingo.Number(t)]) for t in range(self.horizon + 1, horizon + 1)]
        self._ground(parts)
        named = {"object": set(objects), "class": set(classes)}
        told_in = set()
        for name, args in parts:
            sort = _NAMING_PARTS.get(name)
            if sort is not None:
                named[sort].add(args[0].name)
            if name == TOLD[("in", False)].part:
                told_in.add((args[0].name, args[1].name))
        self._note_names(named["object"], named["class"], told_in, objects)
        self.tellable_objects |= objects
        self.tellable_classes |= classes
        self.horizon = horizon

    def _note_names(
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
            self._names_grew()
        if more_names:
            # more can hold now: read them too (absences depend on the classes alone; the
            # positive in-atoms on the names only with rule files, see _fluents_of)
            self._in_fluents = None
            self._forget_steps(("in", False), *([("in", True)] if self.rule_files else []))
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

    def _extend_steps(
        self,
        lists: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]],
        more: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]],
        kind: Kind,
    ) -> None:
        """Add ``more`` fluents to ``lists`` (a candidate table of :meth:`_fluents_of`), and
        their atoms to the step symbols built for ``kind`` from it."""
        for k, items in more.items():
            lists.setdefault(k, []).extend(items)
        added = more.get(kind, [])
        for (step, k), cached in self._step_symbols.items():
            if k == kind:
                cached.extend(self._holds_atoms(step, added))

    def _holds_atoms(
        self, step: int, fluents: Iterable[tuple[StepAtom, clingo.Symbol]]
    ) -> list[tuple[StepAtom, clingo.Symbol]]:
        """``(key, holds/-holds atom at step)`` of ``(key, fluent)`` pairs."""
        F, number, made = clingo.Function, clingo.Number(step), _HOLDS_MADE
        out = []
        for key, fl in fluents:
            # keyed by the atom's names (the key holds the polarity), not by the fluent's
            # symbol: hashing a clingo symbol is a call into the library
            sym = made.get((key, step))
            if sym is None:
                sym = made.put((key, step), F(HOLDS, [fl, number], key[2]))
            out.append((key, sym))
        return out

    def _names_grew(self) -> None:
        """Called before the names' candidate tables change (a hook)."""

    def _forget_steps(self, *kinds: Kind) -> None:
        """Drop the step symbols built for ``kinds`` (their fluents changed)."""
        self._step_symbols = {k: v for k, v in self._step_symbols.items() if k[1] not in kinds}

    def _ground_step(self, step: int) -> int:
        """The step number the program's atoms of ``step`` carry."""
        return step

    def has_external(self, sym: clingo.Symbol) -> bool:
        atom = self._ctl.symbolic_atoms[sym]
        return atom is not None and atom.is_external

    def literal(self, sym: clingo.Symbol) -> int:
        lit = self._literals.get(sym)
        if lit is None:
            atom = self._ctl.symbolic_atoms[sym]
            if atom is None:
                raise KeyError(sym)
            lit = self._literals[sym] = atom.literal
        return lit

    def set_told(self, sym: clingo.Symbol, value: bool | None) -> None:
        """Free (``None``: assumed true at solves), or fix a told external's truth value."""
        self._version += 1
        self._ctl.assign_external(sym, value)  # None is free (TruthValue.Free would read as True)
        if value is not False:
            observed = _observed_of(sym)
            if observed is not None and observed not in self._observed:
                self._note_observed((observed,))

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
        if kind == ("exists", False) and not self.rule_files:
            if self._absent_fluents is None:
                rooms = self.statics.rooms
                self._absent_fluents = _by_kinds(
                    [("exists", (c, r)) for c in self._classes_under_named() for r in rooms]
                )
            return self._absent_fluents.get(kind, [])
        if name != "in":
            made = self._static_fluents.get(name)
            if made is None:  # built per fluent: a mission reads no exists/2 but absences
                st = self.statics
                args = (
                    [(c, r) for c in st.classes for r in st.rooms]
                    if name == "exists"
                    else [(r,) for r in st.rooms]
                )
                made = self._static_fluents[name] = _by_kinds([(name, a) for a in args])
            return made.get(kind, [])
        if positive and not self.rule_files:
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
        return [c for c in self.statics.classes if self._has_tellable_ancestor(c)]

    def _has_tellable_ancestor(self, cls: str) -> bool:
        parent = self.statics.parent
        node: str | None = cls
        while node is not None:
            if node in self._named_classes:
                return True
            node = parent.get(node)
        return False

    def step_symbols(self, step: int, kind: Kind) -> list[tuple[StepAtom, clingo.Symbol]]:
        """The ``holds``/``-holds`` atoms of ``kind`` that can be true at ``step``, as symbols;
        built once per step and kind (they depend on the fluents only, not on what is ground)."""
        cached = self._step_symbols.get((step, kind))
        if cached is None:
            cached = self._step_symbols[(step, kind)] = self._holds_atoms(
                step, self._fluents_of(kind)
            )
        return cached

    def _reader(
        self, step: int, kinds: Iterable[Kind], found: list[set[StepAtom]]
    ) -> Callable[[clingo.Model], None]:
        """An ``on_model`` that keeps in ``found`` what of ``kinds`` holds at ``step`` in the
        last model.

        ``Model.contains`` per candidate symbol (one C call each, absent atoms simply false)
        instead of looking up each atom's literal in ``symbolic_atoms`` first (three C calls
        and a wrapper object each). Only the needed step and kinds are read: building a
        candidate symbol costs about as much as testing it, a step's symbols are new with
        every tell, and the mission reads three of the six kinds (a third of the candidates).
        ``model.symbols(atoms=True)`` would turn every atom of every step into a Python
        object."""
        candidates = [c for kind in sorted(kinds) for c in self.step_symbols(step, kind)]

        def on_model(model: clingo.Model) -> None:
            contains = model.contains
            found[:] = [{key for key, sym in candidates if contains(sym)}]

        return on_model

    def true_step_atoms(
        self, step: int, assumptions: Sequence[int], cautious: bool, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        """The ``holds``/``-holds`` atoms of ``kinds`` of the answer set at ``step`` (None if
        there is none); ``cautious``: of the atoms true in every answer set."""
        found: list[set[StepAtom]] = []
        on_model = self._reader(step, kinds, found)
        self._configure(cautious)
        result = self._ctl.solve(assumptions=list(assumptions), on_model=on_model)
        return found[0] if result.satisfiable and found else None

    def _configure(self, cautious: bool) -> None:
        if self._cautious_mode is cautious:
            return  # setting the same values again costs four C calls per solve
        conf = self._ctl.configuration.solve
        conf.enum_mode = "cautious" if cautious else "auto"  # type: ignore[union-attr]
        conf.models = "0" if cautious else "1"  # type: ignore[union-attr]
        self._cautious_mode = cautious

    def core(self, assumptions: Sequence[int]) -> set[int] | None:
        """None if the program has an answer set under ``assumptions``, else an unsat core."""
        return self.check(assumptions)[0]

    def check(
        self,
        assumptions: Sequence[int],
        read: int | None = None,
        kinds: Iterable[Kind] = KINDS,
        carry: bool = False,
    ) -> tuple[set[int] | None, set[StepAtom] | None]:
        """Solve for one model: (None, what of ``kinds`` holds at step ``read`` in it) if there
        is an answer set under ``assumptions`` (None for the second item without ``read``),
        else (an unsat core, None). ``carry``: also keep the model's carried atoms at ``read``
        (:meth:`carried_state` at that step then needs no solve: a KB about to go on with a
        rolling program).

        For a program with one answer set that model is the answer set, so the KB's conflict
        check after a tell also answers the next query about ``read``, and saves a solve: at
        30 steps one costs ~2 ms, about as much as grounding a step, because clasp propagates
        the whole history every time. Do not ``read`` a program with choices (one model is
        not its cautious consequences)."""
        self._configure(cautious=False)
        cores: list[Sequence[int]] = []
        found: list[set[StepAtom]] = []
        on_model = self._reader(read, kinds, found) if read is not None else None
        kept: list[list[Carried]] = []
        if carry and on_model is not None and read is not None and not self.rule_files:
            candidates, read_model = self._carried_candidates(read), on_model

            def on_model(model: clingo.Model) -> None:
                read_model(model)
                contains = model.contains
                kept[:] = [[c for c, sym in candidates if contains(sym)]]

        result = self._ctl.solve(
            assumptions=list(assumptions), on_core=cores.append, on_model=on_model
        )
        if result.satisfiable:
            if kept and read is not None:
                self._state = (self._version, read, tuple(assumptions), kept[0])
            return None, (found[0] if found else None)
        return (set(cores[0]) if cores else set()), None

    def consequences(
        self, assumptions: Sequence[int], cautious: bool
    ) -> list[clingo.Symbol] | None:
        """The answer set's atoms under ``assumptions`` (None if there is none); ``cautious``:
        the atoms true in every answer set."""
        self._configure(cautious)
        last: list[clingo.Symbol] = []

        def on_model(model: clingo.Model) -> None:
            last[:] = model.symbols(atoms=True)

        result = self._ctl.solve(assumptions=list(assumptions), on_model=on_model)
        return last if result.satisfiable else None


class _ToldInfo(NamedTuple):
    """A told external, for the rolling program (:meth:`RollingProgram._told`)."""

    at: int  # the external at the ground step, its program literal
    step: int  # the KB's step it is told at
    sort: str | None  # the sort of the name it makes a told-fact name, if any
    name: str  # its first argument
    pair: tuple[str, str] | None  # (object, room) of a told in-fact
    observed: Carried | None  # the observed atom it starts (told exists, told not-in)


#: The step the rolling program's rules are ground at; its carried externals are at the one
#: before.
_SLICE = 1
#: The largest ``objects x rooms x rooms`` a rolling program is ground for. It grounds every
#: object in every room (rule (3) alone is ``objects x rooms x (rooms - 1)`` rules), where the
#: per-step program grounds only what was told: past this the per-step one costs less.
ROLLING_LIMIT = 6_000
_POOL_PER_KEY = 2
_TOLD_INFO_LIMIT = 1 << 14
_POOL_KEYS = 8
# statics and encoding -> rolling programs released by KBs that closed, for the next KB
_POOL: dict[tuple[Statics, bool, bytes], list[RollingProgram]] = {}


def rolling_fits(statics: Statics) -> bool:
    """Whether a KB over ``statics`` may use a :class:`RollingProgram` (:data:`ROLLING_LIMIT`)."""
    return len(statics.objects) * len(statics.rooms) ** 2 <= ROLLING_LIMIT


def _encoding_key() -> bytes:
    return hashlib.blake2b(ENCODING.read_bytes(), digest_size=16).digest()


class RollingProgram(KBProgram):
    """The KB's rules for one step, ground once, and moved on to each new step by setting
    externals instead of grounding (a window of one step that never grounds again).

    Its step part is ground with a told-fact external for every fluent, and with the atoms
    of the step before it that inertia reads (:data:`reasoning.signature.CARRIED_KINDS`) as
    externals too (parts ``rolling_carry`` and ``rolling_carry_told``). A *plain* one holds only
    what a history of located objects and doors needs (told ``in`` and ``accessible`` facts,
    carried locations and doors: what missions tell), half the program, half a solve; a KB
    told anything else moves to a full one (:data:`reasoning.signature.PLAIN_TOLD`).
    The program stands for the KB's current step :attr:`horizon`: told facts at that step are
    its told externals, and :meth:`roll` moves it to the next step, setting the carried
    externals to the atoms of the last answer set at the current one (read from the model of
    the solve that answered for it) and the told ones false. The encoding looks back one step
    only, so its answer set over the step is the whole history's (as for a window).

    Grounding every name in every room costs more than one step of the per-step program, so
    it pays over a KB's steps, and over the KBs of a process: a KB that closes hands its
    program back (:meth:`release`: every external false again, the program as ground) to the
    next KB over the same statics and encoding (:meth:`checkout`). Only for KBs without rule
    files (which may look back further) and within :data:`ROLLING_LIMIT`.

    Steps are the KB's: the told externals and reads it is asked about carry the current
    step's number, mapped to the ground one; anything about another step is the KB's to
    handle with a per-step program (:class:`reasoning.kb.KnowledgeBase` does).
    """

    def __init__(self, statics: Statics, full: bool = True) -> None:
        super().__init__(statics)
        N = clingo.Number
        self.full = full
        parts: list[Part] = [("base", []), *statics.parts()]
        if full:
            parts += [(TELLABLE_PARTS["object"], [constant(o)]) for o, _ in statics.objects]
            parts += [(TELLABLE_PARTS["class"], [constant(c)]) for c in statics.classes]
            parts += [(ROLLING_CARRY_TOLD, [N(_SLICE - 1)])]
        else:  # told in-facts only: each one's external, as a fact at a new step brings it
            told_in = TOLD[("in", False)].part
            parts += [(told_in, [constant(o), constant(r), N(_SLICE)]) for o, _ in statics.objects
                      for r in statics.rooms]  # fmt: skip
        parts += [(ROLLING_CARRY, [N(_SLICE - 1)]), (STEP, [N(_SLICE)])]
        self._ground(parts)
        self._key: tuple[Statics, bool, bytes] | None = None
        self.live = False  # the ground step stands for the KB's step `horizon` (after roll())
        # externals by program literal (setting one by its symbol costs ~10x as much)
        self._told_free: dict[int, None] = {}  # told externals not false now
        self._carried_now: dict[int, Carried] = {}  # carried externals true now
        # told external at the KB's step -> (at the ground step, its step, names it tells of)
        self._told_info: dict[clingo.Symbol, _ToldInfo] = {}
        self._carry_external: dict[Carried, int] = {}  # at the step before the ground: literal

    @classmethod
    def checkout(
        cls,
        statics: Statics,
        horizon: int,
        tellable: tuple[Iterable[str], Iterable[str]],
        names: Names | None = None,
        full: bool = True,
    ) -> RollingProgram:
        """A rolling program (``full``, or plain) for a KB at step ``horizon`` (not yet
        standing for it: the KB's next step comes with :meth:`roll`), one a closed KB released
        if there is one. Its reads test the atoms the ``names`` of the KB's program name too."""
        key = (statics, full, _encoding_key())
        pool = _POOL.get(key)
        prog = pool.pop() if pool else cls(statics, full)
        prog._key = key
        prog.horizon = prog.start = horizon
        prog.live = False
        prog._forget_reads()
        objects, classes = (frozenset(t) for t in tellable)
        prog.tellable_objects, prog.tellable_classes = objects, classes
        prog._note_names(set(objects), set(classes), set())
        if names is not None:
            prog.adopt(names)
        return prog

    def release(self) -> None:
        """Every external false again (the program as ground), and the program kept for the
        next KB over the same statics; this object must not be used after."""
        assign = self._ctl.assign_external
        for lit in [*self._told_free, *self._carried_now]:
            assign(lit, False)
        self._told_free, self._carried_now, self._state = {}, {}, None
        if len(self._told_info) > _TOLD_INFO_LIMIT:
            self._told_info = {}  # kept for the next KB (its atoms are the same), bounded
        self.live = False
        if self._key is None:
            return
        if self._key not in _POOL and len(_POOL) >= _POOL_KEYS:
            _POOL.clear()
        pool = _POOL.setdefault(self._key, [])
        if len(pool) < _POOL_PER_KEY:
            pool.append(self)
        self._key = None

    # -- steps ----------------------------------------------------------------------------------

    def roll(self, carried: Iterable[Carried]) -> None:
        """Stand for the next step: ``carried`` are the atoms of the current one that inertia
        reads (:meth:`carried_state`; none before step 1); the told externals go false."""
        self.stand(self.horizon + 1, carried)

    def stand(self, step: int, carried: Iterable[Carried]) -> None:
        """Stand for ``step`` on ``carried``, the atoms of the step before it that inertia reads
        (:meth:`roll`'s, for any step: a KB telling facts late on a state it kept); the told
        externals go false."""
        assign = self._ctl.assign_external
        for lit in self._told_free:
            assign(lit, False)
        self._told_free = {}
        new = {self._carried_external(c): c for c in carried}
        self._note_observed(c for c in new.values() if c[0] in (OBSERVED, OBSERVED_NOT))
        for lit in new.keys() - self._carried_now.keys():
            assign(lit, True)
        for lit in self._carried_now.keys() - new.keys():
            assign(lit, False)
        self._carried_now = new
        self.horizon = self.start = step
        self.live = True
        self._version += 1
        self._state = None

    def skip(self, step: int) -> None:
        """Stand for ``step``, later than :attr:`horizon`, on the carried atoms it stands on:
        for the caller who saw this step, told nothing, carry them on unchanged (each step
        between would then have carried them too: a step's answer reads only the step before
        and what is told at it)."""
        if not self.live or step < self.horizon or self._told_free:
            raise KBError(f"internal: the rolling program at step {self.horizon} skipped")
        self.horizon = self.start = step
        self._version += 1
        self._state = None

    def carried_in(self) -> list[Carried]:
        """The carried atoms the program stands on: those of the step before :attr:`horizon`."""
        return list(self._carried_now.values())

    def _carried_external(self, carried: Carried) -> int:
        lit = self._carry_external.get(carried)
        if lit is None:
            pred, fluent = carried
            positive = not pred.startswith("-")
            sym = clingo.Function(pred.lstrip("-"), [fluent, clingo.Number(_SLICE - 1)], positive)
            lit = self._carry_external[carried] = super().literal(sym)
        return lit

    def _ground_step(self, step: int) -> int:
        return self._slice(step)

    def _slice(self, step: int) -> int:
        if not self.live or step != self.horizon:
            raise KBError(
                f"internal: step {step} asked of the rolling program at step {self.horizon}"
            )
        return _SLICE

    def _told(self, sym: clingo.Symbol) -> _ToldInfo:
        """What the program needs of a told external at the KB's current step."""
        info = self._told_info.get(sym)
        if info is None:
            name, args = sym.name, sym.arguments
            if not self.full and _KIND_OF_TOLD[name] not in PLAIN_TOLD:
                raise KBError(f"internal: {sym} told to a plain rolling program")
            at = super().literal(clingo.Function(name, [*args[:-1], clingo.Number(_SLICE)]))
            sort = _NAMING_PARTS.get(TOLD_PART[name])
            pair = (args[0].name, args[1].name) if name == TOLD[("in", False)].external else None
            info = self._told_info[sym] = _ToldInfo(
                at, args[-1].number, sort, args[0].name, pair, _observed_of(sym)
            )
        self._slice(info.step)
        return info

    # -- the KBProgram interface, at the current step ---------------------------------------------

    def build(self, *args: object, **kwargs: object) -> None:
        raise KBError("internal: a rolling program is ground once (use a KBProgram)")

    def ground_to(self, *args: object, **kwargs: object) -> None:
        raise KBError("internal: a rolling program moves on with roll()")

    def consequences(
        self, assumptions: Sequence[int], cautious: bool
    ) -> list[clingo.Symbol] | None:
        raise KBError("internal: a rolling program holds one step, not the answer set")

    def has_external(self, sym: clingo.Symbol) -> bool:
        # every name's told externals are ground, at the one step (a plain one's: in, doors)
        if not self.live or sym.arguments[-1].number != self.horizon:
            return False
        return self.full or _KIND_OF_TOLD[sym.name] in PLAIN_TOLD

    def literal(self, sym: clingo.Symbol) -> int:
        return self._told(sym).at

    def set_told(self, sym: clingo.Symbol, value: bool | None) -> None:
        info = self._told(sym)
        self._ctl.assign_external(info.at, value)
        self._version += 1
        if value is False:
            self._told_free.pop(info.at, None)
            return
        self._told_free[info.at] = None
        if info.sort is not None:
            named = {info.name}
            self._note_names(
                named if info.sort == "object" else set(),
                named if info.sort == "class" else set(),
                {info.pair} if info.pair is not None else set(),
            )
        if info.observed is not None and info.observed not in self._observed:
            self._note_observed((info.observed,))

    def _names_grew(self) -> None:
        self._carried_cands: list[tuple[Carried, clingo.Symbol]] | None = None

    def step_symbols(self, step: int, kind: Kind) -> list[tuple[StepAtom, clingo.Symbol]]:
        return super().step_symbols(self._slice(step), kind)

    def _carried_candidates(self, step: int) -> list[tuple[Carried, clingo.Symbol]]:
        """The per-step program's, built again only when the names grow (the program's step
        never changes)."""
        self._slice(step)
        if self._carried_cands is None:
            self._carried_cands = super()._carried_candidates(step)
        return self._carried_cands

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried]:
        self._slice(step)
        return super().carried_state(step, assumptions)

    def check(
        self,
        assumptions: Sequence[int],
        read: int | None = None,
        kinds: Iterable[Kind] = KINDS,
        carry: bool = False,
    ) -> tuple[set[int] | None, set[StepAtom] | None]:
        """As the per-step program's, always keeping the carried atoms of the model (for the
        next :meth:`roll`)."""
        if not self.live:  # no step yet: the statics alone, which have an answer set
            return None, (set() if read is not None else None)
        return super().check(assumptions, read, kinds, carry=True)

    def true_step_atoms(
        self, step: int, assumptions: Sequence[int], cautious: bool, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        if not self.live and step == self.horizon:
            return set()
        self._slice(step)
        core, found = self.check(assumptions, step, kinds)
        return found if core is None else None
