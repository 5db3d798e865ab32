"""The winding road: a 1-D tracking task, the setting of chapters 1–3's simulations.

A car drives along a road at constant speed; time :math:`t = 0, 1, \\dots, T-1` is the
distance travelled and :math:`x_t \\in [-x_{\\max}, x_{\\max}]` is its lateral position.
The lane centre winds, :math:`y(t) = A \\sin(2\\pi t / P)`. Each step the driver picks a
steering action :math:`u \\in \\{-1, 0, +1\\}` (discrete, actions 0, 1, 2) or
:math:`u \\in [-1, 1]` (continuous), and

.. math::
    x_{t+1} = \\mathrm{clip}(x_t + u\\,\\Delta + \\sigma\\,\\xi_t), \\qquad \\xi_t \\sim \\mathcal N(0, 1),

with step :math:`\\Delta` and noise :math:`\\sigma`. The reward of the step is
:math:`r_t = -|x_{t+1} - y(t+1)|`, so the cost of an episode is the summed distance to the
lane centre. The observation is :math:`(t, x_t)`. Episodes are truncated after ``horizon``
steps. The start is :math:`x_0 = y(0) + U(-w, w)` with ``start_spread`` :math:`w`.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

STEER = np.array([-1.0, 0.0, 1.0])  # discrete action a -> steering u


@dataclass(frozen=True)
class TrackSpec:
    """Geometry and noise of the road (shared by the environment, its expert and its discretisation)."""

    horizon: int = 50
    amplitude: float = 1.0
    period: float = 25.0
    step: float = 0.25
    noise: float = 0.05
    x_max: float = 3.0

    def centre(self, t) -> np.ndarray:
        """Lane centre :math:`y(t) = A \\sin(2\\pi t / P)`."""
        return self.amplitude * np.sin(2 * np.pi * np.asarray(t, dtype=float) / self.period)

    def advance(self, x, u, xi):
        """One step of the dynamics, :math:`x' = \\mathrm{clip}(x + u\\Delta + \\sigma\\xi)` (vectorised)."""
        return np.clip(x + np.asarray(u, dtype=float) * self.step + self.noise * xi, -self.x_max, self.x_max)


class TrackEnv(gym.Env):
    """Gymnasium environment of the winding road.

    Parameters
    ----------
    spec : TrackSpec, optional
        Road geometry; its ``horizon`` is the time limit.
    start_spread : float
        Half-width :math:`w` of the uniform start around the lane centre.
    continuous : bool
        Continuous steering in [-1, 1] (``Box``) instead of three discrete actions.
    """

    metadata = {"render_modes": []}

    def __init__(self, spec: TrackSpec | None = None, start_spread: float = 0.1, continuous: bool = False) -> None:
        self.track = spec or TrackSpec()
        if start_spread < 0:
            raise ValueError(f"start_spread must be non-negative, got {start_spread}")
        self.start_spread = float(start_spread)
        self.continuous = continuous
        high = np.array([self.track.horizon, self.track.x_max], dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high * np.array([0, 1], dtype=np.float32), high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32) if continuous else gym.spaces.Discrete(3)
        self._t, self._x = 0, 0.0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start at :math:`x_0 = y(0) + U(-w, w)`, or at ``options={"x": x0}``."""
        super().reset(seed=seed)
        self._t = 0
        if options and "x" in options:
            self._x = float(np.clip(options["x"], -self.track.x_max, self.track.x_max))
        else:
            self._x = float(self.track.centre(0) + self.np_random.uniform(-self.start_spread, self.start_spread))
        return self._obs(), {}

    def step(self, action):
        self._x = float(self.track.advance(self._x, self._steering(action), self.np_random.standard_normal()))
        self._t += 1
        reward = -abs(self._x - float(self.track.centre(self._t)))
        return self._obs(), reward, False, self._t >= self.track.horizon, {}

    def _steering(self, action) -> float:
        if self.continuous:
            u = float(np.asarray(action, dtype=float).reshape(-1)[0])
            if not np.isfinite(u):
                raise ValueError(f"action must be finite, got {action!r}")
            return float(np.clip(u, -1.0, 1.0))
        if not self.action_space.contains(int(action)):
            raise ValueError(f"action must be 0, 1 or 2, got {action!r}")
        return float(STEER[int(action)])

    def _obs(self) -> np.ndarray:
        return np.array([self._t, self._x], dtype=np.float32)


