"""Peer benchmark: our `info-gain` VS policy against pomdp_py's POUCT on the same search problem.

Both agents face the same world (the paper's 15x15 office), sensing model (the packaged
default), prior (a synthetic ASP room prior merged by Bayes into the uniform belief; the target
is drawn from it), time limit (100 units), action set (look at cell ``i`` from the viewpoint of
``i`` nearest the robot), exact belief update and termination (found when one cell's belief
exceeds 0.8; success if within one cell of the truth), on the same seeds. Only the planner
differs. pomdp_py's models (``SearchState``: target cell and robot cell; ``Look(i)``;
``Detection``) use our sensing tables; its reward is the negative time of an action plus
``bonus`` (default 100; 10 left POUCT mostly timing out) times the probability that it detects
the target, and POUCT plans with a budget of ``--budget`` seconds a step (default 0.1). Ours is
run on the same action set ("ours") and, for reference, with every viewpoint of each cell
("ours_all_viewpoints").

    python benchmarks/peer_pomdp_py.py --json [--seeds 30] [--budget 0.1]
"""

from __future__ import annotations

import argparse
import json
import random
import sys
import time
from collections.abc import Callable

import numpy as np
import pomdp_py
from vs_policy import office_grid, room_prior  # this script's folder is on sys.path

from pomdp.merging import merge_bayesian
from pomdp.policies import make_policy
from pomdp.sensing import load_sensing_model
from pomdp.vs_pomdp import VSPomdp

TIME_LIMIT = 100.0
FOUND = 0.8


class Tables:
    """Per-robot-cell lookups shared by the pomdp_py models (our action set, cached)."""

    def __init__(self, vs: VSPomdp) -> None:
        self.vs = vs
        acts = vs.actions
        self.w = vs.grid.shape[1]
        self.pair = {(int(acts.viewpoint_flat[k]), int(acts.target_states[k])): k
                     for k in range(acts.n_actions)}  # fmt: skip
        self._near: dict[int, np.ndarray] = {}
        self._times: dict[int, np.ndarray] = {}
        self._lik: dict[int, np.ndarray] = {}

    def cell(self, flat: int) -> tuple[int, int]:
        return (flat // self.w, flat % self.w)

    def near(self, robot: int) -> np.ndarray:
        hit = self._near.get(robot)
        if hit is None:
            times = self.vs.action_times(self.cell(robot))
            near = self.vs.actions.nearest_actions(times)
            hit = np.full(self.vs.n_states, -1, dtype=np.int64)
            hit[self.vs.actions.target_states[near]] = near
            self._near[robot] = hit
            self._times[robot] = times
        return hit

    def time(self, robot: int, k: int) -> float:
        self.near(robot)
        return float(self._times[robot][k])

    def p_detect(self, k: int, target: int) -> float:
        row = self._lik.get(k)
        if row is None:
            row = self._lik[k] = self.vs.likelihood(k, True)
        return float(row[target])


class SearchState(pomdp_py.State):
    def __init__(self, target: int, robot: int) -> None:
        self.target = target
        self.robot = robot

    def __hash__(self) -> int:
        return hash((self.target, self.robot))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SearchState) and (self.target, self.robot) == (
            other.target,
            other.robot,
        )


class Look(pomdp_py.Action):
    def __init__(self, cell: int) -> None:
        self.cell = cell

    def __hash__(self) -> int:
        return self.cell

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Look) and self.cell == other.cell


class Detection(pomdp_py.Observation):
    def __init__(self, detected: bool) -> None:
        self.detected = detected

    def __hash__(self) -> int:
        return int(self.detected)

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Detection) and self.detected == other.detected


class Transition(pomdp_py.TransitionModel):
    def __init__(self, tables: Tables) -> None:
        self.t = tables

    def sample(self, state, action):
        k = int(self.t.near(state.robot)[action.cell])
        if k < 0:
            return SearchState(state.target, state.robot)
        return SearchState(state.target, int(self.t.vs.actions.viewpoint_flat[k]))

    def probability(self, next_state, state, action):
        return float(self.sample(state, action) == next_state)


class Observe(pomdp_py.ObservationModel):
    def __init__(self, tables: Tables) -> None:
        self.t = tables

    def _p(self, next_state, action) -> float:
        k = self.t.pair.get((next_state.robot, action.cell))
        return self.t.vs.epsilon if k is None else self.t.p_detect(k, next_state.target)

    def probability(self, observation, next_state, action):
        p = self._p(next_state, action)
        return p if observation.detected else 1.0 - p

    def sample(self, next_state, action):
        return Detection(random.random() < self._p(next_state, action))

    def get_all_observations(self):
        return [Detection(True), Detection(False)]


class Reward(pomdp_py.RewardModel):
    def __init__(self, tables: Tables, bonus: float) -> None:
        self.t = tables
        self.bonus = bonus

    def sample(self, state, action, next_state):
        k = int(self.t.near(state.robot)[action.cell])
        if k < 0:
            return -1.0
        return -self.t.time(state.robot, k) + self.bonus * self.t.p_detect(k, state.target)


class Rollout(pomdp_py.RolloutPolicy):
    def __init__(self, n_states: int) -> None:
        self.actions = [Look(i) for i in range(n_states)]

    def sample(self, state):
        return random.choice(self.actions)

    def rollout(self, state, history=None):
        return random.choice(self.actions)

    def get_all_actions(self, state=None, history=None):
        return self.actions


