"""Chapter 8's pieces: the obstacle task and its bimodal expert, the DDPM schedule and steps,
ACT's KL, temporal ensembling and the chunk policies."""

import dataclasses

import numpy as np
import pytest
import torch

from ilcourse.data import Demonstrations, Trajectory, rollout
from ilcourse.envs.obstacle import ObstacleEnv, ObstacleSpec
from ilcourse.experts.obstacle import obstacle_action, obstacle_demonstrations
from ilcourse.learners.act import ACTModel, act_loss, fit_act, kl_to_standard_normal
from ilcourse.learners.action_chunks import (
    ChunkPolicy,
    ChunkResult,
    action_jerk,
    chunk_dataset,
    ensemble_weights,
    ensembled_action,
    fit_chunk_regressor,
    side_taken,
)
from ilcourse.learners.diffusion_policy import (
    NoiseNet,
    cosine_schedule,
    ddim_step,
    ddpm_step,
    epsilon_loss,
    q_sample,
)
from ilcourse.learners.result import LearnerResult
from ilcourse.policies import Policy


def test_the_expert_goes_around_on_both_sides_and_always_arrives():
    demos, sides = obstacle_demonstrations(200, seed=0)
    assert 0.4 < np.mean(sides == 1) < 0.6
    assert all(t.rewards.sum() == 1 and t.terminated for t in demos)
    assert all(side_taken(t.states) == s for t, s in zip(demos, sides, strict=True))
    spec = ObstacleSpec()
    assert all(
        np.min(np.linalg.norm(t.states - np.array(spec.obstacle), axis=1)) > spec.radius + 0.1
        for t in demos
    )
    with pytest.raises(ValueError, match="side must be -1"):
        obstacle_action(np.zeros(2), side=0)


def test_driving_straight_up_hits_the_obstacle():
    env = ObstacleEnv()
    env.reset(seed=0, options={"start": (0.0, -1.0)})
    done, info = False, {}
    while not done:
        _, reward, terminated, truncated, info = env.step(np.array([0.0, 1.0]))
        done = terminated or truncated
    assert info["collision"] and not info["success"] and reward == 0
    with pytest.raises(ValueError, match="action must be 2 finite numbers"):
        env.step(np.array([np.nan, 0.0]))
    with pytest.raises(ValueError, match="must be a free position"):
        env.reset(options={"start": (0.0, 0.0)})


def test_chunks_pad_with_the_first_observation_and_the_last_action():
    demos, _ = obstacle_demonstrations(3, seed=1)
    windows, chunks = chunk_dataset(demos, obs_horizon=2, pred_horizon=16)
    first = demos[0]
    assert windows.shape == (demos.n_pairs, 2, 2) and chunks.shape == (demos.n_pairs, 16, 2)
    np.testing.assert_array_equal(windows[0], [first.states[0], first.states[0]])
    np.testing.assert_array_equal(windows[1], first.states[:2])
    last = len(first) - 1
    np.testing.assert_array_equal(chunks[last], np.repeat(first.actions[-1:], 16, axis=0))


def test_the_cosine_schedule_runs_from_almost_no_noise_to_almost_pure_noise():
    betas, alpha_bar = cosine_schedule(100)
    assert alpha_bar[0] > 0.999 and alpha_bar[-1] < 1e-4
    assert np.all(np.diff(alpha_bar) < 0) and np.all((betas > 0) & (betas <= 0.999))
    np.testing.assert_allclose(alpha_bar, np.cumprod(1 - betas))
    with pytest.raises(ValueError, match="K must be a positive integer"):
        cosine_schedule(0)


