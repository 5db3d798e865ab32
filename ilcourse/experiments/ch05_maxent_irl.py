"""Chapter 5 — MaxEnt IRL on a 6 x 6 grid: recovering a reward that reproduces the expert's feature counts."""

from __future__ import annotations

import numpy as np

from ..data import rollout
from ..envs.gridworld import GridWorld
from ..experts import optimal_expert
from ..learners.maxent_irl import maxent_irl
from . import experiment

HORIZON = 12
SNAPSHOTS = (0, 1, 2, 5, 10, 20, 50, 100, 200)


def heatmap_world() -> GridWorld:
    """The 6 x 6 world: start bottom-left, a high-reward region top-right, a costly band across the middle."""
    reward = np.full((6, 6), -0.1)
    reward[0:2, 4:6] = 1.0
    reward[3, 1:5] = -1.0
    start = np.zeros((6, 6))
    start[5, 0] = 1.0
    return GridWorld(reward, start=start, slip=0.1, gamma=0.95)


@experiment("maxent-gridworld", chapter=5)
def maxent_gridworld(seed: int = 0, n_demos: int = 50, n_iters: int = 200, lr: float = 0.1) -> dict:
    """MaxEnt IRL on a 6 x 6 grid from 50 expert trajectories: the residual falls and the reward puts the expert's path high.

    One-hot state features, horizon 12, no discount inside the horizon. Keys:
    ``residuals`` (max-norm feature-matching residual per iteration), ``snapshots``
    (``{iteration: reward per cell}`` at the iterations of :data:`SNAPSHOTS`),
    ``true_reward``, ``demo_paths`` (the first 10 trajectories' states), ``visited_correlation``
    (correlation of recovered and true reward over the cells the expert visits).
    """
    world = heatmap_world()
    demos = rollout(world.make_env(max_episode_steps=HORIZON), optimal_expert(world.mdp), n_episodes=n_demos, seed=seed)
    F = world.one_hot_features()
    snapshots = {}
    for k in SNAPSHOTS:
        if k > n_iters:
            break
        res = maxent_irl(demos, world.mdp, F, gamma=1.0, lr=lr, n_iters=k, horizon=HORIZON, tol=0) if k else None
        snapshots[str(k)] = np.round(res.phi if res is not None else np.zeros(36), 4).tolist()
    final = maxent_irl(demos, world.mdp, F, gamma=1.0, lr=lr, n_iters=n_iters, horizon=HORIZON, tol=0)
    visited = np.unique(demos.states)
    corr = float(np.corrcoef(final.phi[visited], world.cell_reward.ravel()[visited])[0, 1])
    return {"residuals": np.round(final.residuals, 6).tolist(), "snapshots": snapshots, "true_reward": world.cell_reward.ravel().tolist(),
            "demo_paths": [t.observations.tolist() for t in demos[:10]], "visited_correlation": round(corr, 4)}
