"""ilcourse: the code of an executable course on imitation learning.

Every algorithm of the course is implemented once, here; the chapters in ``chapters/``
import it, show its source and run it. ``import ilcourse`` stays light (numpy and scipy):
PyTorch, Gymnasium and cvxpy are imported only by the modules that need them.
"""

from .data import Demonstrations, Trajectory, empirical_feature_expectations, rollout, state_distance
from .envs import ACTION_NAMES, GridWorld
from .experts import optimal_expert
from .learners import behavioral_clone_tabular, dagger, max_margin_irl, maxent_irl, rollout_bc_policy, smile
from .policies import FunctionPolicy, Policy, TabularPolicy, UniformPolicy, as_policy, as_policy_matrix, mix_with_uniform
from .tabular import (
    PlanningResult,
    TabularMDP,
    bellman_residual,
    feature_expectations,
    policy_evaluation,
    policy_iteration,
    policy_return,
    reach_probabilities,
    soft_value_iteration,
    state_distributions,
    value_iteration,
)

__version__ = "0.1.0"

__all__ = [
    "ACTION_NAMES",
    "Demonstrations",
    "FunctionPolicy",
    "GridWorld",
    "PlanningResult",
    "Policy",
    "TabularMDP",
    "TabularPolicy",
    "Trajectory",
    "UniformPolicy",
    "as_policy",
    "as_policy_matrix",
    "behavioral_clone_tabular",
    "bellman_residual",
    "dagger",
    "empirical_feature_expectations",
    "feature_expectations",
    "max_margin_irl",
    "maxent_irl",
    "mix_with_uniform",
    "optimal_expert",
    "policy_evaluation",
    "policy_iteration",
    "policy_return",
    "reach_probabilities",
    "rollout",
    "rollout_bc_policy",
    "smile",
    "soft_value_iteration",
    "state_distance",
    "state_distributions",
    "value_iteration",
]
