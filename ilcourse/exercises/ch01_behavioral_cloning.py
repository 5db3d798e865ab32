"""Chapter 1's exercise: write tabular behavioral cloning (Laplace-smoothed counts)."""

from __future__ import annotations

import numpy as np

from ..learners.behavioral_cloning import behavioral_clone_tabular
from .core import Case, Exercise, register


def reference(demos, n_states, n_actions):
    """The Laplace-smoothed table, by :func:`ilcourse.learners.behavioral_clone_tabular`."""
    return behavioral_clone_tabular(demos, n_states, n_actions)


def _pairs(rng: np.random.Generator, n: int, n_states: int, n_actions: int) -> list:
    """``n`` random (state, action) pairs, as Python ints."""
    states, actions = rng.integers(0, n_states, n), rng.integers(0, n_actions, n)
    return [(int(s), int(a)) for s, a in zip(states, actions, strict=True)]


def _repeated(rng: np.random.Generator) -> tuple[list, int, int]:
    """A few distinct pairs, each repeated 2 to 7 times, shuffled (with one single pair)."""
    n_states, n_actions = int(rng.integers(3, 6)), int(rng.integers(2, 5))
    cells = rng.choice(n_states * n_actions, size=int(rng.integers(2, 4)) + 1, replace=False)
    counts = [*rng.integers(2, 8, len(cells) - 1).tolist(), 1]
    demos = [
        (int(c) // n_actions, int(c) % n_actions)
        for c, m in zip(cells, counts, strict=True)
        for _ in range(m)
    ]
    order = rng.permutation(len(demos))
    return [demos[i] for i in order], n_states, n_actions


def _cases(rng: np.random.Generator) -> list[Case]:
    one_s, one_a = int(rng.integers(2, 5)), int(rng.integers(2, 5))
    unvisited_a = int(rng.integers(2, 5))
    skewed, skew_s, skew_a = _repeated(rng)
    return [
        Case(
            "one pair",
            {"demos": _pairs(rng, 1, one_s, one_a), "n_states": one_s, "n_actions": one_a},
            "count N(s, a), add one pseudo-count to every (state, action) entry, "
            "then divide each row by its total",
        ),
        Case(
            "a state the expert never visited",
            {
                "demos": [(1, int(rng.integers(unvisited_a)))] * int(rng.integers(1, 5)),
                "n_states": 3,
                "n_actions": unvisited_a,
            },
            "states 0 and 2 have no data: with one pseudo-count per action "
            "their rows must be uniform",
        ),
        Case(
            "repeated pairs accumulate",
            {"demos": skewed, "n_states": skew_s, "n_actions": skew_a},
            "every occurrence of (s, a) adds one to N(s, a)",
        ),
        Case(
            "no data at all",
            {
                "demos": [],
                "n_states": int(rng.integers(1, 6)),
                "n_actions": int(rng.integers(2, 6)),
            },
            "an empty dataset leaves only the pseudo-counts: every row uniform, "
            "shape (n_states, n_actions)",
        ),
        Case(
            "300 random pairs over 10 states and 4 actions",
            {"demos": _pairs(rng, 300, 10, 4), "n_states": 10, "n_actions": 4},
            "check the shape (n_states, n_actions) and that every row sums to 1",
        ),
    ]


BC_TABULAR = register(
    Exercise(
        name="behavioral_clone_tabular",
        chapter=1,
        function="my_behavioral_clone",
        reference=reference,
        cases=_cases,
        solutions=(behavioral_clone_tabular,),
    )
)
