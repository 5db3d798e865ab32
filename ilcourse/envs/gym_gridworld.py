"""The Gymnasium face of :class:`~ilcourse.envs.gridworld.GridWorld`.

Observations are integer states ``s = row * n_cols + col`` (``Discrete(S)``); actions
are ``Discrete(4)`` (up, right, down, left). Sampling uses the same sparse transition
rows as the tabular model, so what a learner sees in rollouts is exactly the MDP that
value iteration solves.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from .._validation import check_index_array, check_instance, check_optional_int
from .gridworld import GridWorld


class GridWorldEnv(gym.Env):
    """Gymnasium environment of a gridworld.

    Parameters
    ----------
    world : GridWorld
        The world to simulate.
    max_episode_steps : int, optional
        Episodes are *truncated* after this many steps (``None``: never). Entering a
        terminal cell *terminates* the episode.

    Examples
    --------
    >>> from ilcourse.envs.worlds import dock_world
    >>> env = GridWorldEnv(dock_world(), max_episode_steps=100)
    >>> env.reset(seed=0)[0] in range(env.observation_space.n)
    True
    """

    metadata = {"render_modes": ["ansi"]}

    def __init__(self, world: GridWorld, max_episode_steps: int | None = 100) -> None:
        self.world = check_instance(world, GridWorld, "world")
        self.max_episode_steps = check_optional_int(max_episode_steps, "max_episode_steps")
        self.observation_space = gym.spaces.Discrete(world.mdp.n_states)
        self.action_space = gym.spaces.Discrete(world.mdp.n_actions)
        self._state: int | None = None
        self._t = 0

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[int, dict]:
        """Start an episode from :math:`s_0 \\sim p_0` (or ``options={"state": s}``)."""
        super().reset(seed=seed)
        if options and "state" in options:
            self._state = int(
                check_index_array(options["state"], "options['state']", self.world.mdp.n_states)
            )
        else:
            self._state = int(self.np_random.choice(self.world.mdp.n_states, p=self.world.mdp.p0))
        self._t = 0
        return self._state, {}

    def step(self, action) -> tuple[int, float, bool, bool, dict]:
        """Move, pay the realised reward, and report
        ``(obs, reward, terminated, truncated, info)``."""
        if self._state is None:
            raise RuntimeError("call reset() before step()")
        action = int(check_index_array(action, "action", self.action_space.n))
        next_states, probs = self.world.mdp.next_state_distribution(self._state, action)
        s_next = int(
            next_states[
                np.searchsorted(np.cumsum(probs), self.np_random.random(), side="right").clip(
                    max=len(probs) - 1
                )
            ]
        )
        reward = self.world.step_reward(self._state, s_next)
        self._state, self._t = s_next, self._t + 1
        terminated = bool(self.world.terminals.ravel()[s_next])
        truncated = (
            self.max_episode_steps is not None
            and self._t >= self.max_episode_steps
            and not terminated
        )
        return s_next, reward, terminated, truncated, {}

    def render(self) -> str:
        """Text picture of the world with the robot as ``@``."""
        chars = [list(line) for line in (self.world.layout or "").splitlines()] or [
            ["."] * self.world.shape[1] for _ in range(self.world.shape[0])
        ]
        if self._state is not None:
            r, c = self.world.cell(self._state)
            chars[r][c] = "@"
        return "\n".join("".join(row) for row in chars)
