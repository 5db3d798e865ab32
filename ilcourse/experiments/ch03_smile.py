"""Chapter 3 — SMILe: mixing policies instead of aggregating data."""

from __future__ import annotations

import numpy as np

from ..envs.track import TrackEnv, simulate_track
from ..experts.track import TrackExpert
from ..learners import dagger, expert_probability, smile
from ..policies import MixturePolicy, Policy
from ..progress import track
from ..seeding import as_int, spawn
from ..tasks.road import SPEC, WIDE, repetition_seeds, road_learner, track_scores
from . import experiment


@experiment("smile-vs-dagger", chapter=3)
def smile_vs_dagger(
    seed: int = 0,
    n_iters: int = 6,
    mixing_rate: float = 0.3,
    budgets: tuple[int, ...] = (250, 500, 1000),
    n_eval: int = 500,
) -> dict:
    """SMILe against DAgger on the road with the same expert queries, for two table resolutions.

    Both run ``n_iters`` rounds of ``steps`` expert-labelled states from the wide start
    (DAgger's round 0 is ``steps`` steps of the expert itself, like SMILe's round 1, where the
    expert acts with probability 1; DAgger's rounds 1 .. n_iters - 1 match SMILe's rounds
    2 .. n_iters), so each uses
    ``n_iters * steps`` expert queries. Keys: ``rows`` with ``bins, steps, queries,
    SMILe_cost, SMILe_success, DAgger_cost, DAgger_success`` (from the wide start),
    ``expert_cost``, ``mixing_rate`` and ``n_iters``. Both learners run on the same seed.

    ``same_labels`` has one row per row of ``rows`` (same ``bins, steps, queries``) with

    ``BC_labels, BC_cost, BC_success``
        the control: the same table cloning the expert's own episodes from the wide start (as
        in SMILe's round 1, on their own seed) with at least ``queries`` pairs, scored on the
        same evaluation episodes;
    ``uncovered``, ``uncovered_all``
        for each component of SMILe's final mixture, the share of the steps in which it was
        drawn (over the evaluation episodes) that fell in a cell where its round's data had no
        pair, and that share over all steps;
    ``BC_uncovered``
        the same share for the control: of its steps over the evaluation episodes, those in a
        cell its own data never visited.
    """
    # A third child for the control: children are positional, so the first two are those of
    # ``spawn(seed, 2)`` and every other number of the run is unchanged.
    run_seed, eval_seed, control_seed = (as_int(s) for s in spawn(seed, 3))
    expert = TrackExpert(SPEC)
    env = TrackEnv(SPEC, start_spread=WIDE)
    rows, same_labels = [], []
    for n_bins in (24, 12):
        learner = road_learner(SPEC, n_bins)
        for steps in budgets:
            data = []  # each round's dataset, as SMILe hands it to the learner

            def recording(demos, learner=learner, data=data):
                data.append(demos)
                return learner(demos)

            mix = smile(env, expert, n_iters, mixing_rate, steps, learner=recording, seed=run_seed)
            pi = dagger(env, expert, n_iters, steps, learner=learner, seed=run_seed).policy
            s, d = (
                track_scores(SPEC, mix.policy, WIDE, n_eval, eval_seed),
                track_scores(SPEC, pi, WIDE, n_eval, eval_seed),
            )
            rows.append(
                {
                    "bins": n_bins,
                    "steps": steps,
                    "queries": mix.history[-1]["expert_queries"],
                    "SMILe_cost": s["cost"],
                    "SMILe_success": s["success"],
                    "DAgger_cost": d["cost"],
                    "DAgger_success": d["success"],
                }
            )
            queries = mix.history[-1]["expert_queries"]
            control = simulate_track(
                SPEC, expert, -(-queries // SPEC.horizon), start_spread=WIDE, seed=control_seed
            )
            clone = learner(control).policy
            bc = track_scores(SPEC, clone, WIDE, n_eval, eval_seed)
            same_labels.append(
                {
                    "bins": n_bins,
                    "steps": steps,
                    "queries": queries,
                    "BC_labels": control.n_pairs,
                    "BC_cost": bc["cost"],
                    "BC_success": bc["success"],
                    "BC_uncovered": _clone_uncovered(clone, control, n_eval, eval_seed),
                    **_uncovered(mix.policy, data, n_eval, eval_seed),
                }
            )
    return {
        "rows": rows,
        "same_labels": same_labels,
        "expert_cost": track_scores(SPEC, expert, WIDE, n_eval, eval_seed)["cost"],
        "mixing_rate": mixing_rate,
        "n_iters": n_iters,
    }


class _Recording(Policy):
    """A policy that keeps the observations it is asked to act on (and acts as ``policy``)."""

    def __init__(self, policy) -> None:
        self.policy, self.seen = policy, []

    def reset(self) -> None:
        self.policy.reset()

    def act(self, obs, rng=None):
        self.seen.append(np.asarray(obs)[None])
        return self.policy.act(obs, rng)

    def act_batch(self, obs, rng=None):
        self.seen.append(np.array(obs))
        return self.policy.act_batch(obs, rng)


def _uncovered(mixture: MixturePolicy, data: list, n_eval: int, eval_seed) -> dict:
    """Per component of a SMILe mixture of tables: the share of the steps it acts on (in the
    ``n_eval`` evaluation episodes from the wide start) in cells its own round's data never
    visited, and that share over all steps. The recorded mixture acts exactly as ``mixture``."""
    recorders = [_Recording(c) for c in mixture.components]
    simulate_track(
        SPEC, MixturePolicy(recorders, mixture.weights), n_eval, start_spread=WIDE, seed=eval_seed
    )
    shares, missed, drawn = [], 0, 0
    for component, recorder, demos in zip(mixture.components, recorders, data, strict=True):
        disc = component.discretizer
        seen = disc(np.concatenate(recorder.seen)) if recorder.seen else np.array([], int)
        new = ~np.isin(seen, disc(np.asarray(demos.states)))
        shares.append(round(float(new.mean()), 3) if new.size else 0.0)
        missed, drawn = missed + int(new.sum()), drawn + new.size
    return {"uncovered": shares, "uncovered_all": round(missed / drawn, 3)}


def _clone_uncovered(clone, demos, n_eval: int, eval_seed) -> float:
    """The share of a table clone's steps (in the ``n_eval`` evaluation episodes from the wide
    start) in cells its data ``demos`` never visited. The clone is deterministic, so these are the
    episodes it is scored on."""
    recorder = _Recording(clone)
    simulate_track(SPEC, recorder, n_eval, start_spread=WIDE, seed=eval_seed)
    disc = clone.discretizer
    seen = disc(np.concatenate(recorder.seen))
    return round(float((~np.isin(seen, disc(np.asarray(demos.states)))).mean()), 3)


@experiment("smile-beta", chapter=3)
def smile_beta(
    seed: int = 0,
    mixing_rates: tuple[float, ...] = (0.1, 0.3, 0.6, 0.9),
    n_iters: int = 6,
    steps: int = 1000,
    n_seeds: int = 5,
    n_eval: int = 300,
    progress: bool = False,
) -> dict:
    """How SMILe's mixing rate β trades safe collection against the quality of the final mixture.

    For each mixing rate, ``n_seeds`` runs of SMILe (12-bin table, ``n_iters`` rounds of
    ``steps`` states from the wide start; the same seeds for every rate). Keys: ``rows``
    with ``mixing_rate``, ``expert_share`` (the expected share of the actions executed by
    the expert while collecting, computed exactly from the schedule), ``last_round_expert``
    (its probability in the last round, to four significant digits),
    ``worst_collection_cost`` (mean over seeds of the costliest round's mean episode
    cost while collecting: what the learner's mistakes cost during training),
    ``final_cost`` and ``final_cost_std`` (the final mixture, across seeds). ``progress``: a
    bar with one tick per run (:func:`~ilcourse.progress.track`).
    """
    cells = [(rate, seeds) for rate in mixing_rates for seeds in repetition_seeds(seed, n_seeds)]
    runs = [
        _smile_run(rate, *seeds, n_iters, steps, n_eval)
        for rate, seeds in track(cells, desc="smile-beta", progress=progress)
    ]
    return {
        "rows": [
            _mixing_rate_row(rate, runs[i * n_seeds : (i + 1) * n_seeds], n_iters)
            for i, rate in enumerate(mixing_rates)
        ]
    }


def _smile_run(
    mixing_rate: float, run_seed: int, eval_seed: int, n_iters: int, steps: int, n_eval: int
) -> tuple[float, float]:
    """One SMILe run of :func:`smile_beta` (12-bin table, wide start): the final mixture's mean
    episode cost and the costliest round's while collecting."""
    env = TrackEnv(SPEC, start_spread=WIDE)
    learner = road_learner(SPEC, 12)
    mix = smile(env, TrackExpert(SPEC), n_iters, mixing_rate, steps, learner=learner, seed=run_seed)
    final = track_scores(SPEC, mix.policy, WIDE, n_eval, eval_seed)["cost"]
    return final, max(-h["mean_return"] for h in mix.history)


def _mixing_rate_row(mixing_rate: float, runs: list[tuple[float, float]], n_iters: int) -> dict:
    """One row of :func:`smile_beta`: the :func:`_smile_run` results at ``mixing_rate``,
    summarised."""
    finals, worst = [final for final, _ in runs], [w for _, w in runs]
    probs = [expert_probability(r, mixing_rate) for r in range(1, n_iters + 1)]
    return {
        "mixing_rate": mixing_rate,
        "expert_share": round(float(np.mean(probs)), 4),
        "last_round_expert": float(f"{probs[-1]:.4g}"),
        "worst_collection_cost": round(float(np.mean(worst)), 3),
        "final_cost": round(float(np.mean(finals)), 3),
        "final_cost_std": round(float(np.std(finals)), 3),
    }


@experiment("smile-book-beta", chapter=3)
def smile_book_beta(
    seed: int = 0, n_iters: int = 6, steps: int = 1000, n_seeds: int = 5, n_eval: int = 300
) -> dict:
    """SMILe with the book's mixing rate β = d^-3 (d the horizon): the expert keeps control.

    The same runs as one row of ``smile-beta`` (12-bin table, ``n_iters`` rounds of
    ``steps`` states from the wide start, ``n_seeds`` seeds) with ``mixing_rate = horizon ** -3``,
    for which the expert keeps control for every affordable round. Keys: ``row`` (as a row
    of ``smile-beta``, with ``expert_share`` and ``last_round_expert`` unrounded),
    ``horizon``, ``mixing_rate``, ``rounds_to_half`` (the first round k in which the expert
    acts with probability at most 1/2) and ``labels_to_half`` (the expert labels collected
    up to and including that round, ``steps`` per round).
    """
    mixing_rate = SPEC.horizon**-3.0
    runs = [
        _smile_run(mixing_rate, *seeds, n_iters, steps, n_eval)
        for seeds in repetition_seeds(seed, n_seeds)
    ]
    row = _mixing_rate_row(mixing_rate, runs, n_iters)
    probs = [expert_probability(r, mixing_rate) for r in range(1, n_iters + 1)]
    row["expert_share"], row["last_round_expert"] = float(np.mean(probs)), probs[-1]
    rounds_to_half = 1 + int(np.ceil(np.log(0.5) / np.log1p(-mixing_rate)))
    return {
        "row": row,
        "horizon": SPEC.horizon,
        "mixing_rate": mixing_rate,
        "rounds_to_half": rounds_to_half,
        "labels_to_half": rounds_to_half * steps,
    }
