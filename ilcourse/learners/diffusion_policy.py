"""Diffusion Policy (chapter 8; Chi et al. 2023): a denoising diffusion model over action chunks.

Forward (noising) process, with the squared-cosine schedule of Nichol & Dhariwal (2021):

.. math::
    q(x_k \\mid x_0) = \\mathcal N\\big(\\sqrt{\\bar\\alpha_k}\\, x_0,\\;
    (1 - \\bar\\alpha_k) I\\big), \\qquad
    \\bar\\alpha_k = \\frac{f(k)}{f(0)}, \\quad
    f(k) = \\cos^2\\Big(\\frac{k/K + s}{1 + s}\\frac{\\pi}{2}\\Big),

with :math:`\\beta_k = 1 - \\bar\\alpha_k / \\bar\\alpha_{k-1}` and :math:`x_0` an action chunk
of shape (H, A) (prediction horizon :math:`H = 16`). A network
:math:`\\epsilon_\\theta(x_k, k, o)` conditioned on the last :math:`T_o = 2` observations
learns to predict the noise, by minimising
:math:`\\|\\epsilon - \\epsilon_\\theta(\\sqrt{\\bar\\alpha_k}x_0 +
\\sqrt{1-\\bar\\alpha_k}\\,\\epsilon, k, o)\\|^2` over :math:`K = 100` noise levels. Sampling
starts from :math:`x_K \\sim \\mathcal N(0, I)` and denoises, either with every DDPM step
(:func:`ddpm_step`) or with a few deterministic DDIM steps (:func:`ddim_step`, Song et al.
2021). The policy (:class:`~ilcourse.learners.action_chunks.ChunkPolicy`) executes the first
8 actions of each sampled chunk and then samples again (receding horizon).

Shapes: observations (B, T_o, D_obs) → chunk (B, H, D_action).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

import numpy as np
import torch
from torch import nn

from .._validation import as_finite_array, check_finite_loss, check_int, check_real
from ..nets import Standardizer, check_finite_parameters, torch_threads
from ..policies import needs_rng
from ..seeding import Seed, as_int, generator, spawn
from .action_chunks import ChunkPolicy, ChunkResult, chunk_dataset


def cosine_schedule(
    K: int = 100, s: float = 0.008, max_beta: float = 0.999
) -> tuple[np.ndarray, np.ndarray]:
    """The squared-cosine noise schedule: ``betas`` (K,) and ``alpha_bar`` (K,), levels k = 1..K.

    ``alpha_bar[k - 1]`` is :math:`\\bar\\alpha_k`: close to 1 at k = 1 (almost no noise) and
    close to 0 at k = K (almost pure noise).
    """
    check_int(K, "K")
    f = np.cos((np.arange(K + 1) / K + s) / (1 + s) * np.pi / 2) ** 2
    betas = np.minimum(1 - f[1:] / f[:-1], max_beta)
    return betas, np.cumprod(1 - betas)


def q_sample(x0, k, noise, alpha_bar):
    """:math:`x_k = \\sqrt{\\bar\\alpha_k}\\, x_0 + \\sqrt{1 - \\bar\\alpha_k}\\, \\epsilon` for
    levels ``k`` (1-based, one per sample)."""
    ab = _per_sample(alpha_bar, k, x0)
    return (
        ab.sqrt() * x0 + (1 - ab).sqrt() * noise
        if isinstance(x0, torch.Tensor)
        else np.sqrt(ab) * x0 + np.sqrt(1 - ab) * noise
    )


def predicted_x0(x_k, k: int, eps_hat, alpha_bar, clip: float | None = None):
    """The clean sample implied by a noise prediction,
    :math:`\\hat x_0 = (x_k - \\sqrt{1 - \\bar\\alpha_k}\\,\\hat\\epsilon)/\\sqrt{\\bar\\alpha_k}`.

    At high noise :math:`\\sqrt{\\bar\\alpha_k}` is tiny (0.0005 at k = K, where
    :math:`\\beta_K` is capped at 0.999; 0.016 at k = K - 1), so any error in
    :math:`\\hat\\epsilon` is amplified; ``clip`` bounds :math:`\\hat x_0` to [-clip, clip], the
    range of the data (as the ``clip_sample`` option of Diffusion Policy's schedulers does).
    """
    ab = float(alpha_bar[k - 1])
    x0 = (x_k - math.sqrt(1 - ab) * eps_hat) / math.sqrt(ab)
    if clip is None:
        return x0
    return x0.clamp(-clip, clip) if isinstance(x0, torch.Tensor) else np.clip(x0, -clip, clip)


def ddpm_step(x_k, k: int, eps_hat, betas, alpha_bar, noise, clip: float | None = None):
    """One reverse step :math:`x_k \\to x_{k-1}` of DDPM (Ho et al. 2020), level ``k`` (1-based).

    The step samples the posterior :math:`q(x_{k-1} \\mid x_k, \\hat x_0)`:

    .. math::
        x_{k-1} = \\frac{\\sqrt{\\bar\\alpha_{k-1}}\\,\\beta_k}{1 - \\bar\\alpha_k}\\,\\hat x_0
        + \\frac{\\sqrt{\\alpha_k}\\,(1 - \\bar\\alpha_{k-1})}{1 - \\bar\\alpha_k}\\,x_k
        + \\sqrt{\\tilde\\beta_k}\\, z, \\qquad
        \\tilde\\beta_k = \\frac{1 - \\bar\\alpha_{k-1}}{1 - \\bar\\alpha_k}\\beta_k,

    with :math:`\\hat x_0` from :func:`predicted_x0`. Unclipped, the mean equals the familiar
    :math:`\\frac{1}{\\sqrt{\\alpha_k}}\\big(x_k -
    \\frac{\\beta_k}{\\sqrt{1 - \\bar\\alpha_k}}\\hat\\epsilon\\big)`. No noise is added at the
    last step (k = 1).
    """
    beta, ab = float(betas[k - 1]), float(alpha_bar[k - 1])
    ab_prev = float(alpha_bar[k - 2]) if k > 1 else 1.0
    x0 = predicted_x0(x_k, k, eps_hat, alpha_bar, clip)
    mean = (
        math.sqrt(ab_prev) * beta / (1 - ab) * x0
        + math.sqrt(1 - beta) * (1 - ab_prev) / (1 - ab) * x_k
    )
    return mean + math.sqrt((1 - ab_prev) / (1 - ab) * beta) * noise if k > 1 else mean


def ddim_step(x_k, k: int, k_prev: int, eps_hat, alpha_bar, clip: float | None = None):
    """One deterministic DDIM step (Song et al. 2021) from level ``k`` to ``k_prev`` < k.

    ``k_prev = 0`` means the clean sample.

    .. math::
        x_{k'} = \\sqrt{\\bar\\alpha_{k'}}\\,\\hat x_0
        + \\sqrt{1 - \\bar\\alpha_{k'}}\\,\\hat\\epsilon_0, \\qquad
        \\hat\\epsilon_0 = \\frac{x_k - \\sqrt{\\bar\\alpha_k}\\,\\hat x_0}
        {\\sqrt{1 - \\bar\\alpha_k}},

    with :math:`\\hat x_0` from :func:`predicted_x0` (the noise is re-derived from the clipped
    :math:`\\hat x_0`, so both stay consistent with :math:`x_k`).
    """
    ab = float(alpha_bar[k - 1])
    ab_prev = float(alpha_bar[k_prev - 1]) if k_prev > 0 else 1.0
    x0 = predicted_x0(x_k, k, eps_hat, alpha_bar, clip)
    eps = (x_k - math.sqrt(ab) * x0) / math.sqrt(1 - ab)
    return math.sqrt(ab_prev) * x0 + math.sqrt(1 - ab_prev) * eps


def epsilon_loss(net, x0, cond, alpha_bar, gen: np.random.Generator) -> torch.Tensor:
    """The ε-prediction loss on expert chunks ``x0`` (B, H, A) with their windows ``cond``.

    Each pair gets its own noise level :math:`k \\sim \\mathcal U\\{1..K\\}` and Gaussian noise
    :math:`\\epsilon`; the loss is the mean of
    :math:`\\|\\epsilon - \\epsilon_\\theta(x_k, k, o)\\|^2` over the batch, with :math:`x_k`
    from :func:`q_sample`.
    """
    k = torch.as_tensor(gen.integers(1, len(alpha_bar) + 1, len(x0)))
    noise = torch.randn_like(x0)
    return ((net(q_sample(x0, k, noise, alpha_bar), k, cond) - noise) ** 2).mean()


def _per_sample(values, k, like):
    """``values[k - 1]`` shaped to broadcast against ``like`` (B, ...)."""
    if isinstance(like, torch.Tensor):
        v = torch.as_tensor(np.asarray(values), dtype=like.dtype)[torch.as_tensor(k) - 1]
        return v.reshape(-1, *([1] * (like.dim() - 1)))
    v = np.asarray(values)[np.asarray(k) - 1]
    return np.reshape(v, (-1,) + (1,) * (np.ndim(like) - 1))


def timestep_embedding(k: torch.Tensor, dim: int = 32) -> torch.Tensor:
    """Sinusoidal embedding of the noise level (B,) → (B, dim), as in Transformers and DDPM."""
    freqs = torch.exp(-math.log(1000.0) * torch.arange(dim // 2, dtype=torch.float32) / (dim // 2))
    angles = k.float()[:, None] * freqs[None]
    return torch.cat([angles.sin(), angles.cos()], dim=1)


class FiLMBlock(nn.Module):
    """A residual MLP block whose features are scaled and shifted by the conditioning.

    This is FiLM, as in Diffusion Policy's U-Net.
    """

    def __init__(self, width: int, cond_width: int) -> None:
        super().__init__()
        self.norm, self.mlp = (
            nn.LayerNorm(width),
            nn.Sequential(nn.Linear(width, width), nn.Mish(), nn.Linear(width, width)),
        )
        self.film = nn.Linear(cond_width, 2 * width)

    def forward(self, h: torch.Tensor, c: torch.Tensor) -> torch.Tensor:
        scale, shift = self.film(c).chunk(2, dim=-1)
        return h + self.mlp(self.norm(h) * (1 + scale) + shift)


class NoiseNet(nn.Module):
    """:math:`\\epsilon_\\theta(x_k, k, o)`: residual FiLM blocks over the flattened noisy chunk.

    The blocks are conditioned on the level's embedding and the observation window.
    """

    def __init__(
        self,
        pred_horizon: int,
        action_dim: int,
        cond_dim: int,
        hidden: int = 256,
        emb: int = 32,
        blocks: int = 3,
    ) -> None:
        super().__init__()
        self.pred_horizon, self.action_dim, self.emb = pred_horizon, action_dim, emb
        self.cond = nn.Sequential(
            nn.Linear(cond_dim + emb, hidden), nn.Mish(), nn.Linear(hidden, hidden)
        )
        self.inp, self.out = (
            nn.Linear(pred_horizon * action_dim, hidden),
            nn.Linear(hidden, pred_horizon * action_dim),
        )
        self.blocks = nn.ModuleList(FiLMBlock(hidden, hidden) for _ in range(blocks))

    def forward(self, x_k: torch.Tensor, k: torch.Tensor, cond: torch.Tensor) -> torch.Tensor:
        c = self.cond(torch.cat([cond.flatten(1), timestep_embedding(k, self.emb)], dim=1))
        h = self.inp(x_k.flatten(1))
        for block in self.blocks:
            h = block(h, c)
        return self.out(h).view(-1, self.pred_horizon, self.action_dim)


@dataclass
class DiffusionModel:
    """A trained diffusion model: the EMA noise network, the schedule and the observation scaling.

    :meth:`sample` draws action chunks (B, H, A) for observation windows (B, T_o, D_obs);
    :meth:`chain` returns the whole denoising chain. A
    :class:`~ilcourse.learners.action_chunks.ChunkPolicy` runs :meth:`sample` in an
    environment.
    """

    net: NoiseNet
    betas: np.ndarray
    alpha_bar: np.ndarray
    standardizer: Standardizer

    @property
    def K(self) -> int:
        return len(self.betas)

    def sample(
        self, obs_windows, rng: np.random.Generator | None, n_steps: int | None = None
    ) -> np.ndarray:
        """Action chunks for a batch of observation windows, by DDPM (``n_steps=None``: all K
        steps) or DDIM with ``n_steps`` steps."""
        return self.chain(obs_windows, rng, n_steps)[-1][1]

    def chain(
        self, obs_windows, rng: np.random.Generator | None, n_steps: int | None = None
    ) -> list[tuple[int, np.ndarray]]:
        """The denoising chain [(K, x_K), ..., (0, x_0)]: each level visited and the sample
        there, of shape (B, H, A).

        ``x_K`` is the starting noise drawn from ``rng``; ``x_0`` is the sampled chunk,
        clipped to [-1, 1].
        """
        rng = needs_rng(rng, "a diffusion model")
        windows = torch.as_tensor(np.asarray(obs_windows, dtype=np.float32))
        if windows.dim() != 3:
            raise ValueError(
                f"obs_windows must be (B, T_o, D_obs), got shape {tuple(windows.shape)}"
            )
        as_finite_array(windows.numpy(), "obs_windows")
        cond = self.standardizer(windows)
        shape = (len(cond), self.net.pred_horizon, self.net.action_dim)
        x = torch.as_tensor(rng.standard_normal(shape), dtype=torch.float32)
        levels = list(range(self.K, 0, -1)) if n_steps is None else _strided_levels(self.K, n_steps)
        states = [(self.K, x.numpy())]
        with torch.no_grad():
            for i, k in enumerate(levels):
                eps = self.net(x, torch.full((len(x),), k), cond)
                k_next = levels[i + 1] if i + 1 < len(levels) else 0
                if n_steps is None:
                    z = torch.as_tensor(rng.standard_normal(shape), dtype=torch.float32)
                    x = ddpm_step(x, k, eps, self.betas, self.alpha_bar, z, clip=1.0)
                else:
                    x = ddim_step(x, k, k_next, eps, self.alpha_bar, clip=1.0)
                states.append((k_next if n_steps is not None else k - 1, x.numpy()))
        states[-1] = (0, np.clip(states[-1][1], -1, 1))
        return states


def _strided_levels(K: int, n_steps: int) -> list[int]:
    """``n_steps`` levels from K down to 1, evenly spaced (DDIM's sub-sequence)."""
    if not 1 <= check_int(n_steps, "n_steps", minimum=None) <= K:
        raise ValueError(f"n_steps must be between 1 and K = {K}, got {n_steps!r}")
    return sorted({int(round(v)) for v in np.linspace(K, 1, n_steps)}, reverse=True)


@torch_threads(1)
def fit_diffusion_policy(
    demos,
    *,
    obs_horizon: int = 2,
    pred_horizon: int = 16,
    execute: int = 8,
    K: int = 100,
    hidden: int = 256,
    steps: int = 3000,
    batch_size: int = 256,
    lr: float = 1e-3,
    ema_decay: float = 0.995,
    seed: Seed = 0,
) -> ChunkResult:
    """Train the noise network on the (window, chunk) pairs of ``demos`` by the ε-prediction
    loss, with an EMA of the weights.

    Parameters
    ----------
    demos : Demonstrations
        Expert trajectories with actions in [-1, 1]; cut into pairs by
        :func:`~ilcourse.learners.action_chunks.chunk_dataset`.
    obs_horizon, pred_horizon : int
        :math:`T_o` and :math:`H`.
    execute : int
        Receding horizon of the returned policy: actions executed per sampled chunk.
    K : int
        Number of noise levels.
    steps, batch_size, lr : training settings (AdamW, cosine-decayed step size).
    ema_decay : float
        The sampling network is the exponential moving average of the trained weights.
    seed : int or SeedSequence
        Split into the network's initialisation and the draws of batches and levels.

    Returns
    -------
    ChunkResult
        ``policy`` (a :class:`~ilcourse.learners.action_chunks.ChunkPolicy` sampling by DDPM),
        ``model`` (the :class:`DiffusionModel`) and ``history`` (``step``, ``loss`` per step).

    Raises
    ------
    TypeError, ValueError
        Before training: as :func:`~ilcourse.learners.action_chunks.chunk_dataset` for
        ``demos`` (empty, NaN or infinite) and the horizons; if the actions are not in
        [-1, 1], a count (``execute``, ``K``, ``hidden``, ``steps``, ``batch_size``) is not
        a positive integer, ``lr`` is not positive or
        ``ema_decay`` is outside [0, 1).
    FloatingPointError
        If the training loss (or a parameter) becomes NaN or infinite.
    """
    windows, chunks = chunk_dataset(demos, obs_horizon, pred_horizon)
    if np.abs(chunks).max() > 1 + 1e-6:
        raise ValueError("demos must hold actions scaled to [-1, 1]")
    check_int(execute, "execute")
    check_int(hidden, "hidden")
    check_int(steps, "steps")
    check_int(batch_size, "batch_size")
    check_real(lr, "lr", low=0.0, low_open=True)
    check_real(ema_decay, "ema_decay", low=0.0, high=1.0, high_open=True)
    init_seed, draw_seed = spawn(seed, 2)
    torch.manual_seed(as_int(init_seed))
    gen = generator(draw_seed)
    standardizer = Standardizer.fit(windows.reshape(-1, windows.shape[2]))
    cond_all, x0_all = standardizer(torch.as_tensor(windows)), torch.as_tensor(chunks)
    betas, alpha_bar = cosine_schedule(K)
    net = NoiseNet(pred_horizon, chunks.shape[2], obs_horizon * windows.shape[2], hidden)
    ema = copy.deepcopy(net).requires_grad_(False)
    opt = torch.optim.AdamW(net.parameters(), lr=lr, weight_decay=1e-6)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps)
    history = []
    for step in range(steps):
        idx = torch.as_tensor(gen.integers(0, len(x0_all), batch_size))
        loss = epsilon_loss(net, x0_all[idx], cond_all[idx], alpha_bar, gen)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        with torch.no_grad():
            for p_ema, p in zip(ema.parameters(), net.parameters(), strict=True):
                p_ema.lerp_(p, 1 - ema_decay)
        value = check_finite_loss(loss.item(), "fit_diffusion_policy", step)
        history.append({"step": step, "loss": value})
    check_finite_parameters(ema.parameters(), "fit_diffusion_policy", steps)
    model = DiffusionModel(ema, betas, alpha_bar, standardizer)
    policy = ChunkPolicy(model.sample, obs_horizon, execute=execute)
    return ChunkResult(policy, model, history)
