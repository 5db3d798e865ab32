"""Exact planning in a known tabular MDP: value iteration, policy iteration and policy evaluation.

Chapter 0 uses these to find the policy a hand-written reward really asks for; every
later chapter uses them to build experts, to score learners on the true reward and, in
inverse RL (chapters 4–5), as the inner solver.

Infinite horizon, discount :math:`\\gamma < 1`:

.. math::
    V^*(s) = \\max_a \\Big[ R(s,a) + \\gamma \\sum_{s'} T(s' \\mid s,a)\\, V^*(s') \\Big],
    \\qquad
    V^\\pi = (I - \\gamma P_\\pi)^{-1} r_\\pi,

with :math:`P_\\pi(s,s') = \\sum_a \\pi(a\\mid s) T(s'\\mid s,a)` and
:math:`r_\\pi(s) = \\sum_a \\pi(a\\mid s) R(s,a)`.

Finite horizon :math:`H` (``mdp.horizon``): backward induction from :math:`V_H = 0`,
giving time-indexed values :math:`V_t` for :math:`t = 0, \\dots, H` and a time-indexed
policy :math:`\\pi_t` for :math:`t = 0, \\dots, H-1`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._validation import as_finite_array, check_int, check_real
from ..policies import MixturePolicy, as_policy_matrix
from .mdp import TabularMDP, check_mdp


@dataclass(frozen=True)
class PlanningResult:
    """Values and a greedy policy.

    Attributes
    ----------
    V : ndarray, shape (S,) or, for a finite horizon, (H + 1, S)
        State values (time-indexed for a finite horizon; ``V[H] == 0``).
    Q : ndarray, shape (S, A) or (H, S, A)
        Action values.
    policy : ndarray of int, shape (S,) or (H, S)
        A greedy deterministic policy (ties broken towards the lowest action index).
    n_iters : int
        Bellman backups performed.
    residual : float
        Final Bellman residual :math:`\\max_s |(\\mathcal B V)(s) - V(s)|` (0 for backward
        induction).
    """

    V: np.ndarray
    Q: np.ndarray
    policy: np.ndarray
    n_iters: int
    residual: float


def bellman_residual(mdp: TabularMDP, V: np.ndarray) -> float:
    """Sup-norm Bellman optimality residual :math:`\\| \\max_a Q_V(\\cdot, a) - V \\|_\\infty`."""
    check_mdp(mdp)
    V = as_finite_array(V, "V", ndim=1)
    if V.shape != (mdp.n_states,):
        raise ValueError(f"V must have shape ({mdp.n_states},), got {V.shape}")
    return float(np.max(np.abs(mdp.q_values(V).max(axis=1) - V)))


def value_iteration(mdp: TabularMDP, tol: float = 1e-8, max_iters: int = 100_000) -> PlanningResult:
    """Optimal values and a greedy optimal policy (Bellman optimality backups).

    For an infinite-horizon MDP, iterate :math:`V \\leftarrow \\max_a [R + \\gamma T V]` until the
    Bellman residual is below ``tol``; the greedy policy is then within
    :math:`2\\gamma\\,\\mathrm{tol}/(1-\\gamma)` of optimal. For a finite horizon, run exact
    backward induction (``tol`` and ``max_iters`` are unused).

    Parameters
    ----------
    mdp : TabularMDP
        The model (dense or sparse transitions).
    tol : float
        Stop when :math:`\\|\\mathcal B V - V\\|_\\infty <` ``tol``.
    max_iters : int
        Safety cap on the number of backups; reaching it raises.

    Returns
    -------
    PlanningResult

    Raises
    ------
    TypeError, ValueError
        If ``mdp`` is not a :class:`TabularMDP`, ``tol`` is not a positive number or
        ``max_iters`` not a positive integer.
    """
    check_mdp(mdp)
    tol = check_real(tol, "tol", low=0.0, low_open=True)
    max_iters = check_int(max_iters, "max_iters")
    if mdp.horizon is not None:
        return _backward_induction(mdp)
    V = np.zeros(mdp.n_states)
    for n in range(1, max_iters + 1):
        Q = mdp.q_values(V)
        V_new = Q.max(axis=1)
        residual = float(np.max(np.abs(V_new - V)))
        V = V_new
        if residual < tol:
            Q = mdp.q_values(V)
            return PlanningResult(V, Q, Q.argmax(axis=1), n, bellman_residual(mdp, V))
    raise RuntimeError(
        f"value_iteration did not reach tol={tol} in max_iters={max_iters} backups "
        f"(residual {residual:.3g})"
    )


def policy_iteration(mdp: TabularMDP, max_iters: int = 1_000) -> PlanningResult:
    """Optimal values and policy by policy iteration (infinite horizon).

    Alternate exact evaluation :math:`V^{\\pi_k} = (I - \\gamma P_{\\pi_k})^{-1} r_{\\pi_k}` and
    greedy improvement :math:`\\pi_{k+1}(s) = \\arg\\max_a Q^{\\pi_k}(s, a)`, keeping the current
    action wherever it is already greedy (so ties cannot make it cycle), until the policy
    is stable; it is then optimal. With :math:`\\gamma` near 1 this needs far fewer passes
    than value iteration (each a sparse LU solve), which is why inverse RL's inner solver
    (chapter 4) uses it.

    Returns
    -------
    PlanningResult
        ``n_iters`` counts policy evaluations; ``policy`` breaks ties towards the lowest
        action index, as :func:`value_iteration` does.
    """
    check_mdp(mdp)
    max_iters = check_int(max_iters, "max_iters")
    if mdp.horizon is not None:
        raise ValueError(
            "policy_iteration needs an infinite-horizon mdp (horizon=None); "
            "use value_iteration for a finite horizon"
        )
    S = mdp.n_states
    policy = np.zeros(S, dtype=int)
    for n in range(1, max_iters + 1):
        V = policy_evaluation(mdp, policy)
        Q = mdp.q_values(V)
        best = Q.max(axis=1)
        current = Q[np.arange(S), policy]
        improvable = current < best - 1e-12 * np.maximum(1.0, np.abs(best))
        if not improvable.any():
            return PlanningResult(V, Q, _lowest_greedy(Q, best), n, bellman_residual(mdp, V))
        policy = np.where(improvable, Q.argmax(axis=1), policy)
    raise RuntimeError(f"policy_iteration did not converge in max_iters={max_iters} evaluations")


def _lowest_greedy(Q: np.ndarray, best: np.ndarray) -> np.ndarray:
    """The lowest-index action within rounding of the maximum in each row."""
    return np.argmax(Q >= (best - 1e-12 * np.maximum(1.0, np.abs(best)))[:, None], axis=1)


def _backward_induction(mdp: TabularMDP) -> PlanningResult:
    H, S, A = mdp.horizon, mdp.n_states, mdp.n_actions
    V = np.zeros((H + 1, S))
    Q = np.zeros((H, S, A))
    for t in range(H - 1, -1, -1):
        Q[t] = mdp.q_values(V[t + 1])
        V[t] = Q[t].max(axis=1)
    return PlanningResult(V, Q, Q.argmax(axis=2), H, 0.0)


def policy_evaluation(mdp: TabularMDP, policy) -> np.ndarray:
    """Exact value :math:`V^\\pi` of a policy.

    Infinite horizon: solve the linear system :math:`(I - \\gamma P_\\pi) V = r_\\pi`
    (a sparse LU solve when the transitions are sparse). Finite horizon: backward
    recursion :math:`V_t = r_{\\pi_t} + \\gamma P_{\\pi_t} V_{t+1}`, :math:`V_H = 0`.

    Parameters
    ----------
    mdp : TabularMDP
    policy : array-like or policy object
        Deterministic actions (S,), a stochastic matrix (S, A), or for a finite horizon a
        time-indexed (H, S) / (H, S, A) policy; or a tabular policy object (a
        ``TabularPolicy`` or ``TimeIndexedPolicy``: its ``.matrix``; a ``MixturePolicy``: per
        step its mixed ``.matrix``, per episode the weighted values of its components).

    Returns
    -------
    ndarray, shape (S,) or, for a finite horizon, (H + 1, S)
    """
    check_mdp(mdp)
    if isinstance(policy, MixturePolicy) and policy.per == "episode":
        return sum(
            w * policy_evaluation(mdp, c)
            for w, c in zip(policy.weights, policy.components, strict=True)
        )
    policy = getattr(policy, "matrix", policy)
    if mdp.horizon is not None:
        return _finite_horizon_evaluation(mdp, policy)
    pi = as_policy_matrix(policy, mdp.n_states, mdp.n_actions)
    r_pi = np.sum(pi * mdp.R, axis=1)
    P_pi = mdp.policy_transitions(pi)
    if sp.issparse(P_pi):
        system = (sp.identity(mdp.n_states, format="csc") - mdp.gamma * P_pi).tocsc()
        return spla.spsolve(system, r_pi)
    return np.linalg.solve(np.eye(mdp.n_states) - mdp.gamma * P_pi, r_pi)


def _finite_horizon_evaluation(mdp: TabularMDP, policy) -> np.ndarray:
    H, S, A = mdp.horizon, mdp.n_states, mdp.n_actions
    arr = np.asarray(policy)
    time_indexed = arr.ndim == 3 or (arr.ndim == 2 and np.issubdtype(arr.dtype, np.integer))
    if time_indexed and arr.shape[0] != H:
        raise ValueError(
            f"a time-indexed policy must have {H} (the horizon) rows on axis 0, "
            f"got shape {arr.shape}"
        )
    V = np.zeros((H + 1, S))
    for t in range(H - 1, -1, -1):
        pi_t = as_policy_matrix(arr[t] if time_indexed else arr, S, A)
        V[t] = np.sum(pi_t * mdp.q_values(V[t + 1]), axis=1)
    return V


def policy_return(mdp: TabularMDP, policy) -> float:
    """Expected return from the initial distribution, :math:`\\sum_s p_0(s) V^\\pi(s)`.

    For a finite horizon, :math:`\\sum_s p_0(s) V^\\pi_0(s)`. ``policy`` as in
    :func:`policy_evaluation`.
    """
    V = policy_evaluation(mdp, policy)
    return float(mdp.p0 @ (V[0] if mdp.horizon is not None else V))
