from functools import partial

import numpy as np
import pytest

from ilcourse import GridWorld, MixturePolicy, Policy, experiments, optimal_expert
from ilcourse.data import Demonstrations, Trajectory, rollout_steps
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.envs.track import TrackEnv, TrackSpec
from ilcourse.exercises import check
from ilcourse.experts.track import TrackExpert
from ilcourse.learners import (
    LearnerResult,
    Result,
    aggregate,
    dagger,
    expert_probability,
    smile,
    smile_weights,
)
from ilcourse.learners.dagger import DaggerResult
from ilcourse.learners.smile import SmileResult
from ilcourse.tasks.road import road_learner


class RecordingExpert(Policy):
    """The road expert, remembering every state it was asked to label or to act in."""

    def __init__(self, spec):
        self.inner, self.asked = TrackExpert(spec), []

    def act(self, obs, rng=None):
        self.asked.append(np.asarray(obs).copy())
        return self.inner(obs)


class RecordingLearner:
    """The road's tabular learner, keeping every dataset it was trained on."""

    def __init__(self, spec):
        self.inner, self.datasets = road_learner(spec), []

    def __call__(self, demos):
        self.datasets.append((np.array(demos.states), np.array(demos.actions)))
        return self.inner(demos)


SPEC = TrackSpec(horizon=20)


def test_every_visited_state_is_labelled_by_the_expert_and_the_aggregate_grows_as_specified():
    expert, learner = RecordingExpert(SPEC), RecordingLearner(SPEC)
    result = dagger(
        TrackEnv(SPEC, start_spread=1.0),
        expert,
        n_iters=5,
        n_rollout_steps=30,
        learner=learner,
        seed=0,
    )
    history = result.history
    assert isinstance(result, DaggerResult) and isinstance(result, LearnerResult)
    assert [h["round"] for h in history] == [0, 1, 2, 3, 4]
    assert all(set(h) == set(history[0]) for h in history)  # the same keys every round
    truth = TrackExpert(SPEC)
    assert [h["dataset_size"] for h in history] == [30, 60, 90, 120, 150]
    assert [h["expert_queries"] for h in history] == [30, 60, 90, 120, 150]
    assert result.dataset.n_pairs == 150 and result.policy is history[-1]["policy"]
    for n, (states, actions) in enumerate(learner.datasets):
        assert len(states) == 30 * (n + 1)
        np.testing.assert_array_equal(actions, truth.act_batch(states))  # expert labels, every pair
        if n:
            # the round's visited states, appended; nothing dropped
            np.testing.assert_array_equal(states[-30:], history[n]["visited_states"])
            np.testing.assert_array_equal(states[:-30], learner.datasets[n - 1][0])
    np.testing.assert_array_equal(result.dataset.states, learner.datasets[-1][0])


def test_dagger_collects_through_the_rollout_path_with_its_round_seed():
    """Round N's visited states are ``rollout_steps`` of the previous policy with round N's seed."""
    from ilcourse.seeding import spawn

    env = TrackEnv(SPEC, start_spread=1.0)
    result = dagger(env, TrackExpert(SPEC), 3, 30, learner=road_learner(SPEC), seed=4)
    first, *later = spawn(4, 3)
    demos = rollout_steps(env, TrackExpert(SPEC), 30, seed=first)
    np.testing.assert_array_equal(result.history[0]["visited_states"], demos.states)
    for n, child in enumerate(later, start=1):
        again = rollout_steps(env, result.history[n - 1]["policy"], 30, seed=spawn(child, 2)[0])
        np.testing.assert_array_equal(result.history[n]["visited_states"], again.states)
    assert dagger(env, TrackExpert(SPEC), 3, 30, learner=road_learner(SPEC), seed=4).history[-1][
        "mean_return"
    ] == pytest.approx(result.history[-1]["mean_return"], nan_ok=True)


def test_expert_prob_is_the_probability_of_executing_the_expert():
    never_acts = {"calls": 0}

    class CountingPolicy(Policy):
        def act(self, obs, rng=None):
            never_acts["calls"] += 1
            return 1

    def fixed_learner(demos):
        return Result(CountingPolicy())

    dagger(
        TrackEnv(SPEC),
        TrackExpert(SPEC),
        n_iters=3,
        n_rollout_steps=40,
        learner=fixed_learner,
        expert_prob=1.0,
        seed=0,
    )
    assert never_acts["calls"] == 0
    result = dagger(
        TrackEnv(SPEC),
        TrackExpert(SPEC),
        n_iters=3,
        n_rollout_steps=40,
        learner=fixed_learner,
        expert_prob=0.0,
        seed=0,
    )
    assert never_acts["calls"] == 80
    assert [h["expert_prob"] for h in result.history] == [1.0, 0.0, 0.0]
    never_acts["calls"] = 0
    halves = dagger(
        TrackEnv(SPEC),
        TrackExpert(SPEC),
        n_iters=11,
        n_rollout_steps=400,
        learner=fixed_learner,
        expert_prob=lambda n: 0.5,
        seed=0,
    )
    assert abs(never_acts["calls"] / 4000 - 0.5) < 0.03  # the learner acts in half the steps
    assert [h["expert_prob"] for h in halves.history[1:]] == [0.5] * 10
    with pytest.raises(ValueError, match="expert_prob in round 1 must lie in"):
        dagger(
            TrackEnv(SPEC),
            TrackExpert(SPEC),
            n_iters=2,
            n_rollout_steps=10,
            learner=fixed_learner,
            expert_prob=lambda n: 2.0,
        )


