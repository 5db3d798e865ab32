"""Autograded exercises: a learner's function checked against the package's reference.

An :class:`Exercise` names a reference implementation, the learner's function in the
chapter's notebook, and a generator of test cases drawn from a random generator (each case
with a hint for when it fails and its points). :func:`check` runs a learner's function on
the *practice* cases (seed :data:`PRACTICE_SEED`, the same on every run, so a notebook's
stored output is reproducible) and returns a :class:`Report`, which a notebook displays as
a table of passed and failed cases. A stub that still raises ``NotImplementedError`` (or
returns ``None``) is reported as *not attempted*, without raising; a case still running
after :data:`CASE_TIMEOUT` seconds (an endless loop) is reported as *timed out* (and stopped,
in a notebook's main thread; elsewhere abandoned, see :func:`_call_with_time_limit`).

The instructor's grader (:mod:`ilcourse.grading`) draws fresh cases from a seed the learner
never saw, calls the learner's function in the submission's kernel and scores what comes
back with the same :func:`score` in its own process: a report displayed by a notebook is
feedback for the learner, never a grade. Exercises are registered by name in a
:class:`~ilcourse.registry.Registry`, one module per chapter.
"""

from __future__ import annotations

import copy
import html
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import check_callable, check_int, check_real
from ..display import FEEDBACK_COLORS
from ..registry import Registry

# The random seed of the practice cases that a notebook's check() runs (grading uses others).
PRACTICE_SEED = 0

# Time limit of one case, in seconds. Every reference solution runs a case in under 25 ms and
# a learner's pure-Python loops in about 0.1 s: 10 s only stops a function that never returns.
CASE_TIMEOUT = 10.0


@dataclass(frozen=True)
class Case:
    """One test case: keyword arguments for the function, a hint shown if it fails, and the
    points it is worth."""

    name: str
    kwargs: dict
    hint: str
    points: int = 1


@dataclass(frozen=True)
class Exercise:
    """An exercise: the reference solution and the cases it is checked on.

    Attributes
    ----------
    name : str
        The exercise's name, as :func:`check` takes it.
    chapter : int
        The chapter whose notebook poses it.
    function : str
        The name of the learner's function in that notebook (the grader calls it).
    reference : callable
        The package's solution, called with a case's keyword arguments.
    cases : callable
        ``cases(rng)``: the list of :class:`Case` drawn with the ``numpy`` generator ``rng``.
    solutions : tuple of callables
        The package functions the exercise asks the learner to write: a learner's function
        that runs one of them (or ``reference``) is flagged by the grader.
    compare : callable
        ``compare(expected, got)``: whether the learner's result is right.
    """

    name: str
    chapter: int
    function: str
    reference: Callable[..., Any]
    cases: Callable[[np.random.Generator], list[Case]]
    solutions: tuple[Callable[..., Any], ...] = ()
    compare: Callable[[Any, Any], bool] = field(
        default=lambda expected, got: _allclose(expected, got)
    )

    def draw_cases(self, seed: int) -> list[Case]:
        """The cases drawn from ``seed`` (the same seed gives the same cases)."""
        return self.cases(np.random.default_rng(seed))

    @property
    def watched(self) -> tuple[Callable[..., Any], ...]:
        """The functions whose use flags a learner's function: ``reference`` and
        ``solutions``."""
        return (self.reference, *self.solutions)


@dataclass(frozen=True)
class CaseResult:
    name: str
    passed: bool
    detail: str
    points: int = 1


@dataclass(frozen=True)
class Outcome:
    """What one call of a learner's function did: ``kind`` is "returned" (with ``value``),
    "raised" (with ``error``, the exception's type and message), "not implemented" or
    "timed out" (with ``error``). ``used_reference`` says whether the call ran one of the
    exercise's :attr:`Exercise.watched` functions (only the grader watches)."""

    kind: str
    value: Any = None
    error: str = ""
    used_reference: bool = False


