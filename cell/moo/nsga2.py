"""NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002).

Each generation: a mating pool of `selection` × pop_size parents is chosen by binary tournaments
(as pymoo's: the one that dominates the other, then the larger crowding distance); pop_size
children are made from random pairs of the pool by SBX crossover (probability `crossover`, index
`eta_c`) and polynomial mutation (per-variable probability `mutation`, index `eta_m`); parents and
children are merged and the next population is filled front by front (non-dominated sorting), the
last front that fits only partly being cut by crowding distance, recomputed as points go.

Why not Deb's crowded comparison (lower front first) in the tournaments: measured on ZDT2 (10 seeds,
10 000 evaluations) it collapses the population onto the front's f1 = 0 end in 3 of 10 seeds (IGD
0.46–0.56, 18–37 points; mean 0.17, pymoo's NSGA-II 0.027): once one point with a small g sits at
f1 = 0 it dominates the whole front 0, and only front 0 then breeds. With dominance tournaments the
ends of later fronts (+inf crowding) breed too. Two more departures from our earlier code, both
pymoo's behaviour: parents are paired without replacement (each tournament winner parents about as
many children; random pairs with replacement leave a third of the pool unused), and equal survival
keys are ordered at random. The last front is cut one row at a time, crowding recomputed after
each (`crowding_truncate`). Measured now (ZDT2): seeds 0–29, median IGD 0.029, mean 0.045, 1 of
30 collapsed (IGD 0.50); seeds 0–299, median 0.029, mean 0.042, 8 of 300 above 0.3. Before the
duplicate keys were summed in a fixed order (a BLAS dot product gave some copies keys 1 ulp apart,
so they were let through): 2 of 30 and 14 of 300, mean 0.065 and 0.053. pymoo's NSGA-II, seeds
0–29: median 0.026, mean 0.033, 1 of 30 at 0.18.
`_survive`, `_generation`.

The variables are handled scaled to the unit cube, z = (x − xl) / (xu − xl) (the operators are
affine-equivariant per variable, see `cell.moo.operators`), and the population is kept sorted by
(front, crowding distance descending).

The defaults are those of Deb's codes and pymoo (every member in a tournament, `selection=1`;
per-variable mutation 1/n_var, at most 1/2, `mutation=None`; crossover 0.9, η_c = 15, η_m = 20).
The article's settings are selection 50 % and mutation 1 %: `selection=0.5, mutation=0.01`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.dominance import non_dominated
from cell.moo.select import RunOptions


@dataclass(frozen=True)
class NSGA2Options(RunOptions):
    """Options of `minimize(..., algorithm="nsga2")`.

    selection : fraction of the population put in the mating pool by binary tournament, (0, 1].
    mutation : per-variable mutation probability (None: 1/n_var). crossover : per-pair SBX probability.
    crossover_var : per-variable SBX probability in a crossed pair. eta_c, eta_m : distribution indices.
    eliminate_duplicates : children identical to a population member or to an earlier child are
        made again (up to 10 attempts) before they are evaluated, as pymoo does.
    final : the set returned (`RunOptions`).
    """

    selection: float = 1.0
    mutation: float | None = None
    crossover: float = 0.9
    crossover_var: float = 0.5
    eta_c: float = 15.0
    eta_m: float = 20.0
    eliminate_duplicates: bool = True

    def __post_init__(self):
        super().__post_init__()
        if not 0.0 < self.selection <= 1.0:
            raise InputError(f"selection must be in (0, 1], got {self.selection!r}")
        if self.mutation is not None and not 0.0 <= self.mutation <= 1.0:
            raise InputError(f"mutation must be in [0, 1] or None, got {self.mutation!r}")
        for name in ("crossover", "crossover_var"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise InputError(f"{name} must be in [0, 1], got {getattr(self, name)!r}")
        for name in ("eta_c", "eta_m"):
            if getattr(self, name) < 0:
                raise InputError(f"{name} must be >= 0, got {getattr(self, name)!r}")


def _survive(Z, F, N, rng):
    """The N best rows of (Z, F), best first: whole fronts, the last one that fits only partly cut
    by `crowding_truncate` (one row at a time, crowding recomputed after each, which spreads the
    survivors more evenly than Deb's one-shot cut); sorted by (front, crowding distance descending, random).
    Returns Z, F and the rows' crowding distances (within their fronts). One kernel call
    (`cell.moo._jit.survive`: ranking, cut, crowding and order); the random keys drawn here."""
    from cell.moo._jit import survive

    keep, cd = survive(np.ascontiguousarray(F), N, rng.random(N))
    return Z[keep], F[keep], cd


def _generation(Z, F, N, extra, reps, pool_size, pm, dead, weights, box, options, held):
    """One generation but the evaluation: the survivors of (Z, F) (`_survive`), then N children of
    them (unit cube). Returns the survivors followed by the children (2N, n_var), the survivors'
    objectives (N, n_obj), the children decoded (N, n_var, `box` = (xl, span, xu)) and the fraction
    of duplicates in the first batch (0.0 without duplicate elimination).

    The mating pool is `pool_size` winners of binary tournaments, as pymoo's NSGA-II: the one that
    dominates the other, else the larger crowding distance, else the better ranked (the lower
    index). Comparing by dominance rather than by front lets the ends of later fronts (+inf
    crowding) breed, which keeps the population spread where front 0 is short. Contestants come
    from `reps` >= 2·pool_size / N random permutations of the survivors, so every member takes
    part in the same number of tournaments (give or take one).
    The pool's members are paired in the order of random permutations of the pool, so each
    parents as many children as the others (give or take one pair), as pymoo pairs its tournament
    winners; the pairs are crossed (SBX) and the children mutated (polynomial); the `dead`
    variables are set to 0. With `eliminate_duplicates` (pymoo's duplicate elimination), N + extra
    children are made at once and the first N that repeat neither a parent nor an earlier child kept,
    so one batch usually does; a short batch is topped up (at most 10 more batches, then
    duplicates are let through). Copies are found among rows of equal projection on `weights`.
    One kernel call (`cell.moo._jit.generation`), drawing from the run's generator (held in `held`,
    `cell.moo._jit.hold`) as `_survive`, `sbx` and `polynomial_mutation` do.
    """
    from cell.moo._jit import generation

    return generation(Z, np.ascontiguousarray(F), N, extra, options.eliminate_duplicates, reps, pool_size, pm,
                      *map(float, (options.eta_c, options.crossover, options.crossover_var, options.eta_m)), dead,
                      weights, *box, held)


def _weights(d: int) -> np.ndarray:
    return 1.0 + np.modf(np.arange(1, d + 1) * 0.6180339887498949)[0]


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: NSGA2Options):
    """Population of `pop_size` for `n_iter` generations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the final population's (X, F); `minimize` keeps its
    non-dominated rows.
    """
    from cell.moo._jit import decode, hold

    xl, xu = problem.xl, problem.xu
    span = xu - xl
    dead = np.flatnonzero(span <= 0)  # fixed variables: z = 0
    N, d = pop_size, problem.n_var
    pm = float(min(0.5, 1.0 / d) if options.mutation is None else options.mutation)
    pool_size = max(2, int(round(options.selection * N)))
    weights = _weights(d)
    reps = -(-2 * pool_size // N)
    Z = rng.random((N, d))
    Z[:, dead] = 0.0
    F = problem.evaluate(decode(Z, xl, span, xu))
    extra = N // 4
    held = hold(rng)
    for _ in range(1, n_iter):
        Z, F, X, rate = _generation(Z, F, N, extra, reps, pool_size, pm, dead, weights, (xl, span, xu), options, held)
        extra = max(N // 10, int(2.5 * rate * N) + 2)  # oversample by the duplicate rate just seen
        F = np.concatenate([F, problem.evaluate(X)])
    Z, F, _ = _survive(Z, F, N, rng)
    keep = non_dominated(F)
    return decode(Z[keep], xl, span, xu), F[keep]
