"""Issue 18, the course's side: exercises, grading, the command line, experiments, quizzes,
tables and simulations reject bad input with an error naming it, and nothing hangs."""

import html
import json
import math
import re
import signal
import threading
import time

import nbformat
import numpy as np
import pytest

from ilcourse import experiments
from ilcourse.cli import main
from ilcourse.display import markdown_table
from ilcourse.exercises import check, registry
from ilcourse.exercises.core import CASE_TIMEOUT
from ilcourse.grading import Limits, Sandbox, grade_class, grade_notebook
from ilcourse.quiz import (
    QUIZ_DIR,
    QuizFormatError,
    escape_text,
    load_quiz,
    quiz_path,
    record_answers,
    to_jupyterquiz,
)
from ilcourse.sims.core import Control, Simulation

from .conftest import quiz_key

BC = "behavioral_clone_tabular"


def endless(**kwargs):
    while True:
        pass


def swallowing(**kwargs):  # a learner's own "except Exception" must not hide the time limit
    try:
        while True:
            pass
    except Exception:
        return None


# -- check(): a time limit per case ---------------------------------------------------------


@pytest.mark.parametrize("fn", [endless, swallowing], ids=["endless-loop", "except-exception"])
def test_check_stops_a_function_that_never_returns(fn):
    start = time.monotonic()
    report = check(BC, fn, timeout=0.2)
    assert time.monotonic() - start < 10
    assert report.status == "failed" and report.n_cases == 5 and report.n_passed == 0
    assert all(r.detail.startswith("timed out") for r in report.results)
    assert "timed out" in report._repr_mimebundle_()["text/plain"]


def test_check_times_out_outside_the_main_thread_too():
    stop = threading.Event()  # the abandoned helper threads are released at the end

    def looping(**kwargs):
        while not stop.is_set():
            pass

    out = {}
    worker = threading.Thread(target=lambda: out.update(report=check(BC, looping, timeout=0.2)))
    worker.start()
    worker.join(20)
    stop.set()
    assert not worker.is_alive()
    assert all(r.detail.startswith("timed out") for r in out["report"].results)


def test_check_restores_the_previous_alarm_handler_and_timer():
    def mine(signum, frame):
        pass

    previous = signal.signal(signal.SIGALRM, mine)
    signal.setitimer(signal.ITIMER_REAL, 60)
    try:
        check(BC, endless, timeout=0.05)
        assert signal.getsignal(signal.SIGALRM) is mine
        assert 0 < signal.getitimer(signal.ITIMER_REAL)[0] <= 60
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_check_keeps_raising_and_missing_functions_as_they_were():
    crashing = check(BC, lambda demos, n_states, n_actions: 1 / 0)
    assert "raised ZeroDivisionError" in crashing.results[0].detail
    assert check(BC, None).status == "not attempted"


@pytest.mark.parametrize("name", sorted(registry()))
def test_every_reference_solution_passes_well_within_the_time_limit(name):
    start = time.monotonic()
    assert check(name, registry()[name].reference).status == "passed"
    assert time.monotonic() - start < CASE_TIMEOUT / 10


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"timeout": 0}, ValueError, r"timeout must (be positive|lie in \(0, inf\)), got 0"),
        ({"timeout": -1}, ValueError, r"timeout must (be positive|lie in \(0, inf\)), got -1"),
        ({"timeout": math.nan}, ValueError, r"timeout must be finite"),
        ({"timeout": math.inf}, ValueError, r"timeout must be finite"),
        ({"timeout": "5"}, TypeError, r"timeout must be a real number"),
        ({"timeout": True}, TypeError, r"timeout must be a real number"),
        ({"fn": 42}, TypeError, r"fn must be callable"),
        ({"fn": np.ones((2, 2))}, TypeError, r"fn must be callable"),
        ({"name": "nope"}, KeyError, r"name: no exercise named 'nope'; known: "),
        ({"name": 3}, TypeError, r"name must be a str, got int"),
    ],
    ids=[
        "timeout-zero",
        "timeout-negative",
        "timeout-nan",
        "timeout-inf",
        "timeout-str",
        "timeout-bool",
        "fn-int",
        "fn-array",
        "name-unknown",
        "name-int",
    ],
)
def test_check_rejects_bad_arguments(kwargs, error, match):
    args = {"name": BC, "fn": lambda demos, n_states, n_actions: None, **kwargs}
    with pytest.raises(error, match=match):
        check(**args)


