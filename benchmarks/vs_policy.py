"""Benchmark: `info-gain` decision time and VS belief-update time on 15x15 and 50x50 grids.

Decisions are timed inside simulated searches (the robot moves to each chosen viewpoint, so the
distance field from a new cell is part of most decisions); the first decision on a grid also
builds its action set, which is reported apart as ``build_ms``. Targets: decision <= 2 ms on
15x15 and <= 50 ms on 50x50; update <= 100 us on 15x15.

``sp``: the scene-processing controller's decision (``SceneProcessor.next_action``) in scenes
like a mission's (the shipped sensing model's operators and regions; a random initial belief,
distances, bearings and clutter priors per scene; each operator's output drawn from its
calibrated rate for a target in the belief's most likely region). Target: <= 0.3 ms.

``targets``: the decision for 3 targets at once (a stack of their beliefs, the info summed)
against the decision for the first alone, on the same beliefs of simulated searches, timed in
alternated order at each decision. Target: the ratio at most 2.

    python benchmarks/vs_policy.py --json
"""

from __future__ import annotations

import argparse
import json
import string
import sys
import time

import numpy as np

from pomdp.grid_model import SearchGrid
from pomdp.policies import make_policy
from pomdp.sensing import load_sensing_model
from pomdp.sp_pomdp import SceneContext, SceneProcessor, SPConfig
from pomdp.vs_pomdp import VSPomdp
from robot.floorplan import FloorPlan

# Worlds (also used by peer_pomdp_py.py), built through robot.floorplan as the tree builds them.
OFFICE = """\
...............
.####+###+####.
.#aaaaa#bbbbb#.
.#aaaaa#bbbbb#.
.#aaaaa#bbbbb#.
.#aaaaa#bbbbb#.
.#aaaaa#bbbbb#.
.#############.
.#ccccc#ddddd#.
.#ccccc#ddddd#.
.#ccccc#ddddd#.
.#ccccc#ddddd#.
.#ccccc#ddddd#.
.####+###+####.
..............."""


def floor_50() -> tuple[tuple[str, ...], dict[str, str]]:
    """4x4 rooms of 9x9 cells, each walled with one door, hallways between: a 50x50 map."""
    rows = [["."] * 50 for _ in range(50)]
    legend = {}
    letters = iter(string.ascii_letters)
    for i in range(4):
        for j in range(4):
            letter = next(letters)
            legend[letter] = f"room{i}{j}"
            r0, c0 = 1 + 12 * i, 1 + 12 * j  # wall box [r0, r0+10] x [c0, c0+10]
            for r in range(r0, r0 + 11):
                for c in range(c0, c0 + 11):
                    edge = r in (r0, r0 + 10) or c in (c0, c0 + 10)
                    rows[r][c] = "#" if edge else letter
            door = (r0, c0 + 5) if i % 2 == 0 else (r0 + 10, c0 + 5)
            rows[door[0]][door[1]] = "+"
    return tuple("".join(r) for r in rows), legend


def search_grid(plan: FloorPlan) -> SearchGrid:
    return SearchGrid.from_arrays(
        plan.room_index, plan.opaque, plan.passable, plan.cell_size_m, plan.rooms
    )


def office_grid() -> SearchGrid:
    rows = tuple(OFFICE.splitlines())
    legend = {"a": "lab", "b": "office", "c": "kitchen", "d": "conference"}
    return search_grid(FloorPlan(rows, 1.0, legend))


def grid_50() -> SearchGrid:
    rows, legend = floor_50()
    return search_grid(FloorPlan(rows, 1.0, legend))


def room_prior(grid: SearchGrid, rng: np.random.Generator) -> np.ndarray:
    """A synthetic ASP prior over rooms: a Dirichlet mean with one favoured room."""
    alpha = np.full(grid.n_rooms, 0.5)
    alpha[rng.integers(grid.n_rooms)] += 4.0
    return alpha / alpha.sum()


def bench(grid, name: str, trials: int, seed: int) -> dict[str, float]:
    sensing = load_sensing_model()
    t0 = time.perf_counter()
    vs = VSPomdp(grid, sensing)
    build_ms = (time.perf_counter() - t0) * 1e3
    rng = np.random.default_rng(seed)
    policy = make_policy("info-gain", rng)
    hallway = np.argwhere(np.asarray(grid.passable) & (np.asarray(grid.room_index) < 0))
    decisions, updates = [], []
    for trial in range(trials):
        target = int(rng.integers(grid.n_states))
        b = grid.uniform_belief()
        row, col = hallway[rng.integers(len(hallway))]
        robot = (int(row), int(col))
        t = 0.0
        while t < 100 and b.max() <= 0.8:
            s = time.perf_counter()
            a = policy.choose(b, robot, vs)
            decisions.append(time.perf_counter() - s)
            t += float(vs.action_times(robot)[a.index])
            robot = a.viewpoint_cell
            detected = bool(rng.random() < vs.likelihood(a.index, True)[target])
            s = time.perf_counter()
            b, _ = vs.update(b, a.index, detected)
            updates.append(time.perf_counter() - s)
        print(f"[vs_policy] {name}: trial {trial + 1}/{trials}", file=sys.stderr)
    d = np.array(decisions)
    u = np.array(updates)
    return {
        "decision_ms": round(float(d.mean() * 1e3), 4),
        "update_us": round(float(u.mean() * 1e6), 2),
        "decision_ms_p95": round(float(np.percentile(d, 95) * 1e3), 4),
        "update_us_p95": round(float(np.percentile(u, 95) * 1e6), 2),
        "decisions": int(d.size),
        "n_states": grid.n_states,
        "n_actions": vs.actions.n_actions,
        "build_ms": round(build_ms, 1),
    }


