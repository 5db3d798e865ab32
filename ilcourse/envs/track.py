"""The winding road: a 1-D tracking task, the setting of chapters 1–3's simulations.

A car drives along a road at constant speed; time :math:`t = 0, 1, \\dots, T-1` is the
distance travelled and :math:`x_t \\in [-x_{\\max}, x_{\\max}]` is its lateral position.
The lane centre winds, :math:`y(t) = A \\sin(2\\pi t / P)`. Each step the driver picks a
steering action :math:`u \\in \\{-1, 0, +1\\}` (discrete, actions 0, 1, 2) or
:math:`u \\in [-1, 1]` (continuous), and

.. math::
    x_{t+1} = \\mathrm{clip}(x_t + u\\,\\Delta + \\sigma\\,\\xi_t),
    \\qquad \\xi_t \\sim \\mathcal N(0, 1),

with step :math:`\\Delta` and noise :math:`\\sigma`. The reward of the step is
:math:`r_t = -|x_{t+1} - y(t+1)|`, so the cost of an episode is the summed distance to the
lane centre. The observation is :math:`(t, x_t)`. Episodes are truncated after ``horizon``
steps. The start is :math:`x_0 = y(0) + U(-w, w)` with ``start_spread`` :math:`w`.

:func:`simulate_track` runs many episodes at once, vectorised over episodes, with the
spec's own start, dynamics and reward and the environment's stream of random numbers: for a
deterministic policy it returns the very episodes :func:`~ilcourse.data.rollout` records in
:class:`TrackEnv` with the same seed (a test checks it step for step).
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from .._validation import (
    as_finite_array,
    check_index_array,
    check_instance,
    check_int,
    check_optional_real,
    check_real,
)
from ..data import Demonstrations, Trajectory
from ..policies import as_policy
from ..seeding import Seed, as_int, spawn

STEER = np.array([-1.0, 0.0, 1.0])  # discrete action a -> steering u


@dataclass(frozen=True)
class TrackSpec:
    """Geometry and noise of the road, shared by the environment, the fast simulator, the expert
    and the discretisation: the start, the dynamics and the reward are its methods.

    Raises
    ------
    TypeError, ValueError
        If ``horizon`` is not a positive integer, ``amplitude`` not finite, ``noise``
        negative, or ``period``, ``step`` or ``x_max`` not positive.
    """

    horizon: int = 50
    amplitude: float = 1.0
    period: float = 25.0
    step: float = 0.25
    noise: float = 0.05
    x_max: float = 3.0

    def __post_init__(self) -> None:
        check_int(self.horizon, "horizon")
        check_real(self.amplitude, "amplitude")
        check_real(self.noise, "noise", low=0.0)
        for name in ("period", "step", "x_max"):
            check_real(getattr(self, name), name, low=0.0, low_open=True)

    def centre(self, t) -> np.ndarray:
        """Lane centre :math:`y(t) = A \\sin(2\\pi t / P)`."""
        return self.amplitude * np.sin(2 * np.pi * np.asarray(t, dtype=float) / self.period)

    def start(self, rng: np.random.Generator, spread: float) -> float:
        """A start :math:`x_0 = \\mathrm{clip}(y(0) + U(-w, w))`, one uniform draw from ``rng``."""
        x0 = self.centre(0) + rng.uniform(-spread, spread)
        return float(np.clip(x0, -self.x_max, self.x_max))

    def advance(self, x, u, xi):
        """One step, :math:`x' = \\mathrm{clip}(x + u\\Delta + \\sigma\\xi)` (vectorised)."""
        return np.clip(
            x + np.asarray(u, dtype=float) * self.step + self.noise * xi, -self.x_max, self.x_max
        )

    def reward(self, t, x):
        """The reward of arriving at :math:`x` at time :math:`t`, :math:`-|x - y(t)|`."""
        return -np.abs(x - self.centre(t))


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

    Raises
    ------
    TypeError, ValueError
        If ``spec`` is not a :class:`TrackSpec` or ``start_spread`` is negative or not finite.
    """

    metadata = {"render_modes": []}

    def __init__(
        self, spec: TrackSpec | None = None, start_spread: float = 0.1, continuous: bool = False
    ) -> None:
        self.track = check_instance(spec, TrackSpec, "spec", optional=True) or TrackSpec()
        self.start_spread = check_real(start_spread, "start_spread", low=0.0)
        self.continuous = continuous
        high = np.array([self.track.horizon, self.track.x_max], dtype=np.float32)
        self.observation_space = gym.spaces.Box(
            -high * np.array([0, 1], dtype=np.float32), high, dtype=np.float32
        )
        self.action_space = (
            gym.spaces.Box(-1.0, 1.0, shape=(1,), dtype=np.float32)
            if continuous
            else gym.spaces.Discrete(3)
        )
        self._t, self._x = 0, 0.0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """Start at :math:`x_0 = y(0) + U(-w, w)`, or at ``options={"x": x0}``."""
        super().reset(seed=seed)
        self._t = 0
        if options and "x" in options:
            x0 = check_real(options["x"], "options['x']")
            self._x = float(np.clip(x0, -self.track.x_max, self.track.x_max))
        else:
            self._x = self.track.start(self.np_random, self.start_spread)
        return self._obs(), {}

    def step(self, action):
        self._x = float(
            self.track.advance(self._x, self._steering(action), self.np_random.standard_normal())
        )
        self._t += 1
        reward = float(self.track.reward(self._t, self._x))
        return self._obs(), reward, False, self._t >= self.track.horizon, {}

    def _steering(self, action) -> float:
        if self.continuous:
            u = float(np.asarray(action, dtype=float).reshape(-1)[0])
            if not np.isfinite(u):
                raise ValueError(f"action must be finite, got {action!r}")
            return float(np.clip(u, -1.0, 1.0))
        a = np.asarray(action)
        if a.size != 1 or a.dtype.kind not in "iuf" or float(a.item()) not in (0.0, 1.0, 2.0):
            raise ValueError(f"action must be 0, 1 or 2, got {action!r}")
        return float(STEER[int(a.item())])

    def _obs(self) -> np.ndarray:
        return np.array([self._t, self._x], dtype=np.float32)


