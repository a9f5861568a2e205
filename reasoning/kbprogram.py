"""The per-step program: the KB's steps ``start``..``horizon`` ground one ``step(t)`` part each.

:class:`PerStepProgram` grounds the encoding's parts with typed symbols (statics once, one
``step(t)`` part per new step, a told fact's external with its step), flips told-fact externals
and solves under assumptions, through the :class:`reasoning.kbcontrol.KBControl` it holds. It
knows nothing of provenance or conflict policy (that is :mod:`reasoning.kb`). The rolling
program (:mod:`reasoning.kbrolling`) holds a control of its own and grounds one step once.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path

import clingo

from reasoning.kbatoms import Carried, Names, Part, Statics, StepAtom, observed_of
from reasoning.kbcontrol import KBControl, no_carried_state
from reasoning.signature import (
    CARRY_PARTS,
    KINDS,
    OBSERVED,
    OBSERVED_NOT,
    STEP,
    TELLABLE_PARTS,
    TOLD_PART,
    Kind,
)

__all__ = ["PerStepProgram"]


def _fact_part(external: clingo.Symbol) -> Part:
    """The part declaring one told external: ``told_in(o,r,t)`` -> ``fact_in(o, r, t)``."""
    return (TOLD_PART[external.name], external.arguments)


class PerStepProgram:
    """The KB's program ground over steps :attr:`start`..:attr:`horizon`, with its told-fact
    externals; a *window* when :attr:`start` > 1 (the step before it carried as facts)."""

    def __init__(self, statics: Statics, rule_files: Sequence[Path] = ()) -> None:
        self.control = KBControl(statics, rule_files)
        self.horizon = 0
        self.start = 1  # the first ground step (a window's: what came before is carried)
        self._built = False

    @property
    def rule_files(self) -> tuple[Path, ...]:
        return self.control.rule_files

    @property
    def tellable_objects(self) -> frozenset[str]:
        return self.control.atoms.tellable_objects

    @property
    def tellable_classes(self) -> frozenset[str]:
        return self.control.atoms.tellable_classes

    def names(self) -> Names:
        return self.control.atoms.names()

    def add_names(self, names: Names) -> None:
        """Test what another program over the same KB tests (its names: :meth:`names`)."""
        self.control.atoms.add_names(names)

    # -- grounding ------------------------------------------------------------------------------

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
            self.control.renew()
        self._built = True
        objects, classes = (frozenset(t) for t in tellable)
        self.control.atoms.set_tellable(frozenset(), frozenset())
        self.start = start
        self.horizon = start - 1
        parts: list[Part] = [("base", []), *self.control.statics.parts(), *map(_fact_part, facts)]
        at = clingo.Number(start - 1)
        carried = list(carried)
        parts += [(CARRY_PARTS[pred], [fluent, at]) for pred, fluent in carried]
        self.control.atoms.note_observed(c for c in carried if c[0] in (OBSERVED, OBSERVED_NOT))
        self._ground_parts(parts, horizon, objects, classes)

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
        """Ground ``parts``, the tellable parts of the names in ``objects`` and ``classes`` not
        tellable yet, and the step parts up to ``horizon``."""
        F, atoms = clingo.Function, self.control.atoms
        parts = list(parts)
        tell_object, tell_class = TELLABLE_PARTS["object"], TELLABLE_PARTS["class"]
        parts += [(tell_object, [F(o)]) for o in sorted(objects - atoms.tellable_objects)]
        parts += [(tell_class, [F(c)]) for c in sorted(classes - atoms.tellable_classes)]
        parts += [(STEP, [clingo.Number(t)]) for t in range(self.horizon + 1, horizon + 1)]
        self.control.ground(parts)
        atoms.note_parts(parts, objects, classes)
        self.horizon = horizon

    # -- told facts -----------------------------------------------------------------------------

    def has_external(self, sym: clingo.Symbol) -> bool:
        return self.control.has_external(sym)

    def literal(self, sym: clingo.Symbol) -> int:
        return self.control.literal(sym)

    def set_told(self, sym: clingo.Symbol, value: bool | None) -> None:
        """Free (``None``: assumed true at solves), or fix a told external's truth value."""
        self.control.set_external(sym, value)
        if value is not False:
            observed = observed_of(sym)
            if observed is not None and not self.control.atoms.is_observed(observed):
                self.control.atoms.note_observed((observed,))

    # -- reading --------------------------------------------------------------------------------

    def carried_state(self, step: int, assumptions: Sequence[int]) -> list[Carried]:
        """What a window starting at ``step + 1`` carries (:meth:`KBControl.carried_state`)."""
        state = self.control.carried_state(step, assumptions)
        if state is None:
            raise no_carried_state(step)
        return state

    def check(
        self,
        assumptions: Sequence[int],
        read: int | None = None,
        kinds: Iterable[Kind] = KINDS,
        carry: bool = False,
    ) -> tuple[set[int] | None, set[StepAtom] | None]:
        """:meth:`KBControl.check`: (None, what holds at ``read``) or (an unsat core, None)."""
        return self.control.check(assumptions, read, kinds, carry)

    def core(self, assumptions: Sequence[int]) -> set[int] | None:
        """None if the program has an answer set under ``assumptions``, else an unsat core."""
        return self.control.check(assumptions)[0]

    def true_step_atoms(
        self, step: int, assumptions: Sequence[int], cautious: bool, kinds: Iterable[Kind] = KINDS
    ) -> set[StepAtom] | None:
        return self.control.true_step_atoms(step, assumptions, cautious, kinds)

    def consequences(
        self, assumptions: Sequence[int], cautious: bool
    ) -> list[clingo.Symbol] | None:
        return self.control.consequences(assumptions, cautious)
