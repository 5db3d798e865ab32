"""Policies: what every learner of the course returns and every rollout runs.

A :class:`Policy` has three methods:

* ``act(obs, rng=None) -> action``: one action for one observation; the randomness of a
  stochastic policy comes from the generator the caller passes in, so a rollout with a
  seed is reproducible whatever the policy (a deterministic policy needs no ``rng``);
* ``act_batch(obs, rng=None) -> actions``: one action per row of a batch (default: a loop
  over :meth:`act`; tables and networks vectorise it);
* ``reset()``: called by the rollout at the start of every episode (default: nothing;
  time-indexed policies, episode-level mixtures and chunk policies keep state in it).

Stochastic policies sample by default; ``greedy=True`` takes the most likely action (the
lowest index on ties), the same flag on every policy that has a choice. The kinds used in
the course:

* :class:`TabularPolicy`, :math:`\\pi(a \\mid s)` as a row-stochastic (S, A) matrix (experts,
  cloned tables, soft policies), and :class:`TimeIndexedPolicy`, :math:`\\pi_t(a \\mid s)` as
  (H, S, A) (finite-horizon soft policies);
* :class:`DiscretizedPolicy`, a table run on continuous observations through a discretiser;
* :class:`MixturePolicy`, a mixture of policies drawn per step (SMILe, DAgger's
  :math:`\\beta`-collection) or per episode (max-margin IRL's :math:`\\lambda`-mixture);
* :class:`FunctionPolicy` (hand-written experts) and :class:`UniformPolicy` (the random
  baseline); networks (:mod:`ilcourse.learners.neural_bc`) and chunk policies
  (:mod:`ilcourse.learners.action_chunks`) implement the same three methods.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from ._validation import (
    as_finite_array,
    check_callable,
    check_distribution_rows,
    check_index_array,
    check_int,
    check_probability,
)


@runtime_checkable
class Policy(Protocol):
    """The interface every policy of the course implements (subclass it to inherit the defaults)."""

    def act(self, obs: Any, rng: np.random.Generator | None = None) -> Any:
        """Return an action for observation ``obs``, drawing any randomness from ``rng``."""
        ...

    def act_batch(self, obs: Any, rng: np.random.Generator | None = None) -> np.ndarray:
        """One action per observation of the batch ``obs`` (default: :meth:`act` row by row)."""
        return np.asarray([self.act(o, rng) for o in obs])

    def reset(self) -> None:
        """Start a new episode (default: nothing to forget)."""


def needs_rng(rng: np.random.Generator | None, who: str) -> np.random.Generator:
    """Return ``rng``, or raise a clear error when a stochastic policy must act without one."""
    if rng is None:
        raise ValueError(
            f"{who} samples its actions: pass rng, a numpy.random.Generator (or greedy=True)"
        )
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    return rng


def uniform_policy(n_states: int, n_actions: int) -> np.ndarray:
    """The uniformly random policy (S, A), :math:`\\pi(a \\mid s) = 1/|\\mathcal A|`."""
    n_states, n_actions = check_int(n_states, "n_states"), check_int(n_actions, "n_actions")
    return np.full((n_states, n_actions), 1.0 / n_actions)


def as_policy_matrix(policy, n_states: int, n_actions: int, name: str = "policy") -> np.ndarray:
    """Return ``policy`` as a validated row-stochastic (S, A) matrix.

    Parameters
    ----------
    policy : array-like or TabularPolicy
        Deterministic actions of shape (S,), probabilities of shape (S, A), or a
        :class:`TabularPolicy` (its :attr:`~TabularPolicy.matrix`).
    n_states, n_actions : int
        The expected S and A.
    name : str
        The argument's name in error messages.

    Raises
    ------
    ValueError
        On a wrong shape, an action out of range, or a row that does not sum to 1.
    """
    n_states, n_actions = check_int(n_states, "n_states"), check_int(n_actions, "n_actions")
    if isinstance(policy, TabularPolicy):
        policy = policy.matrix
    arr = np.asarray(policy)
    if arr.ndim == 1:
        if arr.shape != (n_states,):
            raise ValueError(f"{name} of actions must have shape ({n_states},), got {arr.shape}")
        actions = check_index_array(arr, name, n_actions)
        out = np.zeros((n_states, n_actions))
        out[np.arange(n_states), actions] = 1.0
        return out
    pi = as_finite_array(arr, name, ndim=2)
    if pi.shape != (n_states, n_actions):
        raise ValueError(f"{name} matrix must have shape ({n_states}, {n_actions}), got {pi.shape}")
    check_distribution_rows(pi, name)
    return pi


def _one_hot_argmax(table: np.ndarray) -> np.ndarray:
    out = np.zeros_like(table)
    np.put_along_axis(out, table.argmax(axis=-1)[..., None], 1.0, axis=-1)
    return out


def _sample_rows(cdf: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Inverse-CDF sampling of one action per row of a batch of CDFs (n, A)."""
    u = rng.random(len(cdf))[:, None]
    return np.minimum((cdf <= u).sum(axis=1), cdf.shape[1] - 1)


