"""GAIL's discriminator and the rewards read from it (chapter 6).

**Convention (used everywhere in the course):** :math:`D(s, a) \\in (0, 1)` is the
probability that the pair :math:`(s, a)` comes from the **expert**; the network outputs
the logit :math:`f(s, a)`, so :math:`D = \\sigma(f)`. It is trained by binary cross-entropy
with expert pairs labelled 1 and the learner's pairs labelled 0,

.. math::
    \\max_D\\ \\mathbb E_{\\pi_E}[\\log D(s, a)] + \\mathbb E_{\\pi}[\\log(1 - D(s, a))].

(Ho & Ermon write the same game with :math:`D` the probability of the *learner*; a common
first implementation mixes the two. With that convention their cost :math:`\\log D` is our
:math:`\\log(1 - D)`.) A policy is rewarded for pairs that look like the expert's. Three
forms appear in the literature, all computed from the logit without overflow:

===========  =============================================  ========  ===========================
``form``     reward :math:`\\tilde r(s, a)`                 sign      bias if episodes can end
===========  =============================================  ========  ===========================
``"gail"``   :math:`-\\log(1 - D) = \\mathrm{softplus}(f)`  positive  survival bonus: living pays
``"log_d"``  :math:`\\log D = -\\mathrm{softplus}(-f)`      negative  a cost: ending early pays
``"logit"``  :math:`\\log D - \\log(1 - D) = f`             either    none built in (AIRL's form)
===========  =============================================  ========  ===========================

On CartPole, whose episodes end when the pole falls, the ``"gail"`` form rewards merely
staying alive: a learner can "imitate" with a discriminator that learned nothing.
Centring the reward of each rollout (subtracting its mean, ``center=True`` in
:func:`~ilcourse.learners.gail.gail`) removes a constant bonus of any sign; chapter 6
measures the bias with a frozen discriminator and removes it with absorbing states.

**Episodes that end.** A terminated episode is treated as entering an absorbing state
that it never leaves (Kostrikov et al. 2019): the discriminator sees the absorbing state as
one more input, labelled by who reaches it (CartPole's expert never fails, so only the
learner does; Acrobot's expert ends every episode at the goal), and the policy step values
a termination as the absorbing reward forever, :math:`\\tilde r_{abs} / (1 - \\gamma)`. Ending an
episode then pays what the data say it should, not what the reward's sign happens to imply.

Inputs are the state, standardised (:class:`~ilcourse.nets.Standardizer`) with **running**
statistics of every state seen (:meth:`Discriminator.observe`: the expert's and the
learner's; the expert's states alone are so concentrated, on CartPole its pole angle varies
by under 0.01 rad, that a learner's pole near the failure angle would sit some 30 standard
deviations away and saturate the network), the action as a one-hot vector, and the absorbing
flag. The last layer starts at zero, so an untrained discriminator says :math:`D = 1/2`
everywhere: the "frozen" control of chapter 6. An optional gradient penalty
:math:`\\lambda\\, \\mathbb E_{\\pi_E}\\|\\nabla_x f\\|^2` on expert inputs (zero-centred,
Mescheder et al. 2018) or an entropy bonus on the Bernoulli output (as in the ``imitation``
library) keeps the discriminator from becoming too sharp.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from .._validation import as_finite_array, check_choice, check_finite_loss, check_int, check_real
from ..nets import Standardizer, mlp

REWARD_FORMS = ("gail", "log_d", "logit")


def implicit_reward(logits, form: str = "logit") -> np.ndarray:
    """The reward :math:`\\tilde r` of each pair from the discriminator's logits, for one of
    :data:`REWARD_FORMS` (another ``form``, or a NaN or infinite logit, is a
    :class:`ValueError`)."""
    check_choice(form, "form", REWARD_FORMS)
    f = torch.as_tensor(as_finite_array(logits, "logits"))
    if form == "gail":
        r = F.softplus(f)  # -log(1 - sigmoid(f))
    elif form == "log_d":
        r = -F.softplus(-f)  # log sigmoid(f)
    else:
        r = f
    return r.numpy()


def discriminator_loss(expert_logits: torch.Tensor, learner_logits: torch.Tensor) -> torch.Tensor:
    """Binary cross-entropy with expert pairs labelled 1 and learner pairs 0 (mean over each
    side, summed)."""
    return F.binary_cross_entropy_with_logits(
        expert_logits, torch.ones_like(expert_logits)
    ) + F.binary_cross_entropy_with_logits(learner_logits, torch.zeros_like(learner_logits))


class Discriminator(nn.Module):
    """:math:`f(s, a)`: an MLP over standardised states, one-hot actions and the absorbing
    flag, trained by :meth:`update`.

    Parameters
    ----------
    obs_dim, n_actions : int
    hidden : tuple of int
    lr : float
        Adam step size.
    grad_penalty : float
        Weight :math:`\\lambda` of the zero-centred gradient penalty on expert inputs (0: off).
    ent_coef : float
        Weight of the entropy bonus on :math:`D`'s Bernoulli output (0: off).

    Raises
    ------
    TypeError, ValueError
        If ``obs_dim`` or ``n_actions`` is not a positive integer, ``hidden`` not a tuple of
        them, ``lr`` not positive, or ``grad_penalty`` or ``ent_coef`` negative;
        :meth:`update` raises a :class:`FloatingPointError` if its loss becomes NaN or
        infinite.
    """

    def __init__(
        self,
        obs_dim: int,
        n_actions: int,
        hidden: tuple[int, ...] = (64, 64),
        lr: float = 3e-4,
        grad_penalty: float = 0.0,
        ent_coef: float = 0.0,
    ) -> None:
        super().__init__()
        check_int(obs_dim, "obs_dim")
        self.n_actions = check_int(n_actions, "n_actions")
        check_real(lr, "lr", low=0.0, low_open=True)
        check_real(grad_penalty, "grad_penalty", low=0.0)
        check_real(ent_coef, "ent_coef", low=0.0)
        self.n_steps = 0  # minibatch steps taken by update(), to name one that diverges
        self.standardizer = Standardizer.identity(obs_dim)  # set by observe()
        self._moments = np.zeros((3, obs_dim))  # count, sum and sum of squares of states seen
        self.net = mlp(obs_dim + n_actions + 1, 1, hidden)  # the last input: absorbing flag
        nn.init.zeros_(self.net[-1].weight)
        nn.init.zeros_(self.net[-1].bias)  # untrained: f = 0, D = 1/2 everywhere
        self.grad_penalty, self.ent_coef = grad_penalty, ent_coef
        self.optimizer = torch.optim.Adam(self.net.parameters(), lr=lr, foreach=True)

    def inputs(self, obs, actions) -> torch.Tensor:
        obs = torch.as_tensor(np.asarray(obs, dtype=np.float32))
        actions = torch.as_tensor(np.asarray(actions, dtype=np.int64))
        d = len(self.standardizer.mean)
        if obs.ndim != 2 or obs.shape[1] != d:
            raise ValueError(f"obs must have shape (n, {d}), got {tuple(obs.shape)}")
        if actions.shape != (obs.shape[0],) or actions.min() < 0 or actions.max() >= self.n_actions:
            raise ValueError(
                f"actions must be {obs.shape[0]} integers in [0, {self.n_actions}), "
                f"got shape {tuple(actions.shape)}"
            )
        one_hot = F.one_hot(actions, self.n_actions).float()
        return torch.cat([self.standardizer(obs), one_hot, torch.zeros(len(obs), 1)], dim=1)

    def absorbing_inputs(self, n: int) -> torch.Tensor:
        """``n`` copies of the absorbing state's input: zero state and action, flag 1."""
        x = torch.zeros(n, len(self.standardizer.mean) + self.n_actions + 1)
        x[:, -1] = 1.0
        return x

    def absorbing_reward(self, form: str = "logit") -> float:
        """The implicit reward per step in the absorbing state (episodes that terminated stay
        there forever)."""
        with torch.no_grad():
            return float(
                implicit_reward(self.net(self.absorbing_inputs(1)).squeeze(-1).numpy(), form)[0]
            )

    def logits(self, obs, actions) -> np.ndarray:
        """:math:`f(s, a)` for a batch, as a numpy array."""
        with torch.no_grad():
            return self.net(self.inputs(obs, actions)).squeeze(-1).numpy()

    def reward(self, obs, actions, form: str = "logit") -> np.ndarray:
        """The implicit reward of each pair (see :func:`implicit_reward`)."""
        return implicit_reward(self.logits(obs, actions), form)

    def observe(self, obs) -> None:
        """Add states to the running statistics that standardise the inputs (the expert's
        states once, then every rollout's).

        The standardizer's mean and spread become those of every state observed so far,
        pooled; between two calls it stays fixed.
        """
        obs = np.asarray(obs, dtype=np.float64)
        self._moments += [np.full(obs.shape[1], len(obs)), obs.sum(axis=0), (obs**2).sum(axis=0)]
        n, total, squares = self._moments
        mean = total / n
        std = np.sqrt(np.maximum(squares / n - mean**2, 1e-12))
        self.standardizer.mean.copy_(torch.as_tensor(mean, dtype=torch.float32))
        self.standardizer.std.copy_(torch.as_tensor(np.maximum(std, 1e-6), dtype=torch.float32))

    def update(
        self,
        expert: tuple[np.ndarray, np.ndarray],
        learner: tuple[np.ndarray, np.ndarray],
        n_updates: int,
        batch_size: int,
        rng: np.random.Generator,
        absorbing: tuple[int, int] = (0, 0),
    ) -> dict:
        """``n_updates`` Adam steps on minibatches drawn from both sides; returns the loss and
        the accuracy on each side.

        ``expert`` and ``learner`` are ``(obs, actions)`` arrays; ``absorbing`` counts the
        absorbing-state samples of each side (one per terminated episode). Accuracy is
        measured on all of them after the updates: the share of expert samples with
        :math:`D > 1/2` and of learner samples with :math:`D < 1/2`, a tie :math:`D = 1/2`
        counting one half (a coin flip), so an untrained discriminator scores 0.5 on both
        sides.
        """
        x_e = torch.cat([self.inputs(*expert), self.absorbing_inputs(absorbing[0])])
        x_l = torch.cat([self.inputs(*learner), self.absorbing_inputs(absorbing[1])])
        losses = []
        for _ in range(n_updates):
            e = x_e[torch.as_tensor(rng.integers(0, len(x_e), batch_size))]
            lrn = x_l[torch.as_tensor(rng.integers(0, len(x_l), batch_size))]
            if self.grad_penalty:
                e.requires_grad_(True)
            f_e, f_l = self.net(e).squeeze(-1), self.net(lrn).squeeze(-1)
            loss = discriminator_loss(f_e, f_l)
            if self.grad_penalty:
                (grad,) = torch.autograd.grad(f_e.sum(), e, create_graph=True)
                loss = loss + self.grad_penalty * grad.pow(2).sum(dim=1).mean()
            if self.ent_coef:
                both = torch.cat([f_e, f_l])
                entropy = torch.distributions.Bernoulli(logits=both).entropy().mean()
                loss = loss - self.ent_coef * entropy
            self.optimizer.zero_grad()
            loss.backward()
            self.optimizer.step()
            losses.append(check_finite_loss(loss.item(), "the GAIL discriminator", self.n_steps))
            self.n_steps += 1
        with torch.no_grad():
            f_e, f_l = self.net(x_e).squeeze(-1), self.net(x_l).squeeze(-1)
            acc_e = float(((f_e > 0).float() + 0.5 * (f_e == 0).float()).mean())
            acc_l = float(((f_l < 0).float() + 0.5 * (f_l == 0).float()).mean())
        return {
            "d_loss": float(np.mean(losses)) if losses else float("nan"),
            "d_acc_expert": acc_e,
            "d_acc_learner": acc_l,
        }
