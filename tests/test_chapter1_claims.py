"""Chapter 1's claims, checked against its named experiments."""

import numpy as np
import pytest

from ilcourse import experiments


@pytest.fixture(scope="module")
def car():
    return experiments.run("bc-mountain-car", seed=0)


@pytest.fixture(scope="module")
def compounding():
    return experiments.run("bc-compounding-error", seed=0)


@pytest.fixture(scope="module")
def tvn():
    return experiments.run("bc-tabular-vs-neural", seed=0)


def test_clone_copies_the_expert_where_it_went_and_is_uniform_elsewhere(car):
    assert car["agreement_visited"] == 1.0 and car["uniform_unvisited"]
    assert 0.15 < car["visited_share"] < 0.4  # "about three quarters of the state space has no data"


def test_smoothing_on_thin_data_costs_success_at_the_experts_start(car):
    rows = {(r["smoothing"], r["start"]): r for r in car["success"]}
    heavy, light = rows[(1.0, "expert")], rows[(0.01, "expert")]
    assert light["success"] - heavy["success"] > 4 * np.hypot(light["stderr"], heavy["stderr"])
    assert 0.3 < heavy["success"] < 0.55 and light["success"] > 0.95  # "about 41 %" and "about 98 %"
    wide = rows[(1.0, "wide")]
    assert wide["success"] - heavy["success"] > 4 * np.hypot(wide["stderr"], heavy["stderr"])  # the two starts separate


def test_bc_cost_gap_grows_superlinearly_with_the_horizon(compounding):
    for fit in compounding["fits"]:
        assert 1.5 < fit["exponent"] < 2.8  # "close to slope 2"
    gaps = {(r["n_demos"], r["T"]): r["gap"] for r in compounding["gaps"]}
    assert all(gaps[(20, T)] < gaps[(5, T)] for _, T in gaps)  # more demonstrations lower the curve


def test_network_generalises_across_positions_but_not_beyond_its_horizon(tvn):
    rows = {r["setting"]: r for r in tvn["costs"]}
    for setting in ("expert start", "wide start"):
        assert rows[setting]["neural"] * 10 < rows[setting]["tabular"]  # "more than ten times lower"
    before, after = rows["per step, t < 50"], rows["per step, 50 <= t < 100"]
    assert after["neural"] > 10 * before["neural"]  # "rises more than tenfold"
    assert after["expert"] < 1.5 * before["expert"]
    assert tvn["held_out_accuracy"] > 0.85
