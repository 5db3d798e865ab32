"""Bad input to the tabular core, the data path, the policies and the environments.

Every case calls a public entry point the way a careless learner might and asserts that
the error is a ``ValueError``/``TypeError`` whose message names the argument at fault.
"""

import gymnasium as gym
import numpy as np
import pytest
import scipy.sparse as sp

from ilcourse import (
    Demonstrations,
    GridWorld,
    MixturePolicy,
    TabularMDP,
    TabularPolicy,
    TimeIndexedPolicy,
    Trajectory,
    UniformPolicy,
    as_demonstrations,
    as_policy,
    as_policy_matrix,
    bellman_residual,
    empirical_feature_expectations,
    feature_expectations,
    mix_with_uniform,
    optimal_expert,
    policy_evaluation,
    policy_iteration,
    policy_return,
    reach_probabilities,
    rollout,
    rollout_steps,
    soft_value_iteration,
    state_distance,
    state_distributions,
    value_iteration,
)
from ilcourse.data import trajectory_features
from ilcourse.envs.discretize import Discretizer, mountain_car_discretizer
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.envs.worlds import dock_world
from ilcourse.envs.wrappers import UniformStart
from ilcourse.policies import DiscretizedPolicy, FunctionPolicy, uniform_policy
from ilcourse.seeding import generator, spawn
from ilcourse.tabular import occupancy
from ilcourse.tabular.lookahead import lookahead_policy, lookahead_q
from ilcourse.tabular.soft import logsumexp_rows

NAN, INF = float("nan"), float("inf")


def _T(S: int = 3, A: int = 2) -> np.ndarray:
    return np.full((S, A, S), 1.0 / S)


MDP = TabularMDP(_T(), np.zeros((3, 2)), gamma=0.9)
FINITE = TabularMDP(_T(), np.zeros((3, 2)), gamma=1.0, horizon=4)
F = np.eye(3)
PI = np.full((3, 2), 0.5)
DEMOS = Demonstrations([Trajectory(np.array([0, 1, 2]), np.array([0, 1]), np.zeros(2))])
WORLD = GridWorld(np.zeros((2, 3)))


class Forever(gym.Env):
    """An environment whose episodes never end (no time limit)."""

    observation_space = gym.spaces.Discrete(1)
    action_space = gym.spaces.Discrete(2)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return 0, {}

    def step(self, action):
        return 0, 0.0, False, False, {}


def grid_env():
    return GridWorldEnv(WORLD, max_episode_steps=5)


