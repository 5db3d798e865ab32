"""Imitation learners, one module per chapter's algorithm (neural ones import torch when loaded)."""

from .behavioral_cloning import behavioral_clone_tabular, rollout_bc_policy

__all__ = ["behavioral_clone_tabular", "rollout_bc_policy"]
