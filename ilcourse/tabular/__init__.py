"""The tabular core: finite MDPs, exact planning and state distributions (numpy/scipy only)."""

from .mdp import TabularMDP
from .occupancy import reach_probabilities, state_distributions
from .planning import PlanningResult, bellman_residual, policy_evaluation, policy_return, value_iteration

__all__ = [
    "PlanningResult",
    "TabularMDP",
    "bellman_residual",
    "policy_evaluation",
    "policy_return",
    "reach_probabilities",
    "state_distributions",
    "value_iteration",
]