class TabularPolicy(Policy):
    """A policy :math:`\\pi(a \\mid s)` over integer states, stored as an (S, A) matrix.

    Parameters
    ----------
    table : array-like
        Row-stochastic matrix (S, A), or deterministic actions (S,) together with ``n_actions``.
    n_actions : int, optional
        Needed only when ``table`` holds actions.
    greedy : bool
        Act with :math:`\\arg\\max_a \\pi(a \\mid s)` (lowest index on ties) instead of sampling.
    """

    def __init__(self, table, n_actions: int | None = None, *, greedy: bool = False) -> None:
        arr = np.asarray(table)
        if arr.ndim == 1:
            if n_actions is None:
                raise ValueError("n_actions is required when table is a vector of actions")
            self.table = as_policy_matrix(arr, arr.shape[0], n_actions, name="table")
        elif arr.ndim == 2:
            self.table = as_policy_matrix(arr, *arr.shape, name="table")
        else:
            raise ValueError(f"table must have shape (S, A) or (S,), got {arr.shape}")
        self.greedy = bool(greedy)
        self.matrix = _one_hot_argmax(self.table) if self.greedy else self.table
        self._cdf = np.cumsum(self.matrix, axis=1)
        self._cdf[:, -1] = 1.0
        self._deterministic = np.isclose(self.matrix.max(axis=1), 1.0)

    @property
    def n_states(self) -> int:
        return self.table.shape[0]

    @property
    def n_actions(self) -> int:
        return self.table.shape[1]

    def probs(self, states) -> np.ndarray:
        """The rows :math:`\\pi(\\cdot \\mid s)` the policy acts by (one-hot when greedy), shape (n,
        A)."""
        return self.matrix[check_index_array(states, "states", self.n_states)]

    def act(self, obs, rng: np.random.Generator | None = None) -> int:
        """Sample :math:`a \\sim \\pi(\\cdot \\mid s)`; a one-hot row returns its action without
        drawing."""
        s = int(check_index_array(obs, "obs", self.n_states))
        if self._deterministic[s]:
            return int(self.matrix[s].argmax())
        u = needs_rng(rng, "this tabular policy").random()
        return int(np.searchsorted(self._cdf[s], u, side="right"))

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """Sample one action per state of a batch (vectorised inverse-CDF sampling)."""
        s = check_index_array(obs, "states", self.n_states)
        if self._deterministic[s].all():
            return self.matrix[s].argmax(axis=1)
        return _sample_rows(self._cdf[s], needs_rng(rng, "this tabular policy"))

    def __repr__(self) -> str:
        size = f"n_states={self.n_states}, n_actions={self.n_actions}"
        return f"TabularPolicy({size}, greedy={self.greedy})"


class TimeIndexedPolicy(Policy):
    """A finite-horizon policy :math:`\\pi_t(a \\mid s)`, an (H, S, A) array, that counts its own
    steps.

    :meth:`reset` sets :math:`t = 0`; every :meth:`act` uses :math:`\\pi_t` and advances
    :math:`t`; :meth:`act_batch` treats the batch as episodes in lockstep at the same
    :math:`t` and advances it once. Acting more than :math:`H` times without a reset is an error.
    """

    def __init__(self, tables, *, greedy: bool = False) -> None:
        arr = as_finite_array(tables, "tables", ndim=3)
        check_distribution_rows(arr, "tables")
        self.steps = [TabularPolicy(table, greedy=greedy) for table in arr]
        self.greedy = bool(greedy)
        self.t = 0

    @property
    def horizon(self) -> int:
        return len(self.steps)

    @property
    def matrix(self) -> np.ndarray:
        """The (H, S, A) distributions the policy acts by."""
        return np.stack([step.matrix for step in self.steps])

    def reset(self) -> None:
        self.t = 0

    def _current(self) -> TabularPolicy:
        if self.t >= self.horizon:
            raise ValueError(
                f"this time-indexed policy has a horizon of {self.horizon} steps: "
                "call reset() first"
            )
        self.t += 1
        return self.steps[self.t - 1]

    def probs(self, states) -> np.ndarray:
        """The rows :math:`\\pi_t(\\cdot \\mid s)` at the current step (without advancing it)."""
        return self.steps[min(self.t, self.horizon - 1)].probs(states)

    def act(self, obs, rng: np.random.Generator | None = None) -> int:
        return self._current().act(obs, rng)

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        return self._current().act_batch(obs, rng)

    def __repr__(self) -> str:
        step = self.steps[0]
        size = f"n_states={step.n_states}, n_actions={step.n_actions}"
        return f"TimeIndexedPolicy(horizon={self.horizon}, {size})"


