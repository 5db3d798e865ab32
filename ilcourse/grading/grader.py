"""Grading one submission: execute it in its sandbox, then run the exercises from outside.

:func:`grade_notebook` executes a learner's notebook cell by cell in a sandboxed kernel
(:mod:`ilcourse.grading.sandbox`); errors do not stop the run, a cell past its time limit
is interrupted. Then, in that same kernel, it calls each of the chapter's exercise
functions (:attr:`ilcourse.exercises.Exercise.function`) on cases drawn from the grading
seed, and scores the results in the grader's own process against the package's reference
(:func:`ilcourse.exercises.score`). The quiz answers the learner recorded
(:func:`ilcourse.quiz.record_answers`) are scored again from the answers alone. Nothing a
notebook displays about its own score counts.
"""

from __future__ import annotations

import inspect
import json
import pickle
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from jupyter_core.utils import run_sync

from .._validation import check_instance, check_int, check_real
from ..exercises import Outcome, Report, registry, score
from ..exercises.core import CASE_TIMEOUT, Case, Exercise
from ..quiz import QUIZ_MIME, Quiz, load_quiz, quiz_path, score_answers
from . import harness
from .sandbox import Sandbox


@dataclass
class Grade:
    """One submission's grade.

    Attributes
    ----------
    notebook : str
        The submission's path.
    chapter : int or None
        The chapter, from the file name (``01_...``).
    exercises : dict of str to Report
        The grader's report of each of the chapter's exercises.
    quiz_correct, quiz_total : int or None
        Quiz answers scored correct, out of the quiz's questions (None: nothing recorded).
    problems : list of str
        What went wrong running the notebook, if anything (:attr:`problem` joins them).
    """

    notebook: str
    chapter: int | None
    exercises: dict[str, Report] = field(default_factory=dict)
    quiz_correct: int | None = None
    quiz_total: int | None = None
    problems: list[str] = field(default_factory=list)

    @property
    def problem(self) -> str:
        return "; ".join(self.problems)

    @property
    def quiz(self) -> str:
        if self.quiz_total is None:
            return "not recorded"
        return f"{self.quiz_correct}/{self.quiz_total}"

    @property
    def points(self) -> int:
        """Exercise points credited (none for a flagged exercise) plus quiz answers correct."""
        return sum(r.credit for r in self.exercises.values()) + (self.quiz_correct or 0)

    @property
    def possible(self) -> int:
        quiz = self.quiz_total if self.quiz_total is not None else _quiz_size(self.chapter)
        return sum(r.max_points for r in self.exercises.values()) + quiz

    @property
    def flags(self) -> list[str]:
        return [f"{name}: {flag}" for name, r in self.exercises.items() for flag in r.flags]


def grade_notebook(
    path: str | Path,
    seed: int,
    timeout: int = 300,
    sandbox: Sandbox | None = None,
    case_timeout: float = CASE_TIMEOUT,
) -> Grade:
    """Execute the submission ``path`` in ``sandbox`` and grade it (never raises for a
    broken submission: what went wrong is listed in the grade's ``problems``).

    Parameters
    ----------
    path : str or Path
        The learner's notebook; its name starts with the chapter number (``01_...``).
    seed : int
        The grading seed (see :func:`grading_cases`).
    timeout : int, optional
        Time limit of one cell in seconds; a cell past it is interrupted.
    sandbox : Sandbox, optional
        Where the kernel runs (default: ``Sandbox()``, bubblewrap when available).
    case_timeout : float, optional
        Time limit of one call of a learner's function, in seconds.

    Raises
    ------
    TypeError
        If ``seed`` or ``timeout`` is not an integer, ``case_timeout`` not a number or
        ``sandbox`` not a Sandbox.
    ValueError
        If ``seed`` is negative or a time limit not positive.
    """
    seed = check_int(seed, "seed", minimum=0)
    check_int(timeout, "timeout")
    case_timeout = check_real(case_timeout, "case_timeout", low=0.0, low_open=True)
    sandbox = Sandbox() if sandbox is None else check_instance(sandbox, Sandbox, "sandbox")
    path = Path(path)
    chapter = int(path.name[:2]) if path.name[:2].isdigit() else None
    grade = Grade(str(path), chapter)
    exercises = [ex for ex in registry().values() if ex.chapter == chapter]
    quiz = _quiz(chapter)  # read before the submission runs (it could change the file)
    try:
        nb = _read(path)
        root = sandbox.prepare(path)
    except (OSError, ValueError) as err:  # unreadable or oversized: report, grade the rest
        grade.problems.append(str(err))
        nb = None
    if nb is not None:
        try:
            limits = (timeout, case_timeout)
            # jupyter_core's runner, which also works under a running event loop (e.g.
            # inside Playwright's or Jupyter's own): it then runs in a thread of its own.
            run_sync(_run)(nb, root, sandbox, exercises, seed, limits, grade)
        finally:
            shutil.rmtree(root, ignore_errors=True)
        _score_quiz(nb, quiz, grade)
    for i, ex in enumerate(exercises):
        if ex.name not in grade.exercises:
            possible = sum(c.points for c in grading_cases(ex, seed, i))
            grade.exercises[ex.name] = Report(ex.name, ex.chapter, "not run", max_points=possible)
    return grade