@dataclass(frozen=True)
class Report:
    """Outcome of :func:`check` or of the grader: ``status`` is "passed", "failed",
    "not attempted" or (the grader only: no result came back) "not run"; ``flags`` lists
    what a grader should look at (e.g. the learner's function ran the package's own
    solution); ``max_points`` is the points of all the cases."""

    exercise: str
    chapter: int
    status: str
    results: tuple[CaseResult, ...] = ()
    flags: tuple[str, ...] = ()
    max_points: int = 0

    @property
    def n_passed(self) -> int:
        return sum(r.passed for r in self.results)

    @property
    def n_cases(self) -> int:
        return len(self.results)

    @property
    def points(self) -> int:
        """Points of the passed cases."""
        return sum(r.points for r in self.results if r.passed)

    @property
    def credit(self) -> int:
        """Points that count towards a grade: :attr:`points`, or none while flagged (the
        instructor looks first)."""
        return 0 if self.flags else self.points

    def __str__(self) -> str:
        if self.status == "not attempted":
            return (
                f"{self.exercise}: not attempted yet (replace the NotImplementedError with "
                "your code, then re-run this cell)"
            )
        lines = [f"{self.exercise}: {self.n_passed}/{self.n_cases} cases passed"]
        lines += [f"  flagged: {flag}" for flag in self.flags]
        lines += [
            f"  {'PASS' if r.passed else 'FAIL'}  {r.name}"
            + ("" if r.passed else f" -- {r.detail}")
            for r in self.results
        ]
        return "\n".join(lines)

    def _repr_mimebundle_(self, include=None, exclude=None) -> dict:
        return {"text/plain": str(self), "text/html": self._html()}

    def _html(self) -> str:
        tone = {"passed": "right", "failed": "wrong"}.get(self.status, "neutral")
        colour = FEEDBACK_COLORS[tone]
        head = html.escape(str(self).splitlines()[0])
        rows = "".join(
            f"<tr><td>{'&#10004;' if r.passed else '&#10008;'}</td><td>{html.escape(r.name)}</td>"
            f"<td>{'' if r.passed else html.escape(r.detail)}</td></tr>"
            for r in self.results
        )
        table = f"<table><tr><th></th><th>case</th><th>hint</th></tr>{rows}</table>" if rows else ""
        return (
            f'<div class="ilcourse-exercise"><p style="color:{colour}"><b>{head}</b></p>'
            f"{table}</div>"
        )


_REGISTRY: Registry[Exercise] = Registry("exercise", __package__)


def register(exercise: Exercise) -> Exercise:
    """Add an exercise to the registry (each chapter's module calls this once per exercise)."""
    return _REGISTRY.add(exercise.name, exercise)


def registry() -> dict[str, Exercise]:
    """All exercises, by name."""
    return _REGISTRY.entries()


def check(
    name: str,
    fn: Callable[..., Any] | None,
    timeout: float = CASE_TIMEOUT,
    seed: int = PRACTICE_SEED,
) -> Report:
    """Run the learner's ``fn`` on the cases of exercise ``name`` drawn from ``seed`` and
    compare with the reference.

    Never raises because of what the learner's function does: an exception in a case fails
    that case and its message is reported; ``NotImplementedError`` (or ``None`` as the result, or no
    function at all) on the first case means *not attempted*. A case still running after
    ``timeout`` seconds fails as *timed out* (stopped in the main thread, abandoned elsewhere).
    Each call gets a copy of the case's arguments.

    Parameters
    ----------
    name : str
        The exercise (see :func:`registry`).
    fn : callable or None
        The learner's function, called with each case's keyword arguments.
    timeout : float, optional
        Time limit of one case in seconds (default :data:`CASE_TIMEOUT`).
    seed : int, optional
        Seed of the cases (default :data:`PRACTICE_SEED`, the practice cases).

    Raises
    ------
    KeyError
        If there is no exercise ``name``.
    TypeError
        If ``fn`` is neither callable nor None, or ``timeout`` is not a number or ``seed``
        not an integer.
    ValueError
        If ``timeout`` is not positive and finite, or ``seed`` is negative.
    """
    ex = _REGISTRY.get(name)
    timeout = check_real(timeout, "timeout", low=0.0, low_open=True)
    seed = check_int(seed, "seed", minimum=0)
    cases = ex.draw_cases(seed)
    if fn is None:
        return score(ex, cases, [])
    check_callable(fn, "fn")
    outcomes: list[Outcome] = []
    for case in cases:  # a copy: a function that changes its input must not change the case
        outcomes.append(run_case(fn, copy.deepcopy(case.kwargs), timeout))
        if len(outcomes) == 1 and _stops(outcomes[0]):
            break
    return score(ex, cases, outcomes)


def run_case(fn: Callable[..., Any], kwargs: dict, timeout: float) -> Outcome:
    """Call ``fn(**kwargs)`` with a time limit and say what happened (never raises because of
    what ``fn`` does)."""
    try:
        return Outcome("returned", _call_with_time_limit(fn, kwargs, timeout))
    except NotImplementedError:
        return Outcome("not implemented")
    except CaseTimeout as err:
        return Outcome("timed out", error=str(err))
    except Exception as err:  # the learner's bug is reported, never raised
        return Outcome("raised", error=f"{type(err).__name__}: {err}")


