"""Chapter 7's task: the dock world, its changed versions, and the learners with their settings.

Everything is learned in chapter 0's dock world (a paved path around a field of mud, the
dock at the far end): behavioral cloning of the expert's demonstrations, DAgger with the
expert on call, SMILe, and MaxEnt IRL's reward over the cell types (path, mud). The world
then changes (:func:`changed_worlds`): a wall across the path with a paved bypass, a start
in the mud, a slipperier floor. The IRL learner plans again on its recovered reward there
(:func:`replan`); the clones run as they are. Simulation 5's sweep scores each learner by
its exact expected cost over a horizon (:func:`horizon_cost`, also chapter 7's exercise)
given a budget of expert labels (:func:`learn_on_budget`).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from functools import partial

import numpy as np

from .._validation import check_int
from ..data import (
    Demonstrations,
    Trajectory,
    empirical_feature_expectations,
    rollout,
    rollout_steps,
)
from ..envs.gridworld import GridWorld
from ..envs.worlds import DOCK_LAYOUT, DOCK_TRUE_REWARD, dock_world
from ..experts import optimal_expert
from ..learners import clone_tabular, dagger, maxent_irl, smile
from ..policies import as_policy_matrix
from ..seeding import Seed, spawn
from ..tabular import TabularMDP, policy_return, state_distributions, value_iteration

EPISODE_STEPS = 60  # the time limit of an episode in the transfer experiment
N_DEMOS = 10  # the expert's demonstrations in the transfer experiment
DAGGER_ITERS = 8  # DAgger's rounds there, round 0 (BC on the demonstrations) included
DOCK_STEPS = (EPISODE_STEPS, 200)  # the step counts at which :func:`docked_by` is reported
CLONE_SMOOTHING = 1e-6
IRL_STEPS = {"types": (0.2, 4000), "cells": (0.5, 1000)}
"""MaxEnt's step size and budget of gradient steps per reward model in the transfer experiment
(it stops earlier at a residual of 1e-3). The type counts reach 14, a cell's about 1: the
objective curves faster in the type weights and needs the smaller step; 4000 steps of it
reach a residual below 0.01 on every seed that a reward over the types can match."""
SWEEP_IRL_LR = 0.5  # the sweep's cheaper fit: the re-planned policy is what it scores
SWEEP_IRL_ITERS = 1000
CELL_TYPES = {"path": "S=", "mud": "~"}  # the dock ends the episode and pays nothing: no feature

HORIZONS = (30, 60, 90, 120)  # Simulation 5's horizons T
BUDGETS = (30, 60, 120, 240, 480, 960)  # its budgets of expert labels
MIXING_RATE = 0.5  # SMILe's mixing rate in the sweep
ROUND = 30  # expert labels per DAgger and SMILe round: a budget of q labels is q / ROUND rounds
SWEEP_SEEDS = 5
SWEEP_LEARNERS = ("bc", "dagger", "smile", "maxent")

BYPASS_LAYOUT = DOCK_LAYOUT.replace(
    "S=========\n~~~~~~~~~=\n~~~~~~~~~=\n~~~~~~~~~=",
    "S====#====\n~~~~=~~~~=\n~~~~=~~~~=\n~~~~=~~~~=",
)
"""The dock world with a wall across the paved path and a paved bypass through the mud."""


def type_features(world: GridWorld) -> np.ndarray:
    """Indicators of the cell types of :data:`CELL_TYPES`, (S, k), zero on terminal cells.

    Terminal cells are never acted in, so they carry no feature.
    """
    chars = np.array([list(row) for row in world.layout.splitlines()]).ravel()
    F = np.stack([np.isin(chars, list(c)) for c in CELL_TYPES.values()], axis=1).astype(float)
    F[world.terminals.ravel()] = 0.0
    return F


def cell_features(world: GridWorld) -> np.ndarray:
    """One-hot features, a weight per cell (chapter 5's choice), (S, S), zero on terminal cells."""
    F = np.eye(world.mdp.n_states)
    F[world.terminals.ravel()] = 0.0
    return F


REWARD_FEATURES = {"types": type_features, "cells": cell_features}


def reward_features(world: GridWorld, features: str = "types") -> np.ndarray:
    """The state features (S, k) of the IRL learner's reward model ``features`` in ``world``.

    ``features`` is a key of :data:`REWARD_FEATURES`: "types" (a weight per cell type of
    :data:`CELL_TYPES`) or "cells" (a weight per cell).
    """
    if features not in REWARD_FEATURES:
        raise ValueError(f"features must be one of {sorted(REWARD_FEATURES)}, got {features!r}")
    return REWARD_FEATURES[features](world)


def changed_worlds() -> dict[str, GridWorld]:
    """The dock world and three changes of it, each with the task's true reward."""
    base = dock_world()
    start = np.zeros(base.shape)
    start[2, 4] = 1.0  # in the middle of the mud
    return {
        "original": base,
        "wall and bypass": GridWorld.from_ascii(
            BYPASS_LAYOUT, DOCK_TRUE_REWARD, slip=base.slip, gamma=base.gamma
        ),
        "start in the mud": GridWorld(
            base.cell_reward, base.walls, base.terminals, start, base.slip, base.gamma, base.layout
        ),
        "slip 0.3": GridWorld(
            base.cell_reward, base.walls, base.terminals, base.start, 0.3, base.gamma, base.layout
        ),
    }


def dock_env(world: GridWorld, max_episode_steps: int):
    """The Gymnasium environment of ``world`` with a time limit of ``max_episode_steps``."""
    from ..envs.gym_gridworld import GridWorldEnv

    return GridWorldEnv(world, max_episode_steps=max_episode_steps)


def clone_learner(mdp: TabularMDP) -> Callable:
    """The tabular clone of chapters 1–3 with a vanishing pseudo-count, as a learner.

    A function ``Demonstrations -> Result`` (DAgger's and SMILe's ``learner=``): the
    expert's action where it was seen, uniform where not. The greedy clone would break the
    ties of unseen states towards action 0 ("up"), which in the dock world happens to lead
    back to the paved path: a hidden prior that flatters BC.
    """
    return partial(
        clone_tabular,
        n_states=mdp.n_states,
        n_actions=mdp.n_actions,
        smoothing=CLONE_SMOOTHING,
        greedy=False,
    )


def fit_reward(
    world: GridWorld,
    demos,
    features: str = "types",
    *,
    lr: float | None = None,
    n_iters: int | None = None,
):
    """MaxEnt IRL (chapter 5) from ``demos`` in ``world`` of a reward linear in ``features``.

    ``features``: "types" (:data:`CELL_TYPES`) or "cells" (one-hot), see
    :func:`reward_features`. ``lr`` and ``n_iters`` default to :data:`IRL_STEPS`
    [``features``]. Gradient ascent on a concave objective with step ``lr``: the
    step must be small where the demonstrations hold many slips (the soft policy's feature
    counts vary fast with the weights there), and many steps are needed where the match
    lies far out (the counts hardly vary with the weights there).
    """
    F = reward_features(world, features)
    default_lr, default_iters = IRL_STEPS[features]
    return maxent_irl(
        demos,
        world.mdp,
        F,
        gamma=world.gamma,
        lr=default_lr if lr is None else lr,
        n_iters=default_iters if n_iters is None else n_iters,
        tol=1e-3,
    )


def learn_in_dock(seed: Seed, with_irl: bool = True, features: str = "types") -> dict:
    """BC, DAgger and (with ``with_irl``) MaxEnt IRL, learned in the dock world.

    All from the same :data:`N_DEMOS` expert demonstrations; DAgger's later rounds collect
    with a seed of their own (``seed`` is split by purpose). Returns the policies (S, A)
    ``expert``, ``bc``, ``dagger``, the demonstrations ``demos``, ``expert_pairs``,
    ``dagger_queries``, the demonstrations' discounted counts of the cell types
    ``demo_counts`` (:data:`CELL_TYPES`), their mud count ``demo_mud`` and, with IRL,
    ``irl_weights`` and ``irl_residual``.
    """
    demo_seed, dagger_seed = spawn(seed, 2)
    base = dock_world()
    expert = optimal_expert(base.mdp)
    env = dock_env(base, EPISODE_STEPS)
    demos = rollout(env, expert, n_episodes=N_DEMOS, seed=demo_seed)
    learner = clone_learner(base.mdp)
    interactive = dagger(
        env,
        expert,
        n_iters=DAGGER_ITERS,
        n_rollout_steps=len(demos.states),
        learner=learner,
        initial_demos=demos,
        seed=dagger_seed,
    )
    counts = empirical_feature_expectations(demos, type_features(base), base.gamma)
    learned = {
        "expert": expert.table,
        "bc": learner(demos).policy.matrix,
        "dagger": interactive.policy.matrix,
        "demos": demos,
        "expert_pairs": len(demos.states),
        "dagger_queries": interactive.history[-1]["expert_queries"],
        "demo_counts": counts,
        "demo_mud": float(counts[list(CELL_TYPES).index("mud")]),
    }
    if with_irl:
        irl = fit_reward(base, demos, features)
        learned |= {"irl_weights": irl.phi, "irl_residual": irl.history[-1]["residual"]}
    return learned


def least_achievable(world: GridWorld, k: int) -> float:
    """The smallest discounted expected count of cell type ``k`` any policy can achieve.

    :math:`\\min_\\pi \\mathbb E_\\pi[\\sum_t \\gamma^t \\beta_k(s_t)]`. If the
    demonstrations' own count is below it, no reward of the form :math:`\\phi^\\top\\beta`
    matches them, and MaxEnt IRL's weight for that type keeps falling (the residual never
    vanishes).
    """
    model = world.mdp.with_reward(-type_features(world)[:, k])
    return -policy_return(model, value_iteration(model).policy)


def matching_gap(world: GridWorld, mu_E: np.ndarray, n_directions: int = 720) -> float:
    """How far the type counts ``mu_E`` lie outside what any policy can achieve; > 0: no match.

    .. math::
        g = \\max_{\\|w\\|_1 = 1} \\Big( w^\\top \\mu_E - \\max_\\pi \\mathbb E_\\pi
        \\Big[\\sum_t \\gamma^t w^\\top \\beta(s_t)\\Big] \\Big),

    over ``n_directions`` directions :math:`w` in the plane of the two features of
    :data:`CELL_TYPES` (value iteration for each). A positive :math:`g` is a reward
    direction in which the demonstrations did better than any policy can in expectation:
    no reward of the form :math:`\\phi^\\top\\beta` matches them, and MaxEnt IRL's residual
    :math:`\\|\\mu_E - \\mu_\\pi\\|_\\infty` stays at least :math:`g` for every :math:`\\phi`.
    :func:`least_achievable` is the direction :math:`w = (0, -1)`.
    """
    F = type_features(world)
    angles = np.linspace(0.0, 2 * np.pi, n_directions, endpoint=False)
    W = np.stack([np.cos(angles), np.sin(angles)], axis=1)
    W /= np.abs(W).sum(axis=1, keepdims=True)
    best = []
    for w in W:
        model = world.mdp.with_reward(F @ w)
        best.append(policy_return(model, value_iteration(model).policy))
    return float(np.max(W @ np.asarray(mu_E, dtype=float) - np.array(best)))


def replan(world: GridWorld, weights: np.ndarray, features: str = "types") -> np.ndarray:
    """The optimal deterministic policy (S,) of ``world`` for the learned reward.

    The world's true reward is replaced by :math:`r = F \\phi` with ``F`` the
    :func:`reward_features` named ``features`` and :math:`\\phi` = ``weights``.
    """
    reward = reward_features(world, features) @ np.asarray(weights)
    return value_iteration(world.with_cell_reward(reward.reshape(world.shape)).mdp).policy


def docked_by(world: GridWorld, policy, steps: int) -> float:
    """The exact probability that ``policy`` has reached the dock within ``steps`` steps.

    From the start of ``world``; the dock is any terminal cell.
    """
    d = state_distributions(world.mdp, policy, steps)
    return float(d[-1, world.terminals.ravel()].sum())


def horizon_cost(mdp: TabularMDP, policy, horizon: int) -> float:
    """Expected total cost of ``policy`` over ``horizon`` undiscounted steps from the start.

    :math:`-\\mathbb E[\\sum_{t<T} r(s_t)]` with :math:`T` = ``horizon``; ``policy`` is
    (S,) actions or an (S, A) matrix.
    """
    pi = as_policy_matrix(policy, mdp.n_states, mdp.n_actions)
    model = TabularMDP(mdp.T, mdp.R, 1.0, mdp.p0, horizon=horizon)
    return -policy_return(model, np.broadcast_to(pi, (horizon, *pi.shape)))


def sweep_seed(k: int, seed: int = 0, n_seeds: int = SWEEP_SEEDS) -> np.random.SeedSequence:
    """The seed of run ``k`` of the sweeps over ``n_seeds`` runs: ``spawn(seed, n_seeds)[k]``.

    Made afresh at every call, so that it can be passed to :func:`learn_on_budget` or
    :func:`budget_clone` again and give the same run.
    """
    return spawn(seed, n_seeds)[k]


def _budget_seeds(seed: Seed) -> dict[str, np.random.SeedSequence]:
    """``seed`` split by purpose: the expert's demonstrations, DAgger's rounds, SMILe's rounds."""
    return dict(zip(("demos", "dagger", "smile"), spawn(seed, 3), strict=True))


def budget_demos(world: GridWorld, horizon: int, budget: int, seed: Seed) -> Demonstrations:
    """The expert's ``budget`` labels in episodes of ``horizon`` steps.

    The demonstrations :func:`learn_on_budget` gives BC and MaxEnt IRL for ``seed``.
    """
    return _expert_labels(world, horizon, budget, _budget_seeds(seed)["demos"])


def _expert_labels(world: GridWorld, horizon: int, budget: int, seed: Seed) -> Demonstrations:
    env = dock_env(world, horizon)
    return rollout_steps(env, optimal_expert(world.mdp), budget, seed)


def _first_pairs(demos: Demonstrations, n: int) -> Demonstrations:
    """The first ``n`` state-action pairs of ``demos``, the episode they end in cut there."""
    episodes, left = [], n
    for traj in demos:
        if left <= 0:
            break
        if len(traj) > left:
            cut = {**traj.info, "max_steps_reached": True}
            rewards = None if traj.rewards is None else traj.rewards[:left]
            obs = traj.observations[: left + 1]
            traj = Trajectory(obs, traj.actions[:left], rewards, False, True, cut)
        episodes.append(traj)
        left -= len(traj)
    return Demonstrations(episodes)


def learn_on_budget(
    world: GridWorld, horizon: int, budget: int, seed: Seed
) -> dict[str, tuple[np.ndarray, float]]:
    """Each learner of :data:`SWEEP_LEARNERS` given ``budget`` expert labels.

    In episodes of ``horizon`` steps. BC and MaxEnt IRL get the expert's demonstrations of
    ``budget`` steps (:func:`budget_demos`); DAgger and SMILe spend the budget in rounds of
    :data:`ROUND` labels (DAgger's first round is BC on the first ``ROUND`` of those
    demonstrations, SMILe's first round the expert's own rollouts). Returns
    {name: (policy (S, A), seconds to learn)}.
    """
    check_int(horizon, "horizon")
    check_int(budget, "budget")
    if budget % ROUND:
        raise ValueError(f"budget must be a multiple of ROUND={ROUND}, got {budget}")
    seeds = _budget_seeds(seed)
    mdp, expert, learner = world.mdp, optimal_expert(world.mdp), clone_learner(world.mdp)
    env = dock_env(world, horizon)
    demos = _expert_labels(world, horizon, budget, seeds["demos"])
    n_rounds = budget // ROUND
    fits = {
        "bc": lambda: learner(demos).policy.matrix,
        "dagger": lambda: (
            dagger(
                env,
                expert,
                n_iters=n_rounds,
                n_rollout_steps=ROUND,
                learner=learner,
                initial_demos=_first_pairs(demos, ROUND),
                seed=seeds["dagger"],
            ).policy.matrix
        ),
        "smile": lambda: (
            smile(
                env,
                expert,
                n_iters=n_rounds,
                mixing_rate=MIXING_RATE,
                steps_per_iter=ROUND,
                learner=learner,
                seed=seeds["smile"],
            ).policy.matrix
        ),
        "maxent": lambda: as_policy_matrix(
            replan(world, _sweep_fit(world, demos).phi), mdp.n_states, mdp.n_actions
        ),
    }
    return {name: _timed(fits[name]) for name in SWEEP_LEARNERS}


def _sweep_fit(world: GridWorld, demos):
    """The sweep's MaxEnt fit: :data:`SWEEP_IRL_ITERS` steps of :data:`SWEEP_IRL_LR`."""
    return fit_reward(world, demos, lr=SWEEP_IRL_LR, n_iters=SWEEP_IRL_ITERS)


def budget_clone(
    world: GridWorld, horizon: int, budget: int, seed: Seed
) -> tuple[Demonstrations, np.ndarray]:
    """The demonstrations of :func:`budget_demos` and BC's table fitted to them: (demos, (S, A))."""
    demos = budget_demos(world, horizon, budget, seed)
    return demos, clone_learner(world.mdp)(demos).policy.matrix


def _timed(fit: Callable[[], np.ndarray]) -> tuple[np.ndarray, float]:
    """``fit()``'s policy matrix and the seconds it took."""
    start = time.perf_counter()
    policy = np.asarray(fit())
    return policy, time.perf_counter() - start