def test_the_closed_form_of_q_matches_iterated_noising():
    rng = np.random.default_rng(0)
    betas, alpha_bar = cosine_schedule(100)
    x0 = np.array([0.8, -0.5])
    x = np.tile(x0, (20_000, 1))
    for k in range(1, 41):  # x_k = sqrt(1 - beta_k) x_{k-1} + sqrt(beta_k) eps, forty times
        x = np.sqrt(1 - betas[k - 1]) * x + np.sqrt(betas[k - 1]) * rng.standard_normal(x.shape)
    closed = q_sample(
        np.tile(x0, (20_000, 1)), np.full(20_000, 40), rng.standard_normal((20_000, 2)), alpha_bar
    )
    np.testing.assert_allclose(x.mean(0), np.sqrt(alpha_bar[39]) * x0, atol=0.02)
    np.testing.assert_allclose(x.var(0), 1 - alpha_bar[39], rtol=0.05)
    np.testing.assert_allclose(closed.mean(0), x.mean(0), atol=0.03)
    np.testing.assert_allclose(closed.var(0), x.var(0), rtol=0.05)


def test_with_the_true_noise_ddpm_gives_the_posterior_mean_and_ddim_recovers_x0():
    rng = np.random.default_rng(1)
    betas, alpha_bar = cosine_schedule(100)
    x0, eps = rng.normal(size=(5, 16, 2)), rng.normal(size=(5, 16, 2))
    for k in (2, 30, 99):
        x_k = q_sample(x0, np.full(5, k), eps, alpha_bar)
        ab, ab_prev, beta = alpha_bar[k - 1], alpha_bar[k - 2], betas[k - 1]
        posterior_mean = (
            np.sqrt(ab_prev) * beta / (1 - ab) * x0
            + np.sqrt(1 - beta) * (1 - ab_prev) / (1 - ab) * x_k
        )
        np.testing.assert_allclose(
            ddpm_step(x_k, k, eps, betas, alpha_bar, np.zeros_like(x0)), posterior_mean, atol=1e-10
        )
        np.testing.assert_allclose(ddim_step(x_k, k, 0, eps, alpha_bar), x0, atol=1e-9)


def test_the_kl_term_matches_its_closed_form_and_torch():
    mu, logvar = torch.tensor([[0.3, -1.0], [0.0, 0.0]]), torch.tensor([[0.2, -0.7], [0.0, 0.0]])
    ours = kl_to_standard_normal(mu, logvar)
    q = torch.distributions.Normal(mu, (0.5 * logvar).exp())
    reference = torch.distributions.kl_divergence(q, torch.distributions.Normal(0.0, 1.0)).sum(-1)
    torch.testing.assert_close(ours, reference)
    assert ours[1].item() == 0.0  # the prior itself


def test_ensemble_weights_decay_geometrically_from_the_oldest_prediction():
    w = ensemble_weights(5, m=0.1)
    assert w.sum() == pytest.approx(1.0) and np.all(np.diff(w) < 0)
    np.testing.assert_allclose(w[1:] / w[:-1], np.exp(-0.1))
    np.testing.assert_allclose(ensemble_weights(3, m=0.0), [1 / 3] * 3)
    with pytest.raises(ValueError, match="n must be a positive integer"):
        ensemble_weights(0)


def test_ensembled_action_averages_every_prediction_for_the_step_oldest_first():
    pending = {}
    first, second = np.arange(6.0).reshape(3, 2), 10 + np.arange(6.0).reshape(3, 2)
    np.testing.assert_allclose(
        ensembled_action(pending, 0, first, m=0.1), first[0]
    )  # one prediction for step 0
    w = ensemble_weights(2, m=0.1)
    np.testing.assert_allclose(
        ensembled_action(pending, 1, second, m=0.1), w[0] * first[1] + w[1] * second[0]
    )
    assert (
        sorted(pending) == [2, 3] and len(pending[2]) == 2 and len(pending[3]) == 1
    )  # step 1's predictions were used up


