import re
import textwrap

import pytest

from ilcourse.quiz import (
    QUIZ_DIR,
    QuizFormatError,
    load_quiz,
    quiz_path,
    show_quiz,
    to_jupyterquiz,
    to_print_html,
)

QUIZ_FILES = sorted(QUIZ_DIR.glob("*.yaml"))


def test_there_is_a_quiz_for_every_chapter_notebook():
    chapters = sorted((QUIZ_DIR.parent / "chapters").glob("[0-9][0-9]_*.ipynb"))
    assert chapters, "no chapter notebooks found"
    for nb in chapters:
        assert quiz_path(int(nb.name[:2])).stem == nb.stem


@pytest.mark.parametrize("path", QUIZ_FILES, ids=lambda p: p.name)
def test_every_quiz_file_is_valid(path):
    quiz = load_quiz(path)
    assert quiz.chapter == int(path.name[:2])
    assert len(quiz.questions) >= 5
    for q in quiz.questions:
        if q.type == "single":
            assert sum(c.correct for c in q.choices) == 1, q.id
        if q.type in ("single", "multiple"):
            assert all(c.feedback.strip() for c in q.choices), q.id


def write(tmp_path, text, name="09_demo.yaml"):
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


GOOD_CHOICE = """
      - {text: "yes", correct: true, feedback: right}
      - {text: "no", correct: false, feedback: wrong}
"""
HEAD = "chapter: 9\ntitle: t\nquestions:\n"
SINGLE = "  - id: q1\n    type: single\n    question: why?\n    choices:"
NUMERIC = (
    "  - id: q1\n    type: numeric\n    question: how much?\n    answer: 1\n"
    "    feedback_correct: y\n    feedback_wrong: n\n"
)


@pytest.mark.parametrize(
    ("body", "message"),
    [
        ("chapter: 9\ntitle: t\n", r"09_demo.yaml: missing field 'questions'"),
        ("chapter: nine\ntitle: t\nquestions: []\n", r"field 'chapter' must be int"),
        ("chapter: 9\ntitle: t\nquestions: []\n", r"'questions' is empty"),
        (
            HEAD + "  - id: q1\n    type: essay\n    question: why?\n",
            r"question 1 \('q1'\): field 'type' must be one of",
        ),
        (
            HEAD + SINGLE + "\n      - {text: a, correct: true, feedback: f}"
            "\n      - {text: b, correct: true, feedback: f}\n",
            r"question 1 \('q1'\): a single-choice question needs exactly one correct choice, "
            r"has 2",
        ),
        (
            HEAD + SINGLE + "\n      - {text: a, correct: true}"
            "\n      - {text: b, correct: false, feedback: f}\n",
            r"question 1 \('q1'\), choice 1: missing field 'feedback'",
        ),
        (HEAD + NUMERIC + "    tolerance: -1\n", r"field 'tolerance' must be non-negative"),
        (HEAD + NUMERIC, r"missing field 'tolerance'"),
        (HEAD + SINGLE + GOOD_CHOICE + "    hint: extra\n", r"unknown field\(s\) \['hint'\]"),
        (
            HEAD + SINGLE + GOOD_CHOICE + SINGLE + GOOD_CHOICE,
            r"ids must be unique; repeated: \['q1'\]",
        ),
        (
            HEAD + SINGLE + "\n      - {text: yes, correct: true, feedback: f}"
            "\n      - {text: b, correct: false, feedback: f}\n",
            r"choice 1: field 'text' must be str, got bool",
        ),
        ("chapter: 9\ntitle: [unclosed\n", r"not valid YAML"),
    ],
)
def test_malformed_quizzes_name_file_question_and_field(tmp_path, body, message):
    with pytest.raises(QuizFormatError, match=message):
        load_quiz(write(tmp_path, body))


def test_numeric_answers_accept_exactly_the_tolerance_band(tmp_path):
    path = write(
        tmp_path,
        """
        chapter: 9
        title: t
        questions:
          - id: q
            type: numeric
            question: pi?
            answer: 3.14
            tolerance: 0.01
            feedback_correct: "yes"
            feedback_wrong: "no"
    """,
    )
    (q,) = to_jupyterquiz(load_quiz(path))
    lo, hi = q["answers"][0]["range"]
    assert (
        lo == pytest.approx(3.13) and hi == pytest.approx(3.15) and hi > 3.15
    )  # jupyterquiz ranges are half-open
    assert q["answers"][1] == {"type": "default", "feedback": "no"}


