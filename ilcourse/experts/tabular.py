"""The expert of every tabular chapter: the optimal policy of a known MDP.

Chapter 0 records its demonstrations; chapters 1–7 imitate it and use it as the
interactive oracle :math:`\\pi^*` that DAgger and SMILe query.
"""

from __future__ import annotations

from ..policies import TabularPolicy
from ..tabular.mdp import TabularMDP, check_mdp
from ..tabular.planning import value_iteration


def optimal_expert(mdp: TabularMDP, tol: float = 1e-10) -> TabularPolicy:
    """The greedy policy :math:`\\pi^*(s) = \\arg\\max_a Q^*(s, a)` found by value iteration.

    Ties are broken towards the lowest action index, so the expert is deterministic and
    the same on every run. Infinite-horizon models only (a finite-horizon expert is
    time-indexed: use :func:`~ilcourse.tabular.planning.value_iteration` directly).
    """
    if check_mdp(mdp).horizon is not None:
        raise ValueError(
            "optimal_expert needs an infinite-horizon mdp (horizon=None); "
            "its policy would be time-indexed"
        )
    return TabularPolicy(value_iteration(mdp, tol=tol).policy, mdp.n_actions)
