"""Named gridworlds used by the chapters.

``DOCK_LAYOUT`` (chapter 0): a robot starts at ``S`` and must reach its charging dock
``G``. A paved path ``=`` runs along the edge of a field of mud ``~``. The task's real
cost, which the expert plans with, is one unit per step and twenty per step in mud
(mud damages the robot); reaching the dock ends the episode.
"""

from __future__ import annotations

from .gridworld import GridWorld

DOCK_LAYOUT = """
S=========
~~~~~~~~~=
~~~~~~~~~=
~~~~~~~~~=
G=========
"""

DOCK_TRUE_REWARD = {"S": -1.0, "=": -1.0, "~": -20.0, "G": 0.0}


def dock_world(rewards: dict[str, float] | None = None, slip: float = 0.1, gamma: float = 0.95) -> GridWorld:
    """Chapter 0's dock world, with the task's true reward unless ``rewards`` replaces it."""
    return GridWorld.from_ascii(DOCK_LAYOUT, DOCK_TRUE_REWARD if rewards is None else rewards, slip=slip, gamma=gamma)
