"""Scenario files (DESIGN 3): TOML in, validated frozen objects out.

Every error is a :class:`asppomdp.errors.ScenarioError` naming the file and the key
(``objects[3].cell``, ``map.grid``, ...) and is raised before anything runs or is written.
Names that become ASP constants (rooms, classes, objects) must match ``[a-z][A-Za-z0-9_]*``.
"""

from __future__ import annotations

import importlib.resources
import re
from collections import Counter
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import tomllib
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from asppomdp.errors import FloorPlanError, ScenarioError, dotted_key
from asppomdp.grid import Cell, shared_distance_field
from asppomdp.settings import ANSWER_DEFAULTS, DEFAULTS, SearchSettings
from reasoning.hierarchy import ClassHierarchy, HierarchyError
from robot.floorplan import FloorPlan
from robot.scenario.expect import Expectation, ExpectTable, check_expectations

ASP_NAME = re.compile(r"^[a-z][A-Za-z0-9_]*$")
MAX_OBJECTS_PER_CELL = 4
BUNDLED_DIR = Path(str(importlib.resources.files("scenarios")))


# --------------------------------------------------------------------------- raw TOML schema
class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class _ScenarioSection(_Model):
    name: str
    seed: int = 0
    time_limit: float | None = Field(default=None, gt=0)


class _MapSection(_Model):
    cell_size_m: float = Field(default=1.0, gt=0, le=10)
    grid: str
    rooms: dict[str, str]


class _ObjectSpec(_Model):
    name: str
    class_: str = Field(alias="class")
    cell: tuple[int, int] | None = None
    room: str | None = None


class _GenerateSection(_Model):
    per_class: int = Field(default=5, ge=1, le=100)
    p_home: float = Field(default=0.95, ge=0, le=1)
    p_share_sibling_home: float = Field(default=0.5, ge=0, le=1)


class _KnowledgeSection(_Model):
    fraction: float = Field(default=0.5, ge=0, le=1)
    known: list[str] | None = None
    facts: list[str] = []
    rules: list[str] = []


class _RobotSection(_Model):
    start: tuple[int, int]


class _TargetSpec(_Model):
    object: str | None = None
    objects: list[str] | None = None  # several targets of one mission, in one table
    absent: bool = False
    class_: str | None = Field(default=None, alias="class")


class _Answers(_Model):
    correct: float = Field(default=ANSWER_DEFAULTS.correct, ge=0, le=1)
    unknown: float = Field(default=ANSWER_DEFAULTS.unknown, ge=0, le=1)
    wrong: float = Field(default=ANSWER_DEFAULTS.wrong, ge=0, le=1)


class _HumanSection(_Model):
    # the defaults are the mission's (asppomdp.settings)
    presence_prob: float = Field(default=DEFAULTS.human_presence_prob, ge=0, le=1)
    answers: _Answers = _Answers()
    entropy_threshold: float = Field(default=DEFAULTS.entropy_threshold, ge=0, le=1)


class _SensingSection(_Model):
    model: str = "default"


class _ScenarioFile(_Model):
    scenario: _ScenarioSection
    map: _MapSection
    classes: dict[str, list[str]]
    objects: list[_ObjectSpec] = []
    generate: _GenerateSection | None = None
    knowledge: _KnowledgeSection = _KnowledgeSection()
    robot: _RobotSection
    targets: list[_TargetSpec] = []
    human: _HumanSection = _HumanSection()
    sensing: _SensingSection = _SensingSection()
    search: SearchSettings = SearchSettings()  # declared in asppomdp.settings
    expect: list[ExpectTable] = []  # robot/scenario/expect.py

    @field_validator("classes")
    @classmethod
    def _classes_nonempty(cls, v: dict[str, list[str]]) -> dict[str, list[str]]:
        if not v:
            raise ValueError("at least one class is needed")
        return v


# --------------------------------------------------------------------------- validated result
@dataclass(frozen=True)
class ObjectSpec:
    """An object as the scenario lists it: a fixed cell, or a room where a free cell is drawn."""

    name: str
    cls: str
    cell: Cell | None
    room: str | None


@dataclass(frozen=True)
class GenerateSpec:
    per_class: int
    p_home: float
    p_share_sibling_home: float


