"""The claims of chapter 7, checked against the named experiments the notebook runs and the stored sweep it reads."""

import numpy as np
import pytest

from ilcourse import experiments
from ilcourse.envs.worlds import dock_world
from ilcourse.experiments import ch07_bc_vs_irl as ch07
from ilcourse.sims.query_curves import labels_to_near_expert
from ilcourse.tabular import policy_return

SEEDS = range(5)


@pytest.fixture(scope="module")
def runs():
    return {kind: [experiments.run("transfer", seed=s, features=kind) for s in SEEDS] for kind in ("types", "cells")}


@pytest.fixture(scope="module")
def sweep():
    return experiments.stored("query-sweep")


def regret(runs, world, learner, kind="types"):
    optimal = np.array([r["worlds"][world]["optimal"] for r in runs["types"]])
    return optimal - np.array([r["worlds"][world][learner] for r in runs[kind]])


def test_in_the_original_world_the_replanned_reward_is_optimal_and_dagger_nearly(runs):
    first = runs["types"][0]
    assert 240 <= first["expert_pairs"] <= 260 and first["dagger_queries"] == 8 * first["expert_pairs"]  # "about 250", "eight times BC's labels"
    assert np.all(np.abs(regret(runs, "original", "irl")) < 1e-6)
    assert np.all(regret(runs, "original", "dagger") < 0.5)
    bc = regret(runs, "original", "bc")
    assert bc.min() > 5 and bc.max() < 18  # "BC pays 6 to 17 units"


def test_the_wall_and_bypass_separates_a_reward_over_types_from_the_clones(runs):
    world = "wall and bypass"
    assert np.all(np.abs(regret(runs, world, "irl")) < 1e-6)  # "plans down the new strip, optimal on every seed"
    dagger, bc = regret(runs, world, "dagger"), regret(runs, world, "bc")
    assert np.all((dagger > 7) & (dagger < 9))  # "about 8 on every seed"
    assert bc.min() > 9 and bc.max() < 31  # "9 to 30"
    cells = regret(runs, world, "irl", kind="cells")
    assert np.sum((cells > 3) & (cells < 21)) == 4 and cells.max() > 170  # "3 to 20 units on four seeds and 172 on the fifth"
    assert np.sum(cells > bc) == 3  # "worse than BC on three of the five"
    assert np.sum(cells > dagger) == 4  # the pitfall: "worse than DAgger on four of five seeds"


def test_from_a_start_in_the_mud_only_the_replanned_reward_is_always_optimal(runs):
    world = "start in the mud"
    assert np.all(np.abs(regret(runs, world, "irl")) < 1e-6)
    bc, dagger = regret(runs, world, "bc"), regret(runs, world, "dagger")
    assert bc.min() > 29 and bc.max() < 81
    assert np.sum(dagger < 1) == 3 and np.all((dagger < 1) | ((dagger > 15) & (dagger < 25)))  # "within 1 on three, about 20 off on two"
    assert np.sum(regret(runs, world, "irl", kind="cells") < 1) == 3


def test_at_slip_0_3_replanning_is_best_on_four_seeds_of_five(runs):
    world = "slip 0.3"
    irl, dagger, bc = regret(runs, world, "irl"), regret(runs, world, "dagger"), regret(runs, world, "bc")
    assert irl.max() < 4 and np.sum(irl < dagger) == 4 and np.all(irl < bc)
    assert np.all(dagger - irl > -0.5)  # where DAgger wins, "0.3 better"
    assert dagger.min() > 3.5 and dagger.max() < 7 and bc.min() > 22 and bc.max() < 45


def test_the_identifiability_table(runs):
    weights = np.array([[r["irl_weights"]["path"], r["irl_weights"]["mud"]] for r in runs["types"]])
    ratio = weights[:, 1] / weights[:, 0]
    assert -weights[:, 0].max() > 2 and -weights[:, 0].min() < 14  # "the path cost ranges from 2 to 14"
    assert ratio.min() > 8.5 and ratio.max() < 28  # "9 to 28"
    least = runs["types"][0]["least_mud"]
    assert least == pytest.approx(0.317, abs=5e-4)
    for r in runs["types"]:
        unmatched = r["demo_mud"] < least
        assert (r["irl_residual"] > 0.1) == unmatched and (unmatched or r["irl_residual"] < 0.01)  # no match exists iff the residual stays
    slip = regret(runs, "slip 0.3", "irl")
    assert np.all((slip[ratio < 12] > 1.2) & (slip[ratio < 12] < 4)) and np.all(slip[ratio > 20] < 0.05)


def test_the_least_achievable_count_is_a_lower_bound_on_every_policys():
    world = dock_world()
    F = ch07.type_features(world)
    model = world.mdp.with_reward(-F[:, 1])
    rng = np.random.default_rng(0)
    for _ in range(5):
        policy = rng.dirichlet(np.ones(4), size=world.mdp.n_states)
        assert -policy_return(model, policy) >= ch07.least_achievable(world, 1) - 1e-9


