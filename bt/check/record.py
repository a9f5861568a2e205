"""``asppomdp check --record``: what the runs measured, written into the file as expectations.

Each selected ``[[expect]]`` table keeps the runs it names (``sim``, ``seeds``, ``target``, ...),
its ``kb_holds`` and the set of bounds it chose, and gets new values for them from its runs,
loosened by ``margin`` (a fraction, default 0.2):

- ``outcome``: the most common outcome over the seeds (the first seen among equals); the runs
  with that outcome are the *typical* runs the next two bounds are taken over;
- ``max_time_units``: the worst time × (1 + margin), rounded up to 0.1;
- ``max_error_cells``: the worst error × (1 + margin) rounded up, and at least 1 cell when the
  margin is positive (a claim within one cell is accurate, DESIGN 10); dropped when the outcome
  is no longer ``found``;
- ``min_success``: the share of runs that meet the new bounds × (1 − margin), rounded down to
  0.01 (at least 0.01).

``--seeds`` adds a new table (``--sim``, default grid, and ``--target``) with every bound.

The file is edited as text: only the lines of those bound keys change, new keys go after the
table's last key and new tables after the last ``[[expect]]`` table, so every other line and
comment stays as it was. The new text is read back and must hold exactly the intended tables,
and validate, before anything is written; every file is edited only once all of them are ready.
"""

from __future__ import annotations

import json
import math
import re
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import tomllib

from asppomdp.errors import AspPomdpError, ScenarioError
from asppomdp.files import write_atomic
from bt.check.runs import (
    ExpectResult,
    Plan,
    RunRecord,
    ScenarioFile,
    draw_world,
    execute,
    judge,
    judge_run,
    load_files,
)
from robot.scenario.expect import Expectation, check_target, parse_seed_text, parse_seeds
from robot.scenario.load import parse_scenario

RUN_BOUNDS = ("outcome", "max_error_cells", "max_time_units")
_EXPECT_HEADER = re.compile(r"[ \t]*\[\[[ \t]*expect[ \t]*\]\][ \t]*(#.*)?")
_TABLE_HEADER = re.compile(r"[ \t]*\[")
_BLANK_OR_COMMENT = re.compile(r"[ \t]*(#.*)?")
_RECORDED = "recorded by asppomdp check --record"


@dataclass(frozen=True)
class Recorded:
    """One file's new text and its expectations judged, with their new bounds, on the runs
    just made."""

    path: Path
    text: str
    results: tuple[ExpectResult, ...]


# --------------------------------------------------------------------------- bounds
def time_bound(worst: float, margin: float) -> float:
    return max(0.1, math.ceil(round(worst * (1 + margin) * 10, 6)) / 10)


def error_bound(worst: int, margin: float) -> int:
    if margin == 0:
        return worst
    return max(1, math.ceil(round(worst * (1 + margin), 6)))


def share_bound(share: float, margin: float) -> float:
    return max(0.01, math.floor(round(share * (1 - margin) * 100, 6)) / 100)


def recorded_bounds(
    e: Expectation, runs: Sequence[RunRecord], margin: float, keys: Sequence[str]
) -> dict[str, Any]:
    """New values of the bounds ``keys`` (and ``min_success``) of ``e`` from its runs."""
    out: dict[str, Any] = {}
    typical = list(runs)
    outcome = None
    if "outcome" in keys:
        outcome = Counter(r.outcome for r in runs).most_common(1)[0][0]
        out["outcome"] = outcome
        typical = [r for r in runs if r.outcome == outcome]
    if "max_error_cells" in keys and outcome in (None, "found"):
        errors = [r.error_cells for r in typical if r.error_cells is not None]
        if errors:
            out["max_error_cells"] = error_bound(max(errors), margin)
    if "max_time_units" in keys:
        out["max_time_units"] = time_bound(max(r.time_units for r in typical), margin)
    probe = replace(
        e,
        outcome=out.get("outcome"),
        max_error_cells=out.get("max_error_cells"),
        max_time_units=out.get("max_time_units"),
        min_success=1.0,
    )
    met = sum(judge_run(probe, r).met for r in runs)
    if met == 0:
        raise AspPomdpError(
            f"{e.key}: no run holds its kb_holds ({', '.join(a.text for a in e.kb_holds)}); "
            "edit them, nothing was written"
        )
    out["min_success"] = share_bound(met / len(runs), margin)
    return out


# --------------------------------------------------------------------------- text surgery
def _top_level(lines: Sequence[str]) -> list[bool]:
    """For each line, whether it starts outside any multi-line string or array (so a header or
    key written at its start is the file's own)."""
    flags = []
    ml: str | None = None  # '"""' or "'''" while inside a multi-line string
    depth = 0
    for line in lines:
        flags.append(ml is None and depth == 0)
        if ml is None and depth == 0 and _TABLE_HEADER.match(line):
            continue  # a table header: its brackets are not an array
        i = 0
        while i < len(line):
            if ml is not None:
                j = line.find(ml, i)
                if ml == '"""':  # skip escaped quotes
                    while j > 0 and line[j - 1] == "\\" and not line[:j].endswith("\\\\"):
                        j = line.find(ml, j + 1)
                if j < 0:
                    break
                i, ml = j + 3, None
                continue
            ch = line[i]
            if ch == "#":
                break
            if line.startswith('"""', i) or line.startswith("'''", i):
                ml, i = line[i : i + 3], i + 3
                continue
            if ch in "\"'":
                j = i + 1
                while j < len(line) and line[j] != ch:
                    j += 2 if ch == '"' and line[j] == "\\" else 1
                i = j + 1
                continue
            if ch in "[{":
                depth += 1
            elif ch in "]}":
                depth -= 1
            i += 1
    return flags


