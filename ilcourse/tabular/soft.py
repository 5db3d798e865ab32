"""Soft value iteration: the backward pass of maximum (causal) entropy IRL (chapter 5).

The soft Bellman backup replaces the max over actions by a log-sum-exp:

.. math::
    Q(s, a) = R(s, a) + \\gamma \\sum_{s'} T(s' \\mid s, a)\\, V(s'), \\qquad
    V(s) = \\log \\sum_a \\exp Q(s, a), \\qquad
    \\pi(a \\mid s) = \\exp\\big(Q(s, a) - V(s)\\big).

The log-sum-exp subtracts the row maximum before exponentiating, so large rewards do not
overflow (:func:`logsumexp_rows`: the same as ``scipy.special.logsumexp(Q, axis=-1)``,
written out because the backward pass calls it at every step and the general version
costs more than twice as much on (S, A) arrays). Infinite horizon (:math:`\\gamma < 1`):
iterate to a fixed point (the backup is a :math:`\\gamma`-contraction). Finite horizon
:math:`H`: backward from :math:`V_H = 0`, giving a time-indexed soft policy :math:`\\pi_t`.
With deterministic dynamics and :math:`\\gamma = 1`, :math:`V_0(s)` is the log-partition function
:math:`\\log \\sum_\\tau \\exp R(\\tau)` of the trajectories that start in :math:`s`. For any
dynamics and :math:`\\gamma` it is the maximum causal entropy value
:math:`\\max_\\pi \\mathbb E_\\pi[\\sum_t \\gamma^t (R(s_t, a_t) - \\log \\pi_t(a_t \\mid s_t))]`,
attained by the soft policy; with stochastic dynamics and :math:`\\gamma = 1` that is at most
:math:`\\log \\sum_\\tau P_T(\\tau) \\exp R(\\tau)` and below it once some move's successors
differ in value (chapter 5 compares the two).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from .._validation import as_finite_array, check_int, check_real
from ..policies import TabularPolicy, TimeIndexedPolicy
from .mdp import TabularMDP


def logsumexp_rows(Q: np.ndarray) -> np.ndarray:
    """:math:`\\log \\sum_a \\exp Q(\\cdot, a)` along the last axis, shifted by the maximum.

    Raises ``ValueError`` if ``Q`` has fewer than two dimensions, or if a row holds NaN or
    :math:`+\\infty` (checked on the result, one number per row, to keep the inner loop fast).
    """
    if np.ndim(Q) < 2:
        raise ValueError(
            f"Q must have shape (..., A) with at least 2 dimensions, got {np.shape(Q)}"
        )
    # (A, ...): reducing over a leading axis is 3x faster than over a short last one
    QT = np.ascontiguousarray(np.moveaxis(Q, -1, 0))
    m = QT.max(axis=0)
    out = m + np.log(np.exp(QT - m).sum(axis=0))
    if not np.all(np.isfinite(out)):
        raise ValueError("Q contains NaN or infinite values: its log-sum-exp is not finite")
    return out


@dataclass(frozen=True)
class SoftResult:
    """Soft values and the soft-optimal policy.

    Unpacks as a pair of arrays, ``V, Q = soft_value_iteration(R, T, gamma)``.
    ``policy`` is the array :math:`\\pi` (what the forward passes of
    :mod:`~ilcourse.tabular.occupancy` take); :meth:`as_policy` makes it a
    :class:`~ilcourse.policies.Policy` that :func:`~ilcourse.data.rollout` runs.

    Attributes
    ----------
    V : ndarray, shape (S,) or, with a horizon, (H + 1, S)
    Q : ndarray, shape (S, A) or (H, S, A)
    policy : ndarray, shape (S, A) or (H, S, A)
        :math:`\\pi(a \\mid s) = \\exp(Q - V)`; rows sum to 1.
    n_iters : int
        Backups performed.
    residual : float
        :math:`\\|V_{k+1} - V_k\\|_\\infty` at the stop (0 for a finite horizon).
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    n_iters: int
    residual: float

    def __iter__(self) -> Iterator[np.ndarray]:
        """``V`` then ``Q``, so that ``V, Q = soft_value_iteration(...)`` works."""
        yield self.V
        yield self.Q

    def as_policy(self, *, greedy: bool = False) -> TabularPolicy | TimeIndexedPolicy:
        """The soft policy as a :class:`~ilcourse.policies.TabularPolicy` (infinite horizon) or
        :class:`~ilcourse.policies.TimeIndexedPolicy` (finite horizon)."""
        if self.policy.ndim == 3:
            return TimeIndexedPolicy(self.policy, greedy=greedy)
        return TabularPolicy(self.policy, greedy=greedy)


def soft_value_iteration(
    R,
    T,
    gamma: float = 0.99,
    n_iters: int = 50,
    *,
    tol: float = 1e-8,
    horizon: int | None = None,
    p0=None,
    V0: np.ndarray | None = None,
) -> SoftResult:
    """Soft (log-sum-exp) value iteration.

    Parameters
    ----------
    R : ndarray, shape (S, A) or (S,)
        Reward.
    T : ndarray (S, A, S), scipy.sparse (S * A, S), or TabularMDP
        Transitions (of a :class:`TabularMDP`, only its transitions and ``p0`` are used).
    gamma : float
        Discount.
    n_iters : int
        Maximum number of backups for an infinite horizon.
    tol : float
        Stop early once :math:`\\|V_{k+1} - V_k\\|_\\infty <` ``tol``.
    horizon : int, optional
        Finite horizon :math:`H`: run exactly :math:`H` backward steps (``n_iters`` unused).
    p0 : ndarray, optional
        Initial distribution (only stored in the model; not needed for the values).
    V0 : ndarray, shape (S,), optional
        Starting values for an infinite horizon (default 0). The fixed point does not
        depend on it; starting from the values of a nearby reward (as MaxEnt IRL does
        between gradient steps) starts closer to it and needs fewer backups.

    Returns
    -------
    SoftResult
    """
    if isinstance(T, TabularMDP):
        T, p0 = (T.P if T.is_sparse else T.dense_T()), T.p0
    mdp = TabularMDP(T, as_finite_array(R, "R", ndim=(1, 2)), gamma=gamma, p0=p0, horizon=horizon)
    if horizon is not None:
        return _finite(mdp)
    n_iters, tol = check_int(n_iters, "n_iters"), check_real(tol, "tol", low=0, low_open=True)
    V = np.zeros(mdp.n_states) if V0 is None else as_finite_array(V0, "V0", ndim=1)
    if V.shape != (mdp.n_states,):
        raise ValueError(f"V0 must have shape ({mdp.n_states},), got {V.shape}")
    residual, k = np.inf, 0
    while k < n_iters and residual >= tol:
        V_new = logsumexp_rows(mdp.q_values(V))
        residual = float(np.max(np.abs(V_new - V)))
        V, k = V_new, k + 1
    Q = mdp.q_values(V)
    V = logsumexp_rows(Q)
    return SoftResult(V, Q, np.exp(Q - V[:, None]), k, residual)


def _finite(mdp: TabularMDP) -> SoftResult:
    H, S, A = mdp.horizon, mdp.n_states, mdp.n_actions
    V = np.zeros((H + 1, S))
    Q = np.zeros((H, S, A))
    for t in range(H - 1, -1, -1):
        Q[t] = mdp.q_values(V[t + 1])
        V[t] = logsumexp_rows(Q[t])
    return SoftResult(V, Q, np.exp(Q - V[:-1, :, None]), H, 0.0)