# -- grading ------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("timeout", "error", "match"),
    [
        (0, ValueError, r"timeout must be a positive integer, got 0"),
        (-1, ValueError, r"timeout must be a positive integer, got -1"),
        (2.5, TypeError, r"timeout must be an integer, got float"),
        ("300", TypeError, r"timeout must be an integer, got str"),
        (None, TypeError, r"timeout must be an integer, got NoneType"),
    ],
    ids=["zero", "minus-one", "float", "str", "none"],
)
def test_grade_notebook_rejects_a_non_positive_time_limit(tmp_path, timeout, error, match):
    with pytest.raises(error, match=match):
        grade_notebook(tmp_path / "01_x.ipynb", seed=0, timeout=timeout)


@pytest.mark.parametrize("value", ["0", "-1"], ids=["zero", "minus-one"])
def test_cli_grade_rejects_a_non_positive_time_limit_before_grading(tmp_path, capsys, value):
    assert main(["grade", str(tmp_path / "01_x.ipynb"), "--timeout", value]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err == f"error: --timeout must be a positive integer, got {value}\n"


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"seed": -1}, ValueError, r"seed must be"),
        ({"seed": 1.5}, TypeError, r"seed must be an integer, got float"),
        ({"seed": 0, "case_timeout": 0}, ValueError, r"case_timeout must be positive"),
        ({"seed": 0, "case_timeout": math.nan}, ValueError, r"case_timeout must be finite"),
        ({"seed": 0, "sandbox": "bwrap"}, TypeError, r"sandbox must be a Sandbox, got str"),
    ],
    ids=["seed-negative", "seed-float", "case-timeout-zero", "case-timeout-nan", "sandbox-str"],
)
def test_grade_notebook_rejects_bad_arguments_before_running(tmp_path, kwargs, error, match):
    with pytest.raises(error, match=match):
        grade_notebook(tmp_path / "01_x.ipynb", **kwargs)


@pytest.mark.parametrize(
    ("make", "error", "match"),
    [
        (lambda: Sandbox("docker"), ValueError, r"isolation must be one of 'auto', 'bubblewrap'"),
        (lambda: Limits(memory_mb=0), ValueError, r"memory_mb must be"),
        (lambda: Limits(cpu_seconds=1.5), TypeError, r"cpu_seconds must be an integer"),
        (lambda: grade_class([], 0, jobs=0), ValueError, r"jobs must be"),
    ],
    ids=["isolation", "memory-zero", "cpu-float", "jobs-zero"],
)
def test_the_sandbox_and_the_class_grader_reject_bad_settings(make, error, match):
    with pytest.raises(error, match=match):
        make()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--seed", "-1"], "error: --seed must be"),
        (["--jobs", "0"], "error: --jobs must be"),
        (["--case-timeout", "0"], "error: --case-timeout must be positive"),
        (["--memory", "0"], "error: --memory must be"),
        (["--csv", "."], "error: --csv: . is a folder, not a file"),
        (["--csv", "no/such/folder/g.csv"], "error: --csv: the folder no/such/folder does not"),
    ],
    ids=["seed", "jobs", "case-timeout", "memory", "csv-folder", "csv-missing-folder"],
)
def test_cli_grade_checks_its_options_before_grading(tmp_path, capsys, argv, message):
    assert main(["grade", str(tmp_path / "01_x.ipynb"), *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.startswith(message) and err.count("\n") == 1


def test_cli_grade_exits_non_zero_for_an_ungradable_notebook_and_prints_the_rest(tmp_path, capsys):
    """A looping solution is stopped by the grader's time limit per call, inside the kernel."""
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            "def my_behavioral_clone(demos, n_states, n_actions):\n    while True: pass"
        )
    ]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    looping = tmp_path / "01_looping.ipynb"
    nbformat.write(nb, looping)
    text = tmp_path / "01_text.ipynb"
    text.write_text("not a notebook")
    missing = tmp_path / "01_missing.ipynb"
    argv = ["grade", str(looping), str(text), str(missing), "--seed", "1", "--case-timeout", "0.2"]
    assert main([*argv, "--isolation", "rlimits"]) == 1
    out, err = capsys.readouterr()
    lines = out.splitlines()
    assert lines[0].startswith("# grading seed 1; isolation: resource limits only")
    rows = {line.split()[0]: line for line in lines[3:6]}
    assert set(rows) == {"01_looping", "01_text", "01_missing"}
    assert f"{BC}" in lines[1] and "0/5" in rows["01_looping"]
    problems = lines[6:]
    assert not any(p.startswith("01_looping:") for p in problems)  # graded: no problem
    assert any(p.startswith("01_text: unreadable notebook") for p in problems)
    assert any(p.startswith("01_missing: unreadable notebook") for p in problems)
    assert err == "error: 2 of 3 notebook(s) not graded fully\n"


