"""The grid archive's update as compiled kernels (numba): `GridArchive.update` in two calls.

`unique_front` is the unique non-dominated filter of the archive's members and the new points
(`cell.moo.dominance.unique_non_dominated`'s set, without moocore: the members are already
mutually non-dominated, so they are never compared with one another); `settle` computes the
members' hypercubes and the leaders' cumulative roulette weights, after the grid's truncation
(water-filling, its ties drawn by the caller) when the set overflows. The crowding truncation is
`cell.moo._jit.truncate`, called by the archive between the two: numba's cache does not notice
changes in another file's kernels, so calling it from here would keep a stale copy of a rule that
still changes. The exceptions are `cell.moo._jit.argsort` and `lex_order`, whose results are
pinned (numpy's stable argsort; the lexicographic order, ties by index): a stale copy could only be
slower; after changing either, clear `cell/moo/__pycache__/_jit_archive.*`. Imported lazily, as
`cell.moo._jit`; the arithmetic is the numpy code's, in its order (no fastmath): results are
bit-identical to it.
"""

from __future__ import annotations

import numba
import numpy as np

from cell.moo._jit import argsort, lex_order


@numba.njit(cache=True)
def unique_front(F, n_old):  # pragma: no cover - compiled
    """Indices (k,) ascending of the non-dominated rows of F (n, m) with one copy (the first) of
    identical rows, and the first row holding NaN or -inf (-1 if none; the indices are then empty).

    As `cell.moo.dominance`: rows holding +inf take part only when every row does. The rows are
    taken in lexicographic order (ties by index), where no row is dominated by a later one, and
    kept when no earlier one weakly dominates them: in two objectives when f2 is below every
    earlier f2, in three by a staircase of the kept rows' (f2, f3), in more by comparing with the
    kept rows, except that rows 0..n_old−1, which must be mutually non-dominated and distinct (an
    archive's members), are not compared with one another.
    """
    n, m = F.shape
    finite = np.ones(n, dtype=np.bool_)
    n_finite = 0
    for i in range(n):
        for j in range(m):
            f = F[i, j]
            if np.isnan(f) or f == -np.inf:
                return np.empty(0, dtype=np.int64), i
            if f == np.inf:
                finite[i] = False
        n_finite += finite[i]
    if n == 0:
        return np.empty(0, dtype=np.int64), -1
    rows = np.flatnonzero(finite) if 0 < n_finite < n else np.arange(n)
    order = lex_order(F, rows)
    kept = np.zeros(n, dtype=np.bool_)
    if m == 1:
        kept[order[0]] = True
    elif m == 2:
        low = np.inf
        for p in range(order.size):
            r = order[p]
            if p == 0 or F[r, 1] < low:
                kept[r] = True
                low = F[r, 1]
    elif m == 3:
        _staircase_filter(F, order, kept)
    else:
        K = np.empty((order.size, m))  # the kept rows, new ones from the top, old from the bottom
        n_new = 0
        n_kept_old = 0
        for p in range(order.size):
            r = order[p]
            bottom = order.size - n_kept_old
            if r >= n_old and _weakly_dominated(F, r, K, bottom, order.size):
                continue
            if _weakly_dominated(F, r, K, 0, n_new):
                continue
            kept[r] = True
            if r >= n_old:
                K[n_new] = F[r]
                n_new += 1
            else:
                n_kept_old += 1
                K[order.size - n_kept_old] = F[r]
    return np.flatnonzero(kept), -1


@numba.njit(cache=True)
def _staircase_filter(F, order, kept):  # pragma: no cover - compiled
    """Three objectives: mark in `kept` the rows of `order` (lexicographic) that no earlier row
    weakly dominates. The kept rows' (f2, f3) are held as a staircase, f2 rising and f3 falling
    (points another one weakly dominates in (f2, f3) dropped): a row is weakly dominated when the
    step with the largest f2 <= its f2 has f3 <= its f3 (Kung, Luccio & Preparata 1975)."""
    s2 = np.empty(order.size)
    s3 = np.empty(order.size)
    size = 0
    for p in range(order.size):
        r = order[p]
        a = F[r, 1]
        b = F[r, 2]
        lo, hi = 0, size  # lo: the first step with f2 > a
        while lo < hi:
            mid = (lo + hi) >> 1
            if s2[mid] > a:
                hi = mid
            else:
                lo = mid + 1
        if lo > 0 and s3[lo - 1] <= b:
            continue
        kept[r] = True
        start = lo - 1 if lo > 0 and s2[lo - 1] == a else lo  # steps r dominates: start..end−1
        end = lo
        while end < size and s3[end] >= b:
            end += 1
        if end == start:  # a new step: those after it move up one
            for q in range(size, start, -1):
                s2[q] = s2[q - 1]
                s3[q] = s3[q - 1]
            size += 1
        elif end > start + 1:  # steps gone: those after them move down
            for q in range(end, size):
                s2[q - (end - start) + 1] = s2[q]
                s3[q - (end - start) + 1] = s3[q]
            size -= end - start - 1
        s2[start] = a
        s3[start] = b


