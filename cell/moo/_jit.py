"""cell.moo's compiled kernels (numba): the loops that cost microseconds a step in plain Python.

Imported lazily, by the functions that call a kernel, so `import cell` and the commands that do not
optimise pay neither numba's import nor its compilation; `cache=True` keeps the machine code on
disk (in `__pycache__`), so compilation is paid once per machine and source change. The arithmetic
is IEEE double without fastmath, each sum in the order the numpy code uses: results are
bit-identical to it.
"""

from __future__ import annotations

import math

import numba
import numba.typed
import numpy as np


@numba.njit(cache=True)
def argsort(x):  # pragma: no cover - compiled
    """The stable argsort of x (n,) (no NaN): exactly `np.argsort(x, kind="mergesort")` (equal values
    by index, -0.0 equal to 0.0), in O(n) for spread values: the finite ones go to n equal-width
    buckets between their least and greatest (a monotone map, so the buckets are in order; -inf to
    the first, +inf to the last), each bucket insertion-sorted (one of more than 32 merge-sorted).
    A merge sort of a few hundred values mispredicts about half its branches (~10 us for 200)."""
    n = x.size
    lo = np.inf
    hi = -np.inf
    for i in range(n):
        v = x[i]
        if v != np.inf and v != -np.inf:
            lo = min(lo, v)
            hi = max(hi, v)
    span = hi - lo
    scale = n / span if span > 0 else np.inf
    if n < 2 or not scale < np.inf or not span < np.inf:  # (a subnormal span overflows the scale)
        return np.argsort(x, kind="mergesort")
    bucket = np.empty(n, dtype=np.int64)
    start = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        v = x[i]
        if v == np.inf:
            b = n - 1
        elif v == -np.inf:
            b = 0
        else:
            b = min(int((v - lo) * scale), n - 1)
        bucket[i] = b
        start[b + 1] += 1
    for b in range(n):
        start[b + 1] += start[b]
    out = np.empty(n, dtype=np.int64)
    fill = start[:n].copy()
    for i in range(n):
        b = bucket[i]
        out[fill[b]] = i
        fill[b] += 1
    for b in range(n):
        s = start[b]
        e = start[b + 1]
        if e - s > 32:
            seg = out[s:e].copy()
            out[s:e] = seg[np.argsort(x[seg], kind="mergesort")]
            continue
        for i in range(s + 1, e):
            r = out[i]
            v = x[r]
            k = i - 1
            while k >= s and x[out[k]] > v:
                out[k + 1] = out[k]
                k -= 1
            out[k + 1] = r
    return out