def test_the_epsilon_loss_of_a_zero_network_is_the_noise_variance():
    class Zero(torch.nn.Module):
        def forward(self, x_k, k, cond):
            return torch.zeros_like(x_k)

    _, alpha_bar = cosine_schedule(100)
    torch.manual_seed(0)
    loss = epsilon_loss(
        Zero(),
        torch.ones(4000, 16, 2),
        torch.zeros(4000, 2, 2),
        alpha_bar,
        np.random.default_rng(0),
    )
    assert loss.item() == pytest.approx(1.0, abs=0.02)  # E||eps||^2 per coordinate
    net = NoiseNet(16, 2, 4, hidden=32)
    loss = epsilon_loss(
        net, torch.zeros(8, 16, 2), torch.zeros(8, 2, 2), alpha_bar, np.random.default_rng(0)
    )
    assert loss.dim() == 0 and loss.requires_grad


def test_acts_loss_is_l1_plus_the_kl_weight_times_kl():
    torch.manual_seed(0)
    model = ACTModel(2, 2, 2, 16, latent=8, layers=1)
    windows, chunks = torch.randn(5, 2, 2), torch.rand(5, 16, 2)
    loss, l1, kl = act_loss(model, windows, chunks, kl_weight=10.0)
    assert loss.item() == pytest.approx(l1.item() + 10.0 * kl.item(), rel=1e-6)
    assert l1.item() > 0 and kl.item() >= 0


def test_fit_act_follows_the_learner_contract_and_weights_the_kl_by_kl_weight():
    demos, _ = obstacle_demonstrations(5, seed=0)
    result = fit_act(demos, kl_weight=0.0, steps=3, latent=4, seed=0)
    assert isinstance(result, ChunkResult) and isinstance(result, LearnerResult)
    assert isinstance(result.policy, ChunkPolicy) and isinstance(result.policy, Policy)
    assert result.policy.ensemble_m == 0.1 and result.policy.execute is None  # ACT's way
    assert [sorted(h) for h in result.history] == [["kl", "l1", "loss", "step"]] * 3
    assert all(h["loss"] == pytest.approx(h["l1"]) for h in result.history)  # no KL term
    windows, _ = chunk_dataset(demos)
    flat = windows.reshape(-1, 2)  # ACT's one standardisation: the training observations'
    np.testing.assert_allclose(result.model.standardizer.mean.numpy(), flat.mean(0), atol=1e-6)
    np.testing.assert_allclose(result.model.standardizer.std.numpy(), flat.std(0) + 1e-6, rtol=1e-5)
    assert result.model.predict(windows[:3]).shape == (3, 16, 2)
    again = fit_act(demos, kl_weight=0.0, steps=3, latent=4, seed=0)
    assert again.history == result.history  # one seed, one run


def test_receding_horizon_and_ensembling_replay_an_open_loop_plan():
    env = ObstacleEnv()
    plan = np.array([obstacle_action(np.array([0.0, -1.0]), side=1)] * 16)[None]
    calls = []

    def predict(window, rng):
        calls.append(window)
        return plan

    chunked_policy = ChunkPolicy(predict, obs_horizon=2, execute=8)
    chunked = rollout(env, chunked_policy, 1, seed=0)[0]
    assert len(calls) == int(np.ceil(len(chunked.actions) / 8))  # a new chunk every 8 steps
    assert len(chunked_policy.chunks) == len(calls)  # the episode's chunks, recorded
    np.testing.assert_array_equal(calls[0][0], [chunked.states[0]] * 2)  # padded window
    np.testing.assert_array_equal(calls[1][0], chunked.states[7:9])  # the last two observations
    calls.clear()
    ensembled = rollout(env, ChunkPolicy(predict, obs_horizon=2, ensemble_m=0.1), 1, seed=0)[0]
    assert len(calls) == len(ensembled.actions)  # a new chunk every step
    np.testing.assert_allclose(
        ensembled.actions, chunked.actions[: len(ensembled.actions)], atol=1e-6
    )  # equal predictions average to themselves
    assert chunked.info["collision"] == (not chunked.info["success"])  # the env's last info


