"""Chapter 4 — max-margin IRL: apprenticeship learning at laptop scale; a margin's ambiguity."""

from __future__ import annotations

import numpy as np

from ..learners.behavioral_cloning import behavioral_clone_tabular
from ..learners.max_margin_irl import max_margin, mixture_weights
from ..progress import track
from ..seeding import spawn
from ..tabular import feature_expectations
from ..tasks.ambiguity import (
    ambiguity_world,
    describe_reward,
    side_probabilities,
    tie_breaking_expert,
)
from ..tasks.apprenticeship import (
    N_TRAJECTORIES,
    ApprenticeshipTask,
    apprenticeship_task,
    distance_to_achievable,
)
from . import experiment


@experiment("apprenticeship-gridworld", chapter=4)
def apprenticeship_gridworld(
    seed: int = 0,
    n_seeds: int = 3,
    n_trajectories: tuple[int, ...] = N_TRAJECTORIES,
    n_iters: int = 30,
    eps: float = 0.01,
    progress: bool = False,
) -> dict:
    """Abbeel & Ng's experiment at laptop scale: the apprentice's true value against the number
    of expert trajectories.

    For each of ``n_seeds`` tasks (:func:`~ilcourse.tasks.apprenticeship.apprenticeship_task`
    of the children ``spawn(seed, n_seeds)``: a fresh sparse reward and fresh demonstrations
    of ``DEMO_STEPS`` steps each), max-margin IRL (book form, no sign constraint, as in
    Abbeel & Ng) runs on the empirical :math:`\\hat\\mu_E`; its mixture is scored exactly
    by :math:`w^{*\\top}\\mu_{mix}`. Baselines: behavioural cloning per cell (unseen cells
    uniform) and per macrocell. Values are fractions of the expert's exact value. Keys:
    ``rows`` (per number of trajectories: mean and std of each method's fraction, and the
    mean error :math:`\\|\\hat\\mu_E - \\mu_E\\|_1`), ``random`` (a uniform policy's fraction),
    ``margins`` and ``distances`` (per iteration, first world, most trajectories),
    ``achievable_distance`` (for that run: the distance from :math:`\\hat\\mu_E` to the nearest
    feature expectations any policy achieves, a floor under every margin), ``n_nonzero``
    (rewarding macrocells per world), ``n_solves`` (MDPs solved by all the max-margin runs).
    ``progress``: a bar with one tick per task (:func:`~ilcourse.progress.track`).
    """
    scores = {
        m: {"max_margin": [], "bc_cell": [], "bc_macro": [], "mu_error": []} for m in n_trajectories
    }
    random, n_nonzero, history, n_solves = [], [], {}, 0
    tasks = list(enumerate(spawn(seed, n_seeds)))
    for i, child in track(tasks, desc="apprenticeship-gridworld", unit="task", progress=progress):
        task = apprenticeship_task(child, max(n_trajectories))
        world, F, w = task.world, task.features, task.weights
        mu_star = feature_expectations(world.mdp, task.expert, F)
        S, A = world.mdp.n_states, world.mdp.n_actions
        random.append(_value_fraction(task, mu_star, np.full((S, A), 1.0 / A)))
        n_nonzero.append(int(np.count_nonzero(w)))
        for m in n_trajectories:
            demos = task.demos[:m]
            res = max_margin(demos, world.mdp, F, n_iters=n_iters, eps=eps, nonneg=False)
            n_solves += len(res.history)
            macro_clone = behavioral_clone_tabular(_macro_demos(demos, F), F.shape[1], A)
            cell = scores[m]
            cell["max_margin"].append(float(w @ res.mu_mix) / float(w @ mu_star))
            cell["bc_cell"].append(
                _value_fraction(task, mu_star, behavioral_clone_tabular(demos, S, A))
            )
            cell["bc_macro"].append(_value_fraction(task, mu_star, F @ macro_clone))
            cell["mu_error"].append(float(np.abs(res.mu_E - mu_star).sum()))
            if i == 0 and m == max(n_trajectories):
                mus = [h["mu"] for h in res.history]
                history = {
                    "margins": [h["margin"] for h in res.history],
                    "distances": [
                        float(np.linalg.norm(res.mu_E - mix))
                        for mix in _running_mixtures(res.mu_E, mus)
                    ],
                    "achievable_distance": distance_to_achievable(world.mdp, F, res.mu_E),
                }
    rows = []
    for m in n_trajectories:
        row = {"trajectories": m}
        for key, vals in scores[m].items():
            row[key] = round(float(np.mean(vals)), 4)
            if key != "mu_error":
                row[f"{key}_std"] = round(float(np.std(vals)), 4)
        rows.append(row)
    return {
        "rows": rows,
        "random": round(float(np.mean(random)), 4),
        "margins": np.round(history["margins"], 5).tolist(),
        "distances": np.round(history["distances"], 5).tolist(),
        "achievable_distance": round(history["achievable_distance"], 4),
        "n_nonzero": n_nonzero,
        "n_solves": n_solves,
    }


