"""Neural behavioral cloning in PyTorch (chapter 1).

The same maximum-likelihood objective as the tabular clone, with a network
:math:`\\pi_\\theta(a \\mid s)` that can generalise between states:

* discrete actions: a softmax over logits :math:`f_\\theta(s)`, trained by minibatch
  cross-entropy :math:`-\\frac1m \\sum_i \\log \\pi_\\theta(a^{(i)} \\mid s^{(i)})`;
* continuous actions: a Gaussian :math:`\\mathcal N(\\mu_\\theta(s), \\mathrm{diag}\\,\\sigma^2)`
  trained by its negative log-likelihood (``loss="gaussian"``), or just its mean by
  squared error (``loss="mse"``, the Gaussian likelihood with a fixed variance).

Observations are standardised with the training set's mean and spread
(:class:`~ilcourse.nets.Standardizer`, the network's first layer). The returned
:class:`~ilcourse.nets.NeuralPolicy` is a :class:`~ilcourse.policies.Policy` like the tabular
ones, so the same rollouts and evaluations run it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

from .._validation import (
    as_finite_array,
    check_choice,
    check_finite_loss,
    check_int,
    check_optional_int,
    check_real,
)
from ..data import as_demonstrations
from ..nets import NeuralPolicy, Standardizer, check_finite_parameters, mlp
from ..seeding import Seed, as_int

LOSSES = ("cross_entropy", "mse", "gaussian")


@dataclass
class NeuralBCResult:
    """Neural behavioral cloning's result: the ``policy`` and one ``history`` record per epoch.

    Each record has ``epoch``, ``loss`` (mean training loss) and, with a validation split,
    ``val_accuracy`` (discrete actions) or ``val_loss``.
    """

    policy: NeuralPolicy
    history: list = field(default_factory=list)


def fit_neural_bc(
    demos,
    *,
    n_actions: int | None = None,
    loss: str = "cross_entropy",
    hidden: tuple[int, ...] = (64, 64),
    epochs: int = 200,
    batch_size: int = 64,
    lr: float = 3e-3,
    weight_decay: float = 0.0,
    val_fraction: float = 0.0,
    seed: Seed = 0,
    greedy: bool = True,
) -> NeuralBCResult:
    """Train a network policy on expert pairs by minibatch maximum likelihood (Adam).

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        Expert observations :math:`s^{(i)}` (vectors) and actions :math:`a^{(i)}`
        (integers, or vectors of floats).
    n_actions : int, optional
        Number of discrete actions (default: the largest action + 1).
    loss : {"cross_entropy", "mse", "gaussian"}
        Cross-entropy for discrete actions; squared error or Gaussian negative
        log-likelihood for continuous ones.
    hidden : tuple of int
        Hidden layer widths.
    epochs, batch_size, lr, weight_decay
        Optimisation settings.
    val_fraction : float
        Share of pairs held out (at random) to report validation accuracy / loss per epoch.
    seed : int or numpy.random.SeedSequence
        Seeds the initialisation, the split and the minibatch order.
    greedy : bool
        How the returned policy acts (see :class:`NeuralPolicy`).

    Returns
    -------
    NeuralBCResult

    Raises
    ------
    ValueError
        If ``demos`` is empty, holds NaN or infinite values, states that are not vectors or
        (discrete) actions that are not integers in [0, ``n_actions``); if ``loss`` is
        unknown; if a count is not positive, ``lr`` not positive, ``weight_decay`` negative
        or ``val_fraction`` outside [0, 1) or leaving no pair to train on.
    TypeError
        If a count is not an integer or a rate not a real number.
    FloatingPointError
        If the training loss (or a parameter) becomes NaN or infinite: the model diverged.
    """
    data = as_demonstrations(demos)
    X = _inputs(data.states)
    _check_settings(len(X), loss, n_actions, epochs, batch_size, lr, weight_decay, val_fraction)
    discrete = loss == "cross_entropy"
    Y = _targets(data.actions, len(X), discrete)
    seed = seed if isinstance(seed, int) else as_int(seed)
    torch.manual_seed(seed)
    gen = torch.Generator().manual_seed(seed)
    order = torch.randperm(len(X), generator=gen).numpy()
    n_val = int(round(val_fraction * len(X)))
    val, train = order[:n_val], order[n_val:]
    n_out = (
        (int(n_actions) if n_actions is not None else int(Y.max()) + 1) if discrete else Y.shape[1]
    )
    if discrete and Y.max() >= n_out:
        raise ValueError(
            f"demos actions must lie in [0, {n_out}) (n_actions = {n_out}), found {int(Y.max())}"
        )
    net = nn.Sequential(Standardizer.fit(X[train]), mlp(X.shape[1], n_out, hidden))
    log_std = nn.Parameter(torch.zeros(n_out)) if loss == "gaussian" else None
    params = list(net.parameters()) + ([log_std] if log_std is not None else [])
    opt = torch.optim.Adam(params, lr=lr, weight_decay=weight_decay)
    Xt, Yt = torch.as_tensor(X), torch.as_tensor(Y)
    history, step = [], 0
    for epoch in range(epochs):
        perm = torch.as_tensor(train)[torch.randperm(len(train), generator=gen)]
        total = 0.0
        for batch in perm.split(batch_size):
            value = _loss(net(Xt[batch]), Yt[batch], loss, log_std)
            opt.zero_grad()
            value.backward()
            opt.step()
            total += check_finite_loss(value.item(), "fit_neural_bc", step) * len(batch)
            step += 1
        record = {"epoch": epoch, "loss": total / len(train)}
        if n_val:
            record.update(_validation(net, Xt[val], Yt[val], loss, log_std))
        history.append(record)
    check_finite_parameters(params, "fit_neural_bc", step)
    net.eval()
    std = None if log_std is None else log_std.detach().numpy()
    return NeuralBCResult(NeuralPolicy(net, discrete, std, greedy=greedy), history)


def _inputs(states) -> np.ndarray:
    """The states as a finite float32 (m, d) array (images and other arrays flattened)."""
    X = np.asarray(states, dtype=np.float32)
    X = X.reshape(len(X), -1) if X.ndim > 2 else X
    if X.ndim != 2 or len(X) == 0:
        raise ValueError(f"demos states must be a non-empty (m, d) array, got shape {X.shape}")
    as_finite_array(X, "demos states")
    return X


def _check_settings(m, loss, n_actions, epochs, batch_size, lr, weight_decay, val_fraction):
    """Check the settings of a run on ``m`` pairs (see :func:`fit_neural_bc`)."""
    check_choice(loss, "loss", LOSSES)
    check_optional_int(n_actions, "n_actions")
    check_int(epochs, "epochs")
    check_int(batch_size, "batch_size")
    check_real(lr, "lr", low=0.0, low_open=True)
    check_real(weight_decay, "weight_decay", low=0.0)
    check_real(val_fraction, "val_fraction", low=0.0, high=1.0, high_open=True)
    if int(round(val_fraction * m)) == m:
        raise ValueError(
            f"val_fraction = {val_fraction:g} holds out all {m} pairs: none is left to train on"
        )


def _targets(actions, m: int, discrete: bool) -> np.ndarray:
    Y = np.asarray(actions)
    if len(Y) != m:
        raise ValueError(
            f"demos: states and actions must have the same length, got {m} and {len(Y)}"
        )
    as_finite_array(Y, "demos actions")
    if discrete:
        if Y.ndim != 1 or (Y.size and (Y.min() < 0 or not np.all(Y == np.round(Y)))):
            raise ValueError(
                "demos actions must be a 1-D array of non-negative integers "
                "(discrete actions, loss='cross_entropy')"
            )
        return Y.astype(np.int64)
    Y = Y.astype(np.float32)
    return Y[:, None] if Y.ndim == 1 else Y.reshape(len(Y), -1)


def _loss(out: torch.Tensor, y: torch.Tensor, loss: str, log_std) -> torch.Tensor:
    if loss == "cross_entropy":
        return nn.functional.cross_entropy(out, y)
    if loss == "mse":
        return nn.functional.mse_loss(out, y)
    variance = torch.exp(2 * log_std).expand_as(out)
    return nn.functional.gaussian_nll_loss(out, y, variance, full=True)


def _validation(net: nn.Module, X: torch.Tensor, Y: torch.Tensor, loss: str, log_std) -> dict:
    with torch.no_grad():
        out = net(X)
        if loss == "cross_entropy":
            return {"val_accuracy": float((out.argmax(dim=-1) == Y).float().mean())}
        return {"val_loss": float(_loss(out, Y, loss, log_std))}
