"""Chapter 5's heatmap task: MaxEnt IRL on a 6 x 6 world with a rewarding corner.

The world is :func:`~ilcourse.envs.worlds.heatmap_world`. The optimal expert's
demonstrations of :data:`HORIZON` steps start in the bottom-left corner; the experiment
``maxent-gridworld`` keeps the recovered reward at the iterations :data:`SNAPSHOTS` for
Simulation 4.
"""

from __future__ import annotations

from .._validation import check_int
from ..data import Demonstrations, rollout
from ..envs.worlds import heatmap_world
from ..experts import optimal_expert
from ..seeding import Seed

HORIZON = 12
SNAPSHOTS = (0, 1, 2, 5, 10, 20, 50, 100, 200)


def heatmap_demos(n_demos: int, seed: Seed) -> Demonstrations:
    """``n_demos`` (a positive integer) trajectories of :data:`HORIZON` steps of the world's
    optimal expert."""
    from ..envs.gym_gridworld import GridWorldEnv

    check_int(n_demos, "n_demos")
    world = heatmap_world()
    env = GridWorldEnv(world, max_episode_steps=HORIZON)
    return rollout(env, optimal_expert(world.mdp), n_episodes=n_demos, seed=seed)
