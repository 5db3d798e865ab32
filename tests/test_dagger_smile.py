import numpy as np
import pytest

from ilcourse import GridWorld, experiments, optimal_expert
from ilcourse.envs.discretize import track_discretizer
from ilcourse.envs.track import TrackEnv, TrackSpec
from ilcourse.exercises import check
from ilcourse.experts.track import TrackExpert
from ilcourse.learners import SmileMixture, TabularLearner, aggregate, dagger, expert_probability, smile, smile_weights


class RecordingExpert:
    """The road expert, remembering every state it was asked about and every action it executed."""

    def __init__(self, spec):
        self.inner, self.asked = TrackExpert(spec), []

    def act(self, obs, rng):
        self.asked.append(np.asarray(obs).copy())
        return self.inner(obs)


class RecordingLearner:
    """A tabular learner that keeps every dataset it was trained on."""

    def __init__(self, spec):
        self.inner, self.datasets = TabularLearner(3, discretizer=track_discretizer(spec)), []

    def fit(self, states, actions):
        self.datasets.append((np.array(states), np.array(actions)))
        return self.inner.fit(states, actions)


SPEC = TrackSpec(horizon=20)


def test_every_visited_state_is_labelled_by_the_expert_and_the_aggregate_grows_as_specified():
    expert, learner = RecordingExpert(SPEC), RecordingLearner(SPEC)
    _, history = dagger(TrackEnv(SPEC, start_spread=1.0), expert, n_iters=5, n_rollout_steps=30, learner=learner, seed=0)
    truth = TrackExpert(SPEC)
    assert [h.dataset_size for h in history] == [30, 60, 90, 120, 150]
    assert [h.expert_queries for h in history] == [30, 60, 90, 120, 150]
    for n, (states, actions) in enumerate(learner.datasets):
        assert len(states) == 30 * (n + 1)
        np.testing.assert_array_equal(actions, truth.act_batch(states, None))  # expert labels, every pair
        if n:
            np.testing.assert_array_equal(states[-30:], history[n].visited_states)  # the round's visited states, appended
            np.testing.assert_array_equal(states[:-30], learner.datasets[n - 1][0])  # nothing dropped


def test_beta_is_the_probability_of_executing_the_expert():
    never_acts = {"calls": 0}

    class CountingPolicy:
        def act(self, obs, rng):
            never_acts["calls"] += 1
            return 1

    class FixedLearner:
        def fit(self, states, actions):
            return CountingPolicy()

    dagger(TrackEnv(SPEC), TrackExpert(SPEC), n_iters=3, n_rollout_steps=40, learner=FixedLearner(), beta=1.0, seed=0)
    assert never_acts["calls"] == 0
    dagger(TrackEnv(SPEC), TrackExpert(SPEC), n_iters=3, n_rollout_steps=40, learner=FixedLearner(), beta=0.0, seed=0)
    assert never_acts["calls"] == 80
    with pytest.raises(ValueError, match="beta must lie in"):
        dagger(TrackEnv(SPEC), TrackExpert(SPEC), n_iters=2, n_rollout_steps=10, learner=FixedLearner(), beta=lambda n: 2.0)


def test_aggregate_and_default_tabular_learner_on_a_gridworld():
    world = GridWorld.from_ascii("S...\n....\n...G", {".": -1.0, "S": -1.0}, slip=0.2)
    expert = optimal_expert(world.mdp)
    states, actions = aggregate(np.array([0]), np.array([1]), np.array([4, 5]), expert)
    np.testing.assert_array_equal(states, [0, 4, 5])
    np.testing.assert_array_equal(actions, [1, expert.act(4, None), expert.act(5, None)])
    policy, history = dagger(world.make_env(max_episode_steps=30), expert, n_iters=4, n_rollout_steps=60, seed=1)
    visited = np.unique(np.concatenate([h.visited_states for h in history]))
    assert np.all(policy.probs[visited].argmax(axis=1) == expert.probs[visited].argmax(axis=1))


def test_smile_weights_and_expert_probabilities_match_the_formula_exactly():
    for beta in (0.1, 0.5, 1.0):
        for n in (1, 3, 7):
            raw = np.array([(1 - beta) ** (i - 1) for i in range(1, n + 1)])
            np.testing.assert_allclose(smile_weights(n, beta), raw / raw.sum(), rtol=0, atol=1e-15)
        assert [expert_probability(k, beta) for k in (1, 2, 3)] == [1.0, 1 - beta, (1 - beta) ** 2]
    with pytest.raises(ValueError, match="beta must lie"):
        smile_weights(3, 0.0)
    with pytest.raises(ValueError, match="numbered from 1"):
        expert_probability(0, 0.5)


