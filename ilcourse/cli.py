"""Command line of the course.

``python -m ilcourse reproduce --list``
    list the named experiments with a one-line description;
``python -m ilcourse reproduce NAME [--seed N] [--jobs J] [--json FILE] [--store]``
    run one (with J parallel jobs where it has several runs), print its results as tables,
    and optionally write them to FILE as JSON or store them in the package (the stored
    results a notebook reads for a sweep too long to re-run there);
``python -m ilcourse grade NOTEBOOK... [--seed N] [--timeout S] [--jobs J] [--csv FILE]``
    execute learners' copies of a chapter, each in its own sandbox, grade their exercises on
    cases drawn from the grading seed (random and printed unless given) and their recorded
    quiz answers, print a score table and optionally write a CSV gradebook (see
    :mod:`ilcourse.grading`); the exit code is 1 when a notebook could not be graded fully.

Both show a progress bar on stderr when it is a terminal (:mod:`ilcourse.progress`: one tick
per run of a sweep, per graded notebook); ``--progress`` shows it anyway and ``--no-progress``
never. What they print on stdout and the files they write are the same either way.

The arguments are checked before any work starts; an error is one line on stderr and a
non-zero exit code (2, as for argparse's own usage errors).
"""

from __future__ import annotations

import argparse
import json
import os
import secrets
import sys
from pathlib import Path
from typing import Any

from . import experiments
from ._validation import check_int, check_real
from .progress import on_a_terminal


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m ilcourse", description="The imitation-learning course's command line."
    )
    commands = parser.add_subparsers(dest="command", required=True)
    rep = commands.add_parser(
        "reproduce", help="run a named experiment (the source of every published number)"
    )
    rep.add_argument("name", nargs="?", help="experiment name (see --list)")
    rep.add_argument("--list", action="store_true", help="list the experiments")
    rep.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    rep.add_argument(
        "--jobs",
        type=int,
        help="parallel jobs, for experiments made of many runs "
        "(joblib; default: the experiment's own)",
    )
    rep.add_argument("--json", metavar="FILE", help="also write the results to FILE as JSON")
    rep.add_argument(
        "--store",
        action="store_true",
        help="also store the results in ilcourse/experiments/results/NAME.json",
    )
    _add_progress(rep)
    grade = commands.add_parser(
        "grade", help="execute learners' notebooks and print their exercise and quiz scores"
    )
    grade.add_argument("notebooks", nargs="+", metavar="NOTEBOOK")
    grade.add_argument(
        "--seed", type=int, help="grading seed of the exercises' cases (default: random, printed)"
    )
    grade.add_argument(
        "--timeout", type=int, default=300, help="time limit per cell in seconds (default 300)"
    )
    grade.add_argument(
        "--case-timeout",
        type=float,
        default=10.0,
        metavar="S",
        help="time limit of one call of a learner's function in seconds (default 10)",
    )
    grade.add_argument("--jobs", type=int, default=1, help="submissions graded at once (default 1)")
    grade.add_argument("--csv", metavar="FILE", help="also write the gradebook to FILE as CSV")
    grade.add_argument(
        "--isolation",
        choices=("auto", "bubblewrap", "rlimits"),
        default="auto",
        help="auto (default): bubblewrap when it works here, else resource limits only",
    )
    grade.add_argument(
        "--memory", type=int, default=6144, metavar="MiB", help="address-space limit per kernel"
    )
    grade.add_argument(
        "--cpu", type=int, default=3600, metavar="S", help="CPU-time limit per kernel in seconds"
    )
    _add_progress(grade)
    args = parser.parse_args(argv)
    if args.command == "grade":
        return _grade(args)
    return _reproduce(args, parser)


def _add_progress(command: argparse.ArgumentParser) -> None:
    command.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        help="show a progress bar on stderr, one tick per run or notebook "
        "(default: when stderr is a terminal)",
    )


def _progress(args: argparse.Namespace) -> bool:
    """Whether the command shows progress: as asked, else when stderr is a terminal."""
    return on_a_terminal() if args.progress is None else args.progress


def _grade(args: argparse.Namespace) -> int:
    from .grading import Limits, Sandbox, format_grades, grade_class, write_csv

    try:
        check_int(args.timeout, "--timeout")
        check_int(args.jobs, "--jobs", minimum=1)
        check_real(args.case_timeout, "--case-timeout", low=0.0, low_open=True)
        if args.seed is not None:
            check_int(args.seed, "--seed", minimum=0)
        if args.csv:
            _check_writable(Path(args.csv), "--csv")
        limits = Limits(memory_mb=args.memory, cpu_seconds=args.cpu)
        sandbox = Sandbox(args.isolation, limits)
    except (ValueError, RuntimeError) as err:
        return _error(str(err).replace("memory_mb", "--memory").replace("cpu_seconds", "--cpu"))
    seed = args.seed if args.seed is not None else secrets.randbelow(2**31)
    print(f"# grading seed {seed}; isolation: {sandbox.describe()}")
    grades = grade_class(
        args.notebooks,
        seed,
        args.timeout,
        sandbox,
        args.jobs,
        case_timeout=args.case_timeout,
        progress=_progress(args),
    )
    print(format_grades(grades))
    if args.csv:
        write_csv(grades, args.csv)
        print(f"wrote {args.csv}")
    failed = sum(bool(g.problem) for g in grades)
    if failed:
        print(f"error: {failed} of {len(grades)} notebook(s) not graded fully", file=sys.stderr)
    return 1 if failed else 0


