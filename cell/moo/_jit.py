"""cell.moo's compiled kernels (numba): the loops that cost microseconds a step in plain Python.

Imported lazily, by the functions that call a kernel, so `import cell` and the commands that do not
optimise pay neither numba's import nor its compilation; `cache=True` keeps the machine code on
disk (in `__pycache__`), so compilation is paid once per machine and source change. The arithmetic
is IEEE double without fastmath, each sum in the order the numpy code uses: results are
bit-identical to it.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def remove_one_by_one(S, ix, span, cd, excess):  # pragma: no cover - compiled
    """The rows (≤ excess,) int64, in removal order, that "remove one, recompute" takes while the
    least crowded row is finite (see `cell.moo.dominance._remove_one_by_one`).

    S : (m, k) float, each objective's values in its order; ix : (m, k) int, the rows in that order;
    span : (m,) float, each objective's range (+inf for a zero range); cd : (n,) float, the rows'
    crowding distances (`_crowding(S, ix, n)`, +inf at the ends). The m orders are doubly linked
    lists; a removal unlinks the row in each and recomputes its neighbours' distances (0.0 + c_0 +
    c_1 + ..., as `_crowding`); the ends (+inf) never go. The next row is the least (distance,
    place in f1 order), by a scan of the f1 order.
    """
    m, k = ix.shape
    n = cd.shape[0]
    at = np.empty((n, m), dtype=np.int64)  # at[row, j]: the row's place in objective j
    prv = np.empty((m, k), dtype=np.int64)
    nxt = np.empty((m, k), dtype=np.int64)
    for j in range(m):
        for p in range(k):
            at[ix[j, p], j] = p
            prv[j, p] = p - 1
            nxt[j, p] = p + 1
    dist = cd.copy()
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
    return gone[:ng]
