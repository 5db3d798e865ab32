"""Hand-designed experts for Gymnasium's classic-control tasks, and Ho & Ermon's subsampled
demonstrations (chapter 6).

* **CartPole-v1**: push the cart towards the side the pole is falling to, a linear rule
  :math:`a = [\\theta + 0.5\\dot\\theta + 0.05x + 0.1\\dot x > 0]` that balances for the
  full 500 steps from every start the tests try.
* **Acrobot-v1**: pump energy by applying the torque in the direction the second joint
  is already turning, :math:`a = 1 + \\mathrm{sign}(\\dot\\theta_2)` (torque -1, 0, +1); it swings
  the tip above the bar in about 80 steps, close to the expert of Ho & Ermon (-75 return).

Ho & Ermon subsample expert trajectories (every 10th pair for CartPole, every 5th for
Acrobot and MountainCar) so that few trajectories really are few data;
:func:`subsample` does the same.
"""

from __future__ import annotations

import numpy as np

from .._validation import check_int
from ..data import Demonstrations, Trajectory, as_demonstrations, rollout
from ..policies import FunctionPolicy
from ..seeding import Seed, generator

SUBSAMPLE = {"CartPole-v1": 10, "Acrobot-v1": 5, "MountainCar-v0": 5}


def cartpole_action(obs) -> int:
    """The CartPole expert's action for one observation (x, ẋ, θ, θ̇)."""
    x, x_dot, theta, theta_dot = obs
    return int(theta + 0.5 * theta_dot + 0.05 * x + 0.1 * x_dot > 0)


def acrobot_action(obs) -> int:
    """The Acrobot expert's action for one observation (cos θ1, sin θ1, cos θ2, sin θ2, θ̇1,
    θ̇2)."""
    return int(1 + np.sign(obs[5]))


EXPERTS = {"CartPole-v1": cartpole_action, "Acrobot-v1": acrobot_action}


def classic_control_expert(env_id: str) -> FunctionPolicy:
    """The hand-designed expert of ``env_id`` as a policy (one of :data:`EXPERTS`' tasks;
    another ``env_id`` is a :class:`ValueError`, a non-string a :class:`TypeError`)."""
    if not isinstance(env_id, str):
        raise TypeError(f"env_id must be a string, got {type(env_id).__name__}")
    if env_id not in EXPERTS:
        raise ValueError(
            f"env_id: no hand-designed expert for {env_id!r}; known: {', '.join(EXPERTS)}"
        )
    return FunctionPolicy(EXPERTS[env_id])


def expert_demonstrations(env_id: str, n_trajectories: int, seed: Seed = 0) -> Demonstrations:
    """``n_trajectories`` full episodes of the expert, from seeded starts.

    Raises
    ------
    TypeError, ValueError
        If ``env_id`` has no expert (see :func:`classic_control_expert`) or
        ``n_trajectories`` is not a positive integer.
    """
    import gymnasium as gym

    expert = classic_control_expert(env_id)
    check_int(n_trajectories, "n_trajectories")
    return rollout(gym.make(env_id), expert, n_episodes=n_trajectories, seed=seed)


def subsample(demos: Demonstrations, every: int, seed: Seed = 0) -> Demonstrations:
    """Every ``every``-th (state, action) pair of each trajectory, from a random offset.

    Each subsampled trajectory keeps only its pairs (no next states, no rewards) and whether
    the episode terminated (GAIL's absorbing state needs it). ``demos`` is anything
    :func:`~ilcourse.data.as_demonstrations` accepts (an empty dataset is a
    :class:`ValueError`); ``every`` must be a positive integer.
    """
    demos = as_demonstrations(demos)
    check_int(every, "every")
    rng = generator(seed)
    parts = []
    for traj in demos:
        start = int(rng.integers(every))
        states = np.asarray(traj.states, dtype=np.float32)[start::every]
        actions = np.asarray(traj.actions, dtype=np.int64)[start::every]
        parts.append(Trajectory(states, actions, None, traj.terminated, traj.truncated))
    return Demonstrations(parts)
