"""The claims of chapters 4 and 5, checked against the named experiments the notebooks print."""

import numpy as np
import pytest

from ilcourse import experiments


@pytest.fixture(scope="module")
def apprenticeship():
    return experiments.run("apprenticeship-gridworld", seed=0)


@pytest.fixture(scope="module")
def ambiguity():
    return {row["name"]: row for row in experiments.run("irl-ambiguity")["rows"]}


def test_the_apprentice_nears_the_expert_from_few_trajectories_where_cloning_cannot(apprenticeship):
    rows = {r["trajectories"]: r for r in apprenticeship["rows"]}
    assert rows[1]["max_margin"] > 0.85 and rows[max(rows)]["max_margin"] > 0.95
    assert rows[1]["bc_cell"] < 0.3 and rows[1]["bc_macro"] < 0.3
    for r in rows.values():  # at every data size, by more than the spread over worlds
        assert r["max_margin"] - r["max_margin_std"] > max(r["bc_cell"] + r["bc_cell_std"], r["bc_macro"] + r["bc_macro_std"])
    errors = [r["mu_error"] for r in apprenticeship["rows"]]
    assert errors == sorted(errors, reverse=True)  # more trajectories, a better estimate of mu_E
    assert apprenticeship["random"] < 0.15
    assert all(1 <= n <= 13 for n in apprenticeship["n_nonzero"])  # sparse: about 10 % of 64 macrocells


def test_the_book_margin_equals_the_distance_to_the_competitors_hull(apprenticeship):
    # Duality: max_{|phi| <= 1} min_i phi . (mu_E - mu_i) is the distance from mu_E to conv{mu_i}.
    margins, distances = np.array(apprenticeship["margins"]), np.array(apprenticeship["distances"])
    np.testing.assert_allclose(margins, distances[: len(margins)], rtol=1e-3, atol=1e-3)
    assert np.all(np.diff(margins) <= 1e-6)  # more competitors can only shrink it


def test_several_rewards_make_the_demonstrations_optimal(ambiguity):
    for name in ("zero", "goal", "time", "goal x 5"):
        assert ambiguity[name]["expert_regret"] < 1e-6
    # ... and their planners behave differently: none reproduces the 50/50 expert.
    assert {(ambiguity[n]["left"], ambiguity[n]["right"]) for n in ("zero", "goal", "time", "goal x 5")} == {(0.0, 0.0), (0.0, 1.0)}
    assert all(ambiguity[n]["mismatch"] > 0.5 for n in ambiguity)


def test_max_margin_rewards_commit_to_one_side_and_only_their_mixtures_match(ambiguity):
    book = [ambiguity["max-margin, book, φ ≥ 0"], ambiguity["max-margin, book"]]
    for row in book:
        assert row["left"] in (0.0, 1.0) and row["right"] in (0.0, 1.0)
        assert row["mixture_mismatch"] < 1e-3
        assert row["mixture_left"] == pytest.approx(0.5, abs=0.01) and row["mixture_right"] == pytest.approx(0.5, abs=0.01)
    assert book[0]["left"] + book[0]["right"] == 0.0  # phi >= 0 rewards staying put
    assert ambiguity["max-margin, soft C=1"]["mixture_mismatch"] > 0.05  # the slack lets the soft form stop early


def test_maxent_finds_one_policy_that_matches_the_expert_from_any_start():
    run = experiments.run("maxent-ambiguity", seed=0)
    for r in run["runs"]:
        assert r["residual"] <= 0.01 and r["mismatch"] < 0.01
        assert r["left"] == pytest.approx(0.5, abs=0.01) and r["right"] == pytest.approx(0.5, abs=0.01)
        assert r["max_tv_to_first"] < 0.02
        assert 0.1 < r["expert_regret"] < 0.3  # "about 0.19": MaxEnt models a noisy expert, not an exactly optimal one
    reward = np.array(run["reward"])
    assert reward[0, 2] == reward.max()  # the goal is the most rewarding cell
    np.testing.assert_allclose(reward, reward[:, ::-1], atol=1e-6)  # and left and right are treated alike


def test_the_step_size_trades_speed_for_stability():
    sweep = experiments.run("maxent-ambiguity", seed=0)["lr_sweep"]
    final = {float(lr): curve[-1] for lr, curve in sweep.items()}
    assert final[0.5] < final[0.1] < final[2.0]  # too small is slow, too large stalls
    assert min(sweep["2.0"]) < 0.1 * final[2.0]  # it was lower before it overshot


def test_maxent_rejects_starting_weights_of_the_wrong_shape():
    from ilcourse.experiments.ch04_max_margin_irl import ambiguity_world
    from ilcourse.learners import maxent_irl

    world = ambiguity_world()
    with pytest.raises(ValueError, match="phi0 must have shape"):
        maxent_irl(None, world.mdp, world.one_hot_features(), gamma=0.9, mu_E=np.ones(25), phi0=np.zeros(3))
