"""A distance between two state distributions in fixed units (chapter 6's measure of imitation
beyond return)."""

from __future__ import annotations

import numpy as np

from .._validation import as_finite_array, check_nonempty


def state_distances(states, reference, scale) -> np.ndarray:
    """The 1-D Wasserstein distance between two samples in each state dimension, divided by that
    dimension's unit: shape (d,).

    Parameters
    ----------
    states, reference : array-like, shape (m, d) and (n, d)
        The two samples of states.
    scale : array-like, shape (d,)
        Positive unit of each dimension.
    """
    from scipy.stats import (
        wasserstein_distance,
    )  # scipy.stats takes a while to import; only this function needs it

    states, reference, scale = (
        check_nonempty(as_finite_array(states, "states"), "states", "state"),
        check_nonempty(as_finite_array(reference, "reference"), "reference", "state"),
        as_finite_array(scale, "scale"),
    )
    if states.ndim != 2 or reference.ndim != 2 or states.shape[1] != reference.shape[1]:
        raise ValueError(
            "states and reference must be (m, d) and (n, d) with the same d, "
            f"got {states.shape} and {reference.shape}"
        )
    if scale.shape != (states.shape[1],) or not np.all(scale > 0):
        raise ValueError(f"scale must be {states.shape[1]} positive numbers, got {scale!r}")
    return np.array(
        [
            wasserstein_distance(states[:, j], reference[:, j]) / scale[j]
            for j in range(states.shape[1])
        ]
    )


def state_distance(states, reference, scale) -> float:
    """Mean over state dimensions of :func:`state_distances`: one number per pair of samples.

    .. math:: d(P, Q) = \\frac{1}{d} \\sum_{j=1}^{d} \\frac{W_1(P_j, Q_j)}{\\sigma_j}

    where :math:`P_j, Q_j` are the marginals of dimension :math:`j` and :math:`\\sigma_j` a
    scale fixed once (e.g. the spread of a random policy's states), so that distances
    measured at different times or for different learners share one unit. Zero for equal
    samples; one "random policy's spread" per dimension on average for a learner that far off.
    """
    return float(np.mean(state_distances(states, reference, scale)))
