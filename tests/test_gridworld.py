import numpy as np
import pytest

from ilcourse import GridWorld, rollout
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.envs.worlds import dock_world


def test_slip_moves_in_the_other_three_directions_uniformly():
    world = GridWorld(np.zeros((3, 3)), slip=0.3)
    s = world.state(1, 1)
    nxt, p = world.mdp.next_state_distribution(s, 1)  # "right" from the centre
    got = dict(zip((world.cell(x) for x in nxt), p, strict=True))
    assert got == pytest.approx({(1, 2): 0.7, (0, 1): 0.1, (2, 1): 0.1, (1, 0): 0.1})


def test_walls_and_edges_leave_the_robot_in_place():
    walls = np.zeros((2, 3), dtype=bool)
    walls[0, 1] = True
    world = GridWorld(np.zeros((2, 3)), walls=walls, slip=0.0)
    T = world.mdp.dense_T()
    assert T[world.state(0, 0), 1, world.state(0, 0)] == 1.0  # right into the wall
    assert T[world.state(0, 0), 0, world.state(0, 0)] == 1.0  # up off the grid
    assert T[world.state(1, 1), 0, world.state(1, 1)] == 1.0  # up into the wall
    assert world.mdp.p0[world.state(0, 1)] == 0.0
    assert np.all(T[:, :, world.state(0, 1)][~walls.ravel()] == 0)  # nobody ever enters the wall


def test_terminal_cells_absorb_and_pay_on_arrival():
    world = GridWorld.from_ascii("S.G", rewards={"S": -1.0, ".": -2.0, "G": 10.0}, slip=0.0)
    T, R = world.mdp.dense_T(), world.mdp.R
    g = world.state(0, 2)
    assert np.all(T[g, :, g] == 1.0) and np.all(R[g] == 0)
    assert R[world.state(0, 1), 1] == pytest.approx(-2.0 + 10.0)  # step from '.', into G
    assert R[world.state(0, 1), 3] == pytest.approx(-2.0)
    np.testing.assert_allclose(world.mdp.p0, [1, 0, 0])


def test_env_rewards_match_the_model_in_expectation():
    world = GridWorld.from_ascii("S.G\n...", rewards={".": -1.0, "G": 5.0}, slip=0.2)
    env = GridWorldEnv(world, max_episode_steps=None)
    s, a = world.state(0, 1), 1
    rewards = []
    env.reset(seed=0)
    for _ in range(4000):
        env.reset(options={"state": s})
        rewards.append(env.step(a)[1])
    rewards = np.array(rewards)
    assert abs(rewards.mean() - world.mdp.R[s, a]) < 4 * rewards.std() / np.sqrt(len(rewards))


def test_gymnasium_api_and_termination():
    world = GridWorld.from_ascii("SG", rewards={"G": 1.0})
    env = GridWorldEnv(world, max_episode_steps=5)
    obs, info = env.reset(seed=1)
    assert obs == 0 and info == {} and env.observation_space.contains(obs)
    obs, reward, terminated, truncated, info = env.step(1)
    assert (obs, reward, terminated, truncated) == (1, 1.0, True, False)
    env.reset()
    for _t in range(5):
        *_, terminated, truncated, _ = env.step(3)  # bump into the left edge
    assert truncated and not terminated
    with pytest.raises(ValueError, match="action must lie in"):
        env.step(7)
    assert "@" in env.render()


def test_env_with_the_same_seed_replays_the_same_episode():
    world = dock_world()
    policy = np.random.default_rng(0).integers(0, 4, world.mdp.n_states)
    a = rollout(GridWorldEnv(world), policy, n_episodes=3, seed=5)
    b = rollout(GridWorldEnv(world), policy, n_episodes=3, seed=5)
    for ta, tb in zip(a, b, strict=True):
        np.testing.assert_array_equal(ta.observations, tb.observations)


def test_macrocell_features_partition_the_grid():
    world = GridWorld(np.zeros((8, 8)))
    F = world.macrocell_features(4)
    assert F.shape == (64, 4)
    np.testing.assert_array_equal(F.sum(axis=1), 1)
    np.testing.assert_array_equal(F.sum(axis=0), 16)
    assert F[world.state(0, 5), 1] == 1 and F[world.state(7, 0), 2] == 1
    with pytest.raises(ValueError, match="size must divide"):
        world.macrocell_features(3)
    np.testing.assert_array_equal(world.one_hot_features(), np.eye(64))


@pytest.mark.parametrize(
    ("build", "message"),
    [
        (lambda: GridWorld.from_ascii("S.\n.", {}), "rectangle"),
        (lambda: GridWorld.from_ascii("S.", {"x": 1.0}), "not in the layout"),
        (lambda: GridWorld(np.zeros((2, 2)), slip=1.0), "slip must lie in"),
        (lambda: GridWorld(np.zeros((2, 2)), walls=np.ones((3, 3))), "walls must have shape"),
        (lambda: GridWorld(np.zeros((2, 2)), start=np.zeros((2, 2))), "positive total weight"),
    ],
)
def test_bad_worlds_raise_clear_errors(build, message):
    with pytest.raises(ValueError, match=message):
        build()


def test_the_model_does_not_import_its_gymnasium_environment():
    """The dependency runs one way: gym_gridworld imports the model, never the reverse."""
    import ast
    from pathlib import Path

    import ilcourse.envs.gridworld as model

    tree = ast.parse(Path(model.__file__).read_text())
    imported = {
        node.module or "" for node in ast.walk(tree) if isinstance(node, ast.ImportFrom)
    } | {
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    }
    assert not any("gym" in name for name in imported), imported
    assert not hasattr(GridWorld, "make_env")
    env = GridWorldEnv(dock_world())
    assert env.max_episode_steps == 100 and env.world.mdp.n_states == 50
