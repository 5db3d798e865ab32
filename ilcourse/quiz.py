"""Self-check quizzes: one YAML file per chapter in ``quizzes/``, shown with jupyterquiz.

A quiz file looks like this (math in ``$...$`` is typeset by MathJax)::

    chapter: 0
    title: Learning from demonstrations
    questions:
      - id: core-challenge            # unique within the file
        type: single                  # single | multiple | numeric
        question: What is the core challenge ...?
        choices:                      # single and multiple
          - text: The learner visits states the expert never showed.
            correct: true
            feedback: Right: ...
          - text: ...
            correct: false
            feedback: Not quite: ...
        explanation: Optional; shown with the feedback of every correct answer.
      - id: discount
        type: numeric
        question: What is $\\gamma^2$ for $\\gamma = 0.9$?
        answer: 0.81
        tolerance: 0.005
        feedback_correct: Yes.
        feedback_wrong: Square it.

A *single* question has exactly one correct choice, a *multiple* one at least one; every
choice carries feedback; a numeric answer and its tolerance are finite numbers.
:func:`load_quiz` validates a file and raises :class:`QuizFormatError` naming the file, the
question and the field at fault. :func:`show_quiz` renders the quiz as HTML and JavaScript
(jupyterquiz), which answers with immediate feedback in a live kernel and in the static book
alike, with no network: the questions are embedded in the page. The texts are plain text
and math, never HTML: whatever a browser would read as markup is escaped first.
"""

from __future__ import annotations

import html
import math
import random
import re
import sys
from dataclasses import dataclass, field
from importlib.util import find_spec
from pathlib import Path
from typing import Any

from ._validation import check_int, check_real
from .display import FEEDBACK_COLORS


def _quiz_dir() -> Path:
    """The folder of the quiz files: the data package ``ilcourse._quizzes``, which the build
    maps to the top-level ``quizzes/`` folder (pyproject.toml); a wheel holds the files, an
    editable install points at the checkout's folder."""
    spec = find_spec(f"{__package__}._quizzes")
    if spec is None or not spec.submodule_search_locations:
        raise ImportError(
            "the quiz files (package ilcourse._quizzes) are not installed: reinstall the "
            "package (in a checkout: pip install -e .)"
        )
    return Path(next(iter(spec.submodule_search_locations))).resolve()


QUIZ_DIR = _quiz_dir()
TYPES = ("single", "multiple", "numeric")


class QuizFormatError(ValueError):
    """A quiz file that does not follow the format of :mod:`ilcourse.quiz`."""


@dataclass(frozen=True)
class Choice:
    text: str
    correct: bool
    feedback: str


@dataclass(frozen=True)
class Question:
    id: str
    type: str
    question: str
    choices: tuple[Choice, ...] = ()
    answer: float | None = None
    tolerance: float = 0.0
    feedback_correct: str = "Correct."
    feedback_wrong: str = "Not quite: try again."
    explanation: str = ""


@dataclass(frozen=True)
class Quiz:
    chapter: int
    title: str
    questions: tuple[Question, ...]
    source: Path


def quiz_path(chapter: int) -> Path:
    """The quiz file of ``chapter`` (``quizzes/NN_*.yaml``).

    Raises
    ------
    TypeError, ValueError
        If ``chapter`` is not a non-negative integer.
    FileNotFoundError
        If there is not exactly one quiz file for ``chapter``.
    """
    chapter = check_int(chapter, "chapter", minimum=0)
    matches = sorted(QUIZ_DIR.glob(f"{chapter:02d}_*.yaml"))
    if len(matches) != 1:
        raise FileNotFoundError(
            f"expected one quiz file quizzes/{chapter:02d}_*.yaml, found {len(matches)}"
        )
    return matches[0]


