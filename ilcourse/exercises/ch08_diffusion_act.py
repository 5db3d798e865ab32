"""Chapter 8's exercise: the DDPM forward (noising) process in closed form and one reverse step."""

from __future__ import annotations

import numpy as np

from ..learners.diffusion_policy import cosine_schedule, ddpm_step, q_sample
from .core import Case, Exercise, register


def reference(x0, k, noise, z, eps_hat, K):
    """``(x_k, x_{k-1})``: the noised sample and one DDPM step back from it.

    The noised sample is
    :math:`\\sqrt{\\bar\\alpha_k} x_0 + \\sqrt{1 - \\bar\\alpha_k}\\,\\epsilon`.

    The schedule is the squared-cosine one with ``K`` levels; the reverse step uses the
    noise prediction ``eps_hat`` and the fresh noise ``z`` (ignored at k = 1).
    """
    betas, alpha_bar = cosine_schedule(K)
    x_k = q_sample(
        np.asarray(x0, dtype=float)[None],
        np.array([k]),
        np.asarray(noise, dtype=float)[None],
        alpha_bar,
    )[0]
    return x_k, ddpm_step(
        x_k, k, np.asarray(eps_hat, dtype=float), betas, alpha_bar, np.asarray(z, dtype=float)
    )


def _compare(expected, got) -> bool:
    if not (isinstance(got, tuple | list) and len(got) == 2):
        return False
    return all(
        np.shape(g) == np.shape(e) and np.allclose(g, e, rtol=1e-6, atol=1e-9)
        for e, g in zip(expected, got, strict=True)
    )


def _cases(rng: np.random.Generator) -> list[Case]:
    # The chunks keep the shape (16, 2) that the notebook states; the levels and the number of
    # levels are drawn (K = 10 is the one schedule the name fixes).
    def case(name, k, hint, K, eps_is_noise=False):
        x0, noise, z = (
            rng.uniform(-1, 1, (16, 2)),
            rng.normal(size=(16, 2)),
            rng.normal(size=(16, 2)),
        )
        eps_hat = noise if eps_is_noise else rng.normal(size=(16, 2))
        return Case(
            name, {"x0": x0, "k": k, "noise": noise, "z": z, "eps_hat": eps_hat, "K": K}, hint
        )

    def levels():
        return int(rng.integers(50, 151))

    K_middle, K_first, K_noisiest, K_perfect = levels(), levels(), levels(), levels()
    return [
        case(
            "a middle noise level",
            int(rng.integers(K_middle // 4, 3 * K_middle // 4 + 1)),
            "x_k = sqrt(alpha_bar_k) x0 + sqrt(1 - alpha_bar_k) noise, "
            "with alpha_bar_k = prod_{j<=k} (1 - beta_j)",
            K_middle,
        ),
        case(
            "the first level (no noise added on the way back)",
            1,
            "at k = 1 the reverse step returns its mean: add no z",
            K_first,
        ),
        case(
            "the noisiest level",
            K_noisiest,
            "alpha_bar is indexed from k = 1: alpha_bar[k - 1] in a 0-based array",
            K_noisiest,
        ),
        case(
            "a perfect noise prediction",
            int(rng.integers(2, K_perfect)),
            "mean = (x_k - beta_k / sqrt(1 - alpha_bar_k) eps_hat) / sqrt(alpha_k); "
            "variance beta_k (1 - alpha_bar_{k-1}) / (1 - alpha_bar_k)",
            K_perfect,
            eps_is_noise=True,
        ),
        case(
            "a short schedule (K = 10)",
            int(rng.integers(2, 10)),
            "the schedule depends on K: f(k) = cos^2(((k / K) + s) / (1 + s) pi / 2), "
            "alpha_bar_k = f(k) / f(0)",
            10,
        ),
    ]


register(
    Exercise(
        name="ddpm_forward_and_reverse",
        chapter=8,
        function="my_ddpm_forward_and_reverse",
        reference=reference,
        cases=_cases,
        solutions=(q_sample, ddpm_step),
        compare=_compare,
    )
)