def _value_text(key: str, value: Any) -> str:
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string for the plain names used here
    if isinstance(value, bool):
        raise TypeError(key)
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, list):
        return "[" + ", ".join(_value_text(key, v) for v in value) + "]"
    raise TypeError(key)


def _key_re(key: str) -> re.Pattern[str]:
    return re.compile(
        rf"(?P<lead>[ \t]*(?:{key}|\"{key}\"|'{key}')[ \t]*=[ \t]*)(?P<value>[^#]*?)"
        rf"(?P<trail>[ \t]*(?:#.*)?)"
    )


def _match_key(line: str, keys: Sequence[str]) -> tuple[str | None, re.Match[str] | None]:
    """The key among ``keys`` that ``line`` sets, with its match (lead, value, trail)."""
    for key in keys:
        m = _key_re(key).fullmatch(line)
        if m is not None:
            return key, m
    return None, None


def _edit_block(body: list[str], top: list[bool], sets: dict[str, Any], drop: set[str]) -> None:
    """Set and drop single-line keys of one table's body in place; new keys after its last."""
    remaining = dict(sets)
    keep: list[tuple[str, bool]] = []
    for line, is_top in zip(body, top):
        key, m = _match_key(line, [*remaining, *sorted(drop)]) if is_top else (None, None)
        if key in drop:
            continue
        if key is not None and m is not None:
            line = m["lead"] + _value_text(key, remaining.pop(key)) + m["trail"]
        keep.append((line, is_top))
    last = max((i for i, (ln, t) in enumerate(keep) if not (t and _blank(ln))), default=-1)
    new = [f"{key} = {_value_text(key, v)}" for key, v in remaining.items()]
    body[:] = [ln for ln, _ in keep[: last + 1]] + new + [ln for ln, _ in keep[last + 1 :]]


def _blank(line: str) -> bool:
    return _BLANK_OR_COMMENT.fullmatch(line) is not None


def _expect_blocks(
    lines: list[str], source: str, n_tables: int
) -> tuple[list[tuple[int, int, int]], list[bool]]:
    """Each ``[[expect]]`` table's header line, its last line of content and where the next
    table starts; and which lines start at top level."""
    top = _top_level(lines)
    headers = [i for i, ln in enumerate(lines) if top[i] and _TABLE_HEADER.match(ln)]
    expect = [i for i in headers if _EXPECT_HEADER.fullmatch(lines[i])]
    if len(expect) != n_tables:
        raise ScenarioError(
            source, "expect", "write the expectations as [[expect]] tables to record into them"
        )
    blocks = []
    for h in expect:
        end = next((i for i in headers if i > h), len(lines))
        last = max((i for i in range(h + 1, end) if not (top[i] and _blank(lines[i]))), default=h)
        blocks.append((h, last, end))
    return blocks, top


def rewrite(
    text: str,
    source: str,
    edits: dict[int, tuple[dict[str, Any], set[str]]],
    new_tables: Sequence[dict[str, Any]],
    comment: str,
) -> str:
    """``text`` with the ``[[expect]]`` tables at the indices of ``edits`` given new values
    (``sets``) and keys removed (``drop``), and ``new_tables`` added after the last one."""
    raw = tomllib.loads(text)
    tables = raw.get("expect", [])
    if not isinstance(tables, list):
        raise ScenarioError(source, "expect", "write the expectations as [[expect]] tables")
    lines = text.splitlines()
    blocks, top = _expect_blocks(lines, source, len(tables))
    for index in sorted(edits, reverse=True):
        sets, drop = edits[index]
        h, _, end = blocks[index]
        if _EXPECT_HEADER.fullmatch(lines[h]) and f"# {_RECORDED}" in lines[h]:
            lines[h] = lines[h].split("#", 1)[0] + f"# {comment}"  # the margin it now has
        body = lines[h + 1 : end]
        _edit_block(body, top[h + 1 : end], sets, drop)
        lines[h + 1 : end] = body
    if new_tables:
        blocks, _ = _expect_blocks(lines, source, len(tables))
        at = blocks[-1][1] + 1 if blocks else len(lines)
        while not blocks and at > 0 and not lines[at - 1].strip():
            at -= 1  # after the file's last content, not its trailing blank lines
        added: list[str] = []
        for t in new_tables:
            added += ["", f"[[expect]]  # {comment}"]
            added += [f"{k} = {_value_text(k, v)}" for k, v in t.items()]
        if at < len(lines) and lines[at].strip():
            added.append("")
        lines[at:at] = added
    new_text = "\n".join(lines) + "\n"
    # read it back: exactly the intended tables, everything else as it was
    want = [dict(t) for t in tables]
    for index, (sets, drop) in edits.items():
        want[index].update(sets)
        for key in drop:
            want[index].pop(key, None)
    want += [dict(t) for t in new_tables]
    try:
        got = tomllib.loads(new_text)
    except tomllib.TOMLDecodeError:
        got = {}
    rest = {k: v for k, v in raw.items() if k != "expect"}
    if got.get("expect") != want or {k: v for k, v in got.items() if k != "expect"} != rest:
        raise ScenarioError(source, "expect", "could not rewrite the tables safely; edit by hand")
    return new_text


