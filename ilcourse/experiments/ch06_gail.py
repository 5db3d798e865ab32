"""Chapter 6 — GAIL: the frozen-discriminator control, and Ho & Ermon's classic-control table
in its setting.

The setting of Ho & Ermon (2016, table 1): old Gym v0 tasks with a 200-step limit, expert
trajectories subsampled (every 10th pair for CartPole, every 5th for Acrobot), 1 to 10
trajectories, returns of 50 evaluation episodes. Here the tasks are Gymnasium's
``CartPole-v1`` and ``Acrobot-v1`` with the limit set back to 200 steps, the experts are the
hand-designed rules of :mod:`ilcourse.experts.classic_control`, and both learners of a run
are evaluated greedily on the same 50 seeded episodes.

Seeds: a run's seed is split (:func:`~ilcourse.seeding.spawn`) into its demonstrations',
its training's and its evaluation's; an experiment's seed into its runs' seeds.
"""

from __future__ import annotations

import time
from functools import cache

import numpy as np

from ..data import Demonstrations, rollout, state_distance, state_distances
from ..experts.classic_control import SUBSAMPLE, classic_control_expert, subsample
from ..policies import UniformPolicy
from ..progress import parallel_runs
from ..seeding import Seed, as_int, spawn
from . import experiment

HORIZON = 200  # the time limit of the paper's Gym v0 tasks
SIZES = (1, 4, 7, 10)
TASKS = ("CartPole-v1", "Acrobot-v1")
GAIL_STEPS = 81_920  # 160 rounds of 8 environments x 64 steps
EVAL_EPISODES = 50
REFERENCE_SEED = 0  # the reference episodes of the expert and a random policy (:func:`scale`)

# Ho & Ermon (2016), table 1: {task: {trajectories: (BC mean, BC std, GAIL mean, GAIL std)}}.
PAPER = {
    "CartPole-v1": {
        1: (72.02, 35.82, 200.0, 0.0),
        4: (169.18, 59.81, 200.0, 0.0),
        7: (188.60, 29.61, 200.0, 0.0),
        10: (177.19, 52.83, 200.0, 0.0),
    },
    "Acrobot-v1": {
        1: (-130.60, 55.08, -77.26, 18.03),
        4: (-93.20, 32.58, -83.12, 23.31),
        10: (-95.09, 33.33, -78.91, 15.76),
    },
}
PAPER_EXPERT = {"CartPole-v1": 200.0, "Acrobot-v1": -75.25}

# The control experiment: the reward forms and whether the discriminator trains.
SETUPS = {
    "-log(1-D), trained": {"reward_form": "gail", "absorbing": False},
    "-log(1-D), frozen": {"reward_form": "gail", "absorbing": False, "frozen": True},
    "log D, frozen": {"reward_form": "log_d", "absorbing": False, "frozen": True},
    "logit + absorbing, frozen": {"reward_form": "logit", "frozen": True},
    "logit + absorbing, trained": {"reward_form": "logit"},
}


def make_env(env_id: str):
    """``env_id`` with the paper's 200-step limit."""
    import gymnasium as gym

    return gym.make(env_id, max_episode_steps=HORIZON)


def demonstrations(env_id: str, n_trajectories: int, seed: Seed) -> Demonstrations:
    """The expert's ``n_trajectories`` episodes, subsampled as in the paper (each trajectory
    keeps whether it terminated)."""
    record_seed, subsample_seed = spawn(seed, 2)
    demos = rollout(
        make_env(env_id), classic_control_expert(env_id), n_trajectories, seed=record_seed
    )
    return subsample(demos, SUBSAMPLE[env_id], seed=subsample_seed)


def run_seeds(seed: Seed, n_seeds: int) -> list[int]:
    """The seeds of an experiment's ``n_seeds`` runs: its seed's children, as integers (each
    run splits its own again)."""
    return [as_int(child) for child in spawn(seed, n_seeds)]


def evaluation_episodes(env_id: str, policy, seed: Seed):
    """The policy's :data:`EVAL_EPISODES` episodes from seeded starts."""
    return rollout(make_env(env_id), policy, n_episodes=EVAL_EPISODES, seed=seed)


@cache  # the same 100 episodes for every run of a process
def scale(env_id: str) -> dict:
    """The expert's and a uniform random policy's episodes on the reference starts
    (:data:`REFERENCE_SEED`), and the unit of the state distance.

    The unit of each state dimension is the standard deviation of the expert's and the
    random policy's evaluation states pooled, so a distance of about 1 means "as far from
    the expert as random behaviour is, in each dimension".
    """
    expert = evaluation_episodes(env_id, classic_control_expert(env_id), REFERENCE_SEED)
    uniform = UniformPolicy(make_env(env_id).action_space.n)
    random = evaluation_episodes(env_id, uniform, REFERENCE_SEED)
    unit = np.concatenate([expert.states, random.states]).std(axis=0)
    return {"expert": expert, "random": random, "unit": unit}