CASES = {
    # --- TabularMDP --------------------------------------------------------------------
    "mdp-ragged-T": (lambda: TabularMDP([[[1.0]], [[0.5, 0.5]]], [0, 0]), ValueError, "T"),
    "mdp-T-string": (lambda: TabularMDP("T", [0.0]), TypeError, "T"),
    "mdp-T-2d": (lambda: TabularMDP(np.eye(3), np.zeros(3)), ValueError, "T"),
    "mdp-T-nan": (lambda: TabularMDP(_T() * NAN, np.zeros(3)), ValueError, "T"),
    "mdp-T-rows": (lambda: TabularMDP(_T() * 2, np.zeros(3)), ValueError, "T"),
    "mdp-T-negative": (
        lambda: TabularMDP(
            np.stack([_T()[..., 0] * 0 - 1, _T()[..., 1] * 0 + 1, _T()[..., 2] * 0 + 1], -1),
            np.zeros(3),
        ),
        ValueError,
        "T",
    ),
    "mdp-no-states": (lambda: TabularMDP(np.zeros((0, 2, 0)), np.zeros(0)), ValueError, "T"),
    "mdp-no-actions": (lambda: TabularMDP(np.zeros((3, 0, 3)), np.zeros((3, 0))), ValueError, "T"),
    "mdp-sparse-shape": (lambda: TabularMDP(sp.eye(5, 3), np.zeros(3)), ValueError, "T"),
    "mdp-R-shape": (lambda: TabularMDP(_T(), np.zeros(4)), ValueError, "R"),
    "mdp-R-nan": (lambda: TabularMDP(_T(), [0, NAN, 0]), ValueError, "R"),
    "mdp-R-inf": (lambda: TabularMDP(_T(), [0, INF, 0]), ValueError, "R"),
    "mdp-R-ragged": (lambda: TabularMDP(_T(), [[0, 0], [0], [0, 0]]), ValueError, "R"),
    "mdp-gamma-string": (lambda: TabularMDP(_T(), np.zeros(3), gamma="0.9"), TypeError, "gamma"),
    "mdp-gamma-high": (lambda: TabularMDP(_T(), np.zeros(3), gamma=1.5), ValueError, "gamma"),
    "mdp-gamma-zero": (lambda: TabularMDP(_T(), np.zeros(3), gamma=0.0), ValueError, "gamma"),
    "mdp-gamma-nan": (lambda: TabularMDP(_T(), np.zeros(3), gamma=NAN), ValueError, "gamma"),
    "mdp-gamma-one": (lambda: TabularMDP(_T(), np.zeros(3), gamma=1.0), ValueError, "gamma"),
    "mdp-horizon-zero": (lambda: TabularMDP(_T(), np.zeros(3), horizon=0), ValueError, "horizon"),
    "mdp-horizon-float": (lambda: TabularMDP(_T(), np.zeros(3), horizon=2.5), TypeError, "horizon"),
    "mdp-horizon-string": (
        lambda: TabularMDP(_T(), np.zeros(3), horizon="3"),
        TypeError,
        "horizon",
    ),
    "mdp-p0-shape": (lambda: TabularMDP(_T(), np.zeros(3), p0=[1.0, 0]), ValueError, "p0"),
    "mdp-p0-sum": (lambda: TabularMDP(_T(), np.zeros(3), p0=[0.5, 0, 0]), ValueError, "p0"),
    "mdp-p0-nan": (lambda: TabularMDP(_T(), np.zeros(3), p0=[NAN, 0, 1]), ValueError, "p0"),
    "mdp-with-reward-shape": (lambda: MDP.with_reward(np.zeros(5)), ValueError, "R"),
    "mdp-state-range": (lambda: MDP.next_state_distribution(3, 0), ValueError, "s"),
    "mdp-action-range": (lambda: MDP.next_state_distribution(0, -1), ValueError, "a"),
    # --- planning ----------------------------------------------------------------------
    "vi-not-mdp": (lambda: value_iteration(_T()), TypeError, "mdp"),
    "vi-max-iters-zero": (lambda: value_iteration(MDP, max_iters=0), ValueError, "max_iters"),
    "vi-max-iters-float": (lambda: value_iteration(MDP, max_iters=10.5), TypeError, "max_iters"),
    "vi-tol-zero": (lambda: value_iteration(MDP, tol=0), ValueError, "tol"),
    "vi-tol-nan": (lambda: value_iteration(MDP, tol=NAN), ValueError, "tol"),
    "vi-tol-string": (lambda: value_iteration(MDP, tol="1e-8"), TypeError, "tol"),
    "pi-max-iters-zero": (lambda: policy_iteration(MDP, max_iters=0), ValueError, "max_iters"),
    "pi-max-iters-negative": (lambda: policy_iteration(MDP, max_iters=-3), ValueError, "max_iters"),
    "pe-policy-shape": (
        lambda: policy_evaluation(MDP, np.full((3, 3), 1 / 3)),
        ValueError,
        "policy",
    ),
    "pe-policy-nan": (lambda: policy_evaluation(MDP, np.full((3, 2), NAN)), ValueError, "policy"),
    "pe-policy-rows": (lambda: policy_evaluation(MDP, np.full((3, 2), 0.7)), ValueError, "policy"),
    "pe-policy-action-range": (lambda: policy_evaluation(MDP, [0, 1, 2]), ValueError, "policy"),
    "pe-policy-empty": (lambda: policy_evaluation(MDP, []), ValueError, "policy"),
    "pe-finite-time-rows": (
        lambda: policy_evaluation(FINITE, np.zeros((2, 3), int)),
        ValueError,
        "policy",
    ),
    "pe-not-mdp": (lambda: policy_evaluation("mdp", PI), TypeError, "mdp"),
    "return-policy-shape": (lambda: policy_return(MDP, np.zeros(4, int)), ValueError, "policy"),
    "residual-V-shape": (lambda: bellman_residual(MDP, np.zeros(4)), ValueError, "V"),
    "residual-V-nan": (lambda: bellman_residual(MDP, [0, NAN, 0]), ValueError, "V"),
    "expert-tol": (lambda: optimal_expert(MDP, tol=-1), ValueError, "tol"),
    "expert-not-mdp": (lambda: optimal_expert(_T()), TypeError, "mdp"),
    # --- soft value iteration ----------------------------------------------------------
    "soft-n-iters-zero": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 0.9, n_iters=0),
        ValueError,
        "n_iters",
    ),
    "soft-n-iters-float": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 0.9, n_iters=2.5),
        TypeError,
        "n_iters",
    ),
    "soft-tol-negative": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 0.9, tol=-1.0),
        ValueError,
        "tol",
    ),
    "soft-gamma-string": (
        lambda: soft_value_iteration(np.zeros(3), _T(), "0.9"),
        TypeError,
        "gamma",
    ),
    "soft-gamma-high": (lambda: soft_value_iteration(np.zeros(3), _T(), 1.5), ValueError, "gamma"),
    "soft-R-nan": (lambda: soft_value_iteration([0, NAN, 0], _T(), 0.9), ValueError, "R"),
    "soft-R-shape": (lambda: soft_value_iteration(np.zeros(5), _T(), 0.9), ValueError, "R"),
    "soft-horizon-negative": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 1.0, horizon=-1),
        ValueError,
        "horizon",
    ),
    "soft-V0-shape": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 0.9, V0=np.zeros(2)),
        ValueError,
        "V0",
    ),
    "soft-V0-nan": (
        lambda: soft_value_iteration(np.zeros(3), _T(), 0.9, V0=[NAN, 0, 0]),
        ValueError,
        "V0",
    ),
    "logsumexp-1d": (lambda: logsumexp_rows(np.zeros(3)), ValueError, "Q"),
    "logsumexp-nan": (lambda: logsumexp_rows(np.full((2, 2), NAN)), ValueError, "Q"),
    # --- occupancy and feature expectations --------------------------------------------
    "fe-features-nan": (
        lambda: feature_expectations(MDP, PI, np.full((3, 2), NAN)),
        ValueError,
        "features",
    ),
    "fe-features-inf": (
        lambda: feature_expectations(MDP, PI, np.full((3, 2), INF)),
        ValueError,
        "features",
    ),
    "fe-features-shape": (lambda: feature_expectations(MDP, PI, np.eye(4)), ValueError, "features"),
    "fe-features-1d": (lambda: feature_expectations(MDP, PI, np.zeros(3)), ValueError, "features"),
    "fe-horizon-negative": (
        lambda: feature_expectations(MDP, PI, F, horizon=-1),
        ValueError,
        "horizon",
    ),
    "fe-horizon-zero": (lambda: feature_expectations(MDP, PI, F, horizon=0), ValueError, "horizon"),
    "fe-horizon-float": (
        lambda: feature_expectations(MDP, PI, F, horizon=2.5),
        TypeError,
        "horizon",
    ),
    "fe-policy-rows": (
        lambda: feature_expectations(MDP, np.full((3, 2), 0.2), F),
        ValueError,
        "policy",
    ),
    "fe-time-policy-shape": (
        lambda: feature_expectations(MDP, np.full((2, 3, 2), 0.5), F, horizon=3),
        ValueError,
        "policy",
    ),
    "occupancy-horizon-negative": (lambda: occupancy(MDP, PI, horizon=-2), ValueError, "horizon"),
    "occupancy-policy-nan": (lambda: occupancy(MDP, np.full((3, 2), NAN)), ValueError, "policy"),
    "dists-horizon-negative": (lambda: state_distributions(MDP, PI, -1), ValueError, "horizon"),
    "dists-horizon-string": (lambda: state_distributions(MDP, PI, "4"), TypeError, "horizon"),
    "reach-targets-shape": (lambda: reach_probabilities(MDP, PI, [True], 3), ValueError, "targets"),
    "reach-horizon-negative": (
        lambda: reach_probabilities(MDP, PI, [True, False, False], -1),
        ValueError,
        "horizon",
    ),
    "lookahead-depth-zero": (lambda: lookahead_q(MDP, 0), ValueError, "depth"),
    "lookahead-depth-float": (lambda: lookahead_q(MDP, 1.5), TypeError, "depth"),
    "lookahead-leaf-nan": (
        lambda: lookahead_q(MDP, 2, leaf_value=[0, NAN, 0]),
        ValueError,
        "leaf_value",
    ),
    "lookahead-rtol": (lambda: lookahead_policy(MDP, 2, rtol=-1.0), ValueError, "rtol"),
    # --- demonstrations and features of demonstrations ---------------------------------
    "traj-lengths": (
        lambda: Trajectory(np.zeros(5), np.zeros(2), None),
        ValueError,
        "observations",
    ),
    "traj-rewards": (
        lambda: Trajectory(np.zeros(3), np.zeros(2), np.zeros(3)),
        ValueError,
        "rewards",
    ),
    "demos-not-trajectories": (lambda: Demonstrations([(0, 1)]), TypeError, "Trajectory"),
    "as-demos-lengths": (
        lambda: as_demonstrations((np.zeros(3), np.zeros(2))),
        ValueError,
        "states and actions",
    ),
    "as-demos-empty": (lambda: as_demonstrations([]), ValueError, "demos"),
    "as-demos-empty-arrays": (
        lambda: as_demonstrations((np.zeros(0), np.zeros(0))),
        ValueError,
        "demos",
    ),
    "as-demos-ragged": (lambda: as_demonstrations([[(0, 1), (1,)], [(2, 0)]]), ValueError, "demos"),
    "as-demos-vector-action-pairs": (
        lambda: as_demonstrations([[(0, [1, 2])]]),
        ValueError,
        "demos",
    ),
    "from-pairs-ragged": (lambda: Trajectory.from_pairs([(0, 1), (1,)]), ValueError, "pairs"),
    "as-demos-number": (lambda: as_demonstrations(3), ValueError, "demos"),
    "empirical-gamma-high": (
        lambda: empirical_feature_expectations(DEMOS, F, gamma=1.5),
        ValueError,
        "gamma",
    ),
    "empirical-gamma-string": (
        lambda: empirical_feature_expectations(DEMOS, F, gamma="0.9"),
        TypeError,
        "gamma",
    ),
    "empirical-features-nan": (
        lambda: empirical_feature_expectations(DEMOS, np.full((3, 3), NAN), 0.9),
        ValueError,
        "features",
    ),
    "empirical-features-1d": (
        lambda: empirical_feature_expectations(DEMOS, np.zeros(3), 0.9),
        ValueError,
        "features",
    ),
    "empirical-state-range": (
        lambda: empirical_feature_expectations(DEMOS, np.eye(1), 0.9),
        ValueError,
        "states",
    ),
    "empirical-empty": (
        lambda: empirical_feature_expectations(Demonstrations([]), F, 0.9),
        ValueError,
        "demos",
    ),
    "trajectory-features-gamma-high": (
        lambda: trajectory_features(DEMOS, F, gamma=1.5),
        ValueError,
        "gamma",
    ),
    "trajectory-features-gamma": (
        lambda: trajectory_features(DEMOS, F, gamma=0.0),
        ValueError,
        "gamma",
    ),
    "distance-scale": (
        lambda: state_distance(np.zeros((2, 2)), np.zeros((2, 2)), [1.0, 0.0]),
        ValueError,
        "scale",
    ),
    "distance-shape": (
        lambda: state_distance(np.zeros((2, 2)), np.zeros((2, 3)), [1.0, 1.0]),
        ValueError,
        "reference",
    ),
    "distance-nan": (
        lambda: state_distance(np.full((2, 2), NAN), np.zeros((2, 2)), [1.0, 1.0]),
        ValueError,
        "states",
    ),
    # --- rollouts ----------------------------------------------------------------------
    "rollout-episodes-zero": (
        lambda: rollout(grid_env(), PI, n_episodes=0),
        ValueError,
        "n_episodes",
    ),
    "rollout-episodes-string": (
        lambda: rollout(grid_env(), UniformPolicy(4), n_episodes="2"),
        TypeError,
        "n_episodes",
    ),
    "rollout-max-steps-zero": (
        lambda: rollout(grid_env(), UniformPolicy(4), max_steps=0),
        ValueError,
        "max_steps",
    ),
    "rollout-seed-negative": (
        lambda: rollout(grid_env(), UniformPolicy(4), seed=-1),
        ValueError,
        "seed",
    ),
    "rollout-action-fraction": (
        lambda: rollout(grid_env(), lambda obs: 1.7, seed=0),
        ValueError,
        "action",
    ),
    "rollout-action-range": (
        lambda: rollout(grid_env(), lambda obs: 4, seed=0),
        ValueError,
        "action",
    ),
    "rollout-action-nan": (
        lambda: rollout(grid_env(), lambda obs: NAN, seed=0),
        ValueError,
        "action",
    ),
    "rollout-never-ends": (
        lambda: rollout(Forever(), UniformPolicy(2), seed=0),
        ValueError,
        "max_steps",
    ),
    "rollout-policy-type": (lambda: rollout(grid_env(), "expert"), TypeError, "policy"),
    "rollout-steps-zero": (
        lambda: rollout_steps(grid_env(), UniformPolicy(4), 0),
        ValueError,
        "n_steps",
    ),
    "rollout-steps-float": (
        lambda: rollout_steps(grid_env(), UniformPolicy(4), 10.5),
        TypeError,
        "n_steps",
    ),
    # --- policies ----------------------------------------------------------------------
    "as-policy-empty": (lambda: as_policy(np.array([])), ValueError, "policy"),
    "as-policy-3d": (lambda: as_policy(np.zeros((2, 2, 2))), ValueError, "policy"),
    "as-policy-nan": (lambda: as_policy(np.full((3, 2), NAN)), ValueError, "policy"),
    "as-policy-rows": (lambda: as_policy(np.full((3, 2), 0.3)), ValueError, "policy"),
    "as-policy-string": (lambda: as_policy("greedy"), TypeError, "policy"),
    "tabular-policy-negative": (
        lambda: TabularPolicy(np.array([[1.5, -0.5]])),
        ValueError,
        "table",
    ),
    "tabular-policy-actions-range": (
        lambda: TabularPolicy(np.array([0, 3]), n_actions=2),
        ValueError,
        "table",
    ),
    "tabular-policy-n-actions": (
        lambda: TabularPolicy(np.array([0, 1]), n_actions=0),
        ValueError,
        "n_actions",
    ),
    "tabular-policy-state": (lambda: TabularPolicy(PI).act(5, generator(0)), ValueError, "obs"),
    "time-policy-shape": (lambda: TimeIndexedPolicy(np.full((3, 2), 0.5)), ValueError, "tables"),
    "uniform-zero": (lambda: UniformPolicy(0), ValueError, "n_actions"),
    "uniform-float": (lambda: UniformPolicy(2.5), TypeError, "n_actions"),
    "uniform-matrix-zero-states": (lambda: uniform_policy(0, 2), ValueError, "n_states"),
    "uniform-matrix-negative-states": (lambda: uniform_policy(-1, 2), ValueError, "n_states"),
    "mixture-weights-nan": (lambda: MixturePolicy([PI, PI], [NAN, 1.0]), ValueError, "weights"),
    "mixture-weights-negative": (
        lambda: MixturePolicy([PI, PI], [1.5, -0.5]),
        ValueError,
        "weights",
    ),
    "mixture-weights-length": (lambda: MixturePolicy([PI, PI], [1.0]), ValueError, "weight"),
    "mixture-empty": (lambda: MixturePolicy([], []), ValueError, "component"),
    "mixture-per": (lambda: MixturePolicy([PI], [1.0], per="trajectory"), ValueError, "per"),
    "mix-uniform-epsilon": (lambda: mix_with_uniform(PI, 2, 1.5), ValueError, "epsilon"),
    "mix-uniform-epsilon-nan": (lambda: mix_with_uniform(PI, 2, NAN), ValueError, "epsilon"),
    "policy-matrix-n-states": (lambda: as_policy_matrix(PI, 0, 2), ValueError, "n_states"),
    "policy-matrix-shape": (lambda: as_policy_matrix(PI, 4, 2), ValueError, "policy"),
    "discretized-policy": (lambda: DiscretizedPolicy(PI, "cells"), TypeError, "discretizer"),
    "return-gamma": (lambda: DEMOS[0].discounted_return(gamma=1.5), ValueError, "gamma"),
    "return-gamma-negative": (lambda: DEMOS[0].discounted_return(gamma=-0.5), ValueError, "gamma"),
    "returns-gamma-nan": (lambda: DEMOS.returns(gamma=NAN), ValueError, "gamma"),
    "function-policy": (lambda: FunctionPolicy(3), TypeError, "fn"),
    # --- environments ------------------------------------------------------------------
    "grid-reward-nan": (lambda: GridWorld(np.full((2, 2), NAN)), ValueError, "cell_reward"),
    "grid-reward-1d": (lambda: GridWorld(np.zeros(4)), ValueError, "cell_reward"),
    "grid-reward-empty": (lambda: GridWorld(np.zeros((0, 3))), ValueError, "cell_reward"),
    "grid-walls-shape": (
        lambda: GridWorld(np.zeros((2, 2)), walls=np.zeros((3, 3), bool)),
        ValueError,
        "walls",
    ),
    "grid-slip": (lambda: GridWorld(np.zeros((2, 2)), slip=1.0), ValueError, "slip"),
    "grid-slip-nan": (lambda: GridWorld(np.zeros((2, 2)), slip=NAN), ValueError, "slip"),
    "grid-gamma": (lambda: GridWorld(np.zeros((2, 2)), gamma=1.5), ValueError, "gamma"),
    "grid-gamma-string": (lambda: GridWorld(np.zeros((2, 2)), gamma="0.9"), TypeError, "gamma"),
    "grid-all-walls": (
        lambda: GridWorld(np.zeros((1, 2)), walls=np.ones((1, 2), bool)),
        ValueError,
        "walls",
    ),
    "grid-start-sum": (
        lambda: GridWorld(np.zeros((2, 2)), start=np.zeros((2, 2))),
        ValueError,
        "start",
    ),
    "grid-ascii-empty": (lambda: GridWorld.from_ascii("", {}), ValueError, "layout"),
    "grid-macrocell": (lambda: WORLD.macrocell_features(0), ValueError, "size"),
    "grid-state-range": (lambda: WORLD.cell(6), ValueError, "s"),
    "grid-env-steps": (
        lambda: GridWorldEnv(WORLD, max_episode_steps=0),
        ValueError,
        "max_episode_steps",
    ),
    "grid-env-world": (lambda: GridWorldEnv(np.zeros((2, 2))), TypeError, "world"),
    "dock-slip": (lambda: dock_world(slip=-0.1), ValueError, "slip"),
    "discretizer-bins": (lambda: Discretizer([0.0], [1.0], [0]), ValueError, "bins"),
    "discretizer-order": (lambda: Discretizer([1.0], [0.0], [3]), ValueError, "high"),
    "discretizer-nan": (lambda: Discretizer([NAN], [1.0], [3]), ValueError, "low"),
    "discretizer-lengths": (lambda: Discretizer([0.0, 0.0], [1.0], [3]), ValueError, "low"),
    "discretizer-obs": (lambda: Discretizer([0.0], [1.0], [3])(np.zeros(2)), ValueError, "obs"),
    "discretizer-obs-nan": (lambda: Discretizer([0.0], [1.0], [3])([NAN]), ValueError, "obs"),
    "mountain-car-bins": (lambda: mountain_car_discretizer(0), ValueError, "n_bins"),
    "uniform-start-order": (
        lambda: UniformStart(gym.make("MountainCar-v0"), [0.0, 0.0], [-1.0, 0.0]),
        ValueError,
        "high",
    ),
    # --- seeding -----------------------------------------------------------------------
    "spawn-zero": (lambda: spawn(0, 0), ValueError, "n"),
    "spawn-float": (lambda: spawn(0, 2.5), TypeError, "n"),
    "seed-negative": (lambda: generator(-1), ValueError, "seed"),
    "seed-float": (lambda: generator(1.5), ValueError, "seed"),
}


@pytest.mark.parametrize("case", sorted(CASES), ids=str)
def test_bad_input_gives_an_error_that_names_the_argument(case):
    call, error, name = CASES[case]
    with pytest.raises(error, match=name):
        call()
