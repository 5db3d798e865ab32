"""Environments of the course. Their Gymnasium classes import gymnasium only when first used."""

from .gridworld import ACTION_NAMES, GridWorld

__all__ = ["ACTION_NAMES", "GridWorld"]
