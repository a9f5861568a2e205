"""Random valid scenario files (``asppomdp scenario generate``, DESIGN 3 and 9).

A generated scenario holds a floor plan from :mod:`robot.scenario.floors`, a class hierarchy, and a
``[generate]`` section, so the world generator (DESIGN 4) draws the objects, the target and the
knowledge from each run's seed, as it does on the office:

- **classes**: ``classes`` primary classes taken from :data:`CATALOGUE`. The office's ten come
  first, one from each of its groups in turn (``--classes 10`` gives the office's hierarchy
  exactly), then the others, one from each further group in turn; a group (or top class) is
  written only if it holds a chosen class. Default: one class per ten objects, at least ten
  (never more than the objects) and at most the catalogue's :data:`MAX_CLASSES`.
- **objects**: ``per_class = objects // classes`` in ``[generate]``; the ``objects % classes``
  left over are listed as ``[[objects]]`` (one more of each of the first classes), each in a
  room drawn uniformly at generation time.
- **time limit**: :func:`time_limit_units`, 100 units × area / 225 (the office's 100 units on
  its 15 × 15 cells), rounded to a whole unit.
- knowledge fraction 0.5, human and sensing defaults, no ``[[targets]]`` (each run draws its
  target); the robot starts on a hallway cell drawn with the plan.

One ``numpy.random.Generator(seed)`` draws, in order, the plan (:func:`robot.scenario.floors.
generate_layout`) and the leftover objects' rooms: the same arguments give a byte-identical file.
Bad arguments raise :class:`GenerateError` naming the option, before anything is written; the
text is checked with the scenario loader (:func:`robot.scenario.load.parse_scenario`) and the world
generator before it is returned.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

import numpy as np
import tomllib

from asppomdp.errors import AspPomdpError
from robot.scenario.floors import MAX_ROOMS, MIN_SIDE, FloorLayout, generate_layout, max_rooms
from robot.scenario.load import MAX_OBJECTS_PER_CELL, Scenario, parse_scenario

# parent class -> subclasses; leaves are primary classes. The office's groups come first.
CATALOGUE: dict[str, list[str]] = {
    "electronics": ["computing", "imaging", "telecom", "audio", "appliance"],
    "computing": ["laptop", "desktop", "monitor", "keyboard", "mouse", "tablet"],
    "imaging": ["printer", "scanner", "projector", "camera", "webcam"],
    "telecom": ["phone", "router", "modem", "headset"],
    "audio": ["speaker", "microphone", "radio", "amplifier"],
    "appliance": ["kettle", "toaster", "microwave", "fan", "heater"],
    "furniture": ["seating", "storage", "surface"],
    "seating": ["chair", "stool", "sofa", "bench"],
    "storage": ["shelf", "cabinet", "drawer", "locker"],
    "surface": ["table", "desk", "counter"],
    "stationery": ["paper", "deskware"],
    "paper": ["notebook", "folder", "binder", "envelope"],
    "deskware": ["pen", "pencil", "stapler", "scissors"],
}
OFFICE_CLASSES: dict[str, tuple[str, ...]] = {
    "computing": ("laptop", "desktop", "monitor", "keyboard"),
    "imaging": ("printer", "scanner", "projector", "camera"),
    "telecom": ("phone", "router"),
}
_GROUPS = [g for g, subs in CATALOGUE.items() if subs and not set(subs) & set(CATALOGUE)]
MAX_CLASSES = sum(len(CATALOGUE[g]) for g in _GROUPS)
MAX_PER_CLASS = 100  # [generate].per_class's bound in robot.scenario.load
KNOWLEDGE_FRACTION = 0.5
OFFICE_AREA_CELLS = 15 * 15
OFFICE_TIME_LIMIT_UNITS = 100.0

_SIZE = re.compile(r"^\s*(\d+)\s*[xX×]\s*(\d+)\s*$")


class GenerateError(AspPomdpError):
    """A bad argument of ``scenario generate``; the message names the option."""

    def __init__(self, option: str, message: str) -> None:
        self.option = option
        super().__init__(f"--{option}: {message}")


@dataclass(frozen=True)
class GenerateRequest:
    """What to generate: ``rooms`` rooms on ``size`` = (rows, cols) cells, ``objects`` objects
    in ``classes`` primary classes (``None``: :func:`default_classes`), drawn from ``seed``."""

    rooms: int
    size: tuple[int, int]
    objects: int
    classes: int | None = None
    seed: int = 0


def parse_size(text: str) -> tuple[int, int]:
    """``"41x56"`` -> ``(41, 56)`` (rows, cols); anything else is a :class:`GenerateError`."""
    m = _SIZE.match(text)
    if m is None:
        raise GenerateError("size", f"expected ROWSxCOLS such as 15x15, got {text!r}")
    return int(m.group(1)), int(m.group(2))


def default_classes(objects: int) -> int:
    """One primary class per ten objects, at least ten and at most :data:`MAX_CLASSES`, never
    more than ``objects``."""
    return max(1, min(objects, max(10, min(MAX_CLASSES, objects // 10))))


def time_limit_units(shape: tuple[int, int]) -> float:
    """Mission time limit growing with the floor's area: 100 units × rows × cols / 225 (the
    office's 100 units on 15 × 15 cells), rounded to a whole unit."""
    return float(round(OFFICE_TIME_LIMIT_UNITS * shape[0] * shape[1] / OFFICE_AREA_CELLS))


