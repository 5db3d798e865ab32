"""Chapter 5's exercise: soft value iteration, numerically stable."""

from __future__ import annotations

import numpy as np

from ..tabular import soft_value_iteration
from .core import Case, Exercise, register


def reference(R, T, gamma, n_iters):
    """The soft values at the fixed point.

    :math:`V(s) = \\log \\sum_a \\exp(R(s, a) + \\gamma \\sum_{s'} T(s, a, s') V(s'))`.
    """
    return soft_value_iteration(
        R, np.asarray(T, dtype=float), gamma=gamma, n_iters=n_iters, tol=1e-12
    ).V


def _cases(rng: np.random.Generator) -> list[Case]:
    S, A = 5, int(rng.integers(2, 5))
    T = rng.dirichlet(np.ones(S), size=(S, A))
    S2, A2 = int(rng.integers(3, 7)), int(rng.integers(2, 5))
    twins = rng.dirichlet(np.ones(S2), size=(S2, A2))
    twins[:, 1] = twins[:, 0]
    twin_R = rng.normal(size=(S2, A2))
    twin_R[:, 1] = twin_R[:, 0]
    big_T = rng.dirichlet(np.ones(S), size=(S, A))
    one = np.ones((1, 2, 1))
    return [
        Case(
            "one state, two actions of reward 0",
            {
                "R": np.zeros((1, 2)),
                "T": one,
                "gamma": float(rng.uniform(0.3, 0.9)),
                "n_iters": 500,
            },
            "V = log(e^{γV} + e^{γV}) = log 2 + γV, so V = log 2 / (1 - γ)",
        ),
        Case(
            "a random 5-state model",
            {
                "R": rng.normal(size=(S, A)),
                "T": T,
                "gamma": float(rng.uniform(0.8, 0.95)),
                "n_iters": 2000,
            },
            "Q = R + γ T V (an einsum over s'), V = logsumexp(Q, axis=1); "
            "repeat until V stops changing",
        ),
        Case(
            "two identical actions",
            {"R": twin_R, "T": twins, "gamma": float(rng.uniform(0.7, 0.9)), "n_iters": 2000},
            "identical actions each add their own exp(Q) term to the sum",
        ),
        Case(
            "large rewards",
            {
                "R": 800.0 + rng.normal(size=(S, A)),
                "T": big_T,
                "gamma": float(rng.uniform(0.8, 0.95)),
                "n_iters": 2000,
            },
            "exp(800) overflows: subtract each row's maximum before exponentiating "
            "(or use scipy.special.logsumexp)",
        ),
    ]


register(
    Exercise(
        name="soft_value_iteration",
        chapter=5,
        function="my_soft_value_iteration",
        reference=reference,
        cases=_cases,
        solutions=(soft_value_iteration,),
        compare=lambda expected, got: (
            np.shape(got) == np.shape(expected)
            and bool(np.allclose(got, expected, rtol=1e-7, atol=1e-6))
        ),
    )
)