@numba.njit(cache=True)
def remove_one_by_one(C, ix, excess):  # pragma: no cover - compiled
    """Remove one, recompute (`crowding_truncate`'s rule) while the least crowded row is finite:
    the rows gone (≤ excess,) int64 in removal order, and the crowding distances (n,) float of the
    rows then left (exactly `crowding` of them; the others' are stale).

    C : (m, n) float, the objectives; ix : (m, k) int, the rows taking part in each objective's
    order. Crowding as `crowding`: per objective the gap between a row's neighbours over the
    objective's range (a zero range adds nothing), summed 0.0 + c_0 + c_1 + ...; +inf at any
    objective's ends, which never go. The m orders are doubly linked lists; a removal unlinks the
    row in each and recomputes its neighbours' distances. The next row is the least (distance,
    place in f1 order), by a scan of the f1 order.
    """
    m, k = ix.shape
    n = C.shape[1]
    if k == 0:
        return np.empty(0, dtype=np.int64), np.zeros(n)
    S = np.empty((m, k))
    span = np.empty(m)
    at = np.empty((n, m), dtype=np.int64)  # at[row, j]: the row's place in objective j
    prv = np.empty((m, k), dtype=np.int64)
    nxt = np.empty((m, k), dtype=np.int64)
    for j in range(m):
        for p in range(k):
            S[j, p] = C[j, ix[j, p]]
            at[ix[j, p], j] = p
            prv[j, p] = p - 1
            nxt[j, p] = p + 1
        span[j] = S[j, k - 1] - S[j, 0]
        if span[j] <= 0:
            span[j] = np.inf
    dist = np.zeros(n)
    for j in range(m):
        for p in range(1, k - 1):
            dist[ix[j, p]] += (S[j, p + 1] - S[j, p - 1]) / span[j]
    for j in range(m):
        dist[ix[j, 0]] = np.inf
        dist[ix[j, k - 1]] = np.inf
    dead = np.zeros(n, dtype=np.bool_)
    gone = np.empty(excess, dtype=np.int64)
    ng = 0
    while ng < excess:
        best = -1
        low = np.inf
        for p in range(k):
            r = ix[0, p]
            if not dead[r] and dist[r] < low:
                best = r
                low = dist[r]
        if best < 0:  # every row left is an end
            break
        dead[best] = True
        gone[ng] = best
        ng += 1
        for j in range(m):
            p = at[best, j]
            a = prv[j, p]
            b = nxt[j, p]
            nxt[j, a] = b
            prv[j, b] = a
        for j in range(m):
            p = at[best, j]
            for q in (prv[j, p], nxt[j, p]):
                r = ix[j, q]
                if dist[r] != np.inf:
                    e = 0.0
                    for t in range(m):
                        u = at[r, t]
                        e += (S[t, nxt[t, u]] - S[t, prv[t, u]]) / span[t]
                    dist[r] = e
    return gone[:ng], dist


@numba.njit(cache=True)
def hold(rng):  # pragma: no cover - compiled
    """A typed list holding the generator `rng` (its draws still from rng's own state): numba unboxes
    it in ~1.5 us a call, a Generator argument in ~15 (three ctypes casts each time)."""
    held = numba.typed.List()
    held.append(rng)
    return held


@numba.njit(cache=True)
def generation(Z, F, N, extra, unique, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead, weights, xl, span,
               xu, held):  # pragma: no cover - compiled
    """NSGA-II's generation but the evaluation (see `cell.moo.nsga2._generation`): `survive` of
    (Z, F) with keys rng.random(N), then `offspring` of the survivors, rng = held[0] (`hold`).
    Returns the survivors and the children (2N, n_var) in the unit cube, the survivors' F (N, m),
    the children decoded (`decode` with xl, span, xu) and the first batch's duplicate fraction."""
    rng = held[0]
    keep, cd = survive(F, N, rng.random(N))
    Zs = Z[keep]
    Y, rate = offspring(Zs, F[keep], cd, N, extra, unique, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead,
                        weights, rng)
    return np.concatenate((Zs, Y)), F[keep], decode(Y, xl, span, xu), rate


@numba.njit(cache=True)
def offspring(Z, F, cd, N, extra, unique, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead, weights,
              rng):  # pragma: no cover - compiled
    """NSGA-II's N children (see `cell.moo.nsga2._offspring`) of the population Z (n, n_var) in the
    unit cube, sorted best first, F (n, m) its objectives, cd (n,) its crowding; the variables
    `dead` (int array) held at 0. With `unique` (pymoo's duplicate elimination), N + extra are made
    at once and the first N that repeat neither a parent nor an earlier child kept (`duplicates`,
    keys Z @ weights); a short batch is topped up (at most 10 more batches, then duplicates are let
    through). Returns the children (N, n_var) and the fraction of duplicates in the first batch."""
    if not unique:
        return _make(Z, F, cd, N, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead, rng), 0.0
    Y = _make(Z, F, cd, N + extra, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead, rng)
    dup = duplicates(Z, Y, weights)
    n_dup = 0
    for i in range(dup.size):
        n_dup += dup[i]
    if n_dup == 0:
        return Y[:N].copy(), 0.0
    good = Y[~dup]
    tries = 0
    while good.shape[0] < N and tries < 10:
        more = np.concatenate((good, _make(Z, F, cd, 2 * (N - good.shape[0]) + 2, reps, pool_size, pm, eta_c,
                                           prob, prob_var, eta_m, dead, rng)))
        good = more[~duplicates(Z, more, weights)]
        tries += 1
    if good.shape[0] < N:
        good = np.concatenate((good, Y[dup][: N - good.shape[0]]))
    return good[:N].copy(), n_dup / dup.size


