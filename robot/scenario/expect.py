"""Expectations in a scenario file (``[[expect]]`` tables): what runs of its world must show.

Each table names a set of runs, ``sim`` and ``seeds`` (a list, or a range ``"100-119"``) with an
optional ``target`` (as ``run --target`` takes it), ``policy`` and ``merge``, and what must hold:
per run, ``outcome``, ``max_error_cells``, ``max_time_units`` and ``kb_holds`` (atoms the KB must
hold when the mission ends); over the seeds, ``min_success``, the share of runs that meet every
per-run bound (default 1: missions are stochastic, so a bound over many seeds may allow a few
misses). ``asppomdp check`` and the pytest plugin run them (``bt/check``).

An atom of ``kb_holds`` is either a fluent as the KB writes it inside ``holds(F, I)``, optionally
negated (``"-accessible(lab)"``, ``"in(printer3,office)"``), which must hold at the KB's last
step, or any ground atom of the answer set (``"holds(in(printer1,lab),1)"``, or an atom of the
scenario's rule files such as ``"-clmbstair(peoplebot)"``).
"""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import clingo
from pydantic import BaseModel, ConfigDict, Field

from asppomdp.errors import AspPomdpError, KBError, ScenarioError
from asppomdp.names import MergeName, PolicyName
from reasoning.facts import is_constant, parse_atom
from reasoning.signature import FLUENT_ARITY, FLUENTS

OUTCOMES = ("found", "absent", "timeout")
SIMS = ("grid", "bullet")
#: The keys that bound a run (or the share of runs); the others say which runs.
BOUND_KEYS = ("outcome", "max_error_cells", "max_time_units", "kb_holds", "min_success")

_SEED_RANGE = re.compile(r"\s*(\d+)\s*-\s*(\d+)\s*")
_FLUENT = re.compile(rf"\s*(?P<neg>-)?\s*(?P<name>{'|'.join(FLUENTS)})\s*\((?P<args>[^()]*)\)\s*")


class ExpectTable(BaseModel):
    """One ``[[expect]]`` table as TOML gives it (``seeds`` is checked by hand: list or range)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    name: str | None = None
    sim: Literal["grid", "bullet"]
    seeds: Any
    target: str | None = None
    policy: PolicyName | None = None
    merge: MergeName | None = None
    outcome: Literal["found", "absent", "timeout"] | None = None
    max_error_cells: int | None = Field(default=None, ge=0)
    max_time_units: float | None = Field(default=None, gt=0)
    min_success: float = Field(default=1.0, gt=0, le=1)
    kb_holds: list[str] = []


@dataclass(frozen=True)
class KBAtom:
    """An atom the KB must hold after a run: a fluent at the last step, or an answer-set atom."""

    text: str
    symbol: clingo.Symbol  # the fluent ``F`` (negated: ``-F``), or the answer-set atom
    fluent: bool

    def holds_at(self, step: int) -> clingo.Symbol:
        """The fluent as the KB's atom ``[-]holds(F, step)``."""
        f = clingo.Function(self.symbol.name, self.symbol.arguments)
        return clingo.Function("holds", [f, clingo.Number(step)], self.symbol.positive)


@dataclass(frozen=True)
class Expectation:
    """One validated ``[[expect]]`` table; ``index`` is its position in the file."""

    index: int
    name: str | None
    sim: str
    seeds: tuple[int, ...]
    seeds_text: str  # as written: "100-119" or "1, 2, 3"
    target: str | None
    policy: str | None
    merge: str | None
    outcome: str | None
    max_error_cells: int | None
    max_time_units: float | None
    min_success: float
    kb_holds: tuple[KBAtom, ...]

    @property
    def key(self) -> str:
        """Where it sits in the file, as errors name it: ``expect[2]``."""
        return f"expect[{self.index}]"

    @property
    def label(self) -> str:
        """Its name if it has one, else its key."""
        return self.name or self.key

    def bounds(self) -> dict[str, Any]:
        """The bounds this expectation sets, as the file writes them."""
        out: dict[str, Any] = {}
        if self.outcome is not None:
            out["outcome"] = self.outcome
        if self.max_error_cells is not None:
            out["max_error_cells"] = self.max_error_cells
        if self.max_time_units is not None:
            out["max_time_units"] = self.max_time_units
        if self.kb_holds:
            out["kb_holds"] = [a.text for a in self.kb_holds]
        out["min_success"] = self.min_success
        return out


