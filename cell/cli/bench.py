"""`cell bench`: the optimiser benchmark from the command line (arguments and printing only).

The runner is `cell.bench.moo`. By default: population 100, 100 iterations (10 000 evaluations),
20 runs with seeds `seed`, `seed`+1, …, on the article's five problems (SCH, KUR, FON, ZDT1, ZDT6;
`--problems all` for every built-in), for MOPSO (the default, SMPSO's velocity), MOPSO as the article
ran it (`mopso:coello`), NSGA-II and MOGWO. It prints the article's three tables (Spacing, GD — mean
and standard deviation — and mean time per run) and IGD and HV, as Markdown. `--peer pymoo` adds
pymoo's NSGA-II as a column and the speed ratios; `--article` runs the article's algorithms with its
settings and prints, per claim, whether it is reproduced. `--json FILE` writes every run's numbers;
`--plot DIR` one figure per two-objective problem (needs matplotlib).

    python -m cell bench --runs 20 --peer pymoo --json bench.json --plot bench_out
    python -m cell bench --article
"""

from __future__ import annotations

import argparse
import json
import sys

HELP = "benchmark the optimisers on the test problems (Spacing, GD, time, IGD, HV; --article: the article's claims)"

LABELS = {"mopso": "MOPSO", "nsga2": "NSGA-II", "mogwo": "MOGWO", "pymoo": "pymoo NSGA-II"}


