"""What ``asppomdp check`` prints and writes: a table, a JSON document, JUnit XML.

Every form gives, per expectation, pass, fail or skip, each bound with what the runs measured
against it, and the run folder; a failure also lists the runs that missed, with their folders.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from bt.check.runs import ExpectResult, RunRecord

HEADERS = ("scenario", "expectation", "runs", "result", "measured against the bound", "run folder")


def runs_text(r: ExpectResult) -> str:
    e = r.expectation
    return f"{e.sim} seeds {e.seeds_text}" + (f" target {e.target}" if e.target else "")


def table(results: Sequence[ExpectResult]) -> str:
    """One line per expectation, columns aligned; the missed runs of each failure below."""
    rows = [
        (
            Path(r.file).name,
            r.expectation.label,
            runs_text(r),
            r.status.upper(),
            r.measured_text(),
            r.run_dir or "-",
        )
        for r in results
    ]
    widths = [max(len(h), *(len(row[i]) for row in rows)) for i, h in enumerate(HEADERS)]
    lines = ["  ".join(h.ljust(w) for h, w in zip(HEADERS, widths)).rstrip()]
    for row in rows:
        lines.append("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip())
    for r in results:
        if r.status == "fail":
            lines.append("")
            lines.append(f"FAILED {Path(r.file).name} {r.expectation.label}:")
            lines += ["  " + line for line in missed_lines(r)]
    n = {s: sum(1 for r in results if r.status == s) for s in ("pass", "fail", "skip")}
    lines.append("")
    lines.append(f"{n['pass']} passed, {n['fail']} failed, {n['skip']} skipped")
    return "\n".join(lines)


def missed_lines(r: ExpectResult) -> list[str]:
    """A line per run that missed a bound: seed, target, what it measured, its folder."""
    out = []
    for run in r.runs:
        if run.met:
            continue
        where = f"  [{run.run_dir}]" if run.run_dir else ""
        out.append(f"seed {run.seed} ({run.target}): {'; '.join(run.misses)}{where}")
    return out


def failure_text(r: ExpectResult) -> str:
    """The report of a failed expectation (the pytest plugin's failure report)."""
    e = r.expectation
    lines = [
        f"{Path(r.file).name} {e.label} ({runs_text(r)}): {r.success_text()}",
        *("  " + c.text() for c in r.criteria),
        "runs that missed:",
        *("  " + line for line in missed_lines(r)),
    ]
    if r.run_dir:
        lines.append(f"run folder: {r.run_dir}")
    return "\n".join(lines)


def result_json(r: ExpectResult) -> dict[str, Any]:
    e = r.expectation
    doc: dict[str, Any] = {
        "file": r.file,
        "scenario": r.scenario,
        "expectation": e.label,
        "key": e.key,
        "sim": e.sim,
        "seeds": list(e.seeds),
        "target": e.target,
        "status": r.status,
        "bounds": e.bounds(),
        "run_dir": r.run_dir,
    }
    if r.status == "skip":
        return doc
    doc["success"] = {
        "met": sum(x.met for x in r.runs),
        "runs": len(r.runs),
        "share": round(r.share, 6),
        "min_success": e.min_success,
    }
    doc["criteria"] = [
        {"key": c.key, "bound": c.bound, "met": c.met, "runs": c.runs, "measured": c.measured}
        for c in r.criteria
    ]
    doc["runs"] = [
        {
            "seed": x.seed,
            "target": x.target,
            "outcome": x.outcome,
            "error_cells": x.error_cells,
            "time_units": x.time_units,
            "kb_holds": x.kb,
            "met": x.met,
            "misses": list(x.misses),
            "run_dir": x.run_dir,
            **_targets_of(x),
        }
        for x in r.runs
    ]
    return doc


def _targets_of(x: RunRecord) -> dict[str, Any]:
    """A run of several targets: each one's outcome, error and time (``targets``)."""
    if not x.targets:
        return {}
    keys = ("target", "outcome", "error_cells", "time_units")
    return {"targets": [dict(zip(keys, t, strict=True)) for t in x.targets]}


def document(results: Sequence[ExpectResult]) -> dict[str, Any]:
    """The JSON document of ``check --json``."""
    return {
        "passed": all(r.status != "fail" for r in results),
        "counts": {s: sum(1 for r in results if r.status == s) for s in ("pass", "fail", "skip")},
        "expectations": [result_json(r) for r in results],
    }


def junit(results: Sequence[ExpectResult]) -> ET.ElementTree:
    """JUnit XML: one ``testsuite`` per scenario file, one ``testcase`` per expectation."""
    root = ET.Element("testsuites", name="asppomdp check")
    by_file: dict[str, list[ExpectResult]] = {}
    for r in results:
        by_file.setdefault(r.file, []).append(r)
    totals = {"tests": 0, "failures": 0, "skipped": 0}
    total_time = 0.0
    for file, rs in by_file.items():
        suite = ET.SubElement(root, "testsuite", name=file)
        counts = {
            "tests": len(rs),
            "failures": sum(r.status == "fail" for r in rs),
            "skipped": sum(r.status == "skip" for r in rs),
        }
        time_s = sum(r.wall_s() for r in rs)
        for k, v in counts.items():
            suite.set(k, str(v))
            totals[k] += v
        suite.set("errors", "0")
        suite.set("time", f"{time_s:.3f}")
        total_time += time_s
        for r in rs:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=f"{r.scenario}.{Path(file).stem}",
                name=r.expectation.label,
                time=f"{r.wall_s():.3f}",
            )
            if r.status == "skip":
                ET.SubElement(case, "skipped", message=f"sim {r.expectation.sim} not selected")
                continue
            if r.status == "fail":
                failure = ET.SubElement(case, "failure", message=r.success_text())
                failure.text = failure_text(r)
            out = ET.SubElement(case, "system-out")
            out.text = r.measured_text() + (f"\nrun folder: {r.run_dir}" if r.run_dir else "")
    for k, v in totals.items():
        root.set(k, str(v))
    root.set("errors", "0")
    root.set("time", f"{total_time:.3f}")
    tree = ET.ElementTree(root)
    ET.indent(tree)
    return tree


def write_junit(results: Sequence[ExpectResult], path: Path) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    junit(results).write(path, encoding="utf-8", xml_declaration=True)


__all__ = ["document", "failure_text", "junit", "table", "write_junit"]
