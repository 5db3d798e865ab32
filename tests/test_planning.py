import itertools

import numpy as np
import pytest

from ilcourse import (
    TabularMDP,
    bellman_residual,
    policy_evaluation,
    policy_return,
    rollout,
    value_iteration,
)
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.policies import as_policy_matrix, uniform_policy

from .conftest import random_mdp


def brute_force_values(mdp: TabularMDP, policy) -> np.ndarray:
    """V^pi from the definition, assembled entry by entry with loops and solved densely."""
    S, A = mdp.n_states, mdp.n_actions
    pi = as_policy_matrix(policy, S, A)
    T = mdp.dense_T()
    P = np.array(
        [[sum(pi[s, a] * T[s, a, s2] for a in range(A)) for s2 in range(S)] for s in range(S)]
    )
    r = np.array([sum(pi[s, a] * mdp.R[s, a] for a in range(A)) for s in range(S)])
    return np.linalg.solve(np.eye(S) - mdp.gamma * P, r)


@pytest.mark.parametrize("sparse", [False, True])
def test_value_iteration_reaches_a_fixed_point(sparse):
    mdp = random_mdp(8, 3, seed=10, gamma=0.95, sparse=sparse, k=3)
    res = value_iteration(mdp, tol=1e-10)
    assert res.residual < 1e-9
    assert bellman_residual(mdp, res.V) == pytest.approx(res.residual)
    np.testing.assert_allclose(res.Q.max(axis=1), res.V, atol=1e-9)


def test_value_iteration_beats_every_deterministic_policy():
    mdp = random_mdp(4, 3, seed=11, gamma=0.9)
    res = value_iteration(mdp, tol=1e-12)
    best = np.full(4, -np.inf)
    for actions in itertools.product(range(3), repeat=4):
        V = brute_force_values(mdp, np.array(actions))
        assert np.all(res.V >= V - 1e-8)
        best = np.maximum(best, V)
    np.testing.assert_allclose(res.V, best, atol=1e-8)  # and the optimum is attained


@pytest.mark.parametrize("sparse", [False, True])
def test_policy_evaluation_matches_brute_force_linear_solve(sparse):
    mdp = random_mdp(7, 3, seed=12, gamma=0.9, sparse=sparse, k=4)
    pi = np.random.default_rng(0).dirichlet(np.ones(3), size=7)
    np.testing.assert_allclose(policy_evaluation(mdp, pi), brute_force_values(mdp, pi), rtol=1e-10)
    actions = np.array([0, 1, 2, 0, 1, 2, 0])
    np.testing.assert_allclose(
        policy_evaluation(mdp, actions), brute_force_values(mdp, actions), rtol=1e-10
    )


def test_value_of_greedy_policy_is_the_optimal_value():
    mdp = random_mdp(6, 2, seed=13, gamma=0.8)
    res = value_iteration(mdp, tol=1e-12)
    np.testing.assert_allclose(policy_evaluation(mdp, res.policy), res.V, atol=1e-9)


def test_dense_and_sparse_plans_are_identical():
    dense = random_mdp(9, 4, seed=14, gamma=0.95, k=3)
    sparse = random_mdp(9, 4, seed=14, gamma=0.95, k=3, sparse=True)
    a, b = value_iteration(dense), value_iteration(sparse)
    np.testing.assert_allclose(a.V, b.V, atol=1e-10)
    np.testing.assert_array_equal(a.policy, b.policy)


def test_finite_horizon_backward_induction_matches_enumeration():
    mdp = random_mdp(3, 2, seed=15, gamma=1.0, horizon=3)
    res = value_iteration(mdp)
    assert res.V.shape == (4, 3) and res.Q.shape == (3, 3, 2) and res.policy.shape == (3, 3)
    np.testing.assert_allclose(res.V[-1], 0.0)
    # Enumerate every time-indexed deterministic policy (2^(3*3) = 512 of them).
    best = np.full(3, -np.inf)
    for flat in itertools.product(range(2), repeat=9):
        V = policy_evaluation(mdp, np.array(flat).reshape(3, 3))
        best = np.maximum(best, V[0])
    np.testing.assert_allclose(res.V[0], best, atol=1e-12)
    np.testing.assert_allclose(policy_evaluation(mdp, res.policy)[0], res.V[0], atol=1e-12)


