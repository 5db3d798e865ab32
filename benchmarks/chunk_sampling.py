"""Time to produce one action chunk for one observation: chapter 8's learners side by side.

The cost of a call depends on the networks' sizes and the number of network evaluations, not
on their weights, so the learners are built with chapter 8's architectures and trained for a
single step on chapter 8's demonstrations; chapter 8 times its trained models the same way
(:func:`ilcourse.tasks.obstacle.time_per_chunk`: a warm-up call, then the
median of 25 calls per sampler, round-robin, one torch thread). The table is written to
``benchmarks/results/chunk_sampling.md`` for the book's appendix. It checks nothing against a
threshold. Run with ``.venv/bin/python benchmarks/chunk_sampling.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from ilcourse.experts.obstacle import obstacle_demonstrations
from ilcourse.learners.act import fit_act
from ilcourse.learners.action_chunks import fit_chunk_regressor
from ilcourse.learners.diffusion_policy import fit_diffusion_policy
from ilcourse.progress import on_a_terminal
from ilcourse.tasks import obstacle as task

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import report  # noqa: E402


def main() -> int:
    demos, _ = obstacle_demonstrations(task.N_DEMOS, seed=0)
    shape = {"obs_horizon": task.OBS_HORIZON, "pred_horizon": task.PRED_HORIZON, "seed": 0}
    dp = fit_diffusion_policy(demos, steps=1, **shape).model
    act = fit_act(demos, steps=1, **shape).model
    mse_chunks = fit_chunk_regressor(demos, epochs=1, **shape).model
    mse = fit_chunk_regressor(demos, epochs=1, **(shape | {"pred_horizon": 1})).model
    window, rng = task.start_window(), np.random.default_rng(0)
    samplers = {"Diffusion Policy, DDPM (100 steps)": (lambda: dp.sample(window, rng), 100)}
    samplers |= {
        f"Diffusion Policy, DDIM ({n} step{'s' * (n > 1)})": (
            lambda n=n: dp.sample(window, rng, n_steps=n),
            n,
        )
        for n in task.DENOISING_STEPS
    }
    samplers |= {
        "ACT (z = 0)": (lambda: act.predict(window, rng), 1),
        "MSE BC, 16-step chunks": (lambda: mse_chunks.predict(window, rng), 1),
        "MSE BC, single actions": (lambda: mse.predict(window, rng), 1),
    }
    timing = task.time_per_chunk(
        {name: f for name, (f, _) in samplers.items()}, progress=on_a_terminal()
    )
    rows = [
        {
            "learner": name,
            "evaluations": n,
            "ms": timing["ms"][name],
            "per evaluation": timing["ms"][name] / n,
        }
        for name, (_, n) in samplers.items()
    ]
    ms = lambda v: f"{v:.3f}"  # noqa: E731
    report(
        "chunk_sampling",
        "Milliseconds to produce one chunk for one observation (chapter 8's networks)",
        {
            "learner": ("learner", str),
            "evaluations": ("network evaluations", str),
            "ms": ("ms per chunk", ms),
            "per evaluation": ("ms per evaluation", ms),
        },
        rows,
        notes=[
            f"Median of {timing['repeats']} calls per sampler after a warm-up, round-robin, "
            f"{timing['threads']} torch thread; the networks have chapter 8's sizes (their "
            "weights do not change the cost)."
        ],
        packages=("torch", "numpy"),
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
