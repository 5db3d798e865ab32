"""Imitation learners, one module per chapter's algorithm (neural ones import torch when loaded)."""

from .behavioral_cloning import TabularLearner, behavioral_clone_tabular, rollout_bc_policy
from .dagger import DaggerRound, aggregate, dagger
from .smile import SmileMixture, expert_probability, smile, smile_weights

__all__ = ["DaggerRound", "SmileMixture", "TabularLearner", "aggregate", "behavioral_clone_tabular", "dagger", "expert_probability",
           "rollout_bc_policy", "smile", "smile_weights"]