def _stops(first: Outcome) -> bool:
    """Whether the first case's outcome means *not attempted* (no need to run the rest)."""
    return first.kind == "not implemented" or (first.kind == "returned" and first.value is None)


def score(ex: Exercise, cases: list[Case], outcomes: list[Outcome]) -> Report:
    """The :class:`Report` of ``outcomes`` (one per case, in order) against the reference.

    Empty ``outcomes`` (no function), or a first outcome that is ``NotImplementedError`` or
    ``None``, is *not attempted*. Otherwise each case passes when ``ex.compare(expected,
    got)`` is true, with ``expected`` the reference's result computed here; a comparison that
    raises fails the case. The report is flagged when any call ran one of the package's
    solutions (:attr:`Exercise.watched`).
    """
    max_points = sum(c.points for c in cases)
    if not outcomes or _stops(outcomes[0]):
        return Report(ex.name, ex.chapter, "not attempted", max_points=max_points)
    results = []
    for case, outcome in zip(cases, outcomes, strict=True):
        if outcome.kind == "returned":
            ok = _safe_compare(ex.compare, ex.reference(**case.kwargs), outcome.value)
            detail = "" if ok else case.hint
        elif outcome.kind == "not implemented":
            ok, detail = False, "raised NotImplementedError"
        elif outcome.kind == "timed out":
            ok, detail = False, f"{outcome.error}. Hint: {case.hint}"
        else:
            ok, detail = False, f"raised {outcome.error}. Hint: {case.hint}"
        results.append(CaseResult(case.name, ok, detail, case.points))
    flags = ("runs the package's own solution",) if any(o.used_reference for o in outcomes) else ()
    status = "passed" if all(r.passed for r in results) else "failed"
    return Report(ex.name, ex.chapter, status, tuple(results), flags, max_points)


class CaseTimeout(BaseException):
    """A case ran past its time limit (a ``BaseException``, so that the learner's own
    ``except Exception`` cannot swallow it)."""

    def __init__(self, seconds: float) -> None:
        super().__init__(f"timed out: no result after {seconds:g} s (an endless loop?)")


def _call_with_time_limit(fn: Callable[..., Any], kwargs: dict, seconds: float) -> Any:
    """``fn(**kwargs)``, stopped with :class:`CaseTimeout` after ``seconds``.

    In the main thread (a notebook's cells run there) a ``SIGALRM`` timer interrupts even a
    pure-Python endless loop; the previous handler, and any timer already running, are
    restored afterwards. Elsewhere (another thread, or Windows, which has no ``SIGALRM``)
    ``fn`` runs in a helper thread, abandoned still running when the time is up.
    """
    if not hasattr(signal, "setitimer") or threading.current_thread() != threading.main_thread():
        return _call_in_thread(fn, kwargs, seconds)

    def on_alarm(signum, frame):
        raise CaseTimeout(seconds)

    previous = signal.signal(signal.SIGALRM, on_alarm)
    start, (outer, interval) = time.monotonic(), signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        try:
            return fn(**kwargs)
        finally:
            signal.setitimer(signal.ITIMER_REAL, 0)
    finally:
        signal.signal(signal.SIGALRM, previous)
        if outer:  # a timer of someone else's was running: give back what is left of it
            signal.setitimer(
                signal.ITIMER_REAL, max(outer - (time.monotonic() - start), 1e-3), interval
            )


def _call_in_thread(fn: Callable[..., Any], kwargs: dict, seconds: float) -> Any:
    outcome: dict[str, Any] = {}

    def target() -> None:
        try:
            outcome["value"] = fn(**kwargs)
        except BaseException as err:  # handed to the caller below
            outcome["error"] = err

    worker = threading.Thread(target=target, daemon=True)
    worker.start()
    worker.join(seconds)
    if worker.is_alive():
        raise CaseTimeout(seconds)
    if "error" in outcome:
        raise outcome["error"]
    return outcome["value"]


def _safe_compare(compare, expected, got) -> bool:
    try:
        return bool(compare(expected, got))
    except Exception:
        return False


def _allclose(expected, got) -> bool:
    got = np.asarray(got, dtype=float)
    expected = np.asarray(expected, dtype=float)
    return got.shape == expected.shape and bool(np.allclose(got, expected, atol=1e-8))
