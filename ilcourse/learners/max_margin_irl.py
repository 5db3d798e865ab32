"""Max-margin inverse RL by constraint generation (chapter 4; Abbeel & Ng 2004).

The book's form is Kochenderfer et al.'s Algorithm 18.4. Assume a linear reward
:math:`R_\\phi(s) = \\phi^\\top \\beta(s)` and let :math:`\\mu_i` be the feature expectations of
the competitor policies found so far. Alternate:

1. given the competitors, choose :math:`\\phi` so the expert beats all of them by the
   largest margin (a convex program, solved with cvxpy);
2. given :math:`\\phi`, find the best competitor: solve the MDP for :math:`R_\\phi` (the
   ``solver``) and add its :math:`\\mu`.

Two forms of step 1:

* ``form="book"``: maximise :math:`t` subject to :math:`\\|\\phi\\|_2 \\le 1`,
  :math:`\\phi^\\top \\mu_E \\ge \\phi^\\top \\mu_i + t` for every :math:`i` (and
  :math:`\\phi \\ge 0` with ``nonneg=True``, as in the book; Abbeel & Ng have no sign
  constraint). Stop when the margin :math:`t \\le \\epsilon`.
* ``form="soft"``: a soft-margin SVM, as common implementations write step 1: minimise
  :math:`\\|\\phi\\|_2^2 + C \\sum_i \\xi_i` subject to
  :math:`\\phi^\\top (\\mu_E - \\mu_i) \\ge 1 - \\xi_i`, :math:`\\xi_i \\ge 0`. Stop when the
  geometric margin :math:`\\min_i \\hat\\phi^\\top (\\mu_E - \\mu_i)`, with
  :math:`\\hat\\phi = \\phi / \\|\\phi\\|`, is at most :math:`\\epsilon`.

The returned policy is a *mixture* of the competitors, one drawn per episode
(:class:`~ilcourse.policies.MixturePolicy`), with weights :math:`\\lambda` on the simplex
chosen to carry the stopping guarantee of the form used (:func:`mixture_weights`): without a
sign constraint (and in the soft form) they minimise :math:`\\|\\mu_E - \\sum_i \\lambda_i
\\mu_i\\|_2`, the distance the margin then equals; with ``nonneg=True`` they minimise
:math:`\\|(\\mu_E - \\sum_i \\lambda_i \\mu_i)_+\\|_2`, the quantity the margin then equals, so
the mixture is within :math:`\\epsilon` of the expert's value for every reward with
:math:`\\phi \\ge 0`, :math:`\\|\\phi\\|_2 \\le 1`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import as_finite_array, check_callable, check_choice, check_int, check_real
from ..data import as_demonstrations, empirical_feature_expectations
from ..policies import MixturePolicy, TabularPolicy

FORMS = ("book", "soft")


@dataclass
class MaxMarginResult:
    """What max-margin IRL learned.

    Attributes
    ----------
    policy : MixturePolicy
        The competitors mixed per episode with the weights :math:`\\lambda`
        (``policy.components``, ``policy.weights``).
    reward : ndarray
        :math:`R_\\phi = \\beta \\phi`, shape (S,) for state features, (S, A) for state-action
        ones; ``phi`` itself when the learner was given no features (:func:`max_margin_irl`
        with a bare solver).
    phi : ndarray, shape (k,)
        The weights of the last margin step.
    mu_E : ndarray, shape (k,)
        The expert's feature expectations.
    mu_mix : ndarray, shape (k,)
        The mixture's feature expectations :math:`\\sum_i \\lambda_i \\mu_i`.
    history : list of dict
        One record per iteration :math:`i = 0, 1, \\dots`: ``"iteration"``, ``"mu"`` (the
        feature expectations of competitor :math:`i`, the opening one for :math:`i = 0`),
        ``"margin"`` (of the margin step over competitors :math:`0..i`) and ``"phi"`` (its
        weights).
    """

    policy: MixturePolicy
    reward: np.ndarray
    phi: np.ndarray
    mu_E: np.ndarray
    mu_mix: np.ndarray
    history: list[dict[str, Any]] = field(default_factory=list)


def max_margin(
    demos,
    mdp,
    features,
    *,
    form: str = "book",
    eps: float = 1e-3,
    nonneg: bool = True,
    C: float = 1.0,
    n_iters: int = 10,
    mu_E: np.ndarray | None = None,
) -> MaxMarginResult:
    """Max-margin IRL on a tabular MDP, from demonstrations (the learner of the contract).

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        The expert's trajectories; :math:`\\hat\\mu_E` is their discounted feature counts at
        the model's :math:`\\gamma` (ignored, and may be None, if ``mu_E`` is given).
    mdp : TabularMDP
        The dynamics, :math:`\\gamma` and :math:`p_0` (infinite horizon; its reward is unused).
    features : ndarray, shape (S, k) or (S, A, k)
        The features :math:`\\beta`.
    form, eps, nonneg, C, n_iters
        As in :func:`max_margin_irl`.
    mu_E : ndarray, shape (k,), optional
        The expert's feature expectations, if known exactly.

    Returns
    -------
    MaxMarginResult
        With ``reward`` :math:`= \\beta\\phi` and competitors found by :func:`tabular_solver`.

    Raises
    ------
    ValueError, TypeError
        As :func:`tabular_solver` (``mdp``, ``features``) and :func:`max_margin_irl` (the
        settings and ``mu_E``).
    """
    solver = tabular_solver(mdp, features)
    F = np.asarray(features, dtype=float)
    if mu_E is None:
        mu_E = empirical_feature_expectations(as_demonstrations(demos), F, mdp.gamma)
    return max_margin_irl(
        mu_E,
        solver,
        F.shape[-1],
        C,
        n_iters,
        form=form,
        eps=eps,
        nonneg=nonneg,
        features=F,
    )


def max_margin_irl(
    mu_E,
    solver: Callable,
    n_features: int,
    C: float = 1.0,
    n_iters: int = 10,
    *,
    form: str = "book",
    eps: float = 1e-3,
    nonneg: bool = True,
    features: np.ndarray | None = None,
) -> MaxMarginResult:
    """Max-margin IRL from the expert's feature expectations and a planner (the book's call).

    Parameters
    ----------
    mu_E : ndarray, shape (k,)
        The expert's feature expectations.
    solver : callable
        ``solver(phi) -> (policy, mu_pi)``: an optimal policy for :math:`R_\\phi` (anything
        :func:`~ilcourse.policies.as_policy` accepts) and its feature expectations
        (:func:`tabular_solver` builds one for a tabular MDP).
    n_features : int
    C : float
        Slack penalty of the soft form, > 0.
    n_iters : int
        Maximum number of competitors to generate after the opening one (the optimal policy
        of the uniform weights), at least 1; every competitor is followed by a margin step.
    form : {"book", "soft"}
    eps : float
        Stopping threshold on the margin. A negative one never stops the book form early
        (its margin is at least 0): it then generates all ``n_iters`` competitors.
    nonneg : bool
        Constrain :math:`\\phi \\ge 0` in the book form (the book's choice). Without it (Abbeel
        & Ng) the margin equals the distance from :math:`\\mu_E` to the competitors' convex hull;
        with it, the distance to the points some mixture dominates feature by feature.
    features : ndarray, optional
        The features behind ``solver``, only to report ``reward`` :math:`= \\beta\\phi`
        (without them ``reward`` is ``phi``).

    Returns
    -------
    MaxMarginResult

    Raises
    ------
    ValueError
        If ``form`` is unknown, ``mu_E`` (or ``features``) is not finite or does not have
        ``n_features`` entries, ``n_features`` or ``n_iters`` is below 1, ``C`` is not
        positive, ``eps`` not finite, or the solver returns a ``mu`` of another shape or
        not finite.
    TypeError
        If a count is not an integer, ``C`` or ``eps`` not a number, ``solver`` not callable.
    """
    import cvxpy as cp

    mu_E, features = _check_inputs(mu_E, solver, n_features, C, n_iters, form, eps, features)
    phi = np.ones(n_features) / np.sqrt(n_features)  # the opening competitor's weights
    policies, history = [], []
    for i in range(n_iters + 1):
        policy, mu = solver(phi)
        policies.append(policy)
        history.append({"iteration": i, "mu": _solver_mu(mu, n_features, i)})
        mus = np.array([h["mu"] for h in history])
        phi, margin = _margin_step(cp, mu_E, mus, form, C, nonneg)
        if form == "soft":  # the geometric margin of the learned direction over the competitors
            margin = float(np.min((mu_E[None, :] - mus) @ phi) / max(np.linalg.norm(phi), 1e-12))
        history[-1] |= {"margin": margin, "phi": phi}
        if margin <= eps:
            break
    lam, mu_mix = mixture_weights(mu_E, mus, nonneg=nonneg and form == "book")
    reward = phi if features is None else features @ phi
    return MaxMarginResult(
        MixturePolicy(policies, lam, per="episode"), reward, phi, mu_E, mu_mix, history
    )


def _check_inputs(mu_E, solver, n_features, C, n_iters, form, eps, features):
    """:func:`max_margin_irl`'s arguments checked; ``mu_E`` and ``features`` as float arrays."""
    check_choice(form, "form", FORMS)
    check_callable(solver, "solver")
    check_int(n_features, "n_features")
    mu_E = as_finite_array(mu_E, "mu_E")
    if mu_E.shape != (n_features,):
        raise ValueError(f"mu_E must have shape ({n_features},) (n_features), got {mu_E.shape}")
    check_real(C, "C", low=0.0, low_open=True)
    check_int(n_iters, "n_iters")
    check_real(eps, "eps")
    if features is not None:
        features = as_finite_array(features, "features")
        if features.shape[-1:] != (n_features,):
            raise ValueError(
                f"features must have n_features = {n_features} columns, got shape {features.shape}"
            )
    return mu_E, features


