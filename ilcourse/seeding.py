"""The course's one seeding rule: every seed is spawned from one ``numpy.random.SeedSequence``.

An experiment, a learner or a rollout takes one ``seed`` (an int, a
``numpy.random.SeedSequence`` or ``None`` for fresh entropy) and splits it, by purpose, into
independent children with :func:`spawn`: one for the demonstrations, one for training, one for
evaluation, one per episode or per repetition. Two runs with the same seed are the same run;
two children never share a stream, and no seed is ever made by adding an offset.

:func:`spawn` is a pure function: the same seed gives the same children however often it is
split, so a run's numbers never depend on what ran before it with the same seed. (numpy's own
``SeedSequence.spawn`` counts the children it has handed out and gives new ones on every
call; :func:`spawn` builds the children from the parent's entropy and spawn key instead, which
is what ``SeedSequence.spawn`` returns on its first call.) Two consumers that should not share
a stream therefore take different children of one split, never the same seed.
"""

from __future__ import annotations

import numpy as np

from ._validation import check_int

Seed = int | np.random.SeedSequence | None


def seed_sequence(seed: Seed) -> np.random.SeedSequence:
    """``seed`` as a ``SeedSequence`` (a ``SeedSequence`` is returned as it is)."""
    if isinstance(seed, np.random.SeedSequence):
        return seed
    if seed is not None and (
        isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0
    ):
        raise ValueError(
            "seed must be a non-negative integer, a numpy.random.SeedSequence or None, "
            f"got {seed!r}"
        )
    return np.random.SeedSequence(None if seed is None else int(seed))


def spawn(seed: Seed, n: int) -> list[np.random.SeedSequence]:
    """``n`` independent child seeds of ``seed``, in a fixed order; the same on every call
    (``spawn(seed, n)[:k] == spawn(seed, k)``)."""
    n = check_int(n, "n")
    parent = seed_sequence(seed)
    return [
        np.random.SeedSequence(
            parent.entropy, spawn_key=(*parent.spawn_key, i), pool_size=parent.pool_size
        )
        for i in range(n)
    ]


def generator(seed: Seed) -> np.random.Generator:
    """A ``numpy.random.Generator`` seeded by ``seed``."""
    return np.random.default_rng(seed_sequence(seed))


def as_int(seed: Seed) -> int:
    """A 32-bit integer drawn from ``seed``, for APIs that take an int (``env.reset(seed=)``,
    ``torch.manual_seed``)."""
    return int(seed_sequence(seed).generate_state(1)[0])
