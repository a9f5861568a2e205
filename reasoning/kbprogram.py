"""The clingo side of the KB: one ``Control`` over ``asp/kb.lp`` and the user rule files.

:class:`KBProgram` grounds the encoding's parts with typed symbols (statics once, one
``step(t)`` part per new step), flips told-fact externals and solves under assumptions; it knows
nothing of provenance or conflicts policy (that is :mod:`reasoning.kb`).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

import clingo

from asppomdp.errors import KBError
from reasoning.facts import constant
from reasoning.hierarchy import ClassHierarchy

ENCODING = Path(__file__).with_name("asp") / "kb.lp"

#: Predicates of kb.lp that are machinery, not beliefs: left out of the KB's answer sets.
INTERNAL_PREDICATES = frozenset(
    {
        "told_in",
        "told_not_in",
        "told_exists",
        "told_not_exists",
        "told_accessible",
        "told_not_accessible",
        "observed",
        "tellable_object",
        "tellable_class",
    }
)

# --eq=0: equivalence preprocessing only costs time on these stratified programs.
_CLINGO_ARGS = ["--warn=none", "--eq=0"]

Part = tuple[str, Sequence[clingo.Symbol]]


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
    def room_names(self) -> frozenset[str]:
        return frozenset(self.rooms)

    @cached_property
    def object_names(self) -> frozenset[str]:
        return frozenset(o for o, _ in self.objects)

    @cached_property
    def class_names(self) -> frozenset[str]:
        return frozenset(self.classes)

    def parts(self) -> list[Part]:
        F = clingo.Function
        out: list[Part] = [("room", [F(r)]) for r in self.rooms]
        out += [("class", [F(c)]) for c in self.classes]
        out += [("object", [F(o), F(c)]) for o, c in self.objects]
        out += [("subclass", [F(a), F(b)]) for a, b in self.subclasses]
        return out


def _check_rule_file(path: Path) -> None:
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise KBError(f"rule file {path}: cannot be read ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise KBError(f"rule file {path}: not UTF-8 text") from exc
    if "#script" in text:
        raise KBError(f"rule file {path}: #script is not allowed (encodings only)")


class KBProgram:
    """A grounded KB program up to :attr:`horizon`, with its told-fact externals."""

    def __init__(self, statics: Statics, rule_files: Sequence[Path] = ()) -> None:
        self.statics = statics
        self.rule_files = tuple(rule_files)
        for path in self.rule_files:
            _check_rule_file(path)
        self.horizon = 0
        self.tellable_objects: frozenset[str] = frozenset()
        self.tellable_classes: frozenset[str] = frozenset()
        self._messages: list[str] = []
        self._literals: dict[clingo.Symbol, int] = {}
        self._ctl = self._new_control()

    def _new_control(self) -> clingo.Control:
        self._messages = []
        ctl = clingo.Control(_CLINGO_ARGS, logger=self._log, message_limit=20)
        ctl.load(str(ENCODING))
        for path in self.rule_files:
            try:
                ctl.load(str(path))
            except RuntimeError as exc:
                raise KBError(f"rule file {path}: {self._error_text(exc)}") from exc
        return ctl

    def _log(self, code: clingo.MessageCode, message: str) -> None:
        self._messages.append(message.strip())

    def _error_text(self, exc: Exception) -> str:
        text = "; ".join(m for m in self._messages if m) or str(exc)
        self._messages = []
        return text

    def _ground(self, parts: list[Part]) -> None:
        try:
            self._ctl.ground(parts)
        except RuntimeError as exc:
            files = ", ".join(str(p) for p in self.rule_files) or str(ENCODING)
            raise KBError(f"grounding failed ({files}): {self._error_text(exc)}") from exc

    def build(self, horizon: int, tellable: tuple[Iterable[str], Iterable[str]]) -> None:
        """(Re)ground everything from scratch: statics, tellable names, steps 1..``horizon``.
        Told externals start false: set the active ones with :meth:`set_told` afterwards."""
        if self.horizon:
            self._ctl = self._new_control()
        self._literals = {}
        objects, classes = (frozenset(t) for t in tellable)
        self.tellable_objects, self.tellable_classes = frozenset(), frozenset()
        self.horizon = 0
        parts: list[Part] = [("base", []), *self.statics.parts()]
        self._ground_parts(parts, max(horizon, 1), objects, classes)

    def ground_to(
        self, horizon: int, objects: Iterable[str] = (), classes: Iterable[str] = ()
    ) -> None:
        """Make ``objects``/``classes`` tellable from the next new step, and ground steps up to
        ``horizon``. Names are only added when a new step is ground (see the module doc)."""
        if horizon <= self.horizon:
            return
        self._ground_parts([], horizon, frozenset(objects), frozenset(classes))

    def _ground_parts(
        self, parts: list[Part], horizon: int, objects: frozenset[str], classes: frozenset[str]
    ) -> None:
        F = clingo.Function
        parts = list(parts)
        parts += [("tellable_object", [F(o)]) for o in sorted(objects - self.tellable_objects)]
        parts += [("tellable_class", [F(c)]) for c in sorted(classes - self.tellable_classes)]
        parts += [("step", [clingo.Number(t)]) for t in range(self.horizon + 1, horizon + 1)]
        self._ground(parts)
        self.tellable_objects |= objects
        self.tellable_classes |= classes
        self.horizon = horizon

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

    def _configure(self, cautious: bool) -> None:
        conf = self._ctl.configuration.solve
        conf.enum_mode = "cautious" if cautious else "auto"  # type: ignore[union-attr]
        conf.models = "0" if cautious else "1"  # type: ignore[union-attr]

    def core(self, assumptions: Sequence[int]) -> set[int] | None:
        """None if the program has an answer set under ``assumptions``, else an unsat core."""
        self._configure(cautious=False)
        cores: list[Sequence[int]] = []
        result = self._ctl.solve(assumptions=list(assumptions), on_core=cores.append)
        if result.satisfiable:
            return None
        return set(cores[0]) if cores else set()

    def consequences(self, assumptions: Sequence[int]) -> list[clingo.Symbol] | None:
        """Atoms true in every answer set under ``assumptions`` (None if there is none)."""
        self._configure(cautious=True)
        last: list[clingo.Symbol] = []

        def on_model(model: clingo.Model) -> None:
            last[:] = model.symbols(atoms=True)

        result = self._ctl.solve(assumptions=list(assumptions), on_model=on_model)
        return last if result.satisfiable else None
