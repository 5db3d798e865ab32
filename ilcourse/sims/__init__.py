"""Simulations of the course (see :mod:`ilcourse.sims.core` for how they are built)."""

from .core import Control, LiveApp, Simulation

__all__ = ["Control", "LiveApp", "Simulation"]