def test_smile_trains_each_component_on_fresh_data_with_the_decaying_expert():
    learner = RecordingLearner(SPEC)
    mix = smile(TrackEnv(SPEC, start_spread=1.0), TrackExpert(SPEC), n_iters=4, beta=0.4, steps_per_iter=25, learner=learner, seed=0)
    assert [len(s) for s, _ in learner.datasets] == [25, 25, 25, 25]  # fresh, not aggregated
    for states, actions in learner.datasets:
        np.testing.assert_array_equal(actions, TrackExpert(SPEC).act_batch(states, None))
    assert [h["expert_probability"] for h in mix.history] == [expert_probability(k, 0.4) for k in range(1, 5)]
    np.testing.assert_allclose(mix.weights, smile_weights(4, 0.4))


def test_mixture_draws_components_with_their_weights_at_every_step():
    class Constant:
        def __init__(self, a):
            self.a = a

        def act(self, obs, rng):
            return self.a

        def act_batch(self, obs, rng):
            return np.full(len(obs), self.a)

    mix = SmileMixture([Constant(0), Constant(1), Constant(2)], smile_weights(3, 0.5))
    rng = np.random.default_rng(0)
    draws = np.bincount([mix.act(None, rng) for _ in range(20000)], minlength=3) / 20000
    np.testing.assert_allclose(draws, mix.weights, atol=0.012)
    batch = np.bincount(mix.act_batch(np.zeros((20000, 2)), rng), minlength=3) / 20000
    np.testing.assert_allclose(batch, mix.weights, atol=0.012)
    with pytest.raises(ValueError, match="sum to 1"):
        SmileMixture([Constant(0)], [0.5])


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
    assert by[(12, 1000)]["SMILe_cost"] < by[(24, 1000)]["SMILe_cost"]  # generalisation narrows the gap
    sb = experiments.run("smile-beta", seed=0)["rows"]
    assert all(np.diff([r["expert_share"] for r in sb]) < 0)  # larger beta: faster hand-off
    assert all(np.diff([r["worst_collection_cost"] for r in sb]) > 0)  # ...and costlier training
    assert sb[0]["final_cost_std"] < sb[-1]["final_cost_std"]  # ...and a less stable result


def test_simulations_two_and_three():
    from ilcourse.experiments.ch02_dagger import WIDE, track_scores
    from ilcourse.experiments.ch03_smile import road_learner
    from ilcourse.sims.dagger_showcase import DAGGER_SHOWCASE, ROUNDS
    from ilcourse.sims.smile_mixing import SMILE_MIXING
    from ilcourse.sims.smile_mixing import SPEC as ROAD

    coverage = [DAGGER_SHOWCASE.result(round=r)["coverage"] for r in ROUNDS]
    assert all(np.diff(coverage) >= 0) and coverage[-1] > 2 * coverage[0]
    assert DAGGER_SHOWCASE.result(round=ROUNDS[-1])["cost"] < 0.5 * DAGGER_SHOWCASE.result(round=0)["cost"]
    mix = smile(TrackEnv(ROAD, start_spread=WIDE), TrackExpert(ROAD), 3, 0.3, 500, learner=road_learner(12), seed=0)
    assert SMILE_MIXING.result(beta=0.3, n_iters=3)["cost"] == track_scores(ROAD, mix, WIDE, 200, 1)["cost"]


def test_exercises_catch_the_classic_mistakes():
    from ilcourse.exercises.ch02_dagger import reference

    assert check("dagger_aggregate", reference).status == "passed"
    def with_learner_labels(dataset, visited_states, learner_actions, expert):
        return list(dataset) + list(zip(visited_states, learner_actions, strict=True))

    assert check("dagger_aggregate", with_learner_labels).status == "failed"
    assert check("smile_weights", lambda n, beta: smile_weights(n, beta)).status == "passed"
    reversed_weights = check("smile_weights", lambda n, beta: smile_weights(n, beta)[::-1])
    assert reversed_weights.status == "failed"
