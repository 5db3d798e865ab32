"""Update latency of the live simulations: time from moving a control to the new picture.

For every frame of every simulation, the time of ``LiveApp.set`` is measured twice: cold
(the result computed and drawn for the first time) and warm (after ``show()``, which
renders every frame for the static book, so the live app only looks the frame up).
Target: median warm latency <= 50 ms. Run with ``.venv/bin/python benchmarks/sim_latency.py``.
"""

from __future__ import annotations

import time

import numpy as np

from ilcourse.sims.bc_coverage import BC_COVERAGE
from ilcourse.sims.dagger_showcase import DAGGER_SHOWCASE
from ilcourse.sims.denoising import DENOISING
from ilcourse.sims.maxent_heatmap import MAXENT_HEATMAP
from ilcourse.sims.method_landscape import METHOD_LANDSCAPE
from ilcourse.sims.query_curves import QUERY_CURVES
from ilcourse.sims.smile_mixing import SMILE_MIXING

# The denoising simulation's first frame trains chapter 8's run.
SIMULATIONS = (BC_COVERAGE, DAGGER_SHOWCASE, SMILE_MIXING, MAXENT_HEATMAP, QUERY_CURVES, METHOD_LANDSCAPE, DENOISING)
TARGET_MS = 50.0


def latencies(sim) -> list[float]:
    app = sim.live_app()
    out = []
    for params in sim.combinations():
        start = time.perf_counter()
        app.set(**params)
        out.append(1000 * (time.perf_counter() - start))
    return out


def main() -> None:
    print(f"{'simulation':<18}{'frames':>8}{'cold median ms':>16}{'cold max ms':>13}{'warm median ms':>16}  verdict (warm <= {TARGET_MS:.0f} ms)")
    for sim in SIMULATIONS:
        sim.clear_cache()
        cold = latencies(sim)
        sim.static_html()  # what show() does: every frame rendered once
        warm = latencies(sim)
        ok = np.median(warm) <= TARGET_MS
        print(f"{sim.name:<18}{len(cold):>8}{np.median(cold):>16.1f}{max(cold):>13.1f}{np.median(warm):>16.2f}  {'ok' if ok else 'OVER'}")


if __name__ == "__main__":
    main()
