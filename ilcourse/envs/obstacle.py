"""Around the obstacle: a 2-D point robot whose expert is genuinely bimodal (chapter 8).

A point robot starts below a round obstacle and must reach a goal above it. The position
:math:`p_t \\in \\mathbb R^2` is the observation; the action :math:`u_t \\in [-1, 1]^2` is a
velocity command, scaled to at most ``max_speed`` per step:

.. math:: p_{t+1} = p_t + v_{\\max} \\, u_t / \\max(1, \\|u_t\\|).

The episode ends with success when :math:`\\|p_t - g\\| \\le` ``goal_radius``, with a
collision when the robot enters the obstacle (:math:`\\|p_t - c\\| < r`) or leaves the arena,
and is truncated after ``max_episode_steps`` steps. The reward is 1 for reaching the goal and 0
otherwise. Going around on the left and on the right are equally good; the expert of
:mod:`ilcourse.experts.obstacle` picks either with probability 1/2, so a policy that
averages the two drives straight into the obstacle.
"""

from __future__ import annotations

from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from .._validation import as_finite_array, check_instance, check_int, check_real


@dataclass(frozen=True)
class ObstacleSpec:
    """Geometry of the task (shared by the environment, its expert and the figures).

    Raises
    ------
    TypeError, ValueError
        If ``start``, ``goal`` or ``obstacle`` is not a finite point (x, y), ``start_spread``
        is negative, ``goal_radius``, ``radius``, ``max_speed`` or ``arena`` not positive, or
        ``max_episode_steps`` not a positive integer.
    """

    start: tuple[float, float] = (0.0, -1.0)
    start_spread: float = 0.1
    goal: tuple[float, float] = (0.0, 1.0)
    goal_radius: float = 0.1
    obstacle: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.35
    max_speed: float = 0.1
    max_episode_steps: int = 50
    arena: float = 1.5  # |x| and |y| beyond this end the episode as a collision

    def __post_init__(self) -> None:
        for name in ("start", "goal", "obstacle"):
            if as_finite_array(getattr(self, name), name).shape != (2,):
                raise ValueError(f"{name} must be a point (x, y), got {getattr(self, name)!r}")
        check_real(self.start_spread, "start_spread", low=0.0)
        for name in ("goal_radius", "radius", "max_speed", "arena"):
            check_real(getattr(self, name), name, low=0.0, low_open=True)
        check_int(self.max_episode_steps, "max_episode_steps")

    def collides(self, p) -> np.ndarray:
        """Whether positions (..., 2) are inside the obstacle or outside the arena."""
        p = np.asarray(p, dtype=float)
        inside = np.linalg.norm(p - np.asarray(self.obstacle), axis=-1) < self.radius
        return inside | np.any(np.abs(p) > self.arena, axis=-1)

    def reached(self, p) -> np.ndarray:
        """Whether positions (..., 2) are within ``goal_radius`` of the goal."""
        return (
            np.linalg.norm(np.asarray(p, dtype=float) - np.asarray(self.goal), axis=-1)
            <= self.goal_radius
        )

    def move(self, p, u) -> np.ndarray:
        """One step of the dynamics for positions (..., 2) and commands (..., 2)."""
        u = np.asarray(u, dtype=float)
        scale = np.maximum(1.0, np.linalg.norm(u, axis=-1, keepdims=True))
        return np.asarray(p, dtype=float) + self.max_speed * u / scale

    def path(self, start, actions) -> np.ndarray:
        """Positions (H + 1, 2) visited by executing actions (H, 2) open-loop from ``start``.

        Collisions are ignored: this is where the chunk would take the robot.
        """
        u = np.asarray(actions, dtype=float)
        if u.ndim != 2 or u.shape[1] != 2:
            raise ValueError(f"actions must be (H, 2), got shape {u.shape}")
        steps = self.move(np.zeros_like(u), np.clip(u, -1.0, 1.0))
        return np.vstack(
            [
                np.asarray(start, dtype=float)[None],
                np.asarray(start, dtype=float) + np.cumsum(steps, axis=0),
            ]
        )


class ObstacleEnv(gym.Env):
    """Gymnasium environment of the obstacle task; ``info`` reports ``success`` and ``collision``.

    The start is :data:`ObstacleSpec.start` plus a uniform offset of at most
    ``start_spread`` in each coordinate, or ``options={"start": (x, y)}``.
    """

    metadata = {"render_modes": []}

    def __init__(self, spec: ObstacleSpec | None = None) -> None:
        self.task = check_instance(spec, ObstacleSpec, "spec", optional=True) or ObstacleSpec()
        a = self.task.arena
        self.observation_space = gym.spaces.Box(-a, a, shape=(2,), dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, shape=(2,), dtype=np.float32)
        self._p, self._t = np.zeros(2), 0

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if options and "start" in options:
            start = np.asarray(options["start"], dtype=float)
            if start.shape != (2,) or self.task.collides(start):
                raise ValueError(
                    f"options['start'] must be a free position (x, y), got {options['start']!r}"
                )
            self._p = start
        else:
            w = self.task.start_spread
            self._p = np.asarray(self.task.start) + self.np_random.uniform(-w, w, size=2)
        self._t = 0
        return self._p.astype(np.float32), {"success": False, "collision": False}

    def step(self, action):
        u = np.asarray(action, dtype=float).reshape(-1)
        if u.shape != (2,) or not np.all(np.isfinite(u)):
            raise ValueError(f"action must be 2 finite numbers, got {action!r}")
        self._p = self.task.move(self._p, np.clip(u, -1.0, 1.0))
        self._t += 1
        collision, success = bool(self.task.collides(self._p)), bool(self.task.reached(self._p))
        truncated = self._t >= self.task.max_episode_steps and not (collision or success)
        return (
            self._p.astype(np.float32),
            float(success),
            collision or success,
            truncated,
            {"success": success, "collision": collision},
        )
