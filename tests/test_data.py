import numpy as np
import pytest

from ilcourse import Demonstrations, GridWorld, TabularPolicy, Trajectory, empirical_feature_expectations, optimal_expert, rollout
from ilcourse.envs.worlds import dock_world


def test_rollouts_with_a_seed_are_reproducible_and_seeds_differ():
    world = dock_world()
    pi = np.full((world.mdp.n_states, 4), 0.25)  # stochastic: the policy's randomness matters too
    a = rollout(world.make_env(), pi, n_episodes=5, seed=7)
    b = rollout(world.make_env(), pi, n_episodes=5, seed=7)
    c = rollout(world.make_env(), pi, n_episodes=5, seed=8)
    assert all(np.array_equal(x.actions, y.actions) and np.array_equal(x.observations, y.observations) for x, y in zip(a, b, strict=True))
    assert not all(len(x) == len(y) and np.array_equal(x.actions, y.actions) for x, y in zip(a, c, strict=True))


def test_trajectory_invariants_and_dataset_views():
    world = dock_world()
    demos = rollout(world.make_env(), optimal_expert(world.mdp), n_episodes=4, seed=0)
    assert all(len(t.observations) == len(t) + 1 and t.terminated for t in demos)
    assert demos.n_pairs == len(demos.states) == len(demos.actions) == len(demos.time_steps)
    first = demos[0]
    np.testing.assert_array_equal(demos.states[: len(first)], first.states)
    np.testing.assert_array_equal(demos.time_steps[: len(first)], np.arange(len(first)))
    assert demos.returns(1.0)[0] == pytest.approx(first.rewards.sum())
    assert len(demos[1:]) == 3 and len(demos + demos) == 8


def test_max_steps_truncates():
    world = GridWorld(np.zeros((3, 3)))
    demos = rollout(world.make_env(max_episode_steps=None), np.zeros(9, dtype=int), n_episodes=2, max_steps=6, seed=0)
    assert [len(t) for t in demos] == [6, 6] and all(t.truncated and not t.terminated for t in demos)


def test_callable_policies_are_accepted():
    world = GridWorld.from_ascii("S..G", {"G": 1.0})
    demos = rollout(world.make_env(), lambda s: 1, seed=0)
    np.testing.assert_array_equal(demos[0].observations, [0, 1, 2, 3])


def test_tabular_policy_samples_its_probabilities():
    pi = TabularPolicy(np.array([[0.2, 0.5, 0.3]]))
    rng = np.random.default_rng(0)
    counts = np.bincount([pi.act(0, rng) for _ in range(20000)], minlength=3) / 20000
    np.testing.assert_allclose(counts, [0.2, 0.5, 0.3], atol=0.015)
    assert pi.greedy().act(0, rng) == 1
    with pytest.raises(ValueError, match=r"obs must lie in \[0, 1\)"):
        pi.act(3, rng)


def test_feature_expectations_against_a_hand_computation():
    # Two trajectories over 3 states; gamma = 0.5; features of shape (S, 2).
    t1 = Trajectory(np.array([0, 1, 2]), np.array([0, 1]), np.zeros(2))
    t2 = Trajectory(np.array([2, 2]), np.array([1]), np.zeros(1))
    F = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    # t1: F[0] + 0.5 F[1] = (1, 0.5); t2: F[2] = (1, 1); mean = (1, 0.75)
    np.testing.assert_allclose(empirical_feature_expectations(Demonstrations([t1, t2]), F, 0.5), [1.0, 0.75])
    # State-action features: beta(s, a) = [s == 0 and a == 0, a == 1]
    Fsa = np.zeros((3, 2, 2))
    Fsa[0, 0, 0] = 1
    Fsa[:, 1, 1] = 1
    # t1: (1, 0) + 0.5 (0, 1) = (1, .5); t2: (0, 1); mean = (0.5, 0.75)
    np.testing.assert_allclose(empirical_feature_expectations(Demonstrations([t1, t2]), Fsa, 0.5), [0.5, 0.75])


def test_feature_expectation_errors():
    t = Trajectory(np.array([5, 0]), np.array([0]), np.zeros(1))
    with pytest.raises(ValueError, match=r"demos states must lie in \[0, 3\)"):
        empirical_feature_expectations(Demonstrations([t]), np.eye(3), 0.9)
    with pytest.raises(ValueError, match="demos is empty"):
        empirical_feature_expectations(Demonstrations([]), np.eye(3), 0.9)
    with pytest.raises(ValueError, match="needs 2 observations"):
        Trajectory(np.array([0]), np.array([0]), np.zeros(1))


def test_state_distance_is_zero_for_one_sample_and_measures_a_shift_in_its_units():
    from ilcourse.data import state_distance, state_distances

    rng = np.random.default_rng(0)
    a = rng.normal(size=(500, 2))
    assert state_distance(a, a, np.ones(2)) == 0.0
    np.testing.assert_allclose(state_distances(a + np.array([3.0, 1.0]), a, np.array([1.5, 1.0])), [2.0, 1.0])
    shifted = a + np.array([3.0, 0.0])  # W1 of a pure shift is the shift: (3 / 1.5 + 0) / 2 dimensions
    assert state_distance(shifted, a, np.array([1.5, 1.0])) == pytest.approx(1.0)
    with pytest.raises(ValueError, match="same d"):
        state_distance(a, a[:, :1], np.ones(2))
    with pytest.raises(ValueError, match="scale must be 2 positive numbers"):
        state_distance(a, a, np.array([1.0, 0.0]))


def test_the_uniform_policy_draws_every_action_equally_often():
    from ilcourse import UniformPolicy

    rng = np.random.default_rng(0)
    counts = np.bincount([UniformPolicy(3).act(None, rng) for _ in range(3000)], minlength=3)
    assert np.all(np.abs(counts - 1000) < 100)
    with pytest.raises(ValueError, match="n_actions must be a positive integer"):
        UniformPolicy(0)