@numba.njit(cache=True)
def duplicates(X, Y, weights):  # pragma: no cover - compiled
    """(len(Y),) bool, the rows of Y equal to a row of X or to an earlier row of Y: the rows sorted
    (stable: parents first) by their projection on `weights` (n_var,), equal rows having equal keys
    and so sitting next to each other (a run of equal keys with different rows in between could
    hide a copy: harmless); only neighbours with equal keys are compared in full. Each key is summed
    in index order here, not by BLAS, so equal rows get equal keys whatever the BLAS or the CPU."""
    nx = X.shape[0]
    Z = np.concatenate((X, Y))
    n, d = Z.shape
    key = np.zeros(n)
    for i in range(n):
        for j in range(d):
            key[i] += Z[i, j] * weights[j]
    order = argsort(key)
    dup = np.zeros(n, dtype=np.bool_)
    for p in range(n - 1):
        a = order[p]
        b = order[p + 1]
        if key[a] == key[b]:
            same = True
            for j in range(d):
                if Z[a, j] != Z[b, j]:
                    same = False
                    break
            if same:
                dup[b] = True
    return dup[nx:]


@numba.njit(cache=True)
def decode(Z, xl, span, xu):  # pragma: no cover - compiled
    """X = xl + Z·span (n, n_var), Z in the unit cube, no entry past xu (xl + 1·span may round past it)."""
    X = np.empty_like(Z)
    n, d = Z.shape
    for i in range(n):
        for j in range(d):
            X[i, j] = min(Z[i, j] * span[j] + xl[j], xu[j])
    return X


@numba.njit(cache=True)
def _make(Z, F, cd, n, reps, pool_size, pm, eta_c, prob, prob_var, eta_m, dead, rng):  # pragma: no cover - compiled
    """n children: `pool_size` tournament winners (the one that dominates, else the larger crowding,
    else the lower index), contestants from `reps` random permutations (argsorts of uniform keys);
    pairs from permutations of the pool; SBX (`sbx`) and polynomial mutation (`polynomial_mutation`);
    the `dead` variables set to 0. Every draw from `rng` in numpy's order and stream."""
    N = Z.shape[0]
    m = F.shape[1]
    R = rng.random((reps, N))
    ab = np.empty(reps * N, dtype=np.int64)
    for r in range(reps):
        ab[r * N: (r + 1) * N] = argsort(R[r])  # distinct keys: any sort gives this permutation
    pool = np.empty(pool_size, dtype=np.int64)
    for i in range(pool_size):  # the one that dominates, else the larger crowding, else the lower index
        a = ab[i]
        b = ab[pool_size + i]
        a_le = True
        b_le = True
        for j in range(m):
            a_le &= F[a, j] <= F[b, j]
            b_le &= F[b, j] <= F[a, j]
        if (a_le and not b_le) or (not b_le and cd[a] > cd[b]):
            pool[i] = a
        elif (b_le and not a_le) or (not a_le and cd[b] > cd[a]):
            pool[i] = b
        else:
            pool[i] = min(a, b)
    n_pairs = (n + 1) // 2
    laps = (2 * n_pairs + pool_size - 1) // pool_size
    P = rng.random((laps, pool_size))
    parents = np.empty(laps * pool_size, dtype=np.int64)
    for r in range(laps):
        parents[r * pool_size: (r + 1) * pool_size] = pool[argsort(P[r])]
    Y = sbx(Z[parents[0: 2 * n_pairs: 2]], Z[parents[1: 2 * n_pairs: 2]], eta_c, prob, prob_var, rng)
    polynomial_mutation(Y, eta_m, pm, rng)
    for j in dead:
        Y[:, j] = 0.0
    return Y[:n]


