"""Tabular behavioral cloning (chapter 1).

Behavioral cloning treats imitation as supervised learning: maximise the likelihood of
the expert's actions, :math:`L(\\theta) = \\prod_{i=1}^m \\pi_\\theta(a^{(i)} \\mid s^{(i)})`.
For a table :math:`\\pi(a \\mid s)` the maximiser is the normalised count
:math:`N(s, a) / \\sum_{a'} N(s, a')`; with :math:`\\alpha` pseudo-counts added to every
(state, action) entry of the table (the posterior mean under a symmetric
Dirichlet(:math:`\\alpha`) prior; Laplace smoothing for :math:`\\alpha = 1`),

.. math::
    \\pi(a \\mid s) = \\frac{N(s, a) + \\alpha}{\\sum_{a'} N(s, a') + \\alpha |\\mathcal A|},

so a state the expert never visited gets the uniform distribution.
"""

from __future__ import annotations

import numpy as np

from .._validation import (
    check_callable,
    check_index_array,
    check_int,
    check_real,
    check_same_length,
)
from ..data import Demonstrations, Trajectory, as_demonstrations, rollout
from ..policies import DiscretizedPolicy, TabularPolicy, as_policy_matrix
from .result import Result


def clone_tabular(
    demos,
    n_states: int,
    n_actions: int,
    *,
    smoothing: float = 1.0,
    greedy: bool = False,
    discretizer=None,
) -> Result:
    """Tabular behavioral cloning, on the course's learner contract.

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        The dataset :math:`\\mathcal D = \\{(s^{(i)}, a^{(i)})\\}`.
    n_states, n_actions : int
        Sizes of the table (with a ``discretizer``: its number of cells).
    smoothing : float
        Pseudo-count :math:`\\alpha \\ge 0` added to every (state, action) entry.
    greedy : bool
        Act with :math:`\\arg\\max_a \\pi(a \\mid s)` (ties to the first action) instead of
        sampling.
    discretizer : callable, optional
        Maps continuous observations (a batch) to cell indices; the policy then acts on
        observations through it (:class:`~ilcourse.policies.DiscretizedPolicy`).

    Returns
    -------
    Result
        ``.policy`` the clone, ``.history`` one record with the number of pairs.

    Raises
    ------
    ValueError
        If ``n_states`` or ``n_actions`` is below 1, a state or an action is out of range,
        ``smoothing`` is negative or not finite, or the discretizer returns one cell per
        observation of another length.
    TypeError
        If a size is not an integer, ``smoothing`` not a number or ``discretizer`` not callable.
    """
    _check_settings(n_states, n_actions, smoothing, discretizer)
    empty = hasattr(demos, "__len__") and len(demos) == 0
    data = Demonstrations([]) if empty else as_demonstrations(demos)  # no data: uniform
    states = data.states
    if discretizer is not None:
        states = np.atleast_1d(discretizer(np.asarray(states)))
        check_same_length("discretizer(demos states)", states, "demos actions", data.actions)
    table = TabularPolicy(
        _counts_policy(states, data.actions, n_states, n_actions, smoothing), greedy=greedy
    )
    policy = DiscretizedPolicy(table, discretizer) if discretizer is not None else table
    return Result(policy, [{"n_pairs": data.n_pairs}])


def _check_settings(n_states, n_actions, smoothing, discretizer) -> None:
    check_int(n_states, "n_states")
    check_int(n_actions, "n_actions")
    check_real(smoothing, "smoothing", low=0.0)
    if discretizer is not None:
        check_callable(discretizer, "discretizer")


def behavioral_clone_tabular(
    demos, n_states: int, n_actions: int, smoothing: float = 1.0
) -> np.ndarray:
    """Posterior-mean tabular policy under a symmetric Dirichlet(α) prior (α = 0: maximum
    likelihood).

    The entry point of Kochenderfer et al.'s sketch: :func:`clone_tabular` returning its table.

    Parameters
    ----------
    demos : Demonstrations, sequence of (state, action) pairs, or tuple of two arrays
        The dataset :math:`\\mathcal D = \\{(s^{(i)}, a^{(i)})\\}`.
    n_states, n_actions : int
        Sizes of the table.
    smoothing : float
        Pseudo-count :math:`\\alpha \\ge 0` added to every (state, action) entry of the
        table; 0 gives the plain maximum-likelihood counts (a state with no data then
        gets the uniform row).

    Returns
    -------
    ndarray, shape (n_states, n_actions)
        ``policy[s, a]`` = :math:`\\pi(a \\mid s)`; every row sums to 1.

    Raises
    ------
    ValueError, TypeError
        As :func:`clone_tabular`: a state or an action out of range, ``smoothing`` negative
        or not finite, a size that is not a positive integer.
    """
    return clone_tabular(demos, n_states, n_actions, smoothing=smoothing).policy.table


def _counts_policy(states, actions, n_states: int, n_actions: int, smoothing: float) -> np.ndarray:
    """:math:`(N(s, a) + \\alpha) / (\\sum_{a'} N(s, a') + \\alpha |\\mathcal A|)`; a state without
    data gets the uniform row."""
    states = check_index_array(states, "demos states", n_states)
    actions = check_index_array(actions, "demos actions", n_actions)
    flat = np.bincount(states * n_actions + actions, minlength=n_states * n_actions)
    counts = flat.reshape(n_states, n_actions) + float(smoothing)
    unseen = counts.sum(axis=1) == 0  # only possible without smoothing
    counts[unseen] = 1.0
    return counts / counts.sum(axis=1, keepdims=True)


def rollout_bc_policy(
    policy, env, max_steps: int = 200, greedy: bool = True, seed=None
) -> Trajectory:
    """Roll out a cloned policy once in a Gymnasium environment (the entry point of the sketch).

    Parameters
    ----------
    policy : ndarray of shape (S, A), or any policy
        A cloned table :math:`\\pi(a \\mid s)` (the environment's observations must be
        its state indices) or anything :func:`ilcourse.policies.as_policy` accepts.
    env : gymnasium.Env
    max_steps : int
        Cut the episode after this many steps.
    greedy : bool
        For a table: take :math:`\\arg\\max_a \\pi(a \\mid s)` (ties go to the first action)
        rather than sampling.
    seed : int, optional
        Seed of the environment and of the sampling.

    Returns
    -------
    Trajectory
        States, actions and rewards of the episode; ``for s, a, r in trajectory`` walks its steps.

    Raises
    ------
    TypeError, ValueError
        If ``max_steps`` is not a positive integer, or a table is not a policy (rows of
        probabilities) of the shape of the environment's ``Discrete`` spaces.
    """
    if isinstance(policy, np.ndarray) and policy.ndim == 2:
        n_states = getattr(env.observation_space, "n", policy.shape[0])
        n_actions = getattr(env.action_space, "n", policy.shape[1])
        policy = TabularPolicy(as_policy_matrix(policy, n_states, n_actions), greedy=greedy)
    return rollout(env, policy, n_episodes=1, max_steps=max_steps, seed=seed)[0]
