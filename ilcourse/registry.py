"""Entries registered by name, one module per chapter: what experiments and exercises share.

:mod:`ilcourse.experiments` registers named experiments and :mod:`ilcourse.exercises` autograded
exercises, each in a :class:`Registry`. A chapter's module (``chNN_name.py``) adds its entries
when it is imported; :meth:`Registry.entries` imports the package's chapter modules first, so the
registry is complete without importing heavy modules (PyTorch, Gymnasium) before they are needed.
"""

from __future__ import annotations

import importlib
import pkgutil
import re
from collections.abc import Callable
from typing import Any, Generic, TypeVar

T = TypeVar("T")


class Registry(Generic[T]):
    """Entries of one kind by name, filled by the modules of one package.

    Parameters
    ----------
    kind : str
        What an entry is ("experiment", "exercise"), for error messages.
    package : str
        The package whose chapter modules (named ``chNN_...``) register the entries.
    order : callable, optional
        Sort key of an entry for :meth:`entries` (default: registration order).
    """

    def __init__(
        self,
        kind: str,
        package: str,
        order: Callable[[T], Any] | None = None,
    ) -> None:
        self.kind, self.package, self.order = kind, package, order
        self._entries: dict[str, T] = {}

    def add(self, name: str, entry: T) -> T:
        """Register ``entry`` under ``name`` (a name may be registered once)."""
        if name in self._entries:
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        self._entries[name] = entry
        return entry

    def entries(self) -> dict[str, T]:
        """Every entry by name, after importing the modules that register them."""
        for module in self.modules():
            importlib.import_module(f"{self.package}.{module}")
        items = list(self._entries.items())
        if self.order is not None:
            items.sort(key=lambda item: self.order(item[1]))
        return dict(items)

    def modules(self) -> list[str]:
        """The package's chapter modules (``chNN_...``), in chapter order."""
        path = importlib.import_module(self.package).__path__
        return sorted(m.name for m in pkgutil.iter_modules(path) if re.match(r"ch\d\d_", m.name))

    def get(self, name: str) -> T:
        """The entry ``name``; a ``KeyError`` naming the argument lists the known names."""
        if not isinstance(name, str):
            raise TypeError(f"name must be a str, got {type(name).__name__}")
        entries = self.entries()
        if name not in entries:
            raise KeyError(f"name: no {self.kind} named {name!r}; known: {', '.join(entries)}")
        return entries[name]
