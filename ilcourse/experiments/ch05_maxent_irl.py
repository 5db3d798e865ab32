"""Chapter 5 — MaxEnt IRL: a reward that reproduces the expert's feature counts; chapter 4's
ambiguity resolved."""

from __future__ import annotations

import numpy as np

from ..envs.worlds import heatmap_world
from ..learners.maxent_irl import maxent_irl
from ..progress import track
from ..seeding import generator
from ..tabular import feature_expectations, policy_evaluation, policy_iteration
from ..tasks.ambiguity import (
    ambiguity_world,
    describe_reward,
    side_probabilities,
    tie_breaking_expert,
)
from ..tasks.heatmap import HORIZON, SNAPSHOTS, heatmap_demos
from . import experiment


@experiment("maxent-gridworld", chapter=5)
def maxent_gridworld(seed: int = 0, n_demos: int = 50, n_iters: int = 200, lr: float = 0.1) -> dict:
    """MaxEnt IRL on a 6 x 6 grid from 50 expert trajectories: the residual falls and the reward
    puts the expert's path high.

    One-hot state features, horizon 12, no discount inside the horizon. Keys:
    ``residuals`` (max-norm feature-matching residual at the weights after k = 0..n_iters
    gradient steps), ``snapshots`` (``{k: reward per cell}`` after the k steps of
    :data:`~ilcourse.tasks.heatmap.SNAPSHOTS`), ``true_reward``, ``demo_paths`` (the first 10
    trajectories' states), ``visited_correlation`` (correlation of recovered and true reward
    over the cells the expert visits).
    """
    world = heatmap_world()
    demos = heatmap_demos(n_demos, seed)
    F = world.one_hot_features()
    snapshots = {
        str(k): np.round(
            maxent_irl(
                demos, world.mdp, F, gamma=1.0, lr=lr, n_iters=k, horizon=HORIZON, tol=0
            ).phi,
            4,
        ).tolist()
        for k in SNAPSHOTS
        if k <= n_iters
    }
    final = maxent_irl(
        demos, world.mdp, F, gamma=1.0, lr=lr, n_iters=n_iters, horizon=HORIZON, tol=0
    )
    visited = np.unique(demos.states)
    corr = float(np.corrcoef(final.phi[visited], world.cell_reward.ravel()[visited])[0, 1])
    return {
        "residuals": np.round([h["residual"] for h in final.history], 6).tolist(),
        "snapshots": snapshots,
        "true_reward": world.cell_reward.ravel().tolist(),
        "demo_paths": [t.observations.tolist() for t in demos[:10]],
        "visited_correlation": round(corr, 4),
    }


