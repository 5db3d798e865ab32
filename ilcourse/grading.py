"""Grading learners' notebooks for an instructor: ``python -m ilcourse grade NOTEBOOK...``.

Each notebook is executed in a fresh kernel (errors do not stop the run; every cell has a
time limit), then the exercise reports (:mod:`ilcourse.exercises`) and recorded quiz
answers (:func:`ilcourse.quiz.record_answers`) are read from its outputs. An exercise
whose check never produced a report is marked with the reason: the notebook raised an
error first, a cell timed out, or the check cell is missing.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ._validation import check_int
from .exercises import MIME as EXERCISE_MIME
from .exercises import registry
from .quiz import QUIZ_MIME


@dataclass
class Grade:
    """One learner's notebook: per-exercise results and the quiz score."""

    notebook: str
    chapter: int | None
    exercises: dict[str, str] = field(default_factory=dict)
    quiz: str = "not recorded"
    problem: str = ""


def grade_notebook(path: str | Path, timeout: int = 300) -> Grade:
    """Execute ``path`` and collect its exercise reports and quiz answers (never raises for a
    broken notebook: what went wrong is the grade's ``problem``).

    Parameters
    ----------
    path : str or Path
        The learner's notebook; its name starts with the chapter number (``01_...``).
    timeout : int, optional
        Time limit of one cell in seconds.

    Raises
    ------
    TypeError
        If ``timeout`` is not an integer.
    ValueError
        If ``timeout`` is not positive (there is no unlimited run: a hanging cell would stop
        the whole class's grading).
    """
    check_int(timeout, "timeout")
    import nbformat
    from nbclient import NotebookClient
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    path = Path(path)
    chapter = int(path.name[:2]) if path.name[:2].isdigit() else None
    grade = Grade(str(path), chapter)
    try:
        nb = nbformat.read(path, as_version=4)
    except Exception as err:  # unreadable file: report, do not crash the whole class's grading
        grade.problem = f"unreadable notebook ({type(err).__name__}: {err})"
    else:
        client = NotebookClient(
            nb,
            timeout=timeout,
            allow_errors=True,
            kernel_name="python3",
            resources={"metadata": {"path": str(path.parent)}},
        )
        try:
            client.execute()
        except CellTimeoutError:
            grade.problem = f"a cell ran longer than {timeout} s"
        except DeadKernelError as err:
            grade.problem = f"the kernel died ({err})"
        if not grade.problem:
            grade.problem = _first_error(nb)
        _collect(nb, grade)
    expected = [name for name, ex in registry().items() if ex.chapter == chapter]
    for name in expected:
        grade.exercises.setdefault(
            name, f"not run ({grade.problem})" if grade.problem else "no check cell"
        )
    return grade


def _first_error(nb) -> str:
    for i, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                return f"error in cell {i}: {out.get('ename')}: {out.get('evalue')}"
    return ""


def _collect(nb, grade: Grade) -> None:
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            meta = out.get("metadata", {})
            if EXERCISE_MIME in meta:
                rec = meta[EXERCISE_MIME]
                grade.exercises[rec["exercise"]] = (
                    rec["status"]
                    if rec["status"] == "not attempted"
                    else f"{rec['passed']}/{rec['cases']}"
                )
            if QUIZ_MIME in meta:
                rec = meta[QUIZ_MIME]
                grade.quiz = f"{rec['correct']}/{rec['total']}"


def format_grades(grades: list[Grade]) -> str:
    """A table: one row per notebook, one column per exercise, then the quiz score and any
    problem."""
    exercises = sorted({name for g in grades for name in g.exercises})
    headers = ["notebook", *exercises, "quiz", "problem"]
    rows = [
        [g.notebook, *(g.exercises.get(e, "-") for e in exercises), g.quiz, g.problem or "-"]
        for g in grades
    ]
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    lines = [
        "  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)),
        "  ".join("-" * w for w in widths),
    ]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    return "\n".join(lines)
