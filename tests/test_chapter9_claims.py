"""Chapter 9's RLHF targets, checked on the named experiment: rank correlation and the planned policy's true return."""

import pytest

from ilcourse import experiments


@pytest.fixture(scope="module")
def rlhf():
    return experiments.run("rlhf-gridworld", seed=0)


def test_with_enough_pairs_the_reward_model_ranks_and_plans_like_the_true_reward(rlhf):
    last = rlhf["runs"][-1]
    assert last["n_pairs"] == 1000
    assert last["spearman"] >= 0.9  # the target: rank correlation of learned and true returns
    assert last["planned_return"] >= 0.9 * rlhf["optimal_return"]  # within 10 % of the optimal return
    assert rlhf["runs"][0]["spearman"] < last["spearman"]  # ten pairs rank worse


def test_a_weak_penalty_lets_the_planner_exploit_the_reward_model():
    weak = experiments.run("rlhf-gridworld", seed=0, l2=1e-3)["runs"]
    exploited = [r for r in weak if r["spearman"] > 0.9 and r["normalized"] < 0.5]  # ranks well, plans badly
    assert exploited, [(r["n_pairs"], round(r["spearman"], 2), round(r["normalized"], 2)) for r in weak]


# -- the stored seeds of the RLHF sweep (chapter 9, Figure 9.4 and the pitfall) ----------------

@pytest.fixture(scope="module")
def rlhf_seeds():
    return experiments.stored("rlhf-seeds")


def _col(stored, l2, key):
    import numpy as np

    return np.array([[run[key] for run in per_seed] for per_seed in stored["runs"][str(l2)]])


def test_the_stored_seeds_reproduce_the_live_run(rlhf, rlhf_seeds):
    assert rlhf_seeds["seeds"] == [0, 1, 2, 3, 4] and rlhf_seeds["pair_counts"] == [10, 30, 100, 300, 1000]
    for live, stored in zip(rlhf["runs"], rlhf_seeds["runs"]["0.03"][0], strict=True):
        assert live["spearman"] == pytest.approx(stored["spearman"], abs=1e-9)
        assert live["normalized"] == pytest.approx(stored["normalized"], abs=1e-9)


def test_the_targets_hold_at_1000_pairs_on_every_seed(rlhf_seeds):
    assert _col(rlhf_seeds, 0.03, "spearman")[:, -1].min() >= 0.96  # "at least 0.96 on every seed"
    assert _col(rlhf_seeds, 0.03, "ratio")[:, -1].min() >= 0.99  # "within 1 % of optimal on every seed"
    sp, ratio = _col(rlhf_seeds, 0.03, "spearman"), _col(rlhf_seeds, 0.03, "ratio")
    assert sp[:, 2:].min() > 0.9 and ratio[:, 2:].min() >= 0.9  # "from 100 pairs on ... above 0.9 and within 10 %"
    assert _col(rlhf_seeds, 0.03, "normalized")[:, 0].min() < 0.1  # "with 10 pairs, one seed ... barely better than random"


def test_a_weak_penalty_is_exploited_across_seeds(rlhf_seeds):
    weak_sp, weak_ret = _col(rlhf_seeds, 0.001, "spearman"), _col(rlhf_seeds, 0.001, "normalized")
    strong_sp, strong_ret = _col(rlhf_seeds, 0.03, "spearman"), _col(rlhf_seeds, 0.03, "normalized")
    assert ((weak_sp > 0.9) & (weak_ret < 0.5)).sum() == 3  # "3 of 25 ... above 0.9 and still planned below 0.5"
    assert ((strong_sp > 0.9) & (strong_ret < 0.5)).sum() == 0
    assert (weak_ret[:, 2] < 0.5).sum() == 2 and (weak_ret[:, 3] < 0.5).sum() == 4  # "two of five at 100, four at 300"
    assert weak_ret[:, -1].min() >= 0.9  # "recovers at 1000"
    assert (strong_ret[:, 1:] < 0.5).sum() == 0  # "removed every planned return below 0.5 from 30 pairs on"
    assert (weak_ret[:, 1:] < 0.5).sum() > 0
    assert weak_sp[:, 3].mean() > strong_sp[:, 3].mean() - 0.05  # "the ranking is almost as good"


