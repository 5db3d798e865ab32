"""Seeded rollouts of any policy in any Gymnasium-API environment: the course's one rollout path.

Chapter 0 uses them to record expert demonstrations; every later chapter to evaluate
learners and, in DAgger and SMILe, to collect the states a learner visits. One seed fixes
everything: it is split (:func:`ilcourse.seeding.spawn`) into a seed for the environment's
first ``reset`` and a generator for the policy's own randomness, so the same seed gives the
same trajectories for any policy. Later episodes continue the environment's own random
stream. Every episode starts with the policy's ``reset()``.
"""

from __future__ import annotations

import numbers

import numpy as np

from .._validation import check_index_array, check_int, check_optional_int
from ..policies import Policy, as_policy
from ..seeding import Seed, as_int, spawn
from .trajectory import Demonstrations, Trajectory

UNLIMITED_STEPS = 100_000
"""Steps after which an episode without ``max_steps`` is stopped as an error (no time limit)."""


def rollout(
    env, policy, n_episodes: int = 1, max_steps: int | None = None, seed: Seed = None
) -> Demonstrations:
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
        time limit); such an episode is marked ``truncated``. Without it, an episode that
        has not ended after ``UNLIMITED_STEPS`` steps is an error (the environment has no
        time limit), not a hang.
    seed : int or numpy.random.SeedSequence, optional
        Seed of the whole run; ``None`` draws fresh entropy.

    Returns
    -------
    Demonstrations
        One :class:`Trajectory` per episode, in order.

    Raises
    ------
    TypeError, ValueError
        On a count that is not a positive integer, a bad seed or policy, or an action
        outside a discrete action space (naming the step).
    """
    n_episodes = check_int(n_episodes, "n_episodes")
    max_steps = check_optional_int(max_steps, "max_steps")
    pi, env_seed, rng = _start(env, policy, seed)
    episodes = [
        _episode(env, pi, rng, max_steps, env_seed if i == 0 else None) for i in range(n_episodes)
    ]
    return Demonstrations(episodes)


def rollout_steps(env, policy, n_steps: int, seed: Seed = None) -> Demonstrations:
    """Episodes of ``policy`` until exactly ``n_steps`` state-action pairs are recorded.

    A budget of expert labels spent on demonstrations, or of states a learner visits in a
    round of DAgger or SMILe (chapters 2, 3 and 7). The last episode is cut short when the
    budget ends inside it: it is then marked ``truncated`` and its ``info`` has
    ``"max_steps_reached": True``.
    """
    n_steps = check_int(n_steps, "n_steps")
    pi, env_seed, rng = _start(env, policy, seed)
    episodes, count = [], 0
    while count < n_steps:
        traj = _episode(env, pi, rng, n_steps - count, env_seed if not episodes else None)
        episodes.append(traj)
        count += len(traj)
    return Demonstrations(episodes)


def finished(demos: Demonstrations) -> Demonstrations:
    """The episodes that ended by themselves (terminated, or at the environment's time limit), not
    by a budget."""
    return Demonstrations(t for t in demos if not t.info.get("max_steps_reached", False))


def _checked_action(space, action, t: int):
    """``action``, after checking it lies in a discrete action space ``{0, ..., n-1}``."""
    n = getattr(space, "n", None)
    if n is None or isinstance(action, numbers.Integral) and 0 <= action < n:
        return action
    try:
        check_index_array(action, "action", int(n))
    except ValueError as err:
        raise ValueError(f"the policy's action at step {t} is invalid: {err}") from None
    return action


def _start(env, policy, seed: Seed) -> tuple[Policy, int, np.random.Generator]:
    pi = as_policy(policy, n_actions=getattr(env.action_space, "n", None))
    env_seq, policy_seq = spawn(seed, 2)
    return pi, as_int(env_seq), np.random.default_rng(policy_seq)


def _episode(
    env, pi: Policy, rng: np.random.Generator, max_steps: int | None, seed: int | None
) -> Trajectory:
    obs, info = env.reset(seed=seed)
    pi.reset()
    observations, actions, rewards = [obs], [], []
    terminated = truncated = False
    while not (terminated or truncated):
        action = _checked_action(env.action_space, pi.act(obs, rng), len(actions))
        if max_steps is None and len(actions) >= UNLIMITED_STEPS:
            raise ValueError(
                f"the episode has not ended after {UNLIMITED_STEPS} steps: the environment "
                "has no time limit; pass max_steps (or wrap it in gymnasium's TimeLimit)"
            )
        obs, reward, terminated, truncated, info = env.step(action)
        observations.append(obs)
        actions.append(action)
        rewards.append(reward)
        if max_steps is not None and len(actions) >= max_steps and not (terminated or truncated):
            truncated, info = True, {**info, "max_steps_reached": True}
    return Trajectory(
        np.asarray(observations),
        np.asarray(actions),
        np.asarray(rewards, dtype=float),
        bool(terminated),
        bool(truncated),
        dict(info),
    )