def _summary(demos, reference) -> tuple[float, float]:
    """Mean return and state distance to the expert of one learner's evaluation episodes."""
    return float(demos.returns().mean()), state_distance(
        demos.states, reference["expert"].states, reference["unit"]
    )


def one_run(env_id: str, n_trajectories: int, seed: Seed, total_steps: int = GAIL_STEPS) -> dict:
    """BC and GAIL from the same subsampled demonstrations: one cell of the table for one seed.

    Keys: ``task``, ``trajectories``, ``pairs``, ``bc`` and ``gail`` (mean return over the
    run's evaluation episodes, the same for both), ``bc_distance`` and ``gail_distance``
    (state distance to the expert's reference states), ``gail_seconds``.
    """
    from ..learners.gail import gail
    from ..learners.neural_bc import fit_neural_bc
    from ..nets import torch_threads

    reference = scale(env_id)
    demo_seed, train_seed, eval_seed = (as_int(s) for s in spawn(seed, 3))
    demos = demonstrations(env_id, n_trajectories, demo_seed)
    n_actions = int(make_env(env_id).action_space.n)
    with torch_threads(1):  # as in a joblib worker: the same numbers in or out of the sweep
        bc = fit_neural_bc(demos, n_actions=n_actions, seed=train_seed)
    start = time.perf_counter()
    learned = gail(
        demos, env_id, total_steps=total_steps, seed=train_seed, max_episode_steps=HORIZON
    )
    seconds = time.perf_counter() - start
    bc_return, bc_distance = _summary(evaluation_episodes(env_id, bc.policy, eval_seed), reference)
    gail_episodes = evaluation_episodes(env_id, learned.policy, eval_seed)
    gail_return, gail_distance = _summary(gail_episodes, reference)
    return {
        "task": env_id,
        "trajectories": n_trajectories,
        "pairs": demos.n_pairs,
        "bc": round(bc_return, 2),
        "gail": round(gail_return, 2),
        "bc_distance": round(bc_distance, 4),
        "gail_distance": round(gail_distance, 4),
        "gail_seconds": round(seconds, 1),
    }


def expert_on_the_runs_starts(env_id: str, seed: Seed = 0, n_seeds: int = 5) -> float:
    """The expert's mean return over the evaluation episodes of the sweep's runs.

    Run ``k`` of every cell of :func:`gail_classic_control` (with ``seed`` and ``n_seeds``) is
    evaluated from the same starts, so this is the expert's score on the starts the learners
    were scored from; the table's ``expert`` column is its score on the reference starts
    (:func:`scale`).
    """
    expert = classic_control_expert(env_id)
    returns = [
        evaluation_episodes(env_id, expert, as_int(spawn(run_seed, 3)[2])).returns().mean()
        for run_seed in run_seeds(seed, n_seeds)
    ]
    return round(float(np.mean(returns)), 2)


def _table_row(env_id: str, n: int, runs: list[dict], reference: dict) -> dict:
    """Mean ± std over seeds of one (task, trajectories) cell, beside the paper's numbers."""
    bc, ga = np.array([r["bc"] for r in runs]), np.array([r["gail"] for r in runs])
    paper = PAPER[env_id].get(n)
    return {
        "task": env_id,
        "trajectories": n,
        "pairs": round(float(np.mean([r["pairs"] for r in runs]))),
        "bc_mean": round(float(bc.mean()), 1),
        "bc_std": round(float(bc.std()), 1),
        "gail_mean": round(float(ga.mean()), 1),
        "gail_std": round(float(ga.std()), 1),
        "paper_bc": f"{paper[0]:.1f} ± {paper[1]:.1f}" if paper else None,
        "paper_gail": f"{paper[2]:.1f} ± {paper[3]:.1f}" if paper else None,
        "expert": round(float(reference["expert"].returns().mean()), 1),
        "random": round(float(reference["random"].returns().mean()), 1),
        "bc_distance": round(float(np.mean([r["bc_distance"] for r in runs])), 3),
        "gail_distance": round(float(np.mean([r["gail_distance"] for r in runs])), 3),
    }


