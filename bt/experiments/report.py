"""Summaries, CSV and PNG plots of an experiment's rows.

Per point: trials, success rate with a 95% Wilson interval, outcome counts, mean and median time
units, SPL, human queries and planning seconds per decision. Accuracy is DESIGN 10's: a present
target found within one cell (Chebyshev) of the truth, an absent one judged ``absent``.
"""

from __future__ import annotations

import csv
import math
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from bt.experiments.definitions import ROBOT_PAPER_RATIOS, Experiment, h3_point, h3_strategy


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """95% Wilson score interval of a success rate (``(0, 1)`` with no trials)."""
    if n == 0:
        return (0.0, 1.0)
    p = successes / n
    d = 1 + z * z / n
    centre = (p + z * z / (2 * n)) / d
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (max(0.0, centre - half), min(1.0, centre + half))


def _mean(values: Sequence[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None]
    return round(float(np.mean(v)), 6) if v else None


def _median(values: Sequence[float | None]) -> float | None:
    v = [float(x) for x in values if x is not None]
    return round(float(np.median(v)), 6) if v else None


def mean_ci95(values: Sequence[float | None]) -> list[float] | None:
    """A normal 95% interval of the mean (None below two values)."""
    v = np.array([float(x) for x in values if x is not None])
    if v.size < 2:
        return None
    half = 1.96 * float(v.std(ddof=1)) / float(np.sqrt(v.size))
    return [round(float(v.mean()) - half, 6), round(float(v.mean()) + half, 6)]


def _share(flags: Sequence[bool]) -> dict[str, Any]:
    """A share with its Wilson 95% interval."""
    n, k = len(flags), int(sum(bool(f) for f in flags))
    lo, hi = wilson(k, n)
    return {"share": round(k / n, 6) if n else None, "ci95": [round(lo, 6), round(hi, 6)]}


def summarise_point(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    n = len(rows)
    wins = sum(1 for r in rows if r["success"])
    lo, hi = wilson(wins, n)
    out: dict[str, Any] = {
        "trials": n,
        "success": round(wins / n, 6) if n else None,
        "success_ci95": [round(lo, 6), round(hi, 6)],
        "outcomes": dict(Counter(str(r.get("outcome")) for r in rows)),
    }
    if rows and rows[0].get("mode") == "asp":
        ranks = [r["asp_rank"] for r in rows if r["asp_rank"] is not None]
        out["top1"] = round(sum(1 for k in ranks if k == 1) / max(1, len(ranks)), 6)
        out["top2"] = round(sum(1 for k in ranks if k <= 2) / max(1, len(ranks)), 6)
        out["top1_ci95"] = _share([k == 1 for k in ranks])["ci95"]
        out["top2_ci95"] = _share([k <= 2 for k in ranks])["ci95"]
        return out
    out.update(
        {
            "time_units_mean": _mean([r["time_units"] for r in rows]),
            "time_units_ci95": mean_ci95([r["time_units"] for r in rows]),
            "time_units_median": _median([r["time_units"] for r in rows]),
            "spl_mean": _mean([r["spl"] for r in rows]),
            "error_cells_mean": _mean([r["error_cells"] for r in rows]),
            "human_queries_mean": _mean([r["human_queries"] for r in rows]),
            "planning_s_per_decision": _mean([r["planning_s_per_decision"] for r in rows]),
            "path_length_m_mean": _mean([r["path_length_m"] for r in rows]),
        }
    )
    return out


def summarise(exp: Experiment, rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    by_point: dict[str, list[dict[str, Any]]] = {}
    for r in rows:
        by_point.setdefault(r["point"], []).append(r)
    points = {label: summarise_point(rs) for label, rs in by_point.items()}
    doc: dict[str, Any] = {
        "experiment": exp.name,
        "what": exp.what,
        "paper": exp.paper,
        "sim": "+".join(sorted({str(r.get("sim", exp.sim)) for r in rows})) or exp.sim,
        "points": points,
    }
    if exp.name == "robot-baselines":
        doc["time_ratio_vs_ours"] = _time_ratios(rows)
        doc["trials_solved_by_both"] = _solved_by_both(rows)
    if exp.name == "merging":
        within = {label: _share([_error(r) <= 5 for r in rs]) for label, rs in by_point.items()}
        doc["share_error_le_5"] = {label: w["share"] for label, w in within.items()}
        doc["share_error_le_5_ci95"] = {label: w["ci95"] for label, w in within.items()}
    if exp.name == "planning":
        doc["paired"] = planning_pairs(rows)
    if exp.name == "multi-target":
        doc["paired"] = multi_target_pairs(rows)
    if exp.name == "h3-absent":
        doc["share_done_within_75"] = {
            label: round(float(np.mean([r["time_units"] <= 75 for r in rs])), 6)
            for label, rs in by_point.items()
        }
        # the paper's figure: present and absent targets together (50/50), per strategy
        pooled: dict[str, list[dict[str, Any]]] = {}
        for label, rs in by_point.items():
            pooled.setdefault(h3_strategy(label), []).extend(rs)
        doc["pooled"] = {
            mode: {
                "trials": len(rs),
                "done_within_75": _share([r["time_units"] <= 75 for r in rs]),
                "success": _share([bool(r["success"]) for r in rs]),
                "time_units_mean": _mean([r["time_units"] for r in rs]),
                "time_units_ci95": mean_ci95([r["time_units"] for r in rs]),
            }
            for mode, rs in pooled.items()
        }
    return doc


def _error(row: dict[str, Any]) -> float:
    e = row.get("error_cells")
    return math.inf if e is None else float(e)


def _time_ratios(rows: Sequence[dict[str, Any]]) -> dict[str, float | None]:
    """Per strategy, its total time over ours on the trials that both solved (the same seed and
    target, both successful); ``None`` when no trial was solved by both."""
    solved: dict[str, dict[tuple[Any, Any], float]] = {}
    for r in rows:
        if r.get("success"):
            solved.setdefault(r["point"], {})[(r["seed"], r["target"])] = float(r["time_units"])
    ours = solved.get("ours", {})
    out: dict[str, float | None] = {}
    for strategy in sorted({r["point"] for r in rows}):
        mine = solved.get(strategy, {})
        both = sorted(set(mine) & set(ours), key=repr)
        den = sum(ours[k] for k in both)
        out[strategy] = round(sum(mine[k] for k in both) / den, 6) if both and den > 0 else None
    return out


def trial_key(row: dict[str, Any]) -> tuple[str, str]:
    """Which trial a row is, whatever point ran it: ``(seed, target)``, as text (a run's rows
    and its CSV's read back pair alike). Every point of an experiment runs the same trials, so
    two points, or two runs, are compared on it."""
    return (str(row["seed"]), str(row["target"]))


def _solved_by_both(rows: Sequence[dict[str, Any]]) -> dict[str, int]:
    """Per strategy, how many trials it and ours both solved (what its time ratio averages)."""
    solved: dict[str, set[tuple[str, str]]] = {}
    for r in rows:
        if r.get("success"):
            solved.setdefault(r["point"], set()).add(trial_key(r))
    ours = solved.get("ours", set())
    return {p: len(solved.get(p, set()) & ours) for p in sorted({r["point"] for r in rows})}


def write_csv(path: Path, rows: Sequence[dict[str, Any]]) -> None:
    keys: list[str] = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with path.open("w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow(r)


def read_trials(path: Path) -> list[dict[str, Any]]:
    """The rows of a run's ``trials.csv`` (or a gzipped copy, ``.csv.gz``), with ``success``
    as a bool and ``time_units`` as a float; the other fields stay text."""
    import gzip

    opener = gzip.open if path.suffix == ".gz" else open
    with opener(path, "rt", newline="", encoding="utf-8") as fh:
        rows: list[dict[str, Any]] = list(csv.DictReader(fh))
    for r in rows:
        r["success"] = r.get("success") == "True"
        r["time_units"] = float(r["time_units"]) if r.get("time_units") else None
    return rows


def planning_pairs(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The planning experiment's trials paired on (seed, target), ASP planning against flat,
    per world and case: each planner's successes, and over the trials both solved the ratio of
    mean time (asp over flat), path length and decisions, with the 95% interval of the mean
    paired time difference (asp - flat)."""
    by: dict[str, dict[str, dict[tuple[str, str], dict[str, Any]]]] = {}
    for r in rows:
        group, _, planner = str(r["point"]).rpartition("/")
        by.setdefault(group, {}).setdefault(planner, {})[trial_key(r)] = r
    out: dict[str, Any] = {}
    for group, planners in by.items():
        flat, asp = planners.get("none", {}), planners.get("asp", {})
        keys = sorted(set(flat) & set(asp))
        both = [k for k in keys if flat[k]["success"] and asp[k]["success"]]
        out[group] = {
            "trials": len(keys),
            "success": [
                sum(bool(flat[k]["success"]) for k in keys),
                sum(bool(asp[k]["success"]) for k in keys),
            ],
            "solved_by_both": len(both),
            "time_ratio": _sum_ratio(flat, asp, both, "time_units"),
            "time_diff_ci95": mean_ci95(
                [float(asp[k]["time_units"]) - float(flat[k]["time_units"]) for k in both]
            ),
            "time_ratio_all": _sum_ratio(flat, asp, keys, "time_units"),
            "path_ratio": _sum_ratio(flat, asp, both, "path_length_m"),
            "decisions_ratio": _sum_ratio(flat, asp, both, "decisions"),
        }
    return out


def multi_target_pairs(rows: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """The multi-target experiment's trials paired on (seed, target), joint against
    sequential, per target count: the share of targets each search got right, the mean paired
    difference of that share (joint - sequential) with its 95% interval, each search's mean
    time, and the time ratio joint/sequential (ratio of the means, with its 95% interval by
    the delta method on the paired trials)."""
    by: dict[str, dict[str, dict[tuple[str, str], dict[str, Any]]]] = {}
    for r in rows:
        n, _, search = str(r["point"]).partition("/")
        by.setdefault(n, {}).setdefault(search, {})[trial_key(r)] = r
    out: dict[str, Any] = {}
    for n, searches in by.items():
        joint, seq = searches.get("joint", {}), searches.get("sequential", {})
        keys = sorted(set(joint) & set(seq))
        sj = [_target_share(joint[k]) for k in keys]
        ss = [_target_share(seq[k]) for k in keys]
        tj = np.array([float(joint[k]["time_units"]) for k in keys])
        ts = np.array([float(seq[k]["time_units"]) for k in keys])
        out[n] = {
            "trials": len(keys),
            "target_success": [_mean(ss), _mean(sj)],
            "success_diff_ci95": mean_ci95([a - b for a, b in zip(sj, ss, strict=True)]),
            "time_units_mean": [_mean(list(ts)), _mean(list(tj))],
            "time_ratio": round(float(tj.mean() / ts.mean()), 4) if keys else None,
            "time_ratio_ci95": _ratio_ci95(tj, ts),
        }
    return out


def _target_share(row: dict[str, Any]) -> float:
    """The share of a row's targets it got right (its ``targets_success``, ``1,0,1``)."""
    flags = [int(x) for x in str(row["targets_success"]).split(",")]
    return sum(flags) / len(flags)


def _ratio_ci95(num: np.ndarray, den: np.ndarray) -> list[float] | None:
    """95% interval of ``mean(num) / mean(den)`` over paired values (the delta method)."""
    if num.size < 2 or not den.mean() > 0:
        return None
    r = float(num.mean() / den.mean())
    half = 1.96 * float(np.std(num - r * den, ddof=1)) / (math.sqrt(num.size) * float(den.mean()))
    return [round(r - half, 4), round(r + half, 4)]


def _sum_ratio(
    flat: dict[tuple[str, str], dict[str, Any]],
    asp: dict[tuple[str, str], dict[str, Any]],
    keys: Sequence[tuple[str, str]],
    column: str,
) -> float | None:
    """``column``'s sum over ``keys`` of asp's rows over flat's (None without trials)."""
    den = sum(float(flat[k][column]) for k in keys)
    return round(sum(float(asp[k][column]) for k in keys) / den, 4) if keys and den else None


def paired_runs(a: Sequence[dict[str, Any]], b: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Two runs of one experiment compared trial by trial, paired on (point, seed, target):
    e.g. the grid and PyBullet (``asppomdp experiment NAME --sim bullet``) on the same trials.

    Per point: the paired trials, each run's successes, how many trials both score alike and
    end with the same outcome, each run's mean time and the mean paired difference (b - a)
    with its 95% interval; ``unpaired`` counts the trials only one run holds."""

    def key(r: dict[str, Any]) -> tuple[str, str, str]:
        return (str(r["point"]), *trial_key(r))

    ka, kb = {key(r): r for r in a}, {key(r): r for r in b}
    by_point: dict[str, list[tuple[str, str, str]]] = {}
    for k in ka:
        if k in kb:
            by_point.setdefault(k[0], []).append(k)
    points: dict[str, Any] = {}
    for label, ks in by_point.items():
        ra, rb = [ka[k] for k in ks], [kb[k] for k in ks]
        timed = [(x["time_units"], y["time_units"]) for x, y in zip(ra, rb)
                 if x["time_units"] is not None and y["time_units"] is not None]  # fmt: skip
        points[label] = {
            "trials": len(ks),
            "success": [sum(x["success"] for x in ra), sum(y["success"] for y in rb)],
            "success_agree": sum(x["success"] == y["success"] for x, y in zip(ra, rb)),
            "outcome_agree": sum(x.get("outcome") == y.get("outcome") for x, y in zip(ra, rb)),
            "time_units_mean": [_mean([t for t, _ in timed]), _mean([t for _, t in timed])],
            "time_diff_mean": _mean([u - t for t, u in timed]),
            "time_diff_ci95": mean_ci95([u - t for t, u in timed]),
        }
    both = sum(len(ks) for ks in by_point.values())
    return {
        "points": points,
        "trials": both,
        "success_agree": sum(p["success_agree"] for p in points.values()),
        "unpaired": [len(ka) - both, len(kb) - both],
    }


def plot(exp: Experiment, rows: Sequence[dict[str, Any]], summary: dict[str, Any], path: Path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    points = summary["points"]
    labels = list(points)
    fig, ax = plt.subplots(figsize=(6.4, 4.2), dpi=110)
    if exp.name == "h1-asp":
        x = [float(k) for k in labels]
        ax.plot(x, [points[k]["top1"] for k in labels], "o-", label="top-1 room")
        ax.plot(x, [points[k]["top2"] for k in labels], "s--", label="top-2 rooms")
        ax.set_ylabel("room accuracy")
        ax.set_ylim(0, 1.02)
    elif exp.name in ("h1-combined", "h2-human"):
        x = [float(k) for k in labels]
        acc = [points[k]["success"] for k in labels]
        lo = [points[k]["success_ci95"][0] for k in labels]
        hi = [points[k]["success_ci95"][1] for k in labels]
        ax.plot(x, acc, "o-", color="tab:blue", label="accuracy")
        ax.fill_between(x, lo, hi, color="tab:blue", alpha=0.2)
        ax.set_ylabel("localization accuracy")
        ax.set_ylim(0, 1.02)
        ax2 = ax.twinx()
        ax2.plot(x, [points[k]["time_units_mean"] for k in labels], "s--", color="tab:red",
                 label="time")  # fmt: skip
        ax2.set_ylabel("mean time units", color="tab:red")
        lines = ax.get_lines() + ax2.get_lines()
        # matplotlib types a label as object; a plotted line's label is always a str
        line_labels = [str(line.get_label()) for line in lines]
        ax.legend(lines, line_labels, fontsize=7, loc="lower right")
    elif exp.name == "merging":
        grid = np.arange(0, 16)
        for label in labels:
            errs = np.array([_error(r) for r in rows if r["point"] == label])
            ax.plot(grid, [(errs <= g).mean() for g in grid], "-", label=label)
        ax.set_ylabel("share of trials with error <= x")
        ax.set_ylim(0, 1.02)
        # where the strategies differ when the error CDFs saturate: how soon each localizes
        ins = ax.inset_axes((0.42, 0.1, 0.55, 0.5))
        for i, label in enumerate(labels):
            mine = [r for r in rows if r["point"] == label]
            t = np.sort([float(r["time_units"]) for r in mine if r["success"]])
            ins.step(t, np.arange(1, t.size + 1) / max(1, len(mine)), where="post", lw=1.2,
                     color=f"C{i}")  # fmt: skip
        ins.set_title("share localized within t time units", fontsize=6)
        ins.set_ylim(0, 1.02)
        ins.tick_params(labelsize=6)
        ins.grid(alpha=0.3)
    elif exp.name == "h3-absent":
        # the paper's figure: present and absent targets together, one line per strategy (a
        # strategy drawn over another, e.g. exact over off, is dashed)
        modes = list(dict.fromkeys(h3_strategy(label) for label in labels))
        drawn: list[np.ndarray] = []
        for i, mode in enumerate(modes):
            t = np.sort([r["time_units"] for r in rows if h3_strategy(r["point"]) == mode])
            style = "--" if any(np.array_equal(t, d) for d in drawn) else "-"
            drawn.append(t)
            ax.step(t, np.arange(1, t.size + 1) / max(1, t.size), where="post", ls=style, lw=1.6,
                    color=f"C{i}", label=f"{mode} (present + absent)")  # fmt: skip
        for i, mode in enumerate(modes):
            t = np.sort([r["time_units"] for r in rows if r["point"] == h3_point(mode, False)])
            ax.step(t, np.arange(1, t.size + 1) / max(1, t.size), where="post", ls=":", lw=1.0,
                    color=f"C{i}", label=f"{mode}, absent targets")  # fmt: skip
        ax.axvline(75, color="grey", lw=0.8, ls=":")
        ax.set_ylabel("share of trials done")
        ax.set_ylim(0, 1.02)
    elif exp.name == "multi-target":
        pairs = summary["paired"]
        ns = list(pairs)
        at = np.arange(len(ns), dtype=np.float64)
        ratio = [pairs[n]["time_ratio"] or 0 for n in ns]
        ci = [pairs[n]["time_ratio_ci95"] or [r, r] for n, r in zip(ns, ratio, strict=True)]
        err = np.array(
            [[r - c[0] for r, c in zip(ratio, ci)], [c[1] - r for r, c in zip(ratio, ci)]]
        )
        ax.bar(
            at, ratio, 0.5, yerr=err, capsize=4, color="tab:blue", label="time joint / sequential"
        )
        for xi, n in zip(at.tolist(), ns, strict=True):
            seq, joint = pairs[n]["target_success"]
            ax.annotate(f"right {joint:.2f} vs {seq:.2f}", (xi, 0.05), ha="center", fontsize=6)
        ax.set_xticks(at, [f"{n} target{'s' if n != '1' else ''}" for n in ns])
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.axhline(0.7, color="tab:red", lw=0.8, ls=":", label="the issue's 0.7")
        ax.set_ylabel("time, joint over sequential (95%)")
    elif exp.name == "planning":
        pairs = summary["paired"]
        groups = list(pairs)
        at = np.arange(len(groups), dtype=np.float64)
        ax.bar(at - 0.2, [pairs[g]["time_ratio"] or 0 for g in groups], 0.4, label="time")
        ax.bar(at + 0.2, [pairs[g]["path_ratio"] or 0 for g in groups], 0.4, label="path")
        ax.set_xticks(at, groups, rotation=60, ha="right", fontsize=6)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.axhline(0.7, color="tab:red", lw=0.8, ls=":")
        ax.set_ylabel("ASP planning over flat (trials both solved)")
    else:  # robot-baselines
        ratios = summary.get("time_ratio_vs_ours", {})
        names = [n for n in summary["points"] if n in ratios]  # the experiment's order
        ax.bar(names, [ratios[n] or 0 for n in names], color="tab:blue", label="measured")
        paper = [(i, ROBOT_PAPER_RATIOS[n]) for i, n in enumerate(names) if n in ROBOT_PAPER_RATIOS]
        if paper:
            xs, ys = zip(*paper)
            ax.scatter(xs, ys, marker="_", s=900, color="tab:red", zorder=3,
                       label="the paper (§4.1)")  # fmt: skip
        top = max([1.0, *(ratios[n] or 0 for n in names), *(v for _, v in paper)])
        ax.set_ylim(0, 1.25 * top)
        ax.legend(fontsize=7, loc="upper left", markerscale=0.4)
        ax.axhline(1.0, color="grey", lw=0.8)
        ax.set_ylabel("time relative to ours (trials both solved)")
    ax.set_xlabel(exp.x_label)
    sim = summary.get("sim", exp.sim)
    backend = "" if sim == exp.sim else f" (on the {sim} backend)"
    ax.set_title(f"{exp.name}: {exp.what}{backend}", fontsize=8)
    ax.grid(alpha=0.3)
    if ax.get_legend() is None and ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, loc="best")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


def _ci(share: float | None, ci: Sequence[float] | None, digits: int = 3) -> str:
    if share is None:
        return "–"
    text = f"{share:.{digits}f}"
    return text if ci is None else f"{text} [{ci[0]:.{digits}f}, {ci[1]:.{digits}f}]"


def _outcomes(p: dict[str, Any]) -> str:
    return ", ".join(f"{k} {v}" for k, v in sorted(p["outcomes"].items(), key=lambda kv: -kv[1]))


def markdown_table(summary: dict[str, Any]) -> str:
    """An experiment's summary (:func:`summarise`) as a Markdown table, one row a point: the
    figures docs/EXPERIMENTS.md gives, with their 95% intervals."""
    name, points = summary["experiment"], summary["points"]
    rows: list[list[str]] = []
    if name == "h1-asp":
        head = ["knowledge", "top-1", "top-2"]
        for label, p in points.items():
            rows.append([f"{float(label):.0%}", _ci(p["top1"], p["top1_ci95"]),
                         _ci(p["top2"], p["top2_ci95"])])  # fmt: skip
    elif name == "h3-absent":
        head = ["strategy", "done within 75 units", "accuracy", "mean time",
                "present: accuracy (ended absent)",
                "absent: accuracy, mean time (claimed a cell)"]  # fmt: skip
        for mode, pool in summary["pooled"].items():
            pres, absn = points[h3_point(mode, True)], points[h3_point(mode, False)]
            rows.append([
                mode,
                _ci(pool["done_within_75"]["share"], pool["done_within_75"]["ci95"]),
                _ci(pool["success"]["share"], pool["success"]["ci95"]),
                _ci(pool["time_units_mean"], pool["time_units_ci95"], 1),
                f"{pres['success']:.3f} ({pres['outcomes'].get('absent', 0)})",
                f"{absn['success']:.3f}, {absn['time_units_mean']:.1f} "
                f"({absn['outcomes'].get('found', 0)})",
            ])  # fmt: skip
    elif name == "multi-target":
        head = ["targets", "trials", "right sequential, joint", "joint − sequential (95%)",
                "mean time sequential, joint", "time joint / sequential (95%)"]  # fmt: skip
        for n, q in summary["paired"].items():
            ci, rci = q["success_diff_ci95"], q["time_ratio_ci95"]
            rows.append([
                n, str(q["trials"]),
                f"{q['target_success'][0]:.3f}, {q['target_success'][1]:.3f}",
                "–" if ci is None else f"[{ci[0]:+.3f}, {ci[1]:+.3f}]",
                f"{q['time_units_mean'][0]:.1f}, {q['time_units_mean'][1]:.1f}",
                "–" if q["time_ratio"] is None else f"{q['time_ratio']:.2f}"
                + ("" if rci is None else f" [{rci[0]:.2f}, {rci[1]:.2f}]"),
            ])  # fmt: skip
    elif name == "planning":
        head = ["world / case", "trials", "success flat, asp", "time asp / flat",
                "time asp − flat (95%)", "path asp / flat", "decisions asp / flat"]  # fmt: skip
        for group, q in summary["paired"].items():
            ci = q["time_diff_ci95"]
            rows.append([
                group, str(q["trials"]), f"{q['success'][0]}, {q['success'][1]}",
                "–" if q["time_ratio"] is None else f"{q['time_ratio']:.2f}",
                "–" if ci is None else f"[{ci[0]:.1f}, {ci[1]:.1f}]",
                "–" if q["path_ratio"] is None else f"{q['path_ratio']:.2f}",
                "–" if q["decisions_ratio"] is None else f"{q['decisions_ratio']:.2f}",
            ])  # fmt: skip
    else:
        head = {"h1-combined": ["knowledge"], "h2-human": ["threshold"]}.get(name, ["strategy"])
        head = [*head, "accuracy", "mean time (units)"]
        if name == "merging":
            head.insert(1, "share with error ≤ 5 cells")
        if name == "h1-combined":
            head.append("SPL")
        if name == "h2-human":
            head.append("questions a mission")
        if name == "robot-baselines":
            head.append("time over ours (trials both solved)")
        head.append("outcomes")
        for label, p in points.items():
            row = [f"{float(label):.0%}" if name == "h1-combined" else label,
                   _ci(p["success"], p["success_ci95"]),
                   _ci(p["time_units_mean"], p["time_units_ci95"], 1)]  # fmt: skip
            if name == "merging":
                row.insert(1, _ci(summary["share_error_le_5"][label],
                                  summary["share_error_le_5_ci95"][label]))  # fmt: skip
            if name == "h1-combined":
                row.append("–" if p["spl_mean"] is None else f"{p['spl_mean']:.2f}")
            if name == "h2-human":
                row.append(f"{p['human_queries_mean']:.1f}")
            if name == "robot-baselines":
                ratio = summary["time_ratio_vs_ours"].get(label)
                both = summary["trials_solved_by_both"].get(label)
                row.append("–" if ratio is None else f"{ratio:.2f} ({both})")
            row.append(_outcomes(p))
            rows.append(row)
    lines = ["| " + " | ".join(head) + " |", "| " + " | ".join("---" for _ in head) + " |"]
    lines += ["| " + " | ".join(r) + " |" for r in rows]
    return "\n".join(lines)