def test_aggregate_and_default_tabular_learner_on_a_gridworld():
    world = GridWorld.from_ascii("S...\n....\n...G", {".": -1.0, "S": -1.0}, slip=0.2)
    expert = optimal_expert(world.mdp)
    start = Demonstrations([Trajectory(np.array([0]), np.array([1]), None)])
    data = aggregate(start, np.array([4, 5]), expert)
    np.testing.assert_array_equal(data.states, [0, 4, 5])
    np.testing.assert_array_equal(data.actions, [1, expert.act(4), expert.act(5)])
    assert aggregate(start, np.array([], dtype=int), expert) is start  # nothing visited
    result = dagger(
        GridWorldEnv(world, max_episode_steps=30), expert, n_iters=4, n_rollout_steps=60, seed=1
    )
    assert result.policy.greedy  # the default learner: the greedy tabular clone
    visited = np.unique(result.dataset.states)
    np.testing.assert_array_equal(
        result.policy.table[visited].argmax(axis=1), expert.table[visited].argmax(axis=1)
    )


def test_smile_weights_and_expert_probabilities_match_the_formula_exactly():
    for rate in (0.1, 0.5, 1.0):
        for n in (1, 3, 7):
            raw = np.array([(1 - rate) ** (i - 1) for i in range(1, n + 1)])
            np.testing.assert_allclose(smile_weights(n, rate), raw / raw.sum(), rtol=0, atol=1e-15)
        assert [expert_probability(k, rate) for k in (1, 2, 3)] == [1.0, 1 - rate, (1 - rate) ** 2]
    with pytest.raises(ValueError, match="mixing_rate must lie"):
        smile_weights(3, 0.0)
    with pytest.raises(ValueError, match="k must be a positive integer"):
        expert_probability(0, 0.5)


def test_smile_trains_each_component_on_fresh_data_with_the_decaying_expert():
    learner = RecordingLearner(SPEC)
    result = smile(
        TrackEnv(SPEC, start_spread=1.0),
        TrackExpert(SPEC),
        n_iters=4,
        mixing_rate=0.4,
        steps_per_iter=25,
        learner=learner,
        seed=0,
    )
    assert isinstance(result, SmileResult) and isinstance(result, LearnerResult)
    assert [len(s) for s, _ in learner.datasets] == [25, 25, 25, 25]  # fresh, not aggregated
    for states, actions in learner.datasets:
        np.testing.assert_array_equal(actions, TrackExpert(SPEC).act_batch(states))
    assert [h["expert_prob"] for h in result.history] == [
        expert_probability(k, 0.4) for k in range(1, 5)
    ]
    assert [h["expert_queries"] for h in result.history] == [25, 50, 75, 100]
    assert isinstance(result.policy, MixturePolicy) and result.policy.per == "step"
    assert len(result.policy.components) == 4
    np.testing.assert_allclose(result.policy.weights, smile_weights(4, 0.4))


def test_smile_collects_with_the_expert_mixed_in_at_the_schedules_rate():
    """Round k executes the expert in a share (1 - β)^(k-1) of its steps."""
    expert = RecordingExpert(SPEC)

    def learner(demos):
        return Result(TrackExpert(SPEC))  # acts like the expert, but is not the recording one

    smile(TrackEnv(SPEC), expert, 3, 0.5, 2000, learner=learner, seed=1)
    acted = len(expert.asked) - 3 * 2000  # every collected state is also labelled by the expert
    assert abs(acted / 2000 - (1 + 0.5 + 0.25)) < 0.05


def test_mixture_draws_components_with_their_weights_at_every_step():
    class Constant(Policy):
        def __init__(self, a):
            self.a = a

        def act(self, obs, rng=None):
            return self.a

        def act_batch(self, obs, rng=None):
            return np.full(len(obs), self.a)

    mix = MixturePolicy([Constant(0), Constant(1), Constant(2)], smile_weights(3, 0.5))
    rng = np.random.default_rng(0)
    draws = np.bincount([mix.act(None, rng) for _ in range(20000)], minlength=3) / 20000
    np.testing.assert_allclose(draws, mix.weights, atol=0.012)
    batch = np.bincount(mix.act_batch(np.zeros((20000, 2)), rng), minlength=3) / 20000
    np.testing.assert_allclose(batch, mix.weights, atol=0.012)
    with pytest.raises(ValueError, match="sum to 1"):
        MixturePolicy([Constant(0)], [0.5])