def parse_seeds(value: Any, source: str, key: str) -> tuple[tuple[int, ...], str]:
    """``[1, 2, 3]`` or ``"100-119"`` as seeds and the text to show them by."""
    if isinstance(value, str):
        m = _SEED_RANGE.fullmatch(value)
        if m is None:
            raise ScenarioError(source, key, f'{value!r} is not a range like "100-119"')
        lo, hi = int(m[1]), int(m[2])
        if hi < lo:
            raise ScenarioError(source, key, f"range {value!r} ends before it starts")
        return tuple(range(lo, hi + 1)), f"{lo}-{hi}"
    if isinstance(value, list):
        if not value:
            raise ScenarioError(source, key, "no seeds")
        for i, s in enumerate(value):
            if isinstance(s, bool) or not isinstance(s, int) or s < 0:
                raise ScenarioError(source, f"{key}[{i}]", f"{s!r} is not a seed (an integer >= 0)")
        dup = [s for s, n in Counter(value).items() if n > 1]
        if dup:
            raise ScenarioError(source, key, f"seed {dup[0]} is listed twice")
        return tuple(value), ", ".join(str(s) for s in value)
    raise ScenarioError(source, key, 'give a list of seeds or a range like "100-119"')


def parse_seed_text(text: str, source: str = "--seeds") -> tuple[int, ...]:
    """A command line's seeds, ``100-119`` or ``1,2,3`` (:func:`parse_seeds`' checks)."""
    if "-" in text:
        return parse_seeds(text.replace(" ", ""), source, "seeds")[0]
    try:
        seeds = [int(s) for s in text.split(",")]
    except ValueError:
        raise ScenarioError(source, "seeds", f"{text!r} is not 1,2,3 or 100-119") from None
    return parse_seeds(seeds, source, "seeds")[0]


def parse_kb_atom(text: str, source: str, key: str, names: Mapping[str, Collection[str]]) -> KBAtom:
    """Read one ``kb_holds`` atom; ``names`` maps ``object``, ``class`` and ``room`` to the
    scenario's names, which a fluent's arguments must be."""
    m = _FLUENT.fullmatch(text)
    if m is not None:
        name = m["name"]
        args = [a.strip() for a in m["args"].split(",")]
        if len(args) != FLUENT_ARITY[name]:
            raise ScenarioError(source, key, f"{name} takes {FLUENT_ARITY[name]} argument(s)")
        for kind, arg in zip(FLUENTS[name], args):
            if not is_constant(arg):
                raise ScenarioError(source, key, f"{arg!r} is not an ASP constant")
            if arg not in names[kind]:
                raise ScenarioError(source, key, f"unknown {kind} {arg!r} in {text!r}")
        fluent = clingo.Function(name, [clingo.Function(a) for a in args], m["neg"] is None)
        return KBAtom(text.strip(), fluent, fluent=True)
    if re.match(r"\s*-?\s*holds\b", text):
        try:
            return KBAtom(text.strip(), parse_atom(text), fluent=False)
        except KBError as exc:
            raise ScenarioError(source, key, str(exc)) from None
    try:
        sym: clingo.Symbol | None = clingo.parse_term(text)
    except RuntimeError:
        sym = None
    if sym is None or sym.type != clingo.SymbolType.Function or not sym.name:
        raise ScenarioError(
            source,
            key,
            f'{text!r} is not a ground atom (e.g. "-accessible(lab)", "in(printer1,lab)")',
        )
    return KBAtom(text.strip(), sym, fluent=False)


def drawn_count(target: str) -> int:
    """How many present objects the target text ``*`` (1) or ``*N`` draws; 0 for any other."""
    if target == "*":
        return 1
    if target.startswith("*") and target[1:].isdigit():
        return int(target[1:])
    return 0


