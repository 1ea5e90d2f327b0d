"""Variation operators on real vectors within bounds: SBX crossover and polynomial mutation.

Both are Deb's bounded forms (Deb & Agrawal 1995; Deb & Goyal 1996), as in the NSGA-II codes of
Deb's laboratory and pymoo, vectorised over all pairs / individuals at once.
"""

from __future__ import annotations

import numpy as np


def _power(x: np.ndarray, p: float) -> np.ndarray:
    """x ** p, by repeated squaring when p is a small whole number (η + 1 usually is): a few
    multiplications instead of a transcendental `pow` per element."""
    if p == int(p) and 1 <= p <= 64:
        p = int(p)
        result, base = None, x
        while p:
            if p & 1:
                result = base if result is None else result * base
            p >>= 1
            if p:
                base = base * base
        return result
    return x**p


def _root(x: np.ndarray, p: float) -> np.ndarray:
    """x ** (1/p), by repeated square roots when p is a power of two (η_c = 15 gives 16)."""
    if p == int(p) and p >= 1 and (int(p) & (int(p) - 1)) == 0:
        for _ in range(int(p).bit_length() - 1):
            x = np.sqrt(x)
        return x
    return x ** (1.0 / p)


def sbx(A: np.ndarray, B: np.ndarray, xl, xu, eta: float, prob: float, prob_var: float,
        rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Simulated binary crossover of parent pairs (A[i], B[i]); returns two (n, n_var) children.

    Each pair is crossed with probability `prob`, each variable of a crossed pair with `prob_var`
    (and only where the parents differ); the spread factor has distribution index `eta` and is
    bounded so the children stay within [xl, xu]; the two children swap each variable with
    probability 1/2.
    """
    n, d = A.shape
    do = (rng.random((n, 1)) < prob) & (rng.random((n, d), dtype=np.float32) < prob_var)
    do &= np.abs(A - B) > 1e-14
    C1, C2 = A.copy(), B.copy()
    rows, cols = np.nonzero(do)
    k = rows.size
    if k == 0:
        return C1, C2
    a, b = A[rows, cols], B[rows, cols]
    lo, hi = xl[cols], xu[cols]
    u, w = rng.random((2, k))
    y1, y2 = np.minimum(a, b), np.maximum(a, b)
    diff = y2 - y1
    e = eta + 1.0

    def betaq(beta):
        alpha = 2.0 - 1.0 / _power(beta, e)
        ua = u * alpha
        return _root(np.where(u <= 1.0 / alpha, ua, 1.0 / (2.0 - ua)), e)

    mid = 0.5 * (y1 + y2)
    half = 0.5 * diff
    c1 = np.minimum(np.maximum(mid - betaq(1.0 + 2.0 * (y1 - lo) / diff) * half, lo), hi)
    c2 = np.minimum(np.maximum(mid + betaq(1.0 + 2.0 * (hi - y2) / diff) * half, lo), hi)
    swap = w < 0.5
    C1[rows, cols] = np.where(swap, c2, c1)
    C2[rows, cols] = np.where(swap, c1, c2)
    return C1, C2


def polynomial_mutation(X: np.ndarray, xl, xu, eta: float, prob_var: float,
                        rng: np.random.Generator) -> np.ndarray:
    """Polynomial mutation: each variable mutated with probability `prob_var`, index `eta`, bounded.

    The mutated entries are drawn as a Binomial(n·n_var, prob_var) number of uniform positions
    (a position drawn twice is mutated once), which costs O(mutations) rather than O(n·n_var).
    Returns a new array (X is not changed).
    """
    n, d = X.shape
    Y = X.copy()
    k = rng.binomial(n * d, prob_var) if prob_var < 1.0 else n * d
    if k == 0:
        return Y
    flat = rng.integers(0, n * d, k) if prob_var < 1.0 else np.arange(n * d)
    rows, cols = np.divmod(flat, d)
    lo, hi = xl[cols], xu[cols]
    span = hi - lo
    live = span > 0
    if not live.all():
        rows, cols, lo, hi, span = rows[live], cols[live], lo[live], hi[live], span[live]
    x = X[rows, cols]
    u = rng.random(rows.size)
    low = u < 0.5
    p = eta + 1.0
    xy = np.where(low, hi - x, x - lo) / span  # 1 - delta1, 1 - delta2
    xyp = _power(xy, p)
    val = np.where(low, 2.0 * u + (1.0 - 2.0 * u) * xyp, 2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xyp)
    vp = val ** (1.0 / p)
    Y[rows, cols] = np.minimum(np.maximum(x + np.where(low, vp - 1.0, 1.0 - vp) * span, lo), hi)
    return Y
