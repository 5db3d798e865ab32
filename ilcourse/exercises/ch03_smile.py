"""Chapter 3's exercise: SMILe's mixture weights."""

from __future__ import annotations

import numpy as np

from ..learners.smile import smile_weights
from .core import Case, Exercise, register


def reference(n, mixing_rate):
    """The normalised weights of SMILe's ``n`` components, by
    :func:`ilcourse.learners.smile.smile_weights`."""
    return smile_weights(n, mixing_rate)


def _cases(rng: np.random.Generator) -> list[Case]:
    return [
        Case(
            "one component",
            {"n": 1, "mixing_rate": float(rng.uniform(0.05, 1.0))},
            "a single component carries all the weight",
        ),
        Case(
            "two components",
            {"n": 2, "mixing_rate": float(rng.uniform(0.1, 0.9))},
            "w_i is proportional to (1 - mixing_rate)^(i - 1): here 1 and 1 - mixing_rate, "
            "normalised",
        ),
        Case(
            "ten components",
            {"n": 10, "mixing_rate": float(rng.uniform(0.1, 0.6))},
            "the first component weighs most; divide by the sum so the weights add to 1",
        ),
        Case(
            "mixing_rate = 1",
            {"n": int(rng.integers(2, 9)), "mixing_rate": 1.0},
            "with mixing_rate = 1 only the first component has weight (0^0 = 1)",
        ),
    ]


register(
    Exercise(
        name="smile_weights",
        chapter=3,
        function="my_smile_weights",
        reference=reference,
        cases=_cases,
        solutions=(smile_weights,),
    )
)
