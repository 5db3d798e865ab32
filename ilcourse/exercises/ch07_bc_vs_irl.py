"""Chapter 7's exercise: the expected cost of a policy over a horizon of T steps.

The measure of Simulation 5 (:func:`ilcourse.tasks.dock.horizon_cost` is the reference).
"""

from __future__ import annotations

import numpy as np

from ..tabular import TabularMDP
from ..tasks.dock import horizon_cost
from .core import Case, Exercise, register


def reference(P, cost, p0, policy, T):
    """:math:`\\mathbb E[\\sum_{t<T} c(s_t)]`, the expected cost of ``policy`` over ``T`` steps.

    For transitions ``P`` (S, A, S), state costs ``cost`` (S,), start ``p0`` (S,) and
    ``policy`` (S, A).
    """
    return horizon_cost(
        TabularMDP(P, -np.asarray(cost, dtype=float), gamma=1.0, p0=p0, horizon=T), policy, T
    )


def _compare(expected, got) -> bool:
    return bool(
        np.ndim(got) == 0
        and np.isfinite(float(got))
        and np.isclose(float(got), expected, rtol=1e-9, atol=1e-9)
    )


def _random_mdp(rng: np.random.Generator, T: int, deterministic: bool = False) -> dict:
    """A random MDP of 4 to 8 states and 2 to 4 actions, costs in [0, 5), and a stochastic (or
    one-hot) policy."""
    S, A = int(rng.integers(4, 9)), int(rng.integers(2, 5))
    policy = (
        np.eye(A)[rng.integers(A, size=S)] if deterministic else rng.dirichlet(np.ones(A), size=S)
    )
    return {
        "P": rng.dirichlet(np.ones(S), size=(S, A)),
        "cost": rng.uniform(0, 5, S),
        "p0": rng.dirichlet(np.ones(S)),
        "policy": policy,
        "T": T,
    }


def _dock_chain(rng: np.random.Generator) -> dict:
    """0 -> 1 -> 2 -> 2 ...: a dock at state 2 that costs nothing, under each of 1 to 3
    actions; the states are relabelled at random."""
    A = int(rng.integers(1, 4))
    chain = np.zeros((3, A, 3))
    chain[0, :, 1] = chain[1, :, 2] = chain[2, :, 2] = 1.0
    order = rng.permutation(3)  # state i of the chain is state order[i]
    P = np.zeros_like(chain)
    P[np.ix_(order, np.arange(A), order)] = chain
    cost, p0, policy = np.zeros(3), np.zeros(3), np.zeros((3, A))
    cost[order] = [1.0, 2.0, 0.0]
    p0[order[0]] = 1.0
    policy[order] = rng.dirichlet(np.ones(A), size=3)
    return {"P": P, "cost": cost, "p0": p0, "policy": policy, "T": 5}


def _cases(rng: np.random.Generator) -> list[Case]:
    return [
        Case(
            "one step",
            _random_mdp(rng, 1),
            "with T = 1 only the start is paid for: p0 @ cost",
        ),
        Case(
            "a chain into a free dock",
            _dock_chain(rng),
            "the costs are paid in states s_0 .. s_{T-1}: 1 + 2 + 0 + 0 + 0 = 3",
        ),
        Case(
            "a random MDP, ten steps",
            _random_mdp(rng, 10),
            "push the state distribution forward with "
            "d_{t+1}(s') = sum_s d_t(s) sum_a pi(a|s) P(s'|s,a); add d_t @ cost for t < T",
        ),
        Case(
            "a deterministic policy",
            _random_mdp(rng, int(rng.integers(4, 11)), deterministic=True),
            "a one-hot policy matrix is a policy like any other",
        ),
        Case(
            "a long horizon",
            _random_mdp(rng, 200),
            "two hundred steps: keep it a loop over t, not a recursion",
        ),
    ]


register(
    Exercise(
        name="expected_horizon_cost",
        chapter=7,
        function="my_expected_horizon_cost",
        reference=reference,
        cases=_cases,
        solutions=(horizon_cost,),
        compare=_compare,
    )
)