@experiment("gail-classic-control", chapter=6)
def gail_classic_control(
    seed: int = 0,
    tasks: tuple[str, ...] = TASKS,
    sizes: tuple[int, ...] = SIZES,
    n_seeds: int = 5,
    total_steps: int = GAIL_STEPS,
    jobs: int = 1,
    progress: bool = False,
) -> dict:
    """Ho & Ermon's classic-control table: BC and GAIL from 1, 4, 7 and 10 subsampled
    trajectories, 5 seeds each.

    Run ``k`` of every cell has the seed ``run_seeds(seed, n_seeds)[k]``. Runs go through
    ``joblib.Parallel(n_jobs=jobs)``, so a cluster backend can take them; ``progress`` shows a
    bar with one tick per run (:func:`~ilcourse.progress.parallel_runs`). Keys: ``table``
    (one row per task and number of trajectories: mean and std over seeds of BC's and
    GAIL's returns, the paper's numbers, the expert's and a random policy's returns, mean
    state distances to the expert), ``runs`` (every run's :func:`one_run`, with its
    ``seed`` index ``k``), ``scale`` (per task: the expert's and random's return and the
    random policy's state distance to the expert).
    """
    seeds = run_seeds(seed, n_seeds)
    cells = [(env_id, n, k) for env_id in tasks for n in sizes for k in range(n_seeds)]
    runs = parallel_runs(
        one_run,
        [(env_id, n, seeds[k], total_steps) for env_id, n, k in cells],
        jobs=jobs,
        desc="gail-classic-control",
        progress=progress,
    )
    runs = [{**run, "seed": k} for run, (_, _, k) in zip(runs, cells, strict=True)]
    references = {env_id: scale(env_id) for env_id in tasks}
    table = [
        _table_row(
            env_id,
            n,
            [r for r in runs if (r["task"], r["trajectories"]) == (env_id, n)],
            references[env_id],
        )
        for env_id in tasks
        for n in sizes
    ]
    summary = {
        env_id: {
            "expert": round(float(ref["expert"].returns().mean()), 2),
            "random": round(float(ref["random"].returns().mean()), 2),
            "random_distance": round(
                state_distance(ref["random"].states, ref["expert"].states, ref["unit"]), 4
            ),
            "paper_expert": PAPER_EXPERT[env_id],
        }
        for env_id, ref in references.items()
    }
    return {"table": table, "runs": runs, "scale": summary}


def control_run(setup: str, seed: Seed, total_steps: int) -> dict:
    """One GAIL run of the control experiment on CartPole from one subsampled trajectory.

    Keys: ``setup``, ``greedy`` (mean return over the run's evaluation episodes),
    ``dimensions`` (state distance to the expert's reference states in each state
    dimension, in the units of :func:`scale`), ``angle_std`` (the standard deviation of the
    pole angle over the expert's pairs), ``history`` (per round: steps, training return,
    discriminator accuracy on each side, state distance to the expert).
    """
    from ..learners.gail import gail

    demo_seed, train_seed, eval_seed = (as_int(s) for s in spawn(seed, 3))
    demos = demonstrations("CartPole-v1", 1, demo_seed)
    res = gail(
        demos,
        "CartPole-v1",
        total_steps=total_steps,
        seed=train_seed,
        max_episode_steps=HORIZON,
        **SETUPS[setup],
    )
    keys = ("steps", "return", "d_acc_expert", "d_acc_learner", "state_distance")
    history = [{k: round(float(h[k]), 4) for k in keys} for h in res.history]
    episodes = evaluation_episodes("CartPole-v1", res.policy, eval_seed)
    reference = scale("CartPole-v1")
    dimensions = np.round(
        state_distances(episodes.states, reference["expert"].states, reference["unit"]), 4
    ).tolist()
    return {
        "setup": setup,
        "greedy": round(float(episodes.returns().mean()), 2),
        "dimensions": dimensions,
        "angle_std": float(demos.states[:, 2].std()),
        "history": history,
    }


@experiment("gail-control", chapter=6)
def gail_control(
    seed: int = 0,
    n_seeds: int = 3,
    total_steps: int = 40_960,
    setups: tuple[str, ...] = tuple(SETUPS),
    jobs: int = 2,
    progress: bool = False,
) -> dict:
    """The control first: GAIL's reward forms on CartPole with a trained and with a frozen
    (never-trained) discriminator.

    One subsampled expert trajectory (20 pairs), the paper's 200-step limit, ``n_seeds``
    seeds per set-up (:data:`SETUPS`; run ``k`` of every set-up has the seed
    ``run_seeds(seed, n_seeds)[k]``, so the set-ups share demonstrations). A frozen
    discriminator says :math:`D = 1/2` everywhere, so whatever a frozen run learns comes
    from the reward form's built-in bias. Keys: ``rows`` (per set-up: mean and std over
    seeds of the greedy return, and the seeds' returns), ``runs`` (every run's
    :func:`control_run`, with its ``seed`` index ``k`` and its history). Runs go through
    ``joblib.Parallel(n_jobs=jobs)``; ``progress`` shows a bar with one tick per run.
    """
    seeds = run_seeds(seed, n_seeds)
    cells = [(setup, k) for setup in setups for k in range(n_seeds)]
    runs = parallel_runs(
        control_run,
        [(setup, seeds[k], total_steps) for setup, k in cells],
        jobs=jobs,
        desc="gail-control",
        progress=progress,
    )
    runs = [{**run, "seed": k} for run, (_, k) in zip(runs, cells, strict=True)]
    rows = []
    for setup in setups:
        greedy = np.array([r["greedy"] for r in runs if r["setup"] == setup])
        rows.append(
            {
                "setup": setup,
                "mean": round(float(greedy.mean()), 1),
                "std": round(float(greedy.std()), 1),
                "seeds": " / ".join(f"{g:.0f}" for g in greedy),
            }
        )
    return {"rows": rows, "runs": runs}
