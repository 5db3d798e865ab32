"""The bimodal expert of the obstacle task (chapter 8): around on the left or on the right.

Each episode the expert picks a side :math:`\\sigma \\in \\{-1, +1\\}`, each with probability
1/2, and keeps it. Below the obstacle's centre it heads at full speed for the waypoint
:math:`w_\\sigma = (\\sigma(r + 0.25), c_y)` beside the obstacle; from there on it
heads for the goal. Both legs pass at least 0.16 from the obstacle's edge, from every start
of the task.
"""

from __future__ import annotations

from functools import partial

import numpy as np

from .._validation import as_finite_array, check_instance, check_int
from ..envs.obstacle import ObstacleEnv, ObstacleSpec
from ..policies import FunctionPolicy
from ..seeding import Seed, generator, spawn

SIDES = (-1, 1)  # left, right


SPEC = ObstacleSpec()


def obstacle_action(obs, side: int, spec: ObstacleSpec = SPEC) -> np.ndarray:
    """The expert's unit velocity command at ``obs`` (a finite position (x, y)), around on
    ``side`` (-1 left, +1 right)."""
    if side not in SIDES:
        raise ValueError(f"side must be -1 (left) or +1 (right), got {side!r}")
    p = as_finite_array(obs, "obs", ndim=1)
    if p.shape != (2,):
        raise ValueError(f"obs must be a position (x, y), got shape {p.shape}")
    cx, cy = spec.obstacle
    target = (
        np.array([cx + side * (spec.radius + 0.25), cy])
        if p[1] < cy
        else np.asarray(spec.goal, dtype=float)
    )
    d = target - p
    return (d / max(np.linalg.norm(d), 1e-9)).astype(np.float32)


def obstacle_demonstrations(n_episodes: int, seed: Seed = 0, spec: ObstacleSpec | None = None):
    """``n_episodes`` expert episodes, each on a side drawn with probability 1/2.

    ``seed`` is split into the draw of the sides and one rollout seed per episode. Returns
    (Demonstrations, sides). ``n_episodes`` must be a positive integer and ``spec`` an
    :class:`~ilcourse.envs.obstacle.ObstacleSpec` (or None).
    """
    from ..data import Demonstrations, rollout

    check_int(n_episodes, "n_episodes")
    spec = check_instance(spec, ObstacleSpec, "spec", optional=True) or ObstacleSpec()
    side_seed, episodes_seed = spawn(seed, 2)
    sides = generator(side_seed).choice(SIDES, size=n_episodes)
    env = ObstacleEnv(spec)
    experts = [FunctionPolicy(partial(obstacle_action, side=int(s), spec=spec)) for s in sides]
    episodes = [
        rollout(env, expert, seed=child)[0]
        for expert, child in zip(experts, spawn(episodes_seed, n_episodes), strict=True)
    ]
    return Demonstrations(episodes), sides
