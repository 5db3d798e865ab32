"""Tabular behavioral cloning on 10^6 (state, action) pairs: the package's count vs a Python loop.

Run with ``.venv/bin/python benchmarks/bc_tabular.py``; both run in the same process on the
same data, and the results are checked to be equal. The table is written to
``benchmarks/results/bc_tabular.md`` for the book's appendix.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from ilcourse.learners import behavioral_clone_tabular

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import cases, report  # noqa: E402

N_PAIRS, N_STATES, N_ACTIONS = 1_000_000, 1_000, 4


def python_loop(states, actions, n_states, n_actions):
    """A naive first implementation: one Python-level increment per pair."""
    counts = np.ones((n_states, n_actions))
    for s, a in zip(states.tolist(), actions.tolist(), strict=True):
        counts[s, a] += 1
    return counts / counts.sum(axis=1, keepdims=True)


def best_of(fn, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    rng = np.random.default_rng(0)
    states, actions = rng.integers(0, N_STATES, N_PAIRS), rng.integers(0, N_ACTIONS, N_PAIRS)
    np.testing.assert_allclose(
        behavioral_clone_tabular((states, actions), N_STATES, N_ACTIONS),
        python_loop(states, actions, N_STATES, N_ACTIONS),
    )
    ours = lambda: behavioral_clone_tabular((states, actions), N_STATES, N_ACTIONS)  # noqa: E731
    loop = lambda: python_loop(states, actions, N_STATES, N_ACTIONS)  # noqa: E731
    timed = (("ilcourse (np.bincount)", ours, 5), ("Python loop", loop, 1))  # name, fn, repeats
    seconds = {name: best_of(fn, repeats) for name, fn, repeats in cases("bc_tabular", timed)}
    vectorised = seconds["ilcourse (np.bincount)"]
    rows = [
        {"implementation": name, "seconds": t, "rate": N_PAIRS / t, "relative": t / vectorised}
        for name, t in seconds.items()
    ]
    report(
        "bc_tabular",
        f"tabular BC, {N_PAIRS:,} pairs, {N_STATES} states x {N_ACTIONS} actions "
        "(best time, same data, equal results)",
        {
            "implementation": ("implementation", str),
            "seconds": ("seconds", lambda v: f"{v:.4f}"),
            "rate": ("pairs per second", lambda v: f"{v:,.0f}"),
            "relative": ("time / ilcourse's", lambda v: f"{v:.0f}x"),
        },
        rows,
        notes=[
            f"{N_PAIRS:,} random pairs over {N_STATES} states and {N_ACTIONS} actions; "
            "best of 5 runs (the loop: 1 run); both give the same policy."
        ],
        packages=("numpy",),
    )


if __name__ == "__main__":
    main()
