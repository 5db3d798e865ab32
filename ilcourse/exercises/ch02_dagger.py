"""Chapter 2's exercise: the DAgger aggregation step."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..data import Demonstrations, as_demonstrations
from ..learners.dagger import aggregate
from .core import Case, Exercise, register


def reference(dataset, visited_states, learner_actions, expert):
    """D ∪ {(s, expert(s)) : s visited}, by :func:`ilcourse.learners.dagger.aggregate`.

    Every visited state is labelled by the expert, never by the learner: the learner's
    actions are deliberately unused. The exercise's datasets are lists of (state, action) pairs.
    """
    data = as_demonstrations(dataset, "dataset") if len(dataset) else Demonstrations([])
    out = aggregate(data, np.asarray(visited_states, dtype=int), expert)
    return list(zip(out.states.tolist(), out.actions.tolist(), strict=True))


@dataclass(frozen=True)
class AffineExpert:
    """The expert of a case, ``s -> (a s + b) mod n_actions``: a module-level class, so that a
    case's keyword arguments pickle (the grader sends them to the learner's kernel)."""

    a: int
    b: int
    n_actions: int

    def __call__(self, s):
        return (self.a * s + self.b) % self.n_actions


def _expert(rng: np.random.Generator) -> AffineExpert:
    n_actions = int(rng.integers(3, 7))
    return AffineExpert(int(rng.integers(1, n_actions)), int(rng.integers(n_actions)), n_actions)


def _pairs(rng: np.random.Generator, n: int, n_states: int, n_actions: int) -> list:
    states, actions = rng.integers(0, n_states, n), rng.integers(0, n_actions, n)
    return [(int(s), int(a)) for s, a in zip(states, actions, strict=True)]


def _wrong_actions(rng: np.random.Generator, expert: AffineExpert, states: list) -> list:
    """For each state an action that is not the expert's (what the learner did wrong)."""
    n = expert.n_actions
    return [int((expert(s) + rng.integers(1, n)) % n) for s in states]


def _cases(rng: np.random.Generator) -> list[Case]:
    n_states = int(rng.integers(10, 25))
    one, wrong, growing, none = (_expert(rng) for _ in range(4))
    one_visit = [int(rng.integers(n_states))]
    wrong_visits = rng.choice(n_states, size=int(rng.integers(3, 7)), replace=False).tolist()
    # more visits than states, so that some states repeat
    visited = rng.integers(0, n_states, n_states + int(rng.integers(5, 15))).tolist()
    return [
        Case(
            "one visited state",
            {
                "dataset": _pairs(rng, int(rng.integers(1, 4)), n_states, one.n_actions),
                "visited_states": one_visit,
                "learner_actions": _wrong_actions(rng, one, one_visit),
                "expert": one,
            },
            "append (state, expert(state)) to the existing pairs",
        ),
        Case(
            "the learner's actions are not the labels",
            {
                "dataset": [],
                "visited_states": wrong_visits,
                "learner_actions": _wrong_actions(rng, wrong, wrong_visits),
                "expert": wrong,
            },
            "label each visited state with expert(state): "
            "the learner's own actions are what went wrong",
        ),
        Case(
            "the dataset keeps growing",
            {
                "dataset": [(i, int(growing(i))) for i in range(int(rng.integers(3, 8)))],
                "visited_states": visited,
                "learner_actions": rng.integers(0, growing.n_actions, len(visited)).tolist(),
                "expert": growing,
            },
            "keep every old pair and add every visited state, repeats included, in order",
        ),
        Case(
            "no visited states",
            {
                "dataset": _pairs(rng, int(rng.integers(1, 4)), n_states, none.n_actions),
                "visited_states": [],
                "learner_actions": [],
                "expert": none,
            },
            "with nothing visited, the dataset is unchanged",
        ),
    ]


register(
    Exercise(
        name="dagger_aggregate",
        chapter=2,
        function="my_aggregate",
        reference=reference,
        cases=_cases,
        solutions=(aggregate,),
        compare=lambda expected, got: (
            [tuple(map(int, p)) for p in got] == [tuple(map(int, p)) for p in expected]
        ),
    )
)
