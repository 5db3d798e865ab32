"""Chapter 7 — BC against IRL, measured: where the learners go, and what transfers.

The set-ups (the dock world and its changes, the features, the learners with their
settings, the horizon cost) are in :mod:`ilcourse.tasks.dock`. Here: the transfer to the
changed worlds, where BC and DAgger run their learned policies and the IRL learner plans
again (value iteration) on its recovered reward, each scored by its expected **true**
return; the exact state visitation of the learners (covariate shift); Simulation 5's sweep
of cost against expert labels and horizon; and BC's tie-breaking prior.
"""

from __future__ import annotations

import numpy as np

from ..envs.worlds import dock_world
from ..experts import optimal_expert
from ..learners import clone_tabular
from ..policies import uniform_policy
from ..progress import track
from ..seeding import spawn
from ..tabular import policy_return, state_distributions, value_iteration
from ..tasks.dock import (
    BUDGETS,
    CELL_TYPES,
    DOCK_STEPS,
    EPISODE_STEPS,
    HORIZONS,
    SWEEP_LEARNERS,
    SWEEP_SEEDS,
    budget_clone,
    changed_worlds,
    docked_by,
    horizon_cost,
    learn_in_dock,
    learn_on_budget,
    least_achievable,
    matching_gap,
    replan,
    type_features,
)
from . import experiment


@experiment("transfer", chapter=7)
def transfer(seed: int = 0, features: str = "types") -> dict:
    """BC, DAgger and MaxEnt IRL learned in the dock world, scored in three changed worlds.

    ``features`` is the IRL learner's reward model: "types" (a weight per cell type) or
    "cells" (a weight per cell). Returns ``worlds`` ({world: {"optimal", "bc", "dagger",
    "irl", "random": expected true return from the world's start}}), ``docked`` ({world:
    {"optimal", "bc", "dagger", "irl": {steps: the probability of having docked within
    that many steps, :func:`~ilcourse.tasks.dock.docked_by`, for the step counts of
    ``DOCK_STEPS``}}}), ``irl_weights`` (the recovered reward per cell type of
    ``CELL_TYPES``; the truth is path −1, mud −20), ``irl_residual`` (the last
    feature-matching residual), ``demo_mud`` (the demonstrations' discounted mud count)
    against ``least_mud`` (the least any policy can achieve,
    :func:`~ilcourse.tasks.dock.least_achievable`), ``matching_gap`` (how far the
    demonstrations' type counts lie outside what any policy achieves, > 0: no reward over
    the types matches them, :func:`~ilcourse.tasks.dock.matching_gap`), ``expert_pairs``,
    ``dagger_queries``.
    """
    learned = learn_in_dock(seed, features=features)
    scores, docked = {}, {}
    for name, world in changed_worlds().items():
        policies = {
            "optimal": value_iteration(world.mdp).policy,
            "bc": learned["bc"],
            "dagger": learned["dagger"],
            "irl": replan(world, learned["irl_weights"], features),
        }
        docked[name] = {
            k: {str(n): round(docked_by(world, p, n), 6) for n in DOCK_STEPS}
            for k, p in policies.items()
        }
        uniform = uniform_policy(world.mdp.n_states, world.mdp.n_actions)
        scores[name] = {k: policy_return(world.mdp, p) for k, p in policies.items()}
        scores[name]["random"] = policy_return(world.mdp, uniform)
    weights = np.round(learned["irl_weights"], 3).tolist()
    return {
        "worlds": scores,
        "docked": docked,
        "irl_weights": dict(zip(CELL_TYPES, weights, strict=True))
        if features == "types"
        else weights,
        "expert_pairs": learned["expert_pairs"],
        "dagger_queries": learned["dagger_queries"],
        "irl_residual": learned["irl_residual"],
        "demo_mud": learned["demo_mud"],
        "least_mud": least_achievable(dock_world(), list(CELL_TYPES).index("mud")),
        "matching_gap": matching_gap(dock_world(), learned["demo_counts"]),
    }


