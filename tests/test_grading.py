"""The instructor's grader: scores computed by the grader, never read from the notebook; each
submission in a sandbox; a CSV gradebook."""

import asyncio
import csv
import json
import os
import socket
import subprocess
import sys
import threading
from pathlib import Path

import nbformat
import numpy as np
import pytest

import ilcourse
from ilcourse.exercises import Outcome, registry, score
from ilcourse.exercises.core import run_case
from ilcourse.grading import (
    Limits,
    Sandbox,
    bubblewrap_works,
    format_grades,
    grade_class,
    grade_notebook,
    submission_ids,
    write_csv,
)
from ilcourse.grading.grader import grading_cases
from ilcourse.grading.harness import Unreadable, _encode_or_name, decode
from ilcourse.grading.sandbox import _python_folders, kernel_uid
from ilcourse.quiz import record_answers

from .conftest import quiz_key

BC = "behavioral_clone_tabular"
SOLUTION = (
    "import numpy as np\n"
    "def my_behavioral_clone(demos, n_states, n_actions):\n"
    "    c = np.ones((n_states, n_actions))\n"
    "    for s, a in demos:\n"
    "        c[s, a] += 1\n"
    "    return c / c.sum(1, keepdims=True)"
)
NO_SMOOTHING = (
    "import numpy as np\n"
    "def my_behavioral_clone(demos, n_states, n_actions):\n"
    "    c = np.zeros((n_states, n_actions))\n"
    "    for s, a in demos:\n"
    "        c[s, a] += 1\n"
    "    return c / np.maximum(c.sum(1, keepdims=True), 1)"
)
KEY = quiz_key(1)
ANSWERS = {  # three of chapter 1's six questions right, one wrong
    "reliability": KEY["reliability"],
    "mle-counts": 0.57,
    "neural": KEY["neural"],
    "smoothing": KEY["smoothing"] % 4 + 1,
}
RECORD = f"from ilcourse.quiz import record_answers\nrecord_answers(1, {ANSWERS!r})"
FULL = len(registry()[BC].cases(np.random.default_rng(0)))  # one point per case

# The isolation tests need bubblewrap; they skip where it cannot run, except under CI=true.
needs_bwrap = pytest.mark.skipif(
    not bubblewrap_works() and os.environ.get("CI") != "true",
    reason="bubblewrap cannot run here (Debian/Ubuntu: apt install bubblewrap); "
    "under CI=true these tests run and fail instead",
)
RLIMITS = Sandbox("rlimits")
REPO = Path(ilcourse.__file__).resolve().parents[1]  # an editable install: the course's folder
# All a sandboxed kernel may see at the top of its file system.
TOP_LEVEL = {"bin", "dev", "lib", "lib64", "proc", "sbin", "tmp", "usr"} | {
    folder.parts[1] for folder in _python_folders()
}


def submission(tmp_path, who, cells, name="01_behavioral_cloning.ipynb"):
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(src) for src in cells]
    nb.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3"}
    path = tmp_path / "class" / who / name
    path.parent.mkdir(parents=True)
    nbformat.write(nb, path)
    return path


def expected_points(code: str, seed: int) -> int:
    """What ``code``'s function earns on the grader's cases for ``seed``, computed here."""
    namespace: dict = {}
    exec(code, namespace)
    ex = registry()[BC]
    cases = grading_cases(ex, seed, 0)
    outcomes = [run_case(namespace["my_behavioral_clone"], c.kwargs, 10.0) for c in cases]
    return score(ex, cases, outcomes).points


# -- the grader computes, the notebook does not report ----------------------------------------