@numba.njit(cache=True)
def sbx(A, B, eta, prob, prob_var, rng):  # pragma: no cover - compiled
    """`cell.moo.operators.sbx`: the children (2n, n_var) of the pairs (A[i], B[i]), A, B (n, n_var)
    in the unit cube, the draws from `rng` as numpy's: R (n, n_var) float32 (an entry is crossed
    when R < prob_var in float32, as numpy compares), a (n, 1) pair draw (< prob), then one spread
    draw per crossed entry; an entry swaps its children when R < prob_var / 2 (float32)."""
    n, d = A.shape
    R = rng.random((n, d), dtype=np.float32)
    pair = rng.random((n, 1))
    pv = np.float32(prob_var)
    flat = np.empty(n * d, dtype=np.int64)
    k = 0
    for i in range(n):
        if pair[i, 0] < prob:
            for j in range(d):
                if R[i, j] < pv:
                    flat[k] = i * d + j
                    k += 1
    C = np.concatenate((A, B))
    if k == 0:
        return C
    u = rng.random(k)
    swap_below = np.float32(0.5 * prob_var)
    Cf = C.reshape(-1)
    Rf = R.reshape(-1)
    half = n * d
    e = eta + 1.0
    ie = 1.0 / e
    ke = int(e) if e == math.floor(e) and e <= 64.0 else -1  # see `_spread`
    je = -1
    if ke > 0 and ke & (ke - 1) == 0:
        je = 0
        while (1 << je) < ke:
            je += 1
    for i in range(k):
        f = flat[i]
        a = Cf[f]
        b = Cf[half + f]
        y1 = min(a, b)
        y2 = max(a, b)
        diff = y2 - y1
        safe = max(diff, 1e-300)
        r0 = safe / (y1 * 2.0 + safe)
        r1 = safe / ((1.0 - y2) * 2.0 + safe)
        mid = 0.5 * (y1 + y2)
        c0 = -(_spread(r0, e, ie, u[i], ke, je) * (0.5 * diff) - mid)  # -0.0 stays -0.0
        c1 = _spread(r1, e, ie, u[i], ke, je) * (0.5 * diff) + mid
        c0 = min(max(c0, 0.0), 1.0)
        c1 = min(max(c1, 0.0), 1.0)
        if Rf[f] < swap_below:
            c0, c1 = c1, c0
        Cf[f] = c0
        Cf[half + f] = c1
    return C


@numba.njit(cache=True, inline="always")
def _spread(r, e, ie, u, ke, je):  # pragma: no cover - compiled
    """β_q of one child: r = 1/β, e = eta + 1, ie = 1/e, u the draw (sbx's order of operations).
    r^e by squaring when e is an integer (ke = e, else -1), the 1/e-th root by je square roots
    when e = 2^je (else -1): η_c = 15, the default, takes four multiplications and four square
    roots instead of two `pow` calls (~20 ns each, most of SBX's time), within a few ulps of them."""
    if ke >= 0:
        x = r
        rp = 1.0
        k = ke
        while k:
            if k & 1:
                rp *= x
            x *= x
            k >>= 1
    else:
        rp = r**e
    t = (2.0 - rp) * u
    b = min(t, 1.0) * max(1.0 / (2.0 - t), 1.0)
    if je < 0:
        return b**ie
    for _ in range(je):
        b = math.sqrt(b)
    return b


