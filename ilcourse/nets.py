"""The network pieces the neural learners share (chapters 1, 6 and 8; imports torch).

* :func:`mlp`, a multilayer perceptron with tanh hidden layers;
* :class:`NeuralPolicy`, a network as a :class:`~ilcourse.policies.Policy` (neural behavioral
  cloning's, GAIL's and PPO's policies);
* :class:`Standardizer`, the fixed input standardisation :math:`(x - m) / s` with the mean
  :math:`m` and spread :math:`s` of a training set, stored as buffers so that it is saved and
  moved with the network it feeds.

Also :func:`torch_threads`, the number of CPU threads a block runs with, and
:func:`check_finite_parameters`, the neural learners' last guard against a diverged model.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from ._validation import as_finite_array, check_int, check_real
from .policies import Policy, needs_rng


@contextmanager
def torch_threads(n: int) -> Iterator[None]:
    """Run the block (or the decorated function) with ``n`` torch threads, then restore the setting.

    One thread is fastest for the course's small networks.
    """
    previous = torch.get_num_threads()
    torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(previous)


def check_finite_parameters(params: Iterable[torch.Tensor], who: str, step: int) -> None:
    """Stop with a :class:`FloatingPointError` naming ``who`` and the ``step`` when a trained
    parameter is NaN or infinite (a divergence in a step whose loss was not looked at)."""
    if not all(bool(torch.isfinite(p).all()) for p in params):
        raise FloatingPointError(
            f"{who}: the model's parameters became NaN or infinite by step {step}; the model "
            "diverged (check the data for extreme values, or lower the learning rate)"
        )


def mlp(n_in: int, n_out: int, hidden: tuple[int, ...] = (64, 64)) -> nn.Sequential:
    """A multilayer perceptron with tanh hidden layers.

    Raises
    ------
    TypeError, ValueError
        If ``n_in`` or ``n_out`` is not a positive integer, or ``hidden`` is not a sequence
        of positive integers (an empty one gives a linear map).
    """
    check_int(n_in, "n_in")
    check_int(n_out, "n_out")
    if not isinstance(hidden, Sequence) or isinstance(hidden, str):
        raise TypeError(f"hidden must be a tuple of layer widths, got {hidden!r}")
    for i, width in enumerate(hidden):
        check_int(width, f"hidden[{i}]")
    layers: list[nn.Module] = []
    for width in hidden:
        layers += [nn.Linear(n_in, width), nn.Tanh()]
        n_in = width
    layers.append(nn.Linear(n_in, n_out))
    return nn.Sequential(*layers)


class Standardizer(nn.Module):
    """:math:`x \\mapsto (x - m) / s` over the last axis, with fixed statistics.

    Parameters
    ----------
    mean, std : array-like, shape (d,)
        The statistics; :meth:`fit` computes them from data, with ``eps`` added to the
        spread so that a constant input does not divide by zero.

    Raises
    ------
    ValueError
        If ``mean`` and ``std`` are not vectors of one shape, are not finite (as float32), or
        ``std`` is not positive.
    """

    def __init__(self, mean, std) -> None:
        super().__init__()
        mean, std = np.asarray(mean, dtype=np.float32), np.asarray(std, dtype=np.float32)
        if mean.shape != std.shape or mean.ndim != 1:
            raise ValueError(
                f"mean and std must be vectors of one shape, got {mean.shape} and {std.shape}"
            )
        as_finite_array(mean, "mean")
        as_finite_array(std, "std")
        if np.any(std <= 0):
            raise ValueError(f"std must be positive, found {float(std.min()):g}")
        self.register_buffer("mean", torch.as_tensor(mean))
        self.register_buffer("std", torch.as_tensor(std))

    @classmethod
    def fit(cls, x, eps: float = 1e-6) -> Standardizer:
        """The standardisation of the rows of ``x`` (n, d): their mean and standard deviation +
        ``eps``; a NaN or infinite ``x``, or a negative ``eps``, is a :class:`ValueError`."""
        x = np.asarray(x, dtype=np.float32)
        if x.ndim != 2 or len(x) == 0:
            raise ValueError(f"x must be a non-empty (n, d) array, got shape {x.shape}")
        as_finite_array(x, "x")
        check_real(eps, "eps", low=0.0)
        return cls(x.mean(axis=0), x.std(axis=0) + eps)

    @classmethod
    def identity(cls, dim: int) -> Standardizer:
        """No standardisation (mean 0, spread 1) of ``dim`` (a positive integer) inputs."""
        check_int(dim, "dim")
        return cls(np.zeros(dim), np.ones(dim))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return (x - self.mean) / self.std


@dataclass
class NeuralPolicy(Policy):
    """A trained network policy.

    Attributes
    ----------
    net : torch.nn.Module
        Maps raw observations to logits (discrete) or action means (continuous); its first
        layer is the :class:`~ilcourse.nets.Standardizer` of the training observations.
    discrete : bool
        Whether actions are class indices.
    log_std : ndarray or None
        Learned per-dimension log standard deviation (``loss="gaussian"``).
    greedy : bool
        Act with the most likely action (discrete) or the mean (continuous); otherwise sample.

    Raises
    ------
    TypeError, ValueError
        If ``net`` is not a torch module, ``discrete`` or ``greedy`` not a bool, or
        ``log_std`` not a finite vector; the methods raise a :class:`ValueError` for
        observations that are not finite or (with a :class:`Standardizer` first) not of the
        training observations' width.
    """

    net: nn.Module
    discrete: bool
    log_std: np.ndarray | None = None
    greedy: bool = True

    def __post_init__(self) -> None:
        if not isinstance(self.net, nn.Module):
            raise TypeError(f"net must be a torch.nn.Module, got {type(self.net).__name__}")
        for name in ("discrete", "greedy"):
            if not isinstance(getattr(self, name), bool | np.bool_):
                raise TypeError(f"{name} must be a bool, got {getattr(self, name)!r}")
        if self.log_std is not None:
            as_finite_array(self.log_std, "log_std", ndim=1)
        first = next(iter(self.net.children()), self.net)
        self._obs_dim = len(first.mean) if isinstance(first, Standardizer) else None

    def _forward(self, obs) -> torch.Tensor:
        x = np.asarray(obs, dtype=np.float32)
        as_finite_array(x, "obs")
        if self._obs_dim is not None and x.shape[-1:] != (self._obs_dim,):
            raise ValueError(
                f"obs must have {self._obs_dim} features (the training observations'), "
                f"got shape {x.shape}"
            )
        with torch.no_grad():
            return self.net(torch.as_tensor(x))

    def probs(self, obs) -> np.ndarray:
        """:math:`\\pi_\\theta(\\cdot \\mid s)` for a batch of observations, shape (n, A) (discrete
        only)."""
        if not self.discrete:
            raise ValueError("probs is defined for discrete actions only")
        return torch.softmax(self._forward(np.atleast_2d(obs)), dim=-1).numpy()

    def predict(self, obs) -> np.ndarray:
        """Greedy actions (most likely class, or the mean) for a batch of observations."""
        out = self._forward(np.atleast_2d(obs))
        return out.argmax(dim=-1).numpy() if self.discrete else out.numpy()

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """Actions for a batch of observations (greedy; sampled when ``greedy`` is False)."""
        if self.greedy or (not self.discrete and self.log_std is None):
            return self.predict(obs)
        rng = needs_rng(rng, "this network policy")
        if self.discrete:
            p = self.probs(obs)
            u = rng.random(len(p))[:, None]
            return np.minimum((np.cumsum(p, axis=1) <= u).sum(axis=1), p.shape[1] - 1)
        out = self.predict(obs)
        return (out + np.exp(self.log_std) * rng.standard_normal(out.shape)).astype(np.float32)

    def act(self, obs, rng: np.random.Generator | None = None):
        """One action for one observation: greedy, or sampled from the network's distribution."""
        out = self._forward(np.asarray(obs, dtype=np.float32)[None])[0].numpy()
        if self.discrete:
            if self.greedy:
                return int(out.argmax())
            p = np.exp(out - out.max())
            return int(needs_rng(rng, "this network policy").choice(len(p), p=p / p.sum()))
        if self.greedy or self.log_std is None:
            return out.astype(np.float32)
        noise = needs_rng(rng, "this network policy").standard_normal(out.shape)
        return (out + np.exp(self.log_std) * noise).astype(np.float32)
