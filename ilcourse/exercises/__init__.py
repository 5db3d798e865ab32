"""Autograded exercises (see :mod:`ilcourse.exercises.core`)."""

from .core import MIME, Case, Exercise, Report, check, registry

__all__ = ["MIME", "Case", "Exercise", "Report", "check", "registry"]