@numba.njit(cache=True)
def polynomial_mutation(Y, eta, prob_var, rng):  # pragma: no cover - compiled
    """`cell.moo.operators.polynomial_mutation` in place on Y (n, n_var) in the unit cube, the draws
    from `rng` as numpy's: a Binomial(Y.size, prob_var) count k, then (2, k) uniforms, the first row
    the entries (a repeated entry: the last draw wins, each from the value before mutation), the
    second their draws; prob_var >= 1: every entry, one draw each."""
    size = Y.size
    if prob_var < 1.0:
        k = rng.binomial(size, prob_var)
        if k == 0:
            return
        R = rng.random((2, k))
        flat = np.empty(k, dtype=np.int64)
        for i in range(k):
            flat[i] = min(int(R[0, i] * size), size - 1)
        u = R[1]
    else:
        flat = np.arange(size)
        u = rng.random(size)
    Yf = Y.reshape(-1)
    x = np.empty(flat.size)
    for i in range(flat.size):
        x[i] = Yf[flat[i]]
    p = eta + 1.0
    ip = 1.0 / p
    for i in range(flat.size):
        low = u[i] < 0.5
        xy = 1.0 - x[i] if low else x[i]
        s = 1.0 - abs(1.0 - 2.0 * u[i])
        step = ((xy**p) * (1.0 - s) + s) ** ip - 1.0
        step = step * (1.0 if low else -1.0) + x[i]
        Yf[flat[i]] = min(max(step, 0.0), 1.0)


@numba.njit(cache=True)
def crowding(F, groups):  # pragma: no cover - compiled
    """Crowding distances (n,) of the rows of F (n, m) finite, within each group of `groups` (n,)
    (see `cell.moo.dominance.crowding_distance`): a row identical to an earlier row of its group
    gets 0 and is left out; the others, per objective in their order (value, then index), the gap
    between their neighbours over the group's range (a zero range adds nothing), summed 0.0 + c_0 +
    c_1 + ...; +inf at a group's ends in any objective."""
    n, m = F.shape
    dist = np.zeros(n)
    order = argsort(groups)
    s = 0
    while s < n:
        e = s + 1
        while e < n and groups[order[e]] == groups[order[s]]:
            e += 1
        rows = order[s:e]  # the group, by index
        by0 = rows[argsort(F[rows, 0])]
        keep = np.ones(e - s, dtype=np.bool_)
        for a in range(e - s):  # identical rows lie in a run of equal f1, the earliest first
            b = a + 1
            while b < e - s and F[by0[b], 0] == F[by0[a], 0]:
                if keep[b]:
                    same = True
                    for j in range(1, m):
                        if F[by0[b], j] != F[by0[a], j]:
                            same = False
                            break
                    keep[b] = not same
                b += 1
        mem = np.sort(by0[keep])
        k = mem.size
        for j in range(m):
            v = F[mem, j]
            o = argsort(v)
            span = v[o[k - 1]] - v[o[0]]
            if span <= 0:
                span = np.inf
            for p in range(1, k - 1):
                dist[mem[o[p]]] += (v[o[p + 1]] - v[o[p - 1]]) / span
            dist[mem[o[0]]] = np.inf
            dist[mem[o[k - 1]]] = np.inf
        s = e
    return dist


@numba.njit(cache=True)
def pareto_rank(F):  # pragma: no cover - compiled
    """Non-dominated sorting (see `cell.moo.dominance.non_dominated_rank`): the front (n,) int64 of
    each row of F (n, m), identical rows sharing one; rows holding +inf ranked after every finite
    row, among themselves (their fronts numbered on from the last finite one)."""
    n = F.shape[0]
    finite = np.ones(n, dtype=np.bool_)
    for i in range(n):
        for j in range(F.shape[1]):
            if F[i, j] == np.inf:
                finite[i] = False
                break
    rank = np.zeros(n, dtype=np.int64)
    fin = np.flatnonzero(finite)
    if fin.size == 0 or fin.size == n:
        _rank_rows(F, np.arange(n), rank, 0)
    else:
        k = _rank_rows(F, fin, rank, 0)
        _rank_rows(F, np.flatnonzero(~finite), rank, k)
    return rank


