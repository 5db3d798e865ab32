"""Experts whose demonstrations the learners imitate (each chapter adds the ones it needs)."""

from .tabular import optimal_expert

__all__ = ["optimal_expert"]