class DiscretizedPolicy(Policy):
    """A tabular policy run on continuous observations through a discretiser: :math:`\\pi(a \\mid
    \\mathrm{cell}(o))`.

    Parameters
    ----------
    table : TabularPolicy or array-like
        The policy over cells.
    discretizer : callable
        Maps an observation (or a batch) to cell indices, e.g.
        :class:`ilcourse.envs.discretize.Discretizer`.
    """

    def __init__(self, table, discretizer) -> None:
        self.table = table if isinstance(table, TabularPolicy) else TabularPolicy(table)
        self.discretizer = check_callable(discretizer, "discretizer")

    @property
    def greedy(self) -> bool:
        return self.table.greedy

    def probs(self, obs) -> np.ndarray:
        return self.table.probs(np.atleast_1d(self.discretizer(np.atleast_2d(obs))))

    def act(self, obs, rng: np.random.Generator | None = None) -> int:
        return self.table.act(self.discretizer(obs), rng)

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        return self.table.act_batch(self.discretizer(obs), rng)


class MixturePolicy(Policy):
    """A mixture of policies: component :math:`i` acts with probability :math:`w_i`.

    Parameters
    ----------
    components : sequence of Policy (or anything :func:`as_policy` accepts)
    weights : array-like
        Non-negative, summing to 1.
    per : {"step", "episode"}
        ``"step"``: a component is drawn independently at every step (SMILe's mixture and
        DAgger's :math:`\\beta`-collection); the mixture then acts by
        :math:`\\sum_i w_i \\pi_i(a \\mid s)`. ``"episode"``: one component is drawn at the
        first step after :meth:`reset` and acts for the whole episode (Abbeel & Ng's
        mixture, whose feature expectations are :math:`\\sum_i w_i \\mu_i`).
    """

    def __init__(self, components: Sequence, weights, *, per: str = "step") -> None:
        self.weights = as_finite_array(weights, "weights", ndim=1)
        if len(components) != len(self.weights) or len(self.weights) == 0:
            raise ValueError("a mixture needs one weight per component, and at least one component")
        if np.any(self.weights < 0) or not np.isclose(self.weights.sum(), 1.0):
            raise ValueError(
                f"mixture weights must be non-negative and sum to 1, got {self.weights}"
            )
        if per not in ("step", "episode"):
            raise ValueError(f"per must be 'step' or 'episode', got {per!r}")
        self.components = [as_policy(c) for c in components]
        self.per = per
        self._chosen: int | None = None

    def reset(self) -> None:
        self._chosen = None
        for component in self.components:
            component.reset()

    def _draw(self, rng: np.random.Generator | None, size: int | None = None):
        if len(self.components) == 1:
            return 0 if size is None else np.zeros(size, dtype=int)
        return needs_rng(rng, "a mixture").choice(len(self.components), p=self.weights, size=size)

    def act(self, obs, rng: np.random.Generator | None = None):
        if self.per == "episode":
            if self._chosen is None:
                self._chosen = int(self._draw(rng))
            return self.components[self._chosen].act(obs, rng)
        return self.components[int(self._draw(rng))].act(obs, rng)

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """One action per row; each row draws its component (per step), or all use the episode's."""
        if self.per == "episode":
            if self._chosen is None:
                self._chosen = int(self._draw(rng))
            return self.components[self._chosen].act_batch(obs, rng)
        choice = self._draw(rng, size=len(obs))
        out = None
        for i, policy in enumerate(self.components):
            rows = np.flatnonzero(choice == i)
            if rows.size:
                acts = np.asarray(policy.act_batch(obs[rows], rng))
                if out is None:
                    out = np.zeros((len(obs),) + acts.shape[1:], dtype=acts.dtype)
                out[rows] = acts
        return out

    @property
    def matrix(self) -> np.ndarray:
        """:math:`\\sum_i w_i \\pi_i`, for tabular components (per step, this is how the mixture
        acts)."""
        return sum(w * c.matrix for w, c in zip(self.weights, self.components, strict=True))

    def probs(self, obs) -> np.ndarray:
        """:math:`\\sum_i w_i \\pi_i(\\cdot \\mid s)` for components that expose ``probs``."""
        return sum(w * c.probs(obs) for w, c in zip(self.weights, self.components, strict=True))

    def __repr__(self) -> str:
        return f"MixturePolicy({len(self.components)} components, per={self.per!r})"


