"""Chapter 2 — DAgger: fixing distributional shift with an interactive expert."""

from __future__ import annotations

from functools import partial

import numpy as np

from ..envs.track import TrackEnv, TrackSpec, simulate_track
from ..experts.track import TrackExpert
from ..learners import clone_tabular, dagger
from ..progress import track
from ..seeding import as_int, spawn
from ..tasks.road import (
    SUCCESS,
    WIDE,
    episode_costs,
    repetition_seeds,
    road_learner,
    track_demos,
    track_scores,
)
from . import experiment

STATES_PER_STEP = 5  # dagger-horizon: each round collects 5T learner states on a horizon T


@experiment("dagger-track", chapter=2)
def dagger_track(
    seed: int = 0,
    n_demos: int = 10,
    n_iters: int = 10,
    n_rollout_steps: int = 250,
    n_eval: int = 500,
) -> dict:
    """DAgger on the road: from the same 10 demonstrations as BC, it learns to recover from afar.

    DAgger starts from ``n_demos`` expert episodes (round 0, the BC clone) and collects
    ``n_rollout_steps`` learner states per round from the wide start (spread 1.5). Keys:

    ``final``
        rows ``policy, start, cost, success, stderr`` for the expert, BC and DAgger after
        ``n_iters`` rounds, from the expert's start (spread 0.1) and the wide start;
    ``rounds``
        rows ``round, new_labels, dataset_size, expert_queries, cost, success``: the states
        labelled in that round (round 0: the demonstrations' pairs), the aggregate's size and
        the expert labels so far after it (equal in DAgger: every pair is an expert label),
        and the policy of each round evaluated from the wide start;
    ``same_budget``
        rows ``policy, demos_start, start, labels, cost, success, stderr``: two controls, the
        same learner cloning fresh expert demonstrations (their own seeds) with at least as
        many pairs as DAgger's final aggregate, scored from ``start`` on the same evaluation
        episodes. "BC, same labels" records them from the expert's start
        (``demos_start`` "expert", spread 0.1, as ``track_demos``; seed: the fourth child of
        ``spawn(seed, 5)``); "BC, same labels, wide demos" (reporting only) records as many
        from the wide start (``demos_start`` "wide", spread 1.5, the start DAgger's learner
        states and the wide evaluation come from; seed: the fifth child), so it separates
        "labels at the learner's states" from "demonstrations from the start we test on";
    ``learner_rounds``, ``states_per_round``
        the rounds after round 0 and the learner states each collects;
    ``n_demos``, ``n_eval``
        the demonstrations of round 0 and the evaluation episodes per policy and start.
    """
    # The controls' seeds are a fourth and a fifth child: children are positional, so the
    # first three are those of ``spawn(seed, 3)`` and every other number of the run is unchanged.
    demo_seed, dagger_seed, eval_seed, control_seed, wide_seed = spawn(seed, 5)
    eval_seed = as_int(eval_seed)
    spec = TrackSpec(horizon=50)
    expert = TrackExpert(spec)
    result = dagger(
        TrackEnv(spec, start_spread=WIDE),
        expert,
        n_iters,
        n_rollout_steps,
        learner=road_learner(spec),
        initial_demos=track_demos(spec, n_demos, seed=demo_seed),
        seed=dagger_seed,
    )
    history, bc = result.history, result.history[0]["policy"]
    # One evaluation per policy and start (the same ``n_eval`` episodes): the wide-start rows
    # of ``final`` for BC and DAgger are the scores of rounds 0 and ``n_iters - 1``.
    wide = [track_scores(spec, h["policy"], WIDE, n_eval, eval_seed) for h in history]
    expert_wide = track_scores(spec, expert, WIDE, n_eval, eval_seed)
    final = [
        {"policy": name, "start": "expert", **track_scores(spec, pi, 0.1, n_eval, eval_seed)}
        for name, pi in (("expert", expert), ("BC", bc), ("DAgger", result.policy))
    ]
    final += [
        {"policy": name, "start": "wide", **score}
        for name, score in (("expert", expert_wide), ("BC", wide[0]), ("DAgger", wide[-1]))
    ]
    rounds = [
        {
            "round": h["round"],
            "new_labels": len(h["visited_states"]),
            "dataset_size": h["dataset_size"],
            "expert_queries": h["expert_queries"],
            **{k: v for k, v in score.items() if k != "stderr"},
        }
        for h, score in zip(history, wide, strict=True)
    ]
    budget = history[-1]["expert_queries"]
    n_control = -(-budget // spec.horizon)
    controls = (
        ("BC, same labels", "expert", track_demos(spec, n_control, seed=control_seed)),
        (
            "BC, same labels, wide demos",
            "wide",
            simulate_track(spec, expert, n_control, start_spread=WIDE, seed=wide_seed),
        ),
    )
    same_budget = []
    for name, demos_start, control in controls:
        same = road_learner(spec)(control).policy
        same_budget += [
            {
                "policy": name,
                "demos_start": demos_start,
                "start": start,
                "labels": control.n_pairs,
                **track_scores(spec, same, spread, n_eval, eval_seed),
            }
            for start, spread in (("expert", 0.1), ("wide", WIDE))
        ]
    return {
        "final": final,
        "rounds": rounds,
        "same_budget": same_budget,
        "expert_cost_wide": expert_wide["cost"],
        "learner_rounds": len(history) - 1,
        "states_per_round": n_rollout_steps,
        "n_demos": n_demos,
        "n_eval": n_eval,
    }


@experiment("dagger-mountain-car", chapter=2)
def dagger_mountain_car(
    seed: int = 0,
    n_demos: int = 10,
    n_iters: int = 10,
    n_rollout_steps: int = 400,
    n_eval: int = 300,
) -> dict:
    """DAgger on MountainCar from chapter 1's 10 expert rollouts: it fixes the data BC found thin.

    The learner is chapter 1's sampled 20 x 20 table (one pseudo-count); DAgger collects
    from the wide start distribution. Keys: ``success`` rows ``start, BC, DAgger,
    stderr_BC, stderr_DAgger`` (share of ``n_eval`` episodes reaching the flag),
    ``expert_queries`` of DAgger, its ``learner_rounds`` (after round 0) and
    ``start_cell_labels`` ``{"BC": n, "DAgger": n}``: the expert labels in the table cells
    that contain the expert's start states (position in [-0.6, -0.4], velocity 0), in the
    demonstrations and in DAgger's final aggregate; ``states_per_round`` and ``n_eval``.
    """
    from ..data import rollout
    from ..envs.discretize import mountain_car_discretizer
    from ..experts.mountain_car import mountain_car_expert
    from ..tasks.mountain_car import mountain_car_env

    demo_seed, dagger_seed, eval_seed = spawn(seed, 3)  # demo_seed: chapter 1's rollouts
    eval_seed = as_int(eval_seed)
    disc = mountain_car_discretizer(20)
    demos = rollout(mountain_car_env(), mountain_car_expert, n_episodes=n_demos, seed=demo_seed)
    learner = partial(
        clone_tabular, n_states=disc.n_states, n_actions=3, greedy=False, discretizer=disc
    )
    result = dagger(
        mountain_car_env("wide"),
        mountain_car_expert,
        n_iters,
        n_rollout_steps,
        learner=learner,
        initial_demos=demos,
        seed=dagger_seed,
    )
    rows = []
    for start in ("expert", "wide"):
        row = {"start": start}
        for name, pi in (("BC", result.history[0]["policy"]), ("DAgger", result.policy)):
            runs = rollout(mountain_car_env(start), pi, n_episodes=n_eval, seed=eval_seed)
            ok = np.array([t.terminated for t in runs], dtype=float)
            row[name], row[f"stderr_{name}"] = (
                round(float(ok.mean()), 4),
                round(float(ok.std() / np.sqrt(n_eval)), 4),
            )
        rows.append(row)
    start_cells = np.unique(disc(np.column_stack([np.linspace(-0.6, -0.4, 201), np.zeros(201)])))
    counts = {
        name: int(np.isin(disc(np.asarray(states)), start_cells).sum())
        for name, states in (("BC", demos.states), ("DAgger", result.dataset.states))
    }
    return {
        "success": rows,
        "expert_queries": result.history[-1]["expert_queries"],
        "learner_rounds": len(result.history) - 1,
        "start_cell_labels": counts,
        "states_per_round": n_rollout_steps,
        "n_eval": n_eval,
    }


@experiment("dagger-horizon", chapter=2)
def dagger_horizon(
    seed: int = 0,
    horizons: tuple[int, ...] = (10, 20, 40, 80, 160),
    n_demos: int = 5,
    n_iters: int = 20,
    n_seeds: int = 5,
    n_eval: int = 1000,
    progress: bool = False,
) -> dict:
    """How BC's and DAgger's cost gaps grow with the horizon T (log-log slopes about 2 and 1).

    On the road (leaving the lane costs at every later step), BC clones ``n_demos``
    expert episodes (chapter 1's datasets of the same seed); DAgger starts from the same
    episodes and runs ``n_iters`` rounds of 5T learner states each (round 0 is BC, so
    ``n_iters - 1`` learner rounds). Keys: ``gaps`` rows ``T, BC, DAgger`` (extra cost over
    the expert, mean over ``n_seeds`` datasets) and ``exponents`` ``{"BC": k, "DAgger": k}``,
    the least-squares slopes of log(gap) against log(T), ``learner_rounds``, ``n_demos``,
    ``n_seeds`` and ``states_per_step`` (a round's learner states per step of the horizon).
    ``progress``: a bar with one tick per run (:func:`~ilcourse.progress.track`).
    """
    specs = {T: TrackSpec(horizon=T) for T in horizons}
    experts = {T: TrackExpert(spec) for T, spec in specs.items()}
    gaps = {T: {"BC": [], "DAgger": []} for T in horizons}
    cells = [(T, seeds) for T in horizons for seeds in repetition_seeds(seed, n_seeds, 3)]
    for T, (demo_seed, dagger_seed, eval_seed) in track(
        cells, desc="dagger-horizon", progress=progress
    ):
        spec, expert = specs[T], experts[T]
        result = dagger(
            TrackEnv(spec),
            expert,
            n_iters,
            STATES_PER_STEP * T,
            learner=road_learner(spec),
            initial_demos=track_demos(spec, n_demos, seed=demo_seed),
            seed=dagger_seed,
        )
        expert_cost = episode_costs(simulate_track(spec, expert, n_eval, seed=eval_seed))
        for name, pi in (("BC", result.history[0]["policy"]), ("DAgger", result.policy)):
            runs = simulate_track(spec, pi, n_eval, seed=eval_seed)
            gaps[T][name].append(episode_costs(runs).mean() - expert_cost.mean())
    rows = [
        {
            "T": T,
            "BC": round(float(np.mean(gaps[T]["BC"])), 3),
            "DAgger": round(float(np.mean(gaps[T]["DAgger"])), 3),
        }
        for T in horizons
    ]
    T = np.log(horizons)
    exponents = {
        name: round(
            float(np.polyfit(T, np.log(np.maximum([r[name] for r in rows], 1e-6)), 1)[0]), 3
        )
        for name in ("BC", "DAgger")
    }
    return {
        "gaps": rows,
        "exponents": exponents,
        "learner_rounds": n_iters - 1,
        "n_demos": n_demos,
        "n_seeds": n_seeds,
        "states_per_step": STATES_PER_STEP,
    }


@experiment("dagger-neural", chapter=2)
def dagger_neural(
    seed: int = 0,
    n_seeds: int = 3,
    n_demos: int = 2,
    n_iters: int = 5,
    n_rollout_steps: int = 250,
    epochs: int = 100,
    n_eval: int = 300,
    progress: bool = False,
) -> dict:
    """DAgger with a neural learner on the road, from 2 demonstrations (its clone fails from afar).

    For each of ``n_seeds`` datasets, the network of chapter 1 (two tanh layers of 64,
    ``epochs`` epochs, one torch thread) clones ``n_demos`` expert episodes (round 0 = BC)
    and DAgger adds ``n_iters - 1`` rounds of ``n_rollout_steps`` learner states from the
    wide start, retraining a fresh network on the aggregate each round. As a control, the
    same network clones as many expert episodes as DAgger had labels in the end (BC with
    the same budget of expert labels). Keys:

    ``final``
        rows ``policy, labels, cost, cost_stderr, success, stderr`` from the wide start (means
        over seeds; ``cost_stderr`` and ``stderr`` the standard errors of the cost and of the
        success over all evaluation episodes): BC from ``n_demos``
        episodes, BC with DAgger's label budget, DAgger;
    ``rounds``
        rows ``round, dataset_size, cost, success``: DAgger's policy after each round (means
        over seeds);
    ``expert_cost``, ``learner_rounds``, ``states_per_round``, ``n_seeds``. ``progress``: a bar
    with one tick per dataset (:func:`~ilcourse.progress.track`).
    """
    from ..learners.neural_bc import fit_neural_bc
    from ..nets import torch_threads

    spec = TrackSpec(horizon=50)
    expert = TrackExpert(spec)
    per_round, finals = [], {"BC": [], "BC, same labels": [], "DAgger": []}
    labels, expert_costs = {}, []
    repetitions = repetition_seeds(seed, n_seeds, 4)
    with torch_threads(1):
        for demo_seed, train_seed, dagger_seed, eval_seed in track(
            repetitions, desc="dagger-neural", progress=progress
        ):
            learner = partial(fit_neural_bc, n_actions=3, epochs=epochs, seed=train_seed)
            result = dagger(
                TrackEnv(spec, start_spread=WIDE),
                expert,
                n_iters,
                n_rollout_steps,
                learner=learner,
                initial_demos=track_demos(spec, n_demos, seed=demo_seed),
                seed=dagger_seed,
            )
            history, budget = result.history, result.history[-1]["expert_queries"]
            big = track_demos(spec, budget // spec.horizon, seed=demo_seed)  # the first 2 + more
            labels = {
                "BC": history[0]["dataset_size"],
                "BC, same labels": big.n_pairs,
                "DAgger": budget,
            }
            for name, pi in (
                ("BC", history[0]["policy"]),
                ("BC, same labels", learner(big).policy),
                ("DAgger", result.policy),
            ):
                runs = simulate_track(spec, pi, n_eval, start_spread=WIDE, seed=eval_seed)
                finals[name].append(episode_costs(runs))
            per_round.append(
                [
                    (h["dataset_size"], track_scores(spec, h["policy"], WIDE, n_eval, eval_seed))
                    for h in history
                ]
            )
            expert_costs.append(track_scores(spec, expert, WIDE, n_eval, eval_seed)["cost"])
    final = []
    for name, costs in finals.items():
        costs = np.concatenate(costs)
        ok = costs / spec.horizon < SUCCESS
        final.append(
            {
                "policy": name,
                "labels": labels[name],
                "cost": round(float(costs.mean()), 3),
                "cost_stderr": round(float(costs.std() / np.sqrt(len(costs))), 3),
                "success": round(float(ok.mean()), 4),
                "stderr": round(float(ok.std() / np.sqrt(len(ok))), 4),
            }
        )
    rounds = [
        {
            "round": n,
            "dataset_size": per_round[0][n][0],
            "cost": round(float(np.mean([r[n][1]["cost"] for r in per_round])), 3),
            "success": round(float(np.mean([r[n][1]["success"] for r in per_round])), 4),
        }
        for n in range(n_iters)
    ]
    return {
        "final": final,
        "rounds": rounds,
        "expert_cost": round(float(np.mean(expert_costs)), 3),
        "learner_rounds": n_iters - 1,
        "states_per_round": n_rollout_steps,
        "n_seeds": n_seeds,
    }