# --------------------------------------------------------------------------- the command
def parse_seed_option(text: str) -> tuple[Any, str]:
    """``--seeds 100-119`` or ``--seeds 1,2,3``: the value to write and its seeds' text."""
    seeds = parse_seed_text(text)
    if "-" in text:
        return text.replace(" ", ""), text
    return list(seeds), text


def record(
    args: Sequence[str],
    *,
    margin: float = 0.2,
    sim: str | None = None,
    seeds: str | None = None,
    target: str | None = None,
    jobs: int = 1,
    out_dir: Path | None = None,
    on_run: Callable[[RunRecord], None] | None = None,
) -> list[Recorded]:
    """Run the expectations of the files named by ``args`` (those of ``sim``; with ``seeds``
    also a new one each) and return each file's new text, not yet written."""
    if not 0 <= margin < 1:
        raise AspPomdpError(f"--margin: {margin} is not in [0, 1)")
    if target is not None and seeds is None:
        raise AspPomdpError("--target: only with --seeds (a new expectation)")
    new_seeds = parse_seed_option(seeds) if seeds is not None else None
    files = load_files(args, out_dir, need_expectations=new_seeds is None)
    p = Plan(files)
    added: dict[str, Expectation] = {}
    for sf in files:
        for e in sf.scenario.expectations:
            p.entries.append((sf, e, sim is None or e.sim == sim))
        if new_seeds is not None:
            e = _new_expectation(sf, new_seeds, sim or "grid", target)
            p.entries.append((sf, e, True))
            added[str(sf.path)] = e
    if not p.selected:
        raise AspPomdpError(f"check: no [[expect]] table with sim = {sim!r} to record")
    results = execute(p, jobs, on_run)
    comment = f"{_RECORDED}, margin {margin:g}"
    out = []
    for sf in files:
        mine = [r for r in results if r.file == str(sf.path) and r.status != "skip"]
        edits: dict[int, tuple[dict[str, Any], set[str]]] = {}
        new_tables = []
        for r in mine:
            e = r.expectation
            is_new = added.get(str(sf.path)) is e
            keys = RUN_BOUNDS if is_new else [k for k in RUN_BOUNDS if getattr(e, k) is not None]
            try:
                bounds = recorded_bounds(e, r.runs, margin, keys)
            except AspPomdpError as exc:
                raise ScenarioError(str(sf.path), e.key, str(exc).split(": ", 1)[1]) from None
            if is_new:
                table: dict[str, Any] = {"sim": e.sim, "seeds": new_seeds[0] if new_seeds else []}
                if e.target is not None:
                    table["target"] = e.target
                new_tables.append({**table, **bounds})
            else:
                drop = {k for k in RUN_BOUNDS if getattr(e, k) is not None} - set(bounds)
                edits[e.index] = (bounds, drop)
        text = sf.path.read_text(encoding="utf-8")
        new_text = rewrite(text, str(sf.path), edits, new_tables, comment)
        scenario = parse_scenario(tomllib.loads(new_text), str(sf.path), sf.path.parent)
        fresh = ScenarioFile(sf.path, scenario, sf.out_dir)
        judged = []
        for r in mine:
            e = scenario.expectations[r.expectation.index]
            runs = [judge_run(e, run) for run in r.runs]
            judged.append(judge(fresh, e, runs))
        out.append(Recorded(sf.path, new_text, tuple(judged)))
    return out


def _new_expectation(
    sf: ScenarioFile, seeds: tuple[Any, str], sim: str, target: str | None
) -> Expectation:
    s = sf.scenario
    src = str(sf.path)
    if target is not None:
        check_target(target, src, "--target", s.object_names(), s.hierarchy.primary)
    seed_tuple, seeds_text = parse_seeds(seeds[0], "--seeds", "seeds")
    e = Expectation(
        index=len(s.expectations),
        name=None,
        sim=sim,
        seeds=seed_tuple,
        seeds_text=seeds_text,
        target=target,
        policy=None,
        merge=None,
        outcome=None,
        max_error_cells=None,
        max_time_units=None,
        min_success=1.0,
        kb_holds=(),
    )
    draw_world(s, e)
    return e


def write(recorded: Sequence[Recorded]) -> None:
    """Write each file's new text (through a temporary file beside it, then a rename)."""
    for rec in recorded:
        write_atomic(rec.path, rec.text)


__all__ = ["Recorded", "record", "recorded_bounds", "rewrite", "write"]
