"""MOPSO's and MOGWO's per-iteration steps as compiled kernels (numba), in place on the swarm.

Each replaces a handful of numpy calls of a few microseconds each by one call of well under one;
the random draws stay numpy's (same draws, same order: the caller makes them), and the arithmetic
is the numpy code's, entry by entry in its order (no fastmath): results are bit-identical to it.
Imported lazily, as `cell.moo._jit`.
"""

from __future__ import annotations

import numba
import numpy as np


@numba.njit(cache=True)
def fly(x, v, P, L, inertia, cognitive, social, vlim, xl, xu):  # pragma: no cover - compiled
    """The velocity and position update of `cell.moo.mopso.run`, in place on x, v (n, d):

        v ← inertia·v + cognitive·(P − x) + social·(L − x), limited to ±vlim; x ← x + v,
        put back on [xl, xu] with the velocity reversed where it left.

    inertia (n, 1); cognitive, social (n, 1) (one value a particle) or (n, d); vlim, xl, xu (d,)
    (vlim +inf: no limit)."""
    n, d = x.shape
    per_entry = cognitive.shape[1] > 1
    for i in range(n):
        for j in range(d):
            c = j if per_entry else 0
            w = v[i, j] * inertia[i, 0]
            w += cognitive[i, c] * (P[i, j] - x[i, j])
            w += social[i, c] * (L[i, j] - x[i, j])
            w = min(max(w, -vlim[j]), vlim[j])
            y = x[i, j] + w
            clipped = min(max(y, xl[j]), xu[j])
            v[i, j] = -w if clipped != y else w
            x[i, j] = clipped


@numba.njit(cache=True)
def keep_best(x, f, P, PF, coin):  # pragma: no cover - compiled
    """MOPSO's pbest rule, in place on P (n, d), PF (n, m): particle i takes its new position x[i]
    (objectives f[i]) when it dominates the old, keeps the old when that dominates it, and
    otherwise takes the new when coin[i]; a row holding +inf loses against any finite one."""
    n, m = f.shape
    for i in range(n):
        le = True
        ge = True
        f_bad = False
        p_bad = False
        for j in range(m):
            a = f[i, j]
            b = PF[i, j]
            le = le and a <= b
            ge = ge and b <= a
            f_bad = f_bad or a == np.inf
            p_bad = p_bad or b == np.inf
        new_dom = le and not ge
        old_dom = ge and not le
        if f_bad != p_bad:
            new_dom = p_bad
            old_dom = f_bad
        if new_dom or (not old_dom and coin[i]):
            P[i] = x[i]
            PF[i] = f[i]


@numba.njit(cache=True)
def coello_steps(X, rate, u, dim, r, xl, xu):  # pragma: no cover - compiled
    """Coello's mutation (`cell.moo.operators.coello_mutation`) in place on X (n, d): the rows
    with u (n,) < rate, in order, each redraw component dim[k] uniformly (r[k]) within
    ±rate·(xu − xl) of its value, clipped to [xl, xu]."""
    k = 0
    for i in range(X.shape[0]):
        if u[i] < rate:
            j = dim[k]
            centre = X[i, j]
            delta = rate * (xu[j] - xl[j])
            lo = max(centre - delta, xl[j])
            hi = min(centre + delta, xu[j])
            X[i, j] = lo + r[k] * (hi - lo)
            k += 1


@numba.njit(cache=True)
def move_pack(X, leaders, lead, u, a, xl, xu):  # pragma: no cover - compiled
    """MOGWO's move (`cell.moo.mogwo.run`), in place on X (n, d): each wolf to the mean over its
    leaders k = α, β, δ (rows lead[k] of leaders) of X_k = L_k − A_k·|C_k·L_k − X|, clipped to
    [xl, xu]; A = 2a·r1 − a and C = 2·r2 in float32 from the 16-bit draws u (2, 3, n, d) (r =
    (u + 1/2) / 2^16), the rest in double."""
    n, d = X.shape
    a1 = np.float32(a / 32768.0)
    a0 = np.float32(a / 65536.0 - a)
    c1 = np.float32(1.0 / 32768.0)
    c0 = np.float32(1.0 / 65536.0)
    for w in range(n):
        for j in range(d):
            x = X[w, j]
            s = 0.0
            for k in range(3):
                A = np.float32(u[0, k, w, j]) * a1 + a0
                C = np.float32(u[1, k, w, j]) * c1 + c0
                y = leaders[lead[k, w], j]
                D = abs(np.float64(C) * y - x) * np.float64(A)
                s = y - D if k == 0 else s + (y - D)
            X[w, j] = min(max(s * (1.0 / 3.0), xl[j]), xu[j])