# -- the command line: reproduce ----------------------------------------------------------------


@pytest.fixture
def no_run(monkeypatch):
    """Fail the test if the experiment runs: every error must come before it."""

    def run(*args, **kwargs):
        raise AssertionError("the experiment ran before the arguments were checked")

    monkeypatch.setattr(experiments, "run", run)


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["reward-gaming", "--seed", "-1"], "--seed must be a non-negative integer, got -1"),
        (["no-such-thing"], "no experiment named 'no-such-thing'"),
        (["gail-classic-control", "--jobs", "0"], "--jobs must not be 0"),
        (["reward-gaming", "--jobs", "2"], "is a single run and takes no --jobs"),
        (["reward-gaming", "--json", "{tmp}/missing/r.json"], "--json: the folder .* not exist"),
        (["reward-gaming", "--json", "{tmp}"], "--json: .* is a folder, not a file"),
        (["reward-gaming", "--json", "{tmp}/file.txt/r.json"], "--json: the folder .* not exist"),
    ],
    ids=[
        "seed-negative",
        "unknown-name",
        "jobs-zero",
        "jobs-single-run",
        "json-missing-folder",
        "json-is-a-folder",
        "json-folder-is-a-file",
    ],
)
def test_cli_reproduce_errors_are_one_line_before_the_run(tmp_path, capsys, no_run, argv, message):
    (tmp_path / "file.txt").write_text("x")
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    assert main(["reproduce", *argv]) == 2
    out, err = capsys.readouterr()
    assert out == "" and err.count("\n") == 1 and re.match(f"error: .*{message}", err)


def test_cli_json_into_a_read_only_place_fails_before_the_run(tmp_path, capsys, no_run):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        import os

        if os.access(folder, os.W_OK):
            pytest.skip("running as root: file permissions are not enforced")
        assert main(["reproduce", "reward-gaming", "--json", str(folder / "r.json")]) == 2
        assert "is not writable" in capsys.readouterr().err
    finally:
        folder.chmod(0o700)


@pytest.mark.parametrize("option", ["--json", "--store"])
def test_cli_checks_that_the_output_is_writable(tmp_path, capsys, monkeypatch, no_run, option):
    import os

    monkeypatch.setattr(experiments, "RESULTS", tmp_path / "results")
    monkeypatch.setattr(os, "access", lambda path, mode: False)  # as for a read-only folder
    extra = [option, str(tmp_path / "r.json")] if option == "--json" else [option]
    assert main(["reproduce", "reward-gaming", *extra]) == 2
    assert re.fullmatch(rf"error: {option}: .* is not writable\n", capsys.readouterr().err)


def test_cli_store_into_a_missing_place_fails_before_the_run(tmp_path, capsys, monkeypatch, no_run):
    monkeypatch.setattr(experiments, "RESULTS", tmp_path / "no" / "results")
    assert main(["reproduce", "reward-gaming", "--store"]) == 2
    assert "--store: the folder" in capsys.readouterr().err


def test_cli_argparse_usage_errors_stay_as_they_are(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["reproduce", "reward-gaming", "--seed", "one"])
    assert exit_info.value.code == 2 and "--seed" in capsys.readouterr().err


