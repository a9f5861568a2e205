"""The ASP knowledge base (paper section 3.1, DESIGN 5): clingo, revision, conflicts, a journal.

The encoding is ``reasoning/asp/kb.lp``: sorts ``room/1``, ``object/1``, ``class/1``,
``step/1``; statics ``is/2``, ``subclass/2``; fluents ``in/2``, ``exists/2``, ``accessible/1`` in
``holds/2``; the paper's rules (1)-(4) and inertia. This module drives it multi-shot:

* statics and steps are grounded as parameterised ``#program`` parts (typed symbols, no text);
* a told fact is an external atom, made free and assumed true at every solve; retracting it
  makes it false. Telling a fact at a new step grounds that step with the fact's external
  (part ``fact_in(o,r,t)`` ...); telling one at a ground step, or retracting one, grounds
  nothing, provided the step has the external: every step has them for the rooms'
  ``accessible/1`` and for the *tellable* objects and classes (``tellable=``, say the targets;
  an object brings its own class). A fact about another name at a ground step rebuilds the
  program once (same facts) and makes the name tellable from then on. Keeping per-step
  externals to these names keeps the ground program, and so every later ground and solve call,
  small: a tellable ``-holds(exists(C,R),I)`` makes every object of C and of its subclasses
  possibly absent from R at every step, so a tellable class near the root costs much.

New steps without grounding. A KB with a window (no rule files, a floor within
``reasoning.kbrolling.ROLLING_LIMIT``) tells facts at each new step to a
:class:`~reasoning.kbrolling.RollingProgram`: one step's rules ground once, set to each new step
by setting the carried atoms of the last model and the new step's told facts as externals
(:meth:`KnowledgeBase._next_step_on_rolling`); a closed KB returns it to a pool for the next one
over the same statics. Conflicts, tells and reads at earlier steps, retractions and whole answer
sets go to a :class:`~reasoning.kbprogram.PerStepProgram` on the same state
(:meth:`KnowledgeBase._to_per_step`), so they behave as they always did. ``rolling=False`` keeps
a KB on the per-step program. Both programs hold a :class:`~reasoning.kbcontrol.KBControl` (the
clingo control and the reads of its models); neither derives from the other.

Revision. A newer observation overrides inertia by rule (4). Told facts that contradict each
other (no answer set) are a *conflict*: the unsatisfiable core of the told facts' assumptions is
shrunk to a minimal one, its fact of lowest confidence (then the oldest) is retracted, and a
:class:`Conflict` records what was kept, what was retracted and why. Solving goes on until an
answer set exists, so a mission never stops on a contradiction.

Inertia choices (DESIGN 5 leaves them open). ``in/2`` persists; a told ``-holds(in(O,R),I)``
("not here") persists until O is seen in R, a derived one follows its reason.
``accessible/1`` persists both ways. ``-holds(exists(C,R),I)`` persists until an instance of C
is placed in R, because objects are static during a mission and the priors' Beta β counts
these facts at the current step, not only at the step they were told; a positive ``exists``
persists only when it was told itself (one derived from ``in/2`` follows the object). The
contrapositives of rules (1) and (2) let a negative ``exists`` also override the inertia of
``in/2`` for objects of that class (the robot looked and the printer wasn't there). Without
user rule files the program has one answer set (inertia looks one step back, rules (1)-(3)
are stratified within a step), so the model the conflict check of a tell finds is the answer
set, and the fluents of the horizon are read from it (no second solve for the usual query
after a tell); with rule files the KB solves again for the cautious consequences (atoms true
in every answer set).
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, NamedTuple

import clingo

from asppomdp.errors import KBError
from reasoning.conflicts import Conflict, NoAnswerSetError, ToldFact, resolve
from reasoning.facts import Fluent, check_atom, constant, holds_in, parse_atom
from reasoning.hierarchy import ClassHierarchy
from reasoning.journal import Journal, JournalStart, KBJournal, utc_now
from reasoning.kbatoms import Carried, Names, Statics, StepAtom
from reasoning.kbprogram import PerStepProgram
from reasoning.kbrolling import RollingProgram, rolling_fits
from reasoning.signature import (
    FLUENTS,
    HOLDS,
    INTERNAL_PREDICATES,
    KINDS,
    PLAIN_TOLD,
    STEP,
    TELLABLE_BY,
    TOLD,
    Kind,
)

#: The most steps a KB keeps ground (:meth:`KnowledgeBase._slide_window`): a solve and a ground
#: step cost clasp and gringo work over the whole ground program, so without a window a tell at
#: step 100 costs ~9x one at step 1 (benchmarks/kb.py). ``None``: the whole history.
WINDOW = 16
#: Steps a slide keeps ground: the horizon's (read and told at by the next batch) and the new
#: one. Keeping 2 of 16 cost 3.8 ms a step at a mission's pace, keeping 8 of 16 5.3 ms
#: (benchmarks/kb.py, steps 31-130, same process).
KEEP = 2
#: Steps a jump sets the rolling program to one by one, at most, for the carried state to repeat
#: (KnowledgeBase._jump_to): inertia carries every fluent and observed atom as it was, so the
#: state of a step told nothing is the step before's, from the first on tests' scripts
JUMP_STEPS = 3


#: told atom -> its ``told_*`` external, for every KB of the process (a pure function of the
#: atom; the next mission's KB tells the same atoms; building one validates the atom again,
#: which made every solve's assumptions cost ~1 ms at 30 told facts); emptied when full
_EXTERNALS: dict[clingo.Symbol, clingo.Symbol] = {}
_EXTERNALS_LIMIT = 1 << 16

#: The program a KB uses: both hold a clingo control (reasoning.kbcontrol.KBControl) and answer
#: the same reads; only the per-step one grounds new steps and whole answer sets.
Program = PerStepProgram | RollingProgram


class _ReleasedState(NamedTuple):
    """What a rolling program returned to the pool was set on, for a per-step program."""

    step: int  # the KB's step it was set to (0: none yet)
    carried: list[Carried]  # the carried atoms of the step before
    names: Names  # what its reads tested


class Report(NamedTuple):
    """A fact to tell with its own provenance: the atom (symbol or text), who says it, how
    sure."""

    atom: clingo.Symbol | str
    source: str
    confidence: float


class KnowledgeBase:
    """The robot's KB: statics from the world, facts told at run time, answer sets per step.

    ``rooms``, ``objects`` (name -> primary class) and ``hierarchy`` give the statics;
    ``rule_files`` are extra ``.lp`` files (defaults, exceptions); ``journal_path`` an SQLite
    journal, whose not-retracted facts are told again on opening; ``steps`` the first horizon;
    ``tellable`` objects or classes facts will be told about from step 1 on (say, the targets;
    an object brings its class, for facts like ``-holds(exists(printer,lab),I)``). Other names
    become tellable when first told at a ground step (see the module docstring).
    """

    def __init__(
        self,
        rooms: Iterable[str],
        objects: Mapping[str, str],
        hierarchy: ClassHierarchy,
        *,
        rule_files: Iterable[str | Path] = (),
        journal_path: str | Path | None = None,
        steps: int = 1,
        tellable: Iterable[str] = (),
        window: int | None = WINDOW,
        rolling: bool = True,
    ) -> None:
        self._statics = Statics.build(rooms, objects, hierarchy)
        paths = tuple(Path(p) for p in rule_files)
        self._rule_files = paths
        # built first: a rule file that cannot be loaded fails before the journal is opened
        per_step = PerStepProgram(self._statics, paths) if paths else None
        # the program in use; None once a rolling one went back to the pool (close()), when
        # _released holds the state it was set on, for a per-step program to be ground on
        self._current: Program | None = per_step
        self._released: _ReleasedState | None = None
        # the per-step program a rolling one replaced: freeing a long history's control costs
        # milliseconds, which close() (or the next one replaced) pays, not the tell that left it
        self._replaced: PerStepProgram | None = None
        # carried states a jump saw: (first step, last step, the state each of them carries),
        # cut back when a fact at one of them (or before) is told or withdrawn (_jump_to)
        self._jump_states: list[tuple[int, int, tuple[Carried, ...]]] = []
        # the KB's step while facts told late are checked on the rolling program set back to
        # their step (_tell_late_on_rolling), to go on to after the check
        self._return_to: int | None = None
        if window is not None and window < 1:
            raise KBError(f"window {window!r} is not a positive number of steps")
        # user rules may look back further than one step: they get the whole history
        self._window = None if paths else window
        self._rolling = rolling and self._window is not None and rolling_fits(self._statics)
        self._plain = True  # only in- and door facts told yet (a plain rolling program holds them)
        # atom -> its reports in force, oldest first (one external per atom)
        self._active: dict[clingo.Symbol, list[ToldFact]] = {}
        self._step_of: dict[clingo.Symbol, int] = {}  # each atom of _active -> its step, in order
        self._unjournaled: list[tuple[list[ToldFact], str]] = []  # retracted, not yet journaled
        self._seq = 0
        self._conflicts: list[Conflict] = []
        self._revisions = 0
        self._model: list[clingo.Symbol] | None = None
        # step -> kind -> the arguments of the fluent literals of that kind holding there
        self._step_truth: dict[int, dict[Kind, set[tuple[str, ...]]]] = {}
        self._log = KBJournal(journal_path) if journal_path is not None else None
        names = set()
        for n in tellable:
            names.add(n)
            if n in objects:
                names.add(objects[n])
        replay = self._log.replay() if self._log is not None else []
        fluents = [self._check(r.atom) for r in replay]
        self._note_kinds(fluents)
        horizon = max([steps, *(fl.step for fl in fluents)])
        externals = [self._external(r.atom) for r in replay]
        tellable_names = self._split_tellable(names)
        if self._rolling and not replay and horizon <= 1:
            rolling_program = RollingProgram.from_pool(self._statics, 0, tellable_names)
            if horizon == 1:
                rolling_program.set_next_step(())
            self._current = rolling_program
        else:
            if per_step is None:
                per_step = self._current = PerStepProgram(self._statics, paths)
            per_step.build(horizon, tellable_names, externals)
        for r in replay:
            fact = self._add_active(r.atom, r.source, r.confidence, r.added_at)
            if self._log is not None:
                self._log.bind(fact, r.row_id)
        conflicts = self._resolve()
        self._journal_write([], conflicts)
        self._revisions = 0

    # -- construction helpers -------------------------------------------------------------------

    @classmethod
    def open(
        cls,
        journal_path: str | Path,
        rooms: Iterable[str],
        objects: Mapping[str, str],
        hierarchy: ClassHierarchy,
        **kwargs: Any,
    ) -> KnowledgeBase:
        """Reopen the KB journaled at ``journal_path``: every fact not retracted is told again."""
        return cls(rooms, objects, hierarchy, journal_path=journal_path, **kwargs)

    @classmethod
    def from_facts(
        cls,
        rooms: Iterable[str],
        objects: Mapping[str, str],
        hierarchy: ClassHierarchy,
        known_locations: Mapping[str, str] = {},
        extra_facts: Iterable[clingo.Symbol | str] = (),
        rule_files: Iterable[str | Path] = (),
        journal_path: str | Path | None = None,
        *,
        step: int = 1,
        tellable: Iterable[str] = (),
        window: int | None = WINDOW,
        rolling: bool = True,
    ) -> KnowledgeBase:
        """A KB that knows ``known_locations`` (object -> room, source ``initial``) at ``step``
        plus ``extra_facts`` (source ``scenario``; text is parsed with :func:`parse_atom`).

        With a journal, what it holds is told first; facts already in force there are not told
        again. ``revisions`` starts at 0 after these initial facts.
        """
        initial = [holds_in(o, r, step) for o, r in known_locations.items()]
        extra = [parse_atom(f) if isinstance(f, str) else f for f in extra_facts]
        kb = cls(
            rooms,
            objects,
            hierarchy,
            rule_files=rule_files,
            journal_path=journal_path,
            steps=0,  # so the initial facts come with their steps (no told-fact externals)
            tellable=tellable,
            window=window,
            rolling=rolling,
        )
        items = [(a, "initial", 1.0) for a in initial] + [(a, "scenario", 1.0) for a in extra]
        kb._tell([Report(a, src, c) for a, src, c in items if a not in kb._active])
        kb.advance(step)
        kb._revisions = 0
        return kb

    # -- telling and retracting -----------------------------------------------------------------

    def tell(
        self,
        *facts: clingo.Symbol | str | Report,
        source: str = "sensor",
        confidence: float = 1.0,
    ) -> list[Conflict]:
        """Tell facts in one transaction (one grounding, one solve), e.g.
        ``kb.tell(holds_in("printer1", "office", 2))``; returns the conflicts they caused
        (already resolved). A fact is an atom (symbol or text), told with ``source`` and
        ``confidence``, or a :class:`Report` with its own: what a robot learns from one action.
        Telling a fact already in force adds a report of it (its provenance, and its strength
        in later conflicts) but changes no answer set."""
        return self._tell(
            [f if isinstance(f, Report) else Report(f, source, confidence) for f in facts]
        )

    def _tell(self, items: Sequence[Report]) -> list[Conflict]:
        for _, source, confidence in items:
            if not isinstance(source, str) or not source:
                raise KBError(f"fact source {source!r} is not a non-empty string")
            if isinstance(confidence, bool) or not 0.0 <= float(confidence) <= 1.0:
                raise KBError(f"fact confidence {confidence!r} is not in [0, 1]")
        symbols = [parse_atom(a) if isinstance(a, str) else a for a, _, _ in items]
        fluents = [self._check(s) for s in symbols]
        new = [fl for sym, fl in zip(symbols, fluents) if sym not in self._active]
        self._note_kinds(new)
        if new:
            self._ground_for(new)
        now = utc_now()
        added = [
            self._add_active(sym, source, float(confidence), now)
            for sym, (_, source, confidence) in zip(symbols, items)
        ]
        try:
            conflicts = self._resolve() if new else []
        finally:
            horizon, self._return_to = self._return_to, None
        if horizon is not None:  # facts told late, on the rolling program: on to the KB's step
            self.advance(horizon)
        self._journal_write(added, conflicts)
        if new:
            self._revisions += 1
        return conflicts

    def retract(self, atom: clingo.Symbol | str, *, reason: str = "retracted") -> bool:
        """Withdraw a told fact (its external becomes false; nothing is re-ground).

        Returns False when the fact was not told (or was already retracted).
        """
        sym = parse_atom(atom) if isinstance(atom, str) else atom
        fl = self._check(sym)
        if sym not in self._active:
            return False
        program = self._to_per_step()
        if fl.step < program.start:
            # the fact's step is before the window: ground the history again
            program = self._ground_whole_history()
        reports = self._active.pop(sym)
        self._forget_jump_states_from(self._step_of.pop(sym))
        program.set_told(self._external(sym), False)
        self._changed()
        if self._log is not None:
            self._log.retract(reports, reason)
        self._revisions += 1
        return True

    # -- reading --------------------------------------------------------------------------------

    @property
    def current_step(self) -> int:
        """The last ground step (the horizon of :meth:`answer_set` by default)."""
        return self._program.horizon

    @property
    def facts(self) -> tuple[ToldFact, ...]:
        """The told facts (reports) in force, oldest first."""
        return tuple(sorted((f for fs in self._active.values() for f in fs), key=lambda f: f.seq))

    @property
    def conflicts(self) -> tuple[Conflict, ...]:
        """The conflicts resolved since this KB was built or opened."""
        return tuple(self._conflicts)

    @property
    def revisions(self) -> int:
        """Tell and retract calls that changed the KB since it was built (initial facts and the
        journal's replay not counted)."""
        return self._revisions

    @property
    def journal(self) -> Journal | None:
        return self._log.journal if self._log is not None else None

    @property
    def journal_start(self) -> JournalStart | None:
        """Where the journal stood when this KB opened it (None without a journal)."""
        return self._log.start if self._log is not None else None

    def advance(self, step: int) -> None:
        """Ground steps up to ``step`` (inertia carries every fluent forward)."""
        if step <= self._program.horizon:
            return  # nothing is ground: what was read still holds
        rolling = self._next_step_on_rolling()
        if rolling is not None:  # the next step on the rolling program, and on from there
            if step > rolling.horizon and not self._jump_to(rolling, step):
                self._to_per_step(up_to=step)  # a state still changing: in one go
            self._changed()
            return
        program = self._to_per_step()  # a KB that uses no rolling program
        self._slide_window(program, step)
        program.ground_to(step)
        self._changed()

    def symbols(self, step: int | None = None) -> list[clingo.Symbol]:
        """The answer set up to ``step`` (default :attr:`current_step`) as clingo symbols, sorted;
        internal atoms left out, atoms of user rule files included."""
        if step is not None:
            if step > self.current_step:
                self.advance(step)
        program = self._ground_whole_history()
        if self._model is None:
            model = program.consequences(self._assumptions(), self._cautious)
            if model is None:  # _resolve keeps the told facts satisfiable
                raise KBError("the KB has no answer set")
            self._model = sorted(s for s in model if s.name not in INTERNAL_PREDICATES)
        if step is None or step >= self.current_step:
            return list(self._model)
        return [s for s in self._model if _step_of(s, default=step) <= step]

    @property
    def rule_files(self) -> tuple[Path, ...]:
        """The user rule files loaded with the encoding."""
        return self._rule_files

    def told_external(self, atom: clingo.Symbol) -> clingo.Symbol:
        """The ``told_*`` external a told ``[-]holds(F, I)`` atom enters the program as."""
        return self._external(atom)

    def model(self) -> list[clingo.Symbol]:
        """The whole answer set, internal atoms included (the told externals, inertia's
        ``observed`` atoms); with rule files, the atoms true in every answer set. What
        :mod:`reasoning.explain` evaluates rule bodies against."""
        program = self._ground_whole_history()
        model = program.consequences(self._assumptions(), self._cautious)
        if model is None:  # _resolve keeps the told facts satisfiable
            raise KBError("the KB has no answer set")
        return sorted(model)

    def fluents_without(
        self, removed: Iterable[clingo.Symbol], step: int, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        """What of ``kinds`` holds at ``step`` with the told atoms ``removed`` assumed false
        (clingo assumptions on the program: nothing is retracted or journaled, and the KB reads
        as before afterwards); None if that leaves no answer set."""
        if step > self.current_step:
            self.advance(step)
        program = self._ground_whole_history()
        gone = set(removed)
        keep = [sym for sym in self._told_in_program() if sym not in gone]
        return program.true_step_atoms(step, self._assumptions(keep), self._cautious, kinds)

    def answer_set(self, step: int | None = None) -> frozenset[str]:
        """:meth:`symbols` as strings in clingo's syntax."""
        return frozenset(str(s) for s in self.symbols(step))

    def holds(self, atom: clingo.Symbol | str) -> bool | None:
        """True if ``atom`` is in the answer set, False if its complement is, None if unknown."""
        sym = parse_atom(atom) if isinstance(atom, str) else atom
        fl = check_atom(sym)
        atoms = set(self.symbols(max(fl.step, self.current_step)))
        if sym in atoms:
            return True
        if clingo.Function(sym.name, sym.arguments, not sym.positive) in atoms:
            return False
        return None

    @property
    def _cautious(self) -> bool:
        # The KB's own program has one answer set whenever it has one (inertia looks one step
        # back and rules (1)-(3) are stratified within a step); user rules may add choices.
        return bool(self._rule_files)

    def _fluents_at(self, step: int | None, name: str, positive: bool) -> list[tuple[str, ...]]:
        at = self.current_step if step is None else step
        if at > self.current_step:
            self.advance(at)
        elif at < self._program.start:
            self._ground_whole_history()
        kind = (name, positive)
        truth = self._step_truth.setdefault(at, {})
        if kind not in truth:
            # a kind not read with the last tell: read every missing kind in one solve
            kinds = KINDS - truth.keys()
            found = self._program.true_step_atoms(at, self._assumptions(), self._cautious, kinds)
            if found is None:  # _resolve keeps the told facts satisfiable
                raise KBError("the KB has no answer set")
            truth.update(_by_kind(found, kinds))
        return sorted(truth[kind])

    def known_locations(self, step: int | None = None) -> dict[str, str]:
        """Object -> room for every ``holds(in(O,R),step)`` (the priors' known objects)."""
        return {o: r for o, r in self._fluents_at(step, "in", True)}

    def known_absent(self, step: int | None = None) -> set[tuple[str, str]]:
        """``(class, room)`` for every ``-holds(exists(C,R),step)`` (the priors' Beta β)."""
        return {(c, r) for c, r in self._fluents_at(step, "exists", False)}

    def known_present(self, step: int | None = None) -> set[tuple[str, str]]:
        """``(class, room)`` for every ``holds(exists(C,R),step)``."""
        return {(c, r) for c, r in self._fluents_at(step, "exists", True)}

    def accessible_rooms(self, step: int | None = None) -> set[str]:
        return {r for (r,) in self._fluents_at(step, "accessible", True)}

    def inaccessible_rooms(self, step: int | None = None) -> set[str]:
        return {r for (r,) in self._fluents_at(step, "accessible", False)}

    def close(self) -> None:
        """Close the journal, and return a rolling program to the pool for the next KB (a later
        use of this KB grounds a per-step program again, on the same state)."""
        if self._log is not None:
            self._log.close()
        self._replaced = None
        self._release_rolling()

    @property
    def _program(self) -> Program:
        """The program in use; after a rolling one went back to the pool, a per-step one ground
        on the state it left."""
        program = self._current
        if program is None:
            program = self._per_step_on_released()
        return program

    # -- internals ------------------------------------------------------------------------------

    def _check(self, atom: clingo.Symbol) -> Fluent:
        fl = check_atom(atom)
        for kind, name in zip(FLUENTS[fl.name], fl.args):
            if name not in getattr(self._statics, kind + "_names"):
                raise KBError(f"told fact {atom}: unknown {kind} {name!r}")
        return fl

    @staticmethod
    def _tellable_names(fl: Fluent) -> set[str]:
        return {fl.args[0]} if fl.name in TELLABLE_BY else set()

    def _split_tellable(self, names: Iterable[str]) -> tuple[set[str], set[str]]:
        objects, classes = set(), set()
        for n in names:
            if n in self._statics.object_names:
                objects.add(n)
            elif n in self._statics.class_names:
                classes.add(n)
            else:
                raise KBError(f"tellable name {n!r} is neither an object nor a class of the KB")
        return objects, classes

    @staticmethod
    def _external(atom: clingo.Symbol) -> clingo.Symbol:
        ext = _EXTERNALS.get(atom)
        if ext is None:
            fl = check_atom(atom)
            args = [constant(a) for a in fl.args]
            name = TOLD[(fl.name, fl.negated)].external
            ext = clingo.Function(name, [*args, clingo.Number(fl.step)])
            if len(_EXTERNALS) >= _EXTERNALS_LIMIT:
                _EXTERNALS.clear()
            _EXTERNALS[atom] = ext
        return ext

    def _ground_for(self, fluents: Sequence[Fluent]) -> None:
        """Ground what telling ``fluents`` needs. Facts at new steps come with their steps (their
        externals alone); a fact at a ground step needs its external there already (a tellable
        name), else the program is rebuilt with every fact, and its name made tellable."""
        program = self._program
        steps = {fl.step for fl in fluents}
        if (
            isinstance(program, RollingProgram)
            and program.has_step
            and steps == {program.horizon}
            and all(program.has_external(self._external(fl.symbol)) for fl in fluents)
        ):
            self._changed()  # its step has the externals
            return
        if steps == {program.horizon + 1} and self._next_step_on_rolling() is not None:
            self._changed()
            return
        externals = [self._external(fl.symbol) for fl in fluents]
        horizon = max(fl.step for fl in fluents)
        first = min(fl.step for fl in fluents)
        carried = self._jump_state_before(first) if first < self._program.start else None
        if carried is not None:  # facts before the program's steps, on a state a jump saw
            at = self._program.horizon
            if first == horizon and self._rolling and self._nothing_told_between(first, at):
                self._tell_late_on_rolling(first, carried, at)
            else:
                self._window_from(first, carried, horizon, fluents, externals)
            return
        program = self._to_per_step()
        late = [
            fl
            for fl, ext in zip(fluents, externals)
            if fl.step <= program.horizon and not program.has_external(ext)
        ]
        if late:
            objects, classes = self._split_tellable(
                n for fl in late for n in self._tellable_names(fl)
            )
            self._rebuild(
                program,
                max(horizon, program.horizon),
                (program.tellable_objects | objects, program.tellable_classes | classes),
                extra=externals,
            )
        else:
            self._slide_window(program, horizon, keep_from=min(fl.step for fl in fluents))
            program.ground_to(horizon, facts=externals)
        self._changed()

    def _nothing_told_between(self, first: int, last: int) -> bool:
        """Whether no fact is told at steps after ``first`` up to ``last``."""
        return all(not first < step <= last for step in self._step_of.values())

    def _tell_late_on_rolling(self, step: int, carried: Sequence[Carried], horizon: int) -> None:
        """Facts of ``step``, before the KB's ``horizon`` with nothing told after it, on the
        state of ``step - 1`` a jump saw: the rolling program is set back to ``step`` on it with
        that step's facts told, and once they are checked (:meth:`_tell`) goes on to
        ``horizon`` as a jump does: the steps between are told nothing. No step is ground."""
        program = self._rolling_of_kind(step - 1)
        program.set_step(step, carried)
        for sym in self._told_from(step):
            program.set_told(self._external(sym), None)
        self._return_to = horizon
        self._changed()

    def _window_from(
        self,
        start: int,
        carried: Sequence[Carried],
        horizon: int,
        fluents: Sequence[Fluent],
        externals: Sequence[clingo.Symbol],
    ) -> None:
        """A per-step program from ``start`` on ``carried`` (the state of ``start - 1``), ground
        to ``horizon`` (or the KB's step) with the externals of ``fluents``, about to be told:
        for facts before the program's first step on a state a jump saw, in place of the
        whole history."""
        program = self._program
        at, names = program.horizon, program.names()
        if isinstance(program, RollingProgram):  # a per-step one in its place, on `carried`
            self._release_rolling()
            self._released = None
            program = self._new_per_step(names)
        objects, classes = self._split_tellable(
            n for fl in fluents for n in self._tellable_names(fl)
        )
        tellable = (names.tellable_objects | objects, names.tellable_classes | classes)
        self._rebuild(
            program, max(horizon, at), tellable, start=start, carried=carried, extra=externals
        )  # fmt: skip

    def _add_active(
        self, sym: clingo.Symbol, source: str, confidence: float, added_at: str
    ) -> ToldFact:
        self._seq += 1
        fact = ToldFact(sym, source, confidence, self._seq, added_at)
        if sym not in self._active:
            self._active[sym] = []
            self._step_of[sym] = step = check_atom(sym).step
            self._forget_jump_states_from(step)
            self._program.set_told(self._external(sym), None)
            self._changed()
        self._active[sym].append(fact)
        return fact

    def _changed(self) -> None:
        self._model = None
        self._step_truth = {}

    def _assumptions(self, only: Iterable[Hashable] | None = None) -> list[int]:
        """Literals assuming the told atoms (``only`` those, the other told ones false)."""
        literal, external = self._program.literal, self._external
        window = self._told_in_program()
        if only is None:  # every told atom
            return [literal(external(sym)) for sym in window]
        keep = set(only)
        return [literal(external(sym)) * (1 if sym in keep else -1) for sym in window]

    def _told_in_program(self) -> list[clingo.Symbol]:
        """The told atoms of the ground steps (those before a window are carried state)."""
        return self._told_from(self._program.start)

    def _told_from(self, start: int) -> list[clingo.Symbol]:
        """The told atoms of steps ``start`` and later."""
        if start == 1:
            return list(self._active)
        return [sym for sym, step in self._step_of.items() if step >= start]

    # -- the program in use: windows, the rolling program, jumps --------------------------------

    def _slide_window(
        self, program: PerStepProgram, horizon: int, keep_from: int | None = None
    ) -> None:
        """Before grounding new steps up to ``horizon``: when the ground steps would span more
        than the window, ground ``program`` again from the newest steps (the current horizon and
        the new ones: :data:`KEEP`; not after ``keep_from``, the first step of facts being
        told), carrying what the step before them left; only when that drops half a window or
        more. A tell, retraction or read before the window grounds the whole history again
        (:meth:`_ground_whole_history`)."""
        window = self._window
        if window is None or horizon <= program.horizon:
            return
        if horizon - program.start + 1 <= window:
            return
        start = min(horizon - min(KEEP, window) + 1, program.horizon + 1)
        if keep_from is not None:
            start = min(start, keep_from)
        if start <= program.start or start - program.start < window // 2:
            return  # not worth a new program (a jump over steps from a short history)
        carried = program.carried_state(start - 1, self._assumptions())
        tellable = (program.tellable_objects, program.tellable_classes)
        self._rebuild(program, program.horizon, tellable, start=start, carried=carried)

    def _ground_whole_history(self) -> PerStepProgram:
        """The per-step program over the whole history (steps 1.. with every told fact), ground
        again if its window starts later: for reads, tells and retractions before the window."""
        program = self._to_per_step()
        if program.start > 1:
            tellable = (program.tellable_objects, program.tellable_classes)
            self._rebuild(program, program.horizon, tellable)
        return program

    def _next_step_on_rolling(self) -> RollingProgram | None:
        """Set a rolling program to the KB's next step, if this KB may use one: the rolling
        program in use, or one taken from the pool and set on the state the per-step program
        leaves at its horizon. None if it may not (a per-step program grounds the step)."""
        if not self._rolling:
            return None
        program = self._program
        at = program.horizon
        has_step = program.has_step if isinstance(program, RollingProgram) else at >= 1
        carried = program.carried_state(at, self._assumptions()) if has_step else []
        rolling = self._rolling_of_kind(at)
        rolling.set_next_step(carried)
        return rolling

    def _rolling_of_kind(self, at: int) -> RollingProgram:
        """The KB's program as a rolling one of the KB's kind (plain or full) for a KB at step
        ``at``: the one in use, or one from the pool in its place (a plain one returned to the
        pool, for a KB told more than locations and doors; a per-step one kept in
        :attr:`_replaced` until close)."""
        program = self._program
        full = not self._plain
        if isinstance(program, RollingProgram) and program.full == full:
            return program
        tellable = (program.tellable_objects, program.tellable_classes)
        rolling = RollingProgram.from_pool(self._statics, at, tellable, program.names(), full)
        if isinstance(program, RollingProgram):
            program.return_to_pool()
        else:
            self._replaced = program
        self._current = rolling
        return rolling

    def _jump_to(self, program: RollingProgram, step: int) -> bool:
        """Go on to ``step``, past the next one, on the rolling ``program``, nothing told between:
        set it to one step after another while the carried state changes; once a step carries
        what the one before it did, every later one would too (a step reads only the step
        before and what is told at it), and the program is set to ``step`` on that state. The
        states seen are kept (:attr:`_jump_states`) for facts told late. False if it still
        changed after :data:`JUMP_STEPS` steps (the program is set that far)."""
        if not program.has_step:
            return False
        at = program.horizon
        state = program.carried_state(at, self._assumptions())
        for _ in range(JUMP_STEPS):
            program.set_next_step(state)
            at += 1
            after = state if at == step else program.carried_state(at, self._assumptions())
            if set(after) == set(state):
                program.keep_state_to(step)
                self._jump_states.append((at - 1, step - 1, tuple(state)))
                return True
            self._jump_states.append((at - 1, at - 1, tuple(state)))
            state = after
        return False

    def _jump_state_before(self, step: int) -> tuple[Carried, ...] | None:
        """The carried state of ``step - 1`` (what a window from ``step`` is ground on) if a
        jump saw it, with the facts told since (:meth:`_jump_to`); None if not known."""
        return next((c for a, b, c in self._jump_states if a <= step - 1 <= b), None)

    def _forget_jump_states_from(self, step: int) -> None:
        """A fact told or withdrawn at ``step``: the carried states of ``step`` and later that
        :meth:`_jump_to` kept no longer hold."""
        if self._jump_states:  # empty for a mission's KB, which never jumps
            kept = self._jump_states
            self._jump_states = [(a, min(b, step - 1), c) for a, b, c in kept if a < step]

    def _note_kinds(self, fluents: Iterable[Fluent]) -> None:
        if self._plain and any((fl.name, fl.negated) not in PLAIN_TOLD for fl in fluents):
            self._plain = False

    def _to_per_step(self, up_to: int | None = None) -> PerStepProgram:
        """The per-step program in use. A rolling one in use goes back to the pool for a
        per-step one on the same state: a window from the current step (to ``up_to``, if
        later), carrying what the rolling program was set on."""
        program = self._current
        if isinstance(program, PerStepProgram):
            return program
        self._release_rolling()
        return self._per_step_on_released(up_to)

    def _release_rolling(self) -> bool:
        """Return a rolling program in use to the pool, keeping the state it was set on in
        :attr:`_released` (for :meth:`_per_step_on_released`); False if none is in use."""
        program = self._current
        if not isinstance(program, RollingProgram):
            return False
        carried = program.carried_into_horizon() if program.has_step else []
        self._released = _ReleasedState(program.horizon, carried, program.names())
        self._current = None
        program.return_to_pool()
        return True

    def _per_step_on_released(self, up_to: int | None = None) -> PerStepProgram:
        """A per-step program in use, ground on the state a rolling program returned to the pool
        was set on (:meth:`_to_per_step`, :meth:`close`): a window from its step, up to
        ``up_to`` (default its step)."""
        if self._released is None:
            raise KBError("internal: the KB has no program")
        at, carried, names = self._released
        self._released = None
        program = self._new_per_step(names)
        tellable = (names.tellable_objects, names.tellable_classes)
        horizon = max(at, up_to or 0)
        if at == 0:  # not set to a step yet: nothing to carry
            self._rebuild(program, horizon, tellable)
        else:
            self._rebuild(program, horizon, tellable, start=at, carried=carried)
        return program

    def _new_per_step(self, names: Names) -> PerStepProgram:
        """A new per-step program in use, testing what ``names`` name (not yet ground)."""
        program = PerStepProgram(self._statics)
        program.add_names(names)
        self._current = program
        return program

    def _rebuild(
        self,
        program: PerStepProgram,
        horizon: int,
        tellable: tuple[Iterable[str], Iterable[str]],
        *,
        start: int = 1,
        carried: Iterable[Carried] = (),
        extra: Sequence[clingo.Symbol] = (),
    ) -> None:
        """Ground ``program`` again over steps ``start``..``horizon`` with the externals of the
        told facts of those steps (and ``extra`` ones, about to be told), each told one free
        again."""
        kept = self._told_from(start)
        facts = [*map(self._external, kept), *extra]
        program.build(horizon, tellable, facts, start=start, carried=carried)
        for sym in kept:
            program.set_told(self._external(sym), None)
        self._changed()

    def _resolve(self) -> list[Conflict]:
        """Retract told facts until the KB has an answer set (the policy:
        :func:`reasoning.conflicts.resolve`); one :class:`Conflict` each."""
        program = self._program
        if isinstance(program, RollingProgram):
            core, found = program.check(self._assumptions(), program.horizon, READ_TOGETHER)
            if core is None:
                if found is not None:
                    self._step_truth[program.horizon] = _by_kind(found, READ_TOGETHER)
                return []
        # a conflict on the rolling program is resolved on the per-step program, as always
        per_step = self._to_per_step()
        # Without rule files the model of the satisfiable check is the answer set: read the
        # horizon's fluents from it (the step queries usually ask about) instead of solving again.
        read = None if self._cautious else self.current_step
        window = self._told_in_program()
        truth: list[set[StepAtom] | None] = [None]

        def core_atoms(core: set[int] | None) -> set[clingo.Symbol] | None:
            if core is None:
                return None
            return {sym for sym in window if per_step.literal(self._external(sym)) in core}

        def check(atoms: Sequence[Hashable]) -> set[clingo.Symbol] | None:
            for sym in set(window) - set(atoms):  # lost a conflict: its external is false now
                per_step.set_told(self._external(sym), False)
            core, truth[0] = per_step.check(
                self._assumptions(atoms), read, READ_TOGETHER, carry=self._rolling
            )
            return core_atoms(core)

        def shrink(atoms: Sequence[Hashable]) -> set[clingo.Symbol] | None:
            return core_atoms(per_step.core(self._assumptions(atoms)))

        try:
            conflicts = resolve({sym: self._active[sym] for sym in window}, check, shrink)
        except NoAnswerSetError:
            raise KBError(
                "the KB has no answer set even without told facts: check the rule files "
                + ", ".join(str(p) for p in per_step.rule_files)
            ) from None
        for c in conflicts:
            self._unjournaled.append((self._active.pop(c.retracted.atom), c.reason))
            self._forget_jump_states_from(self._step_of.pop(c.retracted.atom))
        self._conflicts.extend(conflicts)
        if conflicts:
            self._changed()
        if read is not None and truth[0] is not None:
            self._step_truth[read] = _by_kind(truth[0], READ_TOGETHER)
        return conflicts

    def _journal_write(self, added: list[ToldFact], conflicts: list[Conflict]) -> None:
        """Journal one change: the new reports, the conflicts' retractions and records."""
        lost, self._unjournaled = self._unjournaled, []
        if self._log is not None:
            self._log.record(added, lost, conflicts)


#: The kinds of fluent literal a prior and a mission read at every step (known locations, known
#: absences, closed rooms), read from the model of a tell's conflict check; the other kinds are
#: read when first asked for, in one more solve.
READ_TOGETHER: frozenset[Kind] = frozenset({("in", True), ("exists", False), ("accessible", False)})


def _by_kind(found: set[StepAtom], kinds: Iterable[Kind]) -> dict[Kind, set[tuple[str, ...]]]:
    out: dict[Kind, set[tuple[str, ...]]] = {k: set() for k in kinds}
    for name, args, pos in found:
        out[(name, pos)].add(args)
    return out


def _step_of(s: clingo.Symbol, default: int) -> int:
    """The step of a KB atom (``holds``/``-holds``/``step``); ``default`` for statics and user
    atoms."""
    if s.name == HOLDS and len(s.arguments) == 2:
        i = s.arguments[1]
    elif s.name == STEP and len(s.arguments) == 1:
        i = s.arguments[0]
    else:
        return default
    return i.number if i.type == clingo.SymbolType.Number else default
