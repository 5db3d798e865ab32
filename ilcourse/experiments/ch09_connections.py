"""Chapter 9 — connections: online planning on a recovered reward, validating policies, and
RLHF on a gridworld.

``lookahead-recovered-reward``: MaxEnt IRL (chapter 5) recovers a reward from chapter 5's
demonstrations; a depth-limited online planner (:mod:`ilcourse.tabular.lookahead`) then
acts on the true reward and on the recovered ones, and its true return is measured against
the search depth. ``policy-validation``: held-out action accuracy against true return for
several learners. ``rlhf-gridworld`` and ``rlhf-seeds``: RLHF's reward model, as follows.

Trajectories of mixed quality are drawn on chapter 5's 6 x 6 world from soft-optimal
policies at several temperatures (near-optimal to near-random). A hidden labeller compares
random pairs of them by their true discounted returns with Bradley–Terry noise; a linear
(one-hot) reward model is fitted to the labels; the learned reward is then judged twice: by
how well it ranks held-out trajectories (Spearman's rank correlation with the true
returns) and by the true return of the policy planned on it (value iteration).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.stats import spearmanr

from ..data import Demonstrations, rollout
from ..data.features import trajectory_features
from ..envs.gym_gridworld import GridWorldEnv
from ..envs.worlds import heatmap_world
from ..experts import optimal_expert
from ..learners.behavioral_cloning import clone_tabular
from ..learners.maxent_irl import maxent_irl
from ..learners.preferences import fit_reward_model, label_pairs
from ..policies import MixturePolicy, as_policy_matrix, uniform_policy
from ..progress import track
from ..seeding import generator, spawn
from ..tabular import occupancy, policy_return, soft_value_iteration, value_iteration
from ..tabular.lookahead import lookahead_policy
from ..tasks import heatmap
from . import experiment

HORIZON = 20
RATIONALITY = 1.0  # the labeller's beta: P(prefer 1) = sigmoid(RATIONALITY (R1 - R2))
# Soft-optimal policies of reward / temperature, near-optimal to near-random.
TEMPERATURES = (0.03, 0.1, 0.3, 1.0, 10.0)
PAIR_COUNTS = (10, 30, 100, 300, 1000)
# The reward model's penalty; with 1e-3 the planner often exploits one badly estimated cell
# (chapter 9's pitfall).
L2 = 0.03


def trajectory_pool(world, n: int, seed) -> np.ndarray:
    """Discounted one-hot features (n, S) of ``n`` trajectories of ``HORIZON`` steps.

    Each trajectory comes from a soft-optimal policy at a temperature drawn uniformly from
    :data:`TEMPERATURES` (a mixture drawn per episode); :math:`\\theta^\\top\\Phi(\\tau)` with
    the world's cell rewards as :math:`\\theta` is the trajectory's discounted return (arrival
    at a terminal counted as the world pays it).
    """
    soft = [
        soft_value_iteration(world.mdp.R / t, world.mdp, gamma=world.gamma, n_iters=500)
        for t in TEMPERATURES
    ]
    weights = np.full(len(TEMPERATURES), 1 / len(TEMPERATURES))
    mixture = MixturePolicy([r.as_policy() for r in soft], weights, per="episode")
    env = GridWorldEnv(world, max_episode_steps=HORIZON)
    trajectories = rollout(env, mixture, n_episodes=n, seed=seed)
    return trajectory_features(
        trajectories, world.one_hot_features(), world.gamma, terminal_arrival=True
    )


def planned_return(world, cell_reward: np.ndarray) -> float:
    """True return of the greedy policy planned (value iteration) on ``cell_reward``."""
    plan = value_iteration(world.with_cell_reward(np.asarray(cell_reward).reshape(world.shape)).mdp)
    return policy_return(world.mdp, plan.policy)


def one_run(world, n_pairs: int, pool: np.ndarray, test: np.ndarray, seed, l2: float = L2) -> dict:
    """Label ``n_pairs`` random pairs of the ``pool``, fit the reward model, and score it.

    ``pool`` and ``test`` are trajectory features (n, S) from :func:`trajectory_pool`; the
    model is scored by its rank correlation on ``test`` and by planning on it.
    """
    rng = generator(seed)
    true = world.cell_reward.ravel()
    R_pool, R_test = pool @ true, test @ true
    i, j = rng.integers(len(pool), size=(2, n_pairs))
    labels = label_pairs(R_pool[i], R_pool[j], rng, RATIONALITY)
    theta = fit_reward_model(pool[i], pool[j], labels, l2=l2)
    rho = spearmanr(test @ theta, R_test).statistic
    return {
        "n_pairs": n_pairs,
        "spearman": float(rho),
        "planned_return": planned_return(world, theta),
        "label_agreement": float(np.mean(labels == (R_pool[i] > R_pool[j]))),
        "theta": np.round(theta, 4).tolist(),
        "favourite_cell": favourite_cell(world, theta),
    }


def favourite_cell(world, cell_reward: np.ndarray) -> int:
    """The cell where the policy planned on ``cell_reward`` spends most of its discounted time
    (its destination)."""
    plan = value_iteration(world.with_cell_reward(np.asarray(cell_reward).reshape(world.shape)).mdp)
    return int(np.argmax(occupancy(world.mdp, plan.policy)))


@experiment("rlhf-gridworld", chapter=9)
def rlhf_gridworld(
    seed: int = 0,
    pair_counts: tuple[int, ...] = PAIR_COUNTS,
    n_pool: int = 400,
    n_test: int = 200,
    l2: float = L2,
) -> dict:
    """A reward model from Bradley–Terry preferences on a 6 x 6 grid: rank correlation and
    planned return against the number of pairs.

    ``seed`` is split (:func:`ilcourse.seeding.spawn`) into the pool's, the test set's and the
    labels' seeds, the last into one per pair count. Returns ``runs`` (one per pair count:
    ``spearman`` on the held-out trajectories, ``planned_return`` (true return of the policy
    planned on the learned reward), ``ratio`` (J / J*), ``normalized``
    ((J − J_random)/(J* − J_random)), ``label_agreement`` (share of labels that agree with the
    true order), ``theta`` (the learned reward per cell) and ``favourite_cell`` (where the
    planned policy spends most of its time)), ``optimal_return`` J*, ``random_return``
    J_random, ``true_reward``, ``test_return_range`` and ``pool_visits`` (discounted visits of
    each cell, summed over the pool).
    """
    world = heatmap_world()
    pool_seed, test_seed, label_seed = spawn(seed, 3)
    pool = trajectory_pool(world, n_pool, pool_seed)
    test = trajectory_pool(world, n_test, test_seed)
    true = world.cell_reward.ravel()
    R_test = test @ true
    J_opt = policy_return(world.mdp, value_iteration(world.mdp).policy)
    J_rand = random_return(world)
    runs = []
    for n, run_seed in zip(pair_counts, spawn(label_seed, len(pair_counts)), strict=True):
        run = one_run(world, n, pool, test, run_seed, l2)
        runs.append(
            run
            | {
                "ratio": run["planned_return"] / J_opt,
                "normalized": (run["planned_return"] - J_rand) / (J_opt - J_rand),
            }
        )
    return {
        "runs": runs,
        "optimal_return": J_opt,
        "random_return": J_rand,
        "true_reward": true.tolist(),
        "test_return_range": [float(R_test.min()), float(R_test.max())],
        "pool_visits": np.round(pool.sum(axis=0), 4).tolist(),
    }


def random_return(world) -> float:
    """True return of the uniformly random policy, the zero of the normalised return."""
    mdp = world.mdp
    return policy_return(mdp, uniform_policy(mdp.n_states, mdp.n_actions))


def normalized_return(world, policy) -> float:
    """:math:`(J(\\pi) - J_{random}) / (J^* - J_{random})` on the world's true reward: 0 is
    random, 1 is optimal."""
    J_opt = policy_return(world.mdp, value_iteration(world.mdp).policy)
    J_rand = random_return(world)
    return (policy_return(world.mdp, policy) - J_rand) / (J_opt - J_rand)


@experiment("rlhf-seeds", chapter=9)
def rlhf_seeds(
    seed: int = 0,
    n_seeds: int = 5,
    penalties: tuple[float, ...] = (L2, 1e-3),
    progress: bool = False,
) -> dict:
    """The pairs sweep of ``rlhf-gridworld`` for seeds ``seed .. seed + n_seeds - 1`` and two
    penalties (about 15 s).

    Keys: ``seeds``, ``pair_counts``, ``penalties``, and ``runs[str(l2)]``: one list per seed of
    the ``runs`` of :func:`rlhf_gridworld` (``theta`` included). ``progress``: a bar with one
    tick per sweep (:func:`~ilcourse.progress.track`).
    """
    seeds = list(range(seed, seed + n_seeds))
    runs: dict[str, list] = {str(l2): [] for l2 in penalties}
    cells = [(l2, s) for l2 in dict.fromkeys(penalties) for s in seeds]  # each penalty once
    for l2, s in track(cells, desc="rlhf-seeds", unit="sweep", progress=progress):
        runs[str(l2)].append(rlhf_gridworld(seed=s, l2=l2)["runs"])
    return {
        "seeds": seeds,
        "pair_counts": list(PAIR_COUNTS),
        "penalties": list(penalties),
        "runs": runs,
    }


# -- online planning on a recovered reward ---------------------------------------------------

IRL_HORIZON = heatmap.HORIZON  # chapter 5's set-up: 50 demonstrations of 12 steps
DEPTHS = tuple(range(1, 13))
SMOOTH_WIDTH = 3.0


def smooth_features(world, width: float = SMOOTH_WIDTH) -> np.ndarray:
    """Gaussian bumps, one centred on every cell, shape (S, S):
    :math:`b_j(s) = \\exp(-\\|c(s) - c_j\\|^2 / 2w^2)`.

    A reward linear in them, :math:`r(s) = \\sum_j \\phi_j b_j(s)`, is smooth over the grid at the
    scale ``width`` (in cells); with ``width`` → 0 they become the one-hot features.
    """
    if width <= 0:
        raise ValueError(f"width must be positive, got {width!r}")
    rows, cols = np.divmod(np.arange(world.mdp.n_states), world.shape[1])
    d2 = (rows[:, None] - rows[None, :]) ** 2 + (cols[:, None] - cols[None, :]) ** 2
    return np.exp(-d2 / (2 * width**2))


def recovered_rewards(world, demos) -> dict[str, np.ndarray]:
    """Cell rewards recovered by MaxEnt IRL from ``demos``: chapter 5's one-hot features, and
    :func:`smooth_features`."""
    out = {}
    for name, F, n_iters in (
        ("maxent-onehot", world.one_hot_features(), 200),
        ("maxent-smooth", smooth_features(world), 300),
    ):
        res = maxent_irl(
            demos, world.mdp, F, gamma=1.0, lr=0.1, n_iters=n_iters, horizon=IRL_HORIZON, tol=0
        )
        out[name] = F @ res.phi
    return out


def min_depth(curve, depths, level: float = 0.95):
    """The smallest depth whose normalised return reaches ``level`` (None if none does)."""
    return next((d for d, v in zip(depths, curve, strict=True) if v >= level), None)


@experiment("lookahead-recovered-reward", chapter=9)
def lookahead_recovered_reward(
    seed: int = 0,
    n_seeds: int = 5,
    n_demos: int = 50,
    depths: tuple[int, ...] = DEPTHS,
    progress: bool = False,
) -> dict:
    """A depth-limited online planner on the true reward and on rewards recovered by MaxEnt
    IRL: true return against depth.

    Chapter 5's world and demonstrations (``n_demos`` of 12 steps, one set per seed ``seed ..
    seed + n_seeds - 1``). Rewards: ``true``, ``maxent-onehot`` (chapter 5's features) and
    ``maxent-smooth`` (:func:`smooth_features`, width 3). Keys: ``depths``, ``seeds``,
    ``normalized[reward]`` (per seed, the normalised true return of the depth-d planner for
    each depth), ``full_plan[reward]`` (per seed, of value iteration on that reward),
    ``min_depth[reward]`` (per seed, the smallest depth reaching 0.95), ``rewards`` (the
    first seed's reward maps, 6 x 6) and ``distance`` (steps from the start to the nearest
    rewarding cell). ``progress``: a bar with one tick per seed (:func:`~ilcourse.progress.track`).
    """
    world = heatmap_world()
    seeds = list(range(seed, seed + n_seeds))
    names = ("true", "maxent-onehot", "maxent-smooth")
    normalized = {n: [] for n in names}
    full = {n: [] for n in names}
    maps = {}
    for s in track(seeds, desc="lookahead-recovered-reward", unit="seed", progress=progress):
        demos = heatmap.heatmap_demos(n_demos, s)
        rewards = {"true": world.cell_reward.ravel()} | recovered_rewards(world, demos)
        for name, r in rewards.items():
            mdp = world.with_cell_reward(r.reshape(world.shape)).mdp
            normalized[name].append(
                [round(normalized_return(world, lookahead_policy(mdp, d)), 4) for d in depths]
            )
            full[name].append(
                round(
                    normalized_return(
                        world, as_policy_matrix(value_iteration(mdp).policy, *world.mdp.R.shape)
                    ),
                    4,
                )
            )
            if s == seed:
                maps[name] = np.round(r.reshape(world.shape), 3).tolist()
    start = np.argwhere(world.start > 0)[0]
    distance = int(np.abs(np.argwhere(world.cell_reward > 0) - start).sum(axis=1).min())
    return {
        "depths": list(depths),
        "seeds": seeds,
        "normalized": normalized,
        "full_plan": full,
        "min_depth": {n: [min_depth(c, depths) for c in normalized[n]] for n in names},
        "rewards": maps,
        "distance": distance,
    }


# -- policy validation -----------------------------------------------------------------------

BC_DEMOS = (1, 3, 10, 50)
PLANNER_DEPTH = 9
TEST_HORIZON = 20  # steps of each held-out expert episode (the demonstrations have IRL_HORIZON)


def validation_episodes(seed, n_test: int = 100) -> tuple[Demonstrations, Demonstrations]:
    """One seed's data for policy validation on chapter 5's world: 50 expert demonstrations of
    ``IRL_HORIZON`` steps, and ``n_test`` held-out expert episodes of ``TEST_HORIZON`` steps
    (from independent children of ``seed``)."""
    world = heatmap_world()
    demo_seed, test_seed = spawn(seed, 2)
    demos = heatmap.heatmap_demos(50, demo_seed)
    env = GridWorldEnv(world, max_episode_steps=TEST_HORIZON)
    return demos, rollout(env, optimal_expert(world.mdp), n_episodes=n_test, seed=test_seed)


def mode_clone(demos, n_states: int, n_actions: int) -> np.ndarray:
    """Tabular BC's modal expert action per state, as an (S, A) matrix.

    Each row is uniform over the actions the expert took most often in that state, so ties
    are split evenly and a state without data gets the uniform row: off the expert's path
    the clone acts at random (unlike ``clone_tabular(..., greedy=True)``, which takes the
    lowest-index action there).
    """
    freq = clone_tabular(demos, n_states, n_actions, smoothing=0.0).policy.table
    best = freq == freq.max(axis=1, keepdims=True)
    return best / best.sum(axis=1, keepdims=True)


def validated_policies(world, demos) -> list[np.ndarray]:
    """The (S, A) matrices of policy validation's learners, in the order of its ``learners``.

    Tabular BC's modal action (:func:`mode_clone`: ties and unseen states uniform) on the
    first 1, 3, 10 and 50 demonstrations, MaxEnt IRL + value iteration, the depth-9
    lookahead planner on the true reward, and the uniformly random policy.
    """
    S, A = world.mdp.R.shape
    policies = [mode_clone(demos[:n], S, A) for n in BC_DEMOS]
    phi = maxent_irl(
        demos,
        world.mdp,
        world.one_hot_features(),
        gamma=1.0,
        lr=0.1,
        n_iters=200,
        horizon=IRL_HORIZON,
        tol=0,
    ).phi
    plan = value_iteration(world.with_cell_reward(phi.reshape(world.shape)).mdp)
    policies.append(as_policy_matrix(plan.policy, S, A))
    policies.append(lookahead_policy(world.mdp, PLANNER_DEPTH))
    policies.append(uniform_policy(S, A))
    return policies


@experiment("policy-validation", chapter=9)
def policy_validation(seed: int = 0, n_seeds: int = 5, n_test: int = 100) -> dict:
    """Held-out action accuracy against true return, for BC, MaxEnt IRL + planning, a lookahead
    planner and a random policy.

    On chapter 5's world, for each seed of ``seed .. seed + n_seeds - 1``
    (:func:`validation_episodes`): 50 expert demonstrations of 12 steps train tabular BC's
    modal action (:func:`mode_clone`) on the first 1, 3, 10 and 50 of them and MaxEnt IRL
    (one-hot features, then value iteration); the depth-9 lookahead planner on the true reward
    and the uniformly random policy need no data (:func:`validated_policies`). Each is scored
    by its **accuracy**, the mean probability it gives the expert's action on ``n_test`` fresh
    expert episodes of ``TEST_HORIZON`` (20) steps, and by its normalised true return. Keys:
    ``learners``, ``seeds``, ``accuracy[learner]`` and ``normalized[learner]`` (per seed),
    ``goal_share`` (per seed, the share of the planner's disagreements with the expert that
    lie in the rewarding corner).
    """
    world = heatmap_world()
    goal = world.cell_reward.ravel() > 0
    seeds = list(range(seed, seed + n_seeds))
    learners = [f"BC, {n} demo{'s' * (n > 1)}" for n in BC_DEMOS] + [
        "MaxEnt IRL + planning",
        f"lookahead, depth {PLANNER_DEPTH}",
        "random",
    ]
    accuracy = {name: [] for name in learners}
    normalized = {name: [] for name in learners}
    goal_share = []
    for s in seeds:
        demos, test = validation_episodes(s, n_test)
        policies = validated_policies(world, demos)
        for name, P in zip(learners, policies, strict=True):
            accuracy[name].append(round(float(np.mean(P[test.states, test.actions])), 4))
            normalized[name].append(round(normalized_return(world, P), 4))
        miss = 1 - policies[-2][test.states, test.actions]
        goal_share.append(round(float(miss[goal[test.states]].sum() / miss.sum()), 4))
    return {
        "learners": learners,
        "seeds": seeds,
        "accuracy": accuracy,
        "normalized": normalized,
        "goal_share": goal_share,
    }


# -- the prose's examples and bounds ----------------------------------------------------------


def exploited_runs(sweep: dict, l2: float = 1e-3) -> list[tuple[int, int]]:
    """The exploited runs of the stored ``rlhf-seeds`` sweep under penalty ``l2``: ``(i, k)``
    (seed index, pair-count index) of every run that ranks held-out trajectories with a
    Spearman correlation above 0.9 yet plans a normalised return below 0.5."""
    return [
        (i, k)
        for i, per_seed in enumerate(sweep["runs"][str(l2)])
        for k, run in enumerate(per_seed)
        if run["spearman"] > 0.9 and run["normalized"] < 0.5
    ]


def first_safe_pair_count(sweep: dict, l2: float = L2, level: float = 0.5) -> int | None:
    """The smallest pair count from which every seed of the stored ``rlhf-seeds`` sweep, under
    penalty ``l2``, plans a normalised return of at least ``level`` (None if none does)."""
    norm = np.array([[run["normalized"] for run in s] for s in sweep["runs"][str(l2)]])
    for k, n in enumerate(sweep["pair_counts"]):
        if norm[:, k:].min() >= level:
            return n
    return None


def worst_exploited(sweep: dict, l2: float = 1e-3) -> tuple[int, int]:
    """The pitfall's example in the stored ``rlhf-seeds`` sweep: ``(seed, k)`` of the run under
    penalty ``l2`` that ranks held-out trajectories with a Spearman correlation above 0.9 and
    plans the lowest normalised return (``k`` indexes ``pair_counts``)."""
    runs = sweep["runs"][str(l2)]
    exploited = [
        (run["normalized"], i, k)
        for i, per_seed in enumerate(runs)
        for k, run in enumerate(per_seed)
        if run["spearman"] > 0.9
    ]
    if not exploited:
        raise ValueError(f"no run with penalty {l2} ranks with a Spearman correlation above 0.9")
    _, i, k = min(exploited)
    return sweep["seeds"][i], k


def at_least(x: float, decimals: int = 2) -> str:
    """``x`` rounded down to ``decimals`` places, so that "at least" the printed value is true:
    ``at_least(0.9160) == "0.91"``."""
    scale = 10**decimals
    return f"{math.floor(round(x * scale, 9)) / scale:.{decimals}f}"


def at_most(x: float, decimals: int = 2) -> str:
    """``x`` rounded up to ``decimals`` places, so that "at most" the printed value is true:
    ``at_most(0.452) == "0.46"``."""
    scale = 10**decimals
    return f"{math.ceil(round(x * scale, 9)) / scale:.{decimals}f}"