def class_hierarchy(k: int) -> dict[str, list[str]]:
    """The ``[classes]`` table of ``k`` primary classes from :data:`CATALOGUE` (see module doc)."""
    if not 1 <= k <= MAX_CLASSES:
        raise ValueError(f"{k} classes: between 1 and {MAX_CLASSES}")
    chosen: list[str] = []
    tiers = [
        [list(OFFICE_CLASSES[g]) for g in OFFICE_CLASSES],
        [[c for c in CATALOGUE[g] if c not in OFFICE_CLASSES.get(g, ())] for g in _GROUPS],
    ]
    for tier in tiers:
        queues = [q for q in tier if q]
        while queues and len(chosen) < k:
            for q in queues:
                if len(chosen) < k:
                    chosen.append(q.pop(0))
            queues = [q for q in queues if q]
    keep = set(chosen)

    def holds(cls: str) -> bool:
        return cls in keep or any(holds(s) for s in CATALOGUE.get(cls, ()))

    return {
        parent: [s for s in subs if holds(s)] for parent, subs in CATALOGUE.items() if holds(parent)
    }


def _check(req: GenerateRequest) -> tuple[int, int]:
    """Refuse bad arguments, naming the option; returns (classes, per_class)."""
    rows, cols = req.size
    if rows < MIN_SIDE or cols < MIN_SIDE:
        raise GenerateError(
            "size",
            f"{rows}x{cols} is too small: at least {MIN_SIDE}x{MIN_SIDE} "
            "(an edge hallway round one walled room of 3x3 cells)",
        )
    if not 1 <= req.rooms <= MAX_ROOMS:
        raise GenerateError(
            "rooms", f"{req.rooms}: between 1 and {MAX_ROOMS} (one letter a room in map.grid)"
        )
    most = max_rooms(req.size)
    if req.rooms > most:
        raise GenerateError(
            "rooms",
            f"{req.rooms} rooms do not fit a {rows}x{cols} floor (--size); at most {most} "
            "with rooms of at least 3x3 cells off hallways",
        )
    if req.objects < 1:
        raise GenerateError("objects", f"{req.objects}: at least one object is needed")
    k = default_classes(req.objects) if req.classes is None else req.classes
    if not 1 <= k <= MAX_CLASSES:
        raise GenerateError("classes", f"{k}: between 1 and {MAX_CLASSES} (the class catalogue)")
    if k > req.objects:
        raise GenerateError("classes", f"{k} classes for {req.objects} objects: at most one each")
    per_class = req.objects // k
    if per_class > MAX_PER_CLASS:
        raise GenerateError(
            "objects",
            f"{req.objects} objects in {k} classes is more than {MAX_PER_CLASS} a class; "
            f"at most {MAX_PER_CLASS * MAX_CLASSES} objects, with --classes {MAX_CLASSES}",
        )
    if req.seed < 0:
        raise GenerateError("seed", f"{req.seed}: seeds are non-negative")
    return k, per_class