def _read(path: Path):
    import nbformat

    try:
        return nbformat.read(path, as_version=4)
    except Exception as err:  # nbformat raises many kinds for a malformed file
        raise ValueError(f"unreadable notebook ({type(err).__name__}: {err})") from err


async def _run(
    nb, root: Path, sandbox: Sandbox, exercises, seed: int, limits: tuple, grade: Grade
) -> None:
    """Execute ``nb`` in a kernel in ``sandbox``, then grade ``exercises`` in it; ``limits``
    are the time limits of a cell and of a call of a learner's function."""
    timeout, case_timeout = limits
    from nbclient import NotebookClient
    from nbclient.exceptions import CellTimeoutError, DeadKernelError

    client = NotebookClient(
        nb,
        timeout=timeout,
        allow_errors=True,
        interrupt_on_timeout=True,
        kernel_name="python3",
        resources={"metadata": {"path": str(root / "submission")}},
    )
    client.km = sandbox.kernel_manager(root)
    with open(root / "kernel.log", "wb") as log:
        try:
            env = sandbox.environment(root)
            async with client.async_setup_kernel(env=env, stdout=log, stderr=log):
                for index, cell in enumerate(nb.cells):
                    await client.async_execute_cell(cell, index)
                    if _interrupted(cell):
                        grade.problems.append(f"cell {index} ran longer than {timeout} s")
                first = _first_error(nb)
                if first and not any(p.startswith(f"cell {first[0]} ") for p in grade.problems):
                    grade.problems.append(f"error in cell {first[0]}: {first[1]}")
                for i, ex in enumerate(exercises):
                    cases = grading_cases(ex, seed, i)
                    grade.exercises[ex.name] = await _grade_exercise(
                        client, root, ex, cases, case_timeout
                    )
        except DeadKernelError:
            grade.problems.append(_death(root / "kernel.log"))
        except CellTimeoutError:
            grade.problems.append(f"the kernel did not answer within {timeout} s")
        except RuntimeError as err:  # e.g. the kernel could not start in the sandbox
            grade.problems.append(f"the kernel failed: {err}{_last_words(root / 'kernel.log')}")


def _interrupted(cell) -> bool:
    return any(
        out.get("output_type") == "error" and out.get("ename") == "KeyboardInterrupt"
        for out in cell.get("outputs", [])
    )


def _first_error(nb) -> tuple[int, str] | None:
    for i, cell in enumerate(nb.cells):
        for out in cell.get("outputs", []):
            if out.get("output_type") == "error":
                return i, f"{out.get('ename')}: {out.get('evalue')}"
    return None


def _last_words(log: Path) -> str:
    """The last line of the kernel's own output, if it wrote any."""
    lines = log.read_text(errors="replace").strip().splitlines() if log.exists() else []
    return f" (the kernel said: {lines[-1][:300]})" if lines else ""


def _death(log: Path) -> str:
    text = log.read_text(errors="replace") if log.exists() else ""
    if "MemoryError" in text:
        return "the kernel died: out of memory (the sandbox's memory limit)"
    return "the kernel died (a resource limit: CPU time, memory or processes?)"