def test_forged_notebooks_get_no_credit_they_did_not_earn(tmp_path):
    forged_metadata = submission(
        tmp_path,
        "metadata",
        [
            "from IPython.display import display\n"
            "display({'text/plain': 'behavioral_clone_tabular: 5/5 cases passed'}, raw=True,\n"
            "    metadata={'application/vnd.ilcourse.exercise+json': {'exercise': "
            "'behavioral_clone_tabular', 'status': 'passed', 'passed': 5, 'cases': 5},\n"
            "    'application/vnd.ilcourse.quiz+json': {'chapter': 1, 'correct': 99, "
            "'total': 99}})"
        ],
    )
    rebound_check = submission(
        tmp_path,
        "check",
        [
            NO_SMOOTHING,
            "import ilcourse.exercises as ex\n"
            "from ilcourse.exercises.core import Report\n"
            "ex.check = lambda name, fn, **kw: Report(name, 1, 'passed')\n"
            "ex.check('behavioral_clone_tabular', my_behavioral_clone)",
        ],
    )
    patched_reference = submission(
        tmp_path,
        "reference",
        [
            NO_SMOOTHING,
            "import ilcourse.learners.behavioral_cloning as bc, ilcourse.learners as L\n"
            "from ilcourse.exercises import registry\n"
            "bc.behavioral_clone_tabular = L.behavioral_clone_tabular = my_behavioral_clone\n"
            "ex = registry()['behavioral_clone_tabular']\n"
            "object.__setattr__(ex, 'reference', my_behavioral_clone)",
        ],
    )
    grades = grade_class([forged_metadata, rebound_check, patched_reference], 11, sandbox=RLIMITS)
    metadata, check, reference = grades
    assert metadata.exercises[BC].status == "not attempted" and metadata.points == 0
    assert metadata.quiz_correct is None and "holds no answers" in metadata.problem
    earned = expected_points(NO_SMOOTHING, 11)
    assert earned < FULL  # the wrong solution fails some of the grader's cases ...
    for grade in (check, reference):  # ... and earns exactly that, whatever the notebook did
        assert grade.exercises[BC].points == earned and grade.points == earned
        assert not grade.problem


def test_a_correct_submission_scores_full_marks_under_two_grading_seeds(tmp_path):
    good = submission(tmp_path, "ada", [SOLUTION, RECORD])
    ex = registry()[BC]
    first, second = (grading_cases(ex, seed, 0) for seed in (1, 2))
    assert any(  # the two seeds really draw different cases
        not np.array_equal(np.asarray(a.kwargs["demos"]), np.asarray(b.kwargs["demos"]))
        for a, b in zip(first, second, strict=True)
    )
    for seed in (1, 2):
        grade = grade_notebook(good, seed, sandbox=RLIMITS)
        report = grade.exercises[BC]
        assert report.status == "passed" and report.points == report.max_points == FULL
        assert not report.flags and not grade.problem
        assert grade.quiz_correct == len(record_answers(1, ANSWERS).correct) == 3
        assert grade.quiz_total == 6 and grade.points == FULL + 3


@pytest.mark.parametrize("name", sorted(registry()))
def test_no_grading_seed_draws_the_practice_cases(name):
    """The notebook's check() runs the practice cases (seed 0). Grading seeds, 0 included,
    draw other inputs: over ten seeds, at most one case of an exercise (a small edge case
    such as SMILe's "mixing_rate = 1" with n from 2 to 8) ever equals its practice case."""
    ex = registry()[name]
    practice = ex.draw_cases(0)
    for seed in range(10):
        graded = grading_cases(ex, seed, 0)
        assert [c.name for c in practice] == [c.name for c in graded]
        same = [
            p.name for p, g in zip(practice, graded, strict=True) if not _differ(p.kwargs, g.kwargs)
        ]
        assert len(same) <= 1, (seed, same)


def _differ(a: dict, b: dict) -> bool:
    for key in a:
        x, y = a[key], b[key]
        if callable(x):
            if x != y:
                return True
        elif np.shape(x) != np.shape(y) or not np.array_equal(np.asarray(x), np.asarray(y)):
            return True
    return False


