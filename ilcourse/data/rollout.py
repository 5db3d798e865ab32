"""Seeded rollouts of any policy in any Gymnasium-API environment.

Chapter 0 uses them to record expert demonstrations; every later chapter to evaluate
learners. One seed fixes everything: it is split (``numpy.random.SeedSequence``) into a
seed for the environment's first ``reset`` and a generator for the policy's own
randomness, so the same seed gives the same trajectories for any policy.
"""

from __future__ import annotations

import numpy as np

from ..policies import as_policy
from .trajectory import Demonstrations, Trajectory


def rollout(env, policy, n_episodes: int = 1, max_steps: int | None = None, seed: int | None = None) -> Demonstrations:
    """Run ``policy`` for ``n_episodes`` episodes and record them.

    Parameters
    ----------
    env : gymnasium.Env
        Any environment with ``reset(seed=...) -> (obs, info)`` and
        ``step(a) -> (obs, reward, terminated, truncated, info)``.
    policy : Policy, ndarray or callable
        Anything :func:`ilcourse.policies.as_policy` accepts.
    n_episodes : int
        Number of episodes.
    max_steps : int, optional
        Cut every episode after this many steps (in addition to the environment's own
        time limit); such an episode is marked ``truncated``.
    seed : int, optional
        Seed of the whole run; ``None`` draws fresh entropy.

    Returns
    -------
    Demonstrations
        One :class:`Trajectory` per episode, in order.
    """
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be at least 1, got {n_episodes}")
    if max_steps is not None and max_steps < 1:
        raise ValueError(f"max_steps must be positive or None, got {max_steps}")
    pi = as_policy(policy, n_actions=getattr(env.action_space, "n", None))
    env_seq, policy_seq = np.random.SeedSequence(seed).spawn(2)
    rng = np.random.default_rng(policy_seq)
    first_seed = int(env_seq.generate_state(1)[0])
    episodes = [_episode(env, pi, rng, max_steps, first_seed if i == 0 else None) for i in range(n_episodes)]
    return Demonstrations(episodes)


def rollout_steps(env, policy, n_steps: int, rng: np.random.Generator) -> Demonstrations:
    """Episodes of ``policy`` until exactly ``n_steps`` state-action pairs are recorded (the last one cut short).

    A budget of expert labels spent on demonstrations: chapter 2's round 0 of DAgger and
    chapter 7's learners at a fixed number of expert queries. Each episode is seeded from ``rng``.
    """
    if n_steps < 1:
        raise ValueError(f"n_steps must be at least 1, got {n_steps}")
    episodes, count = [], 0
    while count < n_steps:
        traj = rollout(env, policy, n_episodes=1, max_steps=n_steps - count, seed=int(rng.integers(2**31)))[0]
        episodes.append(traj)
        count += len(traj)
    return Demonstrations(episodes)


def _episode(env, pi, rng: np.random.Generator, max_steps: int | None, seed: int | None) -> Trajectory:
    obs, _ = env.reset(seed=seed)
    observations, actions, rewards = [obs], [], []
    terminated = truncated = False
    while not (terminated or truncated):
        action = pi.act(obs, rng)
        obs, reward, terminated, truncated, _ = env.step(action)
        observations.append(obs)
        actions.append(action)
        rewards.append(reward)
        if max_steps is not None and len(actions) >= max_steps and not terminated:
            truncated = True
    return Trajectory(np.asarray(observations), np.asarray(actions), np.asarray(rewards, dtype=float), bool(terminated), bool(truncated))