def test_reset_clears_the_window_the_queue_and_the_pending_predictions():
    windows = []

    def predict(window, rng):  # a chunk that follows the window's last observation
        windows.append(window[0])
        return window[:, -1:, :] + np.arange(16.0)[None, :, None]

    for options in ({"execute": 8}, {"ensemble_m": 0.1}):
        policy = ChunkPolicy(predict, obs_horizon=2, **options)
        for t in range(5):
            policy.act(np.array([0.1 * t, -1.0]))
        policy.reset()
        assert policy.chunks == [] and policy._pending == {} and policy._queue == []
        windows.clear()
        action = policy.act(np.array([0.5, -0.5]))
        np.testing.assert_allclose(windows[0], [[0.5, -0.5]] * 2)  # the old window is gone
        np.testing.assert_allclose(action, [0.5, -0.5])  # no earlier prediction blended in
        assert len(policy.chunks) == 1  # a new chunk at once: the queue was emptied
    windows.clear()
    episodes = rollout(ObstacleEnv(), ChunkPolicy(predict, ensemble_m=0.1), 2, seed=0)
    padded = [w[0] for w in windows if np.array_equal(w[0], w[1])]
    np.testing.assert_array_equal(padded, [t.states[0] for t in episodes])  # reset per episode


def test_a_chunk_policy_needs_one_execution_mode_and_acts_on_a_batch_of_starts():
    def predict(window, rng):
        return np.zeros((1, 4, 2))

    with pytest.raises(ValueError, match="exactly one"):
        ChunkPolicy(predict)
    with pytest.raises(ValueError, match="exactly one"):
        ChunkPolicy(predict, execute=2, ensemble_m=0.1)
    with pytest.raises(ValueError, match="execute must be a positive integer"):
        ChunkPolicy(predict, execute=0)
    with pytest.raises(ValueError, match="obs_horizon must be a positive integer"):
        ChunkPolicy(predict, obs_horizon=0, execute=2)
    policy = ChunkPolicy(lambda w, rng: w[:, -1:, :] + np.ones((1, 4, 1)), execute=2)
    policy.act(np.array([5.0, 5.0]))
    starts = np.array([[0.0, 1.0], [2.0, 3.0], [4.0, 5.0]])
    np.testing.assert_allclose(policy.act_batch(starts), starts + 1)  # each row, as a start
    assert len(policy.chunks) == 1 and policy._window[-1][0] == 5.0  # its episode untouched
    with pytest.raises(ValueError, match="obs must be a batch"):
        policy.act_batch(np.zeros(2))
    receding = dataclasses.replace(ChunkPolicy(predict, ensemble_m=0.1), execute=2, ensemble_m=None)
    assert receding.execute == 2 and receding.chunks == []


