"""NSGA-II (Deb, Pratap, Agarwal & Meyarivan 2002).

Each generation: a mating pool of `selection` × pop_size parents is chosen by binary tournaments
(lower front first, then larger crowding distance); pop_size children are made from random pairs
of the pool by SBX crossover (probability `crossover`, index `eta_c`) and polynomial mutation
(per-variable probability `mutation`, index `eta_m`); parents and children are merged and the
next population is filled front by front (fast non-dominated sorting), the last front that fits
only partly being cut by crowding distance.

The defaults are those of Deb's codes and pymoo (every member in a tournament, `selection=1`;
per-variable mutation 1/n_var, at most 1/2, `mutation=None`; crossover 0.9, η_c = 15, η_m = 20).
The article's settings are selection 50 % and mutation 1 %: `selection=0.5, mutation=0.01`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.operators import polynomial_mutation, sbx
from cell.moo.pareto import _non_dominated, _rank_finite, crowding_distance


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
    finite = np.isfinite(F).all(axis=1)
    if finite.all():
        return _rank_finite(F, n_needed)
    rank = np.empty(len(F), dtype=np.int64)
    offset = 0
    if finite.any():
        rank[finite] = _rank_finite(F[finite], n_needed)
        offset = int(rank[finite].max()) + 1
    rank[~finite] = _rank_finite(F[~finite]) + offset
    return rank


def _survive(X, F, N):
    """Keep N of the rows: whole fronts, the last one cut by crowding; returns X, F, rank, crowding."""
    rank = _rank(F, N)
    order = np.argsort(rank, kind="stable")
    last = rank[order[N - 1]]
    pool = rank <= last
    cd = np.zeros(len(F))
    G = F if np.isfinite(F.sum()) else np.where(np.isfinite(F), F, 0.0)
    cd[pool] = _crowding_2d(G[pool], rank[pool]) if F.shape[1] == 2 else crowding_distance(G[pool], rank[pool])
    keep = np.lexsort((-cd, rank))[:N]
    return X[keep], F[keep], rank[keep], cd[keep]


def _crowding_2d(F: np.ndarray, groups: np.ndarray) -> np.ndarray:
    """`crowding_distance` for two objectives and groups that are fronts: one sort serves both
    objectives, since along a front f2 falls as f1 rises."""
    n = len(F)
    order = np.lexsort((-F[:, 1], F[:, 0], groups))
    S, g = F[order], groups[order]
    edge = np.ones(n, dtype=bool)
    edge[1:-1] = (g[2:] != g[1:-1]) | (g[:-2] != g[1:-1])
    start = np.ones(n, dtype=bool)
    start[1:] = g[1:] != g[:-1]
    first = np.flatnonzero(start)
    last = np.append(first[1:], n) - 1
    gid = np.cumsum(start) - 1
    span = np.abs(S[last] - S[first])[gid]
    span[span <= 0] = np.inf  # an objective without range adds nothing
    cd = np.zeros(n)
    cd[1:-1] = (np.abs(S[2:] - S[:-2]) / span[1:-1]).sum(axis=1)
    cd[edge] = np.inf
    out = np.empty(n)
    out[order] = cd
    return out


def _tournament(rank, cd, size, rng):
    """`size` winners of binary tournaments: lower rank, then larger crowding, then the first drawn.

    Contestants are drawn from concatenated random permutations, so every member takes part in the
    same number of tournaments (give or take one).
    """
    n = len(rank)
    reps = -(-2 * size // n)
    ab = rng.permuted(np.broadcast_to(np.arange(n), (reps, n)), axis=1).ravel()[: 2 * size]
    a, b = ab[:size], ab[size:]
    a_wins = (rank[a] < rank[b]) | ((rank[a] == rank[b]) & (cd[a] >= cd[b]))
    return np.where(a_wins, a, b)


def _offspring(X, rank, cd, n, pool_size, pm, xl, xu, options, rng):
    """n children: tournament pool, random distinct pairs from it, SBX, polynomial mutation."""
    pool = _tournament(rank, cd, pool_size, rng)
    n_pairs = (n + 1) // 2
    i = rng.integers(0, pool_size, n_pairs)
    j = (i + rng.integers(1, pool_size, n_pairs)) % pool_size  # another place in the pool
    A, B = sbx(X[pool[i]], X[pool[j]], xl, xu, options.eta_c, options.crossover, options.crossover_var, rng)
    Y = np.concatenate([A, B])[:n]
    return polynomial_mutation(Y, xl, xu, options.eta_m, pm, rng)


def _unique_offspring(X, rank, cd, N, pool_size, pm, xl, xu, options, rng, extra):
    """N children none of which repeats a parent or another child (pymoo's duplicate elimination).

    `extra` more are made at once and the first N distinct ones kept, so one batch usually does;
    a short batch is topped up (at most 10 more batches, then duplicates are let through).
    Returns the children and the fraction of duplicates in the first batch.
    """
    Y = _offspring(X, rank, cd, N + extra, pool_size, pm, xl, xu, options, rng)
    dup = _duplicates(X, Y)
    good = Y[~dup]
    tries = 0
    while len(good) < N and tries < 10:
        more = _offspring(X, rank, cd, 2 * (N - len(good)) + 2, pool_size, pm, xl, xu, options, rng)
        Z = np.concatenate([good, more])
        good = Z[~_duplicates(X, Z)]
        tries += 1
    if len(good) < N:
        good = np.concatenate([good, Y[dup][: N - len(good)]])
    return good[:N], float(dup.mean())


def _duplicates(X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Rows of Y equal to a row of X or to an earlier row of Y.

    Rows are sorted by a fixed projection; equal rows have equal keys and so sit next to each other
    (a run of equal keys with different rows in between could hide a copy: harmless).
    """
    Z = np.concatenate([X, Y])
    key = Z @ _weights(Z.shape[1])
    order = np.argsort(key, kind="stable")  # stable: among equal rows, parents (earlier) first
    S = Z[order]
    same = np.zeros(len(Z), dtype=bool)
    same[1:] = (S[1:] == S[:-1]).all(axis=1)
    dup = np.zeros(len(Z), dtype=bool)
    dup[order[same]] = True
    return dup[len(X):]


def _weights(d: int) -> np.ndarray:
    return 1.0 + np.modf(np.arange(1, d + 1) * 0.6180339887498949)[0]


def run(problem, pop_size: int, n_iter: int, rng: np.random.Generator, options: NSGA2Options):
    """Population of `pop_size` for `n_iter` generations (the first is the random initialisation).

    problem : a `Checked` problem. Returns the final population's (X, F); `minimize` keeps its
    non-dominated rows.
    """
    xl, xu = problem.xl, problem.xu
    N, d = pop_size, problem.n_var
    pm = min(0.5, 1.0 / d) if options.mutation is None else options.mutation
    pool_size = max(2, int(round(options.selection * N)))

    X = xl + rng.random((N, d)) * (xu - xl)
    F = problem.evaluate(X)
    X, F, rank, cd = _survive(X, F, N)
    extra = N // 4
    for _ in range(1, n_iter):
        if options.eliminate_duplicates:
            Y, rate = _unique_offspring(X, rank, cd, N, pool_size, pm, xl, xu, options, rng, extra)
            extra = max(N // 10, int(2.5 * rate * N) + 2)  # oversample by the duplicate rate just seen
        else:
            Y = _offspring(X, rank, cd, N, pool_size, pm, xl, xu, options, rng)
        FY = problem.evaluate(Y)
        X, F, rank, cd = _survive(np.concatenate([X, Y]), np.concatenate([F, FY]), N)
    keep = _non_dominated(F)
    return X[keep], F[keep]
