"""SMILe, stochastic mixing iterative learning (chapter 3; Ross & Bagnell 2010).

Instead of aggregating data, SMILe aggregates *policies*. In round :math:`k = 1, 2, \\dots`
it collects a **fresh** dataset while executing the current mixture, labels it with the
expert, trains a new component :math:`\\hat\\pi_k` on that dataset alone (here with a fresh call
of ``learner``, no warm start from the previous component), and mixes it in:

.. math::
    \\pi^{(k)} = (1-\\beta)^{k}\\, \\pi^* + \\beta \\sum_{i=1}^{k} (1-\\beta)^{i-1}\\, \\hat\\pi_i .

So round :math:`k` collects with the expert executed with probability
:math:`(1-\\beta)^{k-1}`, and the final policy drops the expert and renormalises:
component :math:`i` gets weight :math:`w_i \\propto (1-\\beta)^{i-1}`, the earliest
components (trained on the most expert-like states) weighing most. The book
(Kochenderfer et al., section 18.3) suggests :math:`\\beta \\approx d^{-3}` for horizon
:math:`d`; with a budget of a few rounds that keeps the expert in control throughout
(chapter 3's ``smile-book-beta``).

*Indexing.* We follow Ross & Bagnell's schedule (round :math:`k` collects with
:math:`\\pi^{(k-1)}`): rounds and components are numbered from 1 and weights fall with
:math:`i`, as in the book's weights. A common first implementation indexes from 0 and
gives weight :math:`(1-\\beta)^{n-1-k}` to component :math:`k`, which reverses the order:
the newest component would weigh most, although the earliest components, trained on the
most expert-like states, are the ones meant to weigh more.

*Mixing.* The mixture picks which component acts **at every step**, independently, with
probabilities equal to the weights (the expert too, while it is part of the mixture).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import check_callable, check_int, check_real
from ..data import Demonstrations, rollout_steps
from ..policies import MixturePolicy, as_policy
from ..seeding import Seed, generator, spawn
from .dagger import _default_learner, expert_labels, mean_return


def expert_probability(k: int, mixing_rate: float) -> float:
    """Probability :math:`(1-\\beta)^{k-1}` of executing the expert while collecting round ``k``.

    Rounds are numbered k = 1, 2, ...; :math:`\\beta` is the ``mixing_rate``, in (0, 1].

    Raises
    ------
    ValueError, TypeError
        If ``k`` is not a positive integer or ``mixing_rate`` not a number in (0, 1].
    """
    check_int(k, "k")
    _check_mixing_rate(mixing_rate)
    return (1.0 - mixing_rate) ** (k - 1)


def smile_weights(n: int, mixing_rate: float) -> np.ndarray:
    """Normalised weights of components 1..n, :math:`w_i \\propto (1-\\beta)^{i-1}`.

    :math:`w_i = (1-\\beta)^{i-1} / \\sum_{j=1}^{n} (1-\\beta)^{j-1}`, with :math:`\\beta`
    the ``mixing_rate``, in (0, 1].

    Raises
    ------
    ValueError, TypeError
        If ``n`` is not a positive integer or ``mixing_rate`` not a number in (0, 1].
    """
    check_int(n, "n")
    _check_mixing_rate(mixing_rate)
    w = (1.0 - mixing_rate) ** np.arange(n)
    return w / w.sum()


def _check_mixing_rate(mixing_rate: float) -> None:
    check_real(mixing_rate, "mixing_rate", low=0.0, high=1.0, low_open=True)


@dataclass
class SmileResult:
    """SMILe's result: the learned mixture and one ``history`` record per round.

    Attributes
    ----------
    policy : MixturePolicy
        The learned components (``policy.components``) with weights :func:`smile_weights`
        (the expert removed), drawn per step.
    history : list of dict
        Per round: ``round``, ``expert_prob``, ``dataset_size``, ``expert_queries``,
        ``mean_return`` (of the episodes collected in that round that ended by themselves).
    """

    policy: MixturePolicy
    history: list[dict[str, Any]] = field(default_factory=list)


def smile(
    env,
    expert_policy,
    n_iters: int = 10,
    mixing_rate: float = 0.5,
    steps_per_iter: int = 200,
    *,
    learner: Callable[[Demonstrations], Any] | None = None,
    seed: Seed = None,
) -> SmileResult:
    """SMILe: a mixture of policies, each trained on fresh data from the previous mixture.

    Parameters
    ----------
    env : gymnasium.Env
    expert_policy : Policy or callable
        The interactive expert.
    n_iters : int
        Number of rounds (= components).
    mixing_rate : float
        :math:`\\beta \\in (0, 1]`: while collecting round :math:`k` the expert acts with
        probability :math:`(1-\\beta)^{k-1}`.
    steps_per_iter : int
        States collected (and labelled) per round.
    learner : callable, optional
        ``Demonstrations -> LearnerResult`` (see :func:`~ilcourse.learners.dagger.dagger`).
        Default: the greedy tabular clone for a ``Discrete`` observation space.
    seed : int or numpy.random.SeedSequence, optional
        Split into one child per round.

    Returns
    -------
    SmileResult

    Raises
    ------
    ValueError
        If ``n_iters`` or ``steps_per_iter`` is below 1, or ``mixing_rate`` lies outside (0, 1].
    TypeError
        If a count is not an integer, ``mixing_rate`` not a number, ``learner`` not callable,
        or ``expert_policy`` not a policy, an array or a callable.
    """
    check_int(n_iters, "n_iters")
    _check_mixing_rate(mixing_rate)
    check_int(steps_per_iter, "steps_per_iter")
    learner = _default_learner(env) if learner is None else check_callable(learner, "learner")
    n_actions = getattr(env.action_space, "n", None)
    expert = as_policy(expert_policy, n_actions=n_actions, name="expert_policy")
    components, history, queries = [], [], 0
    for k, child in enumerate(spawn(seed, n_iters), start=1):
        p = expert_probability(k, mixing_rate)
        behaviour = expert
        if components:
            learned = MixturePolicy(components, smile_weights(k - 1, mixing_rate))
            behaviour = MixturePolicy([expert, learned], [p, 1 - p])
        rollout_seed, label_seed = spawn(child, 2)
        collected = rollout_steps(env, behaviour, steps_per_iter, seed=rollout_seed)
        data = expert_labels(expert, collected.states, generator(label_seed))
        components.append(learner(data).policy)
        queries += data.n_pairs
        history.append(
            {
                "round": k,
                "expert_prob": p,
                "dataset_size": data.n_pairs,
                "expert_queries": queries,
                "mean_return": mean_return(collected),
            }
        )
    return SmileResult(MixturePolicy(components, smile_weights(n_iters, mixing_rate)), history)