def load_quiz(path: str | Path) -> Quiz:
    """Read and validate a quiz file.

    Raises
    ------
    QuizFormatError
        With the file name, the question (by id or position) and the field that is wrong;
        also for a file that is not UTF-8 text or not valid YAML.
    FileNotFoundError
        If there is no file at ``path`` (the message gives the path).
    """
    import yaml

    path = Path(path)
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError as err:
        raise QuizFormatError(f"{path.name}: not UTF-8 text ({err})") from err
    except yaml.YAMLError as err:
        raise QuizFormatError(f"{path.name}: not valid YAML ({err})") from err
    where = path.name
    if not isinstance(data, dict):
        raise QuizFormatError(
            f"{where}: the file must be a mapping with keys chapter, title, questions"
        )
    chapter = _field(data, "chapter", int, where)
    title = _field(data, "title", str, where)
    raw = _field(data, "questions", list, where)
    if not raw:
        raise QuizFormatError(f"{where}: 'questions' is empty")
    questions = tuple(_question(q, f"{where}, question {i + 1}") for i, q in enumerate(raw))
    ids = [q.id for q in questions]
    dup = {i for i in ids if ids.count(i) > 1}
    if dup:
        raise QuizFormatError(f"{where}: question ids must be unique; repeated: {sorted(dup)}")
    return Quiz(chapter, title, questions, path)


def _question(q: Any, where: str) -> Question:
    if not isinstance(q, dict):
        raise QuizFormatError(f"{where}: a question must be a mapping")
    qid = _field(q, "id", str, where)
    where = f"{where} ({qid!r})"
    qtype = _field(q, "type", str, where)
    if qtype not in TYPES:
        raise QuizFormatError(f"{where}: field 'type' must be one of {TYPES}, got {qtype!r}")
    text = _field(q, "question", str, where)
    explanation = _field(q, "explanation", str, where, required=False) or ""
    known = {"id", "type", "question", "explanation"} | (
        {"answer", "tolerance", "feedback_correct", "feedback_wrong"}
        if qtype == "numeric"
        else {"choices"}
    )
    extra = set(q) - known
    if extra:
        raise QuizFormatError(f"{where}: unknown field(s) {sorted(extra)} for a {qtype} question")
    if qtype == "numeric":
        answer = _finite(q, "answer", where)
        tol = _finite(q, "tolerance", where)
        if tol < 0:
            raise QuizFormatError(f"{where}: field 'tolerance' must be non-negative")
        return Question(
            qid,
            qtype,
            text,
            answer=answer,
            tolerance=tol,
            feedback_correct=_field(q, "feedback_correct", str, where),
            feedback_wrong=_field(q, "feedback_wrong", str, where),
            explanation=explanation,
        )
    raw = _field(q, "choices", list, where)
    if len(raw) < 2:
        raise QuizFormatError(f"{where}: field 'choices' needs at least two choices")
    choices = tuple(_choice(c, f"{where}, choice {j + 1}") for j, c in enumerate(raw))
    n_correct = sum(c.correct for c in choices)
    if qtype == "single" and n_correct != 1:
        raise QuizFormatError(
            f"{where}: a single-choice question needs exactly one correct choice, has {n_correct}"
        )
    if qtype == "multiple" and n_correct < 1:
        raise QuizFormatError(
            f"{where}: a multiple-choice question needs at least one correct choice"
        )
    return Question(qid, qtype, text, choices=choices, explanation=explanation)


def _choice(c: Any, where: str) -> Choice:
    if not isinstance(c, dict):
        raise QuizFormatError(f"{where}: a choice must be a mapping with text, correct, feedback")
    extra = set(c) - {"text", "correct", "feedback"}
    if extra:
        raise QuizFormatError(f"{where}: unknown field(s) {sorted(extra)}")
    return Choice(
        _field(c, "text", str, where),
        _field(c, "correct", bool, where),
        _field(c, "feedback", str, where),
    )


def _finite(q: dict, name: str, where: str) -> float:
    """The number in field ``name`` as a float; YAML's ``.nan`` and ``.inf`` are errors."""
    value = _field(q, name, (int, float), where)
    number = float(value) if abs(value) <= sys.float_info.max else math.inf  # huge integers too
    if not math.isfinite(number):
        raise QuizFormatError(f"{where}: field {name!r} must be a finite number, got {value!r}")
    return number


