"""Gymnasium's ``MountainCar-v0`` as chapters 1 and 2 use it: the expert's start and a wide one."""

from __future__ import annotations

from .._validation import check_choice, check_optional_int

WIDE_START = (
    [-1.2, -0.07],
    [0.5, 0.07],
)  # (position, velocity) low and high: the whole box (the flag is at 0.5)


def mountain_car_env(start: str = "expert", max_episode_steps: int | None = None):
    """``MountainCar-v0`` from its own start (``"expert"``) or anywhere in the box (``"wide"``).

    ``max_episode_steps`` replaces Gymnasium's 200-step limit when given (a positive integer).
    """
    import gymnasium as gym

    from ..envs.wrappers import UniformStart

    check_choice(start, "start", ("expert", "wide"))
    check_optional_int(max_episode_steps, "max_episode_steps")
    kwargs = {} if max_episode_steps is None else {"max_episode_steps": max_episode_steps}
    env = gym.make("MountainCar-v0", **kwargs)
    return UniformStart(env, *WIDE_START) if start == "wide" else env
