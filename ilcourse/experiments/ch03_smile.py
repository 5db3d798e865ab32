"""Chapter 3 — SMILe: mixing policies instead of aggregating data."""

from __future__ import annotations

import numpy as np

from ..envs.discretize import track_discretizer
from ..envs.track import TrackEnv, TrackSpec
from ..experts.track import TrackExpert
from ..learners import TabularLearner, dagger, expert_probability, smile
from . import experiment
from .ch02_dagger import WIDE, track_scores

SPEC = TrackSpec(horizon=50)


def road_learner(n_bins: int) -> TabularLearner:
    return TabularLearner(3, discretizer=track_discretizer(SPEC, n_bins=n_bins))


@experiment("smile-vs-dagger", chapter=3)
def smile_vs_dagger(seed: int = 0, n_iters: int = 6, beta: float = 0.3, budgets: tuple[int, ...] = (250, 500, 1000), n_eval: int = 500) -> dict:
    """SMILe against DAgger on the road with the same number of expert queries, for two table resolutions.

    Both run ``n_iters`` rounds of ``steps`` expert-labelled states from the wide start
    (DAgger's round 0 is ``steps`` steps of the expert itself), so each uses
    ``n_iters * steps`` expert queries. Keys: ``rows`` with ``bins, steps, queries,
    SMILe_cost, SMILe_success, DAgger_cost, DAgger_success`` (from the wide start) and
    ``expert_cost``.
    """
    expert = TrackExpert(SPEC)
    env = TrackEnv(SPEC, start_spread=WIDE)
    rows = []
    for n_bins in (24, 12):
        learner = road_learner(n_bins)
        for steps in budgets:
            mix = smile(env, expert, n_iters, beta, steps, learner=learner, seed=seed)
            pi, _ = dagger(env, expert, n_iters, steps, learner=learner, seed=seed)
            s, d = track_scores(SPEC, mix, WIDE, n_eval, seed + 1), track_scores(SPEC, pi, WIDE, n_eval, seed + 1)
            rows.append({"bins": n_bins, "steps": steps, "queries": mix.history[-1]["expert_queries"], "SMILe_cost": s["cost"],
                         "SMILe_success": s["success"], "DAgger_cost": d["cost"], "DAgger_success": d["success"]})
    return {"rows": rows, "expert_cost": track_scores(SPEC, expert, WIDE, n_eval, seed + 1)["cost"]}


@experiment("smile-beta", chapter=3)
def smile_beta(seed: int = 0, betas: tuple[float, ...] = (0.1, 0.3, 0.6, 0.9), n_iters: int = 6, steps: int = 1000, n_seeds: int = 5,
               n_eval: int = 300) -> dict:
    """How SMILe's beta trades the speed of the hand-off from the expert against stability.

    For each beta, ``n_seeds`` runs of SMILe (12-bin table, ``n_iters`` rounds of
    ``steps`` states from the wide start). Keys: ``rows`` with ``beta``,
    ``expert_share`` (the expert's share of the actions executed while collecting,
    exact), ``last_round_expert`` (its probability in the last round),
    ``worst_collection_cost`` (mean over seeds of the costliest round's mean episode
    cost while collecting: what the learner's mistakes cost during training),
    ``final_cost`` and ``final_cost_std`` (the final mixture, across seeds).
    """
    expert = TrackExpert(SPEC)
    env = TrackEnv(SPEC, start_spread=WIDE)
    rows = []
    for beta in betas:
        finals, worst = [], []
        for k in range(n_seeds):
            mix = smile(env, expert, n_iters, beta, steps, learner=road_learner(12), seed=seed * 100 + k)
            finals.append(track_scores(SPEC, mix, WIDE, n_eval, seed * 100 + k + 1)["cost"])
            worst.append(max(-h["mean_return"] for h in mix.history))
        probs = [expert_probability(r, beta) for r in range(1, n_iters + 1)]
        rows.append({"beta": beta, "expert_share": round(float(np.mean(probs)), 4), "last_round_expert": round(probs[-1], 4),
                     "worst_collection_cost": round(float(np.mean(worst)), 3), "final_cost": round(float(np.mean(finals)), 3),
                     "final_cost_std": round(float(np.std(finals)), 3)})
    return {"rows": rows}