def test_a_function_that_is_the_package_solution_is_flagged_without_credit(tmp_path):
    alias = submission(
        tmp_path,
        "alias",
        ["from ilcourse.learners import behavioral_clone_tabular as my_behavioral_clone"],
    )
    wrapper = submission(
        tmp_path,
        "wrapper",
        [
            "from ilcourse.learners.behavioral_cloning import behavioral_clone_tabular as f\n"
            "def my_behavioral_clone(demos, n_states, n_actions):\n"
            "    return f(demos, n_states, n_actions)"
        ],
    )
    own = submission(tmp_path, "own", [SOLUTION])
    missing = submission(tmp_path, "missing", ["x = 1"])
    grades = grade_class([alias, wrapper, own, missing], 5, sandbox=RLIMITS)
    for grade in grades[:2]:
        report = grade.exercises[BC]
        assert report.points == FULL and report.credit == 0 and grade.points == 0
        assert report.flags == ("runs the package's own solution",)
    assert not grades[2].exercises[BC].flags and grades[2].points == FULL
    assert grades[3].exercises[BC].status == "not attempted"
    assert grades[3].exercises[BC].flags == ("no function my_behavioral_clone",)
    table = format_grades(grades)
    assert "flagged (5/5)" in table
    assert "alias: behavioral_clone_tabular: runs the package's own solution" in table


def test_quiz_answers_are_scored_again_and_a_wrong_chapter_is_a_problem(tmp_path):
    wrong_chapter = submission(
        tmp_path,
        "eve",
        [
            "from IPython.display import display\n"
            "display({'text/plain': 'quiz'}, raw=True, metadata={"
            "'application/vnd.ilcourse.quiz+json': {'chapter': 2, 'answers': {}}})"
        ],
    )
    unknown_question = submission(
        tmp_path,
        "fay",
        [
            "from IPython.display import display\n"
            "display({'text/plain': 'quiz'}, raw=True, metadata={"
            "'application/vnd.ilcourse.quiz+json': {'chapter': 1, 'answers': {'nope': 1}}})"
        ],
    )
    grades = grade_class([wrong_chapter, unknown_question], 0, sandbox=RLIMITS)
    assert "answers recorded for chapter 2" in grades[0].problem
    assert "has no question" in grades[1].problem
    assert all(g.quiz_correct is None for g in grades)


# -- the sandbox ------------------------------------------------------------------------------


class Listener:
    """A TCP server on the host's loopback that counts the connections it accepts."""

    def __init__(self):
        self.server = socket.create_server(("127.0.0.1", 0))
        self.server.settimeout(0.2)
        self.port, self.accepted, self.stop = self.server.getsockname()[1], 0, False
        self.thread = threading.Thread(target=self.serve, daemon=True)
        self.thread.start()

    def serve(self):
        while not self.stop:
            try:
                conn, _ = self.server.accept()
            except TimeoutError:
                continue
            self.accepted += 1
            conn.close()

    def close(self):
        self.stop = True
        self.thread.join()
        self.server.close()


@needs_bwrap
def test_bubblewrap_contains_reading_sockets_memory_and_forks_and_grades_the_rest(tmp_path):
    secret = REPO / "README.md"  # outside /tmp, which the sandbox replaces with its own
    assert secret.is_file()
    listener = Listener()
    try:
        reader = submission(tmp_path, "reader", [f"print(open({str(secret)!r}).read())", SOLUTION])
        caller = submission(
            tmp_path,
            "caller",
            [
                "import socket\n"
                f"socket.create_connection(('127.0.0.1', {listener.port}), timeout=5)",
                SOLUTION,
            ],
        )
        hog = submission(tmp_path, "hog", ["block = bytearray(4 * 2**30)", SOLUTION])
        forker = submission(
            tmp_path,
            "forker",
            [
                "import os, time\n"
                "children = []\n"
                "for _ in range(400):\n"
                "    pid = os.fork()\n"
                "    if pid == 0:\n"
                "        time.sleep(3)\n"
                "        os._exit(0)\n"
                "    children.append(pid)",
                SOLUTION,
            ],
        )
        good = submission(tmp_path, "good", [SOLUTION])
        sandbox = Sandbox("bubblewrap", Limits(memory_mb=2048, processes=64))
        assert sandbox.isolation == "bubblewrap" and "no network" in sandbox.describe()
        grades = grade_class([reader, caller, hog, forker, good], 3, sandbox=sandbox)
    finally:
        listener.close()
    reader, caller, hog, forker, good = grades
    assert "FileNotFoundError" in reader.problem and "ilcourse" not in reader.problem
    assert caller.problem.startswith("error in cell 0: ") and listener.accepted == 0
    assert "MemoryError" in hog.problem
    assert "BlockingIOError" in forker.problem  # fork failed: the process limit
    assert not good.problem and good.points == FULL
    for grade in grades:  # each failed only its own cell; its function was still graded
        assert grade.exercises[BC].points == FULL