def test_show_quiz_output_is_deterministic_and_self_contained():
    from IPython.core.interactiveshell import InteractiveShell
    from IPython.utils.capture import capture_output

    InteractiveShell.instance()
    runs = []
    for _ in range(2):
        with capture_output() as cap:
            show_quiz(0)
        runs.append([out.data for out in cap.outputs])
    assert runs[0] == runs[1]
    html, script = runs[0][0]["text/html"], runs[0][1]["application/javascript"]
    div_id = re.search(r'<div id="(\w+)"', html).group(1)
    assert script.startswith(f"var questions{div_id}=[")  # the questions are embedded, not fetched
    assert "distinguishes imitation learning" in script


def test_the_print_version_lists_the_questions_then_the_right_answers(tmp_path):
    path = write(
        tmp_path,
        r"""
        chapter: 9
        title: Print <b>me</b>
        questions:
          - id: pick
            type: single
            question: "Which is $\\gamma^2$ for $\\gamma = 0.9$?"
            choices:
              - {text: "$\\frac{81}{100}$", correct: true, feedback: right}
              - {text: "$0.9 < 1$ & more", correct: false, feedback: wrong}
            explanation: Square it.
          - id: both
            type: multiple
            question: Which are true?
            choices:
              - {text: one, correct: true, feedback: y}
              - {text: two, correct: false, feedback: n}
              - {text: three, correct: true, feedback: y}
          - id: number
            type: numeric
            question: How much?
            answer: 0.81
            tolerance: 0.005
            feedback_correct: y
            feedback_wrong: n
        """,
    )
    printed = to_print_html(load_quiz(path))
    questions, answers = printed.split("Answers to quiz 9")
    assert "<b>" not in printed and "Print &lt;b&gt;me&lt;/b&gt;" in questions  # text, not markup
    assert "[pick] Which is \\(\\gamma^2\\) for \\(\\gamma = 0.9\\)?" in questions
    assert "$" not in printed  # the math reaches MathJax in the delimiters it typesets
    for choice in ("\\(\\frac{81}{100}\\)", "\\(0.9 &lt; 1\\) &amp; more", "one", "two", "three"):
        assert f"<li>{choice}</li>" in questions
    assert "[pick] <strong>1. \\(\\frac{81}{100}\\)</strong> Square it." in answers
    assert "[both] <strong>1. one; 3. three</strong>" in answers
    assert "[number] <strong>0.81 (± 0.005)</strong>" in answers
    assert "two" not in answers and "&lt; 1" not in answers  # wrong choices are not answers
    # Shown only in print, where jupyterquiz's widgets are hidden.
    assert printed.startswith(
        "<style>.ilcourse-quiz-print{display:none}@media print{div[data-shufflequestions]"
    )


def test_show_quiz_adds_the_print_version():
    from IPython.core.interactiveshell import InteractiveShell
    from IPython.utils.capture import capture_output

    InteractiveShell.instance()
    with capture_output() as cap:
        show_quiz(1)
    assert cap.outputs[-1].data["text/html"].endswith(to_print_html(load_quiz(quiz_path(1))))


def test_no_answer_position_wins_a_quiz_by_itself():
    """Answering the same choice number everywhere must not pass: in no chapter does a
    constant answer get more than half of the single-choice questions right, and across the
    course no position holds the right answer of more than 40% of them."""
    positions = {}
    for path in sorted(QUIZ_DIR.glob("*.yaml")):
        singles = [q for q in load_quiz(path).questions if q.type == "single"]
        right = [next(i for i, c in enumerate(q.choices) if c.correct) for q in singles]
        positions[path.name] = right
        for p in range(max(len(q.choices) for q in singles)):
            assert right.count(p) <= len(singles) / 2, (path.name, p + 1)
    every = [p for right in positions.values() for p in right]
    assert max(every.count(p) for p in set(every)) <= 0.4 * len(every)
