"""DAgger, dataset aggregation (chapter 2; Ross, Gordon & Bagnell 2011).

Round 0 clones the expert's own demonstrations: :math:`\\pi_0 = \\mathrm{BC}(\\mathcal D_0)`.
Every later round :math:`N \\ge 1` runs the *previous learner* :math:`\\pi_{N-1}`, asks the
expert what it would have done in every state the learner visited, adds those pairs to the
dataset and retrains on all of it:

.. math::
    \\mathcal D_N = \\mathcal D_{N-1}
    \\cup \\{(s, \\pi^*(s)) : s \\in \\mathrm{rollout}(\\pi_{N-1})\\},
    \\qquad \\pi_N = \\mathrm{BC}(\\mathcal D_N).

Round :math:`N`'s record in the history holds :math:`\\pi_N` and the size of
:math:`\\mathcal D_N`. The labels are always the **expert's** actions, never the learner's:
the question is "what should have been done here", not "what did we do".

**The β-mixture.** Ross et al. collect round :math:`N` with
:math:`\\beta_N \\pi^* + (1 - \\beta_N) \\pi_{N-1}`: at each step the expert's action is
executed with probability :math:`\\beta_N` (``expert_prob``, as ``beta`` in the ``imitation``
library), a :class:`~ilcourse.policies.MixturePolicy` drawn per step. The defaults differ:
the book (Kochenderfer et al., section 18.2) uses :math:`\\beta = 0` from round 1 on, the
learner alone, and so does this function; ``imitation``'s default schedule lowers
:math:`\\beta` linearly from 1 to 0 over 15 rounds. Pass a number or a function of the round.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from .._validation import (
    as_finite_array,
    check_callable,
    check_int,
    check_nonempty,
    check_probability,
)
from ..data import Demonstrations, Trajectory, as_demonstrations, finished, rollout_steps
from ..policies import MixturePolicy, Policy, as_policy
from ..seeding import Seed, generator, spawn


@dataclass
class DaggerResult:
    """DAgger's result: the final ``policy``, one ``history`` record per round, the ``dataset``.

    Each record has ``round``, ``expert_prob`` (the probability of executing the expert
    while collecting; 1 in round 0, the expert's demonstrations), ``dataset_size`` (of
    :math:`\\mathcal D_N`), ``expert_queries`` (labels so far), ``mean_return`` (of the
    episodes collected in the round that ended by themselves; NaN if none did),
    ``visited_states`` (the states labelled in the round) and ``policy`` (:math:`\\pi_N`).
    """

    policy: Policy
    history: list[dict[str, Any]] = field(default_factory=list)
    dataset: Demonstrations | None = field(default=None, repr=False)


def expert_labels(expert, states, rng: np.random.Generator | None = None) -> Demonstrations:
    """The pairs :math:`\\{(s, \\pi^*(s))\\}`: every state labelled by the expert, as a dataset.

    Raises
    ------
    ValueError
        If ``states`` is empty or holds NaN or infinite values.
    TypeError
        If ``expert`` is not a policy, an array or a callable.
    """
    check_nonempty(as_finite_array(states, "states", ndim=(1, 2)), "states", "state")
    states = np.asarray(states)
    labels = np.asarray(as_policy(expert, name="expert").act_batch(states, rng))
    return Demonstrations([Trajectory(states, labels, None)])


def aggregate(
    dataset: Demonstrations, visited_states, expert, rng: np.random.Generator | None = None
) -> Demonstrations:
    """The aggregation step: add every visited state, labelled with the **expert's** action.

    Parameters
    ----------
    dataset : Demonstrations
        The dataset :math:`\\mathcal D_{N-1}` so far.
    visited_states : array-like
        States the learner visited in this round.
    expert : Policy or callable
        The interactive expert :math:`\\pi^*`, queried once per visited state.
    rng : numpy.random.Generator, optional
        Randomness for a stochastic expert.

    Returns
    -------
    Demonstrations
        :math:`\\mathcal D_N = \\mathcal D_{N-1} \\cup \\{(s, \\pi^*(s))\\}`.

    Raises
    ------
    ValueError
        If ``visited_states`` holds NaN or infinite values, or its states have another
        shape than the dataset's.
    """
    dataset = as_demonstrations(dataset, "dataset")
    if len(_checked_visits(visited_states, dataset)) == 0:
        return dataset
    return dataset + expert_labels(expert, visited_states, rng)


def _checked_visits(visited_states, dataset: Demonstrations) -> np.ndarray:
    """The visited states as an array, checked finite and shaped like the dataset's states."""
    visited = as_finite_array(visited_states, "visited_states", ndim=(1, 2))
    if len(visited) and dataset.n_pairs and visited.shape[1:] != dataset.states.shape[1:]:
        raise ValueError(
            f"visited_states: each state must have the shape of the dataset's states, "
            f"{dataset.states.shape[1:]}, got {visited.shape[1:]}"
        )
    return visited