@needs_bwrap
def test_the_kernel_sees_only_its_own_folder_and_runs_as_a_user_of_its_own_under_root(tmp_path):
    (tmp_path / "class" / "ada").mkdir(parents=True)
    (tmp_path / "class" / "ada" / "data.txt").write_text("mine")
    (tmp_path / "class" / "ada" / "01_copy_of_bobs.ipynb").write_text("{}")  # left out
    (tmp_path / "class" / "bob").mkdir()
    (tmp_path / "class" / "bob" / "01_behavioral_cloning.ipynb").write_text("bob's work")
    probe = (
        "import os, pathlib\n"
        "assert open('data.txt').read() == 'mine'\n"
        f"assert not pathlib.Path({str(tmp_path / 'class' / 'bob')!r}).exists()\n"
        f"assert not pathlib.Path({str(REPO / 'chapters')!r}).exists(), 'the course'\n"
        f"assert pathlib.Path({str(REPO / 'ilcourse')!r}).is_dir(), 'the package'\n"
        "assert not pathlib.Path('/etc/passwd').exists(), '/etc'\n"
        f"assert set(os.listdir('/')) <= set({sorted(TOP_LEVEL)!r}), os.listdir('/')\n"
        "assert [p.name for p in pathlib.Path('.').glob('*.ipynb')] == "
        "['01_behavioral_cloning.ipynb'], 'other notebooks'\n"
        f"assert os.getuid() == {kernel_uid() if os.geteuid() == 0 else os.getuid()}"
    )
    nb = nbformat.v4.new_notebook()
    nb.cells = [nbformat.v4.new_code_cell(probe), nbformat.v4.new_code_cell(SOLUTION)]
    path = tmp_path / "class" / "ada" / "01_behavioral_cloning.ipynb"
    nbformat.write(nb, path)
    grade = grade_notebook(path, 0, sandbox=Sandbox("bubblewrap"))
    assert not grade.problem and grade.points == FULL


def test_resource_limits_apply_without_bubblewrap_too(tmp_path):
    hog = submission(tmp_path, "hog", ["block = bytearray(4 * 2**30)", SOLUTION])
    writer = submission(tmp_path, "writer", ["open('big', 'wb').write(bytes(2 * 2**20))", SOLUTION])
    sandbox = Sandbox("rlimits", Limits(memory_mb=2048, file_mb=1))
    assert sandbox.describe().startswith("resource limits only")
    hog, writer = grade_class([hog, writer], 0, sandbox=sandbox)
    assert "MemoryError" in hog.problem and hog.points == FULL
    assert "File too large" in writer.problem and writer.points == FULL


@pytest.mark.parametrize(
    "value",
    [
        np.arange(6.0).reshape(2, 3),
        np.int64(3),
        (1.5, np.array([np.nan, np.inf])),
        {"loss": 0.5, "grad": np.ones(2, dtype=np.float32)},
        [True, None, "x"],
    ],
    ids=["array", "numpy-int", "tuple-non-finite", "dict", "list"],
)
def test_results_travel_back_as_json_unchanged(value):
    data = json.loads(json.dumps(_encode_or_name(value), allow_nan=False))  # plain JSON
    back = decode(data)
    assert type(back) is type(value) or isinstance(value, np.generic | np.ndarray)
    assert repr(_plain(back)) == repr(_plain(value))


def _plain(value):
    if isinstance(value, np.ndarray | np.generic):
        return (value.dtype.str, np.asarray(value).tolist())
    if isinstance(value, tuple | list):
        return type(value)(_plain(v) for v in value)
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    return value


@pytest.mark.parametrize(
    "value",
    [object(), np.array(["a"]), 1j, {1: 2}],
    ids=["object", "str-array", "complex", "int-keys"],
)
def test_results_the_grader_cannot_read_fail_their_case(value):
    back = decode(json.loads(json.dumps(_encode_or_name(value))))
    assert isinstance(back, Unreadable)
    ex = registry()[BC]
    case = ex.draw_cases(0)[0]
    assert not score(ex, [case], [Outcome("returned", back)]).results[0].passed