# -- experiments.run / stored / store -----------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"seed": -1}, ValueError, r"seed must be a non-negative integer, got -1"),
        ({"seed": 1.5}, TypeError, r"seed must be an integer, got float"),
        ({"seed": "0"}, TypeError, r"seed must be an integer, got str"),
        ({"seed": True}, TypeError, r"seed must be an integer, got bool"),
        ({"seed": None}, TypeError, r"seed must be an integer, got NoneType"),
        ({"name": "nope"}, KeyError, r"name: no experiment named 'nope'; known: .*reward-gaming"),
        ({"name": None}, TypeError, r"name must be a str, got NoneType"),
        ({"bonus": 1}, TypeError, r"takes no option bonus"),
    ],
    ids=[
        "seed-negative",
        "seed-float",
        "seed-str",
        "seed-bool",
        "seed-none",
        "name-unknown",
        "name-none",
        "option-unknown",
    ],
)
def test_run_checks_name_and_seed_before_running(kwargs, error, match):
    args = {"name": "reward-gaming", "seed": 0, **kwargs}
    with pytest.raises(error, match=match):
        experiments.run(args.pop("name"), **args)


@pytest.mark.parametrize(
    "name", ["../etc/passwd", "a/b", "", 3, None], ids=["dotdot", "slash", "empty", "int", "none"]
)
def test_stored_and_store_take_plain_names_only(tmp_path, monkeypatch, name):
    monkeypatch.setattr(experiments, "RESULTS", tmp_path / "results")
    with pytest.raises(ValueError, match=r"name must be an experiment name"):
        experiments.stored(name)
    with pytest.raises(ValueError, match=r"name must be an experiment name"):
        experiments.store(name, {})


@pytest.mark.parametrize(
    ("results", "match"),
    [([1, 2], r"results must be a dict, got list"), ({"x": np.ones(2)}, r"not JSON serializable")],
    ids=["list", "array-value"],
)
def test_store_rejects_results_it_cannot_write_and_leaves_no_file(
    tmp_path, monkeypatch, results, match
):
    monkeypatch.setattr(experiments, "RESULTS", tmp_path / "results")
    with pytest.raises(TypeError, match=match):
        experiments.store("demo", results)
    assert not (tmp_path / "results" / "demo.json").exists()


# -- quiz files ---------------------------------------------------------------------------------

HEAD = "chapter: 9\ntitle: t\nquestions:\n"
NUMERIC = (
    HEAD + "  - id: q1\n    type: numeric\n    question: how much?\n"
    "    feedback_correct: y\n    feedback_wrong: n\n"
)
WHERE = r"09_demo\.yaml, question 1 \('q1'\): "


