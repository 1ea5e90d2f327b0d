"""Variation operators: SBX crossover and polynomial mutation (unit cube), Coello's uniform mutation.

Both are Deb's bounded forms (Deb & Agrawal 1995; Deb & Goyal 1996), as in the NSGA-II codes of
Deb's laboratory and pymoo, over all pairs / individuals at once (compiled kernels in
`cell.moo._jit`, which draw from the generator as numpy would; NSGA-II calls them inside its one
offspring kernel). They work on
variables scaled to [0, 1] (z = (x − xl) / (xu − xl)): both are affine-equivariant per variable,
so this is the bounded form for any box, and no bound has to be gathered per entry.
"""

from __future__ import annotations

import numpy as np


def sbx(A: np.ndarray, B: np.ndarray, eta: float, prob: float, prob_var: float,
        rng: np.random.Generator) -> np.ndarray:
    """Simulated binary crossover of parent pairs (A[i], B[i]) in the unit cube.

    A, B : (n, n_var) float in [0, 1], C-contiguous. Returns (2n, n_var): the first children in
    rows 0..n−1, the second in rows n..2n−1. Each pair is crossed with probability `prob`, each
    variable of a crossed pair with `prob_var`; the spread factor has distribution index `eta` and
    is bounded so the children stay in [0, 1] (equal parents give equal children); the two children
    swap each crossed variable with probability 1/2.
    """
    from cell.moo._jit import sbx as kernel

    return kernel(np.ascontiguousarray(A, dtype=float), np.ascontiguousarray(B, dtype=float), float(eta),
                  float(prob), float(prob_var), rng)


def polynomial_mutation(Y: np.ndarray, eta: float, prob_var: float, rng: np.random.Generator) -> None:
    """Polynomial mutation in place on Y, (n, n_var) float in [0, 1], C-contiguous.

    Each variable is mutated with probability `prob_var`, index `eta`, bounded to [0, 1]. The
    mutated entries are drawn as a Binomial(n·n_var, prob_var) number of uniform positions (a
    position drawn twice is mutated once), which costs O(mutations) rather than O(n·n_var).
    """
    from cell.moo._jit import polynomial_mutation as kernel

    kernel(Y, float(eta), float(prob_var), rng)


def coello_mutation(X: np.ndarray, rate: float, xl: np.ndarray, xu: np.ndarray, rng: np.random.Generator) -> None:
    """Coello Coello, Pulido & Lechuga's (2004) mutation, in place on X (n, n_var), bounds xl, xu.

    Each row is mutated with probability `rate` (the papers' pm = (1 − t/T)^(1/mutation), falling
    over the run): one component, chosen uniformly, is redrawn uniformly within ±rate·(xu − xl) of
    its value, clipped to the bounds. The draws: n uniforms (who), then the components, then their
    new values; the arithmetic is the kernel `cell.moo._jit_swarm.coello_steps`.
    """
    from cell.moo._jit_swarm import coello_steps

    u = rng.random(len(X))
    k = np.count_nonzero(u < rate)
    if k:
        coello_steps(X, rate, u, rng.integers(0, X.shape[1], k), rng.random(k), xl, xu)
