"""Grids over continuous observations, so that tabular learners can run on them.

Chapter 1 clones the mountain-car expert and the road driver into tables; a
:class:`Discretizer` maps an observation to the index of its grid cell, row-major over
the dimensions (the last dimension varies fastest).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from .._validation import as_finite_array, check_int


class Discretizer:
    """Uniform bins per observation dimension.

    Parameters
    ----------
    low, high : sequence of float
        Range of each dimension; values outside are put in the first or last bin.
    bins : sequence of int
        Number of bins of each dimension.

    Examples
    --------
    >>> d = Discretizer(low=[0, -1], high=[2, 1], bins=[2, 4])
    >>> d.n_states, d([1.5, 0.9])
    (8, 7)
    """

    def __init__(self, low: Sequence[float], high: Sequence[float], bins: Sequence[int]) -> None:
        self.low = as_finite_array(low, "low", ndim=1)
        self.high = as_finite_array(high, "high", ndim=1)
        self.bins = np.array([check_int(b, "bins") for b in np.atleast_1d(bins)], dtype=int)
        if not (self.low.shape == self.high.shape == self.bins.shape) or self.low.ndim != 1:
            raise ValueError(
                "low, high and bins must be 1-D of equal length, got "
                f"{self.low.shape}, {self.high.shape}, {self.bins.shape}"
            )
        if np.any(self.high <= self.low):
            raise ValueError(f"every dimension needs high > low, got low={low!r}, high={high!r}")
        self.width = (self.high - self.low) / self.bins

    @property
    def n_states(self) -> int:
        """Number of cells, the product of the bins."""
        return int(np.prod(self.bins))

    def cells(self, obs) -> np.ndarray:
        """Per-dimension bin indices of one observation (shape (d,)) or a batch (shape (n, d))."""
        obs = as_finite_array(obs, "obs")
        if obs.ndim == 0 or obs.shape[-1] != len(self.bins):
            raise ValueError(
                f"obs must have {len(self.bins)} components on its last axis, got shape {obs.shape}"
            )
        idx = np.floor((obs - self.low) / self.width).astype(int)
        return np.clip(idx, 0, self.bins - 1)

    def __call__(self, obs) -> int | np.ndarray:
        """Cell index of one observation, or an array of indices for a batch."""
        index = np.ravel_multi_index(np.moveaxis(self.cells(obs), -1, 0), self.bins)
        return int(index) if np.ndim(index) == 0 else index

    def centres(self) -> np.ndarray:
        """Centre of every cell, shape (n_states, d), in index order."""
        grids = [
            self.low[i] + (np.arange(b) + 0.5) * self.width[i] for i, b in enumerate(self.bins)
        ]
        mesh = np.meshgrid(*grids, indexing="ij")
        return np.stack([m.ravel() for m in mesh], axis=1)


def track_discretizer(spec, n_bins: int = 24) -> Discretizer:
    """Cells (t, x) of the winding road: one per time step and ``n_bins`` lateral bins."""
    n_bins = check_int(n_bins, "n_bins")
    return Discretizer(
        low=[0, -spec.x_max], high=[spec.horizon, spec.x_max], bins=[spec.horizon, n_bins]
    )


def mountain_car_discretizer(n_bins: int = 20) -> Discretizer:
    """An ``n_bins x n_bins`` grid over MountainCar's (position, velocity) box."""
    n_bins = check_int(n_bins, "n_bins")
    return Discretizer(low=[-1.2, -0.07], high=[0.6, 0.07], bins=[n_bins, n_bins])
