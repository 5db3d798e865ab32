"""Chapter 4's exercise: exact discounted feature expectations of a policy."""

from __future__ import annotations

import numpy as np

from ..tabular import TabularMDP, feature_expectations, occupancy
from .core import Case, Exercise, register


def reference(T, policy, p0, features, gamma):
    """:math:`\\mu_\\pi = \\sum_t \\gamma^t \\mathbb E[\\beta(s_t)]`, exactly.

    :math:`\\mu = \\beta^\\top (I - \\gamma P_\\pi^\\top)^{-1} p_0`.
    """
    T = np.asarray(T, dtype=float)
    mdp = TabularMDP(T, np.zeros(T.shape[:2]), gamma=gamma, p0=p0)
    return feature_expectations(mdp, policy, features)


def _random_case(rng: np.random.Generator, S: int, A: int, k: int, gamma: float) -> dict:
    T = rng.dirichlet(np.ones(S), size=(S, A))
    policy = rng.dirichlet(np.ones(A), size=S)
    return {
        "T": T,
        "policy": policy,
        "p0": rng.dirichlet(np.ones(S)),
        "features": rng.random((S, k)),
        "gamma": gamma,
    }


def _absorbing_start(rng: np.random.Generator) -> dict:
    """2 to 4 states, 1 to 3 actions: state 0 returns to itself under every action (the others
    move at random); the start is state 0 and the features one-hot."""
    S, A = int(rng.integers(2, 5)), int(rng.integers(1, 4))
    T = rng.dirichlet(np.ones(S), size=(S, A))
    T[0] = 0.0
    T[0, :, 0] = 1.0
    return {
        "T": T,
        "policy": rng.dirichlet(np.ones(A), size=S),
        "p0": np.eye(S)[0],
        "features": np.eye(S),
        "gamma": 0.9,
    }


def _alternating(rng: np.random.Generator) -> dict:
    """Two states that swap under each of 1 to 3 actions, from state 0, with γ in [0.3, 0.9]."""
    A = int(rng.integers(1, 4))
    swap = np.zeros((2, A, 2))
    swap[0, :, 1] = swap[1, :, 0] = 1.0
    return {
        "T": swap,
        "policy": rng.dirichlet(np.ones(A), size=2),
        "p0": np.array([1.0, 0.0]),
        "features": np.eye(2),
        "gamma": float(rng.uniform(0.3, 0.9)),
    }


def _cases(rng: np.random.Generator) -> list[Case]:
    return [
        Case(
            "one state that never leaves",
            _absorbing_start(rng),
            "staying forever in state 0 counts 1 + γ + γ² + ... = 1 / (1 - γ) = 10 for its feature",
        ),
        Case(
            "two states that alternate",
            _alternating(rng),
            "state 0 at even times, state 1 at odd: 1 + γ² + γ⁴ + ... and γ + γ³ + ...",
        ),
        Case(
            "a stochastic policy on a random 6-state model",
            _random_case(
                rng,
                6,
                int(rng.integers(2, 5)),
                int(rng.integers(2, 6)),
                float(rng.uniform(0.8, 0.95)),
            ),
            "P_π(s, s') = Σ_a π(a|s) T(s, a, s'); the occupancy solves ρ = p0 + γ P_πᵀ ρ; "
            "then μ = ρ @ features",
        ),
        Case(
            "γ close to 1",
            _random_case(
                rng,
                int(rng.integers(8, 13)),
                int(rng.integers(2, 6)),
                int(rng.integers(2, 5)),
                0.99,
            ),
            "truncating the sum after a few hundred steps is not exact: solve the linear system",
        ),
    ]


register(
    Exercise(
        name="feature_expectations",
        chapter=4,
        function="my_feature_expectations",
        reference=reference,
        cases=_cases,
        solutions=(feature_expectations, occupancy),
        compare=lambda expected, got: (
            np.shape(got) == np.shape(expected)
            and bool(np.allclose(got, expected, rtol=1e-6, atol=1e-6))
        ),
    )
)
