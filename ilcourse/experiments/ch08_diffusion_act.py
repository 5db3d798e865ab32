"""Chapter 8 — Diffusion Policy and ACT on the obstacle task: who gets around, and on which side.

The task, the learners with their settings and the scores are :mod:`ilcourse.tasks.obstacle`;
this module defines the experiments: the comparison (``diffusion-act``), its repetition over
training seeds (``diffusion-act-seeds``) and the sweep over chunk lengths (``chunk-length``).
"""

from __future__ import annotations

import copy
import dataclasses
from functools import cache, partial

import numpy as np

from ..experts.obstacle import obstacle_demonstrations
from ..progress import track
from ..seeding import Seed, generator
from ..tasks.obstacle import (
    CHAIN_LEVELS,
    DENOISING_STEPS,
    EXECUTE,
    LABELS,
    METHODS,
    N_DEMOS,
    PRED_HORIZON,
    SPEC,
    Trained,
    obstacle_scores,
    run_seeds,
    start_window,
    time_per_chunk,
    train_learner,
)
from . import experiment

CHUNK_LENGTHS = (1, 2, 4, 8, 16)


def _paths(chunks, starts) -> list:
    return [np.round(SPEC.path(s, c), 3).tolist() for s, c in zip(starts, chunks, strict=True)]


def chunk_samples(trained: dict[str, Trained], demos, n: int = 40, seed: Seed = 0) -> dict:
    """Open-loop paths of the chunks each learner predicts at the start (Figure 8.2).

    Diffusion Policy: ``n`` samples from the one window at (0, −1). ACT: z = 0 from 11 starts
    across the start interval (``act``), and ``n`` latents drawn from the prior at (0, −1)
    (``act-prior``). MSE on chunks: its one chunk. Expert: its first 16 steps in the
    demonstrations whose start is within 0.05 of x = 0.
    """
    rng = generator(seed)
    origin = SPEC.start
    out = {
        "expert": [
            np.round(t.states[: PRED_HORIZON + 1], 3).tolist()
            for t in demos
            if abs(t.states[0][0]) < 0.05
        ]
    }
    mse_chunks = trained["mse-chunks"].result.model
    out["mse-chunks"] = _paths(mse_chunks.predict(start_window(), rng), [origin])
    dp = trained["diffusion"].result.model
    out["diffusion"] = _paths(dp.sample(np.repeat(start_window(), n, 0), rng), [origin] * n)
    act = trained["act"].result.model
    xs = np.linspace(-SPEC.start_spread, SPEC.start_spread, 11)
    out["act"] = _paths(
        act.predict(np.concatenate([start_window(x) for x in xs])), [(x, origin[1]) for x in xs]
    )
    out["act_starts"] = xs.round(3).tolist()
    z = rng.standard_normal((n, act.latent))
    out["act-prior"] = _paths(act.predict(np.repeat(start_window(), n, 0), z=z), [origin] * n)
    return out


def denoising_chains(
    model, n: int = 40, seed: Seed = 0, levels: tuple[int, ...] = CHAIN_LEVELS
) -> dict:
    """Open-loop paths of ``n`` chunks at the given levels of the DDPM chain and of a 10-step
    DDIM chain of a diffusion ``model``, from the same noise at (0, −1).

    A chain that skips a level (DDIM) is shown at the last level it visited at or above it.
    Returns {"ddpm": {level: paths}, "ddim": {level: paths}} with string keys.
    """
    out = {}
    for name, n_steps in (("ddpm", None), ("ddim", 10)):
        chain = dict(model.chain(np.repeat(start_window(), n, 0), generator(seed), n_steps))
        visited = sorted(chain)
        out[name] = {
            str(k): _paths(chain[min(v for v in visited if v >= k)], [SPEC.start] * n)
            for k in levels
        }
    return out


def _scores(trained: Trained, keep: int = 0, policy=None) -> dict:
    row = obstacle_scores(policy or trained.result.policy, keep=keep)
    return row | {"train_seconds": trained.seconds}


def _compare(seed: Seed, keep: int = 0) -> tuple[dict, dict[str, Trained], object]:
    demo_seed, train_seed = run_seeds(seed)
    demos, _ = obstacle_demonstrations(N_DEMOS, seed=demo_seed)
    trained = {m: train_learner(m, demos, train_seed) for m in METHODS}
    rows = {m: _scores(t, keep) for m, t in trained.items()}
    act = trained["act"]
    receding = dataclasses.replace(act.result.policy, execute=EXECUTE, ensemble_m=None)
    rows["act-receding"] = _scores(act, keep, receding)
    return rows, trained, demos


def _without(rows: dict, keys: tuple[str, ...] = ("paths",)) -> dict:
    return {m: {k: v for k, v in row.items() if k not in keys} for m, row in rows.items()}