class FunctionPolicy(Policy):
    """Wrap a plain deterministic function ``obs -> action`` as a :class:`Policy`."""

    def __init__(self, fn: Callable[[Any], Any]) -> None:
        self.fn = check_callable(fn, "fn")

    def act(self, obs, rng: np.random.Generator | None = None):
        return self.fn(obs)

    def __repr__(self) -> str:
        return f"FunctionPolicy({getattr(self.fn, '__name__', self.fn)!r})"


class UniformPolicy(Policy):
    """Each of ``n_actions`` discrete actions with probability :math:`1/A`, in any state: the random
    baseline."""

    def __init__(self, n_actions: int) -> None:
        self.n_actions = check_int(n_actions, "n_actions")

    def probs(self, obs) -> np.ndarray:
        return np.full((len(np.atleast_1d(obs)), self.n_actions), 1.0 / self.n_actions)

    def act(self, obs, rng: np.random.Generator | None = None) -> int:
        return int(needs_rng(rng, "the uniform policy").integers(self.n_actions))

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        return needs_rng(rng, "the uniform policy").integers(self.n_actions, size=len(obs))

    def __repr__(self) -> str:
        return f"UniformPolicy({self.n_actions})"


class _ActOnly(Policy):
    """An object with only ``act(obs, rng)``, given the defaults of the other two methods."""

    def __init__(self, inner) -> None:
        self.inner = inner

    def act(self, obs, rng: np.random.Generator | None = None):
        return self.inner.act(obs, rng)

    def reset(self) -> None:
        if hasattr(self.inner, "reset"):
            self.inner.reset()


def as_policy(policy, n_actions: int | None = None, name: str = "policy") -> Policy:
    """Turn a table, a matrix, a :class:`Policy` or a plain function into a :class:`Policy`.

    Parameters
    ----------
    policy : Policy, ndarray or callable
        ``(S,)`` actions (give ``n_actions``), ``(S, A)`` probabilities, ``(H, S, A)``
        time-indexed probabilities, an object with ``act(obs, rng)``, or a function
        ``obs -> action``.
    n_actions : int, optional
        Number of actions, for a table of actions (default: the largest action + 1).
    name : str
        The argument's name in error messages (e.g. ``"expert_policy"``).

    Raises
    ------
    TypeError, ValueError
        If ``policy`` is none of these, or a table that is not a policy.
    """
    if isinstance(policy, Policy):
        return policy
    if isinstance(policy, np.ndarray | list | tuple):
        arr = np.asarray(policy)
        if arr.size == 0 or arr.ndim > 3:
            raise ValueError(
                f"{name} must be (S,) actions, (S, A) or (H, S, A) probabilities, "
                f"got shape {arr.shape}"
            )
        if arr.ndim == 3:
            check_distribution_rows(as_finite_array(arr, name, ndim=3), name)
            return TimeIndexedPolicy(arr)
        if arr.ndim == 1:
            if n_actions is None:  # the largest action + 1
                n_actions = int(check_index_array(arr, name, np.iinfo(np.int64).max).max()) + 1
            return TabularPolicy(as_policy_matrix(arr, arr.shape[0], n_actions, name))
        return TabularPolicy(as_policy_matrix(arr, *arr.shape, name))
    if hasattr(policy, "act"):
        return _ActOnly(policy)
    if callable(policy):
        return FunctionPolicy(policy)
    raise TypeError(f"{name} must be a Policy, an array or a callable, got {type(policy).__name__}")


def mix_with_uniform(policy, n_actions: int, epsilon: float) -> np.ndarray:
    """:math:`(1-\\epsilon)\\,\\pi(a \\mid s) + \\epsilon / A`: a policy that takes a uniform
    action with probability ``epsilon`` (so it departs from a deterministic ``policy``'s action with
    probability :math:`\\epsilon (A - 1) / A`).

    Chapter 0 uses it as the simplest imperfect imitator of an expert.
    """
    epsilon = check_probability(epsilon, "epsilon")
    arr = np.asarray(policy.matrix if isinstance(policy, TabularPolicy) else policy)
    pi = as_policy_matrix(arr, arr.shape[0], n_actions)
    return (1 - epsilon) * pi + epsilon / n_actions