@numba.njit(cache=True)
def _rank_rows(F, rows, rank, base):  # pragma: no cover - compiled
    """Efficient non-dominated sort with binary search (Zhang, Tian, Cheng & Jin 2015) of F's
    `rows`: taken in lexicographic order (a row's dominators all come before it), each joins the
    first front holding none of its dominators, found by galloping then bisection (a front without
    one has no later front with one). Whether a front holds one: in two objectives its newest member (the
    least f2) alone decides; in three, its members' (f2, f3) staircase (`_stairs_add`, O(log size));
    in more, its members are checked newest first. Writes rank[rows] = base + front; returns the
    fronts' count."""
    n = rows.size
    m = F.shape[1]
    order = lex_order(F, rows)
    last = np.empty(n, dtype=np.int64)  # per front: the place (in order) of its newest member
    prev = np.empty(n, dtype=np.int64)  # per place: the front's member before it, -1 at the first
    n3 = n if m == 3 else 0
    S = np.zeros((n3 + 1, 3), dtype=np.int64)  # three objectives: `_stairs_add`'s slices
    V = np.empty((8 * n3 + 8, 2))
    R = np.empty(8 * n3 + 8, dtype=np.int64)
    nf = 0
    for i in range(n):
        p = order[i]
        lo = 0  # fronts below lo hold a dominator of p, fronts from hi on none
        hi = nf
        probe = 0
        width = 1
        while lo < hi:  # galloping (fronts 0, 1, 3, 7, ...: most points are in the first), then bisection
            mid = probe if probe < hi else (lo + hi) // 2
            if m == 3:
                beaten = _stairs_beat(S, V, R, F, mid, p)
            else:
                beaten = _front_beats(F, order, last, prev, mid, p, m)
            if beaten:
                lo = mid + 1
                if probe < hi:
                    probe += width
                    width *= 2
            else:
                hi = mid
                probe = hi
        if lo == nf:
            prev[i] = -1
            nf += 1
        else:
            prev[i] = last[lo]
        last[lo] = i
        if m == 3:
            _stairs_add(S, V, R, F, lo, p)
        rank[p] = base + lo
    return nf


@numba.njit(cache=True, inline="always")
def _front_beats(F, order, last, prev, k, p, m):  # pragma: no cover - compiled
    """Some member of front k (`_rank_rows`'s lists) dominates row p: its newest member alone in two
    objectives, else its members newest first."""
    q = last[k]
    while q >= 0:
        if _dominates(F, order[q], p):
            return True
        q = -1 if m == 2 else prev[q]
    return False


@numba.njit(cache=True, inline="always")
def _dominates(F, r, p):  # pragma: no cover - compiled
    """Row r dominates row p (no worse in every objective, better in one)."""
    lt = False
    for j in range(F.shape[1]):
        if F[r, j] > F[p, j]:
            return False
        if F[r, j] < F[p, j]:
            lt = True
    return lt


@numba.njit(cache=True)
def lex_order(F, rows):  # pragma: no cover - compiled
    """`rows` in lexicographic order of F (stable): one sort by f1, then each run of equal f1
    insertion-sorted by (f2, f3, ...)."""
    m = F.shape[1]
    order = rows[argsort(F[rows, 0])]
    n = order.size
    s = 0
    while s < n:
        e = s + 1
        while e < n and F[order[e], 0] == F[order[s], 0]:
            e += 1
        for i in range(s + 1, e):
            v = order[i]
            k = i - 1
            while k >= s:
                u = order[k]
                after = False
                for j in range(1, m):
                    if F[u, j] != F[v, j]:
                        after = F[u, j] > F[v, j]
                        break
                if not after:
                    break
                order[k + 1] = u
                k -= 1
            order[k + 1] = v
        s = e
    return order


@numba.njit(cache=True, inline="always")
def _step(S, V, k, v2):  # pragma: no cover - compiled
    """The number of steps of front k's staircase with f2 <= v2 (see `_stairs_add`)."""
    s = S[k, 0]
    lo = 0
    hi = S[k, 1]
    while lo < hi:
        mid = (lo + hi) // 2
        if V[s + mid, 0] <= v2:
            lo = mid + 1
        else:
            hi = mid
    return lo


