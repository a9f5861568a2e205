"""The clingo side of the KB: one ``Control`` over ``asp/kb.lp`` and the user rule files.

:class:`KBProgram` grounds the encoding's parts with typed symbols (statics once, one
``step(t)`` part per new step), flips told-fact externals and solves under assumptions; it knows
nothing of provenance or conflicts policy (that is :mod:`reasoning.kb`).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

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
    OBSERVED_NOT,
    STATIC_PARTS,
    STEP,
    TELLABLE_BY,
    TELLABLE_PARTS,
    TOLD,
    TOLD_PART,
    Kind,
)

__all__ = ["ENCODING", "INTERNAL_PREDICATES", "KINDS", "KBProgram", "Kind", "Statics", "StepAtom"]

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
_HOLDS_MADE = _Made(50_000)  # ~16 MB full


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
        # names of objects and classes with told-fact externals (tellable, or told)
        self._named_objects: set[str] = set()
        self._named_classes: set[str] = set()
        self.tellable_objects: frozenset[str] = frozenset()
        self.tellable_classes: frozenset[str] = frozenset()
        self._messages: list[str] = []
        self._literals: dict[clingo.Symbol, int] = {}
        self._step_symbols: dict[tuple[int, Kind], list[tuple[StepAtom, clingo.Symbol]]] = {}
        self._cautious_mode: bool | None = None  # the solve configuration set last
        # the fluents each read tests, by kind (_fluents_of); None: to be built again
        self._static_fluents: dict[str, dict[Kind, list[tuple[StepAtom, clingo.Symbol]]]] = {}
        self._in_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._absent_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._told_in_fluents: dict[Kind, list[tuple[StepAtom, clingo.Symbol]]] | None = None
        self._told_in: set[tuple[str, str]] = set()  # (object, room) of every told in-fact
        self._ctl = self._new_control()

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
        parts += [(CARRY_PARTS[pred], [fluent, at]) for pred, fluent in carried]
        self._ground_parts(parts, horizon, objects, classes)

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried]:
        """The atoms of ``step`` that the next step's rules look back at (inertia: ``holds``
        of ``in/2`` and ``accessible/1``, ``-holds`` of ``accessible/1`` and ``exists/2``,
        ``observed/2``, ``observed_not/2``), from one solve: what a window starting at
        ``step + 1`` carries. Only for a program with one answer set (no rule files)."""
        number, F = clingo.Number(step), clingo.Function
        candidates: list[tuple[Carried, clingo.Symbol]] = []
        for pred, kind in CARRIED_KINDS:
            if pred in (HOLDS, "-" + HOLDS):  # the step's holds atoms, as every read builds them
                candidates += [((pred, sym.arguments[0]), sym) for _, sym in
                               self.step_symbols(step, kind)]  # fmt: skip
                continue
            # observed_not(in(O,R)) comes from told "not here" facts: the wide in/2 list
            source = self._fluents_of((kind[0], False) if pred == OBSERVED_NOT else kind)
            candidates += [((pred, fl), F(pred, [fl, number])) for _, fl in source]
        found: list[list[Carried]] = []

        def on_model(model: clingo.Model) -> None:
            contains = model.contains
            found[:] = [[c for c, sym in candidates if contains(sym)]]

        self._configure(cautious=False)
        result = self._ctl.solve(assumptions=list(assumptions), on_model=on_model)
        if not result.satisfiable or not found:
            raise KBError(f"the KB has no answer set at step {step} to carry into a window")
        return found[0]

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
        named_objects, named_classes = named["object"], named["class"]
        if not (named_objects <= self._named_objects and named_classes <= self._named_classes):
            self._in_fluents = self._absent_fluents = None  # more can hold now: read them too
            self._forget_steps(("in", False), ("in", True), ("exists", False))
            self._named_objects |= named_objects
            self._named_classes |= named_classes
        if not (told_in <= self._told_in and objects <= self.tellable_objects):
            self._told_in_fluents = None
            self._forget_steps(("in", True))
            self._told_in |= told_in
        self.tellable_objects |= objects
        self.tellable_classes |= classes
        self.horizon = horizon

    def _forget_steps(self, *kinds: Kind) -> None:
        """Drop the step symbols built for ``kinds`` (their fluents changed)."""
        self._step_symbols = {k: v for k, v in self._step_symbols.items() if k[1] not in kinds}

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
        self._ctl.assign_external(sym, value)  # None is free (TruthValue.Free would read as True)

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
            F, number, pos = clingo.Function, clingo.Number(step), kind[1]
            made = _HOLDS_MADE
            cached = []
            for key, fl in self._fluents_of(kind):
                # keyed by the atom's names (the key holds the polarity), not by the fluent's
                # symbol: hashing a clingo symbol is a call into the library
                sym = made.get((key, step))
                if sym is None:
                    sym = made.put((key, step), F(HOLDS, [fl, number], pos))
                cached.append((key, sym))
            self._step_symbols[(step, kind)] = cached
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
        self, assumptions: Sequence[int], read: int | None = None, kinds: Iterable[Kind] = KINDS
    ) -> tuple[set[int] | None, set[StepAtom] | None]:
        """Solve for one model: (None, what of ``kinds`` holds at step ``read`` in it) if there
        is an answer set under ``assumptions`` (None for the second item without ``read``),
        else (an unsat core, None).

        For a program with one answer set that model is the answer set, so the KB's conflict
        check after a tell also answers the next query about ``read``, and saves a solve: at
        30 steps one costs ~2 ms, about as much as grounding a step, because clasp propagates
        the whole history every time. Do not ``read`` a program with choices (one model is
        not its cautious consequences)."""
        self._configure(cautious=False)
        cores: list[Sequence[int]] = []
        found: list[set[StepAtom]] = []
        on_model = self._reader(read, kinds, found) if read is not None else None
        result = self._ctl.solve(
            assumptions=list(assumptions), on_core=cores.append, on_model=on_model
        )
        if result.satisfiable:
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