def dagger(
    env,
    expert_policy,
    n_iters: int = 10,
    n_rollout_steps: int = 200,
    *,
    learner: Callable[[Demonstrations], Any] | None = None,
    expert_prob: float | Callable[[int], float] = 0.0,
    initial_demos=None,
    seed: Seed = None,
) -> DaggerResult:
    """DAgger: train a policy on the states it visits, labelled by an interactive expert.

    Parameters
    ----------
    env : gymnasium.Env
    expert_policy : Policy or callable
        The oracle :math:`\\pi^*`, queried on arbitrary states.
    n_iters : int
        Number of rounds, round 0 (behavioral cloning of the expert's demonstrations) included.
    n_rollout_steps : int
        States collected per round (episodes restart until this many are recorded).
    learner : callable, optional
        ``Demonstrations -> LearnerResult``, how to train on the aggregate, e.g.
        ``functools.partial(clone_tabular, n_states=S, n_actions=A, greedy=True)`` or
        ``functools.partial(fit_neural_bc, epochs=50)``. Default: the greedy tabular clone
        for a ``Discrete`` observation space.
    expert_prob : float or callable
        :math:`\\beta_N`, the probability of executing the expert's action at each step while
        collecting round N >= 1 (a number, or a function of N). Default 0: the learner alone,
        as in the book.
    initial_demos : Demonstrations, optional
        The expert's demonstrations for round 0; by default the expert is rolled out for
        ``n_rollout_steps`` steps.
    seed : int or numpy.random.SeedSequence, optional
        Split into one child per round (round 0: the demonstrations).

    Returns
    -------
    DaggerResult

    Raises
    ------
    ValueError
        If ``n_iters`` or ``n_rollout_steps`` is below 1, ``expert_prob`` (or its value in a
        round) lies outside [0, 1], or ``initial_demos`` is empty.
    TypeError
        If a count is not an integer, ``learner`` not callable, or ``expert_policy`` not a
        policy, an array or a callable.
    """
    check_int(n_iters, "n_iters")
    check_int(n_rollout_steps, "n_rollout_steps")
    if not callable(expert_prob):
        check_probability(expert_prob, "expert_prob")
    learner = _default_learner(env) if learner is None else check_callable(learner, "learner")
    n_actions = getattr(env.action_space, "n", None)
    expert = as_policy(expert_policy, n_actions=n_actions, name="expert_policy")
    first, *later = spawn(seed, n_iters)
    if initial_demos is None:
        initial_demos = rollout_steps(env, expert, n_rollout_steps, seed=first)
    dataset = as_demonstrations(initial_demos, "initial_demos")
    check_nonempty(dataset.states, "initial_demos", "(state, action) pair")
    policy = learner(dataset).policy
    history = [_record(0, 1.0, dataset, dataset.n_pairs, dataset, dataset.states, policy)]
    for n, child in enumerate(later, start=1):
        p = _expert_prob(expert_prob, n)
        rollout_seed, label_seed = spawn(child, 2)
        behaviour = policy if p == 0 else MixturePolicy([expert, policy], [p, 1 - p])
        collected = rollout_steps(env, behaviour, n_rollout_steps, seed=rollout_seed)
        dataset = aggregate(dataset, collected.states, expert, generator(label_seed))
        policy = learner(dataset).policy
        queries = history[-1]["expert_queries"] + collected.n_pairs
        history.append(_record(n, p, dataset, queries, collected, collected.states, policy))
    return DaggerResult(policy, history, dataset)


def _record(n, p, dataset, queries, collected, visited, policy) -> dict[str, Any]:
    return {
        "round": n,
        "expert_prob": float(p),
        "dataset_size": dataset.n_pairs,
        "expert_queries": int(queries),
        "mean_return": mean_return(collected),
        "visited_states": np.asarray(visited),
        "policy": policy,
    }


def mean_return(collected: Demonstrations) -> float:
    """Mean return of the episodes that ended by themselves (NaN if none did, or no rewards)."""
    done = [t for t in finished(collected) if t.rewards is not None]
    return float(np.mean([t.discounted_return() for t in done])) if done else float("nan")


def _expert_prob(expert_prob, n: int) -> float:
    if callable(expert_prob):
        return check_probability(expert_prob(n), f"expert_prob in round {n}")
    return check_probability(expert_prob, "expert_prob")


def _default_learner(env) -> Callable[[Demonstrations], Any]:
    """The greedy tabular clone on a ``Discrete`` observation space."""
    from .behavioral_cloning import clone_tabular

    n = getattr(env.observation_space, "n", None)
    if n is None:
        raise ValueError(
            "the observation space is not Discrete: pass learner= (clone_tabular with a "
            "discretizer, or fit_neural_bc, through functools.partial)"
        )
    return partial(clone_tabular, n_states=n, n_actions=env.action_space.n, greedy=True)
