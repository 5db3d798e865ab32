"""Trajectories, demonstration datasets, rollouts and feature expectations."""

from .distance import state_distance, state_distances
from .features import empirical_feature_expectations
from .rollout import rollout, rollout_steps
from .trajectory import Demonstrations, Trajectory

__all__ = ["Demonstrations", "Trajectory", "empirical_feature_expectations", "rollout", "rollout_steps", "state_distance", "state_distances"]