@numba.njit(cache=True, inline="always")
def _weakly_dominated(F, r, K, lo, hi):  # pragma: no cover - compiled
    """Some row of K[lo:hi] <= F[r] in every objective but the first (the rows of K come before r
    lexicographically, so their first objectives are no higher)."""
    m = F.shape[1]
    for q in range(lo, hi):
        weak = True
        for j in range(1, m):
            if K[q, j] > F[r, j]:
                weak = False
                break
        if weak:
            return True
    return False


@numba.njit(cache=True)
def merge_front(F_old, F_new):  # pragma: no cover - compiled
    """`unique_front` of the archive's objectives F_old (n_old, m) followed by the new F_new:
    the indices kept (into the rows of both, in that order), their objectives, the first bad row."""
    n_old = F_old.shape[0]
    F = np.empty((n_old + F_new.shape[0], F_new.shape[1]))
    F[:n_old] = F_old
    F[n_old:] = F_new
    keep, bad = unique_front(F, n_old)
    return keep, F[keep], bad


@numba.njit(cache=True)
def settle(F, keep, alive, capacity, tie, n_div, inflation, pressure):  # pragma: no cover - compiled
    """The archive's new members from the filtered rows `keep` (k,) and their objectives F (k, m)
    (`merge_front`): the rows `alive` (k,) bool (empty: all) of the crowding truncation, or the
    grid's truncation to `capacity` (`_grid_truncate`, `tie` (2, k) its random draws; none when k
    <= capacity). Returns the rows kept (ascending, into the rows `merge_front` numbered), their
    objectives, their hypercubes on the grid of the set before the grid's truncation
    (`grid_cells`) and the leaders' cumulative roulette weights (a member's weight
    1/count^(pressure + 1), count its cell's members).
    """
    if alive.size:
        F = F[alive]
        keep = keep[alive]
    cells = grid_cells(F, n_div, inflation)
    if F.shape[0] > capacity:
        kept = _grid_truncate(cells, F.shape[0] - capacity, tie)
        F = F[kept]
        keep = keep[kept]
        cells = cells[kept]  # the grid of the full set, until the next update
    return keep, F, cells, _roulette(cells, pressure)


@numba.njit(cache=True)
def gather(A, B, rows):  # pragma: no cover - compiled
    """The rows `rows` (k,) of A (a, d) stacked over B (b, d), without the stack: (k, d)."""
    a = A.shape[0]
    out = np.empty((rows.size, B.shape[1]), dtype=B.dtype)
    for p in range(rows.size):
        r = rows[p]
        out[p] = A[r] if r < a else B[r - a]
    return out


@numba.njit(cache=True)
def grid_cells(F, n_div, inflation):  # pragma: no cover - compiled
    """(k,) int64 hypercube of each row of F (k, m) on the grid over its extent (adaptive), `n_div` intervals
    per objective widened by `inflation` × the range each side (a zero range counts as 1); the
    extent of the all-finite rows (0 if none), +inf entries in its top interval."""
    k, m = F.shape
    lo = np.zeros(m)
    hi = np.zeros(m)
    any_finite = False
    for i in range(k):
        ok = True
        for j in range(m):
            if F[i, j] == np.inf:
                ok = False
        if ok:
            for j in range(m):
                f = F[i, j]
                if not any_finite or f < lo[j]:
                    lo[j] = f
                if not any_finite or f > hi[j]:
                    hi[j] = f
            any_finite = True
    cells = np.zeros(k, dtype=np.int64)
    for j in range(m):
        span = hi[j] - lo[j]
        if span <= 0:
            span = 1.0
        scale = n_div / (span * (1.0 + 2.0 * inflation))
        base = lo[j] - inflation * span
        for i in range(k):
            f = F[i, j] if F[i, j] != np.inf else hi[j]
            idx = min(np.int64((f - base) * scale), n_div - 1)
            cells[i] = cells[i] * n_div + idx
    return cells


