"""Progress of the long runs: a bar on stderr when the command line (on a terminal, or told so)
or a caller asks, one tick per run; nothing anywhere by default in a library call, so the
chapters' stored outputs do not change; the same results either way, in the same order, with
one job or several."""

import inspect
import sys
import time

import pytest

import ilcourse.grading
from ilcourse import experiments
from ilcourse.cli import main
from ilcourse.experiments import Experiment
from ilcourse.grading import Grade, grade_class
from ilcourse.progress import parallel_runs, track


def _square_late(x: int) -> int:
    """``x * x``, later for a smaller ``x``: with two jobs the runs finish out of order."""
    time.sleep(0.2 / (1 + x))
    return x * x


def _tiny_sweep(seed: int = 0, n_runs: int = 4, jobs: int = 1, progress: bool = False) -> dict:
    """A sweep of tiny runs (a stand-in for a stored sweep, for the command line)."""
    args = [(seed + k,) for k in range(n_runs)]
    return {"squares": parallel_runs(_square_late, args, jobs=jobs, desc="tiny", progress=progress)}


@pytest.fixture
def tiny(monkeypatch):
    """The tiny sweep, registered as the experiment ``tiny-sweep`` for the test."""
    monkeypatch.setitem(
        experiments._REGISTRY._entries, "tiny-sweep", Experiment("tiny-sweep", 0, _tiny_sweep)
    )


def _bar_lines(err: str) -> list[str]:
    """The states of the tqdm bars in ``err`` (tqdm redraws a bar after a carriage return)."""
    return [part for line in err.splitlines() for part in line.split("\r") if "|" in part]


def _only_bar(err: str, desc: str) -> str:
    """The last state of the one bar ``desc`` that ``err`` holds, and nothing else."""
    bars = _bar_lines(err)
    assert bars and all(b.startswith(f"{desc}:") for b in bars), err
    assert err.replace("\r", "").replace("\n", "") == "".join(bars), err
    return bars[-1]


def test_reproduce_shows_a_bar_on_stderr_and_the_same_stdout(tiny, capsys):
    assert main(["reproduce", "tiny-sweep", "--seed", "2", "--progress"]) == 0
    with_bar = capsys.readouterr()
    assert main(["reproduce", "tiny-sweep", "--seed", "2", "--no-progress"]) == 0
    without = capsys.readouterr()
    assert with_bar.out == without.out and "squares: (list of 4; see --json)" in with_bar.out
    assert "4/4" in _only_bar(with_bar.err, "tiny")
    assert without.err == ""
    assert "4/4" not in with_bar.out and "tiny:" not in with_bar.out


def test_the_command_shows_progress_by_default_on_a_terminal_only(tiny, monkeypatch, capsys):
    assert main(["reproduce", "tiny-sweep"]) == 0  # stderr captured: not a terminal
    piped = capsys.readouterr()
    assert piped.err == ""
    monkeypatch.setattr(sys.stderr, "isatty", lambda: True)
    assert main(["reproduce", "tiny-sweep"]) == 0
    terminal = capsys.readouterr()
    assert terminal.out == piped.out and "4/4" in _only_bar(terminal.err, "tiny")
    assert main(["reproduce", "tiny-sweep", "--no-progress"]) == 0
    assert capsys.readouterr().err == ""


def test_reproduce_without_a_progress_option_prints_nothing_on_stderr(capsys):
    assert "progress" not in experiments.registry()["reward-gaming"].options
    assert main(["reproduce", "reward-gaming", "--progress"]) == 0
    assert capsys.readouterr().err == ""


def test_parallel_runs_keep_their_order_and_results_with_any_number_of_jobs(capsys):
    args = [(k,) for k in range(5)]
    serial = parallel_runs(_square_late, args, jobs=1, desc="serial", progress=True)
    two = parallel_runs(_square_late, args, jobs=2, desc="two jobs", progress=True)
    assert serial == two == [k * k for k in range(5)]
    bars = _bar_lines(capsys.readouterr().err)
    assert any(b.startswith("serial:") and "5/5" in b for b in bars)
    assert any(b.startswith("two jobs:") and "5/5" in b for b in bars)


