"""Imitation learners, one module per chapter's algorithm (neural ones import torch when loaded; IRL imports cvxpy when run)."""

from .behavioral_cloning import TabularLearner, behavioral_clone_tabular, rollout_bc_policy
from .dagger import DaggerRound, aggregate, dagger
from .max_margin_irl import MaxMarginResult, max_margin_irl, mixture_weights, tabular_solver
from .maxent_irl import MaxEntResult, maxent_irl, maxent_log_likelihood
from .smile import SmileMixture, expert_probability, smile, smile_weights

__all__ = ["DaggerRound", "MaxEntResult", "MaxMarginResult", "SmileMixture", "TabularLearner", "aggregate", "behavioral_clone_tabular",
           "dagger", "expert_probability", "max_margin_irl", "maxent_irl", "maxent_log_likelihood", "mixture_weights", "rollout_bc_policy",
           "smile", "smile_weights", "tabular_solver"]
