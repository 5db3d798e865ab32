"""Soft value iteration and occupancy measures against ground truth on tiny MDPs."""

import itertools

import numpy as np
import pytest
from scipy.special import logsumexp

from ilcourse import (
    GridWorld,
    empirical_feature_expectations,
    optimal_expert,
    rollout,
    soft_value_iteration,
)
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.policies import MixturePolicy, TabularPolicy, TimeIndexedPolicy
from ilcourse.tabular import (
    SoftResult,
    feature_expectations,
    occupancy,
    policy_evaluation,
    state_distributions,
)

from .conftest import random_mdp


def test_finite_horizon_partition_function_equals_brute_force_over_every_trajectory():
    """With deterministic dynamics, V_0(s0) = log sum over every action sequence of
    exp(sum_t R(s_t, a_t))."""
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
    np.testing.assert_allclose(
        logsumexp(mdp.R * 1000 + 0.9 * mdp.expected_next(res.V), axis=1), res.V, rtol=1e-9
    )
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
    world = GridWorld.from_ascii(
        "S..\n.#G", {"G": 1.0}, terminal="", slip=0.2, gamma=0.8
    )  # no terminal: episodes only truncate
    expert = optimal_expert(world.mdp)
    F = world.one_hot_features()
    exact = feature_expectations(world.mdp, expert, F)
    demos = rollout(
        GridWorldEnv(world, max_episode_steps=60), expert, n_episodes=2000, seed=0
    )  # 0.8^60: truncation below 1e-5
    per_episode = np.zeros((len(demos), world.mdp.n_states))
    for i, traj in enumerate(demos):
        np.add.at(per_episode[i], traj.states, 0.8 ** np.arange(len(traj)))
    np.testing.assert_allclose(
        empirical_feature_expectations(demos, F, gamma=0.8), per_episode.mean(axis=0)
    )
    se = per_episode.std(axis=0) / np.sqrt(len(demos))
    assert np.all(np.abs(per_episode.mean(axis=0) - exact) <= 5 * se + 1e-4)
    with pytest.raises(ValueError, match=r"features must have shape \(6, k\)"):
        feature_expectations(world.mdp, expert, np.eye(3))


def test_a_warm_start_reaches_the_same_soft_fixed_point_in_fewer_backups():
    mdp = random_mdp(20, 3, seed=32, gamma=0.95, sparse=True, k=3)
    cold = soft_value_iteration(mdp.R, mdp, gamma=0.95, n_iters=10_000, tol=1e-11)
    warm = soft_value_iteration(mdp.R * 1.01, mdp, gamma=0.95, n_iters=10_000, tol=1e-11, V0=cold.V)
    again = soft_value_iteration(mdp.R * 1.01, mdp, gamma=0.95, n_iters=10_000, tol=1e-11)
    np.testing.assert_allclose(warm.V, again.V, atol=1e-8)
    assert (
        warm.n_iters < again.n_iters
    )  # it starts closer: log(error) falls by log(gamma) per backup
    with pytest.raises(ValueError, match="V0 must have shape"):
        soft_value_iteration(mdp.R, mdp, gamma=0.95, V0=np.zeros(3))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_soft_value_is_the_log_partition_function_only_for_deterministic_dynamics(seed):
    """Every trajectory enumerated: V_0 = log sum_tau P_T(tau) exp R(tau) without slip,
    strictly less with slip.

    With slip V_0 is the maximum causal entropy value: the soft policy's expected reward plus
    its causal entropy.
    """
    from ilcourse.experiments.ch05_maxent_irl import (
        entropy_regularised_value,
        log_partition_brute_force,
        tiny_mdp,
    )

    for slip in (0.0, 0.3):
        R, T = tiny_mdp(slip, seed)
        soft = soft_value_iteration(R, T, gamma=1.0, horizon=4)
        for s0 in range(3):
            log_z = log_partition_brute_force(R, T, 4, s0)
            assert entropy_regularised_value(R, T, soft.policy, s0) == pytest.approx(
                soft.V[0, s0], abs=1e-10
            )
            if slip == 0.0:
                assert soft.V[0, s0] == pytest.approx(log_z, abs=1e-10)
            else:
                assert (
                    soft.V[0, s0] < log_z - 1e-3
                )  # Jensen: the causal value never credits the agent with its slips