@numba.njit(cache=True, inline="always")
def _stairs_beat(S, V, R, F, k, p):  # pragma: no cover - compiled
    """Some member of front k dominates row p (see `_stairs_add`): the step at p's f2 lies at or
    below p's f3 and is not p's copy."""
    i = _step(S, V, k, F[p, 1]) - 1
    if i < 0:
        return False
    s = S[k, 0]
    if V[s + i, 1] > F[p, 2]:
        return False
    q = R[s + i]
    return not (F[q, 0] == F[p, 0] and F[q, 1] == F[p, 1] and F[q, 2] == F[p, 2])


@numba.njit(cache=True)
def _stairs_add(S, V, R, F, k, p):  # pragma: no cover - compiled
    """Row p joins front k's staircase: per front, its members whose (f2, f3) no other member's
    weakly dominates (one of identical pairs), f2 increasing and f3 decreasing, in a slice of the
    flat buffers V (f2, f3) and R (rows); S[k] = (start, size, capacity), S[-1, 0] the buffers' end;
    a full slice moves to the end at twice its size (so 8n entries always do). Members join in
    lexicographic order, each no worse in f1 than every later point: the staircase tells whether a
    front holds a later point's dominator in O(log size)."""
    end = S.shape[0] - 1
    if S[k, 2] == 0:  # a new front
        S[k, 0] = S[end, 0]
        S[k, 1] = 0
        S[k, 2] = 4
        S[end, 0] += 4
    v2 = F[p, 1]
    v3 = F[p, 2]
    hi = _step(S, V, k, v2)  # steps [0, hi) have f2 <= v2
    s = S[k, 0]
    if hi > 0 and V[s + hi - 1, 1] <= v3:
        return  # weakly dominated in (f2, f3): p is a copy of that step
    lo = hi - 1 if hi > 0 and V[s + hi - 1, 0] == v2 else hi
    e = hi
    size = S[k, 1]
    while e < size and V[s + e, 1] >= v3:
        e += 1
    new = size - (e - lo) + 1
    if new > S[k, 2]:
        t = S[end, 0]
        for i in range(size):
            V[t + i, 0] = V[s + i, 0]
            V[t + i, 1] = V[s + i, 1]
            R[t + i] = R[s + i]
        S[k, 0] = t
        S[k, 2] *= 2
        S[end, 0] += S[k, 2]
        s = t
    shift = 1 - (e - lo)
    if shift > 0:
        for i in range(size - 1, e - 1, -1):
            V[s + i + shift, 0] = V[s + i, 0]
            V[s + i + shift, 1] = V[s + i, 1]
            R[s + i + shift] = R[s + i]
    elif shift < 0:
        for i in range(e, size):
            V[s + i + shift, 0] = V[s + i, 0]
            V[s + i + shift, 1] = V[s + i, 1]
            R[s + i + shift] = R[s + i]
    V[s + lo, 0] = v2
    V[s + lo, 1] = v3
    R[s + lo] = p
    S[k, 1] = new