@experiment("diffusion-act", chapter=8)
def diffusion_act(seed: int = 0, n_keep: int = 20) -> dict:
    """MSE BC, Diffusion Policy and ACT trained on the same demonstrations: success and sides,
    chunks, denoising steps.

    Returns ``methods`` ({method: success, collision, left, right, jerk, ms_per_chunk,
    train_seconds, paths (the first ``n_keep`` evaluation paths)}, with ``act-receding``: the
    same ACT model executed 8 of 16 steps instead of ensembled), ``samples``
    (:func:`chunk_samples`), ``chains`` (:func:`denoising_chains`), ``act_kl`` (ACT's KL
    term over its last 100 training steps), ``start_action`` (the single-action MSE
    policy's first command at (0, −1)) and ``denoising`` ({steps: evaluation of the diffusion
    policy with that many DDIM steps, or ``ddpm``: the full 100-step chain}) and ``timing``
    (:func:`~ilcourse.tasks.obstacle.time_per_chunk` of every sampler: ``ddpm``, the DDIM
    step counts, ``act``, ``mse-chunks`` and ``mse``; the ``ms_per_chunk`` of the rows above
    are timed during the evaluation episodes, once each, and vary with the load). The run is
    cached per process (the chapter's tables and its denoising simulation share it); each
    call returns a copy.
    """
    return copy.deepcopy(_diffusion_act(seed, n_keep))


@cache
def _diffusion_act(seed: int, n_keep: int) -> dict:
    from ..nets import torch_threads

    with torch_threads(1):  # one thread is fastest for these small networks
        return _diffusion_act_run(seed, n_keep)


def _diffusion_act_run(seed: int, n_keep: int) -> dict:
    rows, trained, demos = _compare(seed, keep=n_keep)
    dp = trained["diffusion"].result.model
    dp_policy = trained["diffusion"].result.policy
    denoising = {
        str(n): obstacle_scores(
            dataclasses.replace(dp_policy, predict=partial(dp.sample, n_steps=n))
        )
        for n in DENOISING_STEPS
    }
    denoising["ddpm"] = rows["diffusion"]
    models = {m: trained[m].result.model for m in ("act", "mse-chunks", "mse")}
    out = {
        "methods": rows,
        "labels": LABELS,
        "samples": chunk_samples(trained, demos, seed=seed),
        "chains": denoising_chains(dp, seed=seed),
        "act_kl": float(np.mean([h["kl"] for h in trained["act"].result.history[-100:]])),
        "start_action": models["mse"].predict(start_window())[0, 0].round(4).tolist(),
        "denoising": _without(denoising, ("paths", "train_seconds")),
    }
    window = start_window()
    rng = generator(seed)  # the timing draws its own noise: no result above depends on it
    samplers = {"ddpm": lambda: dp.sample(window, rng)} | {
        str(n): lambda n=n: dp.sample(window, rng, n_steps=n) for n in DENOISING_STEPS
    }
    samplers |= {m: lambda m=m: models[m].predict(window, rng) for m in models}
    out["timing"] = time_per_chunk(samplers)
    return out


@experiment("diffusion-act-seeds", chapter=8)
def diffusion_act_seeds(seed: int = 0, n_seeds: int = 3, progress: bool = False) -> dict:
    """The comparison of ``diffusion-act`` repeated for the seeds seed, …, seed + n_seeds − 1
    (stored; about 5 minutes).

    Each seed draws its own demonstrations and trains its own learners; the evaluation
    episodes are the same. Returns ``seeds`` (the list of seeds) and ``runs`` ({method: [row
    per seed]}), rows as in ``diffusion-act`` without paths. ``progress``: a bar with one tick
    per seed (:func:`~ilcourse.progress.track`).
    """
    seeds = list(range(seed, seed + n_seeds))
    per_seed = [
        _without(_compare(s)[0])
        for s in track(seeds, desc="diffusion-act-seeds", unit="seed", progress=progress)
    ]
    return {"seeds": seeds, "runs": {m: [rows[m] for rows in per_seed] for m in per_seed[0]}}


@experiment("chunk-length", chapter=8)
def chunk_length(
    seed: int = 0,
    n_seeds: int = 2,
    lengths: tuple[int, ...] = CHUNK_LENGTHS,
    progress: bool = False,
) -> dict:
    """Prediction horizon H against success and jerk, for Diffusion Policy and MSE BC on chunks
    (stored; about 25 minutes).

    Each H executes max(1, H/2) steps per chunk (8 of 16, as in Chi et al.); the random seeds are
    those of ``diffusion-act-seeds``. Returns ``lengths``, ``seeds`` and ``runs`` ({method:
    {H: [row per seed]}}), rows as in ``diffusion-act`` without paths. ``progress``: a bar with
    one tick per trained learner (:func:`~ilcourse.progress.track`).
    """
    seeds = list(range(seed, seed + n_seeds))
    runs: dict[str, dict[str, list]] = {"mse-chunks": {}, "diffusion": {}}
    data = {}  # per seed: its demonstrations and its training seed
    for s in seeds:
        demo_seed, train_seed = run_seeds(s)
        data[s] = obstacle_demonstrations(N_DEMOS, seed=demo_seed)[0], train_seed
    cells = [(s, method, h) for s in seeds for method in runs for h in lengths]
    for s, method, h in track(cells, desc="chunk-length", progress=progress):
        trained = train_learner(method, *data[s], pred_horizon=h)
        runs[method].setdefault(str(h), []).append(_without({0: _scores(trained)})[0])
    return {"lengths": list(lengths), "seeds": seeds, "runs": runs}
