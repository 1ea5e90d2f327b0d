"""Pareto dominance: non-dominated filtering, non-dominated sorting (rank), crowding distance.

Every objective is minimised. Point a dominates b when a <= b in every objective and a < b in at
least one; identical points do not dominate each other. A row holding `+inf` is a degenerate,
infinitely bad point: it is dominated by every all-finite row (whatever its other entries), and
such rows are compared with one another only when no finite row exists. NaN and `-inf` are errors.

The functions take `F : (n, n_obj) float` and are exact for any n: two objectives are sorted and
peeled here (O(n log n) per front); three or more go to moocore's C implementations
(`is_nondominated`, `pareto_rank`), 70–700× faster than numpy pairwise comparisons on 200–5000
points and without their n² memory.
"""

from __future__ import annotations

import moocore
import numpy as np

from cell.errors import InputError


def _as_objectives(F, name: str = "F") -> np.ndarray:
    F = np.asarray(F, dtype=float)
    if F.ndim == 1:
        F = F[:, None]
    if F.ndim != 2:
        raise InputError(f"{name} must be an (n, n_obj) array of objective values, got shape {F.shape}")
    if np.isnan(F).any():
        row = int(np.flatnonzero(np.isnan(F).any(axis=1))[0])
        raise InputError(f"{name} holds NaN (first in row {row}); objectives must be numbers or +inf")
    if np.isneginf(F).any():
        row = int(np.flatnonzero(np.isneginf(F).any(axis=1))[0])
        raise InputError(f"{name} holds -inf (first in row {row}); objectives must be finite or +inf")
    return F


def _nd_finite(F: np.ndarray) -> np.ndarray:
    """Non-dominated mask of a (n, m) array under plain dominance (inf compares as a number)."""
    n, m = F.shape
    if n <= 1:
        return np.ones(n, dtype=bool)
    if m == 1:
        return F[:, 0] == F[:, 0].min()
    if m == 2:
        order = np.lexsort((F[:, 1], F[:, 0]))  # by f1, then f2
        S = F[order]
        first = np.ones(n, dtype=bool)  # first of each run of identical rows
        first[1:] = (S[1:] != S[:-1]).any(axis=1)
        U = S[first]
        prev_min = np.empty(len(U))
        prev_min[0] = np.inf
        if len(U) > 1:
            prev_min[1:] = np.minimum.accumulate(U[:-1, 1])
        keep_u = U[:, 1] < prev_min  # rows are unique, so an equal f2 earlier means dominated
        keep_u[0] = True  # the first in (f1, f2) order is never dominated (even if f2 is +inf)
        keep_sorted = keep_u[np.cumsum(first) - 1]
        mask = np.empty(n, dtype=bool)
        mask[order] = keep_sorted
        return mask
    return moocore.is_nondominated(F, keep_weakly=True)


def _nd_unique(F: np.ndarray) -> np.ndarray:
    """Indices of the non-dominated rows of F keeping one copy of identical rows (the first).

    For two objectives the indices come sorted by f1 (so by f2 descending).
    """
    n, m = F.shape
    if m == 2 and n > 1 and np.isfinite(F.sum()):
        order = np.lexsort((F[:, 1], F[:, 0]))
        S = F[order]
        first = np.ones(n, dtype=bool)
        first[1:] = (S[1:, 0] != S[:-1, 0]) | (S[1:, 1] != S[:-1, 1])
        U1 = S[first, 1]
        prev_min = np.empty(len(U1))
        prev_min[0] = np.inf
        np.minimum.accumulate(U1[:-1], out=prev_min[1:])
        return order[first][U1 < prev_min]
    idx = np.flatnonzero(_non_dominated(F))
    G = F[idx]
    order = np.lexsort(G.T[::-1])
    S = G[order]
    dup = np.zeros(len(G), dtype=bool)
    dup[1:] = (S[1:] == S[:-1]).all(axis=1)
    return idx[np.sort(order[~dup])] if dup.any() else idx


def non_dominated(F) -> np.ndarray:
    """Mask of the non-dominated rows of `F`.

    F : (n, n_obj) float (a 1-D array is one objective). Returns (n,) bool, True where no other row
    dominates the row. Identical rows are all kept. Rows holding +inf are kept only if every row
    holds +inf. Raises `InputError` on NaN or -inf.
    """
    F = _as_objectives(F)
    return _non_dominated(F)


def _non_dominated(F: np.ndarray) -> np.ndarray:
    finite = np.isfinite(F).all(axis=1)
    if finite.all():
        return _nd_finite(F)
    mask = np.zeros(len(F), dtype=bool)
    if finite.any():
        mask[finite] = _nd_finite(F[finite])
    else:
        mask[:] = _nd_finite(F)
    return mask