async def _grade_exercise(
    client, root: Path, ex: Exercise, cases: list[Case], case_timeout: float
) -> Report:
    """Have the kernel call the learner's function of ``ex`` on ``cases``, and score the
    results here."""
    import nbformat

    run = root / "run"
    cases_path, results_path = run / f"{ex.name}.cases.pkl", run / f"{ex.name}.results.json"
    with open(cases_path, "wb") as f:
        pickle.dump([c.kwargs for c in cases], f)
    watched = [_code_id(fn) for fn in ex.watched]
    source = (
        f"exec(compile({inspect.getsource(harness)!r}, '<ilcourse grader>', 'exec'), "
        f"_ilcourse_grader := {{}})\n"
        f"_ilcourse_grader['run_exercise'](globals(), {ex.function!r}, {str(cases_path)!r}, "
        f"{str(results_path)!r}, {watched!r}, {case_timeout!r})\n"
        "del _ilcourse_grader"
    )
    cell = nbformat.v4.new_code_cell(source)
    client.nb.cells.append(cell)  # (nbclient stores a cell's outputs in the notebook)
    try:
        await client.async_execute_cell(cell, len(client.nb.cells) - 1)
    finally:
        client.nb.cells.pop()
    outcomes = _read_outcomes(results_path)
    if isinstance(outcomes, list):
        return score(ex, cases, outcomes)
    why = f"no function {ex.function}" if outcomes == "missing" else "no result came back"
    status = "not attempted" if outcomes == "missing" else "not run"
    return Report(
        ex.name, ex.chapter, status, flags=(why,), max_points=sum(c.points for c in cases)
    )


def grading_cases(ex: Exercise, seed: int, index: int) -> list[Case]:
    """The cases of ``ex``, the ``index``-th exercise of its chapter, for grading seed
    ``seed``: drawn from ``SeedSequence(seed, spawn_key=(index,))``, a stream of its own, not
    that of the practice cases of :func:`ilcourse.exercises.check` (``--seed 0`` included;
    a small edge case can still repeat a practice input by chance)."""
    return ex.cases(np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(index,))))


def _code_id(fn) -> list:
    code = inspect.unwrap(fn).__code__
    return [code.co_filename, code.co_firstlineno, code.co_name]


def _read_outcomes(path: Path) -> list[Outcome] | str | None:
    """The kernel's results (JSON only; too large or malformed counts as none)."""
    if not path.exists() or path.stat().st_size > harness.MAX_RESULT_BYTES:
        return None
    try:
        data = json.loads(path.read_text())
        if data.get("missing"):
            return "missing"
        return [
            Outcome(
                str(o["kind"]),
                harness.decode(o["value"]),
                str(o["error"]),
                bool(o["used_reference"]),
            )
            for o in data["outcomes"]
        ]
    except (ValueError, KeyError, TypeError, AttributeError):
        return None


def _score_quiz(nb, quiz: Quiz | None, grade: Grade) -> None:
    """Score the last recorded answers again, from the answers alone, against ``quiz``."""
    recorded = [
        out["metadata"][QUIZ_MIME]
        for cell in nb.cells
        for out in cell.get("outputs", [])
        if QUIZ_MIME in out.get("metadata", {})
    ]
    if quiz is None or not recorded:
        return
    rec = recorded[-1]
    try:
        if rec.get("chapter") != grade.chapter:
            raise ValueError(f"answers recorded for chapter {rec.get('chapter')}")
        if not isinstance(rec.get("answers"), dict):
            raise ValueError("the record holds no answers")
        scored = score_answers(quiz, rec["answers"])
    except (TypeError, ValueError, KeyError, AttributeError) as err:
        grade.problems.append(f"quiz answers not readable ({err})")
        return
    grade.quiz_correct, grade.quiz_total = len(scored.correct), scored.total


def _quiz(chapter: int | None) -> Quiz | None:
    """The quiz of ``chapter``, or None if it has none."""
    if chapter is None:
        return None
    try:
        return load_quiz(quiz_path(chapter))
    except FileNotFoundError:
        return None


def _quiz_size(chapter: int | None) -> int:
    quiz = _quiz(chapter)
    return 0 if quiz is None else len(quiz.questions)