def test_covariate_shift_across_seeds():
    for s in range(3):
        shift = experiments.run("covariate-shift", seed=s)
        tv, unseen = shift["total_variation"], shift["unseen"]
        assert 7 < tv["bc"] / tv["dagger"] < 85  # "7 to 80 times DAgger's"
        assert 2 < unseen["bc"] / unseen["expert"] < 3.6  # "two to three and a half times the expert's time"
        if s == 0:
            assert 0.06 < max(shift["tv_by_step"]["bc"]) < 0.08 and max(shift["tv_by_step"]["dagger"]) < 0.01  # "to about 0.07"


def test_the_stored_sweep_is_complete_and_one_cell_is_reproduced(sweep):
    assert sweep["horizons"] == list(ch07.HORIZONS) and sweep["budgets"] == list(ch07.BUDGETS) and sweep["seeds"] == [0, 1, 2, 3, 4]
    live = ch07.learn_on_budget(dock_world(), 30, 60, 0)
    for name, (policy, _) in live.items():
        assert ch07.horizon_cost(dock_world().mdp, policy, 30) == pytest.approx(sweep["cost"]["30"][name][1][0], abs=1e-3), name


def test_what_the_sweep_shows(sweep):
    b = np.array(sweep["budgets"])

    def mean(T, learner):
        return np.array(sweep["cost"][str(T)][learner]).mean(axis=1)

    for T in sweep["horizons"]:
        expert = sweep["expert"][str(T)]
        assert mean(T, "dagger")[0] == pytest.approx(mean(T, "bc")[0])  # one round of DAgger is BC
        assert np.all(mean(T, "dagger")[b >= 120] < mean(T, "bc")[b >= 120])  # "DAgger beats BC from 120 labels on, at every horizon"
        assert np.all(mean(T, "maxent")[b >= 120] < 1.02 * expert)  # "within 2 % from 120 labels at every horizon"
        assert mean(T, "smile")[-1] >= mean(T, "smile")[0]  # "SMILe does not improve with the budget"
        if T <= 60:
            assert mean(T, "maxent")[0] < 1.2 * expert
        if T > 60:  # "from 240 labels on, the cost hardly changes beyond T = 60"
            for learner in ch07.SWEEP_LEARNERS:
                assert np.all(np.abs(mean(T, learner)[b >= 240] - mean(60, learner)[b >= 240]) < 3)
    assert mean(120, "bc")[0] > 1.9 * mean(30, "bc")[0]  # "doubles, 88 to 181"
    assert round(mean(30, "smile")[-1]) == 84 and round(mean(30, "bc")[-1]) == 45  # the SMILe pitfall's "84 at 960 labels, against BC's 45"
    assert round(mean(60, "dagger")[2]) == 71 and round(mean(60, "bc")[2]) == 84  # "71 against 84 at 120 labels"
    expert60 = sweep["expert"]["60"]
    assert labels_to_near_expert(mean(60, "dagger"), b, expert60) == 480 and labels_to_near_expert(mean(60, "bc"), b, expert60) == 960
    assert labels_to_near_expert(mean(60, "smile"), b, expert60) is None
    t = sweep["seconds"]
    assert t["maxent"][3] > 5000 * t["bc"][3]  # "ten thousand times longer"


def test_the_greedy_clones_tie_break_flatters_bc():
    ties = experiments.run("clone-tie-breaking")
    greedy, uniform = np.mean(ties["greedy"], axis=1), np.mean(ties["uniform"], axis=1)
    assert round(uniform[0] - greedy[0]) == 24 and round(uniform[1] - greedy[1]) == 10  # "24 units at 60 labels and 10 at 240"
    assert abs(uniform[2] - greedy[2]) < 1  # "with 960 labels the two agree"


def test_the_quiz_quotes_the_experiments(runs, sweep):
    from ilcourse.quiz import load_quiz, quiz_path

    quiz = {q.id: q for q in load_quiz(quiz_path(7)).questions}
    text = quiz["scaling-labels"].question
    bc, dagger, expert = np.mean(sweep["cost"]["60"]["bc"][2]), np.mean(sweep["cost"]["60"]["dagger"][2]), sweep["expert"]["60"]
    for value in (bc, dagger, expert):
        assert f"{value:.1f}" in text
    assert quiz["scaling-labels"].answer == pytest.approx((bc - dagger) / (bc - expert), abs=0.005)
    text = quiz["identifiability"].question
    for r in runs["types"]:
        assert f"({r['irl_weights']['path']:.1f}, {r['irl_weights']['mud']:.1f})".replace("-", "−") in text  # typeset minus signs
