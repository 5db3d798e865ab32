"""Autograded exercises (see :mod:`ilcourse.exercises.core`)."""

from .core import PRACTICE_SEED, Case, Exercise, Outcome, Report, check, registry, score

__all__ = ["PRACTICE_SEED", "Case", "Exercise", "Outcome", "Report", "check", "registry", "score"]