def generate_scenario(req: GenerateRequest) -> str:
    """The TOML text of a random valid scenario for ``req`` (see the module docstring)."""
    k, per_class = _check(req)
    rng = np.random.default_rng(req.seed)
    layout = generate_layout(req.rooms, req.size, rng)
    rooms = list(layout.legend.values())
    room_cells = sum(sum(row.count(letter) for row in layout.rows) for letter in layout.legend)
    capacity = room_cells * MAX_OBJECTS_PER_CELL
    if req.objects > capacity:
        raise GenerateError(
            "objects",
            f"{req.objects} objects do not fit in the rooms of this floor: at most {capacity} "
            f"({MAX_OBJECTS_PER_CELL} a room cell); use a larger --size or fewer --objects",
        )
    classes = class_hierarchy(k)
    primary = [c for subs in classes.values() for c in subs if c not in classes]
    leftover = [
        (f"{cls}{per_class + 1}", cls, rooms[int(rng.integers(len(rooms)))])
        for cls in primary[: req.objects - per_class * k]
    ]
    text = _render(req, k, per_class, layout, classes, leftover)
    _self_check(text, req)
    return text


def _self_check(text: str, req: GenerateRequest) -> Scenario:
    """The loader and the world generator accept the text (as ``scenario validate`` does)."""
    from robot.scenario.worlds import build_world

    scenario = parse_scenario(tomllib.loads(text), "<generated scenario>")
    build_world(scenario, np.random.default_rng(req.seed))
    return scenario


def _q(s: str) -> str:
    return json.dumps(s)  # names are ASP constants; a JSON string is a TOML basic string


def command_line(req: GenerateRequest, classes: int) -> str:
    """The command that writes this scenario (``--out`` aside)."""
    rows, cols = req.size
    return (
        f"asppomdp scenario generate --rooms {req.rooms} --size {rows}x{cols} "
        f"--objects {req.objects} --classes {classes} --seed {req.seed}"
    )


def _render(
    req: GenerateRequest,
    k: int,
    per_class: int,
    layout: FloorLayout,
    classes: dict[str, list[str]],
    leftover: list[tuple[str, str, str]],
) -> str:
    rows, cols = req.size
    limit = time_limit_units(req.size)
    out = [
        f"# Generated by `{command_line(req, k)}`:",
        f"# {req.rooms} walled rooms off hallways, one open door each, {rows}x{cols} cells of 1 m;",
        f"# {req.objects} objects in {k} primary classes, placed by the world generator from each",
        "# run's seed. Time limit: 100 units x rows x cols / 225 (the office's 100 units).",
        "[scenario]",
        f"name = {_q(f'generated-{rows}x{cols}-{req.rooms}rooms-{req.objects}objects-{req.seed}')}",
        f"seed = {req.seed}",
        f"time_limit = {int(limit)}",
        "",
        "[map]",
        "cell_size_m = 1.0",
        'grid = """',
        *layout.rows,
        '"""',
        "",
        "[map.rooms]",
        *(f"{letter} = {_q(name)}" for letter, name in layout.legend.items()),
        "",
        "[classes]",
        *(f"{parent} = [{', '.join(_q(s) for s in subs)}]" for parent, subs in classes.items()),
        "",
        "[generate]",
        f"per_class = {per_class}",
        "p_home = 0.95",
        "p_share_sibling_home = 0.5",
        "",
    ]
    for name, cls, room in leftover:
        out += ["[[objects]]", f"name = {_q(name)}", f"class = {_q(cls)}", f"room = {_q(room)}", ""]
    out += [
        "[knowledge]",
        f"fraction = {KNOWLEDGE_FRACTION}",
        "",
        "[robot]",
        f"start = [{layout.start[0]}, {layout.start[1]}]",
        "",
        "[human]",
        "presence_prob = 0.5",
        "answers = { correct = 0.7, unknown = 0.2, wrong = 0.1 }",
        "",
        "[sensing]",
        'model = "default"',
    ]
    return "\n".join(out) + "\n"
