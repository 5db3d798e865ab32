"""Wall-clock to imitate the CartPole expert from one trajectory: ilcourse's GAIL against the
`imitation` library's.

Both learn from the same single 500-step expert trajectory and are stopped when the greedy
policy's mean return over 10 fixed evaluation episodes first reaches 95 % of the expert's
(475); evaluation time is excluded from both clocks. ilcourse runs its default, unbiased
set-up (logit reward with absorbing states), under which the frozen-discriminator control
fails (printed alongside). `imitation` runs its tutorial settings (stable-baselines3 PPO)
in its own environment, ``benchmarks/.imitation-env`` (created on first use, as for
``irl_passes.py``). The benchmark fails unless ilcourse reaches the bar, in the median over
the seeds, at least 10x sooner. The table is written to ``benchmarks/results/gail_cartpole.md``
for the book's appendix. Run with ``.venv/bin/python benchmarks/gail_cartpole.py``.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import gymnasium as gym
import numpy as np

from ilcourse.data import rollout
from ilcourse.experts.classic_control import expert_demonstrations
from ilcourse.learners.gail import gail

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import cases, report  # noqa: E402
from irl_passes import imitation_python  # noqa: E402  (the shared environment builder)

BAR, BUDGET, EVERY, SEEDS = 475.0, 400_000, 4, (0, 1, 2)


def greedy_return(policy) -> float:
    episodes = rollout(gym.make("CartPole-v1"), policy, n_episodes=10, seed=1000)
    return float(episodes.returns().mean())


def ilcourse_run(demo, seed: int, frozen: bool = False) -> dict:
    clock = {"eval": 0.0, "steps": None, "score": None, "rounds": 0}

    def callback(policy, row) -> bool:
        clock["rounds"] += 1
        if clock["rounds"] % EVERY:
            return False
        t = time.perf_counter()
        clock["score"] = greedy_return(policy)
        clock["eval"] += time.perf_counter() - t
        if clock["score"] >= BAR:
            clock["steps"] = row["steps"]
            return True
        return False

    start = time.perf_counter()
    gail(
        demo,
        "CartPole-v1",
        total_steps=BUDGET if not frozen else 40_960,
        seed=seed,
        frozen=frozen,
        callback=callback,
    )
    return {
        "steps": clock["steps"],
        "seconds": time.perf_counter() - start - clock["eval"],
        "score": clock["score"],
    }


def imitation_run(python: Path, demo, seed: int) -> dict:
    with tempfile.TemporaryDirectory() as tmp:
        src, out = Path(tmp) / "demo.npz", Path(tmp) / "out.npz"
        np.savez(
            src,
            obs=demo.observations,
            acts=demo.actions,
            terminal=demo.terminated,
            seed=seed,
            bar=BAR,
            budget=BUDGET,
        )
        subprocess.run(
            [
                str(python),
                str(Path(__file__).with_name("_imitation_gail_worker.py")),
                str(src),
                str(out),
            ],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        res = np.load(out)
        steps = int(res["steps"])
        return {"steps": steps if steps > 0 else None, "seconds": float(res["seconds"])}


def main() -> int:
    python = imitation_python()
    demo = expert_demonstrations("CartPole-v1", 1, seed=100)[0]
    rows = []
    for seed in cases("gail_cartpole", SEEDS):
        ours = ilcourse_run(demo, seed)
        control = ilcourse_run(demo, seed, frozen=True)
        theirs = (
            imitation_run(python, demo, seed)
            if python is not None
            else {"steps": None, "seconds": None}
        )
        ratio = theirs["seconds"] / ours["seconds"] if ours["steps"] and theirs["steps"] else None
        rows.append(
            {
                "seed": seed,
                "our steps": ours["steps"],
                "ours": ours["seconds"],
                "their steps": theirs["steps"],
                "theirs": theirs["seconds"],
                "ratio": ratio,
                "control": control["score"],
            }
        )
    ratios = [row["ratio"] for row in rows if row["ratio"] is not None]
    median = float(np.median(ratios)) if ratios else float("nan")
    steps, seconds = (lambda v: f"{v:,}"), (lambda v: f"{v:.1f}")
    report(
        "gail_cartpole",
        "GAIL on CartPole from one expert trajectory: time to 95 % of the expert's return",
        {
            "seed": ("seed", str),
            "our steps": ("ilcourse steps", steps),
            "ours": ("ilcourse s", seconds),
            "their steps": ("imitation steps", steps),
            "theirs": ("imitation s", seconds),
            "ratio": ("imitation / ilcourse", lambda v: f"{v:.1f}x"),
            "control": ("frozen control's return", seconds),
        },
        rows,
        notes=[
            f"Median time ratio over the seeds {median:.1f}x. Steps are environment steps until "
            f"the greedy policy's mean return over 10 fixed episodes first reached {BAR:.0f} "
            f"(checked every {EVERY} rounds; evaluation time excluded); a dash: not reached "
            f"within {BUDGET:,} steps. The frozen control (discriminator never trained) is run "
            "for 40,960 steps."
        ],
        packages=("torch", "gymnasium", "numpy"),
    )
    return 0 if median >= 10 else 1


if __name__ == "__main__":
    raise SystemExit(main())
