"""Named experiments: the one path from an algorithm to a number the course publishes.

Each experiment is a function ``f(seed: int) -> dict`` registered under a name with
:func:`experiment`. It returns plain JSON-able data (numbers, strings, lists and dicts;
its docstring documents the keys). Notebooks, tests and benchmarks call :func:`run`;
instructors call ``python -m ilcourse reproduce NAME``.
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

# Modules that define experiments, one per chapter; listed here so that the registry is
# complete without importing heavy modules until they are needed.
MODULES = ("ch00_demonstrations", "ch01_behavioral_cloning", "ch02_dagger", "ch03_smile", "ch04_max_margin_irl", "ch05_maxent_irl")


@dataclass(frozen=True)
class Experiment:
    """A registered experiment."""

    name: str
    chapter: int
    func: Callable[..., dict[str, Any]]

    @property
    def description(self) -> str:
        """The first line of the experiment's docstring."""
        return inspect.getdoc(self.func).splitlines()[0]


_REGISTRY: dict[str, Experiment] = {}


def experiment(name: str, chapter: int) -> Callable:
    """Register ``func`` as the experiment ``name`` of ``chapter``."""

    def register(func: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
        if name in _REGISTRY:
            raise ValueError(f"experiment {name!r} is registered twice")
        if not inspect.getdoc(func):
            raise ValueError(f"experiment {name!r} needs a docstring (its first line is its description)")
        _REGISTRY[name] = Experiment(name, chapter, func)
        return func

    return register


def registry() -> dict[str, Experiment]:
    """All experiments, by name, in chapter order."""
    for module in MODULES:
        importlib.import_module(f"{__name__}.{module}")
    return dict(sorted(_REGISTRY.items(), key=lambda item: (item[1].chapter, item[0])))


def run(name: str, seed: int = 0) -> dict[str, Any]:
    """Run the experiment ``name`` with ``seed`` and return its results."""
    experiments = registry()
    if name not in experiments:
        raise KeyError(f"no experiment named {name!r}; known: {', '.join(experiments)}")
    return experiments[name].func(seed=seed)
