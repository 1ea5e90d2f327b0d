"""`cell bench`: the optimiser benchmark — algorithms × problems × independent runs.

The article's protocol by default: population 100, 100 iterations (10 000 evaluations), 20 runs
with seeds `seed`, `seed`+1, …, on SCH, KUR, FON, ZDT1, ZDT6, for MOPSO, NSGA-II and MOGWO. It
prints the article's three tables (Spacing, GD — mean and standard deviation — and mean time per
run) and IGD and HV, as Markdown. `--json FILE` writes every run's numbers; `--plot DIR` one
figure per problem (true front in red, each algorithm's set of the first run in its colour);
`--peer pymoo` runs pymoo's NSGA-II on the same problems (the same `evaluate`), budgets and seeds
in the same loop and adds it as a column.

MOPSO runs as `--mopso smpso` by default: Coello's MOPSO with SMPSO's velocity constriction and a
crowding-distance archive (`velocity="smpso", archive="crowding"`); `--mopso coello` runs the
paper's plain update and grid truncation. Indicators are computed in raw objective space against
`pareto_front(--front-points)`; HV's reference point is the true front's nadir plus 10 % of its
range in each objective.

    python -m cell bench --runs 20 --peer pymoo --json bench.json --plot bench_out
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from cell.moo.mopso import VARIANTS

HELP = "benchmark MOPSO, NSGA-II and MOGWO on SCH, KUR, FON, ZDT1, ZDT6 (Spacing, GD, time, IGD, HV)"

DEFAULT_PROBLEMS = ("SCH", "KUR", "FON", "ZDT1", "ZDT6")
DEFAULT_ALGORITHMS = ("mopso", "nsga2", "mogwo")
LABELS = {"mopso": "MOPSO", "nsga2": "NSGA-II", "mogwo": "MOGWO", "pymoo": "pymoo NSGA-II"}
COLOURS = {"mopso": "tab:blue", "nsga2": "tab:green", "mogwo": "tab:orange", "pymoo": "tab:purple"}
METRICS = ("spacing", "gd", "igd", "hv", "time")


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--runs", type=int, default=20, help="independent runs per algorithm and problem (20)")
    parser.add_argument("--pop-size", type=int, default=100, help="population / swarm / pack size (100)")
    parser.add_argument("--n-iter", type=int, default=100, help="iterations, the first being the initial population (100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first run; run i uses seed + i (0)")
    parser.add_argument("--problems", type=_names, default=list(DEFAULT_PROBLEMS),
                        help="comma-separated problems (SCH,KUR,FON,ZDT1,ZDT6; also ZDT2,ZDT3,ZDT4)")
    parser.add_argument("--algorithms", type=_names, default=list(DEFAULT_ALGORITHMS),
                        help="comma-separated algorithms (mopso,nsga2,mogwo)")
    parser.add_argument("--mopso", choices=sorted(VARIANTS), default="smpso",
                        help="MOPSO variant: smpso (SMPSO velocity + crowding archive, default) or coello (the paper's)")
    parser.add_argument("--peer", choices=["pymoo"], default=None, help="also run pymoo's NSGA-II (needs the 'bench' extra)")
    parser.add_argument("--front-points", type=int, default=1000, help="points of the true front for GD/IGD (1000)")
    parser.add_argument("--json", metavar="FILE", default=None, help="write every run's numbers to FILE")
    parser.add_argument("--plot", metavar="DIR", default=None, help="write one PNG per problem to DIR (needs matplotlib)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def _pymoo_runner():
    """A function (problem, pop_size, n_iter, seed) -> (F, seconds) running pymoo's NSGA-II."""
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem as PymooProblem
        from pymoo.optimize import minimize as pymoo_minimize
    except ImportError as exc:  # pragma: no cover - depends on the environment
        from cell.errors import InputError

        raise InputError(f"--peer pymoo needs pymoo: pip install -e '.[bench]' ({exc})") from None

    class Wrapped(PymooProblem):
        def __init__(self, problem):
            self.inner = problem
            super().__init__(n_var=problem.n_var, n_obj=problem.n_obj, xl=problem.xl, xu=problem.xu)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = self.inner.evaluate(X)

    def run(problem, pop_size, n_iter, seed):
        t0 = time.perf_counter()
        res = pymoo_minimize(Wrapped(problem), NSGA2(pop_size=pop_size), ("n_gen", n_iter), seed=seed, verbose=False)
        return res.F, time.perf_counter() - t0, int(res.algorithm.evaluator.n_eval)

    return run


