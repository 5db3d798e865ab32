"""Online planning by depth-limited lookahead (forward search) in a tabular MDP (chapter 9).

Kochenderfer, Wheeler & Wray's chapter 9 plans *online*: at the current state, search the
tree of action sequences ``depth`` steps ahead with the model, back the values up, take the
best first action, and search again from the next state (receding horizon). Forward search
to depth :math:`d` with a leaf value :math:`U_0` computes

.. math::
    U_0(s) = \\text{leaf}(s), \\qquad
    Q_k(s, a) = R(s, a) + \\gamma \\sum_{s'} T(s' \\mid s, a)\\, U_{k-1}(s'), \\qquad
    U_k(s) = \\max_a Q_k(s, a),

and acts with :math:`\\arg\\max_a Q_d(s, a)`. An explicit tree costs
:math:`O((|\\mathcal S||\\mathcal A|)^d)` per decision; in a tabular model the subtrees below
each state at each depth are the same, so the same numbers come from :math:`d` Bellman
backups over all states at once, which is how this module computes them. The planner's
policy is stationary (the same search at every step), so its true return can be computed
exactly with :func:`~ilcourse.tabular.planning.policy_return`.

Where the reward is flat within the horizon, every action looks alike: the planner only
sees reward it can reach in ``depth`` steps.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_finite_array, check_int, check_real
from .mdp import TabularMDP, check_mdp


def lookahead_q(mdp: TabularMDP, depth: int, leaf_value=None) -> np.ndarray:
    """:math:`Q_d(s, a)`, the backed-up value of each first action, shape (S, A).

    The value of a depth-``depth`` forward search.

    Parameters
    ----------
    mdp : TabularMDP
        The model the planner searches (its reward is the reward planned on).
    depth : int
        Search depth :math:`d \\ge 1` (number of decisions looked ahead, the first included).
    leaf_value : ndarray of shape (S,), optional
        :math:`U_0`, the value assumed at the leaves (default 0: no estimate beyond the horizon).

    Raises
    ------
    TypeError, ValueError
        If ``depth`` is not a positive integer or ``leaf_value`` has the wrong shape.
    """
    check_mdp(mdp)
    depth = check_int(depth, "depth")
    U = (
        np.zeros(mdp.n_states)
        if leaf_value is None
        else as_finite_array(leaf_value, "leaf_value", ndim=1)
    )
    if U.shape != (mdp.n_states,):
        raise ValueError(f"leaf_value must have shape ({mdp.n_states},), got {U.shape}")
    for _ in range(depth):
        Q = mdp.q_values(U)
        U = Q.max(axis=1)
    return Q


def lookahead_policy(
    mdp: TabularMDP, depth: int, leaf_value=None, rtol: float = 1e-9
) -> np.ndarray:
    """The receding-horizon policy of a depth-``depth`` forward search, shape (S, A).

    Ties are shared uniformly.

    Row ``s`` is uniform over the actions whose :math:`Q_d(s, a)` is within ``rtol`` (relative,
    at least absolute ``rtol``) of the best: where the search sees no difference between
    actions, the planner has no reason to prefer one, and picks at random.

    Examples
    --------
    >>> from ilcourse.envs.gridworld import GridWorld
    >>> world = GridWorld.from_ascii("S...G", rewards={"G": 1.0})
    >>> lookahead_policy(world.mdp, 2)[0]  # the goal is 4 steps away: nothing to see
    array([0.25, 0.25, 0.25, 0.25])
    >>> lookahead_policy(world.mdp, 4)[0]  # now the search reaches it: go right
    array([0., 1., 0., 0.])
    """
    rtol = check_real(rtol, "rtol", low=0.0)
    Q = lookahead_q(mdp, depth, leaf_value)
    best = Q.max(axis=1, keepdims=True)
    tied = Q >= best - rtol * np.maximum(1.0, np.abs(best))
    return tied / tied.sum(axis=1, keepdims=True)
