"""Benchmark: the SP level's offline PBVI policy against the online lookahead that acts, as JSON.

The problem, per region count (``--regions``, default 4, 6 and 9: 2x2, 2x3 and 3x3 regions), is
the summary SP-POMDP (:func:`pomdp.sp_pomdp.sp_tensors`) of the shipped sensing model's
operators (their summary rates ``tpr``, ``fpr`` and their costs), with the default rewards and
step cap. PBVI (``benchmarks/pbvi.py``: :func:`solve_sp`) solves it offline; two controllers
act on its alpha vectors and the summary model's belief: ``pbvi`` takes the best alpha
vector's action, ``pbvi_one_step`` the best action of a one-step lookahead over the alpha
vectors (:meth:`AlphaPolicy.lookahead_values`, the SP controller before the online lookahead).
``lookahead`` is the controller that acts in a mission, :class:`pomdp.sp_pomdp.SceneProcessor`
(two-step expectimax, information valued at the default ``info_value``), on a scene with no
distractors (:meth:`SceneContext.uninformed`) and the operators without their calibrated rate
tables: an operator fires at ``tpr`` on the target's region and ``fpr`` elsewhere, as in the
summary model, so both see the same problem and, until PBVI runs a pair again, the same belief.

Scenes (``--scenes`` per region count, from ``--seed``): a prior drawn from a flat Dirichlet
over the regions and 'not here', the target's place drawn from it, and one answer per
(operator, region) pair drawn from its rate. Each controller runs a scene to its terminal
action (or the step cap's). Two worlds for PBVI: the image world, the mission's, where a pair
run again gives the same answer (one image); the summary world (``*_summary_world``), the
model PBVI solves, where every run is a fresh draw. The lookahead never runs a pair twice, so
its episodes are the same in both.

Figures per region count:

* ``agreement``: over the lookahead's decisions (``lookahead_decisions``), the share where each
  PBVI controller, at the same belief and step, takes the same action (``action``), the same
  at the prior (``first_action``), and stops or goes on alike (``stop_or_continue``);
* ``episodes``: per controller and world, the mean reward in time units (operator costs plus
  the terminal reward: the model's reward, without the lookahead's information term) and its
  standard error, the mean discounted reward (PBVI's objective, ``discount`` per step), the
  share of right terminal decisions (``success``), operator steps, and pairs run again
  (``repeats``); ``value_at_prior``: PBVI's own value of the priors (mean);
* ``decision_us``: mean time per decision of each controller (image world), the median over
  ``--rounds`` rounds in which each controller runs first in turn, and the median of the
  rounds' ratios to the lookahead (``*_over_lookahead``); ``solve_s``: PBVI's offline solve.

    python benchmarks/sp_policy.py --json
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from dataclasses import replace
from typing import Any, NamedTuple

import numpy as np
from pbvi import AlphaPolicy, belief_update, solve_sp  # this script's folder is on sys.path

from pomdp.grid_model import FloatArray
from pomdp.sensing import load_sensing_model
from pomdp.sp_pomdp import SceneProcessor, SPConfig, sp_tensors


class Scene(NamedTuple):
    prior: FloatArray  # over the regions and 'not here'
    truth: int  # the target's region, or n_regions for 'not here'
    u: FloatArray  # (operators, regions): one uniform per pair, its answer in the image world
    draw_seed: int  # the summary world's fresh draws


class Episode(NamedTuple):
    reward: float
    discounted: float
    success: bool
    steps: int
    repeats: int


# PBVI's controllers: the best alpha vector's action, and a one-step lookahead over the alpha
# vectors (the SP controller's until the online lookahead replaced it)
PBVI = {"pbvi": False, "pbvi_one_step": True}


def region_shape(n: int) -> tuple[int, int]:
    """The most nearly square ``rows x cols`` grid of ``n`` regions."""
    rows = max(d for d in range(1, math.isqrt(n) + 1) if n % d == 0)
    return rows, n // rows


def problem(n_regions: int) -> SPConfig:
    ops = tuple(replace(op, rates=None) for op in load_sensing_model().sp.operators)
    return SPConfig(regions=region_shape(n_regions), operators=ops)


def scenes(cfg: SPConfig, n: int, seed: int) -> list[Scene]:
    rng = np.random.default_rng([seed, cfg.n_regions])
    n_r = cfg.n_regions
    out = []
    for _ in range(n):
        prior = rng.dirichlet(np.ones(n_r + 1))
        truth = int(rng.choice(n_r + 1, p=prior))
        out.append(
            Scene(prior, truth, rng.random((len(cfg.operators), n_r)), int(rng.integers(2**32)))
        )
    return out


def rate(cfg: SPConfig, o: int, r: int, truth: int) -> float:
    op = cfg.operators[o]
    return op.tpr if r == truth else op.fpr


def terminal_reward(cfg: SPConfig, index: int, truth: int) -> tuple[float, bool]:
    """The reward of terminal action ``index`` (declare a region, or not-here) and whether it
    is right."""
    n_r = cfg.n_regions
    if index < cfg.n_apply + n_r:
        right = index - cfg.n_apply == truth
        return (cfg.reward_found if right else cfg.false_alarm), right
    right = truth == n_r
    return (cfg.reward_not_here if right else cfg.miss), right


def episode(cfg: SPConfig, truth: int, applied: list[int], terminal: int) -> Episode:
    """An episode's figures from its operator actions, in order, and its terminal action."""
    costs = [cfg.operators[a // cfg.n_regions].cost_units for a in applied]
    end, right = terminal_reward(cfg, terminal, truth)
    discounted = -sum(c * cfg.discount**t for t, c in enumerate(costs))
    discounted += end * cfg.discount ** len(costs)
    return Episode(
        end - sum(costs), discounted, right, len(applied), len(applied) - len(set(applied))
    )


class PBVIController:
    """PBVI's policy on the summary model's belief (over the regions, 'not here' and 'done'):
    the best alpha vector's action, or with ``one_step`` the best action of a one-step
    lookahead over the alpha vectors."""

    def __init__(self, cfg: SPConfig, policy: AlphaPolicy, one_step: bool) -> None:
        self.cfg = cfg
        self.policy = policy
        self.one_step = one_step
        self.T, self.Z, self.R = sp_tensors(cfg)

    def action(self, belief: FloatArray, steps: int) -> int:
        if self.one_step:
            q = self.policy.lookahead_values(self.T, self.Z, self.R, self.cfg.discount, belief)
        else:
            q = self.policy.action_values(belief, self.R.shape[0])
        if steps >= self.cfg.max_operator_steps:
            q[: self.cfg.n_apply] = -np.inf
        return int(np.argmax(q))

    def run(self, scene: Scene, world: str, times: list[float]) -> Episode:
        cfg = self.cfg
        b = np.append(scene.prior, 0.0)
        draws = np.random.default_rng(scene.draw_seed)
        applied: list[int] = []
        while True:
            t0 = time.perf_counter()
            a = self.action(b, len(applied))
            times.append(time.perf_counter() - t0)
            if a >= cfg.n_apply:
                return episode(cfg, scene.truth, applied, a)
            o, r = divmod(a, cfg.n_regions)
            u = scene.u[o, r] if world == "image" else draws.random()
            detected = bool(u < rate(cfg, o, r, scene.truth))
            b = belief_update(self.T, self.Z, b, a, 0 if detected else 1)
            applied.append(a)


def run_lookahead(
    cfg: SPConfig, scene: Scene, times: list[float], decisions: list[tuple[FloatArray, int, int]]
) -> Episode:
    """The online controller on ``scene`` (image world); ``decisions`` gets each decision's
    belief (the summary layout), step and action."""
    sp = SceneProcessor(cfg, scene.prior)
    applied: list[int] = []
    while True:
        belief = sp.belief
        t0 = time.perf_counter()
        act = sp.next_action()
        times.append(time.perf_counter() - t0)
        decisions.append((belief, sp.steps, act.index))
        if act.terminal:
            return episode(cfg, scene.truth, applied, act.index)
        assert act.region is not None
        o = act.index // cfg.n_regions
        sp.update(act, bool(scene.u[o, act.region] < rate(cfg, o, act.region, scene.truth)))
        applied.append(act.index)


def summary(episodes: list[Episode]) -> dict[str, float]:
    rewards = [e.reward for e in episodes]
    se = statistics.stdev(rewards) / math.sqrt(len(rewards)) if len(rewards) > 1 else 0.0
    return {
        "reward": round(statistics.fmean(rewards), 4),
        "reward_se": round(se, 4),
        "discounted_reward": round(statistics.fmean(e.discounted for e in episodes), 4),
        "success": round(statistics.fmean(e.success for e in episodes), 4),
        "steps": round(statistics.fmean(e.steps for e in episodes), 3),
        "repeats": round(statistics.fmean(e.repeats for e in episodes), 3),
    }


def bench(n_regions: int, n_scenes: int, rounds: int, seed: int) -> dict[str, Any]:
    cfg = problem(n_regions)
    t0 = time.perf_counter()
    policy = solve_sp(cfg)
    solve_s = time.perf_counter() - t0
    pbvi = {name: PBVIController(cfg, policy, one_step) for name, one_step in PBVI.items()}
    names = ("lookahead", *pbvi)
    todo = scenes(cfg, n_scenes, seed)
    run_lookahead(cfg, todo[0], [], [])  # warm-up: the compiled lookahead's first call
    for c in pbvi.values():
        c.run(todo[0], "image", [])
    per_round: dict[str, list[float]] = {name: [] for name in names}  # mean us per decision
    decisions: list[tuple[FloatArray, int, int]] = []  # the lookahead's, the same every round
    episodes: dict[str, dict[str, float]] = {}
    for k in range(rounds):
        for name in names[k % 3 :] + names[: k % 3]:  # each controller first in turn
            times: list[float] = []
            if name == "lookahead":
                seen: list[tuple[FloatArray, int, int]] = []
                got = [run_lookahead(cfg, s, times, seen) for s in todo]
                decisions = seen
            else:
                got = [pbvi[name].run(s, "image", times) for s in todo]
            per_round[name].append(statistics.fmean(times) * 1e6)
            if k == 0:
                episodes[name] = summary(got)
    for name, c in pbvi.items():
        episodes[f"{name}_summary_world"] = summary([c.run(s, "summary", []) for s in todo])
    stop = cfg.n_apply
    agreement = {}
    for name, c in pbvi.items():
        # PBVI's action at each of the lookahead's decisions: (PBVI's, the lookahead's, first?)
        pairs = [(c.action(b, steps), a, steps == 0) for b, steps, a in decisions]
        agreement[name] = {
            "action": round(statistics.fmean(p == a for p, a, _ in pairs), 4),
            "first_action": round(statistics.fmean(p == a for p, a, first in pairs if first), 4),
            "stop_or_continue": round(
                statistics.fmean((p >= stop) == (a >= stop) for p, a, _ in pairs), 4
            ),
        }
    look = per_round["lookahead"]
    decision_us: dict[str, float] = {
        n: round(statistics.median(v), 2) for n, v in per_round.items()
    }
    for name in pbvi:
        ratios = [t / t_look for t, t_look in zip(per_round[name], look, strict=True)]
        decision_us[f"{name}_over_lookahead"] = round(statistics.median(ratios), 3)
    print(f"[sp_policy] {n_regions} regions: {len(todo)} scenes x {rounds} rounds", file=sys.stderr)
    return {
        "shape": list(cfg.regions),
        "solve_s": round(solve_s, 3),
        "alpha_vectors": int(policy.alphas.shape[0]),
        "value_at_prior": round(
            statistics.fmean(policy.value(np.append(s.prior, 0.0)) for s in todo), 4
        ),
        "lookahead_decisions": len(decisions),
        "agreement": agreement,
        "episodes": episodes,
        "decision_us": decision_us,
    }


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print one JSON document on stdout")
    ap.add_argument("--regions", type=int, nargs="+", default=[4, 6, 9], help="region counts")
    ap.add_argument("--scenes", type=int, default=200, help="scenes per region count")
    ap.add_argument("--rounds", type=int, default=5, help="alternated timing rounds")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    for name in ("scenes", "rounds"):
        if getattr(args, name) < 1:
            print(f"sp_policy: --{name} must be at least 1", file=sys.stderr)
            return 2
    if min(args.regions) < 1:
        print("sp_policy: --regions must be at least 1", file=sys.stderr)
        return 2
    cfg = problem(1)
    out = {
        "operators": [op.name for op in cfg.operators],
        "scenes": args.scenes,
        "rounds": args.rounds,
        "seed": args.seed,
        "max_operator_steps": cfg.max_operator_steps,
        "info_value": cfg.info_value,
        "regions": {str(n): bench(n, args.scenes, args.rounds, args.seed) for n in args.regions},
    }
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        for n, v in out["regions"].items():
            ep = v["episodes"]
            rewards = ", ".join(f"{c} {ep[c]['reward']}" for c in ("lookahead", *PBVI))
            agree = ", ".join(f"{c} {a['action']}" for c, a in v["agreement"].items())
            print(f"{n} regions: reward {rewards}; agreement {agree}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
