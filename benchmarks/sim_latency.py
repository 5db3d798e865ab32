"""Update latency of the live simulations: time from moving a control to the new picture.

For every frame of every simulation, the time of ``LiveApp.set`` is measured twice: cold
(the result computed and drawn for the first time) and warm (after ``show()``, which
renders every frame for the static book, so the live app only looks the frame up).
The benchmark fails if a simulation's median warm latency is over 50 ms (a slider that lags).
The table is written to ``benchmarks/results/sim_latency.md`` for the book's appendix.
Run with ``.venv/bin/python benchmarks/sim_latency.py``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from ilcourse.sims.bc_coverage import BC_COVERAGE
from ilcourse.sims.dagger_showcase import DAGGER_SHOWCASE
from ilcourse.sims.denoising import DENOISING
from ilcourse.sims.maxent_heatmap import MAXENT_HEATMAP
from ilcourse.sims.method_landscape import METHOD_LANDSCAPE
from ilcourse.sims.query_curves import QUERY_CURVES
from ilcourse.sims.smile_mixing import SMILE_MIXING

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _report import cases, report  # noqa: E402

# The denoising simulation's first frame trains chapter 8's run.
SIMULATIONS = (
    BC_COVERAGE,
    DAGGER_SHOWCASE,
    SMILE_MIXING,
    MAXENT_HEATMAP,
    QUERY_CURVES,
    METHOD_LANDSCAPE,
    DENOISING,
)
TARGET_MS = 50.0


def latencies(sim) -> list[float]:
    app = sim.live_app()
    out = []
    for params in sim.combinations():
        start = time.perf_counter()
        app.set(**params)
        out.append(1000 * (time.perf_counter() - start))
    return out


def main() -> int:
    rows = []
    for sim in cases("sim_latency", SIMULATIONS):
        sim.clear_cache()
        cold = latencies(sim)
        sim.static_html()  # what show() does: every frame rendered once
        warm = latencies(sim)
        rows.append(
            {
                "name": sim.name,
                "frames": len(cold),
                "cold median": float(np.median(cold)),
                "cold max": max(cold),
                "warm median": float(np.median(warm)),
            }
        )
    ms = lambda v: f"{v:.1f}"  # noqa: E731
    report(
        "sim_latency",
        "Time from moving a simulation's control to its new picture (ms)",
        {
            "name": ("simulation", str),
            "frames": ("frames", str),
            "cold median": ("first time, median ms", ms),
            "cold max": ("first time, longest ms", ms),
            "warm median": ("again, median ms", lambda v: f"{v:.2f}"),
        },
        rows,
        notes=[
            "First time: the frame is computed and drawn; again: after the book's static "
            "frames are rendered, the live app looks the frame up."
        ],
        packages=("numpy", "matplotlib", "torch"),
    )
    slow = [row["name"] for row in rows if row["warm median"] > TARGET_MS]
    if slow:
        print(f"median warm latency over {TARGET_MS:.0f} ms: {', '.join(slow)}")
    return 1 if slow else 0


if __name__ == "__main__":
    raise SystemExit(main())
