"""The optimiser benchmark's runner: algorithms × problems × independent runs, and the article's claims.

`run_benchmark` runs every (problem, column, seed) and returns a `Benchmark` (every run's numbers
and their summary); `article_verdicts` checks the article's three claims on one. The command
`cell bench` (`cell.cli.bench`) parses arguments and prints; `python -m cell.bench.moo ...` is the same.

A column is an algorithm at a named variant (`cell.moo.VARIANTS`), written "mopso" (the default
variant) or "mopso:coello"; "pymoo" is pymoo's NSGA-II on the same problems (the same `evaluate`),
budgets and seeds, interleaved with ours so that load on the machine falls on every column alike.
Indicators are computed in raw objective space against `pareto_front(front_points)`; HV's reference
point is the true front's nadir plus 10 % of its range in each objective.
"""

from __future__ import annotations

import dataclasses
import sys
import time

import numpy as np

from cell.errors import InputError, UnknownName
from cell.moo import ARTICLE, ARTICLE_PROBLEMS, PROBLEMS, VARIANTS, get_problem, indicators, minimize
from cell.moo.dominance import crowding_distance, crowding_truncate
from cell.moo.minimize import default_variant
from cell.moo.operators import polynomial_mutation, sbx

#: Columns of the default table: both MOPSOs (the default and the article's), NSGA-II, MOGWO.
DEFAULT_COLUMNS = ("mopso", "mopso:coello", "nsga2", "mogwo")
#: The article's protocol (population 100, 100 iterations, 20 runs) and its algorithms' settings.
ARTICLE_COLUMNS = tuple(f"{alg}:{variant}" for alg, variant in ARTICLE.items())
PEER = "pymoo"
METRICS = ("spacing", "gd", "igd", "hv", "time")


def parse_column(column: str) -> tuple[str, str | None]:
    """("mopso", "coello") from "mopso:coello", ("nsga2", None) from "nsga2"; ("pymoo", None) for the
    peer. Raises `UnknownName` for an unknown algorithm or variant (listing the known ones)."""
    alg, _, variant = column.partition(":")
    if alg == PEER and not variant:
        return alg, None
    if alg not in VARIANTS:
        raise UnknownName("algorithm", alg, [*VARIANTS, PEER])
    if variant and variant not in VARIANTS[alg]:
        raise UnknownName(f"variant of {alg}", variant, VARIANTS[alg])
    return alg, variant or None


def problem_names(names) -> list[str]:
    """Problem names, upper case; "all" is every built-in, "article" the article's five."""
    out = []
    for name in names:
        key = str(name).upper()
        out += list(PROBLEMS) if key == "ALL" else list(ARTICLE_PROBLEMS) if key == "ARTICLE" else [key]
    for key in out:
        get_problem(key)  # UnknownName lists the known ones
    return list(dict.fromkeys(out))


@dataclasses.dataclass(frozen=True)
class Benchmark:
    """Every run's numbers. records[problem][column] : list of dicts (seed, n_eval, n_points, time
    s, spacing, gd, igd, hv); summary[problem][column][metric] : mean, std, median; first_sets
    [problem][column] : (k, n_obj) F of the first run; fronts, refs : the true fronts and HV
    references; front_igd[problem] : IGD of the true front itself at the population's size
    (`pareto_front(pop_size)`: what a run converged exactly and spread evenly scores, near enough);
    wall : s; config : the settings."""

    records: dict
    summary: dict
    first_sets: dict
    fronts: dict
    refs: dict
    front_igd: dict
    wall: float
    config: dict


def run_benchmark(problems=ARTICLE_PROBLEMS, columns=DEFAULT_COLUMNS, *, runs: int = 20, pop_size: int = 100,
                  n_iter: int = 100, seed: int = 0, peer: bool = False, front_points: int = 1000,
                  progress: bool = False) -> Benchmark:
    """Run every column on every problem, `runs` seeds each (seed, seed + 1, ...)."""
    if runs < 1:
        raise InputError(f"--runs must be >= 1, got {runs}", key="--runs")
    names = problem_names(problems)
    columns = list(dict.fromkeys([*columns, *([PEER] if peer else [])]))
    parsed = {c: parse_column(c) for c in columns}
    peer_run = _pymoo_runner() if PEER in columns else None
    problems = {name: get_problem(name) for name in names}
    fronts, refs = {}, {}
    for name, problem in problems.items():
        P = problem.pareto_front(front_points)
        lo, hi = P.min(axis=0), P.max(axis=0)
        fronts[name], refs[name] = P, hi + 0.1 * (hi - lo)

    from tqdm import tqdm

    _warm_up()
    records = {name: {c: [] for c in columns} for name in problems}
    first_sets = {name: {} for name in problems}
    start = time.perf_counter()
    with tqdm(total=len(problems) * runs * len(columns), disable=not progress, desc="bench", unit="run",
              file=sys.stderr) as bar:
        for name, problem in problems.items():
            for i in range(runs):
                for c in columns:  # interleaved, so load on the machine falls on every column alike
                    alg, variant = parsed[c]
                    if alg == PEER:
                        F, seconds, n_eval = peer_run(problem, pop_size, n_iter, seed + i)
                    else:
                        res = minimize(problem, alg, pop_size=pop_size, n_iter=n_iter, seed=seed + i, variant=variant)
                        F, seconds, n_eval = res.F, res.time, res.n_eval
                    F = np.asarray(F, dtype=float)
                    F = F[np.isfinite(F).all(axis=1)]
                    records[name][c].append({
                        "seed": seed + i, "n_eval": n_eval, "n_points": len(F), "time": seconds,
                        "spacing": indicators.spacing(F), "gd": indicators.gd(F, fronts[name]),
                        "igd": indicators.igd(F, fronts[name]), "hv": indicators.hv(F, refs[name]),
                    })
                    if i == 0:
                        first_sets[name][c] = F
                    bar.update(1)
    wall = time.perf_counter() - start
    summary = {name: {c: {m: _stats([r[m] for r in records[name][c]]) for m in METRICS} for c in columns}
               for name in problems}
    config = {"runs": runs, "pop_size": pop_size, "n_iter": n_iter, "seed": seed, "problems": names,
              "columns": columns, "variants": {c: parsed[c][1] or (default_variant(parsed[c][0])
                                                                   if parsed[c][0] != PEER else None)
                                               for c in columns},
              "front_points": front_points, "hv_ref": {n: refs[n].tolist() for n in names}}
    front_igd = {name: indicators.igd(problem.pareto_front(pop_size), fronts[name])
                 for name, problem in problems.items()}
    return Benchmark(records, summary, first_sets, fronts, refs, front_igd, wall, config)