def test_finite_horizon_feature_expectations_match_h_step_demonstrations():
    """feature_expectations(..., horizon=H) counts the H states s_0..s_{H-1} of an H-step
    demonstration, as empirical_feature_expectations does; occupancy(..., horizon=H) also
    counts s_H (t = 0..H), and a Monte-Carlo sample tells the two apart."""
    H, gamma = 5, 0.9
    world = GridWorld.from_ascii(
        "S..\n.#G", {"G": 1.0}, terminal="", slip=0.2, gamma=gamma
    )  # no terminal: every episode runs H steps
    # stochastic, so every state is visited
    policy = 0.5 * optimal_expert(world.mdp).table + 0.5 / world.mdp.n_actions
    F = world.one_hot_features()
    exact = feature_expectations(world.mdp, policy, F, horizon=H)
    assert exact.sum() == pytest.approx((1 - gamma**H) / (1 - gamma))  # H discounted steps
    assert occupancy(world.mdp, policy, horizon=H).sum() == pytest.approx(
        (1 - gamma ** (H + 1)) / (1 - gamma)
    )
    demos = rollout(GridWorldEnv(world, max_episode_steps=H), policy, n_episodes=20_000, seed=3)
    assert all(len(traj) == H for traj in demos)
    sample = empirical_feature_expectations(demos, F, gamma)
    per_episode = np.zeros((len(demos), world.mdp.n_states))
    for i, traj in enumerate(demos):
        np.add.at(per_episode[i], traj.states, gamma ** np.arange(H))
    se = per_episode.std(axis=0) / np.sqrt(len(demos))
    assert np.all(np.abs(sample - exact) <= 4 * se + 1e-9)
    counted_to_h = (
        occupancy(world.mdp, policy, horizon=H) @ F
    )  # the t = 0..H convention: off by gamma^H D_H
    assert np.max(np.abs(sample - counted_to_h) / (se + 1e-12)) > 10


def test_the_soft_result_unpacks_as_the_sketch_writes_it_and_becomes_a_policy():
    mdp = random_mdp(5, 3, seed=33, gamma=0.9)
    res = soft_value_iteration(mdp.R, mdp, 0.9)
    V, Q = soft_value_iteration(mdp.R, mdp, 0.9)
    assert isinstance(res, SoftResult)
    np.testing.assert_array_equal(V, res.V)
    np.testing.assert_array_equal(Q, res.Q)
    stationary = res.as_policy()
    assert isinstance(stationary, TabularPolicy) and not stationary.greedy
    np.testing.assert_array_equal(stationary.table, res.policy)
    assert res.as_policy(greedy=True).act(0) == int(res.Q[0].argmax())
    finite = soft_value_iteration(mdp.R, mdp, 0.9, horizon=4)
    timed = finite.as_policy()
    assert isinstance(timed, TimeIndexedPolicy) and timed.horizon == 4
    np.testing.assert_array_equal(timed.matrix, finite.policy)
    V, Q = finite
    assert V.shape == (5, 5) and Q.shape == (4, 5, 3)


