import gymnasium as gym
import numpy as np
import pytest

from ilcourse import rollout
from ilcourse.envs.discretize import Discretizer, mountain_car_discretizer, track_discretizer
from ilcourse.envs.track import TrackEnv, TrackSpec, simulate_track
from ilcourse.envs.wrappers import DiscretizedObservation, UniformStart
from ilcourse.experts.mountain_car import mountain_car_expert
from ilcourse.experts.track import TrackExpert


def test_track_env_follows_the_gymnasium_api():
    env = TrackEnv(TrackSpec(horizon=5))
    obs, info = env.reset(seed=0)
    assert obs.shape == (2,) and obs[0] == 0 and abs(obs[1]) <= 0.1 and info == {}
    for t in range(5):
        obs, reward, terminated, truncated, _ = env.step(1)
        assert reward <= 0 and not terminated and truncated == (t == 4)
    with pytest.raises(ValueError, match="action must be 0, 1 or 2"):
        env.step(3)


def test_batch_simulation_matches_the_environment_in_distribution():
    spec = TrackSpec(horizon=30)
    expert = TrackExpert(spec)
    env_costs = -rollout(TrackEnv(spec), expert, n_episodes=400, seed=1).returns()
    batch_costs = simulate_track(spec, expert, 4000, seed=2).costs
    se = np.hypot(env_costs.std() / 20, batch_costs.std() / np.sqrt(4000))
    assert abs(env_costs.mean() - batch_costs.mean()) < 4 * se


def test_expert_batch_and_scalar_agree_and_track_the_road():
    spec = TrackSpec()
    expert = TrackExpert(spec)
    obs = np.column_stack([np.arange(50), np.linspace(-2, 2, 50)])
    np.testing.assert_array_equal(expert.act_batch(obs, None), [expert(o) for o in obs])
    episodes = simulate_track(spec, expert, 200, seed=0)
    assert episodes.costs.mean() / spec.horizon < 0.1  # within a tenth of a lane on average
    continuous = TrackExpert(spec, continuous=True)
    runs = rollout(TrackEnv(spec, continuous=True), continuous, n_episodes=20, seed=0)
    assert -runs.returns().mean() / spec.horizon < 0.1


def test_discretizer_cells_and_centres():
    d = Discretizer(low=[0, -1], high=[2, 1], bins=[2, 4])
    assert d.n_states == 8
    assert d([0.1, -0.99]) == 0 and d([1.9, 0.99]) == 7 and d([5, 5]) == 7  # outside: clipped to the edge
    np.testing.assert_array_equal(d(d.centres()), np.arange(8))
    with pytest.raises(ValueError, match="must have 2 components"):
        d([1.0])
    with pytest.raises(ValueError, match="high > low"):
        Discretizer([0], [0], [3])
    assert track_discretizer(TrackSpec(horizon=10), n_bins=6).n_states == 60


def test_mountain_car_expert_reaches_the_flag_from_every_standard_start():
    env = gym.make("MountainCar-v0")
    for position in np.linspace(-0.6, -0.4, 21):
        env.reset(seed=0)
        env.unwrapped.state = np.array([position, 0.0])
        obs, terminated, truncated = env.unwrapped.state, False, False
        while not (terminated or truncated):
            obs, _, terminated, truncated, _ = env.step(mountain_car_expert(obs))
        assert terminated, f"expert failed from position {position:.3f}"


def test_wrappers_discretise_and_widen_the_start():
    disc = mountain_car_discretizer(10)
    env = DiscretizedObservation(UniformStart(gym.make("MountainCar-v0"), [-1.2, -0.07], [0.5, 0.07]), disc)
    starts = []
    for seed in range(200):
        obs, _ = env.reset(seed=seed)
        assert env.observation_space.contains(obs)
        starts.append(env.unwrapped.state.copy())
    starts = np.array(starts)
    assert starts[:, 0].min() < -1.0 and starts[:, 0].max() > 0.3 and np.abs(starts[:, 1]).max() > 0.05