def target_list(text: str) -> list[str]:
    """The targets of ``--target A,B,...``: objects or ``absent:<class>``, each once; ``*``,
    ``*N`` (N objects) and ``absent:*``, drawn from the seed, stand alone. Raises
    :class:`AspPomdpError` naming the entry."""
    entries = [e.strip() for e in text.split(",")]
    for i, e in enumerate(entries):
        if not e:
            raise AspPomdpError(f"--target: entry {i + 1} of {text!r} is empty")
        if e.startswith("*") and not drawn_count(e) and e != "*":
            raise AspPomdpError(f"--target: {e!r} is not '*' or '*N' with N at least 1")
        if (drawn_count(e) or e == "absent:*") and len(entries) > 1:
            raise AspPomdpError(f"--target: {e!r} draws its targets and stands alone")
        if e in entries[:i]:
            raise AspPomdpError(f"--target: {e!r} is named twice")
    return entries


def check_target(target: str, source: str, key: str, objects: Sequence[str],
                 primary: Sequence[str]) -> None:  # fmt: skip
    """A target as ``run --target`` takes it: an object, ``*``, ``absent:<class>``, ``absent:*``,
    or several of the first and third, comma-separated (one mission, each target once)."""
    if "," in target:
        try:
            entries = target_list(target)  # each entry once; what draws stands alone
        except AspPomdpError as exc:
            raise ScenarioError(source, key, str(exc).removeprefix("--target: ")) from None
        for t in entries:
            check_target(t, source, key, objects, primary)
        return
    if target == "*" or target == "absent:*":
        if target == "*" and not objects:
            raise ScenarioError(source, key, "the world has no object to draw a target from")
        return
    if target.startswith("absent:"):
        cls = target.split(":", 1)[1]
        if cls not in primary:
            raise ScenarioError(source, key, f"{cls!r} is not a primary class")
        return
    if target not in objects:
        raise ScenarioError(source, key, f"unknown object {target!r}")


def check_expectations(
    tables: Sequence[ExpectTable],
    source: str,
    *,
    objects: Sequence[str],
    classes: Sequence[str],
    primary: Sequence[str],
    rooms: Sequence[str],
    scenario_targets_absent: bool,
) -> tuple[Expectation, ...]:
    """Validate the ``[[expect]]`` tables of one scenario against its names."""
    names = {"object": set(objects), "class": set(classes), "room": set(rooms)}
    out: list[Expectation] = []
    labels: dict[str, int] = {}
    for i, t in enumerate(tables):
        key = f"expect[{i}]"
        if t.name is not None:
            if not t.name.strip():
                raise ScenarioError(source, f"{key}.name", "an empty name")
            if t.name in labels:
                raise ScenarioError(
                    source, f"{key}.name", f"{t.name!r} already names expect[{labels[t.name]}]"
                )
            labels[t.name] = i
        seeds, seeds_text = parse_seeds(t.seeds, source, f"{key}.seeds")
        if t.target is not None:
            check_target(t.target, source, f"{key}.target", objects, primary)
        if t.outcome is None and t.max_error_cells is None and t.max_time_units is None:
            if not t.kb_holds:
                raise ScenarioError(
                    source,
                    key,
                    "says nothing must hold: give outcome, max_error_cells, max_time_units "
                    "or kb_holds",
                )
        if t.max_error_cells is not None:
            if t.outcome in ("absent", "timeout"):
                raise ScenarioError(
                    source,
                    f"{key}.max_error_cells",
                    f"a run with outcome {t.outcome!r} claims no cell, so it has no error",
                )
            absent = (t.target or "").startswith("absent:") or (
                t.target is None and scenario_targets_absent
            )
            if absent:
                raise ScenarioError(
                    source, f"{key}.max_error_cells", "an absent target has no cell to miss"
                )
        atoms = tuple(
            parse_kb_atom(a, source, f"{key}.kb_holds[{j}]", names)
            for j, a in enumerate(t.kb_holds)
        )
        out.append(
            Expectation(
                index=i,
                name=t.name,
                sim=t.sim,
                seeds=seeds,
                seeds_text=seeds_text,
                target=t.target,
                policy=t.policy,
                merge=t.merge,
                outcome=t.outcome,
                max_error_cells=t.max_error_cells,
                max_time_units=t.max_time_units,
                min_success=t.min_success,
                kb_holds=atoms,
            )
        )
    return tuple(out)


__all__ = ["BOUND_KEYS", "OUTCOMES", "SIMS", "ExpectTable", "Expectation", "KBAtom"]
