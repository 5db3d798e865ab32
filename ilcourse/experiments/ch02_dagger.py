"""Chapter 2 — DAgger: fixing distributional shift with an interactive expert."""

from __future__ import annotations

import numpy as np

from ..envs.discretize import track_discretizer
from ..envs.track import TrackEnv, TrackSpec, simulate_track
from ..experts.track import TrackExpert
from ..learners import TabularLearner, dagger
from . import experiment
from .ch01_behavioral_cloning import track_demos

WIDE = 1.5  # start spread of the "wide" start distribution on the road
SUCCESS = 0.25  # an episode succeeds if its mean distance to the lane centre stays below a quarter lane


def track_scores(spec: TrackSpec, policy, spread: float, n: int, seed: int) -> dict:
    """Mean cost, success rate and its standard error of ``policy`` on the road."""
    costs = simulate_track(spec, policy, n, start_spread=spread, seed=seed).costs
    ok = costs / spec.horizon < SUCCESS
    return {"cost": round(float(costs.mean()), 3), "success": round(float(ok.mean()), 4), "stderr": round(float(ok.std() / np.sqrt(n)), 4)}


@experiment("dagger-track", chapter=2)
def dagger_track(seed: int = 0, n_demos: int = 10, n_iters: int = 10, n_rollout_steps: int = 250, n_eval: int = 500) -> dict:
    """DAgger on the winding road: from the same 10 demonstrations as BC, it learns to recover from a wide start.

    DAgger starts from ``n_demos`` expert episodes (round 0, the BC clone) and collects
    ``n_rollout_steps`` learner states per round from the wide start (spread 1.5). Keys:

    ``final``
        rows ``policy, start, cost, success, stderr`` for the expert, BC and DAgger after
        ``n_iters`` rounds, from the expert's start (spread 0.1) and the wide start;
    ``rounds``
        rows ``round, expert_queries, dataset_size, cost, success``: the policy of each
        round evaluated from the wide start.
    """
    spec = TrackSpec(horizon=50)
    expert = TrackExpert(spec)
    learner = TabularLearner(3, discretizer=track_discretizer(spec))
    demos = track_demos(spec, n_demos, seed=seed)
    policy, history = dagger(TrackEnv(spec, start_spread=WIDE), expert, n_iters, n_rollout_steps, learner=learner, initial_demos=demos, seed=seed)
    final = []
    for start, spread in (("expert", 0.1), ("wide", WIDE)):
        for name, pi in (("expert", expert), ("BC", history[0].policy), ("DAgger", policy)):
            final.append({"policy": name, "start": start, **track_scores(spec, pi, spread, n_eval, seed + 1)})
    rounds = [{"round": h.round, "expert_queries": h.expert_queries, "dataset_size": h.dataset_size,
               **{k: v for k, v in track_scores(spec, h.policy, WIDE, n_eval, seed + 2).items() if k != "stderr"}} for h in history]
    expert_cost = track_scores(spec, expert, WIDE, n_eval, seed + 2)["cost"]
    return {"final": final, "rounds": rounds, "expert_cost_wide": expert_cost}


@experiment("dagger-mountain-car", chapter=2)
def dagger_mountain_car(seed: int = 0, n_demos: int = 10, n_iters: int = 10, n_rollout_steps: int = 400, n_eval: int = 300) -> dict:
    """DAgger on MountainCar from chapter 1's 10 expert rollouts: it fixes the thin data where BC failed.

    The learner is chapter 1's sampled 20 x 20 table (one pseudo-count); DAgger collects
    from the wide start distribution. Keys: ``success`` rows ``start, BC, DAgger,
    stderr_BC, stderr_DAgger`` (share of ``n_eval`` episodes reaching the flag), and
    ``expert_queries`` of DAgger.
    """
    import gymnasium as gym

    from ..data import rollout
    from ..envs.discretize import mountain_car_discretizer
    from ..envs.wrappers import UniformStart
    from ..experts.mountain_car import mountain_car_expert
    from .ch01_behavioral_cloning import WIDE_MOUNTAIN_CAR

    def env(start: str):
        base = gym.make("MountainCar-v0")
        return UniformStart(base, *WIDE_MOUNTAIN_CAR) if start == "wide" else base

    demos = rollout(env("expert"), mountain_car_expert, n_episodes=n_demos, seed=seed)
    learner = TabularLearner(3, discretizer=mountain_car_discretizer(20), greedy=False)
    policy, history = dagger(env("wide"), mountain_car_expert, n_iters, n_rollout_steps, learner=learner, initial_demos=demos, seed=seed)
    rows = []
    for start in ("expert", "wide"):
        row = {"start": start}
        for name, pi in (("BC", history[0].policy), ("DAgger", policy)):
            ok = np.array([t.terminated for t in rollout(env(start), pi, n_episodes=n_eval, seed=seed + 1)], dtype=float)
            row[name], row[f"stderr_{name}"] = round(float(ok.mean()), 4), round(float(ok.std() / np.sqrt(n_eval)), 4)
        rows.append(row)
    return {"success": rows, "expert_queries": history[-1].expert_queries}


@experiment("dagger-horizon", chapter=2)
def dagger_horizon(seed: int = 0, horizons: tuple[int, ...] = (10, 20, 40, 80, 160), n_demos: int = 5, n_iters: int = 20,
                   n_seeds: int = 5, n_eval: int = 1000) -> dict:
    """BC's cost gap grows about quadratically in the horizon T, DAgger's about linearly.

    On the road (leaving the lane costs at every later step), BC clones ``n_demos``
    expert episodes; DAgger starts from the same episodes and runs ``n_iters`` rounds of
    5T learner states each. Keys: ``gaps`` rows ``T, BC, DAgger`` (extra cost over the
    expert, mean over ``n_seeds`` datasets) and ``exponents`` ``{"BC": k, "DAgger": k}``,
    the least-squares slopes of log(gap) against log(T).
    """
    rows = []
    for T in horizons:
        spec = TrackSpec(horizon=T)
        expert = TrackExpert(spec)
        learner = TabularLearner(3, discretizer=track_discretizer(spec))
        expert_cost = simulate_track(spec, expert, n_eval, seed=seed + 9).costs.mean()
        gaps = {"BC": [], "DAgger": []}
        for k in range(n_seeds):
            demos = track_demos(spec, n_demos, seed=seed * 1000 + k)
            policy, history = dagger(TrackEnv(spec), expert, n_iters, 5 * T, learner=learner, initial_demos=demos, seed=seed * 1000 + k)
            for name, pi in (("BC", history[0].policy), ("DAgger", policy)):
                gaps[name].append(simulate_track(spec, pi, n_eval, seed=seed + 9).costs.mean() - expert_cost)
        rows.append({"T": T, "BC": round(float(np.mean(gaps["BC"])), 3), "DAgger": round(float(np.mean(gaps["DAgger"])), 3)})
    T = np.log(horizons)
    exponents = {name: round(float(np.polyfit(T, np.log(np.maximum([r[name] for r in rows], 1e-6)), 1)[0]), 3) for name in ("BC", "DAgger")}
    return {"gaps": rows, "exponents": exponents}
