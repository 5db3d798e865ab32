"""One table per benchmark: printed to the terminal and written to ``benchmarks/results/NAME.md``.

The book's appendix, "How fast it runs", includes the Markdown files, so every number it shows
was measured by ``make bench`` and carries its setting: the date, the processor and its
cores, the load on the machine when the benchmark started, and the library versions. While a
benchmark measures, :func:`cases` shows its progress on stderr (when it is a terminal), one
tick per measured case.
"""

from __future__ import annotations

import datetime
import os
import platform
from collections.abc import Callable, Iterable, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any, TypeVar

from ilcourse.progress import on_a_terminal, track

RESULTS = Path(__file__).resolve().parent / "results"
Column = tuple[str, Callable[[Any], str]]  # title, formatter
T = TypeVar("T")


def cases(name: str, items: Iterable[T], total: int | None = None) -> Iterable[T]:
    """``items`` (the cases benchmark ``name`` measures, in order), behind a progress bar that
    ticks once per case when stderr is a terminal; the table on stdout is unchanged."""
    return track(items, desc=name, total=total, unit="case", progress=on_a_terminal())


def _processor() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _version(package: str) -> str | None:
    try:
        return metadata.version(package)
    except metadata.PackageNotFoundError:
        return None


def setting(packages: Sequence[str] = ("numpy", "scipy", "torch")) -> str:
    """One sentence saying where and when a table was measured."""
    versions = ", ".join(f"{p} {v}" for p in packages if (v := _version(p)))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    return (
        f"Measured on {datetime.date.today().isoformat()} with {os.cpu_count()} cores "
        f"of an {_processor()} "
        f"(load average {load:.1f} at the start), Python {platform.python_version()}, {versions}."
    )


def report(
    name: str,
    title: str,
    columns: dict[str, Column],
    rows: Sequence[dict[str, Any]],
    notes: Sequence[str] = (),
    packages: Sequence[str] = ("numpy", "scipy", "torch"),
) -> None:
    """Print ``rows`` as an aligned table and write them, with ``title``, ``notes`` and the
    setting, as Markdown.

    Parameters
    ----------
    name : str
        File name (without ``.md``) under ``benchmarks/results/``.
    columns : dict
        Row key -> (column title, formatter). A missing or ``None`` value shows a dash.
    notes : list of str
        Sentences printed under the table (what was compared, what agreed).
    """
    titles = [title_ for title_, _ in columns.values()]
    cells = [
        [("—" if row.get(k) is None else fmt(row[k])) for k, (_, fmt) in columns.items()]
        for row in rows
    ]
    widths = [max(len(t), *(len(c[i]) for c in cells)) for i, t in enumerate(titles)]
    print(title)
    print("  ".join(t.rjust(w) for t, w in zip(titles, widths, strict=True)))
    for c in cells:
        print("  ".join(v.rjust(w) for v, w in zip(c, widths, strict=True)))
    for note in notes:
        print(note)
    where = setting(packages)
    print(where)
    lines = ["| " + " | ".join(titles) + " |", "|" + "---:|" * len(titles)]
    lines += ["| " + " | ".join(c) + " |" for c in cells]
    RESULTS.mkdir(exist_ok=True)
    body = "\n".join(lines) + "\n\n" + " ".join([*notes, where]) + "\n"
    (RESULTS / f"{name}.md").write_text(
        f"% written by benchmarks/{name}.py (make bench); do not edit\n\n{body}"
    )
