"""Generative adversarial imitation learning (chapter 6; Ho & Ermon 2016).

GAIL skips the inner MDP solve of inverse RL. It alternates two learners on the same
stream of experience, and runs through PPO's loop (:func:`ilcourse.rl.ppo.train`) with its
own reward hook, :func:`gail_reward`. One round:

1. **collect** (PPO's loop) a rollout of the current policy :math:`\\pi_\\theta` in the
   environment, whose own reward is recorded for evaluation only;
2. **discriminate** (the hook): a few minibatch steps of the discriminator, expert pairs
   against the rollout's pairs (:class:`~ilcourse.learners.discriminator.Discriminator`;
   convention :math:`D = P(\\text{expert} \\mid s, a)`);
3. **reward** (the hook): the implicit reward :math:`\\tilde r(s, a)` of the rollout's pairs,
   read from the discriminator, optionally centred and scaled per rollout;
4. **improve** (PPO's loop): one PPO update on that reward.

At the game's equilibrium the learner's state-action distribution equals the expert's
and :math:`D = 1/2` everywhere. ``frozen=True`` skips step 2: the control experiment of
the chapter, in which any learning can only come from the reward's built-in bias (the
untrained discriminator says :math:`D = 1/2` everywhere).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from .._validation import (
    as_finite_array,
    check_choice,
    check_index_array,
    check_int,
    check_nonempty,
    check_optional_int,
    check_real,
)
from ..data import as_demonstrations, state_distance
from ..nets import NeuralPolicy, check_finite_parameters, torch_threads
from ..rl.ppo import ActorCritic, PPOConfig, Rollout, check_loop_settings, start_run, train
from ..seeding import Seed, as_int, generator, spawn
from .discriminator import REWARD_FORMS, Discriminator
from .neural_bc import fit_neural_bc


@dataclass
class GailResult:
    """GAIL's result: the greedy ``policy`` of the trained actor, the per-round ``history``,
    the actor-critic ``model`` and the ``discriminator``.

    Each history row: ``steps`` (environment steps so far), ``return`` (mean true return
    of the episodes that ended in the round, NaN if none did), ``d_loss``,
    ``d_acc_expert``, ``d_acc_learner``, ``reward_mean`` and ``absorbing_reward`` (the
    discriminator's, before any centring or scaling), ``state_distance``
    (:func:`~ilcourse.data.state_distance` from the round's states to the expert's, in units
    of the spread of the expert's and the first round's states, fixed for the whole run),
    and PPO's losses (:func:`~ilcourse.rl.ppo.ppo_update`).
    """

    policy: NeuralPolicy
    history: list
    model: ActorCritic
    discriminator: Discriminator


def _training_reward(
    raw: np.ndarray, r_abs: float, center: bool, normalize: bool
) -> tuple[np.ndarray, float]:
    """The rollout's rewards and the absorbing reward as PPO receives them: centred and scaled
    if asked (both by the same amounts)."""
    shift = raw.mean() if center else 0.0
    scale = raw.std() if normalize and raw.std() > 1e-6 else 1.0  # a constant reward stays
    return (raw - shift) / scale, (r_abs - shift) / scale


def gail_reward(
    batch: Rollout,
    disc: Discriminator,
    expert: tuple[np.ndarray, np.ndarray],
    rng: np.random.Generator,
    *,
    gamma: float,
    reward_form: str,
    absorbing: bool,
    center: bool,
    normalize_reward: bool,
    expert_terminations: int,
    d_updates: int,
    d_batch: int,
) -> tuple[Rollout, np.ndarray, dict]:
    """GAIL's reward hook in PPO's loop: train the discriminator on the rollout ``batch``,
    then reward the batch's pairs by it.

    Returns the batch as PPO should see it (terminations turned into absorbing-state
    truncations if ``absorbing``), the rewards PPO learns from, and the round's statistics:
    the discriminator's (:meth:`~ilcourse.learners.discriminator.Discriminator.update`) and
    its mean raw reward and absorbing reward (before centring or scaling).
    """
    obs, actions = batch.pairs()
    disc.observe(obs)
    d_stats = disc.update(  # 2. discriminate: expert pairs 1, the rollout's 0
        expert,
        (obs, actions),
        d_updates,
        d_batch,
        rng,
        absorbing=(expert_terminations, int(batch.terminated.sum())) if absorbing else (0, 0),
    )
    raw = disc.reward(obs, actions, reward_form).reshape(batch.actions.shape)  # 3. reward
    raw_abs = disc.absorbing_reward(reward_form)
    reward, r_abs = _training_reward(raw, raw_abs, center, normalize_reward)
    if absorbing:  # a terminated episode stays in the absorbing state, earning r_abs each step
        batch = replace(
            batch,
            terminated=np.zeros_like(batch.terminated),
            truncated=np.maximum(batch.truncated, batch.terminated),
            next_values=np.where(batch.terminated > 0, r_abs / (1 - gamma), batch.next_values),
        )
    stats = {**d_stats, "reward_mean": float(raw.mean()), "absorbing_reward": raw_abs}
    return batch, reward, stats


@torch_threads(1)
def gail(
    demos,
    env_id: str,
    *,
    total_steps: int,
    seed: Seed = 0,
    reward_form: str = "logit",
    absorbing: bool = True,
    center: bool = False,
    normalize_reward: bool = True,
    expert_terminations: int | None = None,
    d_updates: int = 8,
    d_batch: int = 128,
    frozen: bool = False,
    bc_epochs: int = 0,
    config: PPOConfig | None = None,
    d_lr: float = 3e-4,
    grad_penalty: float = 0.0,
    d_ent_coef: float = 0.0,
    max_episode_steps: int | None = None,
    callback: Callable[[NeuralPolicy, dict], bool] | None = None,
) -> GailResult:
    """Imitate the expert's demonstrations ``demos`` on ``env_id`` with GAIL.

    Parameters
    ----------
    demos : Demonstrations, or anything :func:`~ilcourse.data.as_demonstrations` accepts
        The expert's (state, action) pairs (possibly subsampled, as in Ho & Ermon): states
        of shape (d,), integer actions. GAIL scores pairs; it ignores next states.
    env_id : str
        A Gymnasium environment with a discrete action space.
    total_steps : int
        Environment steps to run (a multiple of ``config.n_envs * config.n_steps``).
    seed : int or numpy.random.SeedSequence
        Split (:func:`~ilcourse.seeding.spawn`) into the random seeds of PPO's run
        (:func:`~ilcourse.rl.ppo.start_run`), of the discriminator's minibatches and of the
        warm start.
    reward_form : {"gail", "log_d", "logit"}
        The implicit reward (see :mod:`~ilcourse.learners.discriminator`).
    absorbing : bool
        Value terminations by the absorbing state's learned reward (the default, unbiased
        set-up); otherwise a termination is worth 0, as in plain RL.
    center : bool
        Subtract each rollout's mean reward (removes a constant survival bonus or cost).
    normalize_reward : bool
        Divide each rollout's rewards (and the absorbing reward) by their standard deviation:
        the discriminator's scale drifts as it trains, and the critic would chase it. The
        sign, and so any bias, is unchanged.
    expert_terminations : int, optional
        How many of the expert's trajectories terminated (reached the absorbing state);
        default: the demonstrations' trajectories marked ``terminated``.
    d_updates, d_batch : int
        Discriminator minibatch steps per rollout, and their size per side.
    frozen : bool
        Never train the discriminator (the control).
    bc_epochs : int
        Warm-start the policy by behavioural cloning for this many epochs (0: off).
    config : PPOConfig, optional
        The policy step's settings (default ``PPOConfig()``). Its ``ent_coef`` is the weight
        :math:`\\lambda` of the policy's entropy in GAIL's objective, 0 by default.
    d_lr, grad_penalty, d_ent_coef : float
        The discriminator's step size, gradient penalty and entropy bonus (see
        :class:`~ilcourse.learners.discriminator.Discriminator`).
    max_episode_steps : int, optional
        Time limit of the environment (default: its registered one).
    callback : callable, optional
        Called after every round as ``callback(policy, row)`` with the current greedy policy
        and the round's history row; returning True stops the run (the benchmark uses it
        to stop at the expert's level).

    Raises
    ------
    TypeError, ValueError
        Before any training: if ``demos`` holds NaN or infinite values, states that are not
        vectors of the environment's observation width, or actions that are not the
        environment's; if ``reward_form`` is unknown; if ``total_steps``, ``d_updates`` or
        ``d_batch`` is not a positive integer, ``bc_epochs`` or ``expert_terminations``
        negative, ``d_lr`` not positive or ``grad_penalty`` or ``d_ent_coef`` negative; and
        as :func:`~ilcourse.rl.ppo.start_run` for ``env_id``, ``config`` and
        ``max_episode_steps``.
    FloatingPointError
        If the policy's or the discriminator's loss (or a parameter) becomes NaN or infinite.
    """
    data = as_demonstrations(demos)
    expert_obs = np.asarray(data.states, dtype=np.float32)
    as_finite_array(data.actions, "demos actions")
    expert_actions = np.asarray(data.actions, dtype=np.int64)
    if expert_obs.ndim != 2 or expert_actions.ndim != 1:
        raise ValueError(
            "demos must hold vector states and integer actions, got states of shape "
            f"{expert_obs.shape} and actions of shape {expert_actions.shape}"
        )
    check_nonempty(expert_actions, "demos", "(state, action) pair")
    as_finite_array(expert_obs, "demos states")
    check_choice(reward_form, "reward_form", REWARD_FORMS)
    check_loop_settings(total_steps, callback)
    check_optional_int(expert_terminations, "expert_terminations", minimum=0)
    check_int(d_updates, "d_updates")
    check_int(d_batch, "d_batch")
    check_int(bc_epochs, "bc_epochs", minimum=0)
    check_real(d_lr, "d_lr", low=0.0, low_open=True)
    check_real(grad_penalty, "grad_penalty", low=0.0)
    check_real(d_ent_coef, "d_ent_coef", low=0.0)
    if expert_terminations is None:
        expert_terminations = sum(t.terminated for t in data)
    config = config or PPOConfig()
    ppo_seed, disc_seed, bc_seed = spawn(seed, 3)
    run = start_run(env_id, config, ppo_seed, max_episode_steps)
    _check_expert_fits(data.actions, expert_obs, run)
    n_actions = int(run.envs.single_action_space.n)
    if bc_epochs:
        net = fit_neural_bc(
            data, n_actions=n_actions, hidden=config.hidden, epochs=bc_epochs, seed=as_int(bc_seed)
        ).policy.net  # Sequential(Standardizer, mlp)
        run.model.standardizer.load_state_dict(net[0].state_dict())
        run.model.actor.load_state_dict(net[1].state_dict())
    disc = Discriminator(
        expert_obs.shape[1],
        n_actions,
        config.hidden,
        lr=d_lr,
        grad_penalty=grad_penalty,
        ent_coef=d_ent_coef,
    )
    disc.observe(expert_obs)
    rng, unit = generator(disc_seed), None
    settings = dict(
        gamma=config.gamma,
        reward_form=reward_form,
        absorbing=absorbing,
        center=center,
        normalize_reward=normalize_reward,
        expert_terminations=expert_terminations,
        d_updates=0 if frozen else d_updates,
        d_batch=d_batch,
    )

    def reward(batch: Rollout) -> tuple[Rollout, np.ndarray, dict]:
        nonlocal unit
        batch, rewards, stats = gail_reward(
            batch, disc, (expert_obs, expert_actions), rng, **settings
        )
        obs = batch.pairs()[0]
        if unit is None:  # the state distance's unit: the expert's and the first round's states
            unit = np.maximum(np.concatenate([expert_obs, obs]).std(axis=0), 1e-6)
        return batch, rewards, {**stats, "state_distance": state_distance(obs, expert_obs, unit)}

    history = train(run, config, total_steps, reward, callback, learner="gail")
    check_finite_parameters(disc.parameters(), "the GAIL discriminator", history[-1]["steps"])
    return GailResult(run.model.policy(), history, run.model, disc)


def _check_expert_fits(actions, expert_obs: np.ndarray, run) -> None:
    """Check that the expert's states and actions are the environment's (width, action range)."""
    width = run.envs.single_observation_space.shape[0]
    if expert_obs.shape[1] != width:
        raise ValueError(
            f"demos states have {expert_obs.shape[1]} features, the environment's "
            f"observations {width}"
        )
    check_index_array(actions, "demos actions", int(run.envs.single_action_space.n))
