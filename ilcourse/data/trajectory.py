"""Trajectories and demonstration datasets: the data that flows from experts to learners.

Chapter 0 defines a demonstration dataset :math:`\\mathcal D = \\{(s^{(i)}, a^{(i)})\\}`;
every learner of the course consumes one. A :class:`Trajectory` holds one episode

.. math::
    s_0, a_0, r_0, s_1, a_1, r_1, \\dots, s_{T-1}, a_{T-1}, r_{T-1}, s_T,

so it has ``T + 1`` observations and ``T`` actions and rewards. A :class:`Demonstrations`
is a list of trajectories that also exposes the flattened pairs :math:`\\mathcal D`.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Trajectory:
    """One episode.

    Attributes
    ----------
    observations : ndarray, shape (T + 1, ...)
        :math:`s_0, \\dots, s_T`; the last one is where the episode ended.
    actions : ndarray, shape (T, ...)
        :math:`a_0, \\dots, a_{T-1}`.
    rewards : ndarray, shape (T,)
        :math:`r_0, \\dots, r_{T-1}`, the reward of each step.
    terminated : bool
        The episode reached a terminal state (as opposed to being cut off).
    truncated : bool
        The episode was cut off by a time limit.
    """

    observations: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray
    terminated: bool = False
    truncated: bool = False

    def __post_init__(self) -> None:
        n = len(self.actions)
        if len(self.observations) != n + 1:
            raise ValueError(f"a trajectory with {n} actions needs {n + 1} observations, got {len(self.observations)}")
        if len(self.rewards) != n:
            raise ValueError(f"a trajectory with {n} actions needs {n} rewards, got {len(self.rewards)}")

    def __len__(self) -> int:
        return len(self.actions)

    @property
    def states(self) -> np.ndarray:
        """The observations at which an action was taken, :math:`s_0, \\dots, s_{T-1}`."""
        return self.observations[:-1]

    def discounted_return(self, gamma: float = 1.0) -> float:
        """:math:`\\sum_{t=0}^{T-1} \\gamma^t r_t`."""
        return float(np.sum(self.rewards * gamma ** np.arange(len(self))))


class Demonstrations(Sequence[Trajectory]):
    """A list of trajectories, viewed also as the dataset of pairs :math:`\\mathcal D = \\{(s, a)\\}`.

    Parameters
    ----------
    trajectories : iterable of Trajectory
    """

    def __init__(self, trajectories: Iterable[Trajectory]) -> None:
        self.trajectories = list(trajectories)
        if not all(isinstance(t, Trajectory) for t in self.trajectories):
            raise TypeError("Demonstrations takes Trajectory objects")

    def __len__(self) -> int:
        return len(self.trajectories)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return Demonstrations(self.trajectories[i])
        return self.trajectories[i]

    def __iter__(self) -> Iterator[Trajectory]:
        return iter(self.trajectories)

    def __add__(self, other: Demonstrations) -> Demonstrations:
        return Demonstrations(self.trajectories + list(other))

    def __repr__(self) -> str:
        return f"Demonstrations({len(self)} trajectories, {self.n_pairs} pairs)"

    @property
    def n_pairs(self) -> int:
        """Number of (s, a) pairs, :math:`|\\mathcal D|`."""
        return sum(len(t) for t in self.trajectories)

    @property
    def states(self) -> np.ndarray:
        """All :math:`s^{(i)}` of :math:`\\mathcal D`, trajectory after trajectory."""
        return _concat([t.states for t in self.trajectories])

    @property
    def actions(self) -> np.ndarray:
        """All :math:`a^{(i)}` of :math:`\\mathcal D`, aligned with :attr:`states`."""
        return _concat([t.actions for t in self.trajectories])

    @property
    def time_steps(self) -> np.ndarray:
        """The time index :math:`t` of every pair, aligned with :attr:`states`."""
        return _concat([np.arange(len(t)) for t in self.trajectories])

    @property
    def episode_ids(self) -> np.ndarray:
        """The trajectory each pair comes from, aligned with :attr:`states`."""
        return _concat([np.full(len(t), i) for i, t in enumerate(self.trajectories)])

    def returns(self, gamma: float = 1.0) -> np.ndarray:
        """Discounted return of every trajectory."""
        return np.array([t.discounted_return(gamma) for t in self.trajectories])


def _concat(parts: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(parts) if parts else np.empty(0, dtype=np.int64)
