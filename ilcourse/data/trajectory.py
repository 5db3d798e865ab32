"""Trajectories and demonstration datasets: the data that flows from experts to learners.

Chapter 0 defines a demonstration dataset :math:`\\mathcal D = \\{(s^{(i)}, a^{(i)})\\}`;
every learner of the course consumes one. A :class:`Trajectory` holds one episode

.. math::
    s_0, a_0, r_0, s_1, a_1, r_1, \\dots, s_{T-1}, a_{T-1}, r_{T-1}, s_T,

so it has ``T + 1`` observations and ``T`` actions and rewards; iterating over it gives the
steps :math:`(s_t, a_t, r_t)`. A :class:`Demonstrations` is a list of trajectories that also
exposes the flattened pairs :math:`\\mathcal D` and their successors :math:`s_{t+1}` (what
adversarial IRL needs). :func:`as_demonstrations` converts the other shapes a dataset is often
written in (pairs, lists of pairs per trajectory) at a learner's boundary.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass, field

import numpy as np

from .._validation import check_real


@dataclass(frozen=True)
class Trajectory:
    """One episode.

    Attributes
    ----------
    observations : ndarray, shape (T + 1, ...)
        :math:`s_0, \\dots, s_T`; the last one is where the episode ended. A trajectory
        built from (state, action) pairs alone has only the ``T`` states acted in; its
        :attr:`next_states` are then unknown for the last step.
    actions : ndarray, shape (T, ...)
        :math:`a_0, \\dots, a_{T-1}`.
    rewards : ndarray, shape (T,), or None
        :math:`r_0, \\dots, r_{T-1}`, the reward of each step (``None``: not recorded).
    terminated : bool
        The episode reached a terminal state (as opposed to being cut off).
    truncated : bool
        The episode was cut off by a time limit.
    info : dict
        The environment's ``info`` of the last step (e.g. ``success`` of a reaching task).
    """

    observations: np.ndarray
    actions: np.ndarray
    rewards: np.ndarray | None
    terminated: bool = False
    truncated: bool = False
    info: dict = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        n = len(self.actions)
        if len(self.observations) not in (n, n + 1):
            raise ValueError(
                f"a trajectory with {n} actions needs {n + 1} observations, "
                f"got {len(self.observations)}"
            )
        if self.rewards is not None and len(self.rewards) != n:
            raise ValueError(
                f"a trajectory with {n} actions needs {n} rewards, got {len(self.rewards)}"
            )

    @classmethod
    def from_pairs(cls, pairs) -> Trajectory:
        """A trajectory from a sequence of (state, action) pairs: no final state, no rewards."""
        pairs = list(pairs)
        if not pairs or not all(map(_is_pair, pairs)):
            raise ValueError(
                "a trajectory of pairs must be a non-empty sequence of (state, action) pairs"
            )
        states, actions = zip(*pairs, strict=True)
        return cls(np.asarray(states), np.asarray(actions), None)

    def __len__(self) -> int:
        return len(self.actions)

    def __iter__(self) -> Iterator[tuple]:
        """The steps :math:`(s_t, a_t, r_t)`, t = 0..T-1 (``r_t`` is None without rewards)."""
        rewards = self.rewards if self.rewards is not None else [None] * len(self)
        return iter(zip(self.states, self.actions, rewards, strict=True))

    @property
    def states(self) -> np.ndarray:
        """The observations at which an action was taken, :math:`s_0, \\dots, s_{T-1}`."""
        return self.observations[: len(self)]

    @property
    def next_states(self) -> np.ndarray:
        """The observation after each action, :math:`s_1, \\dots, s_T`."""
        if len(self.observations) == len(self):
            raise ValueError(
                "this trajectory was built from (state, action) pairs: "
                "its last next state is unknown"
            )
        return self.observations[1:]

    def discounted_return(self, gamma: float = 1.0) -> float:
        """:math:`\\sum_{t=0}^{T-1} \\gamma^t r_t`."""
        if self.rewards is None:
            raise ValueError(
                "this trajectory has no rewards (it was built from (state, action) pairs)"
            )
        gamma = check_real(gamma, "gamma", low=0.0, high=1.0)
        return float(np.sum(self.rewards * gamma ** np.arange(len(self))))


class Demonstrations(Sequence[Trajectory]):
    """A list of trajectories, viewed also as the dataset of pairs :math:`\\mathcal D = \\{(s,
    a)\\}`.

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
    def next_states(self) -> np.ndarray:
        """The successor :math:`s_{t+1}` of every pair, aligned with :attr:`states`."""
        return _concat([t.next_states for t in self.trajectories])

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


def as_demonstrations(data, name: str = "demos") -> Demonstrations:
    """``data`` as a :class:`Demonstrations` dataset: the one conversion at a learner's boundary.

    Accepts a :class:`Demonstrations`, one :class:`Trajectory`, a tuple ``(states, actions)``
    of two equal-length arrays (states may be vectors), a sequence of (state, action) pairs
    (one trajectory), or a sequence of trajectories, each a :class:`Trajectory` or a sequence
    of (state, action) pairs (the shape of a demonstration in Kochenderfer et al., ch. 18).
    """
    if isinstance(data, Demonstrations):
        return data
    if isinstance(data, Trajectory):
        return Demonstrations([data])
    pair = isinstance(data, tuple) and len(data) == 2
    vectors = pair and all(np.ndim(x) == 1 for x in data)
    if vectors or (pair and all(isinstance(x, np.ndarray) for x in data)):
        states, actions = np.asarray(data[0]), np.asarray(data[1])
        if len(states) != len(actions):
            raise ValueError(
                f"{name}: states and actions must have the same length, "
                f"got {len(states)} and {len(actions)}"
            )
        if len(states) == 0:
            raise ValueError(f"{name} is empty: a learner needs at least one (state, action) pair")
        return Demonstrations([Trajectory(states, actions, None)])
    items = list(data) if isinstance(data, Iterable) else None
    if not items:
        raise ValueError(
            f"{name} is empty or not a dataset: give Demonstrations, (states, actions), "
            "or (state, action) pairs"
        )
    if all(isinstance(t, Trajectory) for t in items):
        return Demonstrations(items)
    if all(map(_is_pair, items)):
        return Demonstrations([Trajectory.from_pairs(items)])
    try:
        return Demonstrations(
            t if isinstance(t, Trajectory) else Trajectory.from_pairs(t) for t in items
        )
    except (TypeError, ValueError) as err:
        raise ValueError(
            f"{name} must be Demonstrations, (states, actions), (state, action) pairs "
            f"or trajectories of pairs: {err}"
        ) from None


def _is_pair(p) -> bool:
    """Whether ``p`` is one (state, action) pair of two scalars."""
    try:
        return len(p) == 2 and np.ndim(p[0]) == 0 and np.ndim(p[1]) == 0
    except (TypeError, ValueError):  # not a sequence, or a ragged one
        return False


def _concat(parts: list[np.ndarray]) -> np.ndarray:
    return np.concatenate(parts) if parts else np.empty(0, dtype=np.int64)
