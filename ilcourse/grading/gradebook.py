"""A class's grades as the terminal table and as a CSV gradebook."""

from __future__ import annotations

import csv
from pathlib import Path, PurePath

from .grader import Grade


def submission_ids(paths: list[str]) -> list[str]:
    """A short identifier for each submission, from its path: the folder name when every
    submission has the same file name in a folder of its own (``alice/01_x.ipynb``), else the
    path below the common folder without ``.ipynb``."""
    parts = [PurePath(p) for p in paths]
    names = {p.name for p in parts}
    parents = [p.parent.name for p in parts]
    if len(names) == 1 and all(parents) and len(set(parents)) == len(parts):
        return parents
    common = _common_parent(parts)
    return [
        str(p.relative_to(common).with_suffix("")) if common else str(p.with_suffix(""))
        for p in parts
    ]


def _common_parent(parts: list[PurePath]) -> PurePath | None:
    prefix = list(parts[0].parent.parts)
    for p in parts[1:]:
        n = 0
        while n < min(len(prefix), len(p.parent.parts)) and prefix[n] == p.parent.parts[n]:
            n += 1
        prefix = prefix[:n]
    return PurePath(*prefix) if prefix else None


def _exercise_names(grades: list[Grade]) -> list[str]:
    return sorted({name for g in grades for name in g.exercises})


def format_grades(grades: list[Grade]) -> str:
    """The table (one row per submission: each exercise's points or status, the quiz, the
    total), then one line per problem or flag."""
    ids = submission_ids([g.notebook for g in grades])
    exercises = _exercise_names(grades)
    headers = ["submission", *exercises, "quiz", "total"]
    rows = [
        [sid, *(_cell(g, e) for e in exercises), g.quiz, f"{g.points}/{g.possible}"]
        for sid, g in zip(ids, grades, strict=True)
    ]
    widths = [max(len(h), *(len(r[i]) for r in rows)) for i, h in enumerate(headers)]
    lines = [
        "  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True)),
        "  ".join("-" * w for w in widths),
    ]
    lines += ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)) for r in rows]
    for sid, g in zip(ids, grades, strict=True):
        lines += [f"{sid}: {note}" for note in [*g.flags, *g.problems]]
    return "\n".join(lines)


def _cell(grade: Grade, exercise: str) -> str:
    report = grade.exercises.get(exercise)
    if report is None:
        return "-"
    if report.status in ("not attempted", "not run"):
        return report.status
    if report.flags:  # no credit until the instructor has looked: show what it would be
        return f"flagged ({report.points}/{report.max_points})"
    return f"{report.points}/{report.max_points}"


CSV_FIXED = ["submission", "notebook", "chapter"]
CSV_TAIL = ["quiz", "total", "possible", "flags", "problem"]


def write_csv(grades: list[Grade], path: str | Path) -> None:
    """Write the gradebook: one row per submission with its identifier, path and chapter,
    the points credited for each exercise (0 when not attempted, not run or flagged; empty
    when the exercise is another chapter's), the quiz answers correct, the total, the points
    possible, the flags and the problem (UTF-8, comma-separated, a header row)."""
    ids = submission_ids([g.notebook for g in grades])
    exercises = _exercise_names(grades)
    with open(path, "w", newline="", encoding="utf-8") as f:
        writer = csv.writer(f)
        writer.writerow([*CSV_FIXED, *exercises, *CSV_TAIL])
        for sid, g in zip(ids, grades, strict=True):
            points = [g.exercises[e].credit if e in g.exercises else "" for e in exercises]
            writer.writerow(
                [
                    sid,
                    g.notebook,
                    "" if g.chapter is None else g.chapter,
                    *points,
                    g.quiz_correct if g.quiz_correct is not None else 0,
                    g.points,
                    g.possible,
                    "; ".join(g.flags),
                    g.problem,
                ]
            )