def _macro_demos(demos, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (macrocell, action) pairs of the demonstrations: the data of a clone that
    generalises across a macrocell."""
    return F.argmax(axis=1)[demos.states], demos.actions


def _value_fraction(task: ApprenticeshipTask, mu_star: np.ndarray, policy: np.ndarray) -> float:
    """A policy's exact value under the true reward, :math:`w^{*\\top}\\mu_\\pi`, as a fraction
    of the expert's."""
    mu = feature_expectations(task.world.mdp, policy, task.features)
    return float(task.weights @ mu) / float(task.weights @ mu_star)


def _running_mixtures(mu_E: np.ndarray, mus: list) -> list:
    """The best mixture's :math:`\\mu` after each new competitor (the projection onto their
    convex hull)."""
    return [mixture_weights(mu_E, np.array(mus[: n + 1]))[1] for n in range(len(mus))]


@experiment("irl-ambiguity", chapter=4)
def irl_ambiguity(seed: int = 0) -> dict:
    """Several rewards make the same demonstrations optimal; max-margin's answer depends on its
    form, and only its mixture matches.

    Exact throughout (no sampling; ``seed`` is unused): the expert's feature expectations
    with one-hot state features, the candidate rewards ``zero``, ``goal`` (the true one),
    ``time`` (-1 per step off the goal) and ``goal x 5``, and max-margin IRL in three forms
    (book with and without :math:`\\phi \\ge 0`, soft with C = 1). Keys: ``rows`` (``name``,
    ``expert_regret`` (0: the demonstrations are optimal under it), ``left``/``right`` (the
    planner's probabilities of each side), ``mismatch``, and for max-margin ``competitors``,
    ``mixture_mismatch``, ``mixture_left``/``mixture_right``, ``mixture_support``, the
    competitors of weight above 1e-6, and ``mixture_support_left``/``mixture_support_right``,
    those of them that pass left/right), ``expert`` (its sides),
    ``rewards`` (5 x 5 maps).
    """
    world = ambiguity_world()
    mdp = world.mdp
    expert = tie_breaking_expert(mdp)
    F = world.one_hot_features()
    mu_E = feature_expectations(mdp, expert, F)
    goal = world.cell_reward.ravel()
    candidates = {
        "zero": np.zeros(mdp.n_states),
        "goal": goal,
        "time": goal - 1.0,
        "goal x 5": 5.0 * goal,
    }
    rows, maps = [], {}
    for name, r in candidates.items():
        rows.append({"name": name, **describe_reward(world, expert, r)})
        maps[name] = r
    for name, form, nonneg in (
        ("max-margin, book, φ ≥ 0", "book", True),
        ("max-margin, book", "book", False),
        ("max-margin, soft C=1", "soft", False),
    ):
        res = max_margin(None, mdp, F, mu_E=mu_E, n_iters=50, form=form, eps=1e-4, nonneg=nonneg)
        mixture = res.policy
        sides = np.array([side_probabilities(world, p) for p in mixture.components])
        support = np.asarray(mixture.weights) > 1e-6  # the competitors it actually uses
        rows.append(
            {
                "name": name,
                **describe_reward(world, expert, res.reward),
                "competitors": len(mixture.components),
                "mixture_mismatch": round(
                    float(np.abs(res.mu_mix - mu_E).sum() / np.abs(mu_E).sum()), 4
                ),
                "mixture_left": round(float(mixture.weights @ sides[:, 0]), 3),
                "mixture_right": round(float(mixture.weights @ sides[:, 1]), 3),
                "mixture_support": int(support.sum()),
                "mixture_support_left": int((support & (sides[:, 0] > 0.5)).sum()),
                "mixture_support_right": int((support & (sides[:, 1] > 0.5)).sum()),
            }
        )
        maps[name] = res.reward
    left, right = side_probabilities(world, expert)
    return {
        "rows": rows,
        "expert": {"left": round(left, 3), "right": round(right, 3)},
        "rewards": {k: np.round(v, 4).reshape(world.shape).tolist() for k, v in maps.items()},
    }
