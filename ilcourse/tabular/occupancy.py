"""State distributions of a policy over time, by a forward pass through the model.

Chapter 0 uses them to show distributional shift exactly (no sampling noise); inverse RL
(chapters 4–5) builds its occupancy measures on the same pass. Starting from
:math:`d_0 = p_0`,

.. math::
    d_{t+1}(s') = \\sum_{s} d_t(s) \\sum_a \\pi_t(a \\mid s)\\, T(s' \\mid s, a),
    \\qquad\\text{i.e. } d_{t+1} = d_t P_{\\pi_t}.
"""

from __future__ import annotations

import numpy as np

from ..policies import as_policy_matrix
from .mdp import TabularMDP


def state_distributions(mdp: TabularMDP, policy, n_steps: int) -> np.ndarray:
    """Distributions :math:`d_0, \\dots, d_{n}` of the state at times :math:`0, \\dots, n`.

    Parameters
    ----------
    mdp : TabularMDP
    policy : array-like
        A stationary policy, (S,) actions or (S, A) probabilities, or a time-indexed
        (n_steps, S, A) array.
    n_steps : int
        Number of transitions :math:`n`.

    Returns
    -------
    ndarray, shape (n_steps + 1, S)
        Each row sums to 1.
    """
    if n_steps < 0:
        raise ValueError(f"n_steps must be non-negative, got {n_steps}")
    arr = np.asarray(policy)
    if arr.ndim == 3 and arr.shape[0] != n_steps:
        raise ValueError(f"a time-indexed policy needs n_steps={n_steps} slices, got shape {arr.shape}")
    d = np.zeros((n_steps + 1, mdp.n_states))
    d[0] = mdp.p0
    stationary = None if arr.ndim == 3 else mdp.policy_transitions(as_policy_matrix(arr, mdp.n_states, mdp.n_actions))
    for t in range(n_steps):
        P_pi = stationary if stationary is not None else mdp.policy_transitions(as_policy_matrix(arr[t], mdp.n_states, mdp.n_actions))
        d[t + 1] = P_pi.T @ d[t]
    return d
