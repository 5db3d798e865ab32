"""Policies: what every learner of the course returns and every rollout runs.

A policy is anything with ``act(obs, rng) -> action``. The randomness of a stochastic
policy comes from the generator the caller passes in, so a rollout with a seed is
reproducible whatever the policy. Three kinds are used throughout:

* a tabular policy :math:`\\pi(a \\mid s)`, a row-stochastic ``(S, A)`` matrix
  (chapter 0's experts, chapter 1's cloned policies, chapters 4–5's soft policies);
* a deterministic table, an ``(S,)`` array of actions, turned into one-hot rows;
* any function ``obs -> action`` (hand-written experts, neural networks).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ._validation import as_finite_array, check_distribution_rows, check_index_array


@runtime_checkable
class Policy(Protocol):
    """The interface every policy of the course implements."""

    def act(self, obs: Any, rng: np.random.Generator) -> Any:
        """Return an action for observation ``obs``, drawing any randomness from ``rng``."""
        ...


def uniform_policy(n_states: int, n_actions: int) -> np.ndarray:
    """The uniformly random policy as an (S, A) matrix, :math:`\\pi(a \\mid s) = 1/|\\mathcal A|`: the floor of normalised returns."""
    if n_states < 1 or n_actions < 1:
        raise ValueError(f"n_states and n_actions must be positive, got {n_states} and {n_actions}")
    return np.full((n_states, n_actions), 1.0 / n_actions)


def as_policy_matrix(policy, n_states: int, n_actions: int) -> np.ndarray:
    """Return ``policy`` as a validated row-stochastic (S, A) matrix.

    Parameters
    ----------
    policy : array-like
        Either deterministic actions of shape (S,) or probabilities of shape (S, A).
    n_states, n_actions : int
        The expected S and A.

    Raises
    ------
    ValueError
        On a wrong shape, an action out of range, or a row that does not sum to 1.
    """
    arr = np.asarray(policy)
    if arr.ndim == 1:
        if arr.shape != (n_states,):
            raise ValueError(f"policy of actions must have shape ({n_states},), got {arr.shape}")
        actions = check_index_array(arr, "policy", n_actions)
        out = np.zeros((n_states, n_actions))
        out[np.arange(n_states), actions] = 1.0
        return out
    pi = as_finite_array(arr, "policy", ndim=2)
    if pi.shape != (n_states, n_actions):
        raise ValueError(f"policy matrix must have shape ({n_states}, {n_actions}), got {pi.shape}")
    check_distribution_rows(pi, "policy")
    return pi


class TabularPolicy:
    """A policy :math:`\\pi(a \\mid s)` over integer states, stored as an (S, A) matrix.

    Parameters
    ----------
    probs : array-like
        Row-stochastic matrix (S, A), or deterministic actions (S,) together with ``n_actions``.
    n_actions : int, optional
        Needed only when ``probs`` holds actions.
    """

    def __init__(self, probs, n_actions: int | None = None) -> None:
        arr = np.asarray(probs)
        if arr.ndim == 1:
            if n_actions is None:
                raise ValueError("n_actions is required when probs is a vector of actions")
            self.probs = as_policy_matrix(arr, arr.shape[0], n_actions)
        elif arr.ndim == 2:
            self.probs = as_policy_matrix(arr, *arr.shape)
        else:
            raise ValueError(f"probs must have shape (S, A) or (S,), got {arr.shape}")
        self._cdf = np.cumsum(self.probs, axis=1)
        self._cdf[:, -1] = 1.0
        self._deterministic = np.isclose(self.probs.max(axis=1), 1.0)

    @property
    def n_states(self) -> int:
        return self.probs.shape[0]

    @property
    def n_actions(self) -> int:
        return self.probs.shape[1]

    def act(self, obs, rng: np.random.Generator) -> int:
        """Sample :math:`a \\sim \\pi(\\cdot \\mid s)`; a one-hot row returns its action without drawing."""
        s = int(check_index_array(obs, "obs", self.n_states))
        if self._deterministic[s]:
            return int(self.probs[s].argmax())
        return int(np.searchsorted(self._cdf[s], rng.random(), side="right"))

    def act_batch(self, states, rng: np.random.Generator) -> np.ndarray:
        """Sample one action per state of a batch (vectorised inverse-CDF sampling)."""
        s = check_index_array(states, "states", self.n_states)
        u = rng.random(len(s))[:, None]
        return np.minimum((self._cdf[s] <= u).sum(axis=1), self.n_actions - 1)

    def greedy(self) -> TabularPolicy:
        """The deterministic policy :math:`s \\mapsto \\arg\\max_a \\pi(a \\mid s)` (lowest index on ties)."""
        return TabularPolicy(self.probs.argmax(axis=1), self.n_actions)

    def __repr__(self) -> str:
        return f"TabularPolicy(n_states={self.n_states}, n_actions={self.n_actions})"


class DiscretizedPolicy:
    """A tabular policy run on continuous observations through a discretiser: :math:`\\pi(a \\mid \\mathrm{cell}(o))`.

    Parameters
    ----------
    table : TabularPolicy or array-like
        The policy over cells.
    discretizer : callable
        Maps an observation (or a batch) to cell indices, e.g. :class:`ilcourse.envs.discretize.Discretizer`.
    """

    def __init__(self, table, discretizer) -> None:
        self.table = table if isinstance(table, TabularPolicy) else TabularPolicy(table)
        self.discretizer = discretizer

    def act(self, obs, rng: np.random.Generator) -> int:
        return self.table.act(self.discretizer(obs), rng)

    def act_batch(self, obs, rng: np.random.Generator) -> np.ndarray:
        return self.table.act_batch(self.discretizer(obs), rng)


class FunctionPolicy:
    """Wrap a plain function ``obs -> action`` (deterministic, or seeded by its owner) as a :class:`Policy`."""

    def __init__(self, fn: Callable[[Any], Any]) -> None:
        self.fn = fn

    def act(self, obs, rng: np.random.Generator):
        return self.fn(obs)

    def __repr__(self) -> str:
        return f"FunctionPolicy({getattr(self.fn, '__name__', self.fn)!r})"


class UniformPolicy:
    """Each of ``n_actions`` discrete actions with probability :math:`1/A`, in any state: the random baseline."""

    def __init__(self, n_actions: int) -> None:
        if n_actions < 1:
            raise ValueError(f"n_actions must be a positive integer, got {n_actions!r}")
        self.n_actions = int(n_actions)

    def act(self, obs, rng: np.random.Generator) -> int:
        return int(rng.integers(self.n_actions))

    def __repr__(self) -> str:
        return f"UniformPolicy({self.n_actions})"


def as_policy(policy, n_actions: int | None = None) -> Policy:
    """Turn a table, a matrix, a :class:`Policy` or a plain function into a :class:`Policy`.

    Parameters
    ----------
    policy : Policy, ndarray or callable
        ``(S,)`` actions (give ``n_actions``), ``(S, A)`` probabilities, an object with
        ``act(obs, rng)``, or a function ``obs -> action``.
    n_actions : int, optional
        Number of actions, for a table of actions (default: the largest action + 1).
    """
    if isinstance(policy, Policy):
        return policy
    if isinstance(policy, np.ndarray | list | tuple):
        arr = np.asarray(policy)
        if arr.ndim == 1:
            return TabularPolicy(arr, n_actions if n_actions is not None else int(arr.max()) + 1)
        return TabularPolicy(arr)
    if callable(policy):
        return FunctionPolicy(policy)
    raise TypeError(f"policy must be a Policy, an array or a callable, got {type(policy).__name__}")


def mix_with_uniform(policy, n_actions: int, epsilon: float) -> np.ndarray:
    """:math:`(1-\\epsilon)\\,\\pi(a \\mid s) + \\epsilon / A`: a policy that errs with probability about ``epsilon``.

    Chapter 0 uses it as the simplest imperfect imitator of an expert.
    """
    if not 0 <= epsilon <= 1:
        raise ValueError(f"epsilon must lie in [0, 1], got {epsilon!r}")
    arr = np.asarray(policy)
    pi = as_policy_matrix(arr, arr.shape[0], n_actions)
    return (1 - epsilon) * pi + epsilon / n_actions
