"""One clingo ``Control`` over ``asp/kb.lp`` and the user rule files, and the reads of its models.

:class:`KBControl` is what the per-step program (:mod:`reasoning.kbprogram`) and the rolling
program (:mod:`reasoning.kbrolling`) both hold: it loads the encoding, grounds the parts they
ask for, looks up program literals, sets externals, and solves under assumptions, reading from
the model the ``holds`` atoms that :class:`reasoning.kbatoms.ReadAtoms` names. Steps here are
the ground program's; which KB step a ground step stands for is the holder's business.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import clingo

from asppomdp.errors import KBError
from reasoning.kbatoms import Carried, Part, ReadAtoms, Statics, StepAtom
from reasoning.signature import KINDS, Kind

ENCODING = Path(__file__).with_name("asp") / "kb.lp"

# --eq=0: equivalence preprocessing only costs time on these stratified programs. Also measured
# (benchmarks/kb.py, 30 steps), none a gain beyond noise, so left at clasp's defaults:
# --heuristic=None, --sat-prepro=0, --trans-ext=no, --no-init-moms, --lookahead=no, --backprop,
# --configuration=trendy/jumpy/tweety/handy. Control.enable_cleanup=False (KBControl._new_control)
# is a gain that grows with the program (benchmarks/kb.py's windowed and whole-history steps,
# a tell on scale.py's 60x60 floor). The search makes no choice and meets no conflict; a solve's
# cost is propagating the whole history, and a ground step's is clasp's and gringo's per-step
# work over the whole program, so what pays is fewer solves per tell (KBControl.check) and less
# Python per read (KBControl._reader).
_CLINGO_ARGS = ["--warn=none", "--eq=0"]


def _check_rule_file(path: Path) -> None:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise KBError(f"rule file {path}: cannot be read ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise KBError(f"rule file {path}: not UTF-8 text") from exc
    if "#script" in text:
        raise KBError(f"rule file {path}: #script is not allowed (encodings only)")


def no_carried_state(step: int) -> KBError:
    """The error of a carried state asked at ``step`` (a KB step) of a program without an
    answer set there."""
    return KBError(f"the KB has no answer set at step {step} to carry into a window")


class KBControl:
    """A clingo control over the KB's encoding and ``rule_files``, with the atoms its reads test
    (:attr:`atoms`) and the carried state of the last model read (for the next window or step).

    :attr:`version` counts the changes a read must not outlive (a ground call, an external set,
    a new step set): a kept carried state is used only at the version it was read at.
    """

    def __init__(self, statics: Statics, rule_files: Sequence[Path] = ()) -> None:
        self.statics = statics
        self.rule_files = tuple(rule_files)
        for path in self.rule_files:
            _check_rule_file(path)
        self.atoms = ReadAtoms(statics, has_rules=bool(self.rule_files))
        self.version = 0
        self._messages: list[str] = []
        self._literals: dict[clingo.Symbol, int] = {}
        self._cautious_mode: bool | None = None  # the solve configuration set last
        # (version, step, assumptions, the carried atoms of step) of the last model read for them
        self._kept: tuple[int, int, tuple[int, ...], list[Carried]] | None = None
        self.ctl = self._new_control()

    def renew(self) -> None:
        """A new control with nothing ground (a per-step program grounding again from scratch);
        the names read so far stay."""
        self.ctl = self._new_control()
        self._literals = {}

    def forget_reads(self) -> None:
        """Forget what the reads learnt of the told facts, as for a program told nothing."""
        self.atoms.forget()
        self._kept = None

    def invalidate(self) -> None:
        """The program now stands for another step (or none): no read before holds."""
        self.version += 1
        self._kept = None

    def _new_control(self) -> clingo.Control:
        self._messages.clear()
        self._cautious_mode = None
        messages = self._messages

        def log(code: clingo.MessageCode, message: str) -> None:
            messages.append(message.strip())

        # The logger must not hold ``self``: a bound method would make a cycle KBControl ->
        # control -> logger -> KBControl, so a dropped KB's control (megabytes of clasp and
        # gringo state) would wait for Python's cyclic GC and be freed inside whatever runs
        # when the GC happens to trigger (the benchmark's timed tell, a mission step) instead of
        # when the KB is dropped or rebuilt.
        ctl = clingo.Control(_CLINGO_ARGS, logger=log, message_limit=20)
        # No automatic cleanup before each ground: it walks the grounder's whole domain to
        # drop what the last solve fixed, and on these programs (which no solve simplifies)
        # it costs more than it saves (a step ground after a solve on a 60x60 floor of 300
        # objects and 30 rooms; see _CLINGO_ARGS). It changes no answer of the KB's own program
        # (answer sets of random tell scripts, with and without a window, identical). With rule
        # files it stays on: their cautious consequences then lost atoms (clingo 5.8:
        # -holds(in(printer1,lab),2) after printer1 was told in the office at step 2,
        # tests/bt/test_cli_kb.py).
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

    # -- grounding and externals ----------------------------------------------------------------

    def ground(self, parts: list[Part]) -> None:
        self.version += 1
        try:
            self.ctl.ground(parts)
        except RuntimeError as exc:
            files = ", ".join(str(p) for p in self.rule_files) or str(ENCODING)
            raise KBError(f"grounding failed ({files}): {self._error_text(exc)}") from exc

    def has_external(self, sym: clingo.Symbol) -> bool:
        atom = self.ctl.symbolic_atoms[sym]
        return atom is not None and atom.is_external

    def literal(self, sym: clingo.Symbol) -> int:
        """The program literal of the ground atom ``sym`` (KeyError if it is not ground)."""
        lit = self._literals.get(sym)
        if lit is None:
            atom = self.ctl.symbolic_atoms[sym]
            if atom is None:
                raise KeyError(sym)
            lit = self._literals[sym] = atom.literal
        return lit

    def set_external(self, atom: clingo.Symbol | int, value: bool | None) -> None:
        """Free (``None``: assumed true at solves) or fix an external, by symbol or literal."""
        self.version += 1
        self.ctl.assign_external(atom, value)  # None is free (TruthValue.Free would read as True)

    # -- solving --------------------------------------------------------------------------------

    def _configure(self, cautious: bool) -> None:
        if self._cautious_mode is cautious:
            return  # setting the same values again costs four C calls per solve
        conf = self.ctl.configuration.solve
        conf.enum_mode = "cautious" if cautious else "auto"  # type: ignore[union-attr]
        conf.models = "0" if cautious else "1"  # type: ignore[union-attr]
        self._cautious_mode = cautious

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
        step_symbols = self.atoms.step_symbols
        candidates = [c for kind in sorted(kinds) for c in step_symbols(step, kind)]

        def on_model(model: clingo.Model) -> None:
            contains = model.contains
            found[:] = [{key for key, sym in candidates if contains(sym)}]

        return on_model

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
        check after a tell also answers the next query about ``read``, and saves a solve (one
        costs about as much as grounding a step: clasp propagates the whole history every
        time). Do not ``read`` a program with choices (one model is not its cautious
        consequences)."""
        self._configure(cautious=False)
        cores: list[Sequence[int]] = []
        found: list[set[StepAtom]] = []
        on_model = self._reader(read, kinds, found) if read is not None else None
        kept: list[list[Carried]] = []
        if carry and on_model is not None and read is not None and not self.rule_files:
            candidates, read_model = self.atoms.carried_candidates(read), on_model

            def on_model(model: clingo.Model) -> None:
                read_model(model)
                contains = model.contains
                kept[:] = [[c for c, sym in candidates if contains(sym)]]

        result = self.ctl.solve(
            assumptions=list(assumptions), on_core=cores.append, on_model=on_model
        )
        if result.satisfiable:
            if kept and read is not None:
                self._kept = (self.version, read, tuple(assumptions), kept[0])
            return None, (found[0] if found else None)
        return (set(cores[0]) if cores else set()), None

    def true_step_atoms(
        self, step: int, assumptions: Sequence[int], cautious: bool, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        """The ``holds``/``-holds`` atoms of ``kinds`` of the answer set at ``step`` (None if
        there is none); ``cautious``: of the atoms true in every answer set."""
        found: list[set[StepAtom]] = []
        on_model = self._reader(step, kinds, found)
        self._configure(cautious)
        result = self.ctl.solve(assumptions=list(assumptions), on_model=on_model)
        return found[0] if result.satisfiable and found else None

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried] | None:
        """The atoms of ``step`` that the next step's rules look back at (inertia: ``holds``
        of ``in/2`` and ``accessible/1``, ``-holds`` of ``accessible/1`` and ``exists/2``,
        ``observed/2``, ``observed_not/2``), from one solve; None if there is no answer set.
        Only for a program with one answer set (no rule files). No solve when the last check
        read them at ``step`` under the same assumptions (``carry=True``)."""
        key = tuple(assumptions)
        kept = self._kept
        if kept is not None and kept[:3] == (self.version, step, key):
            return list(kept[3])
        candidates = self.atoms.carried_candidates(step)
        found: list[list[Carried]] = []

        def on_model(model: clingo.Model) -> None:
            contains = model.contains
            found[:] = [[c for c, sym in candidates if contains(sym)]]

        self._configure(cautious=False)
        result = self.ctl.solve(assumptions=list(assumptions), on_model=on_model)
        if not result.satisfiable or not found:
            return None
        self._kept = (self.version, step, key, list(found[0]))
        return found[0]

    def consequences(
        self, assumptions: Sequence[int], cautious: bool
    ) -> list[clingo.Symbol] | None:
        """The answer set's atoms under ``assumptions`` (None if there is none); ``cautious``:
        the atoms true in every answer set."""
        self._configure(cautious)
        last: list[clingo.Symbol] = []

        def on_model(model: clingo.Model) -> None:
            last[:] = model.symbols(atoms=True)

        result = self.ctl.solve(assumptions=list(assumptions), on_model=on_model)
        return last if result.satisfiable else None