def _field(d: dict, name: str, kind, where: str, required: bool = True):
    if name not in d or d[name] is None:
        if required:
            raise QuizFormatError(f"{where}: missing field {name!r}")
        return None
    value = d[name]
    bad_bool = kind is not bool and isinstance(
        value, bool
    )  # YAML's yes/no must not pass as a number
    if bad_bool or not isinstance(value, kind):
        names = " or ".join(k.__name__ for k in kind) if isinstance(kind, tuple) else kind.__name__
        raise QuizFormatError(
            f"{where}: field {name!r} must be {names}, got {type(value).__name__}"
        )
    if isinstance(value, str) and not value.strip():
        raise QuizFormatError(f"{where}: field {name!r} is empty")
    return value


def to_jupyterquiz(quiz: Quiz) -> list[dict]:
    """The quiz in jupyterquiz's JSON question format, every text escaped (:func:`escape_text`).

    Each question starts with its id in brackets and each choice with its number, so that a
    learner can type the answers for :func:`record_answers` (the choices keep the file's
    order).
    """
    out = []
    for q in quiz.questions:
        extra = f" {q.explanation}" if q.explanation else ""
        question = escape_text(f"[{q.id}] {q.question}")
        if q.type == "numeric":
            lo, hi = q.answer - q.tolerance, q.answer + q.tolerance
            answers = [
                {
                    "type": "range",
                    "range": [lo, hi + 1e-12],
                    "correct": True,
                    "feedback": escape_text(q.feedback_correct + extra),
                },
                {"type": "default", "feedback": escape_text(q.feedback_wrong)},
            ]
            out.append({"question": question, "type": "numeric", "answers": answers})
        else:
            answers = [
                {
                    "answer": escape_text(f"{number}. {c.text}"),
                    "correct": c.correct,
                    "feedback": escape_text(c.feedback + (extra if c.correct else "")),
                }
                for number, c in enumerate(q.choices, start=1)
            ]
            out.append(
                {
                    "question": question,
                    "type": "multiple_choice" if q.type == "single" else "many_choice",
                    "answers": answers,
                }
            )
    return out


# What a browser reads as markup in jupyterquiz's texts (set as innerHTML): "<" opening a tag,
# an end tag or a comment, "&" opening a character reference, and "](" of the "[text](url)"
# links jupyterquiz makes. Any other "<", ">" or "&" (as in "$\log D < 0$", "Ross & Bagnell")
# already shows as itself, so the quiz files' texts reach the page unchanged.
_MARKUP = re.compile(r"<(?=[A-Za-z/!?])|&(?=[A-Za-z0-9#])|\](?=\()")
_ENTITIES = {"<": "&lt;", "&": "&amp;", "]": "&#93;"}


def escape_text(text: str) -> str:
    """``text`` (plain text and ``$...$`` math) escaped so that the page shows it as written:
    ``<b>`` appears as the three characters, never as HTML."""
    return _MARKUP.sub(lambda m: _ENTITIES[m.group()], text)


def show_quiz(chapter: int) -> None:
    """Display the quiz of ``chapter`` in the notebook (live kernel and static book alike).

    jupyterquiz names its container with Python's global random generator; we draw that
    name from a generator seeded by the chapter, so the stored output is the same on every
    run (strict nbval can compare it), and restore the global state afterwards.
    """
    from IPython.display import HTML, display
    from jupyterquiz import display_quiz

    quiz = load_quiz(quiz_path(chapter))
    state = random.getstate()
    random.seed(f"ilcourse-quiz-{quiz.chapter}")
    try:
        display_quiz(to_jupyterquiz(quiz), shuffle_answers=False, colors=QUIZ_COLORS)
    finally:
        random.setstate(state)
    display(HTML(QUIZ_ACCESSIBILITY + to_print_html(quiz)))


# On screen the print version is not displayed (so neither seen nor read by a screen reader);
# in print it replaces jupyterquiz's widgets, which need JavaScript and a click to say anything.
PRINT_STYLE = (
    "<style>.ilcourse-quiz-print{display:none}"
    "@media print{div[data-shufflequestions]{display:none !important}"
    ".ilcourse-quiz-print{display:block}}</style>"
)


