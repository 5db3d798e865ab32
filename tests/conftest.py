"""Shared fixtures: small MDPs with known structure; the rule for tests whose tool is missing."""

import os

import numpy as np
import pytest
import scipy.sparse as sp

from ilcourse import TabularMDP


def missing(reason: str, needs: str):
    """Skip the test because ``reason`` (a tool is missing), saying what ``needs`` it and how
    to install it; under ``CI=true`` fail instead, since CI must run every test."""
    if os.environ.get("CI") == "true":
        pytest.fail(f"{reason} (CI=true: {needs})")
    pytest.skip(f"{reason}; {needs}")


def random_mdp(
    n_states: int,
    n_actions: int,
    seed: int,
    gamma: float = 0.9,
    horizon=None,
    sparse: bool = False,
    k: int | None = None,
) -> TabularMDP:
    """A random MDP; with ``k`` each (s, a) has at most k successors."""
    rng = np.random.default_rng(seed)
    T = rng.random((n_states, n_actions, n_states))
    if k is not None:
        cutoff = np.sort(T, axis=2)[:, :, -k][:, :, None]
        T = np.where(T >= cutoff, T, 0.0)
    T /= T.sum(axis=2, keepdims=True)
    R = rng.normal(size=(n_states, n_actions))
    p0 = rng.dirichlet(np.ones(n_states))
    T_in = sp.csr_matrix(T.reshape(n_states * n_actions, n_states)) if sparse else T
    return TabularMDP(T_in, R, gamma=gamma, p0=p0, horizon=horizon)


@pytest.fixture
def small_mdp():
    return random_mdp(5, 3, seed=1)


def quiz_key(chapter: int) -> dict:
    """The right answer to every choice question of ``chapter``'s quiz, in the form
    ``record_answers`` takes (read from the quiz file, so that the tests follow its order)."""
    from ilcourse.quiz import load_quiz, quiz_path

    key = {}
    for q in load_quiz(quiz_path(chapter)).questions:
        right = [i + 1 for i, c in enumerate(q.choices) if c.correct]
        if q.type == "single":
            key[q.id] = right[0]
        elif q.type == "multiple":
            key[q.id] = right
    return key
