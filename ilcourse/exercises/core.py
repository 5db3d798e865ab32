"""Autograded exercises: a learner's function checked against the package's reference.

An :class:`Exercise` names a reference implementation and a generator of hidden test
cases (each with a hint for when it fails). :func:`check` runs a learner's function on
every case and returns a :class:`Report`, which a notebook displays as a table of
passed and failed cases. A stub that still raises ``NotImplementedError`` (or returns
``None``) is reported as *not attempted*, without raising; a case still running after
:data:`CASE_TIMEOUT` seconds (an endless loop) is stopped and reported as *timed out*.
Each report also carries a machine-readable copy (in the output's metadata, under the key
:data:`MIME`) that ``python -m ilcourse grade`` collects from executed notebooks. Exercises
are registered by name in a :class:`~ilcourse.registry.Registry`, one module per chapter.
"""

from __future__ import annotations

import html
import signal
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validation import check_callable, check_real
from ..registry import Registry

MIME = "application/vnd.ilcourse.exercise+json"

# Time limit of one case, in seconds. Every reference solution runs a case in under 25 ms and
# a learner's pure-Python loops in about 0.1 s: 10 s only stops a function that never returns.
CASE_TIMEOUT = 10.0


@dataclass(frozen=True)
class Case:
    """One hidden test case: keyword arguments for the function, and a hint shown if it fails."""

    name: str
    kwargs: dict
    hint: str


@dataclass(frozen=True)
class Exercise:
    """An exercise: the reference solution and the cases it is checked on."""

    name: str
    chapter: int
    reference: Callable[..., Any]
    cases: Callable[[], list[Case]]
    compare: Callable[[Any, Any], bool] = field(
        default=lambda expected, got: _allclose(expected, got)
    )


@dataclass(frozen=True)
class CaseResult:
    name: str
    passed: bool
    detail: str


@dataclass(frozen=True)
class Report:
    """Outcome of :func:`check`: ``status`` is "passed", "failed" or "not attempted"."""

    exercise: str
    chapter: int
    status: str
    results: tuple[CaseResult, ...] = ()

    @property
    def n_passed(self) -> int:
        return sum(r.passed for r in self.results)

    @property
    def n_cases(self) -> int:
        return len(self.results)

    def record(self) -> dict:
        """The machine-readable form the grader reads."""
        return {
            "exercise": self.exercise,
            "chapter": self.chapter,
            "status": self.status,
            "passed": self.n_passed,
            "cases": self.n_cases,
        }

    def __str__(self) -> str:
        if self.status == "not attempted":
            return (
                f"{self.exercise}: not attempted yet (replace the NotImplementedError with "
                "your code, then re-run this cell)"
            )
        lines = [f"{self.exercise}: {self.n_passed}/{self.n_cases} cases passed"]
        lines += [
            f"  {'PASS' if r.passed else 'FAIL'}  {r.name}"
            + ("" if r.passed else f" -- {r.detail}")
            for r in self.results
        ]
        return "\n".join(lines)

    def _repr_mimebundle_(self, include=None, exclude=None) -> tuple[dict, dict]:
        # The record travels in the output's metadata, where the grader reads it and renderers
        # ignore it.
        return {"text/plain": str(self), "text/html": self._html()}, {MIME: self.record()}

    def _html(self) -> str:
        colour = {"passed": "#009E73", "failed": "#D55E00", "not attempted": "#666666"}[self.status]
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


def check(name: str, fn: Callable[..., Any] | None, timeout: float = CASE_TIMEOUT) -> Report:
    """Run the learner's ``fn`` on every hidden case of exercise ``name`` and compare with the
    reference.

    Never raises because of what the learner's function does: an exception in a case fails
    that case and its message is reported; ``NotImplementedError`` (or ``None`` as the result, or no
    function at all) on the first case means *not attempted*. A case still running after
    ``timeout`` seconds is stopped and fails as *timed out*.

    Parameters
    ----------
    name : str
        The exercise (see :func:`registry`).
    fn : callable or None
        The learner's function, called with each case's keyword arguments.
    timeout : float, optional
        Time limit of one case in seconds (default :data:`CASE_TIMEOUT`).

    Raises
    ------
    KeyError
        If there is no exercise ``name``.
    TypeError
        If ``fn`` is neither callable nor None, or ``timeout`` is not a number.
    ValueError
        If ``timeout`` is not positive and finite.
    """
    ex = _REGISTRY.get(name)
    timeout = check_real(timeout, "timeout", low=0.0, low_open=True)
    if fn is None:
        return Report(name, ex.chapter, "not attempted")
    check_callable(fn, "fn")
    results = []
    for i, case in enumerate(ex.cases()):
        expected = ex.reference(**case.kwargs)
        try:
            got = _call_with_time_limit(fn, case.kwargs, timeout)
        except NotImplementedError:
            if i == 0:
                return Report(name, ex.chapter, "not attempted")
            results.append(CaseResult(case.name, False, "raised NotImplementedError"))
            continue
        except CaseTimeout as err:
            results.append(CaseResult(case.name, False, f"{err}. Hint: {case.hint}"))
            continue
        except Exception as err:  # the learner's bug is reported, never raised
            results.append(
                CaseResult(
                    case.name, False, f"raised {type(err).__name__}: {err}. Hint: {case.hint}"
                )
            )
            continue
        if got is None and i == 0:
            return Report(name, ex.chapter, "not attempted")
        ok = _safe_compare(ex.compare, expected, got)
        results.append(CaseResult(case.name, ok, "" if ok else case.hint))
    status = "passed" if all(r.passed for r in results) else "failed"
    return Report(name, ex.chapter, status, tuple(results))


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
