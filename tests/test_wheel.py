"""Issue 20: the package installs alone, from its wheel, with its own loose dependencies.

``python -m build`` makes the sdist and, from it, the wheel (so the sdist must hold all the
wheel needs); ``twine check --strict`` checks both. The wheel is installed with the ``neural``
and ``irl`` extras into a fresh virtual environment from the package index (the path of
``pip install "ilcourse[neural,irl] @ git+URL"`` on Colab or a JupyterHub), and run from a
folder outside the checkout: one named experiment per extra and a chapter's quiz, whose files
the wheel must carry. pip's cache (its default) spares a second run the downloads. Without the
package index the test skips with a message, except under ``CI=true``, where it fails.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import tarfile
import zipfile
from pathlib import Path

import pytest

from ilcourse.quiz import QUIZ_DIR, load_quiz, quiz_path
from tests.conftest import missing

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "ilcourse"
# Folders of the checkout that are no source of the package (environments, builds, caches).
NOT_SOURCE = shutil.ignore_patterns(
    ".git", ".venv", ".lockenv", "_build", "__pycache__", "*.egg-info", ".*-env", ".*_cache"
)
# Colab ships its own torch, which the extra's loose "torch>=2.3" keeps. A fresh environment
# has none, and a loose torch would pull the newest default build, several GB of CUDA
# libraries: the test pins the lock's version, whose CPU build (2.13.0+cpu, as the lock
# installs it) pip prefers where its sources hold it.
CONSTRAINTS = "torch==2.13.0\n"
INSTALL_TIMEOUT = 1800  # a cold pip cache downloads the whole environment


def _missing(reason: str):
    missing(reason, "the wheel test needs the package index")


def _run(args: list, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    """Run ``args`` in ``cwd`` with an environment that points at no checkout or venv; fail
    the test with its output if it exits non-zero."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "VIRTUAL_ENV")}
    env["OMP_NUM_THREADS"] = "1"
    proc = subprocess.run(
        [str(a) for a in args], cwd=cwd, env=env, capture_output=True, text=True, timeout=timeout
    )
    assert proc.returncode == 0, f"{args} exited {proc.returncode}:\n{proc.stdout}\n{proc.stderr}"
    return proc


@pytest.fixture(scope="module")
def dists(tmp_path_factory) -> dict[str, Path]:
    """The sdist and the wheel, built from a copy of the checkout (a build writes into its
    source folder)."""
    tmp = tmp_path_factory.mktemp("wheel")
    probe = [sys.executable, "-m", "pip", "index", "versions", "setuptools"]
    try:
        reached = subprocess.run(probe, capture_output=True, timeout=120).returncode == 0
    except subprocess.TimeoutExpired:
        reached = False
    if not reached:
        _missing("the package index cannot be reached")
    source = tmp / "source"
    shutil.copytree(ROOT, source, ignore=NOT_SOURCE)
    _run([sys.executable, "-m", "build", "--outdir", tmp / "dist", source], cwd=tmp)
    built = {p.suffix: p for p in (tmp / "dist").iterdir()}
    assert sorted(built) == [".gz", ".whl"], sorted(built)
    return {"sdist": built[".gz"], "wheel": built[".whl"], "tmp": tmp}


@pytest.fixture(scope="module")
def venv(dists) -> Path:
    """A fresh virtual environment (no system site packages) with the wheel and its extras."""
    tmp = dists["tmp"]
    subprocess.run([sys.executable, "-m", "venv", tmp / "venv"], check=True, timeout=300)
    (tmp / "constraints.txt").write_text(CONSTRAINTS)
    python = tmp / "venv" / "bin" / "python"
    wheel = f"{dists['wheel']}[neural,irl]"
    # (--no-compile: Python compiles what it imports; byte-compiling all of torch takes long)
    install = [python, "-m", "pip", "install", "--no-compile", "-c", tmp / "constraints.txt", wheel]
    _run(install, cwd=tmp, timeout=INSTALL_TIMEOUT)
    (tmp / "elsewhere").mkdir()
    return python


def test_twine_accepts_the_sdist_and_the_wheel(dists):
    check = [sys.executable, "-m", "twine", "check", "--strict", dists["sdist"], dists["wheel"]]
    out = _run(check, cwd=dists["tmp"]).stdout
    assert out.count("PASSED") == 2, out