def _warm_up() -> None:
    """Call each compiled kernel of cell.moo (numba, `cell.moo._jit*`) once, untimed, so no run's time
    holds its first-call cost (numba's import and the kernels' load from the on-disk cache, ~0.5 s;
    their compilation, ~8 s CPU, when the cache is cold)."""
    front = np.linspace(0.0, 1.0, 8)[:, None] * [1.0, -1.0]
    crowding_truncate(front, 2)
    crowding_distance(front)
    rng = np.random.default_rng(0)
    Z = rng.random((4, 3))
    polynomial_mutation(sbx(Z, Z[::-1].copy(), 15.0, 1.0, 1.0, rng), 20.0, 1.0, rng)
    for algorithm in ("mopso", "mogwo", "nsga2"):  # the archive's, the swarm's, NSGA-II's generation
        minimize(get_problem("ZDT1"), algorithm, pop_size=8, n_iter=3, seed=0)


@dataclasses.dataclass(frozen=True)
class Verdict:
    """One claim of the article: `claim` (text), `reproduced` (bool) and per problem `detail`
    (problem → (the claim held there, text with the numbers))."""

    claim: str
    reproduced: bool
    detail: dict


def article_verdicts(bench: Benchmark, mopso: str = ARTICLE_COLUMNS[0]) -> list[Verdict]:
    """The article's claims on a benchmark of its algorithms (`ARTICLE_COLUMNS`): MOPSO has the best
    (lowest) mean Spacing on every problem but SCH, the best mean GD on every problem but ZDT1, and
    the lowest mean time on every problem. A claim is reproduced when it holds on every problem it
    covers."""
    rivals = [c for c in bench.config["columns"] if c != mopso and c != PEER]
    claims = [("spacing", "SCH", "MOPSO has the best (lowest) mean Spacing on every problem except SCH"),
              ("gd", "ZDT1", "MOPSO has the best (lowest) mean GD on every problem except ZDT1"),
              ("time", None, "MOPSO is the fastest (lowest mean time per run) on every problem")]
    out = []
    for metric, exception, text in claims:
        detail = {}
        for name in bench.summary:
            if name == exception:
                continue
            means = {c: bench.summary[name][c][metric]["mean"] for c in [mopso, *rivals]}
            best = min(means, key=means.get)
            shown = ", ".join(f"{c} {_fmt(metric, v)}" for c, v in means.items())
            detail[name] = (best == mopso, f"best {best}: {shown}")
        out.append(Verdict(text, bool(detail) and all(ok for ok, _ in detail.values()), detail))
    return out


def _fmt(metric: str, value: float) -> str:
    return f"{1e3 * value:.1f} ms" if metric == "time" else f"{value:.3e}"


def _stats(values) -> dict:
    v = np.asarray(values, dtype=float)
    ok = v[np.isfinite(v)]
    if ok.size == 0:
        return {"mean": float("nan"), "std": float("nan"), "median": float("nan")}
    return {"mean": float(ok.mean()), "std": float(ok.std()), "median": float(np.median(ok))}


def _pymoo_runner():
    """A function (problem, pop_size, n_iter, seed) -> (F, seconds, n_eval) running pymoo's NSGA-II."""
    try:
        from pymoo.algorithms.moo.nsga2 import NSGA2
        from pymoo.core.problem import Problem as PymooProblem
        from pymoo.optimize import minimize as pymoo_minimize
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise InputError(f"--peer pymoo needs pymoo: pip install -e '.[bench]' ({exc})", key="--peer") from None

    class Wrapped(PymooProblem):
        def __init__(self, problem):
            self.inner = problem
            super().__init__(n_var=problem.n_var, n_obj=problem.n_obj, xl=problem.xl, xu=problem.xu)

        def _evaluate(self, X, out, *args, **kwargs):
            out["F"] = self.inner.evaluate(X)

    def run(problem, pop_size, n_iter, seed):
        start = time.perf_counter()
        res = pymoo_minimize(Wrapped(problem), NSGA2(pop_size=pop_size), ("n_gen", n_iter), seed=seed, verbose=False)
        return res.F, time.perf_counter() - start, int(res.algorithm.evaluator.n_eval)

    return run


if __name__ == "__main__":  # python -m cell.bench.moo ... is `cell bench ...`
    from cell.cli import main

    raise SystemExit(main(["bench", *sys.argv[1:]]))