def test_feature_expectations_take_every_kind_of_policy_and_feature():
    """One implementation: state or state-action features, stationary or time-indexed policies,
    arrays or policy objects, and a per-episode mixture as the weighted average of its parts."""
    mdp = random_mdp(6, 3, seed=34, gamma=0.9)
    rng = np.random.default_rng(34)
    F = rng.normal(size=(6, 4))
    F_sa = rng.normal(size=(6, 3, 4))
    repeated = np.repeat(F[:, None, :], 3, axis=1)
    pi = rng.dirichlet(np.ones(3), size=6)
    pi_t = rng.dirichlet(np.ones(3), size=(5, 6))
    for horizon in (None, 5):
        np.testing.assert_allclose(
            feature_expectations(mdp, pi, repeated, horizon),
            feature_expectations(mdp, pi, F, horizon),
        )
        np.testing.assert_allclose(
            feature_expectations(mdp, TabularPolicy(pi), F_sa, horizon),
            feature_expectations(mdp, pi, F_sa, horizon),
        )
    np.testing.assert_allclose(
        feature_expectations(mdp, pi, F_sa, horizon=5),
        feature_expectations(mdp, np.stack([pi] * 5), F_sa, horizon=5),
    )
    np.testing.assert_allclose(
        feature_expectations(mdp, TimeIndexedPolicy(pi_t), F_sa, horizon=5),
        feature_expectations(mdp, pi_t, F_sa, horizon=5),
    )
    # the state-action sum by hand: sum_t gamma^t sum_{s,a} d_t(s) pi_t(a|s) F(s, a)
    d = state_distributions(mdp, pi_t, 5)
    by_hand = sum(0.9**t * np.einsum("s,sa,sak->k", d[t], pi_t[t], F_sa) for t in range(5))
    np.testing.assert_allclose(feature_expectations(mdp, pi_t, F_sa, horizon=5), by_hand)
    greedy = TabularPolicy(pi, greedy=True)
    np.testing.assert_allclose(
        feature_expectations(mdp, greedy, F), feature_expectations(mdp, pi.argmax(axis=1), F)
    )
    other = np.eye(3)[[0, 1, 2, 0, 1, 2]]
    episode = MixturePolicy([pi, other], [0.3, 0.7], per="episode")
    step = MixturePolicy([pi, other], [0.3, 0.7], per="step")
    for features in (F, F_sa):
        weighted = 0.3 * feature_expectations(mdp, pi, features) + 0.7 * feature_expectations(
            mdp, other, features
        )
        np.testing.assert_allclose(feature_expectations(mdp, episode, features), weighted)
        np.testing.assert_allclose(
            feature_expectations(mdp, step, features),
            feature_expectations(mdp, 0.3 * pi + 0.7 * other, features),
        )
    with pytest.raises(ValueError, match=r"features must have shape \(6, k\) or \(6, 3, k\)"):
        feature_expectations(mdp, pi, np.zeros((6, 2, 4)))


def test_forward_passes_take_policy_objects_and_one_horizon_name():
    mdp = random_mdp(5, 2, seed=35, gamma=0.9)
    pi_t = np.random.default_rng(35).dirichlet(np.ones(2), size=(4, 5))
    np.testing.assert_allclose(
        state_distributions(mdp, TimeIndexedPolicy(pi_t), horizon=4),
        state_distributions(mdp, pi_t, 4),
    )
    np.testing.assert_allclose(
        occupancy(mdp, TimeIndexedPolicy(pi_t), horizon=4), occupancy(mdp, pi_t, horizon=4)
    )
    pi = pi_t[0]
    np.testing.assert_allclose(occupancy(mdp, TabularPolicy(pi)), occupancy(mdp, pi))
    np.testing.assert_allclose(
        policy_evaluation(mdp, TabularPolicy(pi)), policy_evaluation(mdp, pi)
    )
    mixture = MixturePolicy([pi, pi_t[1]], [0.5, 0.5], per="episode")
    np.testing.assert_allclose(
        policy_evaluation(mdp, mixture),
        0.5 * policy_evaluation(mdp, pi) + 0.5 * policy_evaluation(mdp, pi_t[1]),
    )
    with pytest.raises(ValueError, match="horizon must be a non-negative integer"):
        state_distributions(mdp, pi, -1)
