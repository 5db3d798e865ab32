"""Chapter 9's depth-limited lookahead planner: it equals backward induction, sees only what it
can reach, and checks its inputs."""

import numpy as np
import pytest

from ilcourse.envs.gridworld import GridWorld
from ilcourse.envs.worlds import heatmap_world
from ilcourse.tabular import TabularMDP, policy_return, value_iteration
from ilcourse.tabular.lookahead import lookahead_policy, lookahead_q


def test_depth_d_search_equals_d_step_backward_induction():
    world = heatmap_world()
    mdp = world.mdp
    finite = TabularMDP(mdp.P, mdp.R, gamma=mdp.gamma, p0=mdp.p0, horizon=5)
    np.testing.assert_allclose(lookahead_q(mdp, 5), value_iteration(finite).Q[0], atol=1e-12)
    leaf = value_iteration(
        mdp
    ).V  # with the optimal values at the leaves, depth 1 is already optimal
    np.testing.assert_allclose(lookahead_q(mdp, 1, leaf_value=leaf), mdp.q_values(leaf))
    assert policy_return(mdp, lookahead_policy(mdp, 1, leaf_value=leaf)) == pytest.approx(
        policy_return(mdp, value_iteration(mdp).policy)
    )


def test_the_planner_sees_only_reward_within_its_depth():
    world = GridWorld.from_ascii("S.....G", rewards={"G": 1.0})
    assert np.allclose(lookahead_policy(world.mdp, 5)[0], 0.25)  # the goal is 6 steps away
    assert lookahead_policy(world.mdp, 6)[0].tolist() == [0.0, 1.0, 0.0, 0.0]
    deep = [policy_return(world.mdp, lookahead_policy(world.mdp, d)) for d in range(1, 9)]
    assert all(
        b >= a - 1e-12 for a, b in zip(deep, deep[1:], strict=False)
    )  # deeper never worse here


def test_bad_inputs_are_rejected():
    mdp = heatmap_world().mdp
    for depth in (0, -1, 2.5, True):
        with pytest.raises((TypeError, ValueError), match="depth"):
            lookahead_q(mdp, depth)
    with pytest.raises(ValueError, match="leaf_value"):
        lookahead_q(mdp, 2, leaf_value=np.zeros(3))