@numba.njit(cache=True)
def _dense(cells):  # pragma: no cover - compiled
    """Hypercubes renumbered 0, 1, ... in their order when one is ≥ 2^16."""
    if cells.max() < 1 << 16:
        return cells
    order = argsort(cells)
    out = np.empty_like(cells)
    rank = -1
    for p in range(cells.size):
        if p == 0 or cells[order[p]] != cells[order[p - 1]]:
            rank += 1
        out[order[p]] = rank
    return out


@numba.njit(cache=True)
def _grid_truncate(cells, excess, tie):  # pragma: no cover - compiled
    """The grid's truncation: the indices kept (ascending) after removing `excess` members from
    the most crowded cells first. Water-filling: a member's key is its cell's count minus its
    place in the cell (the members in random order, tie[0]), so removing the largest keys first
    always takes from a currently fullest cell; ties among equal keys at random (tie[1])."""
    k = cells.size
    c0 = _dense(cells)
    order = argsort(c0 + tie[0])
    c = c0[order]
    count = np.bincount(c)
    start = np.cumsum(count) - count
    key = np.empty(k)
    for p in range(k):
        key[p] = (count[c[p]] - (p - start[c[p]])) + tie[1, p]
    keep = np.ones(k, dtype=np.bool_)
    top = argsort(key)
    for p in range(k - excess, k):
        keep[order[top[p]]] = False
    return np.flatnonzero(keep)


@numba.njit(cache=True)
def _roulette(cells, pressure):  # pragma: no cover - compiled
    """Cumulative roulette weights (k,): member i weighs count_i^−(pressure + 1), count_i the
    members in its cell (the cell's 1/count^pressure shared by its members), summed in order."""
    k = cells.size
    order = argsort(cells)
    count = np.empty(k)
    s = 0
    while s < k:
        e = s + 1
        while e < k and cells[order[e]] == cells[order[s]]:
            e += 1
        for p in range(s, e):
            count[order[p]] = e - s
        s = e
    e = -(pressure + 1.0)
    cum = np.empty(k)
    total = 0.0
    for i in range(k):
        total += count[i] ** e
        cum[i] = total
    return cum


@numba.njit(cache=True)
def roulette_picks(cum, u):  # pragma: no cover - compiled
    """(size,) int64 members drawn by the roulette: for each draw u (size,) in [0, 1), the first
    member whose cumulative weight cum (k,) exceeds u · cum[-1] (k − 1 if none: rounding).

    By a table over B equal slices of [0, 1) (B a power of two ≥ 2k): slice b starts the search
    past the members whose cumulative weight is at most (b / B) · cum[-1], which, rounding being
    monotone, is at most u · cum[-1] for every u in the slice; a few steps on from there find the
    member. (A binary search on random draws mispredicts half its branches: 4× slower.)
    """
    k = cum.size
    total = cum[k - 1]
    B = 1
    while B < 2 * k:
        B *= 2
    start = np.empty(B, dtype=np.int64)
    i = 0
    for b in range(B):
        edge = (b / B) * total
        while i < k and cum[i] <= edge:
            i += 1
        start[b] = i
    out = np.empty(u.size, dtype=np.int64)
    for p in range(u.size):
        x = u[p] * total
        i = start[np.int64(u[p] * B)]
        while i < k and cum[i] <= x:
            i += 1
        out[p] = min(i, k - 1)
    return out


@numba.njit(cache=True)
def first_distinct(c):  # pragma: no cover - compiled
    """(3, n) from picks c (draws, n) of n wolves: α = c[0], β the first later pick other than α, δ
    the first other than both (a wolf short of them takes c[1])."""
    draws, n = c.shape
    out = np.empty((3, n), dtype=np.int64)
    for w in range(n):
        a = c[0, w]
        b = c[1, w]
        for i in range(1, draws):
            if c[i, w] != a:
                b = c[i, w]
                break
        d = c[1, w]
        for i in range(1, draws):
            if c[i, w] != a and c[i, w] != b:
                d = c[i, w]
                break
        out[0, w] = a
        out[1, w] = b
        out[2, w] = d
    return out

