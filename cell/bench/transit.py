"""Benchmark of the best-of-N transit, `[motion].transits`: the chosen plan's transit duration over
plan seeds, and the plan's wall time, for each N.

    python -m cell.bench.transit [--scenarios stool,chair] [--transits 1,4] [--seeds 8]

Each scenario is planned with its own robot for seeds 0 … seeds−1 and each N (attempts = 2N, at
least the default, so that N transits are planned when some fail the check); the
transit's duration (s, `Motion.segment_duration`) is summarised as mean (min–max),
the plan's wall time as the median of the seeds after the first (warm).
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time

import numpy as np

from cell.planner.plan import plan
from cell.planner.scenario import load_scenario
from cell.settings import MotionSettings

DEFAULT = MotionSettings()


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenarios", default="stool,chair", help="comma-separated scenarios (stool,chair)")
    parser.add_argument("--transits", default="1,4", help="comma-separated [motion].transits values (1,4)")
    parser.add_argument("--seeds", type=int, default=8, help="plan seeds 0 … seeds-1 (8)")
    args = parser.parse_args(argv)
    print(f"command: python -m cell.bench.transit {' '.join(argv if argv is not None else sys.argv[1:])}")
    print("| scenario | robot | transits | transit duration, s: mean (min–max) | plan, ms (median) |\n"
          "|---|---|---|---|---|")
    for name in args.scenarios.split(","):
        scenario = load_scenario(name)
        for n in (int(v) for v in args.transits.split(",")):
            settings = scenario.settings.replace("motion", transits=n, attempts=max(2 * n, DEFAULT.attempts))
            case = dataclasses.replace(scenario, settings=settings)
            durations, walls = [], []
            for seed in range(args.seeds):
                start = time.perf_counter()
                motion = plan(case, seed=seed).motion
                walls.append(time.perf_counter() - start)
                durations.append(motion.segment_duration("transit"))
            d = np.array(durations)
            print(f"| {name} | {scenario.robot} | {n} | {d.mean():.2f} ({d.min():.2f}–{d.max():.2f}) | "
                  f"{1000 * np.median(walls[1:] or walls):.0f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
