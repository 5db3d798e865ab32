"""The exercises' cases are drawn from a seed: the reference passes whatever the seed, the
cases change with it (so the grader's unseen seeds give unseen cases) but not their names,
and every case's arguments pickle (the grader sends them to the learner's kernel)."""

import json
import pickle
from pathlib import Path

import numpy as np
import pytest

from ilcourse.exercises import check, registry

CHAPTERS = Path(__file__).resolve().parents[1] / "chapters"
SEEDS = (0, 1, 12345)
EXERCISES = sorted(registry())


def _same(a, b) -> bool:
    """Whether two case arguments are equal (arrays, numbers, lists, tuples, callables)."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.shape(a) == np.shape(b) and bool(np.array_equal(a, b))
    if isinstance(a, list | tuple) and isinstance(b, list | tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[key], b[key]) for key in a)
    return type(a) is type(b) and a == b


def _same_cases(first, second) -> bool:
    return len(first) == len(second) and all(
        _same(a.kwargs, b.kwargs) for a, b in zip(first, second, strict=True)
    )


@pytest.mark.parametrize("name", EXERCISES)
@pytest.mark.parametrize("seed", SEEDS)
def test_the_reference_passes_for_every_seed(name, seed):
    ex = registry()[name]
    report = check(name, ex.reference, seed=seed)
    assert report.status == "passed", str(report)
    assert report.n_passed == report.n_cases == len(ex.draw_cases(seed)) > 0


@pytest.mark.parametrize("name", EXERCISES)
def test_cases_depend_on_the_seed_and_are_reproducible(name):
    ex = registry()[name]
    assert _same_cases(ex.draw_cases(3), ex.draw_cases(3))
    for seed, other in [(0, 1), (1, 12345), (0, 12345)]:
        assert not _same_cases(ex.draw_cases(seed), ex.draw_cases(other)), (seed, other)


@pytest.mark.parametrize("name", EXERCISES)
def test_case_names_and_hints_do_not_depend_on_the_seed(name):
    ex = registry()[name]
    practice = ex.draw_cases(0)
    assert len({c.name for c in practice}) == len(practice)  # the notebook prints the names
    for seed in SEEDS[1:]:
        cases = ex.draw_cases(seed)
        assert [c.name for c in cases] == [c.name for c in practice]
        assert [c.hint for c in cases] == [c.hint for c in practice]
        assert [c.points for c in cases] == [c.points for c in practice]


@pytest.mark.parametrize("name", EXERCISES)
@pytest.mark.parametrize("seed", SEEDS)
def test_case_arguments_pickle(name, seed):
    ex = registry()[name]
    for case in ex.draw_cases(seed):
        back = pickle.loads(pickle.dumps(case.kwargs))
        assert _same(back, case.kwargs), case.name
        # the unpickled arguments give the reference's answer on the originals
        assert ex.compare(ex.reference(**case.kwargs), ex.reference(**back)), case.name


@pytest.mark.parametrize("name", EXERCISES)
def test_the_learner_function_is_the_one_in_the_chapter_notebook(name):
    ex = registry()[name]
    assert ex.function.isidentifier() and ex.function.startswith("my_")
    (notebook,) = CHAPTERS.glob(f"{ex.chapter:02d}_*.ipynb")
    cells = json.loads(notebook.read_text(encoding="utf-8"))["cells"]
    code = "\n".join("".join(cell["source"]) for cell in cells if cell["cell_type"] == "code")
    assert f"def {ex.function}(" in code
    assert f'check("{name}", {ex.function})' in code


@pytest.mark.parametrize("name", EXERCISES)
def test_the_solutions_are_named_functions_of_the_package(name):
    ex = registry()[name]
    assert ex.solutions and all(callable(fn) for fn in ex.solutions)
    assert all(fn.__module__.startswith("ilcourse.") for fn in ex.solutions)
