"""Empirical discounted feature expectations of demonstrations.

Chapters 4 and 5 (inverse RL) match these against a policy's expectations; chapter 0
introduces them as the summary of what an expert does. For features :math:`\\beta(s, a)`
(or state features :math:`\\beta(s)`) and trajectories :math:`\\tau_1, \\dots, \\tau_m`,

.. math::
    \\hat\\mu_E = \\frac{1}{m} \\sum_{i=1}^{m} \\sum_{t=0}^{T_i - 1} \\gamma^t\\, \\beta(s^{(i)}_t, a^{(i)}_t),

summed over the (state, action) pairs of each trajectory.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_finite_array, check_index_array
from .trajectory import Demonstrations


def empirical_feature_expectations(demos: Demonstrations, features: np.ndarray, gamma: float) -> np.ndarray:
    """Average discounted feature counts :math:`\\hat\\mu_E` of a set of trajectories.

    Parameters
    ----------
    demos : Demonstrations
        Trajectories over integer states and actions.
    features : ndarray, shape (S, k) or (S, A, k)
        State features :math:`\\beta(s)` or state-action features :math:`\\beta(s, a)`.
    gamma : float
        Discount in (0, 1].

    Returns
    -------
    ndarray, shape (k,)
    """
    if len(demos) == 0:
        raise ValueError("demos is empty: feature expectations need at least one trajectory")
    if not 0 < gamma <= 1:
        raise ValueError(f"gamma must lie in (0, 1], got {gamma!r}")
    F = as_finite_array(features, "features", ndim=(2, 3))
    states = check_index_array(demos.states, "demos states", F.shape[0])
    weights = gamma ** demos.time_steps.astype(float)
    if F.ndim == 2:
        per_state = np.bincount(states, weights=weights, minlength=F.shape[0])
        return per_state @ F / len(demos)
    actions = check_index_array(demos.actions, "demos actions", F.shape[1])
    per_pair = np.zeros(F.shape[:2])
    np.add.at(per_pair, (states, actions), weights)
    return np.einsum("sa,sak->k", per_pair, F) / len(demos)
