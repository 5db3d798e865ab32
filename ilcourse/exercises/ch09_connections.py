"""Chapter 9's exercise: the Bradley–Terry loss of a linear reward model and its gradient,
stable for large margins."""

from __future__ import annotations

import numpy as np

from ..learners.preferences import bradley_terry_loss
from .core import Case, Exercise, register


def reference(theta, delta, labels):
    """``(loss, grad)``: the mean cross-entropy of Bradley–Terry preferences for weights
    ``theta`` (k,), feature differences ``delta`` (n, k), labels (n,)."""
    return bradley_terry_loss(theta, delta, labels)


def _compare(expected, got) -> bool:
    if not (isinstance(got, tuple | list) and len(got) == 2):
        return False
    loss, grad = got
    return bool(
        np.isfinite(float(loss))
        and np.isclose(float(loss), expected[0], rtol=1e-7, atol=1e-12)
        and np.shape(grad) == expected[1].shape
        and np.allclose(grad, expected[1], rtol=1e-6, atol=1e-12)
    )


def _half(n: int) -> np.ndarray:
    return np.full(n, 0.5)


def _cases(rng: np.random.Generator) -> list[Case]:
    def case(name, hint, scale=1.0, labels=None, min_margin=0.0):
        n, k = int(rng.integers(20, 61)), int(rng.integers(3, 9))
        while True:  # a large-margin case keeps drawing until some margin is in the hundreds
            theta, delta = rng.normal(size=k), scale * rng.normal(size=(n, k))
            if np.abs(delta @ theta).max() >= min_margin:
                break
        y = (rng.random(n) < 0.5).astype(float) if labels is None else labels(n)
        return Case(name, {"theta": theta, "delta": delta, "labels": y}, hint)

    n0, k0 = int(rng.integers(4, 13)), int(rng.integers(2, 6))
    return [
        Case(
            "zero weights",
            {
                "theta": np.zeros(k0),
                "delta": rng.normal(size=(n0, k0)),
                "labels": (rng.random(n0) < 0.5).astype(float),
            },
            "with theta = 0 every preference has probability 1/2: the loss is log 2",
        ),
        case(
            "random pairs",
            "loss = -mean(y log s(m) + (1 - y) log s(-m)) with m = delta @ theta and s the "
            "sigmoid; grad = delta.T @ (s(m) - y) / n",
        ),
        case(
            "every first trajectory preferred",
            "with y = 1 everywhere the gradient is delta.T @ (s(m) - 1) / n",
            labels=np.ones,
        ),
        case(
            "soft labels (one half)",
            "labels may be probabilities: y = 1/2 is a tie",
            labels=_half,
        ),
        case(
            "large margins (returns differing by hundreds)",
            "log(sigmoid(-800)) is -800, but np.log(1 / (1 + np.exp(800))) overflows: "
            "use np.logaddexp(0, -m) = -log s(m)",
            scale=300.0,
            min_margin=800.0,
        ),
    ]


register(
    Exercise(
        name="bradley_terry_loss_and_grad",
        chapter=9,
        function="my_bradley_terry_loss_and_grad",
        reference=reference,
        cases=_cases,
        solutions=(bradley_terry_loss,),
        compare=_compare,
    )
)