def run(args) -> int:
    import numpy as np
    from tqdm import tqdm

    from cell.errors import InputError
    from cell.moo import indicators, minimize
    from cell.moo.minimize import options_class
    from cell.moo.problems import get_problem

    if args.runs < 1:
        raise InputError(f"--runs must be >= 1, got {args.runs}")
    problems = {name.upper(): get_problem(name) for name in args.problems}
    algorithms = list(args.algorithms)
    for name in algorithms:
        options_class(name)  # raises UnknownName for a bad name
    options = {name: (VARIANTS[args.mopso] if name == "mopso" else {}) for name in algorithms}
    columns = algorithms + (["pymoo"] if args.peer else [])
    peer = _pymoo_runner() if args.peer else None

    fronts, refs = {}, {}
    for name, problem in problems.items():
        P = problem.pareto_front(args.front_points)
        lo, hi = P.min(axis=0), P.max(axis=0)
        fronts[name], refs[name] = P, hi + 0.1 * (hi - lo)

    records = {name: {c: [] for c in columns} for name in problems}
    first_sets = {name: {} for name in problems}
    total = len(problems) * args.runs * len(columns)
    t_start = time.perf_counter()
    with tqdm(total=total, disable=args.no_progress, desc="bench", unit="run", file=sys.stderr) as bar:
        for name, problem in problems.items():
            P, ref = fronts[name], refs[name]
            for i in range(args.runs):
                seed = args.seed + i
                for c in columns:  # interleaved, so load on the machine falls on every column alike
                    if c == "pymoo":
                        F, seconds, n_eval = peer(problem, args.pop_size, args.n_iter, seed)
                    else:
                        res = minimize(problem, c, pop_size=args.pop_size, n_iter=args.n_iter, seed=seed, **options[c])
                        F, seconds, n_eval = res.F, res.time, res.n_eval
                    F = np.asarray(F, dtype=float)
                    F = F[np.isfinite(F).all(axis=1)]
                    records[name][c].append({
                        "seed": seed, "n_eval": n_eval, "n_points": len(F), "time": seconds,
                        "spacing": indicators.spacing(F), "gd": indicators.gd(F, P),
                        "igd": indicators.igd(F, P), "hv": indicators.hv(F, ref),
                    })
                    if i == 0:
                        first_sets[name][c] = F
                    bar.update(1)
    wall = time.perf_counter() - t_start

    summary = {
        name: {c: {m: _stats([r[m] for r in records[name][c]]) for m in METRICS} for c in columns}
        for name in problems
    }
    print(_report(args, problems, columns, summary, wall))
    if args.json:
        doc = {
            "argv": sys.argv[1:],
            "config": {
                "runs": args.runs, "pop_size": args.pop_size, "n_iter": args.n_iter, "seed": args.seed,
                "problems": list(problems), "algorithms": algorithms, "peer": args.peer,
                "mopso_variant": args.mopso, "options": {c: options[c] for c in algorithms},
                "front_points": args.front_points, "hv_ref": {n: refs[n].tolist() for n in problems},
            },
            "wall_time": wall, "summary": summary, "runs": records,
        }
        with open(args.json, "w") as fh:
            json.dump(doc, fh, indent=1)
        print(f"\nraw numbers: {args.json}")
    if args.plot:
        _plot(args.plot, problems, fronts, first_sets, columns)
        print(f"figures: {args.plot}/<problem>.png")
    return 0