@experiment("maxent-ambiguity", chapter=5)
def maxent_ambiguity(
    seed: int = 0,
    n_starts: int = 4,
    lr: float = 0.5,
    tol: float = 1e-2,
    sweep: tuple[float, ...] = (0.1, 0.5, 2.0),
    sweep_iters: int = 300,
    progress: bool = False,
) -> dict:
    """MaxEnt IRL on chapter 4's ambiguity room: one reward, one stochastic policy that matches
    the expert, from any start.

    Exact expert feature expectations (one-hot state features, :math:`\\gamma = 0.9`); the
    first run starts from :math:`\\phi = 0`, the others from :math:`\\phi_0 \\sim
    \\mathcal N(0, I)` drawn with ``seed``. Keys: ``runs`` (per start: ``iterations``, the
    gradient steps taken, ``residual`` (4 decimals; ``residual_6dp`` to 6), ``left``,
    ``right``, ``mismatch``, ``expert_regret``, and
    ``max_tv_to_first``, the largest total-variation distance between its policy and the
    first run's over the states the expert visits, ``max_weight_gap_to_first``, the largest
    :math:`|\\phi - \\phi_{first}|` over those states, ``max_weight_gap_beyond_shift``, the same
    after subtracting the mean of :math:`\\phi - \\phi_{first}` over those states (what a constant
    shift cannot explain), and ``expert_value``/``optimal_value``, the expert's and the optimal
    value under the run's reward), ``reward`` (5 x 5 map of the first run),
    ``lr_sweep`` (``{lr: residuals after k = 0..sweep_iters steps}``, from :math:`\\phi = 0`),
    ``lr_sweep_left`` (``{lr: [P(left) after sweep_iters - 1 and after sweep_iters steps],
    sorted}``: two different values are a two-cycle between the sides) and ``lr_sweep_lean``
    (``{lr: {k: max |φ - φ mirrored left-right| after k steps}}`` for k = 1 and sweep_iters:
    how far the weights have left the room's left-right symmetry). ``progress``: two bars, one
    tick per start and one per learning rate of the sweep (:func:`~ilcourse.progress.track`).
    """
    world = ambiguity_world()
    mdp = world.mdp
    expert = tie_breaking_expert(mdp)
    F = world.one_hot_features()
    mu_E = feature_expectations(mdp, expert, F)
    visited = mu_E > 1e-9
    rng = generator(seed)
    runs, first = [], None
    for k in track(range(n_starts), desc="maxent-ambiguity, starts", progress=progress):
        phi0 = None if k == 0 else rng.normal(0.0, 1.0, mdp.n_states)
        res = maxent_irl(
            None, mdp, F, gamma=mdp.gamma, lr=lr, n_iters=5_000, tol=tol, mu_E=mu_E, phi0=phi0
        )
        first = res if first is None else first
        tv = 0.5 * np.abs(res.policy.table - first.policy.table)[visited].sum(axis=1).max()
        diff = (res.phi - first.phi)[visited]
        model = mdp.with_reward(np.repeat((F @ res.phi)[:, None], mdp.n_actions, axis=1))
        runs.append(
            {
                "start": "φ = 0" if k == 0 else f"random {k}",
                "iterations": res.history[-1]["iteration"],
                "residual": round(res.history[-1]["residual"], 4),
                "residual_6dp": round(res.history[-1]["residual"], 6),
                **describe_reward(world, expert, F @ res.phi, res.policy),
                "max_tv_to_first": round(float(tv), 4),
                "max_weight_gap_to_first": round(float(np.abs(diff).max()), 3),
                "max_weight_gap_beyond_shift": round(float(np.abs(diff - diff.mean()).max()), 3),
                "expert_value": round(float(model.p0 @ policy_evaluation(model, expert)), 4),
                "optimal_value": round(float(model.p0 @ policy_iteration(model).V), 4),
            }
        )
    lr_sweep, lr_sweep_left, lr_sweep_lean = {}, {}, {}
    for rate in track(sweep, desc="maxent-ambiguity, lr sweep", unit="rate", progress=progress):
        # sweep_iters - 1 steps, then the last step from there: the same iterates as one run
        # of sweep_iters steps, and the policies after each of the last two steps
        before = maxent_irl(
            None, mdp, F, gamma=mdp.gamma, lr=rate, n_iters=sweep_iters - 1, tol=0, mu_E=mu_E
        )
        last = maxent_irl(
            None, mdp, F, gamma=mdp.gamma, lr=rate, n_iters=1, tol=0, mu_E=mu_E, phi0=before.phi
        )
        residuals = [h["residual"] for h in before.history] + [last.history[-1]["residual"]]
        lr_sweep[str(rate)] = np.round(residuals, 5).tolist()
        lr_sweep_left[str(rate)] = sorted(
            round(side_probabilities(world, r.policy)[0], 4) for r in (before, last)
        )
        one = maxent_irl(None, mdp, F, gamma=mdp.gamma, lr=rate, n_iters=1, tol=0, mu_E=mu_E)
        lr_sweep_lean[str(rate)] = {
            str(k): float(f"{_lean(world, r.phi):.3g}") for k, r in ((1, one), (sweep_iters, last))
        }
    return {
        "runs": runs,
        "reward": np.round(F @ first.phi, 3).reshape(world.shape).tolist(),
        "lr_sweep": lr_sweep,
        "lr_sweep_left": lr_sweep_left,
        "lr_sweep_lean": lr_sweep_lean,
    }


