"""Action chunks (chapter 8): training windows, chunk policies and the unimodal baseline.

A chunk policy maps the last :math:`T_o` observations to the next :math:`H` actions. Training
pairs are cut from every step :math:`t` of every demonstration: the window
:math:`(o_{t-T_o+1}, \\dots, o_t)` (the first observation repeated before the start) and the
chunk :math:`(a_t, \\dots, a_{t+H-1})` (the last action repeated after the end, as in Chi et
al. 2023). At run time (:class:`ChunkPolicy`) a chunk is either executed for its first
``execute`` steps and then replaced (receding horizon, Diffusion Policy), or predicted at
every step and the overlapping predictions for the current step averaged with weights
:math:`w_i \\propto e^{-m i}`, :math:`i = 0` the oldest (temporal ensembling, ACT).

The unimodal baseline, :func:`fit_chunk_regressor`, is behavioral cloning with a squared
error on the same pairs; :func:`action_jerk` measures how smooth an executed path is.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import as_finite_array, check_callable, check_int, check_nonempty, check_real
from ..data import Demonstrations, Trajectory, as_demonstrations
from ..policies import Policy
from ..seeding import Seed, as_int

Predict = Callable[[np.ndarray, np.random.Generator | None], np.ndarray]


def chunk_dataset(
    demos, obs_horizon: int = 2, pred_horizon: int = 16
) -> tuple[np.ndarray, np.ndarray]:
    """Windows (m, T_o, D_obs) and chunks (m, H, D_action), one pair per step of every trajectory.

    ``demos`` is a :class:`~ilcourse.data.Demonstrations` dataset (or anything
    :func:`~ilcourse.data.as_demonstrations` converts).

    Raises
    ------
    TypeError, ValueError
        If ``obs_horizon`` or ``pred_horizon`` is not a positive integer, or ``demos`` is
        empty or holds states or actions that are not finite vectors.
    """
    check_int(obs_horizon, "obs_horizon")
    check_int(pred_horizon, "pred_horizon")
    windows, chunks = [], []
    for traj in as_demonstrations(demos):
        obs = as_finite_array(traj.states, "demos states", ndim=2).astype(np.float32)
        actions = as_finite_array(traj.actions, "demos actions", ndim=2).astype(np.float32)
        n = len(actions)
        for t in range(n):
            windows.append(obs[np.clip(np.arange(t - obs_horizon + 1, t + 1), 0, None)])
            chunks.append(actions[np.minimum(np.arange(t, t + pred_horizon), n - 1)])
    check_nonempty(windows, "demos", "(state, action) pair")
    return np.stack(windows), np.stack(chunks)


def check_execution(execute, ensemble_m) -> None:
    """Check how a chunk policy runs its chunks: exactly one of ``execute`` (a positive
    integer; one longer than the chunk executes the whole chunk) and ``ensemble_m`` (a real
    number >= 0).

    The learners call it before training, :class:`ChunkPolicy` when it is built.
    """
    if (execute is None) == (ensemble_m is None):
        raise ValueError(
            "give execute (receding horizon) or ensemble_m (temporal ensembling), "
            f"exactly one; got execute={execute!r}, ensemble_m={ensemble_m!r}"
        )
    if ensemble_m is not None:
        check_real(ensemble_m, "ensemble_m", low=0.0)
    else:
        check_int(execute, "execute")


def ensemble_weights(n: int, m: float = 0.1) -> np.ndarray:
    """ACT's temporal-ensembling weights :math:`w_i = e^{-m i} / \\sum_j e^{-m j}`, oldest first.

    ``n`` must be a positive integer and ``m`` a finite real number >= 0.
    """
    check_int(n, "n")
    check_real(m, "m", low=0.0)
    w = np.exp(-m * np.arange(n))
    return w / w.sum()


def ensembled_action(pending: dict[int, list], t: int, chunk, m: float = 0.1) -> np.ndarray:
    """Temporal ensembling at step ``t``: the weighted mean of every prediction made for step t.

    ``chunk`` (H, A), predicted at step t, is filed action by action under the steps
    t, …, t + H − 1 it is for; ``pending`` holds what earlier chunks predicted. The
    predictions for step t are then removed and averaged, oldest first, with the weights
    :func:`ensemble_weights`.
    """
    for j, a in enumerate(chunk):
        pending.setdefault(t + j, []).append(a)
    preds = np.array(pending.pop(t))
    return ensemble_weights(len(preds), m) @ preds


@dataclass
class ChunkPolicy(Policy):
    """A chunk model run as a :class:`~ilcourse.policies.Policy`, one action per :meth:`act`.

    Parameters
    ----------
    predict : callable
        ``predict(windows (1, T_o, D_obs), rng) -> chunks (1, H, D_action)``: a model-level
        sampler such as :meth:`DiffusionModel.sample
        <ilcourse.learners.diffusion_policy.DiffusionModel.sample>` or
        :meth:`ACTModel.predict <ilcourse.learners.act.ACTModel.predict>`.
    obs_horizon : int
        :math:`T_o`, the number of observations in a window.
    execute : int, optional
        Receding horizon: execute this many actions of each chunk, then predict again.
    ensemble_m : float, optional
        Temporal ensembling instead: predict at every step and average the predictions for
        the current step with :func:`ensemble_weights`. Give exactly one of the two.

    Raises
    ------
    TypeError, ValueError
        If ``predict`` is not callable, ``obs_horizon`` or ``execute`` not a positive
        integer, ``ensemble_m`` negative, or not exactly one of the two modes is given.

    The policy keeps the episode's window, the queue of the chunk being executed (or the
    pending predictions of ensembling) and, in :attr:`chunks`, every chunk it sampled in
    the episode; :meth:`reset` clears them.
    """

    predict: Predict
    obs_horizon: int = 2
    execute: int | None = None
    ensemble_m: float | None = None
    chunks: list = field(init=False, default_factory=list, repr=False)

    def __post_init__(self) -> None:
        check_callable(self.predict, "predict")
        check_execution(self.execute, self.ensemble_m)
        check_int(self.obs_horizon, "obs_horizon")
        self.reset()

    def reset(self) -> None:
        """Forget the episode: its window, queued or pending actions and sampled chunks."""
        self._window: list[np.ndarray] = []
        self._queue: list[np.ndarray] = []
        self._pending: dict[int, list] = {}
        self._t = 0
        self.chunks = []

    def act(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """The next action: from the queued chunk, or from a fresh chunk for the new window."""
        obs = np.asarray(obs, dtype=np.float32)
        self._window = (self._window or [obs] * self.obs_horizon)[1:] + [obs]
        if self.ensemble_m is not None or not self._queue:
            chunk = np.asarray(self.predict(np.stack(self._window)[None], rng))[0]
            self.chunks.append(chunk)
            if self.ensemble_m is None:
                self._queue = list(chunk[: self.execute])
        if self.ensemble_m is None:
            action = self._queue.pop(0)
        else:
            action = ensembled_action(self._pending, self._t, chunk, self.ensemble_m)
        self._t += 1
        return action

    def act_batch(self, obs, rng: np.random.Generator | None = None) -> np.ndarray:
        """The first action from each observation of a batch (B, D_obs) as an episode's start.

        Each row gets its own window (the observation repeated :math:`T_o` times) and all
        rows are predicted in one call; the policy's own episode (window, queue, chunks) is
        left as it is.
        """
        obs = np.asarray(obs, dtype=np.float32)
        if obs.ndim != 2:
            raise ValueError(f"obs must be a batch (B, D_obs), got shape {obs.shape}")
        windows = np.repeat(obs[:, None], self.obs_horizon, axis=1)
        return np.asarray(self.predict(windows, rng))[:, 0]


@dataclass
class ChunkResult:
    """What a chunk learner returns: the ``policy``, the trained ``model`` and the ``history``.

    ``model`` has the model-level methods the policy calls (``sample``/``chain`` of a
    diffusion model, ``predict`` of ACT or of the regressor); ``history`` has one record
    per logged training step (or epoch), with the loss.
    """

    policy: ChunkPolicy
    model: Any
    history: list[dict[str, Any]] = field(default_factory=list)


@dataclass
class ChunkRegressor:
    """MSE behavioral cloning on chunks: an MLP from the flattened window to the flattened chunk."""

    network: Policy  # the NeuralPolicy of ilcourse.learners.neural_bc
    pred_horizon: int
    action_dim: int

    def predict(self, windows, rng: np.random.Generator | None = None) -> np.ndarray:
        """Chunks (B, H, A) for windows (B, T_o, D_obs); deterministic (``rng`` is unused)."""
        w = np.asarray(windows, dtype=np.float32)
        if w.ndim != 3:
            raise ValueError(f"windows must be (B, T_o, D_obs), got shape {w.shape}")
        flat = self.network.predict(w.reshape(len(w), -1))
        return np.clip(flat.reshape(len(w), self.pred_horizon, self.action_dim), -1, 1)


def fit_chunk_regressor(
    demos,
    *,
    obs_horizon: int = 2,
    pred_horizon: int = 16,
    execute: int | None = 8,
    ensemble_m: float | None = None,
    hidden: tuple[int, ...] = (64, 64),
    epochs: int = 200,
    seed: Seed = 0,
) -> ChunkResult:
    """Fit the unimodal baseline by least squares on the (window, chunk) pairs of ``demos``.

    The network minimises :math:`\\frac1m \\sum_i \\|f_\\theta(o^{(i)}) - a^{(i)}_{t:t+H}\\|^2`,
    whose minimiser is the conditional mean :math:`\\mathbb E[a_{t:t+H} \\mid o]`: where the
    expert goes left or right with probability 1/2 from the same window, the mean of the two
    modes. With ``pred_horizon=1`` this is MSE behavioral cloning on single actions (chapter
    1's :func:`~ilcourse.learners.neural_bc.fit_neural_bc`, which trains it). ``execute`` or
    ``ensemble_m`` sets how the :class:`ChunkPolicy` runs the chunks (an ``execute`` longer
    than the chunk executes the whole chunk); the history is ``fit_neural_bc``'s, one record
    per epoch.

    Raises
    ------
    TypeError, ValueError
        As :func:`chunk_dataset` for ``demos`` and the horizons, :func:`check_execution` for
        ``execute`` and ``ensemble_m``, and :func:`~ilcourse.learners.neural_bc.fit_neural_bc`
        for ``hidden`` and ``epochs``, all before training.
    FloatingPointError
        If the training diverges (raised by ``fit_neural_bc``, which trains the network).
    """
    from ..nets import torch_threads
    from .neural_bc import fit_neural_bc

    windows, chunks = chunk_dataset(demos, obs_horizon, pred_horizon)
    check_execution(execute, ensemble_m)
    flat = Trajectory(windows.reshape(len(windows), -1), chunks.reshape(len(chunks), -1), None)
    with torch_threads(1):  # one thread is fastest for a network this small
        fit = fit_neural_bc(
            Demonstrations([flat]), loss="mse", hidden=hidden, epochs=epochs, seed=as_int(seed)
        )
    model = ChunkRegressor(fit.policy, pred_horizon, chunks.shape[2])
    policy = ChunkPolicy(model.predict, obs_horizon, execute=execute, ensemble_m=ensemble_m)
    return ChunkResult(policy, model, fit.history)


def action_jerk(actions) -> float:
    """Mean size of the executed actions' second difference, :math:`\\frac{1}{T-2}\\sum_t
    \\|a_{t+1} - 2a_t + a_{t-1}\\|`.

    The actions are velocity commands, so this is the path's discrete jerk (third difference
    of position) per step; 0 for a straight line at constant speed, up to :math:`4\\sqrt 2`
    for commands in [-1, 1]², reached by a policy that flips between opposite corners.
    """
    a = np.asarray(actions, dtype=float)
    if a.ndim != 2:
        raise ValueError(f"actions must be (T, D_action), got shape {a.shape}")
    if len(a) < 3:
        return 0.0
    return float(np.linalg.norm(a[2:] - 2 * a[1:-1] + a[:-2], axis=1).mean())


def side_taken(observations, obstacle_y: float = 0.0) -> int:
    """-1 or +1: the sign of x where the path first reaches the obstacle's height (0: never)."""
    obs = np.asarray(observations)
    above = np.flatnonzero(obs[:, 1] >= obstacle_y)
    return int(np.sign(obs[above[0], 0])) if len(above) else 0
