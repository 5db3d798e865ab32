"""Issue 18, the learners: every public entry point rejects bad input with an error that names
the argument (behavioral cloning, DAgger, SMILe, max-margin and MaxEnt IRL, preferences, and
the task entry points that take counts or rewards).

Each case is one call with one bad argument on a tiny world; it asserts the error's type and
that its message names the argument. A few cases check the documented handling of edge values
that stay valid (``maxent_irl(n_iters=0)``, an empty dataset for the tabular clone, a
negative ``eps``, soft preference labels).
"""

from functools import partial

import numpy as np
import pytest

from ilcourse import GridWorld, optimal_expert
from ilcourse.data import Demonstrations, Trajectory
from ilcourse.envs.gym_gridworld import GridWorldEnv
from ilcourse.envs.worlds import dock_world
from ilcourse.learners import (
    aggregate,
    behavioral_clone_tabular,
    clone_tabular,
    dagger,
    expert_labels,
    expert_probability,
    max_margin,
    max_margin_irl,
    maxent_irl,
    maxent_log_likelihood,
    mixture_weights,
    rollout_bc_policy,
    smile,
    smile_weights,
    tabular_solver,
)
from ilcourse.learners.max_margin_irl import positive_part_distance
from ilcourse.learners.maxent_irl import feature_tensor
from ilcourse.learners.preferences import (
    bradley_terry_loss,
    fit_reward_model,
    label_pairs,
    preference_probability,
)
from ilcourse.policies import UniformPolicy
from ilcourse.tasks.ambiguity import ambiguity_world, describe_reward, tie_breaking_expert
from ilcourse.tasks.apprenticeship import apprenticeship_task
from ilcourse.tasks.dock import learn_on_budget
from ilcourse.tasks.heatmap import heatmap_demos
from ilcourse.tasks.mountain_car import mountain_car_env

NAN, INF = float("nan"), float("inf")

WORLD = GridWorld.from_ascii("S..\n..G", {".": -1.0}, slip=0.1)  # 6 states, 4 actions
MDP = WORLD.mdp
S, A = MDP.n_states, MDP.n_actions
F = WORLD.one_hot_features()  # (6, 6)
MU_E = np.full(S, 1.0)
EXPERT = optimal_expert(MDP)
PAIRS = [(0, 1), (1, 2), (2, 1)]
AMBIGUITY = ambiguity_world()
DEMOS = Demonstrations([Trajectory(np.array([0, 1, 2]), np.array([1, 1, 2]), None)])


def env():
    return GridWorldEnv(WORLD, max_episode_steps=5)


def learner():
    return partial(clone_tabular, n_states=S, n_actions=A, greedy=True)


def run_dagger(**kw):
    args = {"n_iters": 2, "n_rollout_steps": 5, "learner": learner(), "seed": 0} | kw
    return dagger(env(), args.pop("expert_policy", EXPERT), **args)


def run_smile(**kw):
    args = {"n_iters": 2, "mixing_rate": 0.5, "steps_per_iter": 5, "learner": learner()} | kw
    return smile(env(), args.pop("expert_policy", EXPERT), seed=0, **args)


def fixed_solver(mu):
    return lambda phi: (UniformPolicy(A), mu)


def run_mm_irl(**kw):
    args = {"mu_E": MU_E, "solver": tabular_solver(MDP, F), "n_features": S, "n_iters": 1} | kw
    return max_margin_irl(**args)


def run_maxent(**kw):
    args = {"demos": None, "T": MDP, "features": F, "gamma": 0.9, "n_iters": 1, "mu_E": MU_E}
    return maxent_irl(**(args | kw))


def run_loglik(**kw):
    args = {"phi": np.zeros(S), "demos": DEMOS, "T": MDP, "features": F, "horizon": 3}
    return maxent_log_likelihood(**(args | kw))


RNG = np.random.default_rng(0)
DELTA, Y = RNG.normal(size=(4, 2)), np.array([1.0, 0.0, 1.0, 0.0])
PHI1, PHI2 = RNG.normal(size=(4, 2)), RNG.normal(size=(4, 2))

VE, TE = ValueError, TypeError

