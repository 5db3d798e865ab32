"""Progress of the long runs: one tick per run on stderr, only when asked.

The command line (``reproduce`` and ``grade``) and the benchmarks ask when stderr is a
terminal (:func:`on_a_terminal`; ``--progress`` and ``--no-progress`` decide otherwise), so a
log or a pipe gets no bar. A library call is silent unless it passes ``progress=True``, so the
chapters, which call the same experiments, store no progress output. The bar is
``tqdm.auto``'s: text on stderr in a terminal, a widget in a notebook. tqdm is imported only
when a bar is shown, and joblib only by :func:`parallel_runs`, so ``import ilcourse`` stays
light.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

from ._validation import check_instance

T = TypeVar("T")


def on_a_terminal() -> bool:
    """Whether stderr is a terminal: a command's default for showing progress (as tqdm's own
    ``disable=None``)."""
    return sys.stderr is not None and sys.stderr.isatty()


def track(
    iterable: Iterable[T],
    *,
    desc: str,
    total: int | None = None,
    unit: str = "run",
    progress: bool = False,
) -> Iterable[T]:
    """``iterable`` itself, or with ``progress`` the same items behind a progress bar that
    ticks once per item.

    Parameters
    ----------
    iterable : iterable
        The runs (or anything iterated over); its items are passed on unchanged, in order.
    desc : str
        The bar's label (an experiment's name, ``"grading"``).
    total : int, optional
        The number of items, for an iterable without ``len`` (a generator).
    unit : str
        What one tick counts (``"run"``, ``"notebook"``).
    progress : bool
        Show the bar (on stderr; a widget in a notebook). False: nothing is shown.

    Raises
    ------
    TypeError
        If ``progress`` is not a bool.
    """
    if not check_instance(progress, bool, "progress"):
        return iterable
    from tqdm.auto import tqdm

    return tqdm(iterable, desc=desc, total=total, unit=unit, file=sys.stderr)


def parallel_runs(
    func: Callable[..., T],
    arguments: Sequence[tuple[Any, ...]],
    *,
    jobs: int,
    desc: str,
    progress: bool = False,
) -> list[T]:
    """``[func(*args) for args in arguments]``, computed by ``joblib.Parallel(n_jobs=jobs)``
    (so any joblib backend can take the runs), in the order of ``arguments`` whatever the
    number of jobs; with ``progress``, one tick per run as its result comes in (:func:`track`).

    Raises
    ------
    TypeError
        If ``progress`` is not a bool.
    """
    check_instance(progress, bool, "progress")
    from joblib import Parallel, delayed

    results = Parallel(n_jobs=jobs, return_as="generator")(
        delayed(func)(*args) for args in arguments
    )
    return list(track(results, desc=desc, total=len(arguments), progress=progress))