def bench_targets(grid, name: str, trials: int, seed: int, n_targets: int = 3) -> dict[str, float]:
    """Decision time for ``n_targets`` targets over one target's, alternated at each decision."""
    vs = VSPomdp(grid, load_sensing_model())
    rng = np.random.default_rng(seed)
    one, many = make_policy("info-gain", rng), make_policy("info-gain", rng)
    hallway = np.argwhere(np.asarray(grid.passable) & (np.asarray(grid.room_index) < 0))
    single: list[float] = []
    joint: list[float] = []
    for trial in range(trials):
        truth = rng.integers(grid.n_states, size=n_targets)
        beliefs = [grid.uniform_belief() for _ in range(n_targets)]
        row, col = hallway[rng.integers(len(hallway))]
        robot = (int(row), int(col))
        for step in range(30):
            stack = np.stack(beliefs)
            timed = [(single, one, beliefs[0]), (joint, many, stack)]
            for out, policy, b in timed if step % 2 else timed[::-1]:
                s = time.perf_counter()
                a = policy.choose(b, robot, vs)
                out.append(time.perf_counter() - s)
            robot = a.viewpoint_cell  # the joint decision's look
            for t in range(n_targets):
                seen = bool(rng.random() < vs.likelihood(a.index, True)[truth[t]])
                beliefs[t], _ = vs.update(beliefs[t], a.index, seen)
        print(f"[vs_policy] {name} targets: trial {trial + 1}/{trials}", file=sys.stderr)
    d1, dn = np.array(single), np.array(joint)
    return {
        "targets": n_targets,
        "decision_ms_one": round(float(np.median(d1) * 1e3), 4),
        f"decision_ms_{n_targets}": round(float(np.median(dn) * 1e3), 4),
        "ratio_median": round(float(np.median(dn) / np.median(d1)), 3),
        "ratio_mean": round(float(dn.mean() / d1.mean()), 3),
        "decisions": int(d1.size),
    }


def bench_sp(scenes: int, seed: int) -> dict[str, float]:
    """SP decision times over ``scenes`` scenes (see the module docstring)."""
    rng = np.random.default_rng(seed)
    cfg = SPConfig.from_sensing(load_sensing_model().sp)
    n_r = cfg.n_regions
    times: list[float] = []
    for _ in range(scenes):
        b0 = rng.dirichlet(np.ones(n_r + 1))
        ctx = SceneContext(
            rng.uniform(0.8, 4.0, n_r), rng.dirichlet(np.ones(3), n_r), rng.uniform(0, 30, n_r)
        )
        assert ctx.bearing_deg is not None
        sp = SceneProcessor(cfg, b0, ctx, info_value=float(rng.uniform(1.0, 50.0)))
        truth = int(np.argmax(b0))
        while True:
            t0 = time.perf_counter()
            act = sp.next_action()
            times.append(time.perf_counter() - t0)
            if act.terminal:
                break
            assert act.operator is not None and act.region is not None
            op = cfg.operators[act.index // n_r]
            state = "target" if act.region == truth else "empty"
            p = float(op.p_positive(state, ctx.distance_m[act.region], ctx.bearing_deg[act.region]))
            sp.update(act, bool(rng.random() < p))
    t = np.array(times)
    return {
        "decision_ms": round(float(t.mean() * 1e3), 4),
        "decision_ms_p95": round(float(np.percentile(t, 95) * 1e3), 4),
        "decisions": int(t.size),
        "scenes": scenes,
        "regions": n_r,
        "operators": len(cfg.operators),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON document on stdout")
    ap.add_argument("--trials", type=int, default=20, help="simulated searches per grid")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sp-scenes", type=int, default=300, help="scenes for the SP decision time")
    args = ap.parse_args(argv)
    out = {
        "grid15": bench(office_grid(), "grid15", args.trials, args.seed),
        "grid50": bench(grid_50(), "grid50", args.trials, args.seed),
        "sp": bench_sp(args.sp_scenes, args.seed),
        "targets15": bench_targets(office_grid(), "grid15", args.trials, args.seed),
        "targets50": bench_targets(grid_50(), "grid50", args.trials, args.seed),
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for k, v in out.items():
            print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