CASES = [
    # --- behavioral_clone_tabular / clone_tabular ---------------------------------------
    (
        "bc-smoothing-nan",
        lambda: behavioral_clone_tabular(PAIRS, S, A, smoothing=NAN),
        VE,
        r"smoothing must be finite",
    ),
    (
        "bc-smoothing-inf",
        lambda: behavioral_clone_tabular(PAIRS, S, A, smoothing=INF),
        VE,
        r"smoothing must be finite",
    ),
    (
        "bc-smoothing-negative",
        lambda: behavioral_clone_tabular(PAIRS, S, A, smoothing=-1),
        VE,
        r"^smoothing must",
    ),
    (
        "bc-smoothing-str",
        lambda: behavioral_clone_tabular(PAIRS, S, A, smoothing="1"),
        TE,
        r"smoothing must be a real number",
    ),
    (
        "bc-n_states-zero",
        lambda: behavioral_clone_tabular(PAIRS, 0, A),
        VE,
        r"n_states must be a positive integer",
    ),
    (
        "bc-n_states-negative",
        lambda: behavioral_clone_tabular(PAIRS, -1, A),
        VE,
        r"n_states must be a positive integer",
    ),
    (
        "bc-n_states-float",
        lambda: behavioral_clone_tabular(PAIRS, 6.0, A),
        TE,
        r"n_states must be an integer",
    ),
    (
        "bc-n_actions-zero",
        lambda: clone_tabular(PAIRS, S, 0),
        VE,
        r"n_actions must be a positive integer",
    ),
    (
        "bc-state-out-of-range",
        lambda: behavioral_clone_tabular([(6, 0)], S, A),
        VE,
        r"demos states must lie in \[0, 6\)",
    ),
    (
        "bc-action-out-of-range",
        lambda: behavioral_clone_tabular([(0, 4)], S, A),
        VE,
        r"demos actions must lie in \[0, 4\)",
    ),
    (
        "bc-state-nan",
        lambda: clone_tabular((np.array([NAN]), np.array([0])), S, A),
        VE,
        r"^demos states\b",
    ),
    (
        "bc-lengths-differ",
        lambda: clone_tabular((np.array([0, 1]), np.array([0])), S, A),
        VE,
        r"^demos\b.*same length",
    ),
    ("bc-demos-none", lambda: clone_tabular(None, S, A), VE, r"^demos\b"),
    ("bc-ragged", lambda: clone_tabular([[(0, 1)], [(0, 1, 2)]], S, A), VE, r"^demos\b"),
    (
        "bc-discretizer-not-callable",
        lambda: clone_tabular(PAIRS, S, A, discretizer=3),
        TE,
        r"discretizer must be callable",
    ),
    (
        "bc-discretizer-wrong-length",
        lambda: clone_tabular(PAIRS, S, A, discretizer=lambda x: x[:1]),
        VE,
        r"discretizer\(demos states\) and demos actions must have the same length",
    ),
    # --- rollout_bc_policy ----------------------------------------------------------------
    (
        "rollout-max_steps-zero",
        lambda: rollout_bc_policy(EXPERT.table, env(), 0),
        VE,
        r"max_steps must be a positive integer",
    ),
    (
        "rollout-max_steps-negative",
        lambda: rollout_bc_policy(EXPERT.table, env(), -1),
        VE,
        r"max_steps must be a positive integer",
    ),
    (
        "rollout-max_steps-float",
        lambda: rollout_bc_policy(EXPERT.table, env(), 2.5),
        TE,
        r"max_steps must be an integer",
    ),
    (
        "rollout-table-wrong-shape",
        lambda: rollout_bc_policy(np.full((5, 4), 0.25), env()),
        VE,
        r"policy matrix must have shape \(6, 4\)",
    ),
    (
        "rollout-table-nan",
        lambda: rollout_bc_policy(np.full((6, 4), NAN), env()),
        VE,
        r"^policy .*NaN",
    ),
    # --- dagger -----------------------------------------------------------------------------
    ("dagger-n_iters-zero", lambda: run_dagger(n_iters=0), VE, r"n_iters must be a positive"),
    ("dagger-n_iters-negative", lambda: run_dagger(n_iters=-1), VE, r"n_iters must be a positive"),
    ("dagger-n_iters-float", lambda: run_dagger(n_iters=2.5), TE, r"n_iters must be an integer"),
    ("dagger-n_iters-str", lambda: run_dagger(n_iters="2"), TE, r"n_iters must be an integer"),
    (
        "dagger-n_rollout_steps-zero",
        lambda: run_dagger(n_rollout_steps=0),
        VE,
        r"n_rollout_steps must be a positive integer",
    ),
    (
        "dagger-expert_prob-above-one",
        lambda: run_dagger(expert_prob=1.5),
        VE,
        r"expert_prob must lie in \[0, 1\]",
    ),
    (
        "dagger-expert_prob-negative",
        lambda: run_dagger(expert_prob=-0.1),
        VE,
        r"expert_prob must lie in \[0, 1\]",
    ),
    (
        "dagger-expert_prob-nan",
        lambda: run_dagger(expert_prob=NAN),
        VE,
        r"expert_prob must be finite",
    ),
    (
        "dagger-expert_prob-str",
        lambda: run_dagger(expert_prob="0.5"),
        TE,
        r"expert_prob must be a real number",
    ),
    (
        "dagger-expert_prob-callable-bad",
        lambda: run_dagger(expert_prob=lambda n: 2.0),
        VE,
        r"expert_prob in round 1 must lie in \[0, 1\], got 2",
    ),
    (
        "dagger-expert_prob-callable-nan",
        lambda: run_dagger(expert_prob=lambda n: NAN),
        VE,
        r"expert_prob in round 1 must be finite",
    ),
    (
        "dagger-initial_demos-empty-demonstrations",
        lambda: run_dagger(initial_demos=Demonstrations([])),
        VE,
        r"initial_demos is empty",
    ),
    (
        "dagger-initial_demos-empty-list",
        lambda: run_dagger(initial_demos=[]),
        VE,
        r"^initial_demos\b",
    ),
    ("dagger-learner-not-callable", lambda: run_dagger(learner=5), TE, r"learner must be callable"),
    (
        "dagger-expert-not-a-policy",
        lambda: run_dagger(expert_policy=5),
        TE,
        r"^expert_policy must be",
    ),
    (
        "aggregate-visited-nan",
        lambda: aggregate(DEMOS, [0.0, NAN], EXPERT),
        VE,
        r"visited_states contains NaN",
    ),
    (
        "aggregate-visited-scalar",
        lambda: aggregate(DEMOS, 3, EXPERT),
        VE,
        r"visited_states must have 1 or 2 dimension",
    ),
    (
        "aggregate-visited-wrong-state-shape",
        lambda: aggregate(DEMOS, [[0, 1]], EXPERT),
        VE,
        r"visited_states: each state must have the shape of the dataset's states",
    ),
    ("aggregate-dataset-none", lambda: aggregate(None, [0], EXPERT), VE, r"^dataset\b"),
    (
        "aggregate-expert-not-a-policy",
        lambda: aggregate(DEMOS, [0], 5),
        TE,
        r"^expert must be",
    ),
    ("expert_labels-empty", lambda: expert_labels(EXPERT, []), VE, r"states is empty"),
    ("expert_labels-inf", lambda: expert_labels(EXPERT, [0, INF]), VE, r"states contains NaN"),
    (
        "expert_labels-not-a-policy",
        lambda: expert_labels("expert", [0]),
        TE,
        r"^expert must be",
    ),
    # --- smile, smile_weights, expert_probability -------------------------------------------
    (
        "smile-steps_per_iter-zero",
        lambda: run_smile(steps_per_iter=0),
        VE,
        r"steps_per_iter must be a positive integer",
    ),
    (
        "smile-steps_per_iter-negative",
        lambda: run_smile(steps_per_iter=-3),
        VE,
        r"steps_per_iter must be a positive integer",
    ),
    (
        "smile-steps_per_iter-float",
        lambda: run_smile(steps_per_iter=5.0),
        TE,
        r"steps_per_iter must be an integer",
    ),
    ("smile-n_iters-zero", lambda: run_smile(n_iters=0), VE, r"n_iters must be a positive"),
    (
        "smile-mixing_rate-zero",
        lambda: run_smile(mixing_rate=0.0),
        VE,
        r"mixing_rate must lie in \(0, 1\]",
    ),
    (
        "smile-mixing_rate-above-one",
        lambda: run_smile(mixing_rate=1.5),
        VE,
        r"mixing_rate must lie in \(0, 1\]",
    ),
    (
        "smile-mixing_rate-nan",
        lambda: run_smile(mixing_rate=NAN),
        VE,
        r"mixing_rate must be finite",
    ),
    (
        "smile-mixing_rate-str",
        lambda: run_smile(mixing_rate="0.5"),
        TE,
        r"mixing_rate must be a real number",
    ),
    (
        "smile-learner-not-callable",
        lambda: run_smile(learner="clone"),
        TE,
        r"learner must be callable",
    ),
    (
        "smile-expert-not-a-policy",
        lambda: run_smile(expert_policy=None),
        TE,
        r"^expert_policy must be",
    ),
    ("smile_weights-n-zero", lambda: smile_weights(0, 0.5), VE, r"n must be a positive integer"),
    (
        "smile_weights-n-negative",
        lambda: smile_weights(-2, 0.5),
        VE,
        r"n must be a positive integer",
    ),
    ("smile_weights-n-float", lambda: smile_weights(2.0, 0.5), TE, r"n must be an integer"),
    (
        "smile_weights-mixing_rate-negative",
        lambda: smile_weights(3, -0.5),
        VE,
        r"mixing_rate must lie in \(0, 1\]",
    ),
    (
        "expert_probability-k-zero",
        lambda: expert_probability(0, 0.5),
        VE,
        r"k must be a positive integer",
    ),
    (
        "expert_probability-mixing_rate-above-one",
        lambda: expert_probability(1, 1.1),
        VE,
        r"mixing_rate must lie in \(0, 1\]",
    ),
    (
        "expert_probability-mixing_rate-inf",
        lambda: expert_probability(1, INF),
        VE,
        r"mixing_rate must be finite",
    ),
    # --- max_margin_irl, max_margin, mixture_weights, tabular_solver ------------------------
    ("mm-n_iters-zero", lambda: run_mm_irl(n_iters=0), VE, r"n_iters must be a positive integer"),
    ("mm-n_iters-negative", lambda: run_mm_irl(n_iters=-1), VE, r"n_iters must be a positive"),
    ("mm-n_iters-float", lambda: run_mm_irl(n_iters=1.5), TE, r"n_iters must be an integer"),
    ("mm-mu_E-nan", lambda: run_mm_irl(mu_E=np.full(S, NAN)), VE, r"mu_E contains NaN"),
    ("mm-mu_E-inf", lambda: run_mm_irl(mu_E=np.full(S, INF)), VE, r"mu_E contains NaN"),
    ("mm-mu_E-wrong-length", lambda: run_mm_irl(mu_E=MU_E[:3]), VE, r"mu_E must have shape \(6,\)"),
    ("mm-form-unknown", lambda: run_mm_irl(form="hard"), VE, r"form must be one of 'book'"),
    ("mm-C-zero", lambda: run_mm_irl(C=0.0, form="soft"), VE, r"^C must"),
    ("mm-C-negative", lambda: run_mm_irl(C=-1.0), VE, r"^C must"),
    ("mm-C-nan", lambda: run_mm_irl(C=NAN), VE, r"C must be finite"),
    ("mm-eps-nan", lambda: run_mm_irl(eps=NAN), VE, r"eps must be finite"),
    ("mm-eps-inf", lambda: run_mm_irl(eps=INF), VE, r"eps must be finite"),
    ("mm-eps-str", lambda: run_mm_irl(eps="0.01"), TE, r"eps must be a real number"),
    ("mm-solver-not-callable", lambda: run_mm_irl(solver=None), TE, r"solver must be callable"),
    (
        "mm-n_features-zero",
        lambda: run_mm_irl(n_features=0, mu_E=[]),
        VE,
        r"n_features must be a positive integer",
    ),
    (
        "mm-features-wrong-columns",
        lambda: run_mm_irl(features=np.ones((S, 2))),
        VE,
        r"features must have n_features = 6 columns",
    ),
    (
        "mm-features-nan",
        lambda: run_mm_irl(features=np.full((S, S), NAN)),
        VE,
        r"features contains NaN",
    ),
    (
        "mm-solver-mu-wrong-shape",
        lambda: run_mm_irl(solver=fixed_solver(np.ones(2))),
        VE,
        r"the solver's mu at iteration 0 must have shape \(6,\)",
    ),
    (
        "mm-solver-mu-nan",
        lambda: run_mm_irl(solver=fixed_solver(np.full(S, NAN))),
        VE,
        r"the solver's mu at iteration 0 contains NaN",
    ),
    (
        "max_margin-mdp-not-an-mdp",
        lambda: max_margin(DEMOS, "mdp", F),
        TE,
        r"mdp must be a TabularMDP",
    ),
    (
        "max_margin-features-wrong-shape",
        lambda: max_margin(DEMOS, MDP, np.ones((S + 1, 2))),
        VE,
        r"features must have shape \(6, k\) or \(6, 4, k\)",
    ),
    (
        "max_margin-features-nan",
        lambda: max_margin(DEMOS, MDP, np.full((S, 2), NAN)),
        VE,
        r"features contains NaN",
    ),
    (
        "max_margin-mu_E-nan",
        lambda: max_margin(None, MDP, F, mu_E=np.full(S, NAN)),
        VE,
        r"mu_E contains NaN",
    ),
    (
        "max_margin-mu_E-wrong-length",
        lambda: max_margin(None, MDP, F, mu_E=np.ones(S + 1)),
        VE,
        r"mu_E must have shape \(6,\)",
    ),
    ("max_margin-no-demos", lambda: max_margin(None, MDP, F), VE, r"^demos\b"),
    (
        "max_margin-n_iters-zero",
        lambda: max_margin(None, MDP, F, mu_E=MU_E, n_iters=0),
        VE,
        r"n_iters must be a positive integer",
    ),
    (
        "mixture_weights-mus-empty",
        lambda: mixture_weights(MU_E, np.empty((0, S))),
        VE,
        r"mus must have shape \(n, 6\) with n >= 1",
    ),
    (
        "mixture_weights-mus-wrong-width",
        lambda: mixture_weights(MU_E, np.ones((2, 3))),
        VE,
        r"mus must have shape \(n, 6\)",
    ),
    (
        "mixture_weights-mus-1d",
        lambda: mixture_weights(MU_E, np.ones(S)),
        VE,
        r"mus must have 2 dimension",
    ),
    (
        "mixture_weights-mu_E-nan",
        lambda: mixture_weights(np.full(S, NAN), np.ones((2, S))),
        VE,
        r"mu_E contains NaN",
    ),
    (
        "positive_part_distance-mus-nan",
        lambda: positive_part_distance(MU_E, np.full((2, S), NAN)),
        VE,
        r"mus contains NaN",
    ),
    (
        "tabular_solver-mdp-not-an-mdp",
        lambda: tabular_solver(MDP.dense_T(), F),
        TE,
        r"mdp must be a TabularMDP",
    ),
    (
        "tabular_solver-features-inf",
        lambda: tabular_solver(MDP, np.full((S, 2), INF)),
        VE,
        r"features contains NaN",
    ),
    (
        "tabular_solver-features-no-columns",
        lambda: tabular_solver(MDP, np.ones((S, 0))),
        VE,
        r"features must have shape",
    ),
    # --- maxent_irl, maxent_log_likelihood, feature_tensor ----------------------------------
    (
        "maxent-n_iters-negative",
        lambda: run_maxent(n_iters=-1),
        VE,
        r"n_iters must be a non-negative integer",
    ),
    ("maxent-n_iters-float", lambda: run_maxent(n_iters=1.5), TE, r"n_iters must be an integer"),
    ("maxent-mu_E-nan", lambda: run_maxent(mu_E=np.full(S, NAN)), VE, r"mu_E contains NaN"),
    (
        "maxent-mu_E-wrong-length",
        lambda: run_maxent(mu_E=np.ones(S + 2)),
        VE,
        r"mu_E must have shape \(6,\) \(one entry per feature\)",
    ),
    ("maxent-gamma-str", lambda: run_maxent(gamma="0.9"), TE, r"gamma must be a real number"),
    (
        "maxent-gamma-above-one",
        lambda: run_maxent(gamma=1.5),
        VE,
        r"gamma must lie in \(0, 1\], got 1.5",
    ),
    ("maxent-gamma-zero", lambda: run_maxent(gamma=0.0), VE, r"gamma must lie in \(0, 1\]"),
    ("maxent-gamma-nan", lambda: run_maxent(gamma=NAN), VE, r"gamma must be finite"),
    (
        "maxent-gamma-one-without-horizon",
        lambda: run_maxent(gamma=1.0),
        VE,
        r"^gamma\b",
    ),
    ("maxent-lr-negative", lambda: run_maxent(lr=-0.1), VE, r"^lr must"),
    ("maxent-lr-nan", lambda: run_maxent(lr=NAN), VE, r"lr must be finite"),
    ("maxent-tol-negative", lambda: run_maxent(tol=-1.0), VE, r"^tol must"),
    ("maxent-tol-nan", lambda: run_maxent(tol=NAN), VE, r"tol must be finite"),
    (
        "maxent-horizon-zero",
        lambda: run_maxent(horizon=0),
        VE,
        r"horizon must be a positive integer",
    ),
    ("maxent-horizon-float", lambda: run_maxent(horizon=2.5), TE, r"horizon must be an integer"),
    (
        "maxent-phi0-wrong-length",
        lambda: run_maxent(phi0=np.zeros(2)),
        VE,
        r"phi0 must have shape \(6,\)",
    ),
    ("maxent-phi0-nan", lambda: run_maxent(phi0=np.full(S, NAN)), VE, r"phi0 contains NaN"),
    (
        "maxent-features-nan",
        lambda: run_maxent(features=np.full((S, 2), NAN)),
        VE,
        r"features contains NaN",
    ),
    (
        "maxent-features-wrong-shape",
        lambda: run_maxent(features=np.ones((S + 1, 2))),
        VE,
        r"features must be a callable \(s, a\), \(S, k\) or \(S, A, k\)",
    ),
    (
        "maxent-T-not-dynamics",
        lambda: run_maxent(T=[0.5, 0.5]),
        VE,
        r"T must be \(S, A, S\), sparse \(S \* A, S\) or a TabularMDP",
    ),
    ("maxent-T-nan", lambda: run_maxent(T=np.full((S, A, S), NAN)), VE, r"^T\b"),
    (
        "maxent-p0-wrong-length",
        lambda: run_maxent(T=MDP.dense_T(), p0=np.ones(2) / 2),
        VE,
        r"^p0\b",
    ),
    (
        "maxent-demos-empty",
        lambda: run_maxent(demos=Demonstrations([]), mu_E=None),
        VE,
        r"^demos\b",
    ),
    (
        "loglik-phi-wrong-length",
        lambda: run_loglik(phi=np.zeros(2)),
        VE,
        r"phi must have shape \(6,\)",
    ),
    ("loglik-phi-nan", lambda: run_loglik(phi=np.full(S, NAN)), VE, r"phi contains NaN"),
    (
        "loglik-state-out-of-range",
        lambda: run_loglik(demos=[[(7, 0)]]),
        VE,
        r"demos states must lie in \[0, 6\)",
    ),
    (
        "loglik-action-out-of-range",
        lambda: run_loglik(demos=[[(0, 9)]]),
        VE,
        r"demos actions must lie in \[0, 4\)",
    ),
    (
        "loglik-demo-longer-than-horizon",
        lambda: run_loglik(horizon=2),
        VE,
        r"demos must be at most horizon = 2 steps long",
    ),
    ("loglik-demos-empty", lambda: run_loglik(demos=Demonstrations([])), VE, r"^demos\b"),
    ("loglik-gamma-above-one", lambda: run_loglik(gamma=1.5), VE, r"gamma must lie in \(0, 1\]"),
    (
        "loglik-horizon-negative",
        lambda: run_loglik(horizon=-1),
        VE,
        r"horizon must be a positive integer",
    ),
    (
        "feature_tensor-n_states-zero",
        lambda: feature_tensor(F, 0, A),
        VE,
        r"n_states must be a positive integer",
    ),
    (
        "feature_tensor-n_actions-negative",
        lambda: feature_tensor(F, S, -1),
        VE,
        r"n_actions must be a positive integer",
    ),
    (
        "feature_tensor-n_states-float",
        lambda: feature_tensor(F, 6.0, A),
        TE,
        r"n_states must be an integer",
    ),
    (
        "feature_tensor-callable-ragged",
        lambda: feature_tensor(lambda s, a: np.ones(s + 1), S, A),
        VE,
        r"features\(s, a\) must return vectors of one length",
    ),
    (
        "feature_tensor-callable-scalar",
        lambda: feature_tensor(lambda s, a: 1.0, S, A),
        VE,
        r"features\(s, a\) must return vectors",
    ),
    (
        "feature_tensor-callable-nan",
        lambda: feature_tensor(lambda s, a: [NAN], S, A),
        VE,
        r"features\(s, a\) contains NaN",
    ),
    (
        "feature_tensor-array-inf",
        lambda: feature_tensor(np.full((S, 2), INF), S, A),
        VE,
        r"features contains NaN",
    ),
    (
        "feature_tensor-no-columns",
        lambda: feature_tensor(np.ones((S, 0)), S, A),
        VE,
        r"features must have at least one column",
    ),
    (
        "feature_tensor-wrong-shape",
        lambda: feature_tensor(np.ones((S, A + 1, 2)), S, A),
        VE,
        r"features must be a callable",
    ),
    # --- preferences ----------------------------------------------------------------------
    (
        "pref-rationality-nan",
        lambda: preference_probability(1.0, 0.0, NAN),
        VE,
        r"rationality must be finite",
    ),
    (
        "pref-rationality-negative",
        lambda: preference_probability(1.0, 0.0, -1.0),
        VE,
        r"^rationality must",
    ),
    (
        "pref-rationality-str",
        lambda: preference_probability(1.0, 0.0, "1"),
        TE,
        r"rationality must be a real number",
    ),
    ("pref-R1-nan", lambda: preference_probability([NAN], [0.0]), VE, r"R1 contains NaN"),
    ("pref-R2-inf", lambda: preference_probability([0.0], [INF]), VE, r"R2 contains NaN"),
    (
        "pref-shapes-differ",
        lambda: preference_probability([0.0, 1.0], [0.0, 1.0, 2.0]),
        VE,
        r"R1 and R2 must have shapes that broadcast",
    ),
    (
        "label_pairs-rng-none",
        lambda: label_pairs([1.0], [0.0], None),
        TE,
        r"rng must be a numpy.random.Generator",
    ),
    (
        "label_pairs-rng-int",
        lambda: label_pairs([1.0], [0.0], 0),
        TE,
        r"rng must be a numpy.random.Generator",
    ),
    (
        "label_pairs-rationality-inf",
        lambda: label_pairs([1.0], [0.0], RNG, INF),
        VE,
        r"rationality must be finite",
    ),
    (
        "bt-labels-above-one",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, Y + 1),
        VE,
        r"labels must lie in \[0, 1\]",
    ),
    (
        "bt-labels-negative",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, -Y),
        VE,
        r"labels must lie in \[0, 1\]",
    ),
    (
        "bt-labels-wrong-length",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, Y[:3]),
        VE,
        r"delta must have shape .* for 3 labels .* got \(4, 2\)",
    ),
    (
        "bt-labels-nan",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, Y * NAN),
        VE,
        r"labels contains NaN",
    ),
    (
        "bt-labels-empty",
        lambda: bradley_terry_loss(np.zeros(2), DELTA[:0], Y[:0]),
        VE,
        r"labels is empty",
    ),
    (
        "bt-l2-negative",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, Y, l2=-1.0),
        VE,
        r"^l2 must",
    ),
    (
        "bt-l2-nan",
        lambda: bradley_terry_loss(np.zeros(2), DELTA, Y, l2=NAN),
        VE,
        r"l2 must be finite",
    ),
    (
        "bt-delta-nan",
        lambda: bradley_terry_loss(np.zeros(2), DELTA * NAN, Y),
        VE,
        r"delta contains NaN",
    ),
    (
        "bt-theta-wrong-length",
        lambda: bradley_terry_loss(np.zeros(3), DELTA, Y),
        VE,
        r"delta must have shape \(n, k\) = \(4, 3\) .* weights of theta",
    ),
    (
        "bt-theta-inf",
        lambda: bradley_terry_loss(np.full(2, INF), DELTA, Y),
        VE,
        r"theta contains NaN",
    ),
    (
        "fit-labels-wrong-length",
        lambda: fit_reward_model(PHI1, PHI2, Y[:2]),
        VE,
        r"delta must have shape .* for 2 labels .* got \(4, 2\)",
    ),
    (
        "fit-labels-not-in-0-1",
        lambda: fit_reward_model(PHI1, PHI2, Y * 3),
        VE,
        r"labels must lie in \[0, 1\]",
    ),
    ("fit-labels-empty", lambda: fit_reward_model(PHI1[:0], PHI2[:0], []), VE, r"labels is empty"),
    (
        "fit-l2-negative",
        lambda: fit_reward_model(PHI1, PHI2, Y, l2=-0.1),
        VE,
        r"^l2 must",
    ),
    ("fit-l2-nan", lambda: fit_reward_model(PHI1, PHI2, Y, l2=NAN), VE, r"l2 must be finite"),
    (
        "fit-features1-nan",
        lambda: fit_reward_model(PHI1 * NAN, PHI2, Y),
        VE,
        r"features1 contains NaN",
    ),
    (
        "fit-features2-wrong-shape",
        lambda: fit_reward_model(PHI1, PHI2[:, :1], Y),
        VE,
        r"features1 and features2 must have the same shape",
    ),
    (
        "fit-features1-1d",
        lambda: fit_reward_model(PHI1[:, 0], PHI2, Y),
        VE,
        r"features1 must have 2 dimension",
    ),
    # --- task entry points ---------------------------------------------------------------
    (
        "mountain_car_env-start-unknown",
        lambda: mountain_car_env("anywhere"),
        VE,
        r"start must be one of 'expert', 'wide'",
    ),
    (
        "mountain_car_env-max_episode_steps-zero",
        lambda: mountain_car_env(max_episode_steps=0),
        VE,
        r"max_episode_steps must be a positive integer",
    ),
    (
        "mountain_car_env-max_episode_steps-float",
        lambda: mountain_car_env(max_episode_steps=10.5),
        TE,
        r"max_episode_steps must be an integer",
    ),
    (
        "heatmap_demos-n_demos-zero",
        lambda: heatmap_demos(0, 0),
        VE,
        r"n_demos must be a positive integer",
    ),
    (
        "apprenticeship_task-n_trajectories-negative",
        lambda: apprenticeship_task(0, -1),
        VE,
        r"n_trajectories must be a positive integer",
    ),
    (
        "describe_reward-wrong-length",
        lambda: describe_reward(AMBIGUITY, tie_breaking_expert(AMBIGUITY.mdp), np.zeros(3)),
        VE,
        r"reward must have shape \(25,\)",
    ),
    (
        "describe_reward-nan",
        lambda: describe_reward(AMBIGUITY, tie_breaking_expert(AMBIGUITY.mdp), np.full(25, NAN)),
        VE,
        r"reward contains NaN",
    ),
    (
        "learn_on_budget-budget-zero",
        lambda: learn_on_budget(dock_world(), 60, 0, 0),
        VE,
        r"budget must be a positive integer",
    ),
    (
        "learn_on_budget-horizon-float",
        lambda: learn_on_budget(dock_world(), 60.0, 30, 0),
        TE,
        r"horizon must be an integer",
    ),
]


