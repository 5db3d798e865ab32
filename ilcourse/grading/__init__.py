"""Grading learners' notebooks for an instructor: ``python -m ilcourse grade NOTEBOOK...``.

Each submission runs in a sandbox (:mod:`~ilcourse.grading.sandbox`), then the grader calls
its exercise functions on cases drawn from a grading seed and scores the results itself
(:mod:`~ilcourse.grading.grader`); :mod:`~ilcourse.grading.gradebook` prints the table and
writes the CSV gradebook. :func:`grade_class` grades many submissions, in parallel if asked,
with a progress bar on stderr if asked (one tick per graded submission).
"""

from __future__ import annotations

from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

from .._validation import check_instance, check_int
from ..exercises.core import CASE_TIMEOUT
from ..progress import track
from .gradebook import format_grades, submission_ids, write_csv
from .grader import Grade, grade_notebook
from .sandbox import Limits, Sandbox, bubblewrap_works

__all__ = [
    "Grade",
    "Limits",
    "Sandbox",
    "bubblewrap_works",
    "format_grades",
    "grade_class",
    "grade_notebook",
    "submission_ids",
    "write_csv",
]


def grade_class(
    paths: list[str | Path],
    seed: int,
    timeout: int = 300,
    sandbox: Sandbox | None = None,
    jobs: int = 1,
    case_timeout: float = CASE_TIMEOUT,
    progress: bool = False,
) -> list[Grade]:
    """Grade every submission in ``paths`` (in that order), ``jobs`` at a time, each in its
    own sandbox and kernel; with ``progress``, a bar on stderr ticks once per graded
    submission, as it finishes. See :func:`grade_notebook` for the other parameters.

    Raises
    ------
    TypeError, ValueError
        If ``jobs`` is not a positive integer or ``progress`` not a bool (or as
        :func:`grade_notebook`).
    """
    jobs = check_int(jobs, "jobs", minimum=1)
    check_instance(progress, bool, "progress")
    sandbox = Sandbox() if sandbox is None else sandbox
    if jobs == 1 or len(paths) == 1:
        tracked = track(paths, desc="grading", unit="notebook", progress=progress)
        return [grade_notebook(p, seed, timeout, sandbox, case_timeout) for p in tracked]
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [
            pool.submit(grade_notebook, p, seed, timeout, sandbox, case_timeout) for p in paths
        ]
        done = as_completed(futures)  # the bar ticks as each submission finishes
        for _ in track(done, desc="grading", total=len(paths), unit="notebook", progress=progress):
            pass
        return [f.result() for f in futures]