def write(tmp_path, text, name="09_demo.yaml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


@pytest.mark.parametrize(
    ("fields", "match"),
    [
        ("answer: .nan\n    tolerance: 0.1\n", "field 'answer' must be a finite number, got nan"),
        ("answer: .inf\n    tolerance: 0.1\n", "field 'answer' must be a finite number, got inf"),
        ("answer: -.inf\n    tolerance: 0.1\n", "field 'answer' must be a finite number"),
        ("answer: 1\n    tolerance: .nan\n", "field 'tolerance' must be a finite number"),
        ("answer: 1\n    tolerance: .inf\n", "field 'tolerance' must be a finite number"),
        ("answer: 1\n    tolerance: -0.5\n", "field 'tolerance' must be non-negative"),
        (f"answer: {10**400}\n    tolerance: 0\n", "field 'answer' must be a finite number"),
        ("answer: '1'\n    tolerance: 0\n", "field 'answer' must be int or float, got str"),
        ("answer: yes\n    tolerance: 0\n", "field 'answer' must be int or float, got bool"),
    ],
    ids=[
        "answer-nan",
        "answer-inf",
        "answer-minus-inf",
        "tolerance-nan",
        "tolerance-inf",
        "tolerance-negative",
        "answer-too-large",
        "answer-str",
        "answer-bool",
    ],
)
def test_numeric_answers_and_tolerances_must_be_finite(tmp_path, fields, match):
    with pytest.raises(QuizFormatError, match=WHERE + match):
        load_quiz(write(tmp_path, NUMERIC + "    " + fields))


def test_unreadable_quiz_files_name_the_file(tmp_path):
    latin1 = tmp_path / "09_latin1.yaml"
    latin1.write_bytes((HEAD + "  - id: caf\xe9\n").encode("latin-1"))
    with pytest.raises(QuizFormatError, match=r"09_latin1\.yaml: not UTF-8 text"):
        load_quiz(latin1)
    with pytest.raises(QuizFormatError, match=r"09_bad\.yaml: not valid YAML"):
        load_quiz(write(tmp_path, "chapter: [1\n", name="09_bad.yaml"))
    with pytest.raises(FileNotFoundError, match=r"09_missing\.yaml"):
        load_quiz(tmp_path / "09_missing.yaml")


MARKUP = [
    "<b>bold</b>",
    "<img src=x onerror=alert(1)>",
    "</script><script>alert(1)</script>",
    "<!-- a comment -->",
    "&lt;b&gt; and &#60;",
    "[click](javascript:alert(1))",
    "<http://example.org>",
    "$a<b$ and $x < y$ & more",
]


def _quiz_with(text: str, field: str) -> str:
    texts = {f: "plain" for f in ("question", "choice", "feedback", "explanation")}
    texts[field] = text
    return HEAD + (
        f"  - id: q1\n    type: single\n    question: {json.dumps(texts['question'])}\n"
        f"    explanation: {json.dumps(texts['explanation'])}\n    choices:\n"
        f"      - {{text: {json.dumps(texts['choice'])}, correct: true, "
        f"feedback: {json.dumps(texts['feedback'])}}}\n"
        "      - {text: other, correct: false, feedback: nope}\n"
        f"  - id: q2\n    type: numeric\n    question: {json.dumps(texts['question'])}\n"
        "    answer: 1\n    tolerance: 0\n"
        f"    feedback_correct: {json.dumps(texts['feedback'])}\n"
        f"    feedback_wrong: {json.dumps(texts['feedback'])}\n"
    )


def _texts(questions: list[dict]) -> list[str]:
    return [q["question"] for q in questions] + [
        a[key]
        for q in questions
        for a in q["answers"]
        for key in ("answer", "feedback")
        if key in a
    ]


@pytest.mark.parametrize("field", ["question", "choice", "feedback", "explanation"])
@pytest.mark.parametrize("text", MARKUP, ids=range(len(MARKUP)))
def test_html_in_a_quiz_never_reaches_the_page_as_html(tmp_path, field, text):
    rendered = _texts(to_jupyterquiz(load_quiz(write(tmp_path, _quiz_with(text, field)))))
    assert any(html.unescape(t).find(text) >= 0 for t in rendered)  # the page shows it as written
    for t in rendered:
        assert not re.search(r"<[A-Za-z/!?]|&(?!lt;|amp;|#93;)[A-Za-z0-9#]|\]\(", t), t


@pytest.mark.parametrize("path", sorted(QUIZ_DIR.glob("*.yaml")), ids=lambda p: p.name)
def test_the_real_quizzes_render_exactly_as_before(path):
    """No quiz text of the course needs escaping, so the chapters' quiz outputs are unchanged."""
    quiz = load_quiz(path)
    texts = [q.question for q in quiz.questions] + [q.explanation for q in quiz.questions]
    texts += [q.feedback_correct for q in quiz.questions] + [
        q.feedback_wrong for q in quiz.questions
    ]
    texts += [t for q in quiz.questions for c in q.choices for t in (c.text, c.feedback)]
    assert all(escape_text(t) == t for t in texts)
    assert (
        escape_text(r"$\log D < 0$ (Ross & Bagnell), t >= 50")
        == r"$\log D < 0$ (Ross & Bagnell), t >= 50"
    )


@pytest.mark.parametrize(
    ("answers", "error", "match"),
    [
        (
            {"reliability": 0},
            ValueError,
            r"answers\['reliability'\] must be a choice number from 1 to 4, got 0",
        ),
        (
            {"reliability": 5},
            ValueError,
            r"answers\['reliability'\] must be a choice number from 1 to 4, got 5",
        ),
        ({"reliability": -1}, ValueError, r"answers\['reliability'\] must be a choice number"),
        ({"reliability": "1"}, TypeError, r"answers\['reliability'\] must be an integer, got str"),
        (
            {"reliability": 1.0},
            TypeError,
            r"answers\['reliability'\] must be an integer, got float",
        ),
        (
            {"reliability": True},
            TypeError,
            r"answers\['reliability'\] must be an integer, got bool",
        ),
        ({"reliability": [1]}, TypeError, r"answers\['reliability'\] must be an integer, got list"),
        (
            {"neural": [1, 4]},
            ValueError,
            r"answers\['neural'\] must be a choice number from 1 to 3, got 4",
        ),
        ({"neural": []}, ValueError, r"answers\['neural'\] is empty"),
        ({"neural": [1, "3"]}, TypeError, r"answers\['neural'\] must be an integer"),
        ({"mle-counts": math.nan}, ValueError, r"answers\['mle-counts'\] must be finite"),
        ({"mle-counts": math.inf}, ValueError, r"answers\['mle-counts'\] must be finite"),
        ({"mle-counts": "0.57"}, TypeError, r"answers\['mle-counts'\] must be a real number"),
        ({"nope": 1}, ValueError, r"answers: quiz 1 has no question\(s\) \['nope'\]"),
        ([1, 2], TypeError, r"answers must be a dict"),
    ],
    ids=[
        "single-zero",
        "single-too-large",
        "single-negative",
        "single-str",
        "single-float",
        "single-bool",
        "single-list",
        "multiple-out-of-range",
        "multiple-empty",
        "multiple-str",
        "numeric-nan",
        "numeric-inf",
        "numeric-str",
        "unknown-id",
        "not-a-dict",
    ],
)
def test_recorded_answers_of_the_wrong_kind_are_errors_naming_the_question(answers, error, match):
    with pytest.raises(error, match=match):
        record_answers(1, answers)


def test_recorded_answers_of_the_right_kind_still_score():
    key = quiz_key(1)
    answers = {"reliability": np.int64(key["reliability"]), "neural": tuple(key["neural"])}
    rec = record_answers(1, {**answers, "mle-counts": 0.57})
    assert rec.record() == {"chapter": 1, "answered": 3, "correct": 3, "total": 6}


@pytest.mark.parametrize(
    ("chapter", "error", "match"),
    [
        (-1, ValueError, r"chapter must be a non-negative integer, got -1"),
        (1.5, TypeError, r"chapter must be an integer, got float"),
        ("1", TypeError, r"chapter must be an integer, got str"),
        (42, FileNotFoundError, r"quizzes/42_\*\.yaml, found 0"),
    ],
    ids=["negative", "float", "str", "no-such-chapter"],
)
def test_quiz_chapter_must_be_a_chapter_number(chapter, error, match):
    with pytest.raises(error, match=match):
        quiz_path(chapter)
    with pytest.raises(error, match=match):
        record_answers(chapter, {})


# -- tables and simulations ---------------------------------------------------------------------


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"rows": []}, ValueError, r"rows is empty"),
        ({"digits": 0}, ValueError, r"digits must be a positive integer, got 0"),
        ({"digits": -1}, ValueError, r"digits must be a positive integer, got -1"),
        ({"digits": 2.5}, TypeError, r"digits must be an integer, got float"),
    ],
    ids=["rows-empty", "digits-zero", "digits-negative", "digits-float"],
)
def test_markdown_table_rejects_bad_arguments(kwargs, error, match):
    with pytest.raises(error, match=match):
        markdown_table(**{"rows": [{"a": 1.23456}], **kwargs})


