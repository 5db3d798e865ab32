"""A family of gridworlds: the tabular test bed of chapters 0, 4, 5, 7 and 9.

A robot moves on an ``n_rows x n_cols`` grid with four compass actions
(0 = up, 1 = right, 2 = down, 3 = left). With probability ``1 - slip`` it moves as
intended; with probability ``slip`` it moves in one of the three other directions,
uniformly (the "fails 30 % of the time" of Abbeel & Ng, 2004, has ``slip = 0.3``). A move
into a wall or off the grid leaves it where it is.

Every cell ``c`` carries a reward ``r(c)``. A step taken from a non-terminal cell pays that
cell's reward; stepping *into* a terminal cell also pays the terminal cell's reward and
ends the episode. In the tabular model terminal cells are absorbing with zero reward, so

.. math::
    R(s, a) = r(s)\\,[s \\notin \\mathcal G]
        + \\sum_{s' \\in \\mathcal G} T(s' \\mid s, a)\\, r(s'),

where :math:`\\mathcal G` is the set of terminal cells; the Gymnasium environment
:class:`~ilcourse.envs.gym_gridworld.GridWorldEnv` (``GridWorldEnv(world)``) pays the realised
version of the same reward, so both agree in expectation. This module does not import it: the
environment depends on the model, never the other way round.

State ``s`` is cell ``(row, col) = divmod(s, n_cols)``. Wall cells keep their index
(so images of values are plain reshapes) but are never entered and have no start mass.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from .._validation import as_finite_array, check_index_array, check_int, check_real
from ..tabular.mdp import TabularMDP

ACTION_NAMES = ("up", "right", "down", "left")
MOVES = np.array([[-1, 0], [0, 1], [1, 0], [0, -1]])


@dataclass(frozen=True, eq=False)
class GridWorld:
    """A gridworld with slip, walls, terminal cells and a per-cell reward.

    Parameters
    ----------
    cell_reward : ndarray, shape (n_rows, n_cols)
        Reward :math:`r(c)` of each cell (see the module docstring for when it is paid).
    walls : ndarray of bool, shape (n_rows, n_cols), optional
        Cells that cannot be entered.
    terminals : ndarray of bool, shape (n_rows, n_cols), optional
        Cells that end the episode when entered.
    start : ndarray, shape (n_rows, n_cols), optional
        Non-negative start weights, normalised to :math:`p_0` (default: uniform over
        free, non-terminal cells).
    slip : float
        Probability of moving in one of the three unintended directions.
    gamma : float
        Discount factor of the tabular model.
    layout : str, optional
        The text map the world was made from (kept for display).
    """

    cell_reward: np.ndarray
    walls: np.ndarray | None = None
    terminals: np.ndarray | None = None
    start: np.ndarray | None = None
    slip: float = 0.0
    gamma: float = 0.95
    layout: str | None = None
    mdp: TabularMDP = field(init=False, repr=False)

    def __post_init__(self) -> None:
        r = as_finite_array(self.cell_reward, "cell_reward", ndim=2)
        if r.size == 0:
            raise ValueError(f"cell_reward is empty (shape {r.shape}): a world needs a cell")
        shape = r.shape
        walls = _mask(self.walls, shape, "walls")
        terminals = _mask(self.terminals, shape, "terminals")
        if np.any(walls & terminals):
            raise ValueError("a cell cannot be both a wall and a terminal")
        check_real(self.slip, "slip", low=0.0, high=1.0, high_open=True)
        free = ~walls & ~terminals
        start = (
            free.astype(float)
            if self.start is None
            else as_finite_array(self.start, "start", ndim=2)
        )
        if start.shape != shape:
            raise ValueError(f"start must have shape {shape}, got {start.shape}")
        if np.any(start < 0) or np.any(start[walls]) or start.sum() <= 0:
            raise ValueError(
                "start must be non-negative, zero on walls, and have positive total weight"
            )
        for name, value in (
            ("cell_reward", r),
            ("walls", walls),
            ("terminals", terminals),
            ("start", start),
        ):
            object.__setattr__(self, name, value)
        P = _transitions(walls, terminals, self.slip)
        object.__setattr__(
            self,
            "mdp",
            TabularMDP(P, self._expected_reward(P, r), self.gamma, (start / start.sum()).ravel()),
        )

    @classmethod
    def from_ascii(
        cls,
        layout: str,
        rewards: dict[str, float],
        terminal: str = "G",
        start: str = "S",
        wall: str = "#",
        slip: float = 0.0,
        gamma: float = 0.95,
    ) -> GridWorld:
        """Build a world from a text map, one character per cell.

        ``wall`` characters are walls, ``start`` characters share the start mass,
        ``terminal`` characters end the episode, and each character's reward comes from
        ``rewards`` (characters not listed pay 0).

        Examples
        --------
        >>> world = GridWorld.from_ascii("S.G", rewards={".": -1.0})
        >>> world.mdp.n_states, world.mdp.n_actions
        (3, 4)
        """
        rows = [line.strip() for line in layout.strip().splitlines()]
        if not rows or any(len(row) != len(rows[0]) for row in rows):
            raise ValueError(
                "layout must be a non-empty rectangle of characters (all lines of equal length)"
            )
        chars = np.array([list(row) for row in rows])
        unknown = set(rewards) - set(np.unique(chars))
        if unknown:
            raise ValueError(
                f"rewards names characters that are not in the layout: {sorted(unknown)}"
            )
        reward = np.vectorize(lambda ch: float(rewards.get(ch, 0.0)))(chars)
        starts = np.isin(chars, list(start))
        return cls(
            cell_reward=reward,
            walls=np.isin(chars, list(wall)),
            terminals=np.isin(chars, list(terminal)),
            start=starts.astype(float) if starts.any() else None,
            slip=slip,
            gamma=gamma,
            layout="\n".join(rows),
        )

    # -- geometry -------------------------------------------------------------------
    @property
    def shape(self) -> tuple[int, int]:
        """``(n_rows, n_cols)``."""
        return self.cell_reward.shape

    def cell(self, s: int) -> tuple[int, int]:
        """The ``(row, col)`` of state ``s``."""
        return divmod(int(check_index_array(s, "s", self.mdp.n_states)), self.shape[1])

    def state(self, row: int, col: int) -> int:
        """The state index of cell ``(row, col)``."""
        row, col = check_int(row, "row", minimum=0), check_int(col, "col", minimum=0)
        if row >= self.shape[0] or col >= self.shape[1]:
            raise ValueError(f"(row, col) must lie in the {self.shape} grid, got {(row, col)}")
        return row * self.shape[1] + col

    @property
    def terminal_states(self) -> np.ndarray:
        """Indices of the terminal cells."""
        return np.flatnonzero(self.terminals.ravel())

    # -- rewards and features -----------------------------------------------------------
    def _expected_reward(self, P: sp.csr_matrix, r: np.ndarray) -> np.ndarray:
        S, A = r.size, len(MOVES)
        term = self.terminals.ravel()
        arrival = np.asarray(P @ (r.ravel() * term)).reshape(S, A)
        R = np.where(term, 0.0, r.ravel())[:, None] + arrival
        R[term] = 0.0
        return R

    def with_cell_reward(self, cell_reward: np.ndarray) -> GridWorld:
        """The same world (walls, slip, starts, terminals) with another reward map."""
        return GridWorld(
            cell_reward, self.walls, self.terminals, self.start, self.slip, self.gamma, self.layout
        )

    def step_reward(self, s: int, s_next: int) -> float:
        """Realised reward of a step from ``s`` that lands in ``s_next``."""
        r, term = self.cell_reward.ravel(), self.terminals.ravel()
        return float((0.0 if term[s] else r[s]) + (r[s_next] if term[s_next] else 0.0))

    def one_hot_features(self) -> np.ndarray:
        """State features :math:`\\beta(s) = e_s`, shape (S, S)."""
        return np.eye(self.mdp.n_states)

    def macrocell_features(self, size: int) -> np.ndarray:
        """Indicators of ``size x size`` macrocells (Abbeel & Ng, 2004), shape (S, k).

        Feature ``j`` is 1 on the cells of macrocell ``j`` (numbered row by row).
        """
        n_rows, n_cols = self.shape
        if n_rows % check_int(size, "size") or n_cols % size:
            raise ValueError(f"size must divide the grid shape {self.shape}, got {size}")
        rows, cols = np.divmod(np.arange(n_rows * n_cols), n_cols)
        index = (rows // size) * (n_cols // size) + cols // size
        return np.eye((n_rows // size) * (n_cols // size))[index]


def _mask(x, shape: tuple[int, int], name: str) -> np.ndarray:
    if x is None:
        return np.zeros(shape, dtype=bool)
    m = np.asarray(x, dtype=bool)
    if m.shape != shape:
        raise ValueError(f"{name} must have shape {shape} like cell_reward, got {m.shape}")
    return m


def _transitions(walls: np.ndarray, terminals: np.ndarray, slip: float) -> sp.csr_matrix:
    """Sparse (S * A, S) transition matrix of the slippery grid (each row has at most 4
    successors)."""
    n_rows, n_cols = walls.shape
    S, A = n_rows * n_cols, len(MOVES)
    rows, cols = np.divmod(np.arange(S), n_cols)
    # Probability of actually moving in direction d when choosing action a.
    move_prob = np.full((A, A), slip / (A - 1))
    np.fill_diagonal(move_prob, 1.0 - slip)
    nr = np.clip(rows[:, None] + MOVES[:, 0], 0, n_rows - 1)  # (S, d)
    nc = np.clip(cols[:, None] + MOVES[:, 1], 0, n_cols - 1)
    dest = nr * n_cols + nc
    dest = np.where(walls.ravel()[dest], np.arange(S)[:, None], dest)  # bump into a wall: stay
    stuck = (walls | terminals).ravel()
    dest[stuck] = np.flatnonzero(stuck)[:, None]  # terminals absorb; walls are never entered
    row_index = np.arange(S * A).reshape(S, A)[:, :, None].repeat(A, axis=2)  # (S, a, d)
    col_index = np.broadcast_to(dest[:, None, :], (S, A, A))
    probs = np.broadcast_to(move_prob[None], (S, A, A))
    P = sp.coo_matrix((probs.ravel(), (row_index.ravel(), col_index.ravel())), shape=(S * A, S))
    return P.tocsr()  # duplicates (several directions into one cell) are summed
