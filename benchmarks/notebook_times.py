"""Execution time of every chapter notebook, and of the whole book.

Targets for the finished book on 2 cores: under 10 minutes in all, no chapter over 2.
Run with ``make bench`` (or ``.venv/bin/python benchmarks/notebook_times.py [NOTEBOOK...]``).
Notebooks are executed in memory; the files are not changed.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parent.parent
CHAPTER_LIMIT_S = 120.0
BOOK_LIMIT_S = 600.0


def time_notebook(path: Path) -> float:
    """Seconds to execute ``path`` top to bottom in a fresh kernel (kernel start-up included)."""
    nb = nbformat.read(path, as_version=4)
    start = time.perf_counter()
    NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}}).execute()
    return time.perf_counter() - start


def main(argv: list[str]) -> int:
    paths = [Path(p) for p in argv] or sorted((ROOT / "chapters").glob("*.ipynb"))
    rows = [(p.name, time_notebook(p)) for p in paths]
    width = max(len(name) for name, _ in rows)
    print(f"{'notebook':<{width}}  {'seconds':>8}  {'limit':>6}  verdict")
    for name, seconds in rows:
        print(f"{name:<{width}}  {seconds:8.1f}  {CHAPTER_LIMIT_S:6.0f}  {'ok' if seconds <= CHAPTER_LIMIT_S else 'OVER'}")
    total = sum(seconds for _, seconds in rows)
    print(f"{'total':<{width}}  {total:8.1f}  {BOOK_LIMIT_S:6.0f}  {'ok' if total <= BOOK_LIMIT_S else 'OVER'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
