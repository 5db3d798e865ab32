"""Chapters 4 and 5's ambiguity room: many rewards explain one behaviour.

A 5 x 5 room with a wall bar across the middle: the robot goes from S (bottom) to G (top)
around the bar on the left or on the right. The expert picks uniformly among its optimal
actions, so it passes each side half the time. Chapter 4 shows that several rewards make it
optimal and that max-margin's answers commit to one side; chapter 5 shows MaxEnt IRL's one
stochastic policy that matches it.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_finite_array
from ..envs.gridworld import GridWorld
from ..tabular import (
    TabularMDP,
    feature_expectations,
    policy_evaluation,
    policy_iteration,
    reach_probabilities,
    value_iteration,
)

AMBIGUITY_LAYOUT = """
..G..
.....
.###.
.....
..S..
"""


def ambiguity_world() -> GridWorld:
    """The room: G pays 1 per step spent on it ("up" keeps the robot there); no slip,
    :math:`\\gamma = 0.9`."""
    return GridWorld.from_ascii(AMBIGUITY_LAYOUT, rewards={"G": 1.0}, terminal="", gamma=0.9)


def tie_breaking_expert(mdp: TabularMDP) -> np.ndarray:
    """An optimal expert that picks uniformly among its optimal actions, (S, A).

    It goes left and right around the bar equally often.
    """
    Q = value_iteration(mdp, tol=1e-12).Q
    best = (Q >= Q.max(axis=1, keepdims=True) - 1e-9).astype(float)
    return best / best.sum(axis=1, keepdims=True)


def side_probabilities(world: GridWorld, policy, horizon: int = 30) -> tuple[float, float]:
    """Probabilities of passing the bar on the left (cell (2, 0)) and on the right (cell
    (2, 4)) within ``horizon`` steps."""
    out = []
    for col in (0, 4):
        target = np.zeros(world.mdp.n_states, dtype=bool)
        target[world.state(2, col)] = True
        out.append(float(reach_probabilities(world.mdp, policy, target, horizon)[-1]))
    return out[0], out[1]


def describe_reward(world: GridWorld, expert: np.ndarray, reward: np.ndarray, policy=None) -> dict:
    """What a state reward says about the expert: its regret, the planner's sides, the mismatch.

    ``policy`` defaults to the reward's optimal policy (policy iteration, ties to the
    lowest action index). The mismatch is :math:`\\|\\mu_\\pi - \\mu_E\\|_1 / \\|\\mu_E\\|_1` with
    one-hot state features (the discounted state occupancies). ``reward`` is a finite state
    reward, shape (S,).
    """
    reward = as_finite_array(reward, "reward")
    if reward.shape != (world.mdp.n_states,):
        raise ValueError(f"reward must have shape ({world.mdp.n_states},), got {reward.shape}")
    model = world.mdp.with_reward(np.repeat(reward[:, None], world.mdp.n_actions, axis=1))
    optimal = policy_iteration(model)
    policy = optimal.policy if policy is None else policy
    regret = float(model.p0 @ (optimal.V - policy_evaluation(model, expert)))
    F = world.one_hot_features()
    mu_E = feature_expectations(world.mdp, expert, F)
    mismatch = np.abs(feature_expectations(world.mdp, policy, F) - mu_E).sum() / np.abs(mu_E).sum()
    left, right = side_probabilities(world, policy)
    return {
        "expert_regret": round(max(regret, 0.0), 4),
        "left": round(left, 3),
        "right": round(right, 3),
        "mismatch": round(float(mismatch), 4),
    }
