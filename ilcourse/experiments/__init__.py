"""Named experiments: the one path from an algorithm to a number the course publishes.

Each experiment is a function ``f(seed: int, ...) -> dict`` registered under a name with
:func:`experiment`. It returns plain JSON-able data (numbers, strings, lists and dicts;
its docstring documents the keys). Notebooks, tests and benchmarks call :func:`run`;
instructors call ``python -m ilcourse reproduce NAME``. Experiments too long for a
notebook (a sweep over many seeds) are run once with ``reproduce NAME --store`` and their
results kept in ``ilcourse/experiments/results/NAME.json``, which :func:`stored` reads.
An experiment made of many runs takes a ``progress`` option (False by default, so a notebook
shows nothing): True shows a bar with one tick per run (:mod:`ilcourse.progress`), as
``reproduce`` does on a terminal.
"""

from __future__ import annotations

import inspect
import json
import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from .._validation import check_int
from ..registry import Registry

RESULTS = Path(__file__).parent / "results"


@dataclass(frozen=True)
class Experiment:
    """A registered experiment."""

    name: str
    chapter: int
    func: Callable[..., dict[str, Any]]

    @property
    def options(self) -> tuple[str, ...]:
        """The keyword options the experiment takes besides ``seed``."""
        return tuple(name for name in inspect.signature(self.func).parameters if name != "seed")

    @property
    def description(self) -> str:
        """The first line of the experiment's docstring."""
        return inspect.getdoc(self.func).splitlines()[0]


_REGISTRY: Registry[Experiment] = Registry(
    "experiment", __name__, order=lambda e: (e.chapter, e.name)
)


def experiment(name: str, chapter: int) -> Callable:
    """Register ``func`` as the experiment ``name`` of ``chapter``."""

    def register(func: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
        if not inspect.getdoc(func):
            raise ValueError(
                f"experiment {name!r} needs a docstring (its first line is its description)"
            )
        _REGISTRY.add(name, Experiment(name, chapter, func))
        return func

    return register


def registry() -> dict[str, Experiment]:
    """All experiments, by name, in chapter order."""
    return _REGISTRY.entries()


def run(name: str, seed: int = 0, **options: Any) -> dict[str, Any]:
    """Run the experiment ``name`` with ``seed`` (and any of its keyword ``options``).

    Raises
    ------
    KeyError
        If there is no experiment ``name`` (the message lists the known names).
    TypeError
        If ``seed`` is not an integer, or an option is not one the experiment takes.
    ValueError
        If ``seed`` is negative.
    """
    exp = _REGISTRY.get(name)
    check_int(seed, "seed", minimum=0)
    unknown = sorted(set(options) - set(exp.options))
    if unknown:
        raise TypeError(
            f"experiment {name!r} takes no option {', '.join(unknown)}; "
            f"it takes {', '.join(exp.options) or 'none'}"
        )
    return exp.func(seed=seed, **options)


def stored(name: str) -> dict[str, Any]:
    """The stored results of ``name``, written by ``python -m ilcourse reproduce NAME --store``.

    Raises
    ------
    ValueError
        If ``name`` is not a plain experiment name (a path, or not a string).
    FileNotFoundError
        If no results are stored under ``name``.
    """
    path = _results_path(name)
    if not path.exists():
        raise FileNotFoundError(
            f"no stored results for {name!r} at {path}; "
            f"run 'python -m ilcourse reproduce {name} --store'"
        )
    return json.loads(path.read_text())


def store(name: str, results: dict[str, Any]) -> Path:
    """Write ``results`` as the stored results of ``name`` and return the file's path.

    Raises
    ------
    ValueError
        If ``name`` is not a plain experiment name.
    TypeError
        If ``results`` is not a dict (or holds values JSON cannot write).
    """
    path = _results_path(name)
    if not isinstance(results, dict):
        raise TypeError(f"results must be a dict, got {type(results).__name__}")
    text = json.dumps(results, indent=1) + "\n"  # before the file is touched: a bad value raises
    RESULTS.mkdir(exist_ok=True)
    path.write_text(text)
    return path


def _results_path(name: str) -> Path:
    if not isinstance(name, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_-]*", name):
        raise ValueError(
            f"name must be an experiment name (letters, digits, '-', '_'), got {name!r}"
        )
    return RESULTS / f"{name}.json"
