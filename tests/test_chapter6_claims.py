"""The claims of chapter 6, checked against the named experiments the notebook prints (and the stored sweep it reads)."""

import numpy as np
import pytest

from ilcourse import experiments
from ilcourse.experiments import ch06_gail


@pytest.fixture(scope="module")
def sweep():
    return experiments.stored("gail-classic-control")


@pytest.fixture(scope="module")
def control():
    return experiments.run("gail-control", seed=0)


def _cell(sweep, task, n):
    return next(row for row in sweep["table"] if (row["task"], row["trajectories"]) == (task, n))


def test_the_stored_sweep_is_complete_and_a_fresh_run_reproduces_it(sweep):
    assert {(r["task"], r["trajectories"]) for r in sweep["table"]} == {(t, n) for t in ch06_gail.TASKS for n in ch06_gail.SIZES}
    assert len(sweep["runs"]) == len(ch06_gail.TASKS) * len(ch06_gail.SIZES) * 5
    stored = next(r for r in sweep["runs"] if (r["task"], r["trajectories"], r["seed"]) == ("CartPole-v1", 1, 0))
    fresh = ch06_gail.one_run("CartPole-v1", 1, seed=0)
    for key in ("pairs", "bc", "gail", "bc_distance", "gail_distance"):
        assert fresh[key] == pytest.approx(stored[key], abs=1e-6), key


def test_gail_beats_bc_from_one_subsampled_trajectory_on_both_tasks(sweep):
    for task in ch06_gail.TASKS:  # paired by seed: both learners get the same pairs
        runs = sorted((r for r in sweep["runs"] if (r["task"], r["trajectories"]) == (task, 1)), key=lambda r: r["seed"])
        gain = np.array([r["gail"] - r["bc"] for r in runs])
        assert gain.mean() > 2 * gain.std(ddof=1) / np.sqrt(len(gain)), task
    cart = [_cell(sweep, "CartPole-v1", n) for n in ch06_gail.SIZES]
    assert all(row["gail_mean"] >= 0.95 * row["expert"] for row in cart)  # the paper: 200 ± 0 at every size
    assert cart[0]["bc_mean"] < 0.5 * cart[0]["expert"] and cart[-1]["bc_mean"] == cart[-1]["expert"]  # 72 ± 36 in the paper; a linear rule clones
    acro = _cell(sweep, "Acrobot-v1", 1)
    assert abs(acro["gail_mean"] - acro["expert"]) < 5 < acro["expert"] - acro["bc_mean"]  # "level with the expert", BC well below


def test_the_scale_is_the_expert_above_random(sweep):
    cart, acro = sweep["scale"]["CartPole-v1"], sweep["scale"]["Acrobot-v1"]
    assert cart["expert"] == 200 and cart["random"] < 30
    assert -100 < acro["expert"] < -60 and acro["random"] < -150


def test_state_distances_tell_what_return_hides(sweep):
    acro, cart = _cell(sweep, "Acrobot-v1", 1), _cell(sweep, "CartPole-v1", 1)
    assert acro["gail_distance"] < 0.6 * acro["bc_distance"]  # Acrobot: GAIL also swings like the expert
    assert cart["bc_distance"] < cart["gail_distance"] < 1.1 * sweep["scale"]["CartPole-v1"]["random_distance"]  # CartPole: it does not
    ten = _cell(sweep, "CartPole-v1", 10)
    assert ten["bc_distance"] < 0.02 < ten["gail_distance"]  # BC copies the linear rule itself


def test_the_control_separates_imitation_from_the_rewards_bias(control):
    rows = {row["setup"]: row for row in control["rows"]}
    trained, unbiased = rows["logit + absorbing, trained"], rows["logit + absorbing, frozen"]
    assert trained["mean"] > 150 and trained["mean"] - unbiased["mean"] > 100  # GAIL learns where its control does not
    assert rows["-log(1-D), frozen"]["mean"] >= 195 and rows["-log(1-D), trained"]["mean"] >= 195  # paid to survive, trained or not
    assert rows["log D, frozen"]["mean"] < 15  # paid to end early: below a random policy's 21
    assert unbiased["mean"] < 50


def test_trained_gail_balances_away_from_the_experts_states(control):
    trained = [r for r in control["runs"] if r["setup"] == "logit + absorbing, trained"]
    frozen = [r for r in control["runs"] if r["setup"] == "-log(1-D), frozen"]
    assert sum(r["dimensions"][0] > 2 for r in trained) >= 2  # the cart wanders on most seeds
    assert np.mean([r["dimensions"] for r in frozen]) < np.mean([r["dimensions"] for r in trained])
    history = np.array([[h["d_acc_learner"] for h in r["history"]] for r in trained]).mean(axis=0)
    smoothed = np.convolve(history, np.ones(8) / 8, mode="valid")
    assert smoothed.min() < 0.55 and smoothed[-1] > 0.7  # fooled for a while, then not


def test_the_cartpole_expert_holds_its_pole_within_a_hundredth_of_a_radian():
    from ilcourse.experts.classic_control import expert_demonstrations

    angle_std = expert_demonstrations("CartPole-v1", 1, seed=100)[0].states[:, 2].std()
    assert angle_std < 0.01 and 0.2095 / angle_std > 25  # the chapter: "some 30 standard deviations out"
