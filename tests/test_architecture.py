"""The package's layout, checked: one-way imports, one rollout path, one seeding rule.

Data flows one way (environments and experts -> demonstrations -> learners -> policies ->
rollouts -> experiments -> simulations and notebooks); these tests read the source and fail
when a change writes an arrow back, a second rollout loop or a seed made by an offset.
"""

import ast
import re
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "ilcourse"


def modules() -> dict[str, Path]:
    """Every module of the package by dotted name (a package by its ``__init__``)."""
    out = {}
    for path in PACKAGE.rglob("*.py"):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        out[name] = path
    return out


def imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The package's modules that ``name`` imports anywhere (lazy imports included)."""
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            targets = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                root = ".".join(base + ([node.module] if node.module else []))
            else:
                root = node.module or ""
            targets = [f"{root}.{alias.name}" for alias in node.names] + [root]
        else:
            continue
        for target in targets:
            while target and target not in known:
                target = target.rpartition(".")[0]
            if target and target != name and not name.startswith(target + "."):
                found.add(target)
    return found


def graph() -> dict[str, set[str]]:
    mods = modules()
    return {name: imports(name, path, set(mods)) for name, path in mods.items()}


def test_the_import_graph_has_no_loops():
    edges = graph()
    # A package's __init__ may import its own modules; a module importing its package back is
    # an arrow up only when the package's __init__ imports something that imports the module.
    loops = []
    for start in edges:
        stack, seen = [(start, [start])], set()
        while stack:
            node, path = stack.pop()
            for nxt in edges.get(node, ()):
                if nxt == start and not _parent_child(path + [nxt]):
                    loops.append(" -> ".join(path + [nxt]))
                elif nxt not in seen:
                    seen.add(nxt)
                    stack.append((nxt, path + [nxt]))
    assert not loops, "import loops:\n" + "\n".join(sorted(set(loops))[:10])


def _parent_child(cycle: list[str]) -> bool:
    """A loop that only passes through package ``__init__`` files re-exporting their modules."""
    return all(
        b.startswith(a + ".") or a.startswith(b + ".")
        for a, b in zip(cycle, cycle[1:], strict=False)
    )


# The layers, bottom to top; a module may import its own layer and the layers below it.
LAYERS = (
    (
        "ilcourse._validation",
        "ilcourse.progress",
        "ilcourse.seeding",
        "ilcourse.policies",
        "ilcourse.data",
        "ilcourse.tabular",
        "ilcourse.nets",
        "ilcourse.envs",
        "ilcourse.experts",
        "ilcourse.registry",
    ),
    ("ilcourse.rl",),
    ("ilcourse.learners",),
    ("ilcourse.tasks",),
    ("ilcourse.experiments",),
    ("ilcourse.plotting", "ilcourse.display"),
    ("ilcourse.sims", "ilcourse.exercises", "ilcourse.quiz"),
    ("ilcourse.grading", "ilcourse.cli", "ilcourse.__main__"),
)


def layer(name: str) -> int | None:
    for rank, prefixes in enumerate(LAYERS):
        if any(name == p or name.startswith(p + ".") for p in prefixes):
            return rank
    return None


def test_imports_run_one_way_from_the_core_up():
    upward = []
    for name, targets in graph().items():
        for target in targets:
            if None not in (layer(name), layer(target)) and layer(target) > layer(name):
                upward.append(f"{name} imports {target}")
    assert not upward, "\n".join(sorted(upward))


def test_simulations_exercises_and_quizzes_know_nothing_of_each_other():
    tops = ("ilcourse.sims", "ilcourse.exercises", "ilcourse.quiz")
    crossing = [
        f"{name} imports {target}"
        for name, targets in graph().items()
        for target in targets
        for a in tops
        for b in tops
        if a != b
        and (name == a or name.startswith(a + "."))
        and (target == b or target.startswith(b + "."))
    ]
    assert not crossing, "\n".join(crossing)


def test_nothing_outside_the_experiments_imports_a_chapters_experiment_module():
    chapter = re.compile(r"ilcourse\.experiments\.ch\d\d_")
    offenders = [
        f"{name} imports {target}"
        for name, targets in graph().items()
        for target in targets
        if chapter.match(target) and name != "ilcourse.experiments"
    ]
    assert not offenders, "\n".join(offenders)


ROLLOUT_HOMES = {
    "data/rollout.py",  # the one rollout path
    "rl/ppo.py",  # PPO's vector-environment collector (a fast path, tested against gymnasium's)
    "tasks/road.py",  # the road's vectorised simulator (a fast path, tested step for step)
}


@pytest.mark.parametrize(
    "path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE))
)
def test_environments_are_stepped_only_by_the_rollout_path(path):
    rel = str(path.relative_to(PACKAGE))
    if rel in ROLLOUT_HOMES or rel.startswith("envs/"):
        return
    stepping = re.findall(r"\benvs?\.step\(", path.read_text())
    assert not stepping, f"{rel} steps an environment itself: use ilcourse.data.rollout"


OFFSETS = re.compile(r"seed\s*[+*]\s*\d|\d\s*[+*]\s*seed\b|integers\(2\s*\*\*\s*3[12]\)")


@pytest.mark.parametrize(
    "path", sorted(PACKAGE.rglob("*.py")), ids=lambda p: str(p.relative_to(PACKAGE))
)
def test_no_seed_is_made_by_an_offset(path):
    code = "\n".join(line.split("#")[0] for line in path.read_text().splitlines())
    assert not OFFSETS.findall(code), f"{path.name}: derive seeds with ilcourse.seeding.spawn"
