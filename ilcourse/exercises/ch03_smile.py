"""Chapter 3's exercise: SMILe's mixture weights."""

from __future__ import annotations

from ..learners.smile import smile_weights
from .core import Case, Exercise, register


def _cases() -> list[Case]:
    return [
        Case("one component", {"n": 1, "beta": 0.5}, "a single component carries all the weight"),
        Case("two components, beta = 0.5", {"n": 2, "beta": 0.5}, "w_i is proportional to (1 - beta)^(i - 1): here 1 and 0.5, normalised"),
        Case("ten components, beta = 0.3", {"n": 10, "beta": 0.3}, "the first component weighs most; divide by the sum so the weights add to 1"),
        Case("beta = 1", {"n": 4, "beta": 1.0}, "with beta = 1 only the first component has weight (0^0 = 1)"),
    ]


register(Exercise(name="smile_weights", chapter=3, reference=lambda n, beta: smile_weights(n, beta), cases=_cases))
