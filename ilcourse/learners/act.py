"""ACT, Action Chunking with Transformers (chapter 8; Zhao et al. 2023): a conditional VAE.

The VAE is over action chunks:


* **Encoder** (training only): a Transformer encoder over a [CLS] token, the current
  observation and the expert's chunk :math:`a_{t:t+H}`; the [CLS] output gives the mean and
  log-variance of a "style" latent :math:`z \\in \\mathbb R^{32}`,
  :math:`q_\\phi(z \\mid a_{t:t+H}, o_t) = \\mathcal N(\\mu, \\operatorname{diag}\\sigma^2)`.
* **Decoder**: a Transformer over the observation tokens and :math:`z` (the memory) and
  :math:`H` learned query tokens, one per future step, each read out as an action.
* **Loss**: :math:`\\|\\hat a_{t:t+H} - a_{t:t+H}\\|_1 + \\beta\\, \\mathrm{KL}\\big(q_\\phi(z \\mid
  \\cdot) \\,\\|\\, \\mathcal N(0, I)\\big)`, with the closed form
  :func:`kl_to_standard_normal` and the KL weight :math:`\\beta` (``kl_weight``).
* **Inference**: :math:`z = 0` (the prior's mean, :meth:`ACTModel.predict`); chunks are
  combined by temporal ensembling (:func:`~ilcourse.learners.action_chunks.ensemble_weights`)
  in a :class:`~ilcourse.learners.action_chunks.ChunkPolicy`.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from .._validation import check_finite_loss, check_int, check_real
from ..nets import Standardizer, check_finite_parameters, torch_threads
from ..seeding import Seed, as_int, generator, spawn
from .action_chunks import ChunkPolicy, ChunkResult, check_execution, chunk_dataset


def kl_to_standard_normal(mu: torch.Tensor, logvar: torch.Tensor) -> torch.Tensor:
    """The KL divergence of :math:`\\mathcal N(\\mu, \\operatorname{diag}\\sigma^2)` from
    :math:`\\mathcal N(0, I)`, per sample.

    .. math::
        \\mathrm{KL} = \\tfrac12 \\sum_j \\big(\\mu_j^2 + \\sigma_j^2 - 1 - \\log\\sigma_j^2\\big)
    """
    return 0.5 * (mu.pow(2) + logvar.exp() - 1 - logvar).sum(dim=-1)


def act_loss(
    model: ACTModel, windows: torch.Tensor, chunks: torch.Tensor, kl_weight: float
) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """ACT's loss on observation windows (B, T_o, D_obs) and expert chunks (B, H, A):
    (L1 + β·KL, L1, KL), with β = ``kl_weight``.

    The encoder sees the expert's chunk and the current observation; the decoder reconstructs
    the chunk from the window and a latent drawn from the encoder's Gaussian.
    """
    mu, logvar = model.encode(chunks, windows[:, -1])
    z = mu + (0.5 * logvar).exp() * torch.randn_like(mu)  # the reparameterisation trick
    l1 = (model.decode(windows, z) - chunks).abs().mean()
    kl = kl_to_standard_normal(mu, logvar).mean()
    return l1 + kl_weight * kl, l1, kl


class ACTModel(nn.Module):
    """The CVAE: :meth:`encode` (chunk, observation) → (μ, log σ²), :meth:`decode` (observation
    window, z) → chunk, :meth:`predict` the chunks at z = 0 (what the policy runs).

    Observations enter through ``standardizer`` (default: none), the fixed scaling of the
    training observations.
    """

    def __init__(
        self,
        obs_dim: int,
        action_dim: int,
        obs_horizon: int,
        pred_horizon: int,
        latent: int = 32,
        d_model: int = 64,
        heads: int = 4,
        layers: int = 2,
        standardizer: Standardizer | None = None,
    ) -> None:
        super().__init__()
        self.latent, self.pred_horizon = latent, pred_horizon
        self.standardizer = standardizer or Standardizer.identity(obs_dim)
        self.obs_in, self.act_in, self.z_in = (
            nn.Linear(obs_dim, d_model),
            nn.Linear(action_dim, d_model),
            nn.Linear(latent, d_model),
        )
        self.cls = nn.Parameter(torch.zeros(1, 1, d_model))
        self.enc_pos = nn.Parameter(0.02 * torch.randn(1, 2 + pred_horizon, d_model))
        self.mem_pos = nn.Parameter(0.02 * torch.randn(1, obs_horizon + 1, d_model))
        self.queries = nn.Parameter(0.02 * torch.randn(1, pred_horizon, d_model))

        def layer(decoder: bool = False):
            kind = nn.TransformerDecoderLayer if decoder else nn.TransformerEncoderLayer
            return kind(d_model, heads, dim_feedforward=4 * d_model, dropout=0.0, batch_first=True)

        self.encoder = nn.TransformerEncoder(layer(), layers, enable_nested_tensor=False)
        self.to_latent = nn.Linear(d_model, 2 * latent)
        self.memory = nn.TransformerEncoder(layer(), layers, enable_nested_tensor=False)
        self.decoder = nn.TransformerDecoder(layer(decoder=True), layers)
        self.out = nn.Linear(d_model, action_dim)

    def encode(self, chunk: torch.Tensor, obs: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """(μ, log σ²) of the style latent for chunks (B, H, A) and observations (B, D_obs)."""
        obs_token = self.obs_in(self.standardizer(obs))[:, None]
        tokens = torch.cat(
            [self.cls.expand(len(chunk), -1, -1), obs_token, self.act_in(chunk)], dim=1
        )
        mu, logvar = self.to_latent(self.encoder(tokens + self.enc_pos)[:, 0]).chunk(2, dim=-1)
        return mu, logvar

    def decode(self, windows: torch.Tensor, z: torch.Tensor) -> torch.Tensor:
        """Chunks (B, H, A) for observation windows (B, T_o, D_obs) and latents (B, latent)."""
        obs_tokens = self.obs_in(self.standardizer(windows))
        memory = self.memory(torch.cat([obs_tokens, self.z_in(z)[:, None]], dim=1) + self.mem_pos)
        return self.out(self.decoder(self.queries.expand(len(windows), -1, -1), memory))

    def predict(self, windows, rng: np.random.Generator | None = None, z=None) -> np.ndarray:
        """Chunks (B, H, A) for windows (B, T_o, D_obs), clipped to [-1, 1]; ``z`` (B, latent)
        defaults to 0, the prior's mean (``rng`` is unused: decoding is deterministic)."""
        w = torch.as_tensor(np.asarray(windows, dtype=np.float32))
        if w.dim() != 3:
            raise ValueError(f"windows must be (B, T_o, D_obs), got shape {tuple(w.shape)}")
        z = (
            torch.zeros(len(w), self.latent)
            if z is None
            else torch.as_tensor(np.asarray(z, dtype=np.float32))
        )
        with torch.no_grad():
            return self.decode(w, z).clamp(-1, 1).numpy()


