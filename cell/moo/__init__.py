"""cell.moo — the multi-objective optimisation engine (MOPSO, NSGA-II, MOGWO) and its benchmark.

    from cell.moo import minimize, ZDT1
    result = minimize(ZDT1(), algorithm="mopso", pop_size=100, n_iter=100, seed=0)
    result.X, result.F            # the final non-dominated set, (k, n_var) and (k, n_obj)

A problem is any object with `n_var`, `n_obj`, `xl`, `xu` and a vectorised `evaluate(X) -> F`
(every objective minimised; +inf allowed, NaN an error). `non_dominated(F)` and
`non_dominated_rank(F)` sort any set of evaluated points. Indicators (GD, IGD, Spacing, HV) are in
`cell.moo.indicators`; the benchmark is `cell bench` (`cell.moo.bench`).
"""

from cell.moo.minimize import ALGORITHMS, Result, minimize
from cell.moo.pareto import crowding_distance, non_dominated, non_dominated_rank
from cell.moo.problem import Problem
from cell.moo.problems import FON, KUR, PROBLEMS, SCH, ZDT1, ZDT2, ZDT3, ZDT4, ZDT6, get_problem

__all__ = [
    "ALGORITHMS", "Result", "minimize",
    "non_dominated", "non_dominated_rank", "crowding_distance",
    "Problem", "PROBLEMS", "get_problem",
    "SCH", "KUR", "FON", "ZDT1", "ZDT2", "ZDT3", "ZDT4", "ZDT6",
]
