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
def merge_front(F_old, F_new, epsilon):  # pragma: no cover - compiled
    """`unique_front` of the archive's objectives F_old (n_old, m) followed by the new F_new, less
    its dominance-resistant rows (`resistant`, with `epsilon`; none when 0): the indices kept (into
    the rows of both, in that order), their objectives, the first bad row."""
    n_old = F_old.shape[0]
    F = np.empty((n_old + F_new.shape[0], F_new.shape[1]))
    F[:n_old] = F_old
    F[n_old:] = F_new
    keep, bad = unique_front(F, n_old)
    G = F[keep]
    if epsilon > 0:
        drop = resistant(G, epsilon)
        if drop.any():
            keep = keep[~drop]
            G = G[~drop]
    return keep, G, bad


@numba.njit(cache=True)
def resistant(F, epsilon):  # pragma: no cover - compiled
    """(k,) bool, the dominance-resistant rows of a unique non-dominated set F (k, m) (Ikeda, Kita &
    Kobayashi 2001: non-dominated only by a hair): row b is one when another row a is within e_j =
    epsilon · range_j of it or better in every objective j (a_j <= b_j + e_j) and better by more than
    e_i in some objective i (a_i < b_i − e_i). Near-copies (within e everywhere) are not. No row is
    marked when F holds +inf or has fewer than 3 rows, nor all of them (then none).

    Up to three objectives O(k log k): for each i, the rows a with a_1 below b's threshold (b_1 − e_1
    for i = 1, else b_1 + e_1), taken in f1 order into a prefix-minimum tree over f2's ranks (of f3,
    0 in two objectives), answer "some a with a_2 ≤ x and a_3 ≤ y" (strict where i says so). More
    objectives: every pair.
    """
    k, m = F.shape
    drop = np.zeros(k, dtype=np.bool_)
    if k < 3 or m < 2:
        return drop
    e = np.empty(m)
    for j in range(m):
        lo = np.inf
        hi = -np.inf
        for r in range(k):
            lo = min(lo, F[r, j])
            hi = max(hi, F[r, j])
        if not (hi - lo) < np.inf:
            return drop  # +inf rows (or an overflowing range): no filter
        e[j] = epsilon * (hi - lo)
    if m > 3:
        for b in range(k):
            for a in range(k):
                if a != b and _beats(F, a, b, e):
                    drop[b] = True
                    break
    else:
        f3 = np.zeros(k)  # two objectives: a third that never decides
        e3 = 0.0
        if m == 3:
            f3[:] = F[:, 2]
            e3 = e[2]
        by1 = argsort(F[:, 0])
        by2 = argsort(F[:, 1])
        v2 = F[by2, 1]  # f2 ascending, for the ranks
        rank2 = np.empty(k, dtype=np.int64)
        rank2[by2] = np.arange(k)
        # i = 1: a_1 < b_1 − e_1, a_2 <= b_2 + e_2, a_3 <= b_3 + e3
        t = F[:, 0] - e[0]
        _sweep(F, f3, by1, rank2, v2, t, True, F[:, 1] + e[1], False, f3 + e3, False, drop)
        # i = 2, 3: a_1 <= b_1 + e_1 and (a_2 < b_2 − e_2, a_3 <= b_3 + e3) or (a_2 <= b_2 + e_2, a_3 < b_3 − e3)
        t = F[:, 0] + e[0]
        _sweep(F, f3, by1, rank2, v2, t, False, F[:, 1] - e[1], True, f3 + e3, False, drop)
        if m == 3:
            _sweep(F, f3, by1, rank2, v2, t, False, F[:, 1] + e[1], False, f3 - e3, True, drop)
    if drop.all():
        drop[:] = False
    return drop


@numba.njit(cache=True, inline="always")
def _beats(F, a, b, e):  # pragma: no cover - compiled
    """Row a within e of row b or better everywhere, and better by more than e somewhere."""
    more = False
    for j in range(F.shape[1]):
        if F[a, j] > F[b, j] + e[j]:
            return False
        if F[a, j] < F[b, j] - e[j]:
            more = True
    return more


@numba.njit(cache=True)
def _sweep(F, f3, by1, rank2, v2, t, t_strict, x, x_strict, y, y_strict, drop):  # pragma: no cover - compiled
    """Mark drop[b] when some row a with a_1 < t_b (<= if not t_strict) has a_2 < x_b (or <=) and
    f3_a < y_b (or <=); rows a enter in f1 order into a tree of prefix minima of f3 over f2's
    ranks (v2: f2 ascending), the queries b come in f1 order too (t = f1 ± e1 is monotone in f1). A
    row never answers its own query: the strict bound of each sweep excludes its own values."""
    k = by1.size
    tree = np.full(k + 1, np.inf)
    p = 0
    for s in range(k):
        b = by1[s]
        while p < k and (F[by1[p], 0] < t[b] if t_strict else F[by1[p], 0] <= t[b]):
            a = by1[p]
            i = rank2[a] + 1
            while i <= k:
                tree[i] = min(tree[i], f3[a])
                i += i & -i
            p += 1
        if x_strict:  # the rows with f2 < x (<= x): the first r ranks
            r = np.searchsorted(v2, x[b], side="left")
        else:
            r = np.searchsorted(v2, x[b], side="right")
        low = np.inf
        while r > 0:
            low = min(low, tree[r])
            r -= r & -r
        if low < y[b] if y_strict else low <= y[b]:
            drop[b] = True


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