def _lean(world, phi: np.ndarray) -> float:
    """:math:`\\max |\\phi - \\phi^{mirror}|`, the largest left-right asymmetry of the weights
    (0 for weights symmetric about the room's middle column)."""
    grid = np.asarray(phi).reshape(world.shape)
    return float(np.abs(grid - grid[:, ::-1]).max())


# -- what the soft backward pass computes --------------------------------------------------


def tiny_mdp(slip: float, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Rewards (3, 2) and transitions (3, 2, 3) of a 3-state, 2-action MDP.

    Action ``a`` moves from ``s`` to ``(s + a + 1) % 3``, or with probability ``slip`` to the
    other successor.
    """
    R = generator(seed).normal(size=(3, 2))
    T = np.zeros((3, 2, 3))
    for s in range(3):
        for a in range(2):
            T[s, a, (s + a + 1) % 3] += 1.0 - slip
            T[s, a, (s + (1 - a) + 1) % 3] += slip
    return R, T


def log_partition_brute_force(R: np.ndarray, T: np.ndarray, horizon: int, s0: int) -> float:
    """:math:`\\log \\sum_\\tau P_T(\\tau) \\exp R(\\tau)`, undiscounted, by enumeration.

    Over every action and successor sequence of ``horizon`` steps from ``s0``.
    """
    import itertools

    from scipy.special import logsumexp

    S, A = R.shape
    terms = []
    for actions in itertools.product(range(A), repeat=horizon):
        for nexts in itertools.product(range(S), repeat=horizon):
            s, log_p, total = s0, 0.0, 0.0
            for a, s_next in zip(actions, nexts, strict=True):
                if T[s, a, s_next] == 0:
                    break
                log_p += np.log(T[s, a, s_next])
                total += R[s, a]
                s = s_next
            else:
                terms.append(log_p + total)
    return float(logsumexp(terms))


def entropy_regularised_value(R: np.ndarray, T: np.ndarray, policy: np.ndarray, s0: int) -> float:
    """:math:`\\mathbb E_\\pi[\\sum_t R(s_t, a_t) - \\log \\pi_t(a_t \\mid s_t)]` from ``s0``.

    For a time-indexed policy (H, S, A), by a forward pass.
    """
    d = np.zeros(R.shape[0])
    d[s0] = 1.0
    total = 0.0
    for pi in policy:
        total += float(np.einsum("s,sa,sa->", d, pi, R - np.log(pi)))
        d = np.einsum("s,sa,sat->t", d, pi, T)
    return total


@experiment("soft-value-vs-partition", chapter=5)
def soft_value_vs_partition(seed: int = 0, horizon: int = 4, slip: float = 0.3) -> dict:
    """What :math:`V_0` of the finite-horizon soft backward pass is, on a 3-state, 2-action MDP.

    Undiscounted and exact.

    For deterministic dynamics and for ``slip``: ``rows`` with ``dynamics``, ``soft_value``
    (:math:`V_0(0)`), ``log_partition`` (:math:`\\log \\sum_\\tau P_T(\\tau) e^{R(\\tau)}`, every
    trajectory enumerated), ``entropy_value`` (:math:`\\mathbb E_\\pi[R(\\tau)]` plus the causal
    entropy of the soft policy), ``uniform_value`` (the same for the uniform policy, another
    candidate of the maximisation that :math:`V_0` solves) and ``gap`` (log-partition minus
    soft value).
    """
    from ..tabular import soft_value_iteration

    rows = []
    for name, p in (("deterministic", 0.0), (f"slip {slip}", slip)):
        R, T = tiny_mdp(p, seed)
        soft = soft_value_iteration(R, T, gamma=1.0, horizon=horizon)
        V0, logZ = float(soft.V[0, 0]), log_partition_brute_force(R, T, horizon, 0)
        rows.append(
            {
                "dynamics": name,
                "soft_value": round(V0, 6),
                "log_partition": round(logZ, 6),
                "entropy_value": round(entropy_regularised_value(R, T, soft.policy, 0), 6),
                "uniform_value": round(
                    entropy_regularised_value(R, T, np.full_like(soft.policy, 0.5), 0), 6
                ),
                "gap": round(logZ - V0, 6),
            }
        )
    return {"rows": rows}