def _stats(values) -> dict:
    import numpy as np

    v = np.asarray(values, dtype=float)
    ok = v[np.isfinite(v)]
    if ok.size == 0:
        return {"mean": float("nan"), "std": float("nan"), "median": float("nan")}
    return {"mean": float(ok.mean()), "std": float(ok.std()), "median": float(np.median(ok))}


def _table(title, problems, columns, summary, metric, fmt, higher_better=False, with_std=True) -> str:
    head = "| problem | " + " | ".join(LABELS.get(c, c) for c in columns) + " |"
    lines = [f"**{title}**", "", head, "|---" * (len(columns) + 1) + "|"]
    for name in problems:
        means = [summary[name][c][metric]["mean"] for c in columns]
        best = max(means) if higher_better else min(means)
        cells = []
        for c, m in zip(columns, means):
            s = fmt(m) + (f" ({fmt(summary[name][c][metric]['std'])})" if with_std else "")
            cells.append(f"**{s}**" if m == best else s)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def _report(args, problems, columns, summary, wall) -> str:
    e = lambda x: f"{x:.3e}"  # noqa: E731
    ms = lambda x: f"{1e3 * x:.1f}"  # noqa: E731
    budget = args.pop_size * args.n_iter
    parts = [
        f"## Optimiser benchmark: {args.runs} runs, population {args.pop_size}, {args.n_iter} iterations "
        f"({budget} evaluations), seeds {args.seed}..{args.seed + args.runs - 1}",
        f"MOPSO variant: {args.mopso}. Mean (standard deviation); best in bold.",
        _table("Table 1. Spacing (Schott)", problems, columns, summary, "spacing", e),
        _table("Table 2. Generational distance (GD)", problems, columns, summary, "gd", e),
        _table("Table 3. Time per run, ms (mean)", problems, columns, summary, "time", ms, with_std=False),
        _table("IGD", problems, columns, summary, "igd", e),
        _table("Hypervolume (reference: true front's nadir + 10 % of its range)", problems, columns, summary,
               "hv", lambda x: f"{x:.4g}", higher_better=True),
    ]
    if "pymoo" in columns:
        ours = [c for c in columns if c != "pymoo"]
        head = "| problem | " + " | ".join(LABELS.get(c, c) for c in ours) + " |"
        lines = ["**Speed: pymoo NSGA-II median time / ours (median)**", "", head, "|---" * (len(ours) + 1) + "|"]
        for name in problems:
            peer = summary[name]["pymoo"]["time"]["median"]
            lines.append(f"| {name} | " + " | ".join(f"{peer / summary[name][c]['time']['median']:.1f}×" for c in ours) + " |")
        parts.append("\n".join(lines))
    parts.append(f"Wall time {wall:.1f} s. Reproduce: `python -m cell bench --runs {args.runs}"
                 + (f" --peer {args.peer}" if args.peer else "") + (f" --mopso {args.mopso}" if args.mopso != "smpso" else "")
                 + "`")
    return "\n\n".join(parts)


def _plot(directory, problems, fronts, first_sets, columns) -> None:
    import os

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(directory, exist_ok=True)
    for name in problems:
        P = fronts[name]
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(P[:, 0], P[:, 1], ".", color="red", markersize=2, label="true front")
        for c in columns:
            F = first_sets[name].get(c)
            if F is not None and len(F):
                ax.plot(F[:, 0], F[:, 1], "o", mfc="none", color=COLOURS.get(c), markersize=4, label=LABELS.get(c, c))
        ax.set_xlabel("f1")
        ax.set_ylabel("f2")
        ax.set_title(f"{name}: final sets of the first run")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(directory, f"{name}.png"), dpi=110)
        plt.close(fig)


if __name__ == "__main__":  # python -m cell.moo.bench ... is `cell bench ...`
    from cell.cli import main

    raise SystemExit(main(["bench", *sys.argv[1:]]))