def _rank_2d(F: np.ndarray, n_needed: int | None = None) -> np.ndarray:
    """Fronts of a finite two-objective F by peeling one sorted copy (no re-sorting per front)."""
    order, rank_sorted = _rank_2d_sorted(F, n_needed)
    rank = np.empty(len(F), dtype=np.int64)
    rank[order] = rank_sorted
    return rank


def _rank_2d_sorted(F: np.ndarray, n_needed: int | None = None) -> tuple[np.ndarray, np.ndarray]:
    """`_rank_2d` in sorted form: `order` sorting F by (f1, f2), and the rank of each row of F[order]."""
    f1, f2 = F[:, 0], F[:, 1]
    order = np.lexsort((f2, f1))
    f1, f2 = f1.take(order), f2.take(order)
    first = np.empty(len(F), dtype=bool)
    first[0] = True
    np.not_equal(f1[1:], f1[:-1], out=first[1:])
    first[1:] |= f2[1:] != f2[:-1]
    unique = bool(first.all())
    group = None if unique else np.cumsum(first) - 1  # identical rows share a rank
    if not unique:
        f2 = f2[first]
    counts = None if unique else np.bincount(group)
    rank_u = np.empty(len(f2), dtype=np.int64)
    remaining = np.arange(len(f2))
    k, done = 0, 0
    while remaining.size:
        if n_needed is not None and done >= n_needed:
            rank_u[remaining] = k
            break
        g = f2[remaining]
        low = np.minimum.accumulate(g)
        nd = np.empty(len(g), dtype=bool)
        nd[0] = True
        np.less(g[1:], low[:-1], out=nd[1:])
        front = remaining[nd]
        rank_u[front] = k
        if n_needed is not None:
            done += len(front) if unique else int(counts[front].sum())
        remaining = remaining[~nd]
        k += 1
    return order, (rank_u if unique else rank_u[group])


def _rank_finite(F: np.ndarray, n_needed: int | None = None) -> np.ndarray:
    """Front index of each row of a finite F; with `n_needed`, peeling may stop once that many rows
    are ranked, the rest getting the next index."""
    n = len(F)
    if F.shape[1] == 2 and n > 1:
        return _rank_2d(F, n_needed)
    if n == 0:
        return np.zeros(0, dtype=np.int64)
    if F.shape[1] == 1:
        return np.unique(F[:, 0], return_inverse=True)[1].astype(np.int64)
    return np.asarray(moocore.pareto_rank(F), dtype=np.int64)


def non_dominated_rank(F) -> np.ndarray:
    """Non-dominated sorting: the index of each row's front (0 = the non-dominated set).

    F : (n, n_obj) float. Returns (n,) int64. Front k+1 is the non-dominated set once fronts 0..k
    are removed. Rows holding +inf come after every finite row (their fronts are numbered on from
    the last finite one). Raises `InputError` on NaN or -inf.
    """
    F = _as_objectives(F)
    return _non_dominated_rank(F)


def _non_dominated_rank(F: np.ndarray) -> np.ndarray:
    finite = np.isfinite(F).all(axis=1)
    if finite.all():
        return _rank_finite(F)
    rank = np.empty(len(F), dtype=np.int64)
    offset = 0
    if finite.any():
        rank[finite] = _rank_finite(F[finite])
        offset = int(rank[finite].max()) + 1
    rank[~finite] = _rank_finite(F[~finite]) + offset
    return rank


def crowding_distance(F, groups=None) -> np.ndarray:
    """Crowding distance of Deb et al. (2002), computed within each group (front) separately.

    F : (n, n_obj) float, finite. groups : (n,) int labels (e.g. ranks) or None (one group).
    Returns (n,) float: for each objective, the gap between a point's two neighbours in that
    objective divided by the group's range in it, summed over objectives; the first and last point
    of a group in any objective (and every point of a group of ≤ 2) get +inf. An objective with
    zero range in a group adds nothing.
    """
    F = np.asarray(F, dtype=float)
    n, m = F.shape
    groups = np.zeros(n, dtype=np.int64) if groups is None else np.asarray(groups)
    dist = np.zeros(n)
    if n == 0:
        return dist
    for j in range(m):
        order = np.lexsort((F[:, j], groups))
        g = groups[order]
        f = F[order, j]
        start = np.ones(n, dtype=bool)
        start[1:] = g[1:] != g[:-1]
        end = np.ones(n, dtype=bool)
        end[:-1] = g[1:] != g[:-1]
        # group ranges: last minus first value of each group, spread to members
        gid = np.cumsum(start) - 1
        lo = f[start][gid]
        hi = f[end][gid]
        span = hi - lo
        gap = np.zeros(n)
        inner = ~(start | end)
        idx = np.flatnonzero(inner)
        gap[idx] = f[idx + 1] - f[idx - 1]
        with np.errstate(invalid="ignore", divide="ignore"):
            contrib = np.where(span > 0, gap / np.where(span > 0, span, 1.0), 0.0)
        contrib[start | end] = np.inf
        dist[order] += contrib
    return dist