def test_jobs_and_progress_reach_a_registered_sweep(tiny, tmp_path, capsys):
    one, two = tmp_path / "one.json", tmp_path / "two.json"
    assert main(["reproduce", "tiny-sweep", "--jobs", "1", "--progress", "--json", str(one)]) == 0
    assert main(["reproduce", "tiny-sweep", "--jobs", "2", "--progress", "--json", str(two)]) == 0
    assert one.read_text() == two.read_text() and '"squares"' in one.read_text()
    assert len(_bar_lines(capsys.readouterr().err)) >= 2


def test_library_calls_are_silent_unless_asked(capsys):
    items = [1, 2, 3]
    assert track(items, desc="quiet") is items
    assert parallel_runs(_square_late, [(1,), (2,)], jobs=1, desc="quiet") == [1, 4]
    assert _tiny_sweep(n_runs=2) == {"squares": [0, 1]}
    assert capsys.readouterr() == ("", "")
    for exp in experiments.registry().values():  # what the chapters call: silent
        if "progress" in exp.options:
            assert inspect.signature(exp.func).parameters["progress"].default is False, exp.name


def test_a_real_sweep_gives_the_same_results_with_and_without_its_bar(capsys):
    options = {"horizons": (10, 20), "n_seeds": 2, "n_eval": 50}  # 4 runs of DAgger
    quiet = experiments.run("dagger-horizon", seed=3, **options)
    assert capsys.readouterr() == ("", "")
    shown = experiments.run("dagger-horizon", seed=3, progress=True, **options)
    captured = capsys.readouterr()
    assert shown == quiet and captured.out == ""
    assert "4/4" in _only_bar(captured.err, "dagger-horizon")


def test_progress_must_be_a_bool():
    with pytest.raises(TypeError, match="progress must be a bool, got str"):
        track([1], desc="x", progress="yes")
    with pytest.raises(TypeError, match="progress must be a bool"):
        parallel_runs(_square_late, [(1,)], jobs=1, desc="x", progress=1)
    with pytest.raises(TypeError, match="progress must be a bool"):
        grade_class(["a.ipynb"], 0, jobs=2, progress="no")


def _fake_grade(path, seed, timeout, sandbox, case_timeout) -> Grade:
    """A grade computed from the path alone, instead of running the notebook."""
    time.sleep(0.3 if path.startswith("a") else 0.0)  # the first finishes last
    return Grade(path, 1, quiz_correct=len(path) % 4, quiz_total=3)


@pytest.mark.parametrize("jobs", [1, 2])
def test_grade_ticks_once_per_submission_and_prints_the_same_table(jobs, monkeypatch, capsys):
    monkeypatch.setattr(ilcourse.grading, "grade_notebook", _fake_grade)
    paths = ["a/01_x.ipynb", "bb/01_x.ipynb", "ccc/01_x.ipynb"]
    argv = ["grade", *paths, "--seed", "5", "--isolation", "rlimits", "--jobs", str(jobs)]
    assert main([*argv, "--progress"]) == 0
    with_bar = capsys.readouterr()
    assert main([*argv, "--no-progress"]) == 0
    without = capsys.readouterr()
    assert with_bar.out == without.out
    assert [line.split()[0] for line in with_bar.out.splitlines()[3:]] == ["a", "bb", "ccc"]
    assert "3/3" in _only_bar(with_bar.err, "grading")
    assert without.err == ""
    grades = grade_class(paths, 5, jobs=jobs)
    assert [g.notebook for g in grades] == paths and capsys.readouterr() == ("", "")


def test_no_stored_notebook_output_holds_a_progress_bar():
    """The chapters call the same experiments with the silent default: no tqdm text (its
    ``it/s]`` rate, its carriage-return redraws) and no progress widget in any stored output."""
    import json
    from pathlib import Path

    traces = ("it/s]", "s/it]", "run/s]", "FloatProgressModel", "tqdm")
    found = []
    for path in sorted((Path(__file__).resolve().parents[1] / "chapters").glob("*.ipynb")):
        notebook = json.loads(path.read_text())
        widgets = json.dumps(notebook.get("metadata", {}).get("widgets", {}))
        found += [f"{path.name}: widget state" for t in traces if t in widgets]
        for i, cell in enumerate(notebook["cells"]):
            for out in cell.get("outputs", []):
                text = json.dumps(out)
                if "show_source" in "".join(cell.get("source", [])):
                    continue
                found += [f"{path.name} cell {i}: {t!r}" for t in traces if t in text]
                if out.get("output_type") == "stream" and "\r" in "".join(out.get("text", [])):
                    found.append(f"{path.name} cell {i}: a carriage return in {out['name']}")
    assert found == []