def road_coverage(spec: TrackSpec, discretizer, visits: np.ndarray, band: float = 1.0) -> float:
    """Share of the road's (t, x) cells within ``band`` of the lane centre that have at least one visit (Simulations 1 and 2)."""
    centres = discretizer.centres()
    on_road = np.abs(centres[:, 1] - spec.centre(centres[:, 0] - 0.5)) <= band
    return float((np.asarray(visits).ravel() > 0)[on_road].mean())


@dataclass(frozen=True)
class TrackEpisodes:
    """A batch of road episodes simulated in parallel: observations (n, T + 1, 2), actions (n, T), rewards (n, T)."""

    observations: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray

    @property
    def costs(self) -> np.ndarray:
        """Cost of each episode, :math:`\\sum_t |x_{t+1} - y(t+1)|`."""
        return -self.rewards.sum(axis=1)

    def to_demonstrations(self):
        """The episodes as a :class:`~ilcourse.data.Demonstrations` dataset (for the learners)."""
        from ..data import Demonstrations, Trajectory

        return Demonstrations(Trajectory(o, a, r, truncated=True) for o, a, r in zip(self.observations, self.actions, self.rewards, strict=True))


def simulate_track(spec: TrackSpec, policy, n_episodes: int, start_spread: float = 0.1, seed=None,
                   start_x: float | None = None) -> TrackEpisodes:
    """Run ``n_episodes`` of the road at once (the same dynamics as :class:`TrackEnv`, vectorised over episodes).

    Parameters
    ----------
    policy : object with ``act_batch(obs, rng)``
        Maps a batch of observations (n, 2) to discrete actions (n,) or steering (n, 1).
    start_spread : float
        Half-width of the uniform start around :math:`y(0)`.
    start_x : float, optional
        Start every episode at this lateral position instead.
    seed : int or sequence of int, optional
        Seeds the starts, the noise and the policy's own sampling (anything
        ``numpy.random.SeedSequence`` takes).
    """
    if n_episodes < 1:
        raise ValueError(f"n_episodes must be at least 1, got {n_episodes}")
    env_seq, policy_seq = np.random.SeedSequence(seed).spawn(2)
    rng, policy_rng = np.random.default_rng(env_seq), np.random.default_rng(policy_seq)
    T = spec.horizon
    obs = np.zeros((n_episodes, T + 1, 2))
    obs[:, :, 0] = np.arange(T + 1)
    x0 = np.full(n_episodes, float(start_x)) if start_x is not None else spec.centre(0) + rng.uniform(-start_spread, start_spread, n_episodes)
    obs[:, 0, 1] = np.clip(x0, -spec.x_max, spec.x_max)
    actions, rewards = None, np.zeros((n_episodes, T))
    for t in range(T):
        a = np.asarray(policy.act_batch(obs[:, t].astype(np.float32), policy_rng))
        if actions is None:
            actions = np.zeros((n_episodes, T) + a.shape[1:], dtype=a.dtype)
        actions[:, t] = a
        u = STEER[a] if a.ndim == 1 else np.clip(a[:, 0], -1, 1)
        obs[:, t + 1, 1] = spec.advance(obs[:, t, 1], u, rng.standard_normal(n_episodes))
        rewards[:, t] = -np.abs(obs[:, t + 1, 1] - spec.centre(t + 1))
    return TrackEpisodes(obs.astype(np.float32), actions, rewards)