def test_a_trained_diffusion_policy_samples_both_of_the_experts_modes_more_often_than_blends():
    from ilcourse.learners.diffusion_policy import fit_diffusion_policy

    demos, _ = obstacle_demonstrations(100, seed=0)
    result = fit_diffusion_policy(
        demos, hidden=128, steps=3000, seed=0
    )  # the small network keeps the test near 40 s
    policy = result.model
    assert isinstance(result.policy, ChunkPolicy) and result.policy.execute == 8
    assert len(result.history) == 3000 and sorted(result.history[0]) == ["loss", "step"]
    windows, _ = chunk_dataset(demos)
    np.testing.assert_allclose(
        policy.standardizer.mean.numpy(), windows.reshape(-1, 2).mean(0), atol=1e-6
    )
    start = np.repeat(np.array([[[0.0, -1.0], [0.0, -1.0]]], dtype=np.float32), 400, axis=0)
    expert_x = obstacle_action(np.array([0.0, -1.0]), side=1)[
        0
    ]  # the expert's sideways speed, about 0.53
    for n_steps in (None, 10):  # every DDPM step, and 10 DDIM steps
        x = policy.sample(start, np.random.default_rng(0), n_steps=n_steps)[
            :, 3, 0
        ]  # the 4th action's sideways component
        left, right = np.mean(x < -expert_x / 2), np.mean(x > expert_x / 2)
        assert min(left, right) > 0.3 and 1 - left - right < min(left, right), (
            n_steps,
            left,
            right,
        )  # two peaks, a lower valley
    ddim = policy.chain(start[:8], np.random.default_rng(1), n_steps=10)
    assert [k for k, _ in ddim] == [100, 89, 78, 67, 56, 45, 34, 23, 12, 1, 0]
    np.testing.assert_array_equal(
        ddim[-1][1], policy.sample(start[:8], np.random.default_rng(1), n_steps=10)
    )
    ddpm = policy.chain(start[:8], np.random.default_rng(1))
    assert [k for k, _ in ddpm] == list(range(100, -1, -1))
    np.testing.assert_array_equal(ddpm[0][1], ddim[0][1])  # the same starting noise
    assert (
        np.abs(ddpm[0][1]).max() > 2 and np.abs(ddpm[-1][1]).max() <= 1
    )  # from unbounded noise to actions in range
    with pytest.raises(ValueError, match="pass rng"):
        policy.sample(start[:1], None)
    episodes = rollout(ObstacleEnv(), result.policy, 3, seed=0)  # the one rollout path
    assert all(t.info["success"] for t in episodes)


def test_an_open_loop_path_is_what_the_environment_does_with_the_same_actions():
    spec = ObstacleSpec()
    actions = np.array([[1.0, 1.0], [0.0, 0.5], [-2.0, 0.0], [0.3, -0.1]])
    env = ObstacleEnv(spec)
    obs, _ = env.reset(options={"start": (0.5, -1.0)})
    visited = [obs] + [env.step(a)[0] for a in actions]
    np.testing.assert_allclose(spec.path((0.5, -1.0), actions), np.array(visited), atol=1e-6)
    with pytest.raises(ValueError, match="actions must be"):
        spec.path((0.0, 0.0), np.zeros(3))


def test_jerk_is_zero_on_a_straight_line_and_four_when_commands_flip():
    assert action_jerk(np.tile([0.0, 1.0], (10, 1))) == 0.0
    flips = np.array([[1.0, 0.0], [-1.0, 0.0]] * 5)
    assert action_jerk(flips) == pytest.approx(4.0)
    assert action_jerk(np.zeros((2, 2))) == 0.0
    with pytest.raises(ValueError, match="actions must be"):
        action_jerk(np.zeros(5))


def test_the_least_squares_chunk_regressor_averages_two_modes():
    rng = np.random.default_rng(0)
    x = rng.uniform(-1, 1, 400)  # one observed number per pair
    left = rng.random(400) < 0.5
    demos = Demonstrations(  # one-step trajectories: the window repeats o, the chunk the action
        Trajectory(np.array([[xi, 0.0]]), np.array([[-0.8 if li else 0.8, 0.6]]), None)
        for xi, li in zip(x, left, strict=True)
    )
    result = fit_chunk_regressor(demos, pred_horizon=4, epochs=100, seed=0)
    windows, chunks = chunk_dataset(demos, 2, 4)
    np.testing.assert_array_equal(windows[:, 1, 0], x.astype(np.float32))
    model = result.model
    assert len(result.history) == 100 and result.policy.execute == 8
    pred = model.predict(windows[:20])
    assert pred.shape == (20, 4, 2)
    np.testing.assert_allclose(
        pred.mean(axis=(0, 1)), [0.8 * (1 - 2 * left.mean()), 0.6], atol=0.1
    )  # the conditional mean, not a mode
    assert np.abs(pred[..., 0]).max() < 0.5
    with pytest.raises(ValueError, match="windows must be"):
        model.predict(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="pred_horizon must be a positive integer"):
        fit_chunk_regressor(demos, pred_horizon=0)