def _solver_mu(mu, n_features: int, i: int) -> np.ndarray:
    """The competitor's feature expectations the solver returned at iteration ``i``, checked."""
    mu = as_finite_array(mu, f"the solver's mu at iteration {i}")
    if mu.shape != (n_features,):
        raise ValueError(
            f"the solver's mu at iteration {i} must have shape ({n_features},), got {mu.shape}"
        )
    return mu


def _margin_step(
    cp, mu_E: np.ndarray, mus: np.ndarray, form: str, C: float, nonneg: bool
) -> tuple[np.ndarray, float]:
    k = len(mu_E)
    phi = cp.Variable(k, nonneg=nonneg and form == "book")
    gaps = (mu_E[None, :] - mus) @ phi
    if form == "book":
        t = cp.Variable()
        problem = cp.Problem(cp.Maximize(t), [cp.norm(phi, 2) <= 1, gaps >= t])
        problem.solve()
        return np.asarray(phi.value, dtype=float), float(t.value)
    xi = cp.Variable(len(mus), nonneg=True)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(phi) + C * cp.sum(xi)), [gaps >= 1 - xi])
    problem.solve()
    return np.asarray(phi.value, dtype=float), float("nan")


def mixture_weights(
    mu_E: np.ndarray, mus: np.ndarray, *, nonneg: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """Weights :math:`\\lambda` on the simplex for the competitors' mixture, and its :math:`\\mu`.

    ``nonneg=False``: :math:`\\arg\\min_\\lambda \\|\\mu_E - \\sum_i \\lambda_i \\mu_i\\|_2`, the
    projection onto the competitors' convex hull. ``nonneg=True``:
    :math:`\\arg\\min_\\lambda \\|(\\mu_E - \\sum_i \\lambda_i \\mu_i)_+\\|_2`, which only counts
    the features on which the mixture falls short of the expert (the margin of the book form
    with :math:`\\phi \\ge 0`). When several weights reach that minimum, any of them carries the
    guarantee.

    Raises
    ------
    ValueError
        If ``mu_E`` is not a finite vector (k,), or ``mus`` not a finite non-empty (n, k) array.
    """
    import cvxpy as cp

    mu_E, mus = _check_mus(mu_E, mus)
    lam = cp.Variable(len(mus), nonneg=True)
    gap = mu_E - mus.T @ lam
    # The norm (a second-order cone) has the same minimiser as its square and is better
    # conditioned when feature expectations are large (they scale like 1 / (1 - gamma)).
    cp.Problem(cp.Minimize(cp.norm(cp.pos(gap) if nonneg else gap, 2)), [cp.sum(lam) == 1]).solve(
        solver=cp.CLARABEL
    )
    weights = np.clip(np.asarray(lam.value, dtype=float), 0, None)
    weights /= weights.sum()
    return weights, mus.T @ weights


def positive_part_distance(mu_E: np.ndarray, mus: np.ndarray) -> float:
    """:math:`\\min_\\lambda \\|(\\mu_E - \\sum_i \\lambda_i \\mu_i)_+\\|_2`.

    The distance from :math:`\\mu_E` to the points that some mixture dominates feature by feature.
    ``mu_E`` (k,) and ``mus`` (n, k) are checked as in :func:`mixture_weights`.
    """
    mix = mixture_weights(mu_E, mus, nonneg=True)[1]
    return float(np.linalg.norm(np.clip(mu_E - mix, 0, None)))


def _check_mus(mu_E, mus) -> tuple[np.ndarray, np.ndarray]:
    """``mu_E`` (k,) and the competitors' ``mus`` (n, k), as finite float arrays."""
    mu_E = as_finite_array(mu_E, "mu_E", ndim=1)
    mus = as_finite_array(mus, "mus", ndim=2)
    if mus.shape[0] == 0 or mus.shape[1] != len(mu_E):
        raise ValueError(
            f"mus must have shape (n, {len(mu_E)}) with n >= 1 (one row per competitor, "
            f"as many columns as mu_E), got {mus.shape}"
        )
    return mu_E, mus


def tabular_solver(mdp, features: np.ndarray) -> Callable:
    """``phi -> (policy, mu)`` for a tabular MDP: plan on :math:`R = \\beta\\phi`, exact ``mu``.

    ``features`` are state features (S, k) or state-action features (S, A, k); the planner is
    policy iteration and the policy a deterministic :class:`~ilcourse.policies.TabularPolicy`.

    Raises
    ------
    TypeError
        If ``mdp`` is not a :class:`~ilcourse.tabular.TabularMDP`.
    ValueError
        If ``features`` is not finite or its shape does not match the MDP's states (and actions).
    """
    from ..tabular import feature_expectations, policy_iteration
    from ..tabular.mdp import check_mdp

    check_mdp(mdp)
    F = as_finite_array(features, "features", ndim=(2, 3))
    S, A = mdp.n_states, mdp.n_actions
    if F.shape[0] != S or (F.ndim == 3 and F.shape[1] != A) or F.shape[-1] == 0:
        raise ValueError(
            f"features must have shape ({S}, k) or ({S}, {A}, k) with k >= 1, got {F.shape}"
        )

    def solve(phi):
        model = mdp.with_reward(F @ np.asarray(phi, dtype=float))
        policy = TabularPolicy(policy_iteration(model).policy, mdp.n_actions)
        return policy, feature_expectations(model, policy, F)

    return solve
