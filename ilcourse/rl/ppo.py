"""Proximal policy optimisation (PPO) for discrete actions: the policy step of GAIL (chapter 6).

GAIL needs a model-free RL learner that improves a policy from sampled rewards. This is
PPO with the clipped surrogate of Schulman et al. (2017), written to be read in one sitting:

* **Rollouts** from a Gymnasium vector environment in ``SAME_STEP`` autoreset mode: when a
  sub-environment's episode ends, ``step`` returns the first observation of the next
  episode and puts the last one in ``info["final_obs"]``. Every stored transition is then a
  real one, and a cut-off (truncated) episode can be bootstrapped from its final state.
* **Generalised advantage estimation** (GAE, Schulman et al. 2016):

  .. math::
      \\delta_t = r_t + \\gamma (1 - d^{term}_t)\\, V(s_{t+1}) - V(s_t), \\qquad
      \\hat A_t = \\delta_t + \\gamma\\lambda (1 - d_t)\\, \\hat A_{t+1},

  where :math:`d^{term}_t` marks a true termination (no future value) and
  :math:`d_t` any episode end (termination or truncation: the next transition belongs to
  another episode). After truncation :math:`s_{t+1}` is the final observation.
* **The update**: for a few epochs over shuffled minibatches, minimise

  .. math::
      -\\mathbb E\\big[\\min(\\rho_t \\hat A_t,\\
      \\mathrm{clip}(\\rho_t, 1-\\epsilon, 1+\\epsilon)\\hat A_t)\\big]
      + c_v\\, \\mathbb E[(V(s_t) - \\hat R_t)^2]
      - c_e\\, \\mathbb E[\\mathcal H(\\pi(\\cdot \\mid s_t))],

  with :math:`\\rho_t = \\pi_\\theta(a_t \\mid s_t) / \\pi_{old}(a_t \\mid s_t)` and
  :math:`\\hat R_t = \\hat A_t + V_{old}(s_t)`; advantages are standardised per minibatch.

:func:`train` is the loop (collect, reward, update). Its ``reward`` hook turns a rollout
into the rewards PPO learns from: :func:`env_reward`, the environment's own, is plain RL;
GAIL's hook (:func:`~ilcourse.learners.gail.gail_reward`) trains its discriminator on the
rollout and returns the discriminator's reward. The :class:`ActorCritic` is a network, not a
:class:`~ilcourse.policies.Policy`: :meth:`ActorCritic.policy` is the policy of its actor.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn

from .._validation import (
    check_callable,
    check_discount,
    check_finite_loss,
    check_int,
    check_optional_int,
    check_probability,
    check_real,
)
from ..nets import NeuralPolicy, Standardizer, check_finite_parameters, mlp, torch_threads
from ..seeding import Seed, as_int, spawn


@dataclass(frozen=True)
class PPOConfig:
    """Hyper-parameters (defaults suit the classic-control tasks of chapter 6).

    ``n_steps`` is per environment and rollout (``n_envs * n_steps`` transitions per
    update); ``anneal_lr`` decays the step size linearly to 0 over the run (a steadier final
    policy).

    Raises
    ------
    TypeError, ValueError
        If a count (``n_envs``, ``n_steps``, ``n_epochs``, ``minibatch_size``) is not a
        positive integer, ``gamma`` is outside (0, 1], ``gae_lambda`` outside [0, 1],
        ``clip``, ``lr`` or ``max_grad_norm`` not positive (``max_grad_norm`` may be
        ``inf``: no clipping), or ``ent_coef`` or ``vf_coef``
        negative (``hidden`` is checked where the networks are built, by
        :func:`~ilcourse.nets.mlp`).
    """

    n_envs: int = 8
    n_steps: int = 64
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip: float = 0.2
    lr: float = 1e-3
    n_epochs: int = 10
    minibatch_size: int = 128
    ent_coef: float = 0.0
    vf_coef: float = 0.5
    max_grad_norm: float = 0.5
    hidden: tuple[int, ...] = (64, 64)
    anneal_lr: bool = True

    def __post_init__(self) -> None:
        for name in ("n_envs", "n_steps", "n_epochs", "minibatch_size"):
            check_int(getattr(self, name), name)
        check_discount(self.gamma, "gamma")
        check_probability(self.gae_lambda, "gae_lambda")
        for name in ("clip", "lr"):
            check_real(getattr(self, name), name, low=0.0, low_open=True)
        if self.max_grad_norm != float("inf"):  # inf: no clipping
            check_real(self.max_grad_norm, "max_grad_norm", low=0.0, low_open=True)
        for name in ("ent_coef", "vf_coef"):
            check_real(getattr(self, name), name, low=0.0)


class ActorCritic(nn.Module):
    """Separate policy (logits) and value networks over observations standardised by one
    :class:`~ilcourse.nets.Standardizer` (the identity unless given, e.g. by a warm start).

    A network, not a :class:`~ilcourse.policies.Policy`: :meth:`policy` is the policy that
    acts by its actor.
    """

    def __init__(
        self,
        obs_dim: int,
        n_actions: int,
        hidden: tuple[int, ...] = (64, 64),
        standardizer: Standardizer | None = None,
    ) -> None:
        super().__init__()
        self.standardizer = standardizer or Standardizer.identity(obs_dim)
        self.actor = mlp(obs_dim, n_actions, hidden)
        self.critic = mlp(obs_dim, 1, hidden)

    def dist(self, obs: torch.Tensor) -> torch.distributions.Categorical:
        """:math:`\\pi_\\theta(\\cdot \\mid s)` for a batch of observations."""
        logits = self.actor(self.standardizer(obs))
        return torch.distributions.Categorical(logits=logits, validate_args=False)

    def value(self, obs: torch.Tensor) -> torch.Tensor:
        """:math:`V(s)` for a batch of observations."""
        return self.critic(self.standardizer(obs)).squeeze(-1)

    def policy(self, greedy: bool = True) -> NeuralPolicy:
        """The actor as a policy (sharing its weights, so it follows further training):
        the most likely action if ``greedy``, as the course evaluates, else a sample."""
        return NeuralPolicy(nn.Sequential(self.standardizer, self.actor), True, greedy=greedy)


@dataclass
class Rollout:
    """One batch of ``n_steps`` transitions from each of ``n_envs`` environments, arrays of
    shape (n_steps, n_envs, ...).

    ``next_values`` is :math:`V(s_{t+1})`, with :math:`s_{t+1}` the final observation where
    an episode ended; ``episode_returns`` the true returns of the episodes that ended in
    this batch.
    """

    obs: np.ndarray
    actions: np.ndarray
    logp: np.ndarray
    values: np.ndarray
    env_rewards: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    next_values: np.ndarray
    episode_returns: list = field(default_factory=list)

    @property
    def n_transitions(self) -> int:
        return self.actions.size

    def pairs(self) -> tuple[np.ndarray, np.ndarray]:
        """All (state, action) pairs, flattened: ``(n, obs_dim)`` and ``(n,)``."""
        return self.obs.reshape(-1, self.obs.shape[-1]), self.actions.reshape(-1)

    def mean_return(self) -> float:
        """Mean true return of the episodes that ended in this batch (NaN if none did)."""
        return float(np.mean(self.episode_returns)) if self.episode_returns else float("nan")


class Collector:
    """Steps a vector environment with the current policy, keeping the state between rollouts.

    PPO's fast path: it steps ``n_envs`` environments at once instead of going through
    :func:`~ilcourse.data.rollout` (``tests/test_gail.py`` checks it against the environment
    stepped one step at a time).
    """

    def __init__(self, envs, seed: int) -> None:
        self.envs = envs
        self.obs, _ = envs.reset(seed=seed)
        self.running = np.zeros(envs.num_envs)

    def collect(self, model: ActorCritic, n_steps: int) -> Rollout:
        """``n_steps`` steps of every environment with actions sampled from ``model``;
        values are computed in one batch at the end."""
        n = self.envs.num_envs
        obs_buf = np.zeros((n_steps, n) + self.obs.shape[1:], dtype=np.float32)
        successors = np.zeros_like(obs_buf)  # s_{t+1}: the final observation after an end
        act_buf = np.zeros((n_steps, n), dtype=np.int64)
        logp, rewards, terminated, truncated = (np.zeros((n_steps, n)) for _ in range(4))
        returns = []
        for t in range(n_steps):
            with torch.no_grad():
                dist = model.dist(torch.as_tensor(self.obs, dtype=torch.float32))
                actions = dist.sample()
                logp[t] = dist.log_prob(actions).numpy()
            obs_buf[t], act_buf[t] = self.obs, actions.numpy()
            next_obs, rewards[t], terminated[t], truncated[t], info = self.envs.step(act_buf[t])
            done = np.logical_or(terminated[t], truncated[t])
            successors[t] = next_obs
            if done.any():  # SAME_STEP autoreset: next_obs already starts a new episode there
                successors[t][done] = np.stack(info["final_obs"][done])
            self.running += rewards[t]
            returns += self.running[done].tolist()
            self.running[done] = 0.0
            self.obs = next_obs
        with torch.no_grad():
            values = model.value(torch.as_tensor(obs_buf)).numpy()
            next_values = model.value(torch.as_tensor(successors)).numpy()
        return Rollout(
            obs_buf, act_buf, logp, values, rewards, terminated, truncated, next_values, returns
        )


def gae(
    rewards: np.ndarray,
    values: np.ndarray,
    next_values: np.ndarray,
    terminated: np.ndarray,
    truncated: np.ndarray,
    gamma: float,
    lam: float,
) -> np.ndarray:
    """Generalised advantage estimates, shape (n_steps, n_envs) (see the module docstring)."""
    deltas = rewards + gamma * (1.0 - terminated) * next_values - values
    ends = np.maximum(terminated, truncated)
    adv = np.zeros_like(rewards)
    running = np.zeros(rewards.shape[1])
    for t in range(len(rewards) - 1, -1, -1):
        running = deltas[t] + gamma * lam * (1.0 - ends[t]) * running
        adv[t] = running
    return adv


def set_learning_rate(optimizer: torch.optim.Optimizer, config: PPOConfig, progress: float) -> None:
    """The step size after a fraction ``progress`` of the run: ``config.lr``, decayed linearly
    to 0 if ``config.anneal_lr``."""
    for group in optimizer.param_groups:
        group["lr"] = config.lr * (1.0 - progress if config.anneal_lr else 1.0)


def ppo_update(
    model: ActorCritic,
    optimizer: torch.optim.Optimizer,
    batch: Rollout,
    rewards: np.ndarray,
    config: PPOConfig,
    generator: torch.Generator,
) -> dict:
    """A PPO update on ``batch`` with per-transition ``rewards`` (n_steps, n_envs); returns
    mean losses and the clip fraction."""
    adv = gae(
        rewards,
        batch.values,
        batch.next_values,
        batch.terminated,
        batch.truncated,
        config.gamma,
        config.gae_lambda,
    )
    target = adv + batch.values
    obs, actions = (torch.as_tensor(x) for x in batch.pairs())
    old_logp, adv_t, target_t = (
        torch.as_tensor(x.reshape(-1), dtype=torch.float32) for x in (batch.logp, adv, target)
    )
    stats = {"policy_loss": [], "value_loss": [], "entropy": [], "clip_fraction": []}
    for _ in range(config.n_epochs):
        for idx in torch.randperm(len(actions), generator=generator).split(config.minibatch_size):
            dist = model.dist(obs[idx])
            ratio = torch.exp(dist.log_prob(actions[idx]) - old_logp[idx])
            a = adv_t[idx]
            a = (a - a.mean()) / (a.std() + 1e-8)
            policy_loss = -torch.min(
                ratio * a, ratio.clamp(1 - config.clip, 1 + config.clip) * a
            ).mean()
            value_loss = (model.value(obs[idx]) - target_t[idx]).pow(2).mean()
            entropy = dist.entropy().mean()
            loss = policy_loss + config.vf_coef * value_loss - config.ent_coef * entropy
            optimizer.zero_grad()
            loss.backward()
            nn.utils.clip_grad_norm_(model.parameters(), config.max_grad_norm)
            optimizer.step()
            stats["policy_loss"].append(policy_loss.item())
            stats["value_loss"].append(value_loss.item())
            stats["entropy"].append(entropy.item())
            stats["clip_fraction"].append(((ratio - 1).abs() > config.clip).float().mean().item())
    return {k: float(np.mean(v)) for k, v in stats.items()}


def make_vector_env(env_id: str, n_envs: int, max_episode_steps: int | None = None):
    """``n_envs`` copies of a Gymnasium environment, stepped in this process, in ``SAME_STEP``
    autoreset mode."""
    import gymnasium as gym

    def make():
        return gym.make(env_id, max_episode_steps=max_episode_steps)

    return gym.vector.SyncVectorEnv(
        [make for _ in range(n_envs)], autoreset_mode=gym.vector.AutoresetMode.SAME_STEP
    )


@dataclass
class Run:
    """What a training run on a vector environment starts from (shared by :func:`ppo` and
    GAIL)."""

    envs: object
    model: ActorCritic
    optimizer: torch.optim.Optimizer
    collector: Collector
    generator: torch.Generator


def start_run(
    env_id: str,
    config: PPOConfig,
    seed: Seed,
    max_episode_steps: int | None = None,
    model: ActorCritic | None = None,
) -> Run:
    """Seed torch, build the environments, a fresh (or the given) actor-critic, its optimiser
    and a collector.

    ``seed`` is split (:func:`~ilcourse.seeding.spawn`) into the random seeds of the initial weights
    and the actions sampled in rollouts (torch's global generator), of the minibatch order,
    and of the environments' first reset.

    Raises
    ------
    TypeError, ValueError
        If ``config`` is not a :class:`PPOConfig`, ``max_episode_steps`` not a positive
        integer (or None), ``env_id``'s actions not discrete or its observations not
        vectors, or ``model`` not an :class:`ActorCritic` for observations of that width.
    """
    if not isinstance(config, PPOConfig):
        raise TypeError(f"config must be a PPOConfig, got {type(config).__name__}")
    check_optional_int(max_episode_steps, "max_episode_steps")
    if model is not None and not isinstance(model, ActorCritic):
        raise TypeError(f"model must be an ActorCritic, got {type(model).__name__}")
    init_seed, shuffle_seed, env_seed = (as_int(s) for s in spawn(seed, 3))
    torch.manual_seed(init_seed)
    generator = torch.Generator().manual_seed(shuffle_seed)
    envs = make_vector_env(env_id, config.n_envs, max_episode_steps)
    obs_space, action_space = envs.single_observation_space, envs.single_action_space
    if not hasattr(action_space, "n") or len(obs_space.shape) != 1:
        envs.close()
        raise ValueError(
            f"env_id must have vector observations and discrete actions; {env_id!r} has "
            f"{obs_space} and {action_space}"
        )
    obs_dim, n_actions = obs_space.shape[0], int(action_space.n)
    if model is not None and len(model.standardizer.mean) != obs_dim:
        envs.close()
        raise ValueError(
            f"model takes observations of {len(model.standardizer.mean)} features; "
            f"{env_id!r} has {obs_dim}"
        )
    model = model or ActorCritic(obs_dim, n_actions, config.hidden)
    optimizer = torch.optim.Adam(model.parameters(), lr=config.lr, foreach=True)
    return Run(envs, model, optimizer, Collector(envs, env_seed), generator)


RewardHook = Callable[[Rollout], tuple[Rollout, np.ndarray, dict]]


def env_reward(batch: Rollout) -> tuple[Rollout, np.ndarray, dict]:
    """The environment's own reward (plain RL): :func:`train`'s default ``reward`` hook."""
    return batch, batch.env_rewards, {}


def check_loop_settings(total_steps, callback, reward: RewardHook = env_reward) -> None:
    """Check :func:`train`'s ``total_steps`` (a positive integer), ``callback`` (callable or
    None) and ``reward`` (callable); :func:`ppo` and GAIL call it before building anything.

    Raises
    ------
    TypeError, ValueError
        If ``total_steps`` is not a positive integer or ``callback`` or ``reward`` not
        callable.
    """
    check_int(total_steps, "total_steps")
    if callback is not None:
        check_callable(callback, "callback")
    check_callable(reward, "reward")


def train(
    run: Run,
    config: PPOConfig,
    total_steps: int,
    reward: RewardHook = env_reward,
    callback: Callable[[NeuralPolicy, dict], bool] | None = None,
    learner: str = "ppo",
) -> list[dict]:
    """PPO's loop for ``total_steps`` environment steps: collect, reward, update. Returns the
    history, one row per round.

    ``reward(batch) -> (batch, rewards, stats)`` gives the rewards (n_steps, n_envs) PPO
    learns from, the batch as PPO should see it (a hook may relabel its terminations), and
    statistics for the round's row. Each row: ``steps`` (environment steps so far),
    ``return`` (mean true return of the episodes that ended in the round, NaN if none did),
    the hook's statistics, and :func:`ppo_update`'s. ``callback(policy, row)``, with
    ``policy`` the actor's greedy policy, is called after every round; True stops the run.

    Raises
    ------
    FloatingPointError
        If a round's policy or value loss, or at the end a parameter, is NaN or infinite;
        the message names ``learner`` and the environment step. (:func:`ppo` and GAIL check
        the other arguments, by :func:`check_loop_settings`.)
    """
    policy, history, steps = run.model.policy(), [], 0
    while steps < total_steps:
        set_learning_rate(run.optimizer, config, steps / total_steps)
        batch = run.collector.collect(run.model, config.n_steps)
        steps += batch.n_transitions
        batch, rewards, stats = reward(batch)
        losses = ppo_update(run.model, run.optimizer, batch, rewards, config, run.generator)
        check_finite_loss(losses["policy_loss"] + losses["value_loss"], learner, steps)
        history.append({"steps": steps, "return": batch.mean_return(), **stats, **losses})
        if callback is not None and callback(policy, history[-1]):
            break
    run.envs.close()
    check_finite_parameters(run.model.parameters(), learner, steps)
    return history


@dataclass
class PPOResult:
    """PPO's result: the actor's greedy ``policy``, the per-round ``history`` of :func:`train`
    and the trained ``model``."""

    policy: NeuralPolicy
    history: list
    model: ActorCritic


@torch_threads(1)
def ppo(
    env_id: str,
    *,
    total_steps: int,
    seed: Seed = 0,
    config: PPOConfig | None = None,
    reward: RewardHook = env_reward,
    model: ActorCritic | None = None,
    max_episode_steps: int | None = None,
    callback: Callable[[NeuralPolicy, dict], bool] | None = None,
) -> PPOResult:
    """Train a policy with PPO on ``env_id`` for ``total_steps`` environment steps.

    ``reward`` is :func:`train`'s hook, by default the environment's own reward; GAIL
    (:func:`~ilcourse.learners.gail.gail`) runs the same loop with its discriminator's.

    Raises
    ------
    TypeError, ValueError
        As :func:`start_run` and :func:`train` (``total_steps``, ``reward``, ``callback``),
        before the first step.
    FloatingPointError
        If the training diverges (see :func:`train`).
    """
    check_loop_settings(total_steps, callback, reward)
    config = config or PPOConfig()
    run = start_run(env_id, config, seed, max_episode_steps, model)
    history = train(run, config, total_steps, reward, callback)
    return PPOResult(run.model.policy(), history, run.model)
