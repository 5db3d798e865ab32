"""Maximum (causal) entropy inverse RL (chapter 5; Ziebart et al. 2008, 2010).

Among all behaviours that match the expert's feature expectations, choose the one of
maximum (causal) entropy. With a linear reward :math:`R_\\phi(s, a) = \\phi^\\top \\beta(s, a)`
it is the soft-optimal policy of :math:`R_\\phi`
(:func:`~ilcourse.tabular.soft.soft_value_iteration`), and :math:`\\phi` maximises the concave
dual :math:`\\phi^\\top\\mu_E - \\mathbb E_{p_0}[V_0]` (the demonstrations' log-likelihood for
deterministic dynamics, its expectation over the dynamics otherwise), whose gradient is the
feature-matching residual

.. math::
    \\nabla_\\phi \\mathcal L = \\mu_E - \\mathbb E_{\\pi_\\phi}[\\mu], \\qquad
    \\mu = \\sum_t \\gamma^t \\beta(s_t, a_t).

Each step runs the soft backward pass and the forward pass of
:func:`~ilcourse.tabular.feature_expectations`, then moves :math:`\\phi` by ``lr`` times the
residual; the loop stops when the residual's largest entry falls below ``tol``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import (
    as_finite_array,
    check_index_array,
    check_int,
    check_nonempty,
    check_real,
)
from ..data import as_demonstrations, empirical_feature_expectations
from ..policies import TabularPolicy, TimeIndexedPolicy
from ..tabular import TabularMDP, feature_expectations, soft_value_iteration


@dataclass
class MaxEntResult:
    """What :func:`maxent_irl` learned: ``reward``, ``policy`` and ``phi`` belong to one ``phi``.

    Attributes
    ----------
    policy : TabularPolicy or TimeIndexedPolicy
        The soft-optimal policy of ``reward`` (time-indexed with a finite horizon).
    reward : ndarray, shape (S, A)
        :math:`R_\\phi(s, a) = \\phi^\\top \\beta(s, a)`.
    phi : ndarray, shape (k,)
        The learned weights.
    mu_E : ndarray, shape (k,)
        The expert's feature expectations that were matched.
    history : list of dict
        One record per soft pass: ``"iteration"`` :math:`k` (the weights after :math:`k`
        gradient steps, 0 for the starting weights) and ``"residual"``
        (:math:`\\|\\mu_E - \\mathbb E_{\\pi_\\phi}[\\mu]\\|_\\infty` at those weights). The last
        record belongs to ``phi``; a run that stops at ``n_iters`` has ``n_iters + 1`` records.
    """

    policy: TabularPolicy | TimeIndexedPolicy
    reward: np.ndarray
    phi: np.ndarray
    mu_E: np.ndarray
    history: list[dict[str, Any]] = field(default_factory=list)


def feature_tensor(features, n_states: int, n_actions: int) -> np.ndarray:
    """State-action features as an array (S, A, k).

    ``features`` is a callable ``features(s, a)``, state features (S, k) (repeated over the
    actions) or state-action features (S, A, k).

    Raises
    ------
    ValueError
        If the features are not finite, have no column, or have another shape (a callable:
        return vectors of different lengths); ``n_states`` or ``n_actions`` is below 1.
    TypeError
        If ``n_states`` or ``n_actions`` is not an integer.
    """
    check_int(n_states, "n_states")
    check_int(n_actions, "n_actions")
    if callable(features):
        rows = [
            [np.asarray(features(s, a), dtype=float) for a in range(n_actions)]
            for s in range(n_states)
        ]
        shapes = sorted({row.shape for per_state in rows for row in per_state})
        if len(shapes) != 1 or len(shapes[0]) != 1 or shapes[0] == (0,):
            raise ValueError(
                f"features(s, a) must return vectors of one length k >= 1, got shapes {shapes[:3]}"
            )
        return as_finite_array(np.array(rows), "features(s, a)")
    F = as_finite_array(features, "features")
    if F.shape[-1:] == (0,):
        raise ValueError(f"features must have at least one column, got shape {F.shape}")
    if F.ndim == 2 and F.shape[0] == n_states:
        return np.repeat(F[:, None, :], n_actions, axis=1)
    if F.ndim == 3 and F.shape[:2] == (n_states, n_actions):
        return F
    raise ValueError(
        f"features must be a callable (s, a), (S, k) or (S, A, k) with S={n_states}, "
        f"A={n_actions}; got shape {F.shape}"
    )


def maxent_irl(
    demos,
    T,
    features,
    gamma: float = 0.99,
    lr: float = 0.01,
    n_iters: int = 100,
    *,
    horizon: int | None = None,
    tol: float = 1e-3,
    mu_E: np.ndarray | None = None,
    p0=None,
    phi0: np.ndarray | None = None,
) -> MaxEntResult:
    """Maximum-entropy IRL by gradient ascent on the demonstrations' log-likelihood.

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        Expert trajectories over integer states, e.g. a list of trajectories of (s, a) pairs
        (ignored, and may be None, if ``mu_E`` is given).
    T : ndarray (S, A, S), scipy.sparse (S * A, S), or TabularMDP
        Dynamics (a TabularMDP also gives ``p0``, which must be the demonstrations' start
        distribution).
    features : callable (s, a) -> features, or ndarray (S, k) / (S, A, k)
        The features :math:`\\beta`.
    gamma, lr : float
        Discount in (0, 1] (1 needs a ``horizon``) and step size, at least 0.
    n_iters : int
        Maximum number of gradient steps, at least 0. Every step is preceded by a soft pass
        at the current weights, and one more pass evaluates the final weights, so ``reward``,
        ``policy`` and the last residual belong to the returned ``phi`` (``n_iters = 0``:
        the starting weights, evaluated).
    horizon : int, optional
        Finite horizon (the demonstrations' length): a time-indexed soft policy.
    tol : float
        Stop when :math:`\\|\\mu_E - \\mathbb E_\\pi[\\mu]\\|_\\infty <` ``tol`` (at least 0;
        0 never stops early).
    mu_E : ndarray, optional
        The expert's feature expectations, if known exactly.
    p0 : ndarray, optional
        Start distribution when ``T`` is a bare transition array.
    phi0 : ndarray, shape (k,), optional
        Starting weights (default 0). The objective is concave in :math:`\\phi` and its
        maximum-entropy policy is unique on the states it visits, so the policy approached
        there does not depend on them (chapter 5 checks this); the weights do.

    Returns
    -------
    MaxEntResult

    Raises
    ------
    ValueError
        If ``gamma`` lies outside (0, 1], ``lr`` or ``tol`` is negative or not finite,
        ``n_iters`` is negative, ``mu_E`` or ``phi0`` is not finite or has not one entry per
        feature, or the features or dynamics are malformed (:func:`feature_tensor`,
        :class:`~ilcourse.tabular.TabularMDP`).
    TypeError
        If a number or a count has the wrong type.
    """
    check_real(lr, "lr", low=0.0)
    check_int(n_iters, "n_iters", minimum=0)
    check_real(tol, "tol", low=0.0)
    T, model = _dynamics(T, gamma, p0, horizon)
    F = feature_tensor(features, model.n_states, model.n_actions)
    if mu_E is None:
        mu_E = empirical_feature_expectations(as_demonstrations(demos), F, gamma)
    mu_E = as_finite_array(mu_E, "mu_E", ndim=1)
    phi = np.zeros(F.shape[2]) if phi0 is None else as_finite_array(phi0, "phi0", ndim=1).copy()
    for name, value in (("phi0", phi), ("mu_E", mu_E)):
        if value.shape != (F.shape[2],):
            raise ValueError(
                f"{name} must have shape ({F.shape[2]},) (one entry per feature), got {value.shape}"
            )
    history, V = [], None
    for k in range(n_iters + 1):
        R = F @ phi
        soft = soft_value_iteration(
            R, T, gamma=gamma, horizon=horizon, n_iters=10_000, tol=1e-10, p0=model.p0, V0=V
        )
        V = soft.V if horizon is None else None  # warm start: the next reward is close to this one
        grad = mu_E - feature_expectations(model, soft.policy, F, horizon)
        history.append({"iteration": k, "residual": float(np.max(np.abs(grad)))})
        if history[-1]["residual"] < tol or k == n_iters:
            break
        phi = phi + lr * grad
    return MaxEntResult(soft.as_policy(), R, phi, mu_E, history)


def maxent_log_likelihood(
    phi, demos, T, features, gamma: float = 1.0, horizon: int | None = None, p0=None
) -> float:
    """Mean log-likelihood of the demonstrations under the soft policy of :math:`R_\\phi`.

    .. math::
        \\frac1m \\sum_\\tau \\sum_t \\log \\pi_\\phi(a_t \\mid s_t).

    Its gradient with respect to ``phi`` is the residual of :func:`maxent_irl` (for
    ``gamma = 1`` and a finite horizon; the tests check it by finite differences).

    Raises
    ------
    ValueError, TypeError
        As :func:`maxent_irl`; and if ``phi`` is not a finite vector with one entry per
        feature, or a demonstration has a state or an action out of range or is longer
        than ``horizon``.
    """
    T, model = _dynamics(T, gamma, p0, horizon)
    F = feature_tensor(features, model.n_states, model.n_actions)
    phi = as_finite_array(phi, "phi")
    if phi.shape != (F.shape[2],):
        raise ValueError(
            f"phi must have shape ({F.shape[2]},) (one entry per feature), got {phi.shape}"
        )
    demos = check_nonempty(as_demonstrations(demos), "demos", "trajectory")
    check_index_array(demos.states, "demos states", model.n_states)
    check_index_array(demos.actions, "demos actions", model.n_actions)
    if horizon is not None and max(len(t) for t in demos) > horizon:
        raise ValueError(
            f"demos must be at most horizon = {horizon} steps long, "
            f"got one of {max(len(t) for t in demos)}"
        )
    soft = soft_value_iteration(
        F @ phi,
        T,
        gamma=gamma,
        horizon=horizon,
        n_iters=10_000,
        tol=1e-12,
        p0=model.p0,
    )
    total = 0.0
    for traj in demos:
        t = np.arange(len(traj))
        pi = (
            soft.policy[t, traj.states, traj.actions]
            if horizon is not None
            else soft.policy[traj.states, traj.actions]
        )
        total += float(np.log(pi).sum())
    return total / len(demos)


def _dynamics(T, gamma: float, p0, horizon: int | None):
    """The transitions as the solvers take them, and a validated model (zero reward) for the
    sizes, ``p0`` and the forward passes (which checks ``gamma`` and ``horizon``)."""
    if isinstance(T, TabularMDP):
        T, p0 = (T.P if T.is_sparse else T.dense_T()), T.p0
    shape = np.shape(T)
    if len(shape) not in (2, 3):
        raise ValueError(f"T must be (S, A, S), sparse (S * A, S) or a TabularMDP, got {shape}")
    n_states = shape[0] if len(shape) == 3 else shape[1]
    return T, TabularMDP(T, np.zeros(n_states), gamma=gamma, p0=p0, horizon=horizon)
