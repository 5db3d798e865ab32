"""Execution time of every chapter notebook, and of the whole book.

The benchmark fails if the whole book takes over 10 minutes or a chapter over 2 (what a
learner waits after "Run All"). The table is written to ``benchmarks/results/notebook_times.md``
for the book's appendix. Run with ``make bench`` (or
``.venv/bin/python benchmarks/notebook_times.py [NOTEBOOK...]``).
Notebooks are executed in memory; the files are not changed.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import cases, report  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
CHAPTER_LIMIT_S = 120.0
BOOK_LIMIT_S = 600.0


def time_notebook(path: Path) -> float:
    """Seconds to execute ``path`` top to bottom in a fresh kernel (kernel start-up included)."""
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}
    ).execute()
    return time.perf_counter() - start


def main(argv: list[str]) -> int:
    paths = [Path(p) for p in argv] or sorted((ROOT / "chapters").glob("*.ipynb"))
    rows = [
        {"notebook": p.stem, "seconds": time_notebook(p)} for p in cases("notebook_times", paths)
    ]
    total = sum(row["seconds"] for row in rows)
    rows.append({"notebook": "whole book", "seconds": total})
    report(
        "notebook_times",
        "Execution time of each chapter (fresh kernel, top to bottom)",
        {"notebook": ("notebook", str), "seconds": ("seconds", lambda v: f"{v:.1f}")},
        rows,
    )
    slow = [row["notebook"] for row in rows[:-1] if row["seconds"] > CHAPTER_LIMIT_S]
    if slow or total > BOOK_LIMIT_S:
        print(
            f"over the limits ({CHAPTER_LIMIT_S:.0f} s a chapter, {BOOK_LIMIT_S:.0f} s in all): "
            f"{', '.join(slow) or 'the whole book'}"
        )
        return 1
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
