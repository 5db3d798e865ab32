"""Issue 18, the neural part: every public entry point of the networks, the chunk learners,
GAIL, PPO, their experts and their environments rejects bad input with an error that names
the argument, before any training; a training run that diverges stops with an error naming
the learner and the step instead of returning a broken model.

Each case is (id, call, error type, pattern the message must contain). The data are a few
hand-made pairs; the calls that get past validation train for one or two steps.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from torch import nn

from ilcourse.data import Demonstrations, Trajectory
from ilcourse.envs.obstacle import ObstacleEnv, ObstacleSpec
from ilcourse.envs.track import TrackEnv, TrackSpec, simulate_track
from ilcourse.experts.classic_control import (
    classic_control_expert,
    expert_demonstrations,
    subsample,
)
from ilcourse.experts.obstacle import obstacle_action, obstacle_demonstrations
from ilcourse.experts.track import TrackExpert
from ilcourse.learners.act import fit_act
from ilcourse.learners.action_chunks import (
    ChunkPolicy,
    chunk_dataset,
    ensemble_weights,
    fit_chunk_regressor,
)
from ilcourse.learners.diffusion_policy import fit_diffusion_policy
from ilcourse.learners.discriminator import Discriminator, implicit_reward
from ilcourse.learners.gail import gail
from ilcourse.learners.neural_bc import fit_neural_bc
from ilcourse.nets import NeuralPolicy, Standardizer, check_finite_parameters, mlp
from ilcourse.policies import FunctionPolicy
from ilcourse.rl.ppo import PPOConfig, ppo
from ilcourse.tasks.obstacle import train_learner

RNG = np.random.default_rng(18)
STATES = RNG.uniform(-1, 1, (6, 2)).astype(np.float32)
MOVES = RNG.uniform(-1, 1, (6, 2)).astype(np.float32)  # continuous actions in [-1, 1]
LABELS = np.array([0, 1, 2, 0, 1, 2])  # discrete actions
CART = RNG.normal(0.0, 0.05, (8, 4)).astype(np.float32)  # CartPole-like states
PUSH = (CART[:, 2] > 0).astype(np.int64)
SMALL_PPO = {"n_envs": 1, "n_steps": 16, "n_epochs": 1, "minibatch_size": 16}


def demos(states=STATES, actions=MOVES) -> Demonstrations:
    """One trajectory of (state, action) pairs."""
    return Demonstrations([Trajectory(np.asarray(states), np.asarray(actions), None)])


def spoiled(array, value, index=(0, 0)):
    """A copy of ``array`` with one entry replaced by ``value`` (NaN, inf)."""
    out = np.array(array, dtype=float)
    out[index] = value
    return out


EMPTY = Demonstrations([])
NAN_STATES, INF_STATES = spoiled(STATES, np.nan), spoiled(STATES, np.inf)
NAN_MOVES, INF_MOVES = spoiled(MOVES, np.nan), spoiled(MOVES, -np.inf)
CHUNKS = {"obs_horizon": 2, "pred_horizon": 4}
DP = CHUNKS | {"execute": 2, "K": 2, "hidden": 8, "steps": 1, "batch_size": 4}
ACT = CHUNKS | {"latent": 2, "steps": 1, "batch_size": 4}


def bc(data=None, **kw):
    return fit_neural_bc(demos(STATES, LABELS) if data is None else data, epochs=1, **kw)


def dp(data=None, **kw):
    return fit_diffusion_policy(demos() if data is None else data, **(DP | kw))


def act(data=None, **kw):
    return fit_act(demos() if data is None else data, **(ACT | kw))


def regressor(data=None, **kw):
    return fit_chunk_regressor(demos() if data is None else data, **(CHUNKS | {"epochs": 1} | kw))


def run_gail(data=None, **kw):
    kw.setdefault("config", PPOConfig(**SMALL_PPO))
    kw.setdefault("total_steps", 16)
    return gail(demos(CART, PUSH) if data is None else data, "CartPole-v1", **kw)


def run_ppo(env_id="CartPole-v1", **kw):
    kw.setdefault("config", PPOConfig(**SMALL_PPO))
    kw.setdefault("total_steps", 16)
    return ppo(env_id, **kw)


def predict(windows, rng):
    return np.zeros((len(windows), 4, 2))


def neural_policy(**kw) -> NeuralPolicy:
    net = nn.Sequential(Standardizer.identity(2), mlp(2, 3, (4,)))
    return NeuralPolicy(**({"net": net, "discrete": True} | kw))


NEURAL_BC = [
    ("nan-states", lambda: bc(demos(NAN_STATES, LABELS)), ValueError, r"demos states"),
    ("inf-states", lambda: bc(demos(INF_STATES, LABELS)), ValueError, r"demos states"),
    ("nan-actions", lambda: bc(demos(STATES, NAN_MOVES), loss="mse"), ValueError, r"demos"),
    ("inf-actions", lambda: bc(demos(STATES, INF_MOVES), loss="gaussian"), ValueError, r"demos"),
    ("inf-labels", lambda: bc(demos(STATES, spoiled(LABELS, np.inf, 0))), ValueError, r"demos"),
    ("empty", lambda: bc(EMPTY), ValueError, r"demos"),
    ("empty-pairs", lambda: bc((np.zeros((0, 2)), np.zeros(0))), ValueError, r"demos"),
    ("ragged", lambda: bc((np.zeros((3, 2)), np.zeros(4, int))), ValueError, r"demos"),
    ("scalar-states", lambda: bc(demos(np.zeros(6), LABELS)), ValueError, r"demos states"),
    ("label-too-big", lambda: bc(n_actions=2), ValueError, r"demos actions.*n_actions"),
    (
        "epochs-negative",
        lambda: fit_neural_bc(demos(STATES, LABELS), epochs=-1),
        ValueError,
        r"epochs",
    ),
    ("epochs-zero", lambda: fit_neural_bc(demos(STATES, LABELS), epochs=0), ValueError, r"epochs"),
    (
        "epochs-float",
        lambda: fit_neural_bc(demos(STATES, LABELS), epochs=2.5),
        TypeError,
        r"epochs",
    ),
    ("batch-size-zero", lambda: bc(batch_size=0), ValueError, r"batch_size"),
    ("lr-string", lambda: bc(lr="0.1"), TypeError, r"lr"),
    ("lr-zero", lambda: bc(lr=0.0), ValueError, r"lr"),
    ("lr-nan", lambda: bc(lr=np.nan), ValueError, r"lr"),
    ("weight-decay-negative", lambda: bc(weight_decay=-1e-3), ValueError, r"weight_decay"),
    ("val-fraction-one", lambda: bc(val_fraction=1.0), ValueError, r"val_fraction"),
    ("val-fraction-negative", lambda: bc(val_fraction=-0.1), ValueError, r"val_fraction"),
    (
        "val-fraction-takes-all",
        lambda: bc(demos(STATES[:1], LABELS[:1]), val_fraction=0.9),
        ValueError,
        r"val_fraction",
    ),
    ("loss-unknown", lambda: bc(loss="hinge"), ValueError, r"loss"),
    ("n-actions-zero", lambda: bc(n_actions=0), ValueError, r"n_actions"),
    ("n-actions-float", lambda: bc(n_actions=3.0), TypeError, r"n_actions"),
    ("hidden-zero-width", lambda: bc(hidden=(8, 0)), ValueError, r"hidden"),
    ("hidden-not-a-tuple", lambda: bc(hidden=64), TypeError, r"hidden"),
]

DIFFUSION = [
    ("nan-states", lambda: dp(demos(NAN_STATES, MOVES)), ValueError, r"demos"),
    ("inf-actions", lambda: dp(demos(STATES, INF_MOVES)), ValueError, r"demos"),
    ("empty", lambda: dp(EMPTY), ValueError, r"demos"),
    ("actions-beyond-one", lambda: dp(demos(STATES, 3 * MOVES)), ValueError, r"demos"),
    ("steps-zero", lambda: dp(steps=0), ValueError, r"steps"),
    ("steps-float", lambda: dp(steps=2.5), TypeError, r"steps"),
    ("batch-size-zero", lambda: dp(batch_size=0), ValueError, r"batch_size"),
    ("hidden-zero", lambda: dp(hidden=0), ValueError, r"hidden"),
    ("K-zero", lambda: dp(K=0), ValueError, r"K"),
    ("lr-negative", lambda: dp(lr=-1e-3), ValueError, r"lr"),
    ("lr-string", lambda: dp(lr="0.1"), TypeError, r"lr"),
    ("ema-decay-one", lambda: dp(ema_decay=1.0), ValueError, r"ema_decay"),
    ("ema-decay-negative", lambda: dp(ema_decay=-0.1), ValueError, r"ema_decay"),
    ("pred-horizon-zero", lambda: dp(pred_horizon=0), ValueError, r"pred_horizon"),
    ("obs-horizon-zero", lambda: dp(obs_horizon=0), ValueError, r"obs_horizon"),
    ("execute-zero", lambda: dp(execute=0), ValueError, r"execute"),
    ("execute-none", lambda: dp(execute=None), TypeError, r"execute"),
]

ACT_CASES = [
    ("nan-states", lambda: act(demos(NAN_STATES, MOVES)), ValueError, r"demos"),
    ("nan-actions", lambda: act(demos(STATES, NAN_MOVES)), ValueError, r"demos"),
    ("empty", lambda: act(EMPTY), ValueError, r"demos"),
    ("kl-weight-negative", lambda: act(kl_weight=-1.0), ValueError, r"kl_weight"),
    ("steps-zero", lambda: act(steps=0), ValueError, r"steps"),
    ("batch-size-zero", lambda: act(batch_size=0), ValueError, r"batch_size"),
    ("latent-zero", lambda: act(latent=0), ValueError, r"latent"),
    ("layers-float", lambda: act(layers=1.5), TypeError, r"layers"),
    ("lr-zero", lambda: act(lr=0), ValueError, r"lr"),
    ("pred-horizon-zero", lambda: act(pred_horizon=0), ValueError, r"pred_horizon"),
    ("ensemble-m-negative", lambda: act(ensemble_m=-0.1), ValueError, r"ensemble_m"),
    ("ensemble-m-string", lambda: act(ensemble_m="0.1"), TypeError, r"ensemble_m"),
    ("both-modes", lambda: act(execute=2), ValueError, r"execute"),
    ("execute-negative", lambda: act(ensemble_m=None, execute=-1), ValueError, r"execute"),
]

CHUNK_CASES = [
    ("regressor-nan", lambda: regressor(demos(NAN_STATES, MOVES)), ValueError, r"demos"),
    ("regressor-empty", lambda: regressor(EMPTY), ValueError, r"demos"),
    ("regressor-epochs-zero", lambda: regressor(epochs=0), ValueError, r"epochs"),
    ("regressor-pred-horizon-zero", lambda: regressor(pred_horizon=0), ValueError, r"pred_horizon"),
    ("regressor-obs-horizon-float", lambda: regressor(obs_horizon=2.5), TypeError, r"obs_horizon"),
    ("regressor-execute-zero", lambda: regressor(execute=0), ValueError, r"execute"),
    ("regressor-no-mode", lambda: regressor(execute=None), ValueError, r"execute"),
    ("dataset-inf-states", lambda: chunk_dataset(demos(INF_STATES, MOVES)), ValueError, r"demos"),
    (
        "dataset-scalar-actions",
        lambda: chunk_dataset(demos(STATES, LABELS)),
        ValueError,
        r"demos actions",
    ),
    ("dataset-empty", lambda: chunk_dataset(EMPTY), ValueError, r"demos"),
    (
        "dataset-horizon-string",
        lambda: chunk_dataset(demos(), pred_horizon="16"),
        TypeError,
        r"pred_horizon",
    ),
    (
        "policy-obs-horizon-zero",
        lambda: ChunkPolicy(predict, obs_horizon=0, execute=2),
        ValueError,
        r"obs_horizon",
    ),
    (
        "policy-obs-horizon-float",
        lambda: ChunkPolicy(predict, obs_horizon=1.5, execute=2),
        TypeError,
        r"obs_horizon",
    ),
    ("policy-execute-zero", lambda: ChunkPolicy(predict, execute=0), ValueError, r"execute"),
    ("policy-execute-float", lambda: ChunkPolicy(predict, execute=2.5), TypeError, r"execute"),
    (
        "policy-ensemble-m-negative",
        lambda: ChunkPolicy(predict, ensemble_m=-1.0),
        ValueError,
        r"ensemble_m",
    ),
    (
        "policy-ensemble-m-nan",
        lambda: ChunkPolicy(predict, ensemble_m=np.nan),
        ValueError,
        r"ensemble_m",
    ),
    ("policy-no-mode", lambda: ChunkPolicy(predict), ValueError, r"execute"),
    ("policy-predict-not-callable", lambda: ChunkPolicy("model", execute=2), TypeError, r"predict"),
    ("weights-n-zero", lambda: ensemble_weights(0), ValueError, r"\bn\b"),
    ("weights-n-float", lambda: ensemble_weights(2.5), TypeError, r"\bn\b"),
    ("weights-m-negative", lambda: ensemble_weights(3, m=-0.1), ValueError, r"\bm\b"),
    ("weights-m-inf", lambda: ensemble_weights(3, m=np.inf), ValueError, r"\bm\b"),
    ("task-method-unknown", lambda: train_learner("ppo", demos(), 0), ValueError, r"method"),
]

GAIL_CASES = [
    ("total-steps-negative", lambda: run_gail(total_steps=-5), ValueError, r"total_steps"),
    ("total-steps-zero", lambda: run_gail(total_steps=0), ValueError, r"total_steps"),
    ("total-steps-float", lambda: run_gail(total_steps=16.0), TypeError, r"total_steps"),
    ("states-wrong-width", lambda: run_gail(demos(CART[:, :3], PUSH)), ValueError, r"demos"),
    ("states-nan", lambda: run_gail(demos(spoiled(CART, np.nan), PUSH)), ValueError, r"demos"),
    ("states-inf", lambda: run_gail(demos(spoiled(CART, np.inf), PUSH)), ValueError, r"demos"),
    ("actions-nan", lambda: run_gail(demos(CART, spoiled(PUSH, np.nan, 0))), ValueError, r"demos"),
    ("actions-out-of-range", lambda: run_gail(demos(CART, PUSH + 2)), ValueError, r"demos actions"),
    ("empty", lambda: run_gail(demos(CART[:0], PUSH[:0])), ValueError, r"demos"),
    ("reward-form-unknown", lambda: run_gail(reward_form="wgan"), ValueError, r"reward_form"),
    ("d-updates-zero", lambda: run_gail(d_updates=0), ValueError, r"d_updates"),
    ("d-batch-zero", lambda: run_gail(d_batch=0), ValueError, r"d_batch"),
    ("bc-epochs-negative", lambda: run_gail(bc_epochs=-1), ValueError, r"bc_epochs"),
    (
        "expert-terminations-negative",
        lambda: run_gail(expert_terminations=-1),
        ValueError,
        r"expert_terminations",
    ),
    ("d-lr-zero", lambda: run_gail(d_lr=0.0), ValueError, r"d_lr"),
    ("grad-penalty-negative", lambda: run_gail(grad_penalty=-1.0), ValueError, r"grad_penalty"),
    ("d-ent-coef-nan", lambda: run_gail(d_ent_coef=np.nan), ValueError, r"d_ent_coef"),
    ("config-not-a-config", lambda: run_gail(config={"lr": 1e-3}), TypeError, r"config"),
    (
        "max-episode-steps-zero",
        lambda: run_gail(max_episode_steps=0),
        ValueError,
        r"max_episode_steps",
    ),
    ("callback-not-callable", lambda: run_gail(callback=True), TypeError, r"callback"),
    (
        "continuous-actions-env",
        lambda: gail(demos(CART[:, :3], PUSH), "Pendulum-v1", total_steps=16),
        ValueError,
        r"env_id",
    ),
]

PPO_CASES = [
    ("total-steps-negative", lambda: run_ppo(total_steps=-5), ValueError, r"total_steps"),
    ("total-steps-string", lambda: run_ppo(total_steps="16"), TypeError, r"total_steps"),
    ("continuous-actions-env", lambda: run_ppo("Pendulum-v1"), ValueError, r"env_id"),
    ("config-not-a-config", lambda: run_ppo(config="fast"), TypeError, r"config"),
    ("reward-not-callable", lambda: run_ppo(reward=1.0), TypeError, r"reward"),
    ("model-not-a-model", lambda: run_ppo(model=nn.Linear(4, 2)), TypeError, r"model"),
    ("n-envs-zero", lambda: PPOConfig(n_envs=0), ValueError, r"n_envs"),
    ("n-steps-negative", lambda: PPOConfig(n_steps=-1), ValueError, r"n_steps"),
    ("n-epochs-float", lambda: PPOConfig(n_epochs=2.5), TypeError, r"n_epochs"),
    ("minibatch-size-zero", lambda: PPOConfig(minibatch_size=0), ValueError, r"minibatch_size"),
    ("gamma-above-one", lambda: PPOConfig(gamma=1.5), ValueError, r"gamma"),
    ("gamma-zero", lambda: PPOConfig(gamma=0.0), ValueError, r"gamma"),
    ("gamma-string", lambda: PPOConfig(gamma="0.9"), TypeError, r"gamma"),
    ("gae-lambda-above-one", lambda: PPOConfig(gae_lambda=1.1), ValueError, r"gae_lambda"),
    ("clip-zero", lambda: PPOConfig(clip=0.0), ValueError, r"clip"),
    ("lr-zero", lambda: PPOConfig(lr=0.0), ValueError, r"lr"),
    ("lr-nan", lambda: PPOConfig(lr=np.nan), ValueError, r"lr"),
    ("ent-coef-negative", lambda: PPOConfig(ent_coef=-0.1), ValueError, r"ent_coef"),
    ("vf-coef-negative", lambda: PPOConfig(vf_coef=-0.5), ValueError, r"vf_coef"),
    ("max-grad-norm-zero", lambda: PPOConfig(max_grad_norm=0), ValueError, r"max_grad_norm"),
]

DISCRIMINATOR_CASES = [
    ("obs-dim-zero", lambda: Discriminator(0, 2), ValueError, r"obs_dim"),
    ("obs-dim-float", lambda: Discriminator(2.5, 2), TypeError, r"obs_dim"),
    ("n-actions-negative", lambda: Discriminator(4, -1), ValueError, r"n_actions"),
    ("lr-zero", lambda: Discriminator(4, 2, lr=0.0), ValueError, r"lr"),
    (
        "grad-penalty-negative",
        lambda: Discriminator(4, 2, grad_penalty=-1),
        ValueError,
        r"grad_penalty",
    ),
    ("ent-coef-inf", lambda: Discriminator(4, 2, ent_coef=np.inf), ValueError, r"ent_coef"),
    ("hidden-zero-width", lambda: Discriminator(4, 2, hidden=(0,)), ValueError, r"hidden"),
    ("reward-form-unknown", lambda: implicit_reward(np.zeros(3), form="wgan"), ValueError, r"form"),
    ("reward-nan-logit", lambda: implicit_reward(np.array([0.0, np.nan])), ValueError, r"logits"),
    (
        "reward-inf-logit",
        lambda: implicit_reward(np.array([np.inf]), form="gail"),
        ValueError,
        r"logits",
    ),
]

EXPERT_CASES = [
    ("expert-unknown-env", lambda: classic_control_expert("Pendulum-v1"), ValueError, r"env_id"),
    (
        "expert-env-not-a-string",
        lambda: classic_control_expert(["CartPole-v1"]),
        TypeError,
        r"env_id",
    ),
    (
        "demonstrations-unknown-env",
        lambda: expert_demonstrations("Foo-v0", 1),
        ValueError,
        r"env_id",
    ),
    (
        "demonstrations-zero",
        lambda: expert_demonstrations("CartPole-v1", 0),
        ValueError,
        r"n_trajectories",
    ),
    (
        "demonstrations-float",
        lambda: expert_demonstrations("CartPole-v1", 1.5),
        TypeError,
        r"n_trajectories",
    ),
    ("subsample-every-zero", lambda: subsample(demos(CART, PUSH), 0), ValueError, r"every"),
    ("subsample-every-float", lambda: subsample(demos(CART, PUSH), 2.5), TypeError, r"every"),
    ("subsample-empty", lambda: subsample([], 2), ValueError, r"demos"),
    ("obstacle-demos-zero", lambda: obstacle_demonstrations(0), ValueError, r"n_episodes"),
    ("obstacle-demos-string", lambda: obstacle_demonstrations("2"), TypeError, r"n_episodes"),
    (
        "obstacle-demos-spec",
        lambda: obstacle_demonstrations(1, spec=TrackSpec()),
        TypeError,
        r"spec",
    ),
    ("track-expert-spec", lambda: TrackExpert(ObstacleSpec()), TypeError, r"spec"),
    (
        "obstacle-action-nan",
        lambda: obstacle_action(np.array([np.nan, 0.0]), 1),
        ValueError,
        r"obs",
    ),
    ("obstacle-action-shape", lambda: obstacle_action(np.zeros(3), 1), ValueError, r"obs"),
]

ENV_CASES = [
    ("obstacle-radius-zero", lambda: ObstacleSpec(radius=0.0), ValueError, r"radius"),
    ("obstacle-speed-negative", lambda: ObstacleSpec(max_speed=-0.1), ValueError, r"max_speed"),
    (
        "obstacle-goal-radius-string",
        lambda: ObstacleSpec(goal_radius="0.1"),
        TypeError,
        r"goal_radius",
    ),
    ("obstacle-arena-inf", lambda: ObstacleSpec(arena=np.inf), ValueError, r"arena"),
    (
        "obstacle-spread-negative",
        lambda: ObstacleSpec(start_spread=-0.1),
        ValueError,
        r"start_spread",
    ),
    (
        "obstacle-steps-zero",
        lambda: ObstacleSpec(max_episode_steps=0),
        ValueError,
        r"max_episode_steps",
    ),
    (
        "obstacle-steps-float",
        lambda: ObstacleSpec(max_episode_steps=50.0),
        TypeError,
        r"max_episode_steps",
    ),
    ("obstacle-start-nan", lambda: ObstacleSpec(start=(np.nan, -1.0)), ValueError, r"start"),
    ("obstacle-goal-3d", lambda: ObstacleSpec(goal=(0.0, 1.0, 0.0)), ValueError, r"goal"),
    ("obstacle-env-spec", lambda: ObstacleEnv(TrackSpec()), TypeError, r"spec"),
    (
        "obstacle-env-nan-action",
        lambda: _stepped(ObstacleEnv(), [np.nan, 0.0]),
        ValueError,
        r"action",
    ),
    ("track-horizon-zero", lambda: TrackSpec(horizon=0), ValueError, r"horizon"),
    ("track-horizon-float", lambda: TrackSpec(horizon=2.5), TypeError, r"horizon"),
    ("track-period-zero", lambda: TrackSpec(period=0.0), ValueError, r"period"),
    ("track-step-negative", lambda: TrackSpec(step=-0.25), ValueError, r"step"),
    ("track-noise-negative", lambda: TrackSpec(noise=-0.05), ValueError, r"noise"),
    ("track-x-max-zero", lambda: TrackSpec(x_max=0.0), ValueError, r"x_max"),
    ("track-amplitude-nan", lambda: TrackSpec(amplitude=np.nan), ValueError, r"amplitude"),
    ("track-env-spread-negative", lambda: TrackEnv(start_spread=-1.0), ValueError, r"start_spread"),
    ("track-env-spread-nan", lambda: TrackEnv(start_spread=np.nan), ValueError, r"start_spread"),
    ("track-env-spec", lambda: TrackEnv(ObstacleSpec()), TypeError, r"spec"),
    ("track-env-action-1.7", lambda: _stepped(TrackEnv(), 1.7), ValueError, r"action"),
    ("track-env-action-3", lambda: _stepped(TrackEnv(), 3), ValueError, r"action"),
    (
        "track-env-steering-nan",
        lambda: _stepped(TrackEnv(continuous=True), [np.nan]),
        ValueError,
        r"action",
    ),
    (
        "track-env-start-nan",
        lambda: TrackEnv().reset(options={"x": np.nan}),
        ValueError,
        r"options\['x'\]",
    ),
    (
        "simulate-zero-episodes",
        lambda: simulate_track(TrackSpec(), lambda o: 1, 0),
        ValueError,
        r"n_episodes",
    ),
    (
        "simulate-float-episodes",
        lambda: simulate_track(TrackSpec(), lambda o: 1, 2.5),
        TypeError,
        r"n_episodes",
    ),
    ("simulate-no-spec", lambda: simulate_track(None, lambda o: 1, 2), TypeError, r"spec"),
    (
        "simulate-spread-negative",
        lambda: simulate_track(TrackSpec(), lambda o: 1, 2, -0.1),
        ValueError,
        r"start_spread",
    ),
    (
        "simulate-start-nan",
        lambda: simulate_track(TrackSpec(), lambda o: 1, 2, start_x=np.nan),
        ValueError,
        r"start_x",
    ),
    (
        "simulate-action-1.7",
        lambda: simulate_track(TrackSpec(horizon=2), _constant(1.7), 2),
        ValueError,
        r"actions",
    ),
    (
        "simulate-steering-nan",
        lambda: simulate_track(TrackSpec(horizon=2), _steer_nan(), 2),
        ValueError,
        r"actions",
    ),
]

NET_CASES = [
    ("mlp-n-in-zero", lambda: mlp(0, 2), ValueError, r"n_in"),
    ("mlp-n-out-float", lambda: mlp(2, 2.5), TypeError, r"n_out"),
    ("mlp-hidden-zero-width", lambda: mlp(2, 2, (64, 0)), ValueError, r"hidden"),
    ("mlp-hidden-string", lambda: mlp(2, 2, "64"), TypeError, r"hidden"),
    ("standardizer-std-zero", lambda: Standardizer([0.0, 0.0], [1.0, 0.0]), ValueError, r"std"),
    ("standardizer-mean-nan", lambda: Standardizer([np.nan, 0.0], [1.0, 1.0]), ValueError, r"mean"),
    ("standardizer-std-inf", lambda: Standardizer([0.0], [np.inf]), ValueError, r"std"),
    ("standardizer-shapes", lambda: Standardizer([0.0, 0.0], [1.0]), ValueError, r"mean and std"),
    ("standardizer-fit-nan", lambda: Standardizer.fit(NAN_STATES), ValueError, r"\bx\b"),
    ("standardizer-fit-empty", lambda: Standardizer.fit(np.zeros((0, 2))), ValueError, r"\bx\b"),
    ("standardizer-identity-zero", lambda: Standardizer.identity(0), ValueError, r"dim"),
    ("policy-net-not-a-module", lambda: neural_policy(net=lambda x: x), TypeError, r"net"),
    ("policy-discrete-string", lambda: neural_policy(discrete="yes"), TypeError, r"discrete"),
    ("policy-greedy-none", lambda: neural_policy(greedy=None), TypeError, r"greedy"),
    (
        "policy-log-std-nan",
        lambda: neural_policy(discrete=False, log_std=np.array([np.nan])),
        ValueError,
        r"log_std",
    ),
    ("policy-obs-nan", lambda: neural_policy().act(np.array([np.nan, 0.0])), ValueError, r"obs"),
    ("policy-obs-width", lambda: neural_policy().predict(np.zeros((3, 4))), ValueError, r"obs"),
]


def _stepped(env, action):
    env.reset(seed=0)
    return env.step(action)


def _constant(action):
    return FunctionPolicy(lambda obs: action)


def _steer_nan():
    class SteerNaN(FunctionPolicy):
        def act_batch(self, obs, rng=None):
            return np.full((len(obs), 1), np.nan)

    return SteerNaN(lambda obs: np.nan)


CASES = [
    pytest.param(call, error, pattern, id=f"{group}-{name}")
    for group, cases in {
        "neural_bc": NEURAL_BC,
        "diffusion": DIFFUSION,
        "act": ACT_CASES,
        "chunks": CHUNK_CASES,
        "gail": GAIL_CASES,
        "ppo": PPO_CASES,
        "discriminator": DISCRIMINATOR_CASES,
        "experts": EXPERT_CASES,
        "envs": ENV_CASES,
        "nets": NET_CASES,
    }.items()
    for name, call, error, pattern in cases
]


@pytest.mark.parametrize(("call", "error", "pattern"), CASES)
def test_bad_input_is_rejected_with_an_error_naming_the_argument(call, error, pattern):
    with pytest.raises(error, match=pattern):
        call()


# A divergence, produced for real by a learning rate of 1e20 (the first Adam step moves every
# weight by about 1e20, and the next loss overflows) or by actions of 1e20 (a squared error of
# 1e40 overflows float32): the learner stops at that step instead of returning the model.
DIVERGING = [
    (
        "neural-bc-lr",
        lambda: fit_neural_bc(demos(), loss="mse", epochs=2, lr=1e20, batch_size=3),
        r"fit_neural_bc.*step 1\b",
    ),
    (
        "neural-bc-huge-actions",
        lambda: fit_neural_bc(demos(STATES, 1e20 * MOVES), loss="mse", epochs=1),
        r"fit_neural_bc.*step 0\b",
    ),
    ("diffusion-lr", lambda: dp(steps=2, lr=1e20), r"fit_diffusion_policy.*step 1\b"),
    ("act-lr", lambda: act(steps=2, lr=1e20), r"fit_act.*step 1\b"),
    ("act-huge-actions", lambda: act(demos(STATES, 3e38 * MOVES)), r"fit_act.*step 0\b"),
    (
        "ppo-lr",
        lambda: run_ppo(config=PPOConfig(**(SMALL_PPO | {"n_epochs": 2, "lr": 1e20}))),
        r"ppo.*step 16\b",
    ),
    (
        "gail-policy-lr",
        lambda: run_gail(config=PPOConfig(**(SMALL_PPO | {"n_epochs": 2, "lr": 1e20}))),
        r"gail.*step 16\b",
    ),
    (
        "gail-discriminator-lr",
        lambda: run_gail(d_updates=3, d_batch=4, d_lr=1e20),
        r"GAIL discriminator.*at step \d+",
    ),
]


@pytest.mark.parametrize(
    ("call", "pattern"), [pytest.param(call, p, id=name) for name, call, p in DIVERGING]
)
def test_a_diverging_training_stops_naming_the_learner_and_the_step(call, pattern):
    with pytest.raises(FloatingPointError, match=pattern):
        call()


def test_a_parameter_that_is_no_longer_finite_stops_the_learner():
    """The last guard, for a divergence in a step whose loss nobody looked at."""
    net = mlp(2, 1, (3,))
    check_finite_parameters(net.parameters(), "a learner", 5)  # finite: nothing happens
    with torch.no_grad():
        net[0].weight[0, 0] = float("inf")
    with pytest.raises(FloatingPointError, match=r"a learner.*step 5\b"):
        check_finite_parameters(net.parameters(), "a learner", 5)


def test_valid_tiny_calls_still_train():
    """The same tiny settings, with nothing wrong, train and return (the cases above are
    errors because of their one bad argument, not of the settings around it)."""
    assert len(bc().history) == 1
    assert len(dp().history) == 1 and len(act().history) == 1
    assert len(regressor().history) == 1
    assert run_gail().history[0]["steps"] == 16
    assert run_ppo().history[0]["steps"] == 16