@dataclass(frozen=True)
class KnowledgeSpec:
    fraction: float
    known: tuple[str, ...] | None  # explicit names win over ``fraction``
    facts: tuple[str, ...]  # untrusted text, parsed by the KB as typed atoms
    rules: tuple[Path, ...]  # resolved against the scenario's folder


@dataclass(frozen=True)
class TargetSpec:
    object: str | None
    absent_class: str | None


@dataclass(frozen=True)
class HumanSpec:
    presence_prob: float
    p_correct: float
    p_unknown: float
    p_wrong: float
    entropy_threshold: float


# the [search] section as validated: the settings' one declaration (asppomdp.settings)
SearchSpec = SearchSettings


@dataclass(frozen=True)
class Scenario:
    source: str
    name: str
    seed: int
    time_limit_units: float | None
    floorplan: FloorPlan
    hierarchy: ClassHierarchy
    objects: tuple[ObjectSpec, ...]
    generate: GenerateSpec | None
    knowledge: KnowledgeSpec
    robot_start: Cell
    targets: tuple[TargetSpec, ...]
    human: HumanSpec
    sensing_model: str
    search: SearchSpec
    expectations: tuple[Expectation, ...] = ()

    def object_names(self) -> list[str]:
        """Names of every object the world will hold (listed, then generated)."""
        names = [o.name for o in self.objects]
        if self.generate is not None:
            names += generated_names(self.hierarchy.primary, self.generate.per_class)
        return names


def generated_name(cls: str, i: int) -> str:
    """The name of the ``i``-th object (from 1) of class ``cls`` that a world generates: the
    ``[generate]`` section's objects, and an absent target's made-up name."""
    return f"{cls}{i}"


def generated_names(classes: Iterable[str], per_class: int) -> list[str]:
    """The names ``[generate]`` gives: ``per_class`` objects of each class, in order."""
    return [generated_name(c, i) for c in classes for i in range(1, per_class + 1)]


# --------------------------------------------------------------------------- loading
def resolve_scenario_path(name_or_path: str | Path) -> Path:
    """A path as given, or the bundled scenario of that name (``office``: scenarios/office.toml)."""
    p = Path(name_or_path)
    if p.exists():
        return p
    bundled = BUNDLED_DIR / f"{name_or_path}.toml"
    if p.suffix == "" and bundled.exists():
        return bundled
    raise ScenarioError(str(name_or_path), "file", "no such scenario file or bundled scenario")


def load_scenario(name_or_path: str | Path) -> Scenario:
    """Read, validate and freeze a scenario file (or a bundled scenario by name)."""
    path = resolve_scenario_path(name_or_path)
    return _from_bytes(path, _read(path))


def _read(path: Path) -> bytes:
    try:
        return path.read_bytes()
    except OSError as exc:
        raise ScenarioError(str(path), "file", f"cannot read: {exc}") from None