def _reproduce(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    registry = experiments.registry()
    if args.list:
        width = max(map(len, registry))
        for exp in registry.values():
            print(f"{exp.name:<{width}}  ch. {exp.chapter}  {exp.description}")
        return 0
    if args.name is None:
        parser.error("reproduce needs an experiment NAME or --list")
    if args.name not in registry:
        return _error(
            f"no experiment named {args.name!r}; run 'python -m ilcourse reproduce --list'"
        )
    options = {} if args.jobs is None else {"jobs": args.jobs}
    if options and "jobs" not in registry[args.name].options:
        return _error(f"experiment {args.name!r} is a single run and takes no --jobs")
    if _progress(args) and "progress" in registry[args.name].options:
        options["progress"] = True
    try:  # everything is checked before the experiment runs, so that no result is lost
        check_int(args.seed, "--seed", minimum=0)
        if args.jobs == 0:  # joblib's n_jobs: -1 is every core, 0 means nothing
            raise ValueError("--jobs must not be 0 (joblib: 1 or more jobs, or -1 for all cores)")
        if args.json:
            _check_writable(Path(args.json), "--json")
        if args.store:
            _check_writable(experiments.RESULTS / f"{args.name}.json", "--store", True)
    except ValueError as err:
        return _error(err)
    results = experiments.run(args.name, seed=args.seed, **options)
    print(f"# {args.name} (seed {args.seed}): {registry[args.name].description}\n")
    print(format_results(results))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)
        print(f"\nwrote {args.json}")
    if args.store:
        print(f"\nstored {experiments.store(args.name, results)}")
    return 0


def _check_writable(path: Path, option: str, makes_folder: bool = False) -> None:
    """Raise ``ValueError`` naming ``option`` unless ``path`` can be written: its folder exists
    (or, with ``makes_folder``, the folder's parent does) and is writable, and ``path`` is not
    a folder or a read-only file."""
    folder = path.parent if path.parent.exists() or not makes_folder else path.parent.parent
    if path.is_dir():
        raise ValueError(f"{option}: {path} is a folder, not a file")
    if not folder.is_dir():
        raise ValueError(f"{option}: the folder {folder} does not exist")
    target = path if path.exists() else folder
    if not os.access(target, os.W_OK):
        raise ValueError(f"{option}: {target} is not writable")


def _error(message: object) -> int:
    """Print ``message`` as the command line's one-line error and return its exit code."""
    print(f"error: {message}", file=sys.stderr)
    return 2


def format_results(results: dict[str, Any]) -> str:
    """Render scalars as ``key: value`` lines and lists of flat dicts as aligned tables; long
    arrays are summarised."""
    lines: list[str] = []
    for key, value in results.items():
        if isinstance(value, list) and value and all(isinstance(v, dict) for v in value):
            lines += ["", f"{key}:", _table(value)]
        elif isinstance(value, list | dict):
            lines.append(f"{key}: ({_describe(value)}; see --json)")
        elif isinstance(value, str) and "\n" in value:
            lines += [f"{key}:", *("    " + line for line in value.splitlines())]
        else:
            lines.append(f"{key}: {_fmt(value)}")
    return "\n".join(lines).strip("\n")


def _table(rows: list[dict[str, Any]]) -> str:
    headers = list(rows[0])
    cells = [[_fmt(row.get(h)) for h in headers] for row in rows]
    widths = [max(len(h), *(len(c[i]) for c in cells)) for i, h in enumerate(headers)]
    out = ["  ".join(h.ljust(w) for h, w in zip(headers, widths, strict=True))]
    out.append("  ".join("-" * w for w in widths))
    numeric = [all(isinstance(row.get(h), int | float) for row in rows) for h in headers]
    out += [
        "  ".join(
            c.rjust(w) if num else c.ljust(w)
            for c, w, num in zip(cell, widths, numeric, strict=True)
        )
        for cell in cells
    ]
    return "\n".join(out)


def _fmt(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, list | dict):
        return _describe(value)
    return str(value)


def _describe(value: list | dict) -> str:
    return f"{len(value)} entries" if isinstance(value, dict) else f"list of {len(value)}"
