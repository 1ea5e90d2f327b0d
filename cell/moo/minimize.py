"""`minimize`: the one entry point of the engine, and its `Result`."""

from __future__ import annotations

import dataclasses
import importlib
import time as _time
from dataclasses import dataclass

import numpy as np

from cell.errors import InputError, UnknownName
from cell.moo.dominance import non_dominated
from cell.moo.problem import Checked
from cell.moo.select import Pool, spread

#: algorithm name → (module, options class name); each module has `run(problem, pop_size, n_iter, rng, options)`.
ALGORITHMS = {
    "mopso": ("cell.moo.mopso", "MOPSOOptions"),
    "nsga2": ("cell.moo.nsga2", "NSGA2Options"),
    "mogwo": ("cell.moo.mogwo", "MOGWOOptions"),
}
#: The one table of named variants: algorithm → variant → options over the options class's defaults.
#: The first variant of each algorithm is its default (the options class's own defaults, which lead
#: `cell bench`); the article's are named: MOPSO "coello" (Coello's update and grid archive, c1 = c2
#: = 2, w 0.9 → 0.4; every non-dominated point archived), NSGA-II "article" (selection 50 %,
#: mutation 1 %), MOGWO "mirjalili" (grid archive, no mutation, every non-dominated point archived);
#: each returns its own final set, as the papers do (`final="last"`, see `cell.moo.select`).
VARIANTS = {
    "mopso": {"smpso": {}, "coello": {"velocity": "coello", "archive": "grid", "epsilon": 0.0, "final": "last"}},
    "nsga2": {"default": {}, "article": {"selection": 0.5, "mutation": 0.01, "final": "last"}},
    "mogwo": {"default": {}, "mirjalili": {"archive": "grid", "mutation": 0.0, "epsilon": 0.0, "final": "last"}},
}
#: The variant of each algorithm that the article ran (`cell bench --article`).
ARTICLE = {"mopso": "coello", "nsga2": "article", "mogwo": "mirjalili"}


@dataclass(frozen=True)
class Result:
    """The final non-dominated set of one run (with `final="spread"`, the default, in two objectives:
    at most archive_size / pop_size points spread along the front from every point evaluated).

    X : (k, n_var) float, decision vectors, within [xl, xu]. F : (k, n_obj) float, their objectives.
    n_eval : evaluations used (pop_size · n_iter). time : wall time, s. algorithm, variant : names.
    options : the algorithm's options dataclass as used.
    """

    X: np.ndarray
    F: np.ndarray
    n_eval: int
    time: float
    algorithm: str
    variant: str
    options: object = None


def options_class(algorithm: str):
    """The frozen options dataclass of an algorithm name (raises `UnknownName`)."""
    if algorithm not in ALGORITHMS:
        raise UnknownName("algorithm", algorithm, ALGORITHMS)
    module, cls = ALGORITHMS[algorithm]
    return getattr(importlib.import_module(module), cls)


def default_variant(algorithm: str) -> str:
    """The name of an algorithm's default variant (raises `UnknownName`)."""
    options_class(algorithm)
    return next(iter(VARIANTS[algorithm]))


def make_options(algorithm: str, options: dict, variant: str | None = None):
    """An algorithm's options: its `variant` (None: the default), then keyword `options` over it.

    An unknown algorithm, variant or option name raises `UnknownName` with the known ones.
    """
    cls = options_class(algorithm)
    variant = default_variant(algorithm) if variant is None else variant
    if variant not in VARIANTS[algorithm]:
        raise UnknownName(f"variant of {algorithm}", variant, VARIANTS[algorithm])
    known = {f.name for f in dataclasses.fields(cls)}
    for name in options:
        if name not in known:
            raise UnknownName(f"option of {algorithm}", name, known)
    return cls(**{**VARIANTS[algorithm][variant], **options})


def minimize(problem, algorithm: str = "mopso", pop_size: int = 100, n_iter: int = 100, seed=None,
             variant: str | None = None, **options) -> Result:
    """Minimise every objective of `problem`; return the final non-dominated set.

    problem : any object with `n_var`, `n_obj`, `xl`, `xu` and `evaluate(X) -> F` (see
        `cell.moo.problem`), or the name of a built-in problem ("ZDT1", ...).
    algorithm : "mopso" (default), "nsga2" or "mogwo".
    pop_size : swarm / population / pack size, >= 2. n_iter : iterations (generations), >= 1; the
        first is the random initial population, so the budget is exactly pop_size · n_iter evaluations.
    seed : anything `numpy.random.default_rng` takes; the same seed gives a bit-identical result.
    variant : a name from `VARIANTS[algorithm]` (None: the first, the default; e.g. "coello" for the
        article's MOPSO update).
    options : fields of the algorithm's options dataclass (`MOPSOOptions`, `NSGA2Options`,
        `MOGWOOptions`), over the variant's; an unknown name raises.

    The set returned is the options' `final` (`cell.moo.select`): by default, in two objectives, the
    points of every evaluated point's non-dominated set spread evenly along the front, as many as
    the archive (archive_size, None: pop_size) or population holds; "last": the run's own final set.
    `time` includes that selection.

    Raises `ProblemError` (bad bounds, wrong F shape, NaN), `UnknownName`, `InputError` — all `ValueError`.
    """
    if isinstance(problem, str):
        from cell.moo.problems import get_problem

        problem = get_problem(problem)
    if not isinstance(algorithm, str):
        raise InputError(f"algorithm must be a name, one of {', '.join(ALGORITHMS)}; got {algorithm!r}")
    opts = make_options(algorithm, options, variant)
    variant = default_variant(algorithm) if variant is None else variant
    pop_size = _int_at_least(pop_size, 2, "pop_size")
    n_iter = _int_at_least(n_iter, 1, "n_iter")
    checked = Checked(problem)
    if opts.final == "spread" and checked.n_obj == 2:
        checked.pool = Pool()
    try:
        rng = np.random.default_rng(seed)
    except (TypeError, ValueError) as exc:
        raise InputError(f"seed must be None, an int or a numpy Generator/SeedSequence, got {seed!r}") from exc
    module = importlib.import_module(ALGORITHMS[algorithm][0])
    t0 = _time.perf_counter()
    X, F = module.run(checked, pop_size, n_iter, rng, opts)
    keep = non_dominated(F)
    X, F = np.array(X[keep]), np.array(F[keep])
    if checked.pool is not None:
        X_pool, F_pool = checked.pool.front()
        if len(F_pool):
            pick = spread(F_pool, getattr(opts, "archive_size", None) or pop_size)
            X, F = X_pool[pick], F_pool[pick]
    elapsed = _time.perf_counter() - t0
    X.setflags(write=False)
    F.setflags(write=False)
    return Result(X=X, F=F, n_eval=checked.n_eval, time=elapsed, algorithm=algorithm, variant=variant,
                  options=opts)


def _int_at_least(value, low: int, name: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise InputError(f"{name} must be an integer >= {low}, got {value!r}")
    if value < low:
        raise InputError(f"{name} must be an integer >= {low}, got {value}")
    return int(value)