def test_markdown_table_is_unchanged_for_good_arguments():
    table = markdown_table([{"a": 1.23456, "b": None}], {"a": "A", "b": "B", "c": "C"}, digits=2)
    assert table.data == "| A | B | C |\n|---|---|---|\n| 1.2 | — | — |"


def _sim(controls):
    return Simulation("demo", "Demo", controls, lambda **p: p, lambda fig, r, p: None, str)


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: Control("k", "k", ()), r"control 'k' needs at least one value"),
        (lambda: Control("k", "k", (1, 2, 1)), r"control 'k': values must be distinct"),
        (lambda: Control("k", "k", (1, 2), default=3), r"control 'k': default 3 is not among"),
        (
            lambda: _sim((Control("k", "k", (1, 2)), Control("k", "k2", (3,)))),
            r"demo: controls must have distinct names",
        ),
        (lambda: _sim((Control("k", "k", (1, 2)),)).params(k=7), r"demo: k=7 is not one of"),
        (lambda: _sim((Control("k", "k", (1, 2)),)).result(j=1), r"demo has no control 'j'"),
    ],
    ids=[
        "no-values",
        "repeated-value",
        "default-unknown",
        "repeated-control",
        "unknown-value",
        "unknown-control",
    ],
)
def test_simulations_reject_unknown_and_repeated_controls(build, match):
    with pytest.raises(ValueError, match=match):
        build()