def episode(vs: VSPomdp, seed: int, decide: Callable, after: Callable | None = None) -> dict:
    """One search; ``decide(belief, robot_cell) -> action index``; same draws for every agent."""
    g = vs.grid
    world = np.random.default_rng(seed)
    prior = merge_bayesian(g.uniform_belief(), room_prior(g, world), g)
    target = int(world.choice(g.n_states, p=prior))
    hallway = np.argwhere(np.asarray(g.passable) & (np.asarray(g.room_index) < 0))
    row, col = hallway[world.integers(len(hallway))]
    robot = (int(row), int(col))
    obs_rng = np.random.default_rng([seed, 1])
    b, t, decisions = prior, 0.0, []
    while t < TIME_LIMIT and b.max() <= FOUND:
        s = time.perf_counter()
        k = decide(b, robot)
        decisions.append(time.perf_counter() - s)
        dt = float(vs.action_times(robot)[k])
        if t + dt > TIME_LIMIT:  # the action would end past the limit: a timeout
            t = TIME_LIMIT
            break
        t += dt
        robot = vs.action(k).viewpoint_cell
        detected = bool(obs_rng.random() < vs.likelihood(k, True)[target])
        b, _ = vs.update(b, k, detected)
        if after is not None:
            after(k, detected, b, robot)
    claimed = g.state_cells[int(np.argmax(b))]
    ok = bool(b.max() > FOUND and np.abs(claimed - g.state_cells[target]).max() <= 1)
    return {"success": ok, "time_units": t, "decisions": decisions}


def run_ours(vs: VSPomdp, seed: int, viewpoints: str) -> dict:
    policy = make_policy("info-gain", np.random.default_rng(seed), viewpoints=viewpoints)
    return episode(vs, seed, lambda b, robot: policy.choose(b, robot, vs).index)


def run_pomdp_py(vs: VSPomdp, tables: Tables, seed: int, budget: float, bonus: float) -> dict:
    random.seed(seed)  # pomdp_py samples with the standard library's generator
    w = vs.grid.shape[1]
    rollout = Rollout(vs.n_states)

    def histogram(b, robot):
        flat = robot[0] * w + robot[1]
        return pomdp_py.Histogram(
            {SearchState(int(i), flat): float(b[i]) for i in np.flatnonzero(b)}
        )

    state: dict = {}

    def decide(b, robot):
        if "agent" not in state:
            state["agent"] = pomdp_py.Agent(
                histogram(b, robot), rollout, Transition(tables), Observe(tables),
                Reward(tables, bonus),
            )  # fmt: skip
            state["planner"] = pomdp_py.POUCT(
                max_depth=10, discount_factor=0.95, planning_time=budget, num_sims=-1,
                exploration_const=bonus, rollout_policy=rollout,
            )  # fmt: skip
        action = state["planner"].plan(state["agent"])
        state["action"] = action
        k = int(tables.near(robot[0] * w + robot[1])[action.cell])
        if k < 0:  # unreachable target: fall back to the nearest reachable look
            k = int(np.argmin(vs.action_times(robot)))
        return k

    def after(k, detected, b, robot):
        agent, action = state["agent"], state["action"]
        obs = Detection(detected)
        agent.update_history(action, obs)
        state["planner"].update(agent, action, obs)
        agent.set_belief(histogram(b, robot))

    return episode(vs, seed, decide, after)


def summary(runs: list[dict]) -> dict:
    decisions = [d for r in runs for d in r["decisions"]]
    return {
        "success": round(float(np.mean([r["success"] for r in runs])), 4),
        "time_units": round(float(np.mean([r["time_units"] for r in runs])), 3),
        "s_per_decision": float(f"{np.mean(decisions):.3g}"),
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON document on stdout")
    ap.add_argument("--seeds", type=int, default=30, help="number of seeds (episodes per agent)")
    ap.add_argument("--budget", type=float, default=0.1, help="POUCT planning seconds a step")
    ap.add_argument("--bonus", type=float, default=100.0, help="pomdp_py detection reward")
    args = ap.parse_args(argv)
    vs = VSPomdp(office_grid(), load_sensing_model())
    tables = Tables(vs)
    ours, ours_all, peer = [], [], []
    for seed in range(args.seeds):
        ours.append(run_ours(vs, seed, "nearest"))
        ours_all.append(run_ours(vs, seed, "all"))
        peer.append(run_pomdp_py(vs, tables, seed, args.budget, args.bonus))
        print(
            f"[peer_pomdp_py] seed {seed + 1}/{args.seeds}: ours {ours[-1]['success']} "
            f"({ours[-1]['time_units']:.1f} u), pomdp_py {peer[-1]['success']} "
            f"({peer[-1]['time_units']:.1f} u)",
            file=sys.stderr,
        )
    out = {"ours": summary(ours), "pomdp_py": summary(peer)}
    out["decision_speedup"] = round(
        out["pomdp_py"]["s_per_decision"] / out["ours"]["s_per_decision"], 1
    )
    out["ours_all_viewpoints"] = summary(ours_all)
    out["config"] = {"seeds": args.seeds, "budget_s": args.budget, "bonus": args.bonus,
                     "time_limit_units": TIME_LIMIT, "world": "office 15x15",
                     "sensing": vs.sensing.source}  # fmt: skip
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(out)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
