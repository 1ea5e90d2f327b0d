"""Variation operators on real vectors within bounds: SBX crossover and polynomial mutation.

Both are Deb's bounded forms (Deb & Agrawal 1995; Deb & Goyal 1996), as in the NSGA-II codes of
Deb's laboratory and pymoo, vectorised over all pairs / individuals at once.
"""

from __future__ import annotations

import numpy as np


def sbx(A: np.ndarray, B: np.ndarray, xl, xu, eta: float, prob: float, prob_var: float,
        rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Simulated binary crossover of parent pairs (A[i], B[i]); returns two (n, n_var) children.

    Each pair is crossed with probability `prob`, each variable of a crossed pair with `prob_var`
    (and only where the parents differ); the spread factor has distribution index `eta` and is
    bounded so the children stay within [xl, xu]; the two children swap each variable with
    probability 1/2.
    """
    n, d = A.shape
    r = rng.random((4, n, d))
    do = (r[0, :, :1] < prob) & (r[1] < prob_var)
    do &= np.abs(A - B) > 1e-14
    C1, C2 = A.copy(), B.copy()
    rows, cols = np.nonzero(do)
    if rows.size == 0:
        return C1, C2
    a, b = A[rows, cols], B[rows, cols]
    lo, hi = np.broadcast_to(xl, (d,))[cols], np.broadcast_to(xu, (d,))[cols]
    u = r[2][rows, cols]
    y1, y2 = np.minimum(a, b), np.maximum(a, b)
    diff = y2 - y1
    e1 = 1.0 / (eta + 1.0)

    def betaq(beta):
        alpha = 2.0 - beta ** -(eta + 1.0)
        ua = u * alpha
        return np.where(u <= 1.0 / alpha, ua, 1.0 / (2.0 - ua)) ** e1

    c1 = 0.5 * ((y1 + y2) - betaq(1.0 + 2.0 * (y1 - lo) / diff) * diff)
    c2 = 0.5 * ((y1 + y2) + betaq(1.0 + 2.0 * (hi - y2) / diff) * diff)
    c1 = np.minimum(np.maximum(c1, lo), hi)
    c2 = np.minimum(np.maximum(c2, lo), hi)
    swap = r[3][rows, cols] < 0.5
    C1[rows, cols] = np.where(swap, c2, c1)
    C2[rows, cols] = np.where(swap, c1, c2)
    return C1, C2


def polynomial_mutation(X: np.ndarray, xl, xu, eta: float, prob_var: float,
                        rng: np.random.Generator) -> np.ndarray:
    """Polynomial mutation: each variable mutated with probability `prob_var`, index `eta`, bounded.

    Returns a new array (X is not changed).
    """
    n, d = X.shape
    r = rng.random((2, n, d))
    rows, cols = np.nonzero(r[0] < prob_var)
    Y = X.copy()
    if rows.size == 0:
        return Y
    lo, hi = np.broadcast_to(xl, (d,))[cols], np.broadcast_to(xu, (d,))[cols]
    span = hi - lo
    live = span > 0
    rows, cols, lo, hi, span = rows[live], cols[live], lo[live], hi[live], span[live]
    x = X[rows, cols]
    u = r[1][rows, cols]
    low = u < 0.5
    xy = np.where(low, (hi - x) / span, (x - lo) / span)  # 1 - delta1, 1 - delta2
    p = eta + 1.0
    val = np.where(low, 2.0 * u + (1.0 - 2.0 * u) * xy**p, 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy**p)
    vp = val ** (1.0 / p)
    dq = np.where(low, vp - 1.0, 1.0 - vp)
    Y[rows, cols] = np.minimum(np.maximum(x + dq * span, lo), hi)
    return Y
