import numpy as np
import pytest

from ilcourse.envs.track import TrackSpec, simulate_track
from ilcourse.experiments.ch01_behavioral_cloning import track_demos
from ilcourse.experts.track import TrackExpert
from ilcourse.learners.neural_bc import fit_neural_bc


def test_neural_bc_reaches_95_percent_held_out_accuracy_on_the_track():
    spec = TrackSpec()
    demos = track_demos(spec, 30, seed=0)
    net = fit_neural_bc(demos.states, demos.actions, n_actions=3, epochs=600, batch_size=128, seed=0)
    held_out = track_demos(spec, 50, seed=99)
    accuracy = (net.predict(held_out.states) == held_out.actions).mean()
    assert accuracy >= 0.95
    assert net.history["loss"][-1] < 0.5 * net.history["loss"][0]


def test_training_is_reproducible_with_a_seed():
    demos = track_demos(TrackSpec(), 3, seed=1)
    a = fit_neural_bc(demos.states, demos.actions, n_actions=3, epochs=5, seed=4, val_fraction=0.2)
    b = fit_neural_bc(demos.states, demos.actions, n_actions=3, epochs=5, seed=4, val_fraction=0.2)
    assert a.history == b.history and len(a.history["val_accuracy"]) == 5


@pytest.mark.parametrize("loss", ["mse", "gaussian"])
def test_continuous_clone_drives_the_road(loss):
    spec = TrackSpec()
    expert = TrackExpert(spec, continuous=True)
    episodes = simulate_track(spec, expert, 20, seed=0)
    states = episodes.observations[:, :-1].reshape(-1, 2)
    actions = episodes.actions.reshape(-1, 1)
    net = fit_neural_bc(states, actions, loss=loss, epochs=150, seed=0)
    clone_cost = simulate_track(spec, net, 200, seed=5).costs.mean()
    expert_cost = simulate_track(spec, expert, 200, seed=5).costs.mean()
    assert clone_cost < 2 * expert_cost
    if loss == "gaussian":
        assert net.log_std is not None and np.exp(net.log_std[0]) < 0.5  # it learned the actions are nearly deterministic


def test_bad_inputs():
    with pytest.raises(ValueError, match="loss must be one of"):
        fit_neural_bc(np.zeros((3, 2)), np.zeros(3), loss="hinge")
    with pytest.raises(ValueError, match="same length"):
        fit_neural_bc(np.zeros((3, 2)), np.zeros(4, dtype=int))
    with pytest.raises(ValueError, match=r"actions must lie in \[0, 2\)"):
        fit_neural_bc(np.zeros((3, 2)), np.array([0, 1, 2]), n_actions=2)
    with pytest.raises(ValueError, match="non-negative integers"):
        fit_neural_bc(np.zeros((3, 2)), np.array([0.5, 1, 2]))
