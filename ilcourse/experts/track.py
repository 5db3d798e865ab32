"""The expert driver of the winding road (chapters 1–3).

It steers towards the next lane centre: the discrete expert picks the action whose
move lands closest to :math:`y(t+1)`,
:math:`\\pi^*(t, x) = \\arg\\min_a |x + u_a \\Delta - y(t+1)|`; the continuous one steers
by :math:`u = \\mathrm{clip}((y(t+1) - x)/\\Delta, -1, 1)`.
"""

from __future__ import annotations

import numpy as np

from .._validation import check_instance
from ..envs.track import STEER, TrackSpec
from ..policies import Policy


class TrackExpert(Policy):
    """The lane-keeping expert of a :class:`~ilcourse.envs.track.TrackSpec` (deterministic;
    another ``spec`` is a :class:`TypeError`)."""

    def __init__(self, spec: TrackSpec | None = None, continuous: bool = False) -> None:
        self.track = check_instance(spec, TrackSpec, "spec", optional=True) or TrackSpec()
        self.continuous = continuous

    def __call__(self, obs) -> int | np.ndarray:
        """The expert's action for observation ``(t, x)``; also accepts a batch of shape (n, 2)."""
        obs = np.asarray(obs, dtype=float)
        t, x = obs[..., 0], obs[..., 1]
        target = self.track.centre(t + 1)
        if self.continuous:
            return np.clip((target - x) / self.track.step, -1.0, 1.0)[..., None].astype(np.float32)
        miss = np.abs(x[..., None] + STEER * self.track.step - target[..., None])
        actions = miss.argmin(axis=-1)
        return int(actions) if actions.ndim == 0 else actions

    def act(self, obs, rng: np.random.Generator | None = None):
        return self(obs)

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """Actions for a batch of observations (n, 2)."""
        return np.asarray(self(np.asarray(obs).reshape(-1, 2)))
