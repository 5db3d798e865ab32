"""Neural behavioral cloning in PyTorch (chapter 1).

The same maximum-likelihood objective as the tabular clone, with a network
:math:`\\pi_\\theta(a \\mid s)` that can generalise between states:

* discrete actions: a softmax over logits :math:`f_\\theta(s)`, trained by minibatch
  cross-entropy :math:`-\\frac1m \\sum_i \\log \\pi_\\theta(a^{(i)} \\mid s^{(i)})`;
* continuous actions: a Gaussian :math:`\\mathcal N(\\mu_\\theta(s), \\mathrm{diag}\\,\\sigma^2)`
  trained by its negative log-likelihood (``loss="gaussian"``), or just its mean by
  squared error (``loss="mse"``, the Gaussian likelihood with a fixed variance).

Observations are standardised with the training set's mean and spread. The returned
:class:`NeuralPolicy` has the same ``act(obs, rng)`` interface as the tabular policies, so
the same rollouts and evaluations run it.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

LOSSES = ("cross_entropy", "mse", "gaussian")


def mlp(n_in: int, n_out: int, hidden: tuple[int, ...] = (64, 64)) -> nn.Sequential:
    """A multilayer perceptron with tanh hidden layers."""
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(n_in, width), nn.Tanh()]
        n_in = width
    layers.append(nn.Linear(n_in, n_out))
    return nn.Sequential(*layers)


@dataclass
class NeuralPolicy:
    """A trained network policy.

    Attributes
    ----------
    net : torch.nn.Module
        Maps standardised observations to logits (discrete) or action means (continuous).
    obs_mean, obs_std : ndarray
        Standardisation of the inputs.
    discrete : bool
        Whether actions are class indices.
    log_std : ndarray or None
        Learned per-dimension log standard deviation (``loss="gaussian"``).
    greedy : bool
        Act with the most likely action (discrete) or the mean (continuous); otherwise sample.
    history : dict
        Per-epoch ``loss`` and, if a validation split was used, ``val_accuracy`` or ``val_loss``.
    """

    net: nn.Module
    obs_mean: np.ndarray
    obs_std: np.ndarray
    discrete: bool
    log_std: np.ndarray | None = None
    greedy: bool = True
    history: dict = field(default_factory=dict)

    def _forward(self, obs) -> torch.Tensor:
        x = (np.asarray(obs, dtype=np.float32) - self.obs_mean) / self.obs_std
        with torch.no_grad():
            return self.net(torch.as_tensor(x, dtype=torch.float32))

    def probs(self, obs) -> np.ndarray:
        """:math:`\\pi_\\theta(\\cdot \\mid s)` for a batch of observations, shape (n, A) (discrete only)."""
        if not self.discrete:
            raise ValueError("probs is defined for discrete actions only")
        return torch.softmax(self._forward(np.atleast_2d(obs)), dim=-1).numpy()

    def predict(self, obs) -> np.ndarray:
        """Greedy actions (most likely class, or the mean) for a batch of observations."""
        out = self._forward(np.atleast_2d(obs))
        return out.argmax(dim=-1).numpy() if self.discrete else out.numpy()

    def act_batch(self, obs, rng: np.random.Generator) -> np.ndarray:
        """Actions for a batch of observations (greedy; sampled when ``greedy`` is False)."""
        if self.greedy:
            return self.predict(obs)
        if self.discrete:
            p = self.probs(obs)
            return np.minimum((np.cumsum(p, axis=1) <= rng.random(len(p))[:, None]).sum(axis=1), p.shape[1] - 1)
        out = self.predict(obs)
        return (out + np.exp(self.log_std) * rng.standard_normal(out.shape)).astype(np.float32)

    def act(self, obs, rng: np.random.Generator):
        """One action for one observation: greedy, or sampled from the network's distribution."""
        out = self._forward(np.asarray(obs, dtype=np.float32)[None])[0].numpy()
        if self.discrete:
            if self.greedy:
                return int(out.argmax())
            p = np.exp(out - out.max())
            return int(rng.choice(len(p), p=p / p.sum()))
        if self.greedy or self.log_std is None:
            return out.astype(np.float32)
        return (out + np.exp(self.log_std) * rng.standard_normal(out.shape)).astype(np.float32)