@torch_threads(1)
def fit_act(
    demos,
    *,
    obs_horizon: int = 2,
    pred_horizon: int = 16,
    ensemble_m: float | None = 0.1,
    execute: int | None = None,
    kl_weight: float = 10.0,
    latent: int = 32,
    layers: int = 1,
    steps: int = 1500,
    batch_size: int = 64,
    lr: float = 1e-3,
    seed: Seed = 0,
) -> ChunkResult:
    """Train ACT's CVAE on the (window, chunk) pairs of ``demos`` with the L1 + β·KL loss
    (AdamW, cosine-decayed step size).

    Parameters
    ----------
    demos : Demonstrations
        Expert trajectories; cut into pairs by
        :func:`~ilcourse.learners.action_chunks.chunk_dataset`.
    obs_horizon, pred_horizon : int
        :math:`T_o` and :math:`H`.
    ensemble_m, execute
        How the returned policy runs the chunks: temporal ensembling with weight decay
        ``ensemble_m`` (ACT's way), or, with ``ensemble_m=None``, receding horizon executing
        ``execute`` actions per chunk.
    kl_weight : float
        β, the weight of the KL term (ACT uses 10).
    latent, layers : int
        Size of the style latent and number of Transformer layers in each of the encoder,
        the observation memory and the decoder. One decoder layer is what ACT's original
        code effectively used; one layer in the two encoders is this course's choice for a
        task this small (2-D observations, 16-step chunks of 2-D actions).
    steps, batch_size, lr : training settings.
    seed : int or SeedSequence
        Split into the network's initialisation and the draws of batches (and latents).

    Returns
    -------
    ChunkResult
        ``policy`` (a :class:`~ilcourse.learners.action_chunks.ChunkPolicy` decoding at
        z = 0), ``model`` (the :class:`ACTModel`) and ``history`` (``step``, ``loss``, ``l1``,
        ``kl`` per step).

    Raises
    ------
    TypeError, ValueError
        Before training: as :func:`~ilcourse.learners.action_chunks.chunk_dataset` for
        ``demos`` (empty, NaN or infinite) and the horizons, and
        :func:`~ilcourse.learners.action_chunks.check_execution` for ``ensemble_m`` and
        ``execute``; if a count (``latent``, ``layers``,
        ``steps``, ``batch_size``) is not a positive integer, ``kl_weight`` is negative or
        ``lr`` not positive.
    FloatingPointError
        If the training loss (or a parameter) becomes NaN or infinite.
    """
    windows, chunks = chunk_dataset(demos, obs_horizon, pred_horizon)
    check_execution(execute, ensemble_m)
    check_int(latent, "latent")
    check_int(layers, "layers")
    check_int(steps, "steps")
    check_int(batch_size, "batch_size")
    check_real(kl_weight, "kl_weight", low=0.0)
    check_real(lr, "lr", low=0.0, low_open=True)
    init_seed, draw_seed = spawn(seed, 2)
    torch.manual_seed(as_int(init_seed))
    gen = generator(draw_seed)
    model = ACTModel(
        windows.shape[2],
        chunks.shape[2],
        obs_horizon,
        pred_horizon,
        latent=latent,
        layers=layers,
        standardizer=Standardizer.fit(windows.reshape(-1, windows.shape[2])),
    )
    W, C = torch.as_tensor(windows), torch.as_tensor(chunks)
    opt = torch.optim.AdamW(model.parameters(), lr=lr, weight_decay=1e-4)
    sched = torch.optim.lr_scheduler.CosineAnnealingLR(opt, steps)
    history = []
    for step in range(steps):
        idx = torch.as_tensor(gen.integers(0, len(C), batch_size))
        loss, l1, kl = act_loss(model, W[idx], C[idx], kl_weight)
        opt.zero_grad()
        loss.backward()
        opt.step()
        sched.step()
        value = check_finite_loss(loss.item(), "fit_act", step)
        history.append({"step": step, "loss": value, "l1": l1.item(), "kl": kl.item()})
    check_finite_parameters(model.parameters(), "fit_act", steps)
    policy = ChunkPolicy(model.predict, obs_horizon, execute=execute, ensemble_m=ensemble_m)
    return ChunkResult(policy, model, history)