@experiment("covariate-shift", chapter=7)
def covariate_shift(seed: int = 0) -> dict:
    """Covariate shift made visible: the exact state visitation of the expert, BC and DAgger.

    In the dock world, no sampling. Returns ``visitation`` ({"expert", "bc", "dagger":
    average state distribution over an episode of ``EPISODE_STEPS`` steps, per cell}),
    ``total_variation`` (each learner's distance to the expert's visitation,
    :math:`\\tfrac12 \\sum_s |d(s) - d_E(s)|`), ``tv_by_step`` (the same distance between
    the state distributions at each step t), ``mud`` (the share of time each spends in the
    mud), ``unseen`` (the share of time spent in states no demonstration visited) and
    ``seen`` (per cell: visited by a demonstration).
    """
    world = dock_world()
    learned = learn_in_dock(seed, with_irl=False)
    by_step = {
        name: state_distributions(world.mdp, learned[name], EPISODE_STEPS - 1)
        for name in ("expert", "bc", "dagger")
    }
    d = {name: v.mean(axis=0) for name, v in by_step.items()}
    mud = type_features(world)[:, list(CELL_TYPES).index("mud")] > 0
    seen = np.zeros(world.mdp.n_states, dtype=bool)
    seen[np.concatenate([t.observations for t in learned["demos"]])] = True
    return {
        "visitation": {k: np.round(v, 6).tolist() for k, v in d.items()},
        "total_variation": {k: float(0.5 * np.abs(v - d["expert"]).sum()) for k, v in d.items()},
        "tv_by_step": {
            k: np.round(0.5 * np.abs(v - by_step["expert"]).sum(axis=1), 6).tolist()
            for k, v in by_step.items()
        },
        "mud": {k: float(v[mud].sum()) for k, v in d.items()},
        "unseen": {k: float(v[~seen].sum()) for k, v in d.items()},
        "seen": seen.tolist(),
    }


@experiment("query-sweep", chapter=7)
def query_sweep(
    seed: int = 0,
    n_seeds: int = SWEEP_SEEDS,
    horizons: tuple[int, ...] = HORIZONS,
    budgets: tuple[int, ...] = BUDGETS,
    progress: bool = False,
) -> dict:
    """Simulation 5's data: the cost over T steps against the number of expert labels.

    For BC, DAgger, SMILe and MaxEnt IRL, each trained in the dock world on ``budget``
    expert labels collected in episodes of T steps and scored by its exact expected cost
    over T steps (:func:`~ilcourse.tasks.dock.horizon_cost`). Run k of the ``n_seeds`` runs
    uses ``spawn(seed, n_seeds)[k]``. Returns ``horizons``, ``budgets``, ``seed``, ``seeds``
    (the runs' indices k), ``expert`` ({T: the expert's cost}), ``cost`` ({T: {learner:
    [per budget: [per run]]}}) and ``seconds`` ({learner: [per budget: median time to learn
    over runs and horizons]}). About 9 minutes on one core; stored (``reproduce query-sweep
    --store``). ``progress``: a bar with one tick per run (:func:`~ilcourse.progress.track`).
    """
    world = dock_world()
    expert = optimal_expert(world.mdp).table
    cost = {
        str(T): {name: [[0.0] * n_seeds for _ in budgets] for name in SWEEP_LEARNERS}
        for T in horizons
    }
    times = {name: [[] for _ in budgets] for name in SWEEP_LEARNERS}
    cells = [
        (T, b, k, run_seed)
        for T in horizons
        for b in range(len(budgets))
        for k, run_seed in enumerate(spawn(seed, n_seeds))
    ]
    for T, b, k, run_seed in track(cells, desc="query-sweep", progress=progress):
        for name, (policy, seconds) in learn_on_budget(world, T, budgets[b], run_seed).items():
            cost[str(T)][name][b][k] = round(horizon_cost(world.mdp, policy, T), 4)
            times[name][b].append(seconds)
    return {
        "horizons": list(horizons),
        "budgets": list(budgets),
        "seed": seed,
        "seeds": list(range(n_seeds)),
        "expert": {str(T): round(horizon_cost(world.mdp, expert, T), 4) for T in horizons},
        "cost": cost,
        "seconds": {name: [float(np.median(t)) for t in times[name]] for name in SWEEP_LEARNERS},
    }


@experiment("clone-tie-breaking", chapter=7)
def clone_tie_breaking(
    seed: int = 0,
    n_seeds: int = SWEEP_SEEDS,
    budgets: tuple[int, ...] = (60, 240, 960),
    horizon: int = 60,
) -> dict:
    """BC's hidden prior: the greedy clone against the uniform row in unseen states.

    The greedy clone breaks ties towards action 0 ("up"); the cost is over ``horizon``
    steps. Returns ``budgets``, ``greedy`` and ``uniform`` ({per budget: [per run: cost]})
    for the runs ``spawn(seed, n_seeds)``, from the same demonstrations as
    :func:`~ilcourse.tasks.dock.learn_on_budget`'s.
    """
    world = dock_world()
    S, A = world.mdp.n_states, world.mdp.n_actions
    out = {"budgets": list(budgets), "greedy": [], "uniform": []}
    for budget in budgets:
        greedy, uniform = [], []
        for run_seed in spawn(seed, n_seeds):
            demos, clone = budget_clone(world, horizon, budget, run_seed)
            ties_up = clone_tabular(demos, S, A, greedy=True).policy.matrix
            greedy.append(round(horizon_cost(world.mdp, ties_up, horizon), 4))
            uniform.append(round(horizon_cost(world.mdp, clone, horizon), 4))
        out["greedy"].append(greedy)
        out["uniform"].append(uniform)
    return out