def to_print_html(quiz: Quiz) -> str:
    """The quiz for paper, as HTML shown only in print: every question with its numbered
    choices, then an "Answers" list with the right choices (or number) and the explanation.

    The texts are escaped as HTML; ``$...$`` math becomes ``\\(...\\)``, the delimiters the
    book's MathJax and JupyterLab's typeset (as jupyterquiz does with its own texts), and the
    class ``mathjax_process`` has the book's MathJax typeset it inside a notebook's page.
    """
    questions = "".join(f"<li>{_print_question(q)}</li>" for q in quiz.questions)
    answers = "".join(f"<li>{_print_answer(q)}</li>" for q in quiz.questions)
    return (
        f'{PRINT_STYLE}<div class="ilcourse-quiz-print mathjax_process">'
        f'<p class="ilcourse-quiz-title"><strong>Quiz {quiz.chapter}: '
        f"{_print_text(quiz.title)}</strong></p><ol>{questions}</ol>"
        f'<div class="ilcourse-quiz-answers"><p><strong>Answers to quiz {quiz.chapter}'
        f"</strong></p><ol>{answers}</ol></div></div>"
    )


def _print_question(q: Question) -> str:
    head = f"<p>[{_print_text(q.id)}] {_print_text(q.question)}</p>"
    if q.type == "numeric":
        return head
    choices = "".join(f"<li>{_print_text(c.text)}</li>" for c in q.choices)
    return f"{head}<ol>{choices}</ol>"


def _print_answer(q: Question) -> str:
    if q.type == "numeric":
        band = f" (± {q.tolerance:g})" if q.tolerance else ""
        answer = f"{q.answer:g}{band}"
    else:
        answer = "; ".join(
            f"{number}. {_print_text(c.text)}"
            for number, c in enumerate(q.choices, start=1)
            if c.correct
        )
    explanation = f" {_print_text(q.explanation)}" if q.explanation else ""
    return f"<p>[{_print_text(q.id)}] <strong>{answer}</strong>{explanation}</p>"


_DOLLAR_MATH = re.compile(r"(?<!\\)\$\$(.+?)(?<!\\)\$\$|(?<!\\)\$(.+?)(?<!\\)\$", re.DOTALL)


def _print_text(text: str) -> str:
    """``text`` escaped as HTML, its ``$$...$$`` and ``$...$`` math delimited as ``\\[...\\]``
    and ``\\(...\\)``."""

    def delimit(m: re.Match) -> str:
        return rf"\[{m.group(1)}\]" if m.group(1) is not None else rf"\({m.group(2)}\)"

    return html.escape(_DOLLAR_MATH.sub(delimit, text), quote=False)


# Colours of the quiz boxes: the course palette (Okabe–Ito, see ilcourse.plotting) darkened
# until every text meets WCAG AA (contrast 4.5:1): white on the boxes, on the numeric answer
# box and on a chosen answer; the feedback's colour on white and on the dark theme's card.
QUIZ_COLORS = {
    "--jq-multiple-choice-bg": "#1f4e79",
    "--jq-many-choice-bg": "#7a3b00",
    "--jq-numeric-bg": "#1f4e79",
    "--jq-numeric-input-bg": "#1f4e79",
    "--jq-correct-color": FEEDBACK_COLORS["right"],
    "--jq-incorrect-color": FEEDBACK_COLORS["wrong"],
}

# What jupyterquiz leaves out for keyboard and screen-reader users: its numeric box gets its
# visible label ("Type numeric answer here:") as its name, and the choice that has the
# keyboard's focus (a visually hidden radio button or check box inside it) is outlined.
QUIZ_ACCESSIBILITY = """<style>
.MCButton:focus-within, .Input-text:focus {outline: 3px solid #1f4e79; outline-offset: 2px}
</style><script>(() => {
  const name = () => document.querySelectorAll("label.InpLabel:not([for])").forEach((label) => {
    const box = label.parentElement.querySelector("input.Input-text");
    if (box) label.htmlFor = box.id;
  });
  name();
  new MutationObserver(name).observe(document.body, {childList: true, subtree: true});
})();</script>"""


QUIZ_MIME = "application/vnd.ilcourse.quiz+json"


