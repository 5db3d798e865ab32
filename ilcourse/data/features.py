"""Discounted feature sums of trajectories, and their average over demonstrations.

Chapters 4 and 5 (inverse RL) match the average against a policy's expectations; chapter 0
introduces it as the summary of what an expert does; chapter 9's reward model compares the
sums of two trajectories. For features :math:`\\beta(s, a)` (or state features
:math:`\\beta(s)`) and a trajectory :math:`\\tau` of :math:`T` steps,

.. math::
    \\Phi(\\tau) = \\sum_{t=0}^{T - 1} \\gamma^t\\, \\beta(s_t, a_t), \\qquad
    \\hat\\mu_E = \\frac{1}{m} \\sum_{i=1}^{m} \\Phi(\\tau_i),

summed over the (state, action) pairs of each trajectory.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._validation import as_finite_array, check_discount, check_index_array
from .trajectory import as_demonstrations


def trajectory_features(
    demos, features: np.ndarray, gamma: float, *, terminal_arrival: bool = False
) -> np.ndarray:
    """The discounted feature sum :math:`\\Phi(\\tau_i)` of every trajectory, shape (m, k).

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        Trajectories over integer states (and actions).
    features : ndarray, shape (S, k) or (S, A, k)
        State features :math:`\\beta(s)` or state-action features :math:`\\beta(s, a)`.
    gamma : float
        Discount in (0, 1].
    terminal_arrival : bool
        Also count the state a *terminated* trajectory ended in, at the discount of its last
        step, :math:`\\gamma^{T-1}\\beta(s_T)` (state features only). This is how
        :class:`~ilcourse.envs.gridworld.GridWorld` pays the reward of a terminal cell, on
        arrival: with one-hot features and the cell rewards as weights,
        :math:`\\theta^\\top\\Phi(\\tau)` is then the trajectory's discounted return.

    Returns
    -------
    ndarray, shape (m, k)
        Row :math:`i` is :math:`\\Phi(\\tau_i)`.
    """
    data = as_demonstrations(demos)
    gamma = check_discount(gamma)
    F = as_finite_array(features, "features", ndim=(2, 3))
    states = check_index_array(data.states, "demos states", F.shape[0])
    rows, weights = data.episode_ids, gamma ** data.time_steps.astype(float)
    if F.ndim == 3:
        if terminal_arrival:
            raise ValueError("terminal_arrival needs state features (S, k): s_T has no action")
        actions = check_index_array(data.actions, "demos actions", F.shape[1])
        cols, F = states * F.shape[1] + actions, F.reshape(-1, F.shape[2])
    else:
        cols = states
    if terminal_arrival:
        ended = [i for i, t in enumerate(data) if t.terminated]
        last = [data[i].observations[-1] for i in ended]
        rows = np.concatenate([rows, ended]).astype(np.int64)
        cols = np.concatenate([cols, check_index_array(last, "terminal states", F.shape[0])])
        arrival = [gamma ** (len(data[i]) - 1) for i in ended]
        weights = np.concatenate([weights, arrival])
    counts = sp.csr_matrix((weights, (rows, cols)), shape=(len(data), F.shape[0]))
    return np.asarray(counts @ F)


def empirical_feature_expectations(demos, features: np.ndarray, gamma: float) -> np.ndarray:
    """Average discounted feature counts :math:`\\hat\\mu_E` of a set of trajectories, shape (k,).

    The mean of :func:`trajectory_features` over the trajectories (see there for the
    parameters).
    """
    data = as_demonstrations(demos)
    if len(data) == 0:
        raise ValueError("demos is empty: feature expectations need at least one trajectory")
    return trajectory_features(data, features, gamma).mean(axis=0)
