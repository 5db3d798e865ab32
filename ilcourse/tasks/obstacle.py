"""Chapter 8's task: around the obstacle, the chunk learners with their settings, the scores.

Every learner sees the same :data:`N_DEMOS` expert episodes of
:mod:`ilcourse.experts.obstacle`, cut into (window, chunk) pairs with observation horizon
:math:`T_o = 2`, and is scored (:func:`obstacle_scores`) on the same :data:`N_EPISODES`
seeded episodes. The settings follow the papers: prediction horizon 16 with 8 executed
steps and K = 100 noise levels for Diffusion Policy; KL weight 10, a 32-dimensional latent,
z = 0 and temporal ensembling for ACT. :func:`time_per_chunk` times the samplers the way
chapter 8 and the chunk-sampling benchmark report them.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .._validation import check_choice
from ..data import rollout
from ..envs.obstacle import ObstacleEnv, ObstacleSpec
from ..learners.action_chunks import (
    ChunkPolicy,
    ChunkResult,
    action_jerk,
    fit_chunk_regressor,
    side_taken,
)
from ..progress import track
from ..seeding import Seed, spawn

SPEC = ObstacleSpec()
N_DEMOS = 100
N_EPISODES = 100
EVAL_SEED = 2026  # the same evaluation starts for every learner and training seed
OBS_HORIZON, PRED_HORIZON, EXECUTE, ENSEMBLE_M = 2, 16, 8, 0.1
METHODS = ("mse", "mse-chunks", "diffusion", "act")
LABELS = {
    "mse": "MSE BC, single actions",
    "mse-chunks": "MSE BC, 16-step chunks",
    "diffusion": "Diffusion Policy (DDPM, 100 steps)",
    "act": "ACT (z = 0, temporal ensembling)",
    "act-receding": "ACT (z = 0, 8 of 16 executed)",
}
DENOISING_STEPS = (1, 2, 5, 10, 20, 50)  # DDIM sub-sequences; the full DDPM chain is "ddpm"
CHAIN_LEVELS = (100, 80, 60, 45, 30, 20, 12, 6, 3, 0)  # where the denoising chains are shown
TIMING_REPEATS, TIMING_THREADS = 25, 1  # median of 25 calls per sampler, one torch thread


@dataclass
class Trained:
    """A trained learner: its ``method``, the learner's ``result`` and the training time."""

    method: str
    result: ChunkResult
    seconds: float


def run_seeds(seed: Seed) -> tuple[np.random.SeedSequence, np.random.SeedSequence]:
    """The two seeds of one training run with ``seed``: the demonstrations' and the learners'."""
    demo_seed, train_seed = spawn(seed, 2)
    return demo_seed, train_seed


def start_window(x: float = 0.0, y: float = SPEC.start[1]) -> np.ndarray:
    """The observation window (1, T_o, 2) of a robot standing at (x, y) at an episode's start."""
    return np.full((1, OBS_HORIZON, 2), (x, y), dtype=np.float32)


def train_learner(method: str, demos, seed: Seed, pred_horizon: int = PRED_HORIZON) -> Trained:
    """Train ``method`` (one of :data:`METHODS`) on ``demos`` with prediction horizon
    ``pred_horizon`` (1 for "mse"); receding horizon executes max(1, min(8, H/2)) steps."""
    check_choice(method, "method", METHODS)
    horizon = 1 if method == "mse" else pred_horizon
    common = {"obs_horizon": OBS_HORIZON, "pred_horizon": horizon, "seed": seed}
    execute = max(1, min(EXECUTE, horizon // 2))
    t0 = time.perf_counter()
    if method in ("mse", "mse-chunks"):
        result = fit_chunk_regressor(demos, execute=execute, **common)
    elif method == "diffusion":
        from ..learners.diffusion_policy import fit_diffusion_policy

        result = fit_diffusion_policy(demos, execute=execute, **common)
    else:
        from ..learners.act import fit_act

        result = fit_act(demos, ensemble_m=ENSEMBLE_M, **common)
    return Trained(method, result, time.perf_counter() - t0)


def obstacle_scores(policy: ChunkPolicy, n_episodes: int = N_EPISODES, keep: int = 0) -> dict:
    """Success, collision and side shares, jerk and the time per predicted chunk of ``policy``
    over the evaluation episodes (:func:`ilcourse.data.rollout` with :data:`EVAL_SEED`).

    ``keep`` paths are returned (rounded) for figures. The networks run with one torch thread.
    """
    from ..nets import torch_threads

    seconds: list[float] = []

    def timed(window, rng):
        t0 = time.perf_counter()
        out = policy.predict(window, rng)
        seconds.append(time.perf_counter() - t0)
        return out

    run = dataclasses.replace(policy, predict=timed)
    with torch_threads(1):
        episodes = rollout(ObstacleEnv(SPEC), run, n_episodes, seed=EVAL_SEED)
    sides = np.array([side_taken(t.observations) for t in episodes])
    return {
        "success": float(np.mean([t.info["success"] for t in episodes])),
        "collision": float(np.mean([t.info["collision"] for t in episodes])),
        "left": float(np.mean(sides == -1)),
        "right": float(np.mean(sides == 1)),
        "jerk": float(np.mean([action_jerk(t.actions) for t in episodes])),
        "ms_per_chunk": 1000 * float(np.mean(seconds)),
        "paths": [np.round(t.observations, 3).tolist() for t in episodes[:keep]],
    }


def time_per_chunk(
    samplers: dict[str, Callable[[], object]],
    repeats: int = TIMING_REPEATS,
    threads: int = TIMING_THREADS,
    progress: bool = False,
) -> dict:
    """Median wall-clock milliseconds of one call of each sampler (one chunk, one observation).

    Every sampler is called once to warm up, then ``repeats`` times round-robin, so that a
    change of load on the machine falls on all of them alike; torch runs with ``threads``
    threads. Returns ``ms`` ({name: median}), ``repeats`` and ``threads``. ``progress``: a bar
    with one tick per round (:func:`~ilcourse.progress.track`).
    """
    from ..nets import torch_threads

    times: dict[str, list[float]] = {name: [] for name in samplers}
    with torch_threads(threads):
        for f in samplers.values():
            f()
        for _ in track(range(repeats), desc="timing", unit="round", progress=progress):
            for name, f in samplers.items():
                t0 = time.perf_counter()
                f()
                times[name].append(time.perf_counter() - t0)
    return {
        "ms": {name: 1000 * float(np.median(t)) for name, t in times.items()},
        "repeats": repeats,
        "threads": threads,
    }