def _from_bytes(path: Path, data: bytes) -> Scenario:
    """The scenario file ``path`` holding ``data``, validated."""
    src = str(path)
    try:
        raw = tomllib.loads(data.decode("utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(src, "toml", f"not valid TOML: {exc}") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(src, "file", f"cannot read: {exc}") from None
    return parse_scenario(raw, src, base_dir=path.parent)


#: Scenarios already loaded in this process, by path and the file's bytes (a changed file is a
#: new entry, never a stale one): an experiment's worker loads the same file for every trial.
_LOADED: dict[tuple[str, bytes], Scenario] = {}


def load_scenario_shared(name_or_path: str | Path) -> Scenario:
    """:func:`load_scenario`, validated once per file content in a process (a
    :class:`Scenario` is frozen, so trials can share it); the file is read once a call."""
    path = resolve_scenario_path(name_or_path)
    data = _read(path)
    key = (str(path.resolve()), data)
    scenario = _LOADED.get(key)
    if scenario is None:
        if len(_LOADED) >= 8:
            _LOADED.clear()
        scenario = _LOADED[key] = _from_bytes(path, data)
    return scenario


def parse_scenario(raw: Mapping[str, Any], source: str, base_dir: Path | None = None) -> Scenario:
    """Validate a scenario already parsed from TOML; ``source`` names it in errors."""
    try:
        f = _ScenarioFile.model_validate(raw)
    except ValidationError as exc:
        err = exc.errors()[0]
        key = dotted_key(err["loc"])
        msg = err["msg"]
        if err["type"] in ("extra_forbidden", "unexpected_keyword_argument"):
            msg = "unknown key"
        elif err["type"] == "missing":
            msg = "required key is missing"
        raise ScenarioError(source, key, msg) from None
    return _check(f, source, base_dir or Path("."))


def _err(source: str, key: str, msg: str) -> ScenarioError:
    return ScenarioError(source, key, msg)


def _check_name(source: str, key: str, name: str, what: str) -> None:
    if not ASP_NAME.match(name):
        raise _err(source, key, f"{what} {name!r} is not a valid name ([a-z][A-Za-z0-9_]*)")


def _check(f: _ScenarioFile, source: str, base_dir: Path) -> Scenario:
    """Check the sections in this order (the first error found is the one reported), then
    freeze them into a :class:`Scenario`."""
    plan = _check_map(f, source)
    hierarchy = _check_classes(f, source)
    start = _check_robot(f, source, plan)
    objects = _check_objects(f, source, plan, hierarchy)
    gen = _check_generate(f, source, plan, hierarchy, objects)
    names = _check_object_names(source, plan, hierarchy, objects, gen)
    knowledge = _check_knowledge(f, source, base_dir, names)
    targets = _check_targets(f, source, hierarchy, names)
    human = _check_human(f, source)
    sensing = _check_sensing(f, source, base_dir)
    search = _check_search(f, source, plan)
    expectations = check_expectations(
        f.expect,
        source,
        objects=names,
        classes=hierarchy.classes,
        primary=hierarchy.primary,
        rooms=plan.rooms,
        scenario_targets_absent=bool(targets) and targets[0].absent_class is not None,
    )
    return Scenario(
        source=source,
        name=f.scenario.name,
        seed=f.scenario.seed,
        time_limit_units=f.scenario.time_limit,
        floorplan=plan,
        hierarchy=hierarchy,
        objects=objects,
        generate=gen,
        knowledge=knowledge,
        robot_start=start,
        targets=targets,
        human=human,
        sensing_model=sensing,
        search=search,
        expectations=expectations,
    )


def _check_map(f: _ScenarioFile, source: str) -> FloorPlan:
    """``[map]``: the grid and its room letters (:meth:`FloorPlan.parse`)."""
    try:
        return FloorPlan.parse(f.map.grid, f.map.cell_size_m, f.map.rooms, room_name=ASP_NAME)
    except FloorPlanError as exc:
        raise _err(source, f"map.{exc.key}", exc.detail) from None


def _check_classes(f: _ScenarioFile, source: str) -> ClassHierarchy:
    """``[classes]``: a tree of valid names."""
    try:
        hierarchy = ClassHierarchy.from_mapping(f.classes)
    except HierarchyError as exc:
        raise _err(source, f"classes.{exc.key}", str(exc)) from None
    for c in hierarchy.classes:
        _check_name(source, f"classes.{c}", c, "class name")
    return hierarchy


def _check_robot(f: _ScenarioFile, source: str, plan: FloorPlan) -> Cell:
    """``[robot]``: a free start cell from which every room is reachable, doors all open."""
    start = f.robot.start
    if not (0 <= start[0] < plan.shape[0] and 0 <= start[1] < plan.shape[1]):
        raise _err(source, "robot.start", f"{list(start)} is outside the {plan.shape} grid")
    if not plan.passable[start]:
        raise _err(source, "robot.start", f"{list(start)} is not a free cell")
    all_open = plan.passable.copy()
    for d in plan.doors:
        all_open[d.cell] = True
    reach = shared_distance_field(all_open, start)
    for room in plan.rooms:
        if not any(reach[c] < float("inf") for c in plan.cells_of(room)):
            raise _err(source, "map.rooms", f"room {room!r} cannot be reached from robot.start")
    return (int(start[0]), int(start[1]))


def _check_objects(
    f: _ScenarioFile, source: str, plan: FloorPlan, hierarchy: ClassHierarchy
) -> tuple[ObjectSpec, ...]:
    """``[[objects]]``: unique valid names of primary classes, each at a room cell (at most
    :data:`MAX_OBJECTS_PER_CELL` a cell) or in a room."""
    primary = set(hierarchy.primary)
    objects: list[ObjectSpec] = []
    per_cell: Counter[Cell] = Counter()
    names: set[str] = set()
    for i, o in enumerate(f.objects):
        key = f"objects[{i}]"
        _check_name(source, f"{key}.name", o.name, "object name")
        if o.name in names:
            raise _err(source, f"{key}.name", f"object {o.name!r} listed twice")
        names.add(o.name)
        if o.class_ not in primary:
            raise _err(source, f"{key}.class", f"{o.class_!r} is not a primary class")
        if (o.cell is None) == (o.room is None):
            raise _err(source, key, "give exactly one of cell or room")
        if o.cell is not None:
            cell = (int(o.cell[0]), int(o.cell[1]))
            if not (0 <= cell[0] < plan.shape[0] and 0 <= cell[1] < plan.shape[1]):
                raise _err(source, f"{key}.cell", f"{list(cell)} is outside the grid")
            if plan.room_of(cell) is None:
                raise _err(source, f"{key}.cell", f"{list(cell)} is not a room cell")
            per_cell[cell] += 1
            if per_cell[cell] > MAX_OBJECTS_PER_CELL:
                raise _err(source, f"{key}.cell", f"more than {MAX_OBJECTS_PER_CELL} objects")
            objects.append(ObjectSpec(o.name, o.class_, cell, None))
        else:
            if o.room not in plan.rooms:
                raise _err(source, f"{key}.room", f"unknown room {o.room!r}")
            objects.append(ObjectSpec(o.name, o.class_, None, o.room))
    return tuple(objects)


def _check_generate(
    f: _ScenarioFile,
    source: str,
    plan: FloorPlan,
    hierarchy: ClassHierarchy,
    objects: tuple[ObjectSpec, ...],
) -> GenerateSpec | None:
    """``[generate]``: names that clash with no listed object, and room for every object (the
    listed ones and the generated ones)."""
    gen = None
    if f.generate is not None:
        gen = GenerateSpec(f.generate.per_class, f.generate.p_home, f.generate.p_share_sibling_home)
        listed = {o.name for o in objects}
        for name in generated_names(hierarchy.primary, gen.per_class):
            if name in listed:
                raise _err(source, "generate", f"generated name {name} clashes with objects")
    rooms = plan.rooms
    capacity = sum(len(plan.cells_of(r)) for r in rooms) * MAX_OBJECTS_PER_CELL
    n_objects = len(objects) + (gen.per_class * len(hierarchy.primary) if gen else 0)
    if n_objects > capacity:
        raise _err(source, "objects", f"{n_objects} objects do not fit in the rooms")
    for room in rooms:
        fixed = sum(
            1 for o in objects if o.room == room or (o.cell and plan.room_of(o.cell) == room)
        )
        if fixed > len(plan.cells_of(room)) * MAX_OBJECTS_PER_CELL:
            raise _err(source, "objects", f"room {room!r} cannot hold {fixed} objects")
    return gen


def _check_object_names(
    source: str,
    plan: FloorPlan,
    hierarchy: ClassHierarchy,
    objects: tuple[ObjectSpec, ...],
    gen: GenerateSpec | None,
) -> list[str]:
    """Every object's name (listed, then generated), none of them also a room or a class."""
    generated = generated_names(hierarchy.primary, gen.per_class) if gen is not None else []
    # the KB names objects, rooms and classes with one kind of constant: no name may be two
    # (the same check the KB makes when a mission is built, so validate and run agree)
    taken = {r: "room" for r in plan.rooms} | {c: "class" for c in hierarchy.classes}
    for i, spec in enumerate(objects):
        if spec.name in taken:
            what = taken[spec.name]
            raise _err(source, f"objects[{i}].name", f"{spec.name!r} is also a {what} name")
    for name in generated:
        if name in taken:
            raise _err(
                source, "generate", f"generated object {name!r} is also a {taken[name]} name"
            )
    return [o.name for o in objects] + generated


def _check_knowledge(
    f: _ScenarioFile, source: str, base_dir: Path, names: list[str]
) -> KnowledgeSpec:
    """``[knowledge]``: known objects that exist, rule files that exist, facts not empty."""
    k = f.knowledge
    known = None
    if k.known is not None:
        name_set = set(names)
        for i, n in enumerate(k.known):
            if n not in name_set:
                raise _err(source, f"knowledge.known[{i}]", f"unknown object {n!r}")
        known = tuple(k.known)
    rules = []
    for i, r in enumerate(k.rules):
        p = (base_dir / r).resolve()
        if not p.is_file():
            raise _err(source, f"knowledge.rules[{i}]", f"no such rule file {str(p)!r}")
        rules.append(p)
    for i, fact in enumerate(k.facts):
        if not isinstance(fact, str) or not fact.strip():
            raise _err(source, f"knowledge.facts[{i}]", "empty fact")
    return KnowledgeSpec(k.fraction, known, tuple(k.facts), tuple(rules))


def _check_targets(
    f: _ScenarioFile, source: str, hierarchy: ClassHierarchy, names: list[str]
) -> tuple[TargetSpec, ...]:
    """``[[targets]]``: an object of the world, several (``objects``), or an absent target of a
    primary class; every table's targets are the mission's, each named once. A world with no
    object needs an absent target."""
    primary = set(hierarchy.primary)
    name_set = set(names)
    targets: list[TargetSpec] = []
    for i, t in enumerate(f.targets):
        key = f"targets[{i}]"
        if t.objects is not None:
            if t.object is not None or t.absent or t.class_ is not None:
                raise _err(source, f"{key}.objects", "objects stands alone in its table")
            if not t.objects:
                raise _err(source, f"{key}.objects", "name at least one object")
            for j, name in enumerate(t.objects):
                if name not in name_set:
                    raise _err(source, f"{key}.objects[{j}]", f"unknown object {name!r}")
                if TargetSpec(name, None) in targets:
                    raise _err(source, f"{key}.objects[{j}]", f"{name!r} is a target already")
                targets.append(TargetSpec(name, None))
            continue
        if t.absent:
            if t.object is not None:
                raise _err(source, f"{key}.object", "an absent target names a class, not an object")
            if t.class_ is None:
                raise _err(source, f"{key}.class", "an absent target needs a class")
            if t.class_ not in primary:
                raise _err(source, f"{key}.class", f"{t.class_!r} is not a primary class")
            if TargetSpec(None, t.class_) in targets:
                raise _err(source, f"{key}.class", f"an absent {t.class_} is a target already")
            targets.append(TargetSpec(None, t.class_))
        else:
            if t.object is None:
                raise _err(source, f"{key}.object", "name the target object (or absent = true)")
            if t.object not in name_set:
                raise _err(source, f"{key}.object", f"unknown object {t.object!r}")
            if t.class_ is not None:
                raise _err(source, f"{key}.class", "class is only for absent targets")
            if TargetSpec(t.object, None) in targets:
                raise _err(source, f"{key}.object", f"{t.object!r} is a target already")
            targets.append(TargetSpec(t.object, None))
    if not name_set and not any(t.absent_class for t in targets):
        raise _err(source, "objects", "the world has no objects and no absent target")
    return tuple(targets)


def _check_human(f: _ScenarioFile, source: str) -> HumanSpec:
    """``[human]``: answer rates that sum to 1."""
    a = f.human.answers
    total = a.correct + a.unknown + a.wrong
    if abs(total - 1.0) > 1e-6:
        raise _err(source, "human.answers", f"correct + unknown + wrong = {total:g}, not 1")
    return HumanSpec(
        f.human.presence_prob, a.correct, a.unknown, a.wrong, f.human.entropy_threshold
    )


def _check_sensing(f: _ScenarioFile, source: str, base_dir: Path) -> str:
    """``[sensing]``: ``default`` or a model file that exists (resolved)."""
    sensing = f.sensing.model
    if sensing != "default":
        p = (base_dir / sensing).resolve()
        if not p.is_file():
            raise _err(source, "sensing.model", f"no such sensing model file {str(p)!r}")
        sensing = str(p)
    return sensing


def _check_search(f: _ScenarioFile, source: str, plan: FloorPlan) -> SearchSpec:
    """``[search]``: a found threshold above one cell's share of a uniform belief."""
    s = f.search
    if s.found_threshold <= 0.5 / max(1, plan.passable.sum()):
        raise _err(source, "search.found_threshold", "threshold too low to be meaningful")
    return s
