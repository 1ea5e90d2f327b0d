"""NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002).

Each generation: a mating pool of `selection` × pop_size parents is chosen by binary tournaments
(lower front first, then larger crowding distance); pop_size children are made from random pairs
of the pool by SBX crossover (probability `crossover`, index `eta_c`) and polynomial mutation
(per-variable probability `mutation`, index `eta_m`); parents and children are merged and the
next population is filled front by front (fast non-dominated sorting), the last front that fits
only partly being cut by crowding distance.

The variables are handled scaled to the unit cube, z = (x − xl) / (xu − xl) (the operators are
affine-equivariant per variable, see `cell.moo.operators`), and the population is kept sorted by
(front, crowding distance descending), so a tournament's winner is the lower index.

The defaults are those of Deb's codes and pymoo (every member in a tournament, `selection=1`;
per-variable mutation 1/n_var, at most 1/2, `mutation=None`; crossover 0.9, η_c = 15, η_m = 20).
The article's settings are selection 50 % and mutation 1 %: `selection=0.5, mutation=0.01`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.operators import polynomial_mutation, sbx
from cell.moo.pareto import _non_dominated, _rank_2d_sorted, _rank_finite, crowding_distance


@dataclass(frozen=True)
class NSGA2Options:
    """Options of `minimize(..., algorithm="nsga2")`.

    selection : fraction of the population put in the mating pool by binary tournament, (0, 1].
    mutation : per-variable mutation probability (None: 1/n_var). crossover : per-pair SBX probability.
    crossover_var : per-variable SBX probability in a crossed pair. eta_c, eta_m : distribution indices.
    eliminate_duplicates : children identical to a population member or to an earlier child are
        made again (up to 10 attempts) before they are evaluated, as pymoo does.
    """

    selection: float = 1.0
    mutation: float | None = None
    crossover: float = 0.9
    crossover_var: float = 0.5
    eta_c: float = 15.0
    eta_m: float = 20.0
    eliminate_duplicates: bool = True

    def __post_init__(self):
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


def _rank(F: np.ndarray, n_needed: int | None = None) -> np.ndarray:
    """Front index of each row, +inf rows after finite ones; with `n_needed`, fronts are peeled only
    until that many rows are ranked (the rest get a rank past the last one peeled)."""
    if np.isfinite(F.sum()):
        return _rank_finite(F, n_needed)
    finite = np.isfinite(F).all(axis=1)
    rank = np.empty(len(F), dtype=np.int64)
    offset = 0
    if finite.any():
        rank[finite] = _rank_finite(F[finite], n_needed)
        offset = int(rank[finite].max()) + 1
    rank[~finite] = _rank_finite(F[~finite]) + offset
    return rank


def _survive(Z, F, N):
    """The N best rows of (Z, F), best first: whole fronts, the last one cut by crowding distance,
    sorted by (front, crowding distance descending)."""
    if F.shape[1] == 2 and np.isfinite(F.sum()):
        order, rank = _rank_2d_sorted(F, N)  # rows by f1, so by f1 within each front too
        by_front = np.argsort(rank, kind="stable")
        g = rank[by_front]
        m = np.searchsorted(g, g[N - 1], side="right")  # the fronts up to the one holding the N-th
        pool, g = order[by_front[:m]], g[:m]
        cd = _crowding_sorted_2d(F[pool], g)
    else:
        rank = _rank(F, N)
        last = np.partition(rank, N - 1)[N - 1]
        pool = np.flatnonzero(rank <= last)
        G, g = F[pool], rank[pool]
        if not np.isfinite(G.sum()):
            G = np.where(np.isfinite(G), G, 0.0)
        cd = crowding_distance(G, g)
    key = g + 0.5 / (1.0 + cd)  # the front, then within [front, front + 1/2) falling with crowding
    keep = pool[np.argsort(key, kind="stable")[:N]]
    return Z[keep], F[keep]


def _crowding_sorted_2d(S: np.ndarray, g: np.ndarray) -> np.ndarray:
    """`crowding_distance` of two-objective rows S sorted by (front g, f1): one order serves both
    objectives, since along a front f2 falls as f1 rises (equal f1 in a front means equal points)."""
    n = len(S)
    new = g[1:] != g[:-1]
    change = np.flatnonzero(new)
    bounds = np.empty(change.size + 2, dtype=np.intp)  # first row of each front, then n
    bounds[0], bounds[-1] = 0, n
    np.add(change, 1, out=bounds[1:-1])
    first, last = bounds[:-1], bounds[1:] - 1
    span = np.abs(S[last] - S[first])
    span[span <= 0] = np.inf  # an objective without range adds nothing
    gap = np.abs(S[2:] - S[:-2])
    gap /= span.take(np.cumsum(new[:-1]), axis=0)  # the span of each inner row's front
    cd = np.empty(n)
    np.add(gap[:, 0], gap[:, 1], out=cd[1:-1])
    cd[first] = cd[last] = np.inf  # each front's ends
    return cd


def _offspring(Z, n, reps, pool_size, pm, options, rng):
    """n children (unit cube) of the population Z, sorted best first.

    The mating pool is `pool_size` winners of binary tournaments (the lower index wins);
    contestants come from `reps` >= 2·pool_size / len(Z) random permutations of the population, so
    every member takes part in the same number of tournaments (give or take one).
    Random distinct pairs of the pool are crossed (SBX) and the children mutated (polynomial).
    """
    ab = rng.random((reps, len(Z))).argsort(axis=1).ravel()
    pool = np.minimum(ab[:pool_size], ab[pool_size: 2 * pool_size])
    n_pairs = (n + 1) // 2
    r = rng.random((2, n_pairs))
    i = (r[0] * pool_size).astype(np.intp)
    j = i + 1 + (r[1] * (pool_size - 1)).astype(np.intp)  # another place in the pool
    j %= pool_size
    Y = sbx(Z[pool[i]], Z[pool[j]], options.eta_c, options.crossover, options.crossover_var, rng)
    polynomial_mutation(Y, options.eta_m, pm, rng)
    return Y[:n]


def _unique_offspring(Z, N, make, extra, weights):
    """N children none of which repeats a parent or another child (pymoo's duplicate elimination).

    make(n) makes n children. `extra` more are made at once and the first N distinct ones kept, so
    one batch usually does; a short batch is topped up (at most 10 more batches, then duplicates
    are let through). Returns the children and the fraction of duplicates in the first batch.
    """
    Y = make(N + extra)
    dup = _duplicates(Z, Y, weights)
    if not dup.any():
        return Y[:N], 0.0
    good = Y[~dup]
    tries = 0
    while len(good) < N and tries < 10:
        more = np.concatenate([good, make(2 * (N - len(good)) + 2)])
        good = more[~_duplicates(Z, more, weights)]
        tries += 1
    if len(good) < N:
        good = np.concatenate([good, Y[dup][: N - len(good)]])
    return good[:N], np.count_nonzero(dup) / len(dup)


def _duplicates(X: np.ndarray, Y: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """Rows of Y equal to a row of X or to an earlier row of Y.

    Rows are sorted by their projection on `weights` ((n_var,), from `_weights`); equal rows have
    equal keys and so sit next to each other (a run of equal keys with different rows in between
    could hide a copy: harmless). Only rows whose key repeats are compared in full.
    """
    Z = np.concatenate([X, Y])
    key = Z @ weights
    order = np.argsort(key, kind="stable")  # stable: among equal rows, parents (earlier) first
    k = key[order]
    same = np.flatnonzero(k[1:] == k[:-1])
    dup = np.zeros(len(Z), dtype=bool)
    if same.size:
        a, b = order[same], order[same + 1]
        dup[b[(Z[a] == Z[b]).all(axis=1)]] = True
    return dup[len(X):]


def _weights(d: int) -> np.ndarray:
    return 1.0 + np.modf(np.arange(1, d + 1) * 0.6180339887498949)[0]


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: NSGA2Options):
    """Population of `pop_size` for `n_iter` generations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the final population's (X, F); `minimize` keeps its
    non-dominated rows.
    """
    xl, xu = problem.xl, problem.xu
    span = xu - xl
    dead = np.flatnonzero(span <= 0)  # fixed variables: z = 0
    N, d = pop_size, problem.n_var
    pm = min(0.5, 1.0 / d) if options.mutation is None else options.mutation
    pool_size = max(2, int(round(options.selection * N)))
    weights = _weights(d)
    reps = -(-2 * pool_size // N)

    def make(n):
        Y = _offspring(Z, n, reps, pool_size, pm, options, rng)
        if dead.size:
            Y[:, dead] = 0.0
        return Y

    def decode(Z):
        X = Z * span
        X += xl
        return np.minimum(X, xu, out=X)  # xl + 1·(xu − xl) may round past xu

    Z = rng.random((N, d))
    Z[:, dead] = 0.0
    F = problem.evaluate(decode(Z))
    Z, F = _survive(Z, F, N)
    extra = N // 4
    for _ in range(1, n_iter):
        if options.eliminate_duplicates:
            Y, rate = _unique_offspring(Z, N, make, extra, weights)
            extra = max(N // 10, int(2.5 * rate * N) + 2)  # oversample by the duplicate rate just seen
        else:
            Y = make(N)
        FY = problem.evaluate(decode(Y))
        Z, F = _survive(np.concatenate([Z, Y]), np.concatenate([F, FY]), N)
    keep = _non_dominated(F)
    return decode(Z[keep]), F[keep]
