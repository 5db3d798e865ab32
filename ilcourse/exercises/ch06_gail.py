"""Chapter 6's exercise: GAIL's discriminator loss and implicit reward, from logits, stable for
D near 0 and 1."""

from __future__ import annotations

import numpy as np
import torch

from ..learners.discriminator import discriminator_loss, implicit_reward
from .core import Case, Exercise, register


def reference(expert_logits, learner_logits):
    """The discriminator's loss and the rewards of the learner's pairs.

    The loss is
    :math:`-\\overline{\\log D(\\text{expert})} - \\overline{\\log(1 - D(\\text{learner}))}`
    and the rewards :math:`-\\log(1 - D)`; :math:`D = \\sigma(f)` is the probability that a pair
    is the expert's; the bars are means over each side's batch.
    """
    loss = discriminator_loss(
        torch.as_tensor(expert_logits, dtype=torch.float64),
        torch.as_tensor(learner_logits, dtype=torch.float64),
    )
    return float(loss), implicit_reward(learner_logits, "gail")


def _compare(expected, got) -> bool:
    if not (isinstance(got, tuple | list) and len(got) == 2):
        return False
    loss, rewards = got
    return bool(
        np.isclose(float(loss), expected[0], rtol=1e-7)
        and np.shape(rewards) == expected[1].shape
        and np.allclose(rewards, expected[1], rtol=1e-7, atol=1e-9)
    )


def _saturated(rng: np.random.Generator, size: float, expert_n: int, learner_n: int):
    """Logits of ±``size``, each side holding both signs (so every way of saturating occurs:
    expert pairs at -size, learner pairs at +size), in random order and numbers."""
    expert = rng.permutation([size, -size, *rng.choice([size, -size], expert_n - 2)])
    learner = rng.permutation([-size, size, *rng.choice([size, -size], learner_n - 2)])
    return expert, learner


def _cases(rng: np.random.Generator) -> list[Case]:
    confident_e, confident_l = _saturated(
        rng, 40.0, int(rng.integers(2, 7)), int(rng.integers(2, 7))
    )
    huge_e, huge_l = _saturated(rng, 800.0, int(rng.integers(2, 7)), int(rng.integers(2, 6)))
    huge_l = rng.permutation([*huge_l, 0.0])
    return [
        Case(
            "an untrained discriminator (every logit 0)",
            {
                "expert_logits": np.zeros(int(rng.integers(1, 11))),
                "learner_logits": np.zeros(int(rng.integers(1, 11))),
            },
            "D = 1/2 everywhere: the loss is 2 log 2 and every reward is log 2",
        ),
        Case(
            "a random batch",
            {
                "expert_logits": rng.normal(size=int(rng.integers(16, 65))),
                "learner_logits": rng.normal(size=int(rng.integers(16, 65))),
            },
            "loss = mean(-log D) over expert pairs + mean(-log(1 - D)) over learner pairs, "
            "with D = sigmoid(logit)",
        ),
        Case(
            "a discriminator that is right (expert logits high, learner's low)",
            {
                "expert_logits": rng.uniform(2, 4, int(rng.integers(8, 33))),
                "learner_logits": rng.uniform(-4, -2, int(rng.integers(8, 33))),
            },
            "D is the probability of 'expert': expert pairs are labelled 1, so a discriminator "
            "that is right has a small loss",
        ),
        Case(
            "a confident discriminator (logits of size 40)",
            {"expert_logits": confident_e, "learner_logits": confident_l},
            "sigmoid(40) rounds to exactly 1 in floating point, so log(1 - D) is log 0: "
            "write -log(1 - D) = log(1 + e^f) = np.logaddexp(0, f)",
        ),
        Case(
            "logits of size 800",
            {"expert_logits": huge_e, "learner_logits": huge_l},
            "e^800 overflows: use np.logaddexp(0, f), which is stable for any f "
            "(and -log D = np.logaddexp(0, -f))",
        ),
    ]


register(
    Exercise(
        name="gail_loss_and_reward",
        chapter=6,
        function="my_gail_loss_and_reward",
        reference=reference,
        cases=_cases,
        solutions=(discriminator_loss, implicit_reward),
        compare=_compare,
    )
)
