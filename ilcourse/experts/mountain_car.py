"""An expert for Gymnasium's ``MountainCar-v0`` (chapter 1's textbook example).

The car is too weak to drive up the hill directly; it must rock back and forth to build
up energy. The expert pushes in the direction it is already moving (action 2, right,
when the velocity is non-negative; action 0, left, otherwise), which adds energy on every
step. It reaches the flag from every standard start (position in [-0.6, -0.4], velocity
0) in about 110–125 steps, well within the 200-step limit (checked by the tests).
"""

from __future__ import annotations

import numpy as np


def mountain_car_expert(obs) -> int:
    """Energy-pumping controller: push right if the velocity is >= 0, else push left."""
    return 2 if float(np.asarray(obs)[1]) >= 0 else 0