def test_the_exploited_cell_is_rare_in_the_pool_and_over_rewarded():
    import numpy as np

    weak = experiments.run("rlhf-gridworld", seed=0, l2=1e-3)
    bad = weak["runs"][3]
    assert bad["spearman"] >= 0.95 - 0.005 and bad["normalized"] < 0.1  # the quiz's "Spearman 0.95 ... only 0.07"
    cell, theta, visits = bad["favourite_cell"], np.array(bad["theta"]), np.array(weak["pool_visits"])
    goal = np.array(weak["true_reward"]) > 0
    assert not goal[cell] and theta[cell] > theta[goal].max()  # "more reward than any cell of the goal corner"
    assert visits[cell] <= np.sort(visits)[4]  # "one of the least visited cells of the pool"


def test_the_quiz_quotes_the_chapters_returns(rlhf):
    from ilcourse.quiz import load_quiz, quiz_path

    questions = {q.id: q for q in load_quiz(quiz_path(9)).questions}
    q = questions["normalised-return"]
    assert f"$J^* = {rlhf['optimal_return']:.2f}$" in q.question and f"$J_{{random}} = {rlhf['random_return']:.2f}$" in q.question
    J = 10.90
    assert q.answer == pytest.approx((J - rlhf["random_return"]) / (rlhf["optimal_return"] - rlhf["random_return"]), abs=0.005)
    weak = experiments.run("rlhf-gridworld", seed=0, l2=1e-3)["runs"][3]
    assert f"Spearman {weak['spearman']:.2f}" in q.feedback_correct and f"only {weak['normalized']:.2f}" in q.feedback_correct


# -- online planning on a recovered reward (Figures 9.1-9.2) ---------------------------------

@pytest.fixture(scope="module")
def look():
    return experiments.run("lookahead-recovered-reward", seed=0)


def test_a_recovered_reward_lets_a_shallow_planner_act_well(look):
    import numpy as np

    depth = look["min_depth"]
    assert look["distance"] == 8
    assert depth["true"] == [9] * 5  # "optimal from depth 9 on"
    true = np.array(look["normalized"]["true"])[0]
    assert true[: look["distance"]].max() < 0.5  # "close to random until the search reaches the corner"
    for key in ("maxent-onehot", "maxent-smooth"):
        assert np.median(depth[key]) <= 4  # "a median depth of 3 or 4"
        assert sum(d < 9 for d in depth[key]) >= 4, key  # shallower on (at least) four of five seeds
        assert min(look["full_plan"][key]) >= 0.95  # "full planning on any of them is near-optimal"
    assert np.median(depth["maxent-smooth"]) <= np.median(depth["maxent-onehot"])  # "smooth features help most"
    assert max(depth["maxent-smooth"]) == 9  # "on one set of demonstrations the smooth reward needed as deep a search"


def test_the_quiz_on_shallow_planners_matches_the_run(look):
    from ilcourse.quiz import load_quiz, quiz_path

    q = next(q for q in load_quiz(quiz_path(9)).questions if q.id == "shallow-planner")
    assert f"{look['distance']} steps from the start" in next(c.text for c in q.choices if c.correct)
    assert look["normalized"]["true"][0][3] < 0.2  # depth 4 on the true reward: "little better than random"
    for key in ("maxent-onehot", "maxent-smooth"):  # "often acts near-optimally" at depth 4
        assert sum(curve[3] >= 0.95 for curve in look["normalized"][key]) >= 3, key


# -- policy validation (Figure 9.3) -----------------------------------------------------------

@pytest.fixture(scope="module")
def validation():
    return experiments.run("policy-validation", seed=0)


def test_held_out_accuracy_misranks_an_optimal_planner(validation):
    import numpy as np

    acc, ret = validation["accuracy"], validation["normalized"]
    planner, bc3 = "lookahead, depth 9", "BC, 3 demos"
    assert np.mean(acc[planner]) == pytest.approx(0.80, abs=0.01)  # "about 80 %"
    assert np.mean(acc[bc3]) == pytest.approx(0.95, abs=0.01)  # "about 95 %"
    for s in range(len(validation["seeds"])):  # on every seed: lower accuracy, higher (optimal) return
        assert acc[planner][s] < acc[bc3][s] and ret[planner][s] >= 0.999 > ret[bc3][s]
        assert acc[planner][s] < min(acc[f"BC, {n} demos"][s] for n in (3, 10, 50))
    assert min(validation["goal_share"]) >= 0.999  # "all of its disagreements lie in the rewarding corner"
    assert min(ret["MaxEnt IRL + planning"]) >= 0.99
