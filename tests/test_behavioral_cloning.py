import numpy as np
import pytest

from ilcourse import (
    Demonstrations,
    DiscretizedPolicy,
    GridWorld,
    TabularPolicy,
    Trajectory,
    behavioral_clone_tabular,
    rollout,
    rollout_bc_policy,
)
from ilcourse.envs.discretize import Discretizer
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.learners import LearnerResult, Result, clone_tabular


def brute_force_clone(pairs, n_states, n_actions, alpha=1.0):
    counts = [[alpha] * n_actions for _ in range(n_states)]
    for s, a in pairs:
        counts[s][a] += 1
    return np.array([[c / sum(row) for c in row] for row in counts])


def test_vectorised_counts_match_a_python_loop():
    rng = np.random.default_rng(0)
    pairs = list(
        zip(rng.integers(0, 30, 5000).tolist(), rng.integers(0, 5, 5000).tolist(), strict=True)
    )
    for alpha in (1.0, 0.5):
        np.testing.assert_allclose(
            behavioral_clone_tabular(pairs, 30, 5, smoothing=alpha),
            brute_force_clone(pairs, 30, 5, alpha),
        )


def test_smoothing_and_normalisation():
    pi = behavioral_clone_tabular([(0, 1), (0, 1), (0, 0)], n_states=2, n_actions=3)
    np.testing.assert_allclose(pi[0], [2 / 6, 3 / 6, 1 / 6])
    np.testing.assert_allclose(pi[1], 1 / 3)  # unseen state: uniform
    np.testing.assert_allclose(pi.sum(axis=1), 1.0)
    plain = behavioral_clone_tabular([(0, 1), (0, 1), (0, 0)], n_states=2, n_actions=3, smoothing=0)
    np.testing.assert_allclose(
        plain, [[1 / 3, 2 / 3, 0], [1 / 3, 1 / 3, 1 / 3]]
    )  # maximum likelihood, uniform where no data


def test_accepts_pairs_arrays_and_demonstrations():
    traj = Trajectory(np.array([0, 1, 1]), np.array([2, 0]), np.zeros(2))
    from_demos = behavioral_clone_tabular(Demonstrations([traj]), 2, 3)
    from_arrays = behavioral_clone_tabular((np.array([0, 1]), np.array([2, 0])), 2, 3)
    from_pairs = behavioral_clone_tabular([(0, 2), (1, 0)], 2, 3)
    np.testing.assert_array_equal(from_demos, from_arrays)
    np.testing.assert_array_equal(from_pairs, from_arrays)
    np.testing.assert_allclose(behavioral_clone_tabular([], 2, 2), 0.5)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([(0, 3)], 2, 3), r"demos actions must lie in \[0, 3\)"),
        (([(5, 0)], 2, 3), r"demos states must lie in \[0, 2\)"),
        (([(-1, 0)], 2, 3), r"demos states must lie in \[0, 2\)"),
        (([(0.5, 0)], 2, 3), r"demos states must hold integers"),
        (([(0, 1, 2)], 2, 3), r"demos must be .*\(state, action\) pairs"),
    ],
)
def test_bad_demos_raise_clear_errors(args, message):
    with pytest.raises(ValueError, match=message):
        behavioral_clone_tabular(*args)


def test_negative_smoothing_is_rejected():
    with pytest.raises(ValueError, match=r"^smoothing must"):
        behavioral_clone_tabular([(0, 0)], 1, 1, smoothing=-1)


def test_rollout_bc_policy_is_greedy_and_seeded():
    world = GridWorld.from_ascii("S..G", {".": -1.0}, slip=0.2)
    pi = np.tile([0.0, 0.6, 0.0, 0.4], (4, 1))  # greedy: always right
    a = rollout_bc_policy(pi, GridWorldEnv(world), seed=3)
    b = rollout_bc_policy(pi, GridWorldEnv(world), seed=3)
    assert np.all(a.actions == 1) and a.terminated
    np.testing.assert_array_equal(a.observations, b.observations)
    sampled = rollout_bc_policy(pi, GridWorldEnv(world), greedy=False, seed=3, max_steps=50)
    assert set(sampled.actions.tolist()) <= {1, 3} and 3 in sampled.actions


def test_clone_tabular_is_the_table_on_the_learner_contract():
    pairs = [(0, 1), (0, 1), (0, 0), (2, 2)]
    result = clone_tabular(pairs, 3, 3)
    assert isinstance(result, Result) and isinstance(result, LearnerResult)
    assert result.history == [{"n_pairs": 4}]
    assert isinstance(result.policy, TabularPolicy) and not result.policy.greedy
    np.testing.assert_array_equal(result.policy.table, behavioral_clone_tabular(pairs, 3, 3))
    greedy = clone_tabular(pairs, 3, 3, greedy=True).policy
    np.testing.assert_array_equal(greedy.table, result.policy.table)
    np.testing.assert_array_equal(greedy.matrix.argmax(axis=1), [1, 0, 2])  # ties: first action
    assert greedy.act(0) == 1 and greedy.act(1) == 0  # a greedy table needs no rng
    with pytest.raises(ValueError, match="pass rng"):
        result.policy.act(0)


def test_clone_tabular_through_a_discretizer_acts_on_observations():
    disc = Discretizer(low=[0.0], high=[1.0], bins=[2])
    demos = (np.array([0.1, 0.2, 0.8]), np.array([1, 1, 0]))
    demos = Demonstrations([Trajectory(demos[0][:, None], demos[1], None)])
    result = clone_tabular(demos, disc.n_states, 2, greedy=True, discretizer=disc)
    assert isinstance(result.policy, DiscretizedPolicy) and result.policy.greedy
    np.testing.assert_array_equal(result.policy.act_batch(np.array([[0.3], [0.9]])), [1, 0])
    np.testing.assert_allclose(result.policy.table.table, [[1 / 4, 3 / 4], [2 / 3, 1 / 3]])


def test_a_rolled_out_clone_iterates_as_steps_like_the_sketch():
    world = GridWorld.from_ascii("S..G", {".": -1.0}, slip=0.0)
    pi = np.tile([0.0, 1.0, 0.0, 0.0], (4, 1))
    trajectory = rollout_bc_policy(pi, GridWorldEnv(world), 50, seed=0)
    steps = [(s, a, r) for s, a, r in trajectory]
    assert [a for _, a, _ in steps] == [1, 1, 1] and trajectory.terminated
    assert [r for _, _, r in steps] == trajectory.rewards.tolist()
    same = rollout(GridWorldEnv(world), TabularPolicy(pi, greedy=True), 1, max_steps=50, seed=0)[0]
    np.testing.assert_array_equal(trajectory.observations, same.observations)
