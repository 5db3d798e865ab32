"""Chapter 4's apprenticeship task: Abbeel & Ng's gridworld at laptop scale.

A 32 x 32 grid of 4 x 4 macrocells (64 features), 30 % slip, :math:`\\gamma = 0.99`, a sparse
non-negative true reward over the macrocells, uniform starts, and an optimal expert's
demonstrations of :data:`DEMO_STEPS` steps. One seed fixes a task: it is split into the
world's seed and the demonstrations' seed. The experiment ``apprenticeship-gridworld`` runs
one task per child of its seed, ``spawn(seed, n_seeds)``; its first world is
``apprenticeship_task(spawn(seed, n_seeds)[0], n)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._validation import check_int
from ..data import Demonstrations, rollout
from ..envs.gridworld import GridWorld
from ..experts import optimal_expert
from ..policies import TabularPolicy
from ..seeding import Seed, generator, spawn
from ..tabular import TabularMDP

GRID, MACRO, SLIP, GAMMA = 32, 4, 0.3, 0.99
DEMO_STEPS = 400  # gamma^400 < 0.02: the truncated tail of a demonstration is negligible
N_TRAJECTORIES = (1, 3, 10, 30, 100)


@dataclass
class ApprenticeshipTask:
    """A world, its macrocell ``features`` (S, 64), the true ``weights`` :math:`w^*`, the
    ``expert`` (optimal for :math:`w^{*\\top}\\beta`) and its ``demos``."""

    world: GridWorld
    features: np.ndarray
    weights: np.ndarray
    expert: TabularPolicy
    demos: Demonstrations


def apprenticeship_world(seed: Seed) -> tuple[GridWorld, np.ndarray, np.ndarray]:
    """The world, its macrocell features (S, 64) and the true weights :math:`w^*`.

    :math:`w^*` is sparse and non-negative: each of the 64 macrocells is rewarding with
    probability 0.1, with a weight drawn uniformly from (0, 1); the weights are normalised
    to sum to 1. The reward of a cell is :math:`w^{*\\top} \\beta(s)`; starts are uniform.
    """
    rng = generator(seed)
    base = GridWorld(np.zeros((GRID, GRID)), slip=SLIP, gamma=GAMMA)
    F = base.macrocell_features(MACRO)
    k = F.shape[1]
    w = np.where(rng.random(k) < 0.1, rng.random(k), 0.0)
    if not w.any():
        w[rng.integers(k)] = 1.0
    w /= w.sum()
    return base.with_cell_reward((F @ w).reshape(GRID, GRID)), F, w


def apprenticeship_task(seed: Seed, n_trajectories: int) -> ApprenticeshipTask:
    """The task of ``seed``: its world and ``n_trajectories`` expert demonstrations.

    The first :math:`m` demonstrations do not depend on how many more are drawn.
    ``n_trajectories`` must be a positive integer.
    """
    from ..envs.gym_gridworld import GridWorldEnv

    check_int(n_trajectories, "n_trajectories")
    world_seed, demo_seed = spawn(seed, 2)
    world, F, w = apprenticeship_world(world_seed)
    expert = optimal_expert(world.mdp)
    env = GridWorldEnv(world, max_episode_steps=DEMO_STEPS)
    demos = rollout(env, expert, n_episodes=n_trajectories, seed=demo_seed)
    return ApprenticeshipTask(world, F, w, expert, demos)


def distance_to_achievable(mdp: TabularMDP, F: np.ndarray, mu: np.ndarray) -> float:
    """:math:`\\min_\\pi \\|\\mu - \\mu_\\pi\\|_2` over all policies, by a small convex program.

    The feature expectations any (stationary or not, mixed or not) policy achieves are
    :math:`F^\\top \\rho` for the discounted occupancies :math:`\\rho(s, a) \\ge 0` with
    :math:`\\sum_a \\rho(s', a) = p_0(s') + \\gamma \\sum_{s, a} T(s' \\mid s, a)\\, \\rho(s, a)`.
    """
    import cvxpy as cp
    import scipy.sparse as sp

    S, A = mdp.n_states, mdp.n_actions
    rho = cp.Variable(S * A, nonneg=True)
    flow = sp.kron(sp.identity(S), np.ones((1, A))) - mdp.gamma * sp.csr_matrix(mdp.P).T
    F_sa = np.repeat(np.asarray(F, dtype=float), A, axis=0)  # (S*A, k), row s * A + a
    problem = cp.Problem(
        cp.Minimize(cp.norm(F_sa.T @ rho - np.asarray(mu, dtype=float), 2)), [flow @ rho == mdp.p0]
    )
    problem.solve(solver=cp.CLARABEL)
    return float(problem.value)