@dataclass(frozen=True)
class QuizAnswers:
    """Answers a learner recorded with :func:`record_answers`, scored against the quiz file.

    ``answers`` keeps the answers themselves (choice numbers as ints, a multiple-choice answer
    as a sorted list, numbers as floats): they travel in the output's metadata, from which
    the instructor's grader takes the answers alone and scores them again against its own
    copy of the quiz file (the counts shown here are feedback, never a grade).
    """

    chapter: int
    correct: tuple[str, ...]
    wrong: tuple[str, ...]
    total: int
    answers: dict[str, Any] = field(default_factory=dict)

    def record(self) -> dict:
        return {
            "chapter": self.chapter,
            "answered": len(self.correct) + len(self.wrong),
            "correct": len(self.correct),
            "total": self.total,
        }

    def __str__(self) -> str:
        r = self.record()
        text = (
            f"quiz {self.chapter}: {r['correct']} of {r['total']} correct "
            f"({r['answered']} answered)"
        )
        return text + (f"; revisit: {', '.join(self.wrong)}" if self.wrong else "")

    def _repr_mimebundle_(self, include=None, exclude=None) -> tuple[dict, dict]:
        return {"text/plain": str(self)}, {
            QUIZ_MIME: {"chapter": self.chapter, "answers": self.answers}
        }


def record_answers(chapter: int, answers: dict[str, Any]) -> QuizAnswers:
    """Score answers typed in Python, so that an instructor's grader can collect them.

    ``answers`` maps question ids to: the number (1, 2, ...) of the chosen choice for a
    single-choice question, a list of numbers for a multiple-choice one, a number for a
    numeric one. Unanswered questions count as not answered.

    Raises
    ------
    TypeError
        If ``answers`` is not a dict, or an answer is of the wrong kind (a choice that is not
        an integer, a numeric answer that is not a number); the message names the question.
    ValueError
        If ``answers`` has an id the quiz does not have, a choice number out of range, an
        empty list of choices or a NaN or infinite numeric answer.
    """
    return score_answers(load_quiz(quiz_path(chapter)), answers)


def score_answers(quiz: Quiz, answers: dict[str, Any]) -> QuizAnswers:
    """Score ``answers`` (as :func:`record_answers` takes them) against ``quiz``.

    Raises
    ------
    TypeError, ValueError
        As :func:`record_answers`.
    """
    chapter = quiz.chapter
    if not isinstance(answers, dict):
        raise TypeError(
            f"answers must be a dict of question ids to answers, got {type(answers).__name__}"
        )
    by_id = {q.id: q for q in quiz.questions}
    unknown = set(answers) - set(by_id)
    if unknown:
        raise ValueError(
            f"answers: quiz {chapter} has no question(s) {sorted(map(str, unknown))}; "
            f"ids: {sorted(by_id)}"
        )
    for qid, given in answers.items():
        _check_answer(by_id[qid], given, f"answers[{qid!r}]")
    correct, wrong = [], []
    for qid, given in answers.items():
        (correct if _is_correct(by_id[qid], given) else wrong).append(qid)
    plain = {qid: _plain(by_id[qid], given) for qid, given in answers.items()}
    return QuizAnswers(quiz.chapter, tuple(correct), tuple(wrong), len(quiz.questions), plain)


def _plain(q: Question, given: Any) -> Any:
    """An answer as JSON holds it (checked already by :func:`_check_answer`)."""
    if q.type == "numeric":
        return float(given)
    if isinstance(given, list | tuple | set):
        return sorted(int(c) for c in given)
    return int(given)


def _check_answer(q: Question, given: Any, name: str) -> None:
    if q.type == "numeric":
        check_real(given, name)
        return
    many = q.type == "multiple" and isinstance(given, list | tuple | set)
    chosen = list(given) if many else [given]
    if not chosen:
        raise ValueError(
            f"{name} is empty: choose at least one of the choices 1 to {len(q.choices)}"
        )
    for choice in chosen:
        if not 1 <= check_int(choice, name, minimum=None) <= len(q.choices):
            raise ValueError(
                f"{name} must be a choice number from 1 to {len(q.choices)}, got {choice}"
            )


def _is_correct(q: Question, given: Any) -> bool:
    if q.type == "numeric":
        return abs(float(given) - q.answer) <= q.tolerance
    right = {i + 1 for i, c in enumerate(q.choices) if c.correct}
    chosen = (
        {given}
        if q.type == "single"
        else set(given if isinstance(given, list | tuple | set) else [given])
    )
    return chosen == right