def fit_neural_bc(
    states,
    actions,
    n_actions: int | None = None,
    loss: str = "cross_entropy",
    hidden: tuple[int, ...] = (64, 64),
    epochs: int = 200,
    batch_size: int = 64,
    lr: float = 3e-3,
    weight_decay: float = 0.0,
    val_fraction: float = 0.0,
    seed: int = 0,
) -> NeuralPolicy:
    """Train a network policy on expert pairs by minibatch maximum likelihood (Adam).

    Parameters
    ----------
    states : array-like, shape (m, d)
        Expert observations :math:`s^{(i)}`.
    actions : array-like, shape (m,) of int, or (m, k) of float
        Expert actions :math:`a^{(i)}`.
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
    seed : int
        Seeds the initialisation, the split and the minibatch order.

    Returns
    -------
    NeuralPolicy
        With ``history["loss"]`` (mean training loss per epoch) and validation curves.
    """
    if loss not in LOSSES:
        raise ValueError(f"loss must be one of {LOSSES}, got {loss!r}")
    X = np.asarray(states, dtype=np.float32)
    if X.ndim != 2 or len(X) == 0:
        raise ValueError(f"states must be a non-empty (m, d) array, got shape {X.shape}")
    discrete = loss == "cross_entropy"
    Y = _targets(actions, len(X), discrete)
    if not 0 <= val_fraction < 1:
        raise ValueError(f"val_fraction must lie in [0, 1), got {val_fraction}")
    torch.manual_seed(seed)
    gen = torch.Generator().manual_seed(seed)
    order = torch.randperm(len(X), generator=gen).numpy()
    n_val = int(round(val_fraction * len(X)))
    val, train = order[:n_val], order[n_val:]
    mean, std = X[train].mean(axis=0), X[train].std(axis=0) + 1e-6
    n_out = (int(n_actions) if n_actions is not None else int(Y.max()) + 1) if discrete else Y.shape[1]
    if discrete and Y.max() >= n_out:
        raise ValueError(f"actions must lie in [0, {n_out}), found {int(Y.max())}")
    net = mlp(X.shape[1], n_out, hidden)
    log_std = nn.Parameter(torch.zeros(n_out)) if loss == "gaussian" else None
    params = list(net.parameters()) + ([log_std] if log_std is not None else [])
    opt = torch.optim.Adam(params, lr=lr, weight_decay=weight_decay)
    Xt = torch.as_tensor((X - mean) / std)
    Yt = torch.as_tensor(Y)
    history: dict[str, list[float]] = {"loss": []}
    for _ in range(epochs):
        perm = torch.as_tensor(train)[torch.randperm(len(train), generator=gen)]
        total = 0.0
        for batch in perm.split(batch_size):
            value = _loss(net(Xt[batch]), Yt[batch], loss, log_std)
            opt.zero_grad()
            value.backward()
            opt.step()
            total += value.item() * len(batch)
        history["loss"].append(total / len(train))
        if n_val:
            _record_validation(history, net, Xt[val], Yt[val], loss, log_std)
    net.eval()
    return NeuralPolicy(net, mean, std, discrete, None if log_std is None else log_std.detach().numpy(), history=history)


def _targets(actions, m: int, discrete: bool) -> np.ndarray:
    Y = np.asarray(actions)
    if len(Y) != m:
        raise ValueError(f"states and actions must have the same length, got {m} and {len(Y)}")
    if discrete:
        if Y.ndim != 1 or (Y.size and (Y.min() < 0 or not np.all(Y == np.round(Y)))):
            raise ValueError("discrete actions must be a 1-D array of non-negative integers")
        return Y.astype(np.int64)
    Y = Y.astype(np.float32)
    return Y[:, None] if Y.ndim == 1 else Y


def _loss(out: torch.Tensor, y: torch.Tensor, loss: str, log_std) -> torch.Tensor:
    if loss == "cross_entropy":
        return nn.functional.cross_entropy(out, y)
    if loss == "mse":
        return nn.functional.mse_loss(out, y)
    return nn.functional.gaussian_nll_loss(out, y, torch.exp(2 * log_std).expand_as(out), full=True)


def _record_validation(history: dict, net: nn.Module, X: torch.Tensor, Y: torch.Tensor, loss: str, log_std) -> None:
    with torch.no_grad():
        out = net(X)
        if loss == "cross_entropy":
            history.setdefault("val_accuracy", []).append(float((out.argmax(dim=-1) == Y).float().mean()))
        else:
            history.setdefault("val_loss", []).append(float(_loss(out, Y, loss, log_std)))


class NeuralLearner:
    """Neural behavioral cloning as a reusable *learner* for DAgger and SMILe: ``fit(states, actions)`` trains a fresh network."""

    def __init__(self, **fit_kwargs) -> None:
        self.fit_kwargs = fit_kwargs

    def fit(self, states, actions) -> NeuralPolicy:
        return fit_neural_bc(states, actions, **self.fit_kwargs)
