"""The policy protocol: defaults, the greedy flag, mixtures, time-indexed policies, clear errors."""

import numpy as np
import pytest

from ilcourse import GridWorld, rollout
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.policies import (
    FunctionPolicy,
    MixturePolicy,
    Policy,
    TabularPolicy,
    TimeIndexedPolicy,
    UniformPolicy,
    as_policy,
)

STOCHASTIC = np.array([[0.2, 0.8], [0.6, 0.4]])


def test_a_stochastic_policy_asks_for_rng_and_a_deterministic_one_does_not():
    with pytest.raises(ValueError, match="pass rng"):
        TabularPolicy(STOCHASTIC).act(0)
    with pytest.raises(ValueError, match="pass rng"):
        UniformPolicy(2).act_batch(np.zeros(3))
    with pytest.raises(TypeError, match="numpy.random.Generator"):
        TabularPolicy(STOCHASTIC).act(0, rng=3)
    assert TabularPolicy(STOCHASTIC, greedy=True).act(0) == 1
    assert TabularPolicy(np.array([1, 0]), n_actions=2).act(1) == 0


def test_greedy_is_the_argmax_with_ties_to_the_first_action():
    tie = np.array([[0.5, 0.5], [0.3, 0.7]])
    greedy = TabularPolicy(tie, greedy=True)
    np.testing.assert_array_equal(greedy.matrix, [[1, 0], [0, 1]])
    np.testing.assert_array_equal(greedy.table, tie)
    np.testing.assert_array_equal(greedy.act_batch(np.array([0, 1, 0])), [0, 1, 0])


def test_the_default_act_batch_is_a_loop_over_act():
    policy = FunctionPolicy(lambda s: int(s) % 2)
    np.testing.assert_array_equal(policy.act_batch(np.arange(5)), [0, 1, 0, 1, 0])
    policy.reset()  # the default reset does nothing


def test_a_mixture_per_step_acts_by_the_weighted_sum_of_its_components():
    a = TabularPolicy(np.array([0, 0]), n_actions=2)
    b = TabularPolicy(np.array([1, 1]), n_actions=2)
    mix = MixturePolicy([a, b], [0.3, 0.7])
    rng = np.random.default_rng(0)
    share = np.mean(mix.act_batch(np.zeros(20_000, dtype=int), rng))
    assert share == pytest.approx(0.7, abs=0.015)
    share_one = np.mean([mix.act(0, rng) for _ in range(5_000)])
    assert share_one == pytest.approx(0.7, abs=0.03)
    np.testing.assert_allclose(mix.matrix, [[0.3, 0.7], [0.3, 0.7]])
    np.testing.assert_allclose(mix.probs(np.array([1])), [[0.3, 0.7]])


def test_a_mixture_per_episode_keeps_one_component_for_a_whole_episode():
    world = GridWorld(np.zeros((1, 6)))
    right = FunctionPolicy(lambda s: 1)
    left = FunctionPolicy(lambda s: 3)
    mix = MixturePolicy([right, left], [0.5, 0.5], per="episode")
    env = GridWorldEnv(world, max_episode_steps=None)
    demos = rollout(env, mix, n_episodes=40, max_steps=5, seed=0)
    kinds = {tuple(np.unique(t.actions)) for t in demos}
    assert kinds == {(1,), (3,)}  # every episode uses one component only, and both occur


def test_a_time_indexed_policy_counts_its_steps_and_rolls_out():
    world = GridWorld(np.zeros((1, 4)))
    H, S = 3, world.mdp.n_states
    tables = np.zeros((H, S, 4))
    tables[:, :, 1] = 1.0  # right, right, ...
    tables[1, :, 1], tables[1, :, 3] = 0.0, 1.0  # ... but left at t = 1
    policy = TimeIndexedPolicy(tables)
    demos = rollout(
        GridWorldEnv(world, max_episode_steps=None), policy, n_episodes=2, max_steps=H, seed=0
    )
    for traj in demos:
        np.testing.assert_array_equal(traj.actions, [1, 3, 1])
    with pytest.raises(ValueError, match="call reset"):
        policy.act(0)
    assert isinstance(as_policy(tables), TimeIndexedPolicy)


def test_as_policy_adapts_objects_that_only_act():
    class OnlyAct:
        def act(self, obs, rng):
            return 1

    policy = as_policy(OnlyAct())
    assert isinstance(policy, Policy)
    np.testing.assert_array_equal(policy.act_batch(np.zeros(3)), [1, 1, 1])
    with pytest.raises(ValueError, match=r"policy must be .* got shape \(0,\)"):
        as_policy(np.array([]))
    with pytest.raises(TypeError, match="policy must be a Policy"):
        as_policy(3)


def test_mixture_errors_name_the_problem():
    a = TabularPolicy(np.array([0]), n_actions=2)
    with pytest.raises(ValueError, match="one weight per component"):
        MixturePolicy([a], [0.5, 0.5])
    with pytest.raises(ValueError, match="sum to 1"):
        MixturePolicy([a, a], [0.5, 0.6])
    with pytest.raises(ValueError, match="per must be"):
        MixturePolicy([a], [1.0], per="trajectory")
