"""Learning a reward from preferences (chapter 9): the reward model of RLHF, on whole trajectories.

A labeller is shown two trajectories :math:`\\tau^1, \\tau^2` and prefers the first with the
Bradley–Terry probability (Bradley & Terry 1952), as Christiano et al. (2017) apply it to
trajectories

.. math::
    P(\\tau^1 \\succ \\tau^2) = \\sigma\\big(R(\\tau^1) - R(\\tau^2)\\big), \\qquad
    R(\\tau) = \\sum_t \\gamma^t r(s_t), \\qquad \\sigma(x) = \\frac{1}{1 + e^{-x}}.

With a reward linear in state features, :math:`r_\\theta(s) = \\theta^\\top \\varphi(s)`, the
return is linear too, :math:`R_\\theta(\\tau) = \\theta^\\top \\Phi(\\tau)` with the discounted
feature sum :math:`\\Phi(\\tau) = \\sum_t \\gamma^t \\varphi(s_t)`
(:func:`ilcourse.data.features.trajectory_features`), and fitting :math:`\\theta` by
binary cross-entropy on labelled pairs is logistic regression on the differences
:math:`\\Delta_i = \\Phi(\\tau^1_i) - \\Phi(\\tau^2_i)`:

.. math::
    \\mathcal L(\\theta) = -\\frac1n \\sum_i \\Big[y_i \\log\\sigma(\\theta^\\top\\Delta_i)
        + (1 - y_i) \\log\\sigma(-\\theta^\\top\\Delta_i)\\Big]
        + \\frac\\lambda2 \\|\\theta\\|^2, \\qquad
    \\nabla\\mathcal L = \\frac1n \\sum_i \\big(\\sigma(\\theta^\\top\\Delta_i) - y_i\\big)\\Delta_i
        + \\lambda\\theta,

with :math:`y_i = 1` when the labeller preferred :math:`\\tau^1_i`. The loss is convex and
scipy's L-BFGS minimises it. Preferences fix the reward only up to what they can see:
adding a constant to :math:`r` changes no comparison of equally long trajectories, and the
scale is set by the labeller's noise.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import minimize
from scipy.special import expit, log_expit

from .._validation import as_finite_array, check_nonempty, check_real


def preference_probability(R1, R2, rationality: float = 1.0) -> np.ndarray:
    """Bradley–Terry :math:`P(\\tau^1 \\succ \\tau^2) = \\sigma(\\beta (R_1 - R_2))`.

    ``rationality`` is the labeller's :math:`\\beta` (0: she picks at random; the larger, the
    fewer her mistakes), a finite number at least 0.

    Raises
    ------
    ValueError
        If ``R1`` or ``R2`` is not finite, their shapes do not broadcast, or ``rationality``
        is negative or not finite.
    TypeError
        If ``rationality`` is not a number.
    """
    check_real(rationality, "rationality", low=0.0)
    R1, R2 = as_finite_array(R1, "R1"), as_finite_array(R2, "R2")
    try:
        np.broadcast_shapes(R1.shape, R2.shape)
    except ValueError:
        raise ValueError(
            f"R1 and R2 must have shapes that broadcast, got {R1.shape} and {R2.shape}"
        ) from None
    return expit(rationality * (R1 - R2))


def label_pairs(R1, R2, rng: np.random.Generator, rationality: float = 1.0) -> np.ndarray:
    """Noisy labels: 1 where the labeller prefers the first trajectory.

    Drawn with :func:`preference_probability` at the labeller's ``rationality``.

    Raises
    ------
    TypeError
        If ``rng`` is not a :class:`numpy.random.Generator`.
    ValueError
        As :func:`preference_probability`.
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    p = preference_probability(R1, R2, rationality)
    return (rng.random(p.shape) < p).astype(float)


def bradley_terry_loss(theta, delta, labels, l2: float = 0.0) -> tuple[float, np.ndarray]:
    """The penalised cross-entropy :math:`\\mathcal L(\\theta)` of chapter 9 and its gradient.

    ``delta`` (n, k) holds the feature differences :math:`\\Delta_i`, ``labels`` (n,) the
    :math:`y_i`, ``l2`` the penalty :math:`\\lambda`.

    ``log_expit`` keeps it finite for any margin (a naive ``np.log(expit(x))`` returns
    ``-inf`` once :math:`x < -745`).

    Raises
    ------
    ValueError
        If an array is not finite or has the wrong shape, ``labels`` is empty, of another
        length than ``delta`` or outside [0, 1] (soft labels are allowed), or ``l2`` is
        negative or not finite.
    """
    theta = as_finite_array(theta, "theta", ndim=1)
    delta = as_finite_array(delta, "delta", ndim=2)
    y = check_nonempty(as_finite_array(labels, "labels", ndim=1), "labels", "labelled pair")
    check_real(l2, "l2", low=0.0)
    if delta.shape != (len(y), len(theta)):
        raise ValueError(
            f"delta must have shape (n, k) = ({len(y)}, {len(theta)}) for {len(y)} labels "
            f"and the {len(theta)} weights of theta, got {delta.shape}"
        )
    if np.any((y < 0) | (y > 1)):
        raise ValueError("labels must lie in [0, 1] (1: the first trajectory is preferred)")
    margin = delta @ theta
    loss = -np.mean(y * log_expit(margin) + (1 - y) * log_expit(-margin)) + 0.5 * l2 * theta @ theta
    grad = delta.T @ (expit(margin) - y) / len(y) + l2 * theta
    return float(loss), grad


def fit_reward_model(features1, features2, labels, l2: float = 0.03) -> np.ndarray:
    """The weights :math:`\\theta` minimising :func:`bradley_terry_loss`.

    ``features1`` and ``features2`` (n, k) are the discounted feature sums
    :math:`\\Phi(\\tau^1_i)` and :math:`\\Phi(\\tau^2_i)` of the labelled pairs
    (:func:`~ilcourse.data.features.trajectory_features`), ``labels`` their :math:`y_i`.

    Raises
    ------
    ValueError
        If ``features1`` and ``features2`` are not finite (n, k) arrays of one shape,
        ``labels`` not n finite values in [0, 1], or ``l2`` negative or not finite.
    RuntimeError
        If the optimiser does not converge.
    """
    features1 = as_finite_array(features1, "features1", ndim=2)
    features2 = as_finite_array(features2, "features2", ndim=2)
    if features1.shape != features2.shape:
        raise ValueError(
            "features1 and features2 must have the same shape, "
            f"got {features1.shape} and {features2.shape}"
        )
    delta = features1 - features2
    res = minimize(
        bradley_terry_loss,
        np.zeros(delta.shape[1]),
        args=(delta, labels, l2),
        jac=True,
        method="L-BFGS-B",
    )
    if not res.success:
        raise RuntimeError(f"the reward model did not converge: {res.message}")
    return res.x
