"""Soft value iteration and occupancy measures against ground truth on tiny MDPs."""

import itertools

import numpy as np
import pytest
from scipy.special import logsumexp

from ilcourse import GridWorld, empirical_feature_expectations, optimal_expert, rollout, soft_value_iteration
from ilcourse.tabular import feature_expectations, occupancy, state_distributions

from .conftest import random_mdp


def test_finite_horizon_partition_function_equals_brute_force_over_every_trajectory():
    """With deterministic dynamics, V_0(s0) = log sum over every action sequence of exp(sum_t R(s_t, a_t))."""
    R = np.random.default_rng(30).normal(size=(3, 2))
    det = np.zeros((3, 2, 3))
    for s, a in itertools.product(range(3), range(2)):
        det[s, a, (s + a + 1) % 3] = 1.0
    res = soft_value_iteration(R, det, gamma=1.0, horizon=4)
    brute = np.zeros(3)
    for s0 in range(3):
        totals = []
        for actions in itertools.product(range(2), repeat=4):
            s, total = s0, 0.0
            for a in actions:
                total += R[s, a]
                s = (s + a + 1) % 3
            totals.append(total)
        brute[s0] = logsumexp(totals)
    np.testing.assert_allclose(res.V[0], brute, rtol=1e-12)


def test_soft_policy_is_normalised_and_equivalent_actions_share_probability():
    T = np.zeros((2, 3, 2))
    T[:, 0, 1] = T[:, 1, 1] = 1.0  # actions 0 and 1 are the same action
    T[:, 2, 0] = 1.0
    R = np.array([[1.0, 1.0, 0.0], [1.0, 1.0, 0.0]])
    res = soft_value_iteration(R, T, gamma=0.9, horizon=5)
    np.testing.assert_allclose(res.policy.sum(axis=2), 1.0)
    np.testing.assert_allclose(res.policy[..., 0], res.policy[..., 1])
    assert np.all(res.policy[..., 2] < 0.5 * res.policy[..., 0])  # the strictly worse action


def test_infinite_horizon_reaches_the_soft_fixed_point_and_is_stable_for_large_rewards():
    mdp = random_mdp(6, 3, seed=31, gamma=0.9, sparse=True, k=2)
    res = soft_value_iteration(mdp.R * 1000, mdp, gamma=0.9, n_iters=5000, tol=1e-10)
    assert np.all(np.isfinite(res.V)) and res.residual < 1e-10 and res.n_iters < 5000
    np.testing.assert_allclose(logsumexp(mdp.R * 1000 + 0.9 * mdp.expected_next(res.V), axis=1), res.V, rtol=1e-9)
    dense = soft_value_iteration(mdp.R, mdp.dense_T(), gamma=0.9, n_iters=2000, tol=1e-12)
    sparse = soft_value_iteration(mdp.R, mdp.P, gamma=0.9, n_iters=2000, tol=1e-12)
    np.testing.assert_allclose(dense.V, sparse.V, atol=1e-10)


def test_occupancy_mass_identities_for_time_indexed_policies():
    mdp = random_mdp(5, 2, seed=32, gamma=0.9)
    pi_t = soft_value_iteration(mdp.R, mdp, gamma=0.9, horizon=7).policy
    d = state_distributions(mdp, pi_t, 7)
    assert d.sum() == pytest.approx(8)  # H + 1 undiscounted
    assert occupancy(mdp, pi_t, horizon=7).sum() == pytest.approx((1 - 0.9**8) / (1 - 0.9))
    stationary = np.full((5, 2), 0.5)
    assert occupancy(mdp, stationary).sum() == pytest.approx(1 / (1 - 0.9))
    long = occupancy(mdp, stationary, horizon=400)
    np.testing.assert_allclose(long, occupancy(mdp, stationary), atol=1e-12)


def test_exact_feature_expectations_match_the_empirical_ones_in_expectation():
    world = GridWorld.from_ascii("S..\n.#G", {"G": 1.0}, terminal="", slip=0.2, gamma=0.8)  # no terminal: episodes only truncate
    expert = optimal_expert(world.mdp)
    F = world.one_hot_features()
    exact = feature_expectations(world.mdp, expert.probs, F)
    demos = rollout(world.make_env(max_episode_steps=60), expert, n_episodes=2000, seed=0)  # 0.8^60: truncation below 1e-5
    per_episode = np.zeros((len(demos), world.mdp.n_states))
    for i, traj in enumerate(demos):
        np.add.at(per_episode[i], traj.states, 0.8 ** np.arange(len(traj)))
    np.testing.assert_allclose(empirical_feature_expectations(demos, F, gamma=0.8), per_episode.mean(axis=0))
    se = per_episode.std(axis=0) / np.sqrt(len(demos))
    assert np.all(np.abs(per_episode.mean(axis=0) - exact) <= 5 * se + 1e-4)
    with pytest.raises(ValueError, match=r"features must have shape \(6, k\)"):
        feature_expectations(world.mdp, expert.probs, np.eye(3))


def test_a_warm_start_reaches_the_same_soft_fixed_point_in_fewer_backups():
    mdp = random_mdp(20, 3, seed=32, gamma=0.95, sparse=True, k=3)
    cold = soft_value_iteration(mdp.R, mdp, gamma=0.95, n_iters=10_000, tol=1e-11)
    warm = soft_value_iteration(mdp.R * 1.01, mdp, gamma=0.95, n_iters=10_000, tol=1e-11, V0=cold.V)
    again = soft_value_iteration(mdp.R * 1.01, mdp, gamma=0.95, n_iters=10_000, tol=1e-11)
    np.testing.assert_allclose(warm.V, again.V, atol=1e-8)
    assert warm.n_iters < again.n_iters  # it starts closer: log(error) falls by log(gamma) per backup
    with pytest.raises(ValueError, match="V0 must have shape"):
        soft_value_iteration(mdp.R, mdp, gamma=0.95, V0=np.zeros(3))