@numba.njit(cache=True)
def truncate(F, excess):  # pragma: no cover - compiled
    """`crowding_truncate`'s rule on F (n, m) float (+inf allowed), 0 < excess <= n: +inf rows go
    first (by index), then copies of an earlier row (by index), then `remove_one_by_one`, then, once
    only ends are left, one row a round, the least crowded (crowding recomputed in full; ties: f1
    order). Returns alive (n,) bool, the rows kept; cd (n,) float, their crowding distances (of the
    rows kept; exactly `crowding`) when `exact`, else zeros; exact, True when the one-by-one removal
    ran and finished the cut."""
    n, m = F.shape
    alive = np.ones(n, dtype=np.bool_)
    G = F.copy()
    for i in range(n):
        for j in range(m):
            if G[i, j] == np.inf:
                G[i, j] = 0.0
                if alive[i] and excess > 0:
                    alive[i] = False
                    excess -= 1
    C = np.ascontiguousarray(G.T)
    ix = np.empty((m, n), dtype=np.int64)
    for j in range(m):
        ix[j] = argsort(C[j])
    copy = np.zeros(n, dtype=np.bool_)
    s = 0
    while s < n:  # identical rows lie in a run of equal f1, by index
        e = s + 1
        while e < n and C[0, ix[0, e]] == C[0, ix[0, s]]:
            e += 1
        for b in range(s + 1, e):
            for a in range(s, b):
                same = True
                for j in range(1, m):
                    if C[j, ix[0, a]] != C[j, ix[0, b]]:
                        same = False
                        break
                if same:
                    copy[ix[0, b]] = True
                    break
        s = e
    for i in range(n):
        if copy[i] and alive[i] and excess > 0:
            alive[i] = False
            excess -= 1
    zeros = np.zeros(n)
    if excess <= 0:
        return alive, zeros, False
    gone, cd = remove_one_by_one(C, _alive_orders(ix, alive), excess)
    for r in gone:
        alive[r] = False
    excess -= gone.size
    if excess <= 0:
        return alive, cd, True
    while excess > 0:  # only ends (+inf) left: each removal moves an end, so recompute in full
        rows = np.flatnonzero(alive)
        cd = np.zeros(n)
        cd[rows] = crowding(G[rows], np.zeros(rows.size, dtype=np.int64))
        best = -1
        for r in ix[0]:
            if alive[r] and (best < 0 or cd[r] < cd[best]):
                best = r
        alive[best] = False
        excess -= 1
    return alive, zeros, False


@numba.njit(cache=True)
def _alive_orders(ix, alive):  # pragma: no cover - compiled
    """ix (m, n) with the dead rows dropped from each order: (m, alive count)."""
    m, n = ix.shape
    k = 0
    for r in range(n):
        k += alive[r]
    out = np.empty((m, k), dtype=np.int64)
    for j in range(m):
        q = 0
        for p in range(n):
            if alive[ix[j, p]]:
                out[j, q] = ix[j, p]
                q += 1
    return out


@numba.njit(cache=True)
def survive(F, N, keys):  # pragma: no cover - compiled
    """NSGA-II's survival (see `cell.moo.nsga2._survive`) of the rows of F (n, m) float (+inf
    allowed), N <= n, keys (N,) the random tie-breaks: whole fronts, the one that fits only partly
    cut by `truncate`; returns the N rows kept, sorted by (front, crowding descending, key), and
    their crowding distances within their fronts (+inf entries counted as 0)."""
    n, m = F.shape
    rank = pareto_rank(F)
    count = np.bincount(rank)
    last = 0
    total = count[0]
    while total < N:
        last += 1
        total += count[last]
    whole = np.flatnonzero(rank < last)
    cut = np.flatnonzero(rank == last)
    G = F.copy()
    for i in range(n):
        for j in range(m):
            if G[i, j] == np.inf:
                G[i, j] = 0.0
    excess = whole.size + cut.size - N
    if excess > 0:
        alive, cd_cut, exact = truncate(F[cut], excess)
        kept = np.flatnonzero(alive)
    else:
        kept = np.arange(cut.size)
        exact = False
    pool = np.concatenate((whole, cut[kept]))
    g = rank[pool]
    cd = np.empty(N)
    cd[: whole.size] = crowding(G[whole], rank[whole])
    if exact:
        cd[whole.size:] = cd_cut[kept]
    else:
        cd[whole.size:] = crowding(G[cut[kept]], np.zeros(kept.size, dtype=np.int64))
    best = argsort(keys)  # np.lexsort((keys, -cd, g)): stable sorts, last key first
    best = best[argsort(-cd[best])]
    best = best[argsort(g[best])]
    return pool[best], cd[best]