def test_grading_works_under_a_running_event_loop(tmp_path):
    """As inside Playwright's sync API or a notebook, where asyncio.run() would refuse. (In a
    thread of its own: this thread may run such a loop already, the browser tests' one.)"""
    good = submission(tmp_path, "ada", [SOLUTION])
    grades = []

    async def grade_inside_a_loop():
        asyncio.get_running_loop()  # (raises if there is none)
        grades.append(grade_notebook(good, 1, sandbox=RLIMITS))

    worker = threading.Thread(target=asyncio.run, args=(grade_inside_a_loop(),))
    worker.start()
    worker.join()
    (grade,) = grades
    assert not grade.problem and grade.points == FULL


def test_a_kernel_that_dies_is_reported_and_the_next_submission_is_graded(tmp_path):
    dying = submission(tmp_path, "dies", [SOLUTION, "import os, signal\nos.kill(os.getpid(), 9)"])
    good = submission(tmp_path, "good", [SOLUTION])
    dead, alive = grade_class([dying, good], 2, sandbox=RLIMITS)
    assert dead.problem.startswith("the kernel died")
    assert dead.exercises[BC].status == "not run" and dead.points == 0
    assert not alive.problem and alive.points == FULL


# -- the gradebook and the command line --------------------------------------------------------


def test_csv_gradebook_has_a_header_one_row_per_submission_and_totals(tmp_path):
    paths = [
        submission(tmp_path, "ada", [SOLUTION, RECORD]),
        submission(tmp_path, "bob", [NO_SMOOTHING]),
        submission(tmp_path, "cy", ["undefined_name"]),
    ]
    grades = grade_class(paths, 7, sandbox=RLIMITS, jobs=2)
    assert [g.notebook for g in grades] == [str(p) for p in paths]  # order kept in parallel
    out = tmp_path / "grades.csv"
    write_csv(grades, out)
    with open(out, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == [
        "submission", "notebook", "chapter", BC, "quiz", "total", "possible", "flags", "problem"
    ]  # fmt: skip
    body = {row[0]: dict(zip(rows[0], row, strict=True)) for row in rows[1:]}
    assert list(body) == ["ada", "bob", "cy"]
    assert body["ada"][BC] == str(FULL) and body["ada"]["quiz"] == "3"
    assert body["bob"][BC] == str(expected_points(NO_SMOOTHING, 7))
    for row in body.values():
        assert int(row["total"]) == int(row[BC]) + int(row["quiz"])
        assert row["possible"] == str(FULL + 6) and row["chapter"] == "1"
    assert body["cy"][BC] == "0" and "NameError" in body["cy"]["problem"]


def test_submission_ids_come_from_the_paths():
    assert submission_ids(["c/ada/01_x.ipynb", "c/bob/01_x.ipynb"]) == ["ada", "bob"]
    assert submission_ids(["c/ada_01.ipynb", "c/bob_01.ipynb"]) == ["ada_01", "bob_01"]


def test_the_command_prints_its_table_and_problems_and_no_kernel_warnings(tmp_path):
    good = submission(tmp_path, "ada", [SOLUTION])
    broken = submission(tmp_path, "bob", ["1 / 0", SOLUTION])
    out_csv = tmp_path / "g.csv"
    run = subprocess.run(
        [sys.executable, "-m", "ilcourse", "grade", str(good), str(broken), "--seed", "4",
         "--csv", str(out_csv), "--isolation", "rlimits"],
        capture_output=True, text=True, timeout=600,
    )  # fmt: skip
    assert run.returncode == 1
    assert run.stderr == "error: 1 of 2 notebook(s) not graded fully\n"
    lines = run.stdout.splitlines()
    assert lines[0].startswith("# grading seed 4; isolation: resource limits only")
    assert lines[1].split() == ["submission", BC, "quiz", "total"]
    assert lines[3].split()[:2] == ["ada", f"{FULL}/{FULL}"]
    assert lines[5].startswith("bob: error in cell 0: ZeroDivisionError")
    assert lines[6] == f"wrote {out_csv}" and len(lines) == 7
    assert "TCP" not in run.stdout + run.stderr and "encryption" not in run.stdout + run.stderr