def test_a_neural_learner_drops_in():
    from ilcourse.learners.neural_bc import NeuralPolicy, fit_neural_bc

    learner = partial(fit_neural_bc, n_actions=3, epochs=3, seed=0)
    result = dagger(TrackEnv(SPEC), TrackExpert(SPEC), 2, 40, learner=learner, seed=0)
    assert isinstance(result.policy, NeuralPolicy) and result.dataset.n_pairs == 80


@pytest.fixture(scope="module")
def track():
    return experiments.run("dagger-track", seed=0)


def test_dagger_beats_bc_from_the_wide_start_and_approaches_the_expert(track):
    rows = {(r["policy"], r["start"]): r for r in track["final"]}
    bc, dg = rows[("BC", "wide")], rows[("DAgger", "wide")]
    assert dg["success"] - bc["success"] > 4 * np.hypot(dg["stderr"], bc["stderr"])
    assert 0.1 < bc["success"] < 0.3 and dg["success"] > 0.75  # "from about 19 % to about 84 %"
    costs = [r["cost"] for r in track["rounds"]]
    assert costs[-1] < 0.15 * costs[0] and costs[-1] < 2 * track["expert_cost_wide"]


def test_dagger_fixes_mountain_car_from_the_experts_start():
    car = experiments.run("dagger-mountain-car", seed=0)
    rows = {r["start"]: r for r in car["success"]}
    e = rows["expert"]
    assert e["DAgger"] - e["BC"] > 4 * np.hypot(e["stderr_DAgger"], e["stderr_BC"])
    assert rows["wide"]["DAgger"] >= rows["wide"]["BC"]


def test_horizon_scaling_quadratic_for_bc_linear_for_dagger():
    hz = experiments.run("dagger-horizon", seed=0)
    assert 1.7 < hz["exponents"]["BC"] < 2.7  # "about 2"
    assert 0.6 < hz["exponents"]["DAgger"] < 1.5  # "about 1"
    assert all(r["DAgger"] < r["BC"] for r in hz["gaps"])


def test_smile_against_dagger_and_the_beta_tradeoff():
    svd = experiments.run("smile-vs-dagger", seed=0)
    for row in svd["rows"]:
        assert row["DAgger_cost"] < row["SMILe_cost"]
    by = {(r["bins"], r["steps"]): r for r in svd["rows"]}
    assert (
        by[(12, 1000)]["SMILe_cost"] < by[(24, 1000)]["SMILe_cost"]
    )  # generalisation narrows the gap
    sb = experiments.run("smile-beta", seed=0)["rows"]
    assert all(np.diff([r["expert_share"] for r in sb]) < 0)  # larger rate: faster hand-off
    assert all(np.diff([r["worst_collection_cost"] for r in sb]) > 0)  # ...and costlier training
    best = min(sb, key=lambda r: r["final_cost"])["mixing_rate"]
    assert best not in (sb[0]["mixing_rate"], sb[-1]["mixing_rate"])  # the best mixture in between


def test_simulations_two_and_three():
    from ilcourse.sims.dagger_showcase import DAGGER_SHOWCASE, ROUNDS
    from ilcourse.sims.smile_mixing import SMILE_MIXING, seeds
    from ilcourse.tasks.road import SPEC as ROAD
    from ilcourse.tasks.road import WIDE, track_scores

    coverage = [DAGGER_SHOWCASE.result(round=r)["coverage"] for r in ROUNDS]
    assert all(np.diff(coverage) >= 0) and coverage[-1] > 2 * coverage[0]
    assert (
        DAGGER_SHOWCASE.result(round=ROUNDS[-1])["cost"]
        < 0.5 * DAGGER_SHOWCASE.result(round=0)["cost"]
    )
    run_seed, eval_seed = seeds(0)
    mix = smile(
        TrackEnv(ROAD, start_spread=WIDE),
        TrackExpert(ROAD),
        3,
        0.3,
        500,
        learner=road_learner(ROAD, 12),
        seed=run_seed,
    )
    assert (
        SMILE_MIXING.result(mixing_rate=0.3, n_iters=3)["cost"]
        == track_scores(ROAD, mix.policy, WIDE, 200, eval_seed)["cost"]
    )


def test_exercises_catch_the_classic_mistakes():
    from ilcourse.exercises.ch02_dagger import reference

    assert check("dagger_aggregate", reference).status == "passed"

    def with_learner_labels(dataset, visited_states, learner_actions, expert):
        return list(dataset) + list(zip(visited_states, learner_actions, strict=True))

    assert check("dagger_aggregate", with_learner_labels).status == "failed"
    assert check("smile_weights", lambda n, mixing_rate: smile_weights(n, mixing_rate)).status == (
        "passed"
    )
    reversed_weights = check(
        "smile_weights", lambda n, mixing_rate: smile_weights(n, mixing_rate)[::-1]
    )
    assert reversed_weights.status == "failed"