def _names(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--runs", type=int, default=20, help="independent runs per column and problem (20)")
    parser.add_argument("--pop-size", type=int, default=100, help="population / swarm / pack size (100)")
    parser.add_argument("--n-iter", type=int, default=100,
                        help="iterations, the first being the initial population (100)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the first run; run i uses seed + i (0)")
    parser.add_argument("--problems", type=_names, default=None,
                        help="comma-separated problems, 'all' (every built-in) or 'article' "
                             "(SCH,KUR,FON,ZDT1,ZDT6, the default)")
    parser.add_argument("--algorithms", type=_names, default=None,
                        help="comma-separated columns ALG[:VARIANT] (mopso,mopso:coello,nsga2,mogwo)")
    parser.add_argument("--article", action="store_true",
                        help="the article's algorithms and settings (mopso:coello, nsga2:article, mogwo:mirjalili) "
                             "and a verdict per claim")
    parser.add_argument("--peer", choices=["pymoo"], default=None, help="also run pymoo's NSGA-II")
    parser.add_argument("--front-points", type=int, default=1000, help="points of the true front for GD/IGD (1000)")
    parser.add_argument("--json", metavar="FILE", default=None, help="write every run's numbers to FILE")
    parser.add_argument("--plot", metavar="DIR", default=None,
                        help="write one PNG per problem to DIR (needs matplotlib)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args) -> int:
    from cell.bench.moo import ARTICLE_COLUMNS, DEFAULT_COLUMNS, article_verdicts, run_benchmark

    columns = args.algorithms or list(ARTICLE_COLUMNS if args.article else DEFAULT_COLUMNS)
    bench = run_benchmark(args.problems or ["article"], columns, runs=args.runs, pop_size=args.pop_size,
                          n_iter=args.n_iter, seed=args.seed, peer=bool(args.peer), front_points=args.front_points,
                          progress=not args.no_progress)
    print(report(bench, command=_command()))
    if args.article:
        print("\n" + verdicts_text(article_verdicts(bench, columns[0])))
    if args.json:
        doc = {"argv": sys.argv[1:], "config": bench.config, "wall_time": bench.wall, "summary": bench.summary,
               "front_igd": bench.front_igd, "runs": bench.records}
        with open(args.json, "w") as fh:
            json.dump(doc, fh, indent=1)
        print(f"\nraw numbers: {args.json}")
    if args.plot:
        plot(args.plot, bench)
        print(f"figures: {args.plot}/<problem>.png")
    return 0


def _command() -> str:
    return "python -m cell bench " + " ".join(sys.argv[2:] if sys.argv[1:2] == ["bench"] else sys.argv[1:])


def label(column: str) -> str:
    alg, _, variant = column.partition(":")
    return LABELS.get(alg, alg) + (f" ({variant})" if variant else "")


def _table(title, bench, metric, fmt, higher_better=False, with_std=True) -> str:
    columns = bench.config["columns"]
    lines = [f"**{title}**", "", "| problem | " + " | ".join(map(label, columns)) + " |",
             "|---" * (len(columns) + 1) + "|"]
    for name, row in bench.summary.items():
        means = [row[c][metric]["mean"] for c in columns]
        best = max(means) if higher_better else min(means)
        cells = []
        for c, m in zip(columns, means):
            s = fmt(m) + (f" ({fmt(row[c][metric]['std'])})" if with_std else "")
            cells.append(f"**{s}**" if m == best else s)
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def report(bench, command: str = "") -> str:
    """The Markdown tables of a `cell.bench.moo.Benchmark`."""
    cfg = bench.config
    e = lambda x: f"{x:.3e}"  # noqa: E731
    parts = [
        f"## Optimiser benchmark: {cfg['runs']} runs, population {cfg['pop_size']}, {cfg['n_iter']} iterations "
        f"({cfg['pop_size'] * cfg['n_iter']} evaluations), seeds {cfg['seed']}..{cfg['seed'] + cfg['runs'] - 1}",
        "Mean (standard deviation); best in bold. Variants: "
        + ", ".join(f"{label(c)} = {v}" for c, v in cfg["variants"].items() if v) + ".",
        _table("Table 1. Spacing (Schott)", bench, "spacing", e),
        _table("Table 2. Generational distance (GD)", bench, "gd", e),
        _table("Table 3. Time per run, ms (mean)", bench, "time", lambda x: f"{1e3 * x:.1f}", with_std=False),
        _table("IGD", bench, "igd", e),
        f"The true front itself at {cfg['pop_size']} points (`pareto_front({cfg['pop_size']})`, evenly spread) "
        "scores IGD " + ", ".join(f"{name} {e(v)}" for name, v in bench.front_igd.items())
        + ": a run converged exactly and spread evenly scores about that.",
        _table("Hypervolume (reference: true front's nadir + 10 % of its range)", bench, "hv",
               lambda x: f"{x:.4g}", higher_better=True),
    ]
    if "pymoo" in cfg["columns"]:
        ours = [c for c in cfg["columns"] if c != "pymoo"]
        lines = ["**Speed: pymoo NSGA-II median time / ours (median)**", "",
                 "| problem | " + " | ".join(map(label, ours)) + " |", "|---" * (len(ours) + 1) + "|"]
        for name, row in bench.summary.items():
            peer = row["pymoo"]["time"]["median"]
            lines.append(f"| {name} | " + " | ".join(f"{peer / row[c]['time']['median']:.1f}×" for c in ours) + " |")
        parts.append("\n".join(lines))
    parts.append(f"Wall time {bench.wall:.1f} s." + (f" Reproduce: `{command.strip()}`" if command else ""))
    return "\n\n".join(parts)


def verdicts_text(verdicts) -> str:
    """The article's claims, one paragraph each: reproduced or not, with the numbers per problem."""
    lines = ["## The article's claims, re-measured"]
    for v in verdicts:
        lines += ["", f"- **{'reproduced' if v.reproduced else 'NOT reproduced'}**: {v.claim}."]
        lines += [f"  - {name}: {'holds' if ok else 'fails'} ({text})" for name, (ok, text) in v.detail.items()]
    return "\n".join(lines)


def plot(directory, bench) -> None:
    """One PNG per two-objective problem: the true front in red, each column's first-run set."""
    import os

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    os.makedirs(directory, exist_ok=True)
    for name, P in bench.fronts.items():
        if P.shape[1] != 2:
            continue
        fig, ax = plt.subplots(figsize=(6, 4.5))
        ax.plot(P[:, 0], P[:, 1], ".", color="red", markersize=2, label="true front")
        for c, F in bench.first_sets[name].items():
            if len(F):
                ax.plot(F[:, 0], F[:, 1], "o", mfc="none", markersize=4, label=label(c))
        ax.set_xlabel("f1")
        ax.set_ylabel("f2")
        ax.set_title(f"{name}: final sets of the first run")
        ax.legend()
        fig.tight_layout()
        fig.savefig(os.path.join(directory, f"{name}.png"), dpi=110)
        plt.close(fig)