def simulate_track(
    spec: TrackSpec,
    policy,
    n_episodes: int,
    start_spread: float = 0.1,
    seed: Seed = None,
    start_x: float | None = None,
) -> Demonstrations:
    """``n_episodes`` episodes of the road at once: :class:`TrackEnv`, vectorised over episodes.

    ``seed`` is split as :func:`~ilcourse.data.rollout` splits it (the environment's stream,
    the policy's generator), and episode :math:`i` draws its start and its :math:`T` noises
    from the environment's stream after episode :math:`i - 1`, as consecutive resets of
    :class:`TrackEnv` do; the policy acts on each step's batch with ``act_batch``. So for a
    deterministic policy the episodes are exactly those of
    ``rollout(TrackEnv(spec, start_spread), policy, n_episodes, seed=seed)``; a stochastic
    policy draws in another order (per step, not per episode), from the same distribution.

    Parameters
    ----------
    spec : TrackSpec
    policy : Policy (or anything :func:`~ilcourse.policies.as_policy` accepts)
        Maps a batch of observations (n, 2) to discrete actions (n,) or steering (n, 1).
    n_episodes : int
    start_spread : float
        Half-width of the uniform start around :math:`y(0)`.
    seed : int or numpy.random.SeedSequence, optional
    start_x : float, optional
        Start every episode at this lateral position instead (``reset(options={"x": ...})``).

    Returns
    -------
    Demonstrations
        One truncated :class:`~ilcourse.data.Trajectory` of ``spec.horizon`` steps per episode.

    Raises
    ------
    TypeError, ValueError
        If ``spec`` is not a :class:`TrackSpec`, ``n_episodes`` not a positive integer,
        ``start_spread`` negative or ``start_x`` (when given) not finite.
    """
    check_instance(spec, TrackSpec, "spec")
    check_int(n_episodes, "n_episodes")
    check_real(start_spread, "start_spread", low=0.0)
    check_optional_real(start_x, "start_x")
    pi = as_policy(policy)
    env_seq, policy_seq = spawn(seed, 2)
    rng, policy_rng = np.random.default_rng(as_int(env_seq)), np.random.default_rng(policy_seq)
    T = spec.horizon
    x = np.zeros((n_episodes, T + 1))
    noise = np.zeros((n_episodes, T))
    for i in range(n_episodes):  # the environment's stream, episode after episode
        if start_x is None:
            x[i, 0] = spec.start(rng, start_spread)
        noise[i] = rng.standard_normal(T)
    if start_x is not None:
        x[:, 0] = np.clip(start_x, -spec.x_max, spec.x_max)
    obs = np.zeros((n_episodes, T + 1, 2), dtype=np.float32)
    obs[:, :, 0] = np.arange(T + 1)
    obs[:, 0, 1] = x[:, 0]
    pi.reset()
    actions, rewards = [], np.zeros((n_episodes, T))
    for t in range(T):
        a = np.asarray(pi.act_batch(obs[:, t], policy_rng))
        actions.append(a)
        x[:, t + 1] = spec.advance(x[:, t], _steering(a), noise[:, t])
        obs[:, t + 1, 1] = x[:, t + 1]
        rewards[:, t] = spec.reward(t + 1, x[:, t + 1])
    actions = np.stack(actions, axis=1)
    return Demonstrations(
        Trajectory(o, a, r, terminated=False, truncated=True, info={})
        for o, a, r in zip(obs, actions, rewards, strict=True)
    )


def _steering(actions: np.ndarray) -> np.ndarray:
    """Steering :math:`u` of a batch of discrete actions (n,) or continuous ones (n, 1); other
    actions (not 0, 1 or 2; NaN or infinite) are a :class:`ValueError`."""
    if actions.ndim == 1:
        return STEER[check_index_array(actions, "the policy's actions", len(STEER))]
    as_finite_array(actions, "the policy's actions")
    return np.clip(actions[:, 0], -1.0, 1.0)
