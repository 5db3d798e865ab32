"""State distributions of a policy over time, by a forward pass through the model.

Chapter 0 uses them to show distributional shift exactly (no sampling noise); inverse RL
(chapters 4–5) builds its occupancy measures and feature expectations on the same pass.
Starting from :math:`d_0 = p_0`,

.. math::
    d_{t+1}(s') = \\sum_{s} d_t(s) \\sum_a \\pi_t(a \\mid s)\\, T(s' \\mid s, a),
    \\qquad\\text{i.e. } d_{t+1} = d_t P_{\\pi_t}.

Every function takes the policy as an array (actions (S,), probabilities (S, A) or a
time-indexed (H, S, A)) or as a policy object: a :class:`~ilcourse.policies.TabularPolicy` or
:class:`~ilcourse.policies.TimeIndexedPolicy` (what it acts by, its ``.matrix``), or a
:class:`~ilcourse.policies.MixturePolicy` (per step: its mixed ``.matrix``; per episode: the
weighted average of its components' distributions, since one component acts for a whole
episode).
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .._validation import as_finite_array, check_distribution_rows, check_int, check_optional_int
from ..policies import MixturePolicy, as_policy_matrix
from .mdp import TabularMDP, check_mdp


def _per_episode(policy) -> bool:
    return isinstance(policy, MixturePolicy) and policy.per == "episode"


def _mixed(fn, policy: MixturePolicy, *args, **kwargs) -> np.ndarray:
    """``fn`` of an episode-level mixture: :math:`\\sum_i w_i\\, \\mathrm{fn}(\\pi_i)`."""
    return sum(
        w * fn(args[0], c, *args[1:], **kwargs)
        for w, c in zip(policy.weights, policy.components, strict=True)
    )


def _policy_steps(mdp: TabularMDP, policy, horizon: int) -> np.ndarray:
    """The policy as ``horizon`` validated (S, A) matrices :math:`\\pi_0, \\dots, \\pi_{H-1}`.

    A stationary policy is repeated; a time-indexed one must have exactly ``horizon`` steps.
    """
    arr = np.asarray(getattr(policy, "matrix", policy))
    shape = (horizon, mdp.n_states, mdp.n_actions)
    if arr.ndim == 3:
        if arr.shape != shape:
            raise ValueError(
                f"a time-indexed policy needs shape {shape} (one slice per step of the horizon), "
                f"got {arr.shape}"
            )
        check_distribution_rows(arr, "policy")
        return arr
    return np.broadcast_to(as_policy_matrix(arr, mdp.n_states, mdp.n_actions), shape)


def state_distributions(mdp: TabularMDP, policy, horizon: int) -> np.ndarray:
    """Distributions :math:`d_0, \\dots, d_H` of the state at times :math:`0, \\dots, H`.

    Parameters
    ----------
    mdp : TabularMDP
    policy : array-like or policy object
        A stationary policy, (S,) actions or (S, A) probabilities, a time-indexed
        (H, S, A) array, or a tabular policy object (see the module's docstring).
    horizon : int
        Number of transitions :math:`H`.

    Returns
    -------
    ndarray, shape (horizon + 1, S)
        Each row sums to 1.
    """
    check_mdp(mdp)
    horizon = check_int(horizon, "horizon", minimum=0)
    if _per_episode(policy):
        return _mixed(state_distributions, policy, mdp, horizon)
    steps = _policy_steps(mdp, policy, horizon)
    PT = mdp.P.T.tocsr() if mdp.is_sparse else mdp.P.T  # (S, S*A): one mat-vec per step
    d = np.zeros((horizon + 1, mdp.n_states))
    d[0] = mdp.p0
    for t in range(horizon):
        # d_{t+1}(s') = sum_{s,a} d_t(s) pi_t(a|s) T(s'|s,a)
        d[t + 1] = PT @ (d[t][:, None] * steps[t]).ravel()
    return d


def reach_probabilities(mdp: TabularMDP, policy, targets: np.ndarray, horizon: int) -> np.ndarray:
    """Probability of having entered a target state by time t, for t = 0..horizon.

    The forward pass of :func:`state_distributions` on a copy of the model in which the
    targets are absorbing: once the chain enters one it stays, so the mass on the targets
    at time t is :math:`P(\\exists\\, u \\le t: s_u \\in \\text{targets})`. Chapter 0 uses it
    for "has the learner left the states the demonstrations cover?".

    Parameters
    ----------
    targets : ndarray of bool, shape (S,)
        The states to reach.

    Returns
    -------
    ndarray, shape (horizon + 1,), non-decreasing
    """
    check_mdp(mdp)
    targets = np.asarray(targets, dtype=bool)
    if targets.shape != (mdp.n_states,):
        raise ValueError(
            f"targets must be a boolean mask of shape ({mdp.n_states},), got {targets.shape}"
        )
    rows = np.repeat(targets, mdp.n_actions)  # the (s, a) rows that leave a target state
    P = sp.csr_matrix(mdp.P)
    loops = sp.csr_matrix(
        (
            np.ones(rows.sum()),
            (np.flatnonzero(rows), np.repeat(np.flatnonzero(targets), mdp.n_actions)),
        ),
        shape=P.shape,
    )
    absorbing = TabularMDP(sp.diags((~rows).astype(float)) @ P + loops, mdp.R, mdp.gamma, mdp.p0)
    return state_distributions(absorbing, policy, horizon)[:, targets].sum(axis=1)


def occupancy(mdp: TabularMDP, policy, horizon: int | None = None) -> np.ndarray:
    """Discounted state occupancy :math:`\\rho_\\pi(s) = \\sum_t \\gamma^t P(s_t = s)`.

    Infinite horizon: the linear solve :math:`\\rho = (I - \\gamma P_\\pi^\\top)^{-1} p_0`
    (total mass :math:`1/(1-\\gamma)`). With ``horizon`` :math:`H`: the forward pass
    summed over :math:`t = 0..H`, for a stationary or time-indexed (H, S, A) policy (total
    mass :math:`(1-\\gamma^{H+1})/(1-\\gamma)`, or :math:`H + 1` for :math:`\\gamma = 1`).
    Chapters 4–5 turn it into feature expectations.
    """
    check_mdp(mdp)
    horizon = check_optional_int(horizon, "horizon", minimum=0)
    if _per_episode(policy):
        return _mixed(occupancy, policy, mdp, horizon)
    if horizon is not None:
        # D_0..D_H (a time-indexed policy acts at t = 0..H-1)
        return (mdp.gamma ** np.arange(horizon + 1)) @ state_distributions(mdp, policy, horizon)
    import scipy.sparse.linalg as spla

    pi = as_policy_matrix(getattr(policy, "matrix", policy), mdp.n_states, mdp.n_actions)
    P_pi = mdp.policy_transitions(pi)
    if sp.issparse(P_pi):
        return spla.spsolve(
            (sp.identity(mdp.n_states, format="csc") - mdp.gamma * P_pi.T).tocsc(), mdp.p0
        )
    return np.linalg.solve(np.eye(mdp.n_states) - mdp.gamma * P_pi.T, mdp.p0)


def feature_expectations(
    mdp: TabularMDP, policy, features: np.ndarray, horizon: int | None = None
) -> np.ndarray:
    """Exact discounted feature expectations :math:`\\mu_\\pi` of a policy: the one implementation.

    .. math::
        \\mu_\\pi = \\mathbb E_\\pi\\Big[\\sum_t \\gamma^t \\beta(s_t, a_t)\\Big]
        = \\sum_t \\gamma^t \\sum_{s, a} d_t(s)\\, \\pi_t(a \\mid s)\\, \\beta(s, a).

    ``features`` are state features :math:`\\beta(s)`, shape (S, k), or state-action features
    :math:`\\beta(s, a)`, shape (S, A, k). Infinite horizon: :math:`\\sum_{t \\ge 0}`, through
    :func:`occupancy` (a stationary policy). With ``horizon`` :math:`H`: the :math:`H` pairs of
    an :math:`H`-step trajectory, :math:`t = 0..H-1` (the state reached after the last action
    is not counted, unlike :func:`occupancy`, which sums :math:`t = 0..H`), for a stationary
    or time-indexed (H, S, A) policy. Either way it is the expectation of
    :func:`ilcourse.data.empirical_feature_expectations` over demonstrations of the same length
    that no terminal state cuts short (chapters 4–5 and 7; the tests compare the two).

    Returns
    -------
    ndarray, shape (k,)
    """
    F = as_finite_array(features, "features", ndim=(2, 3))
    S, A = check_mdp(mdp).n_states, mdp.n_actions
    horizon = check_optional_int(horizon, "horizon")
    if not (F.ndim == 2 and F.shape[0] == S) and not (F.ndim == 3 and F.shape[:2] == (S, A)):
        raise ValueError(f"features must have shape ({S}, k) or ({S}, {A}, k), got {F.shape}")
    if _per_episode(policy):
        return _mixed(feature_expectations, policy, mdp, F, horizon)
    if horizon is None:
        rho = occupancy(mdp, policy)
        if F.ndim == 2:
            return rho @ F
        pi = as_policy_matrix(getattr(policy, "matrix", policy), S, A)
        return np.einsum("s,sa,sak->k", rho, pi, F)
    d = state_distributions(mdp, policy, horizon)[:-1]  # D_0..D_{H-1}: where the H actions happen
    weights = mdp.gamma ** np.arange(horizon)
    if F.ndim == 2:
        return weights @ d @ F
    return np.einsum("t,ts,tsa,sak->k", weights, d, _policy_steps(mdp, policy, horizon), F)