def test_finite_horizon_stationary_policy_sums_rewards():
    # One state, one action, reward 1, horizon 5, gamma 0.5: V_0 = 1 + 0.5 + ... + 0.5^4.
    mdp = TabularMDP(np.ones((1, 1, 1)), np.ones(1), gamma=0.5, horizon=5)
    np.testing.assert_allclose(
        policy_evaluation(mdp, np.array([0]))[0], [sum(0.5**t for t in range(5))]
    )


def test_policy_return_agrees_with_monte_carlo_rollouts():
    from ilcourse.envs.worlds import dock_world

    world = dock_world()
    res = value_iteration(world.mdp)
    exact = policy_return(world.mdp, res.policy)
    demos = rollout(GridWorldEnv(world, max_episode_steps=400), res.policy, n_episodes=2000, seed=3)
    returns = demos.returns(world.gamma)
    stderr = returns.std() / np.sqrt(len(returns))
    assert abs(returns.mean() - exact) < 4 * stderr


def test_value_iteration_rejects_bad_tolerance_and_reports_non_convergence():
    mdp = random_mdp(3, 2, seed=16, gamma=0.99)
    with pytest.raises(ValueError, match="tol must be positive"):
        value_iteration(mdp, tol=0)
    with pytest.raises(RuntimeError, match="did not reach tol"):
        value_iteration(mdp, tol=1e-12, max_iters=3)


def test_policy_evaluation_rejects_bad_policies():
    mdp = random_mdp(3, 2, seed=17)
    with pytest.raises(ValueError, match=r"policy rows must sum to 1"):
        policy_evaluation(mdp, np.full((3, 2), 0.4))
    with pytest.raises(ValueError, match=r"policy must lie in \[0, 2\)"):
        policy_evaluation(mdp, np.array([0, 1, 2]))
    with pytest.raises(ValueError, match=r"policy matrix must have shape \(3, 2\)"):
        policy_evaluation(mdp, np.full((2, 2), 0.5))


@pytest.mark.parametrize("sparse", [False, True])
def test_policy_iteration_finds_the_value_iteration_optimum_in_few_evaluations(sparse):
    from ilcourse.tabular import policy_iteration

    mdp = random_mdp(30, 4, seed=13, gamma=0.99, sparse=sparse, k=3)
    pi = policy_iteration(mdp)
    vi = value_iteration(mdp, tol=1e-11)
    np.testing.assert_allclose(pi.V, vi.V, atol=1e-7)
    np.testing.assert_allclose(
        brute_force_values(mdp, pi.policy), vi.V, atol=1e-7
    )  # its policy is optimal
    assert pi.residual < 1e-8 and pi.n_iters < vi.n_iters / 50


def test_policy_iteration_does_not_cycle_on_ties_and_refuses_a_finite_horizon():
    from ilcourse.tabular import policy_iteration

    T = np.zeros((2, 3, 2))
    T[:, :, 0] = 1.0
    tied = TabularMDP(T, np.zeros((2, 3)), gamma=0.9)  # every action equally good
    res = policy_iteration(tied)
    assert res.n_iters == 1 and np.all(res.policy == 0)
    with pytest.raises(ValueError, match="infinite-horizon"):
        policy_iteration(random_mdp(3, 2, seed=0, gamma=1.0, horizon=4))


def test_the_uniform_policy_is_a_distribution_and_scores_the_average_of_the_actions():
    pi = uniform_policy(3, 4)
    assert pi.shape == (3, 4) and np.allclose(pi.sum(axis=1), 1.0)
    mdp = TabularMDP(
        np.tile(np.eye(3)[:, None, :], (1, 4, 1)),
        np.arange(12.0).reshape(3, 4),
        gamma=0.5,
        p0=np.array([1.0, 0, 0]),
    )
    assert policy_return(mdp, pi) == pytest.approx(
        np.mean([0, 1, 2, 3]) / (1 - 0.5)
    )  # staying put, paying the mean reward of state 0
    with pytest.raises(ValueError, match="n_states must be a positive integer"):
        uniform_policy(0, 4)
