"""One soft backward pass plus one forward occupancy pass: ilcourse against `imitation`.

H = 100 steps, 4 actions, 30 % slip.

For each grid size both libraries solve the same MDP with the same state reward in the same
run; their soft values and state visitations must agree to 1e-8. `imitation` pins an older
gymnasium, so it runs in its own environment, ``benchmarks/.imitation-env``, which this
script creates on first use (``pip install torch==2.13.0 imitation``). It needs a dense
(S, A, S) tensor: 3.2 GB at 100 x 100, so it is skipped there. The benchmark fails unless the
package is at least 10x faster than `imitation` at 32 x 32 and 30x at 48 x 48, and does
100 x 100 in under 2 s. The naive baseline is the per-state Python loop of a first
implementation (one dense row product per state and action and step), timed on the two
smallest grids. The table is written to ``benchmarks/results/irl_passes.md`` for the book's
appendix. Run with ``.venv/bin/python benchmarks/irl_passes.py``.
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from ilcourse import GridWorld, soft_value_iteration, state_distributions

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import cases, report  # noqa: E402

H = 100
SIZES = (16, 32, 48, 64, 100)
DENSE_LIMIT = 64  # largest side for which imitation's dense tensor is built
TARGETS = {32: 10.0, 48: 30.0}
ENV = Path(__file__).resolve().parent / ".imitation-env"


def imitation_python() -> Path | None:
    python = ENV / "bin" / "python"
    if not python.exists():
        print("creating the imitation environment (once)...", flush=True)
        try:
            subprocess.run([sys.executable, "-m", "venv", str(ENV)], check=True)
            subprocess.run(
                [str(python), "-m", "pip", "install", "--quiet", "torch==2.13.0"], check=True
            )
            subprocess.run(
                [str(python), "-m", "pip", "install", "--quiet", "imitation"], check=True
            )
        except subprocess.CalledProcessError as err:
            print(f"could not build the imitation environment ({err}); timing ilcourse alone")
            return None
    return python


def ilcourse_pass(world: GridWorld, R: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    start = time.perf_counter()
    soft = soft_value_iteration(R, world.mdp, gamma=1.0, horizon=H)
    D = state_distributions(world.mdp, soft.policy, horizon=H)
    return time.perf_counter() - start, soft.V, D


NAIVE_LIMIT = 32  # largest side for which the per-state loops are timed


def naive_pass(
    T: np.ndarray, R: np.ndarray, p0: np.ndarray
) -> tuple[float, np.ndarray, np.ndarray]:
    """The same two passes written state by state, as a first implementation writes them."""
    start = time.perf_counter()
    S, A, _ = T.shape
    V, D = np.zeros((H + 1, S)), np.zeros((H + 1, S))
    pi = np.zeros((H, S, A))
    for t in range(H - 1, -1, -1):
        for s in range(S):
            q = np.array([R[s] + T[s, a] @ V[t + 1] for a in range(A)])
            V[t, s] = np.log(np.sum(np.exp(q - q.max()))) + q.max()
            pi[t, s] = np.exp(q - V[t, s])
    D[0] = p0
    for t in range(H):
        for s in range(S):
            D[t + 1] += D[t, s] * (pi[t, s] @ T[s])
    return time.perf_counter() - start, V, D


def main() -> int:
    python = imitation_python()
    rows, ok = [], True
    for n in cases("irl_passes", SIZES):
        world = GridWorld(np.zeros((n, n)), slip=0.3)
        R = np.random.default_rng(n).normal(size=n * n)
        ours, V, D = min((ilcourse_pass(world, R) for _ in range(3)), key=lambda r: r[0])
        theirs, naive, diff = None, None, 0.0
        if n <= NAIVE_LIMIT:
            naive, V_naive, D_naive = naive_pass(world.mdp.dense_T(), R, world.mdp.p0)
            diff = max(float(np.abs(V_naive - V).max()), float(np.abs(D_naive - D).max()))
        if python is not None and n <= DENSE_LIMIT:
            with tempfile.TemporaryDirectory() as tmp:
                src, out = Path(tmp) / "mdp.npz", Path(tmp) / "out.npz"
                np.savez(src, T=world.mdp.dense_T(), R=R, p0=world.mdp.p0, H=H)
                subprocess.run(
                    [
                        str(python),
                        str(Path(__file__).with_name("_imitation_worker.py")),
                        str(src),
                        str(out),
                    ],
                    check=True,
                )
                res = np.load(out)
                theirs = float(res["seconds"])
                diff = max(
                    diff, float(np.abs(res["V"] - V[:-1]).max()), float(np.abs(res["D"] - D).max())
                )
        ok &= diff < 1e-8
        if n in TARGETS:
            ok &= theirs is not None and theirs / ours >= TARGETS[n]
        elif n == 100:
            ok &= ours < 2
        rows.append(
            {
                "grid": f"{n} x {n}",
                "states": n * n,
                "ours": ours,
                "theirs": theirs,
                "speed-up": theirs / ours if theirs else None,
                "naive": naive,
                "vs naive": naive / ours if naive else None,
                "diff": diff,
            }
        )
    seconds = ("seconds", lambda v: f"{v:.4f}")
    report(
        "irl_passes",
        f"One soft backward and one forward occupancy pass, H = {H}, 4 actions, 30 % slip",
        {
            "grid": ("grid", str),
            "states": ("states", lambda v: f"{v:,}"),
            "ours": ("ilcourse s", seconds[1]),
            "theirs": ("imitation s", seconds[1]),
            "speed-up": ("imitation / ilcourse", lambda v: f"{v:.1f}x"),
            "naive": ("per-state loops s", lambda v: f"{v:.3f}"),
            "vs naive": ("loops / ilcourse", lambda v: f"{v:.0f}x"),
            "diff": ("largest difference", lambda v: f"{v:.1e}"),
        },
        rows,
        notes=[
            "ilcourse: best of 3 runs, sparse transitions; imitation: its MCE IRL passes on "
            f"the dense (S, A, S) tensor (not built beyond {DENSE_LIMIT} x {DENSE_LIMIT}); "
            f"per-state loops up to {NAIVE_LIMIT} x {NAIVE_LIMIT}. "
            "The largest difference is over soft values and state visitations."
        ],
    )
    print(
        "the thresholds are met and the results agree"
        if ok
        else "a threshold was missed or the results disagree"
    )
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