@pytest.mark.parametrize(
    ("call", "error", "message"), [c[1:] for c in CASES], ids=[c[0] for c in CASES]
)
def test_bad_input_is_rejected_naming_the_argument(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_the_documented_edge_values_stay_valid():
    # maxent_irl(n_iters=0): the starting weights, evaluated (chapter 5's snapshot 0).
    res = run_maxent(n_iters=0, phi0=np.ones(S))
    assert [h["iteration"] for h in res.history] == [0]
    np.testing.assert_array_equal(res.phi, np.ones(S))
    # An empty dataset gives the tabular clone its pseudo-counts only (chapter 1's exercise).
    np.testing.assert_allclose(behavioral_clone_tabular([], 2, 3), 1 / 3)
    # A negative eps never stops the book form early: every competitor is generated.
    res = run_mm_irl(solver=fixed_solver(np.zeros(S)), n_iters=2, eps=-1.0)
    assert len(res.history) == 3
    # Soft labels are probabilities (chapter 9's exercise: y = 1/2 is a tie).
    assert bradley_terry_loss(np.zeros(2), DELTA, np.full(4, 0.5))[0] == pytest.approx(np.log(2))
    # expert_prob = 0 and 1 are the ends of the range, a callable may return either.
    assert run_dagger(expert_prob=lambda n: 1.0).history[1]["expert_prob"] == 1.0
