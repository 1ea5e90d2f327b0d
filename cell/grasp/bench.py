"""Benchmark of the contact planner: per-stage times of `plan_contacts` and the metrics' throughput.

    python -m cell.grasp.bench [--object table] [--repeat 7] [--n-metric 200000]

Prints medians (and min–max) over `--repeat` warm runs at the default budget (100 × 100 = 10 000
evaluations, seed 0), after one cold run that builds the mesh and the candidate cache.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np

from cell.grasp.metrics import area, com_distance, inertial_load
from cell.grasp.plan import plan_contacts
from cell.object import load_object

#: Hands at one end of each built-in, m, object frame (the scenes of the tests and the demo).
EXAMPLE_HANDS = {
    "table": [[-0.6, 0.3, 0.75], [-0.6, -0.3, 0.75]],
    "chair": [[-0.2, -0.21, 0.45], [0.2, -0.21, 0.45]],
    "crate": [[-0.3, 0.1, 0.32], [-0.3, -0.1, 0.32]],
    "plank": [[-1.2, 0.05, 0.045], [-1.2, -0.05, 0.045]],
    "stool": [[-0.18, 0.0, 0.63], [-0.1, -0.15, 0.63]],
}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m cell.grasp.bench", description=__doc__.splitlines()[0])
    parser.add_argument("--object", default="table", choices=sorted(EXAMPLE_HANDS))
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--n-metric", type=int, default=200_000)
    args = parser.parse_args(argv)
    command = "python -m cell.grasp.bench " + " ".join(argv if argv is not None else sys.argv[1:])
    print(f"# {command.strip()}")

    start = time.perf_counter()
    obj = load_object(args.object)
    load_time = time.perf_counter() - start
    hands = np.asarray(EXAMPLE_HANDS[args.object])
    start = time.perf_counter()
    cold = plan_contacts(obj, hands, seed=0)
    cold_time = time.perf_counter() - start
    print(f"load_object({args.object!r}) cold: {1e3 * load_time:.1f} ms; first plan_contacts (builds the "
          f"candidate cache): {1e3 * cold_time:.0f} ms, candidates {1e3 * cold.pool.timings['candidates']:.0f} ms")

    totals, stages = [], {}
    for _ in range(args.repeat):
        start = time.perf_counter()
        pareto = plan_contacts(obj, hands, seed=0)
        totals.append(time.perf_counter() - start)
        for stage, seconds in pareto.pool.timings.items():
            stages.setdefault(stage, []).append(seconds)
    print(f"plan_contacts warm, {args.repeat} runs, median (min–max) ms:")
    for stage, seconds in [*stages.items(), ("total", totals)]:
        s = 1e3 * np.asarray(seconds)
        print(f"  {stage:<11} {np.median(s):8.1f}  ({s.min():.1f}–{s.max():.1f})")
    n_layers = int(pareto.pool.rank.max()) + 1
    print(f"evaluated {len(pareto.pool.F)} distinct candidates; Pareto set {len(pareto)}, "
          f"{n_layers} layers; best {np.round(pareto.points[pareto.best], 3).tolist()}")
    start = time.perf_counter()
    exact = plan_contacts(obj, hands, algorithm="exhaustive")
    exact_time = time.perf_counter() - start
    on_front = int((np.linalg.norm(pareto.points[:, None] - exact.points[None], axis=2).min(axis=1) == 0).sum())
    print(f"exhaustive over all {len(exact.pool.F)} candidates: exact front {len(exact)} in "
          f"{1e3 * exact_time:.1f} ms; {on_front} of the optimiser's {len(pareto)} are on it")

    rng = np.random.default_rng(0)
    points = obj.mesh.bounds[0] + rng.random((args.n_metric, 3)) * obj.mesh.extents
    rates = []
    for _ in range(args.repeat):
        start = time.perf_counter()
        area(hands, points)
        com_distance(hands, points, obj.com)
        inertial_load(hands, points, obj.mass, obj.com, obj.inertia)
        rates.append(args.n_metric / (time.perf_counter() - start))
    print(f"metrics (area + com_distance + inertial_load) on {args.n_metric} candidates: median "
          f"{np.median(rates):,.0f} candidates/s (min {min(rates):,.0f}, max {max(rates):,.0f})")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
