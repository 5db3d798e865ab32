"""The finite Markov decision process every tabular chapter talks about.

Chapter 0 introduces it; chapters 1–7 learn from, plan in and compare policies on it.

A tabular MDP is the tuple :math:`(\\mathcal S, \\mathcal A, T, R, \\gamma, p_0, H)`:

* states :math:`s \\in \\{0, \\dots, S-1\\}` and actions :math:`a \\in \\{0, \\dots, A-1\\}`;
* transitions :math:`T(s' \\mid s, a)`, a dense ``(S, A, S)`` array or a scipy.sparse
  matrix of shape ``(S * A, S)`` whose row ``s * A + a`` is :math:`T(\\cdot \\mid s, a)`;
* expected reward :math:`R(s, a)`, given as ``(S, A)`` or, for a state reward, ``(S,)``;
* discount :math:`\\gamma \\in (0, 1]` (1 only with a finite horizon);
* initial-state distribution :math:`p_0`;
* an optional finite horizon :math:`H` (number of decisions).

Internally the transitions are always kept as the ``(S * A, S)`` matrix ``P``, so a
single matrix product ``P @ V`` gives :math:`\\mathbb E_{s' \\sim T(\\cdot\\mid s,a)}[V(s')]`
for every pair at once, dense or sparse alike.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .._validation import (
    ROW_SUM_TOL,
    as_finite_array,
    check_discount,
    check_distribution_rows,
    check_index_array,
    check_optional_int,
)


@dataclass(frozen=True, eq=False)
class TabularMDP:
    """A validated finite MDP.

    Parameters
    ----------
    T : ndarray of shape (S, A, S) or scipy.sparse matrix of shape (S * A, S)
        Transition probabilities; every row must sum to 1.
    R : ndarray of shape (S, A) or (S,)
        Expected immediate reward :math:`R(s, a)`; a state reward is broadcast over actions.
    gamma : float
        Discount factor in (0, 1]; ``gamma == 1`` requires ``horizon``.
    p0 : ndarray of shape (S,), optional
        Initial-state distribution (default: uniform).
    horizon : int, optional
        Number of decisions of a finite-horizon problem; ``None`` for infinite horizon.

    Raises
    ------
    ValueError
        If shapes disagree, a transition row or ``p0`` is not a distribution, values are
        not finite, or ``gamma``/``horizon`` are out of range.
    """

    T: np.ndarray | sp.spmatrix
    R: np.ndarray
    gamma: float = 0.99
    p0: np.ndarray | None = None
    horizon: int | None = None
    P: np.ndarray | sp.csr_matrix = field(init=False, repr=False)

    def __post_init__(self) -> None:
        P, n_states, n_actions = _transition_matrix(self.T)
        R = as_finite_array(self.R, "R", ndim=(1, 2))
        if R.shape[0] != n_states or (R.ndim == 2 and R.shape[1] != n_actions):
            raise ValueError(
                f"R must have shape ({n_states}, {n_actions}) or ({n_states},), got {R.shape}"
            )
        if R.ndim == 1:
            R = np.repeat(R[:, None], n_actions, axis=1)
        p0 = (
            np.full(n_states, 1.0 / n_states)
            if self.p0 is None
            else as_finite_array(self.p0, "p0", ndim=1)
        )
        if p0.shape != (n_states,):
            raise ValueError(f"p0 must have shape ({n_states},), got {p0.shape}")
        check_distribution_rows(p0, "p0")
        gamma, horizon = _check_gamma_horizon(self.gamma, self.horizon)
        object.__setattr__(self, "P", P)
        object.__setattr__(self, "R", R)
        object.__setattr__(self, "p0", p0)
        object.__setattr__(self, "gamma", gamma)
        object.__setattr__(self, "horizon", horizon)

    @property
    def n_states(self) -> int:
        """Number of states S."""
        return self.R.shape[0]

    @property
    def n_actions(self) -> int:
        """Number of actions A."""
        return self.R.shape[1]

    @property
    def is_sparse(self) -> bool:
        """Whether the transitions are stored as a scipy.sparse matrix."""
        return sp.issparse(self.P)

    def expected_next(self, V: np.ndarray) -> np.ndarray:
        """Return :math:`\\mathbb E_{s'\\sim T(\\cdot\\mid s,a)}[V(s')]`, shape (S, A).

        Or (S, A, k) for V of shape (S, k).
        """
        EV = np.asarray(self.P @ V)
        return EV.reshape((self.n_states, self.n_actions) + EV.shape[1:])

    def q_values(self, V: np.ndarray) -> np.ndarray:
        """One Bellman backup: :math:`Q(s,a) = R(s,a) + \\gamma \\sum_{s'} T(s'\\mid s,a) V(s')`."""
        return self.R + self.gamma * self.expected_next(V)

    def policy_transitions(self, pi: np.ndarray) -> np.ndarray | sp.csr_matrix:
        """State-to-state matrix :math:`P_\\pi(s, s') = \\sum_a \\pi(a\\mid s)\\, T(s'\\mid s,a)`.

        For ``pi`` of shape (S, A).
        """
        S, A = self.n_states, self.n_actions
        rows = np.repeat(np.arange(S), A)
        M = sp.csr_matrix((np.ravel(pi), (rows, np.arange(S * A))), shape=(S, S * A))
        out = M @ self.P
        return out.tocsr() if sp.issparse(out) else np.asarray(out)

    def next_state_distribution(self, s: int, a: int) -> tuple[np.ndarray, np.ndarray]:
        """``(next_states, probabilities)`` of :math:`T(\\cdot \\mid s, a)`, zeros dropped."""
        s = int(check_index_array(s, "s", self.n_states))
        a = int(check_index_array(a, "a", self.n_actions))
        row = s * self.n_actions + a
        if self.is_sparse:
            lo, hi = self.P.indptr[row], self.P.indptr[row + 1]
            return self.P.indices[lo:hi], self.P.data[lo:hi]
        probs = self.P[row]
        nz = np.flatnonzero(probs)
        return nz, probs[nz]

    def dense_T(self) -> np.ndarray:
        """The transition tensor as a dense (S, A, S) array."""
        P = self.P.toarray() if self.is_sparse else self.P
        return P.reshape(self.n_states, self.n_actions, self.n_states)

    def with_reward(self, R: np.ndarray) -> TabularMDP:
        """The same dynamics with another reward (used by IRL and by chapter 0's reward design)."""
        T = self.P if self.is_sparse else self.dense_T()
        return TabularMDP(T, R, self.gamma, self.p0, self.horizon)


def check_mdp(mdp, name: str = "mdp") -> TabularMDP:
    """Return ``mdp`` after checking it is a :class:`TabularMDP` (not, say, a bare ``T``)."""
    if not isinstance(mdp, TabularMDP):
        raise TypeError(f"{name} must be a TabularMDP, got {type(mdp).__name__}")
    return mdp


def _transition_matrix(T) -> tuple[np.ndarray | sp.csr_matrix, int, int]:
    """Validate ``T`` and return it as the (S*A, S) matrix ``P`` together with S and A."""
    if sp.issparse(T):
        P = sp.csr_matrix(T, dtype=float)
        n_states = P.shape[1]
        if P.shape[0] % n_states:
            raise ValueError(
                f"sparse T must have shape (S * A, S); got {P.shape}, "
                f"whose rows are not a multiple of S={n_states}"
            )
        if not np.all(np.isfinite(P.data)):
            raise ValueError("T contains NaN or infinite values")
        if P.nnz and P.data.min() < 0:
            raise ValueError("T has negative probabilities")
        sums = np.asarray(P.sum(axis=1)).ravel()
        bad = np.flatnonzero(np.abs(sums - 1) > ROW_SUM_TOL)
        if bad.size:
            n_actions = P.shape[0] // n_states
            s, a = divmod(int(bad[0]), n_actions)
            raise ValueError(f"T rows must sum to 1; T(.|s={s}, a={a}) sums to {sums[bad[0]]:.6g}")
        _check_sizes(n_states, P.shape[0] // n_states)
        return P, n_states, P.shape[0] // n_states
    T = as_finite_array(T, "T", ndim=3)
    n_states, n_actions, n_next = T.shape
    if n_next != n_states:
        raise ValueError(f"T must have shape (S, A, S); got {T.shape}")
    _check_sizes(n_states, n_actions)
    check_distribution_rows(T, "T")
    return T.reshape(n_states * n_actions, n_states), n_states, n_actions


def _check_sizes(n_states: int, n_actions: int) -> None:
    if n_states < 1 or n_actions < 1:
        raise ValueError(
            f"T must describe at least one state and one action, got S={n_states}, A={n_actions}"
        )


def _check_gamma_horizon(gamma, horizon) -> tuple[float, int | None]:
    horizon = check_optional_int(horizon, "horizon")
    gamma = check_discount(gamma)
    if gamma == 1 and horizon is None:
        raise ValueError("gamma = 1 needs a finite horizon; pass horizon=H or use gamma < 1")
    return gamma, horizon