def test_the_wheel_holds_every_module_the_quizzes_and_the_stored_results(dists):
    names = set(zipfile.ZipFile(dists["wheel"]).namelist())
    modules = {p.relative_to(ROOT).as_posix() for p in PACKAGE.rglob("*.py")}
    modules = {m for m in modules if "__pycache__" not in m}
    assert modules - names == set(), "modules missing from the wheel (pyproject.toml packages)"
    results = (PACKAGE / "experiments" / "results").glob("*.json")
    data = {p.relative_to(ROOT).as_posix() for p in results}
    data |= {f"ilcourse/_quizzes/{p.name}" for p in QUIZ_DIR.glob("*.yaml")}
    assert len(data) > 10 and data - names == set()


def test_the_sdist_holds_the_readme_and_the_quizzes(dists):
    with tarfile.open(dists["sdist"]) as tar:
        names = {n.split("/", 1)[1] for n in tar.getnames() if "/" in n}
    wanted = {"README.md", "pyproject.toml", "quizzes/__init__.py"}
    wanted |= {f"quizzes/{p.name}" for p in QUIZ_DIR.glob("*.yaml")}
    assert wanted - names == set()


def test_the_installed_wheel_shows_a_quiz_from_its_own_files(venv):
    code = (
        "import json, ilcourse\n"
        "from ilcourse.quiz import QUIZ_DIR, load_quiz, quiz_path, show_quiz\n"
        "show_quiz(1)\n"
        "quiz = load_quiz(quiz_path(1))\n"
        "print(json.dumps({'package': ilcourse.__file__, 'quizzes': str(QUIZ_DIR),\n"
        "    'files': len(list(QUIZ_DIR.glob('*.yaml'))), 'chapter': quiz.chapter,\n"
        "    'questions': [q.id for q in quiz.questions]}))\n"
    )
    out = _run([venv, "-c", code], cwd=venv.parents[2] / "elsewhere").stdout
    got = json.loads(out.strip().splitlines()[-1])
    site = venv.parents[1]
    assert Path(got["package"]).is_relative_to(site) and Path(got["quizzes"]).is_relative_to(site)
    assert got["files"] == len(list(QUIZ_DIR.glob("*.yaml")))
    assert got["chapter"] == 1
    assert got["questions"] == [q.id for q in load_quiz(quiz_path(1)).questions]


def _reproduce(venv: Path, name: str) -> dict:
    """``python -m ilcourse reproduce NAME`` in the fresh environment, from outside the
    checkout; its JSON result."""
    elsewhere = venv.parents[2] / "elsewhere"
    out = elsewhere / f"{name}.json"
    _run([venv, "-m", "ilcourse", "reproduce", name, "--json", out], cwd=elsewhere)
    return json.loads(out.read_text())


def test_the_irl_extra_runs_max_margin_irl(venv):
    """irl-ambiguity solves max-margin IRL's programs with cvxpy (the ``irl`` extra)."""
    rows = {row["name"]: row for row in _reproduce(venv, "irl-ambiguity")["rows"]}
    for name in ("zero", "goal", "time", "goal x 5"):  # each makes the demonstrations optimal
        assert abs(rows[name]["expert_regret"]) < 1e-6, rows[name]
    for row in rows.values():
        assert 0 <= row["left"] <= 1 and 0 <= row["right"] <= 1, row
    book = [row for name, row in rows.items() if name.startswith("max-margin, book")]
    assert len(book) == 2
    for row in book:  # only the mixture of max-margin's competitors matches the expert
        assert row["competitors"] >= 1 and row["mixture_mismatch"] < 1e-3, row


def test_the_neural_extra_runs_dagger_with_a_network(venv):
    """dagger-neural trains torch networks (the ``neural`` extra): DAgger recovers where BC
    from two demonstrations fails."""
    final = {row["policy"]: row for row in _reproduce(venv, "dagger-neural")["final"]}
    assert set(final) == {"BC", "BC, same labels", "DAgger"}
    for row in final.values():
        assert 0 <= row["success"] <= 1 and row["cost"] > 0, row
    assert final["DAgger"]["labels"] == final["BC, same labels"]["labels"] > final["BC"]["labels"]
    assert final["DAgger"]["success"] > 0.9 and final["BC"]["success"] < 0.5, final


def test_the_neural_extra_runs_sweeps_in_parallel_with_joblib(venv):
    """joblib (the ``neural`` extra's other half) spreads a sweep's runs over two worker
    processes and gives the results back in order."""
    code = (
        "import operator\n"
        "from ilcourse.progress import parallel_runs\n"
        "print(parallel_runs(operator.mul, [(2, 3), (4, 5), (6, 7)], jobs=2, desc='runs'))\n"
    )
    out = _run([venv, "-c", code], cwd=venv.parents[2] / "elsewhere").stdout
    assert out.strip().splitlines()[-1] == "[6, 20, 42]"
