"""Gymnasium wrappers used by the chapters: discretised observations and wide starts."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from .._validation import as_finite_array
from .discretize import Discretizer


class DiscretizedObservation(gym.ObservationWrapper):
    """Replace the observation by the index of its :class:`Discretizer` cell (``Discrete(n)``).

    A tabular policy :math:`\\pi(a \\mid s)` over the cells then runs in the continuous
    environment unchanged.
    """

    def __init__(self, env: gym.Env, discretizer: Discretizer) -> None:
        super().__init__(env)
        self.discretizer = discretizer
        self.observation_space = gym.spaces.Discrete(discretizer.n_states)

    def observation(self, observation) -> int:
        return self.discretizer(observation)


class UniformStart(gym.Wrapper):
    """Start each episode from a state drawn uniformly from a box.

    For classic-control environments with ``unwrapped.state``.

    Chapter 1 uses it to start MountainCar anywhere in (position, velocity), far from the
    expert's own start distribution.
    """

    def __init__(self, env: gym.Env, low, high) -> None:
        super().__init__(env)
        self.low, self.high = as_finite_array(low, "low"), as_finite_array(high, "high")
        if self.low.shape != self.high.shape or np.any(self.high < self.low):
            raise ValueError(f"high must match low's shape and be >= low, got {low!r}, {high!r}")

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        _, info = self.env.reset(seed=seed, options=options)
        state = self.env.unwrapped.np_random.uniform(self.low, self.high)
        self.env.unwrapped.state = state
        return np.asarray(state, dtype=np.float32), info
