"""NSGA-II's one-call survival against the same rule assembled from the public dominance functions."""

import numpy as np
import pytest

from cell.moo.dominance import crowding_distance, non_dominated_rank, truncate_with_crowding
from cell.moo.nsga2 import _survive


def _survive_by_parts(F, N, keys):
    """Whole fronts, the last one cut by `truncate_with_crowding`, crowding within fronts, ordered by
    (front, crowding descending, key)."""
    rank = non_dominated_rank(F)
    last = np.sort(rank)[N - 1]
    whole = np.flatnonzero(rank < last)
    cut = np.flatnonzero(rank == last)
    kept, _ = truncate_with_crowding(F[cut], len(whole) + len(cut) - N)
    pool = np.concatenate([whole, cut[kept]])
    cd = crowding_distance(F[pool], rank[pool])
    best = np.lexsort((keys, -cd, rank[pool]))
    return pool[best], cd[best]


@pytest.mark.parametrize("m", [2, 3])
def test_survival_kernel_is_the_rule_by_parts_with_ties_copies_and_inf(m):
    rng = np.random.default_rng(m)
    for trial in range(60):
        n = int(rng.integers(20, 200))
        N = int(rng.integers(1, n + 1))
        F = rng.integers(0, 6, (n, m)).astype(float) if trial % 3 == 0 else rng.random((n, m))
        if trial % 3 == 1:
            F[rng.integers(0, n, n // 5)] = F[rng.integers(0, n, n // 5)]  # copies
        if trial % 4 == 0:
            F[rng.random((n, m)) < 0.05] = np.inf
        Z = np.arange(float(n))[:, None]
        keys = np.random.default_rng(trial).random(N)
        Zs, Fs, cd = _survive(Z, F, N, np.random.default_rng(trial))
        keep, cd_parts = _survive_by_parts(F, N, keys)
        np.testing.assert_array_equal(Zs[:, 0].astype(int), keep)
        np.testing.assert_array_equal(Fs, F[keep])
        assert cd.tobytes() == cd_parts.tobytes()


def _offspring_by_parts(Z, F, cd, n, reps, pool_size, pm, rng):
    """pymoo's NSGA-II mating in numpy, drawing as documented: contestants from `reps` permutations,
    dominance-then-crowding tournaments, pairs from permutations of the pool, SBX, mutation."""
    from cell.moo.operators import polynomial_mutation, sbx

    ab = rng.random((reps, len(Z))).argsort(axis=1).ravel()
    a, b = ab[:pool_size], ab[pool_size: 2 * pool_size]
    a_le, b_le = (F[a] <= F[b]).all(axis=1), (F[b] <= F[a]).all(axis=1)
    a_wins = (a_le & ~b_le) | (~b_le & (cd[a] > cd[b]))
    b_wins = (b_le & ~a_le) | (~a_le & (cd[b] > cd[a]))
    pool = np.where(a_wins, a, np.where(b_wins, b, np.minimum(a, b)))
    n_pairs = (n + 1) // 2
    laps = -(-2 * n_pairs // pool_size)
    parents = pool[rng.random((laps, pool_size)).argsort(axis=1).ravel()[: 2 * n_pairs]]
    Y = sbx(Z[parents[0::2]], Z[parents[1::2]], 15.0, 0.9, 0.5, rng)
    polynomial_mutation(Y, 20.0, pm, rng)
    return Y[:n]


@pytest.mark.parametrize("selection", [1.0, 0.5])
def test_offspring_kernel_is_the_mating_by_parts(selection):
    from cell.moo._jit import offspring

    rng = np.random.default_rng(7)
    for trial in range(20):
        N, d = 40, int(rng.integers(1, 12))
        Z, F = rng.random((N, d)), rng.integers(0, 4, (N, 2)).astype(float)  # ties: dominance and crowding decide
        cd = np.where(rng.random(N) < 0.2, np.inf, rng.random(N))
        pool_size = max(2, round(selection * N))
        reps = -(-2 * pool_size // N)
        Y, rate = offspring(Z, F, cd, N, 0, False, reps, pool_size, 1.0 / d, 15.0, 0.9, 0.5, 20.0,
                            np.zeros(0, dtype=np.int64), np.ones(d), np.random.default_rng(trial))
        expected = _offspring_by_parts(Z, F, cd, N, reps, pool_size, 1.0 / d, np.random.default_rng(trial))
        assert rate == 0.0
        np.testing.assert_array_equal(Y, expected)


@pytest.mark.parametrize("d", [10, 12, 30])
def test_every_copy_of_a_parent_or_an_earlier_child_is_found_wherever_it_sits(d):
    """NSGA-II's duplicate elimination (`cell.moo._jit.duplicates`), against an exact row comparison:
    children copied from parents or from earlier children, at the end of batches of every length mod 4
    (where a BLAS dot product sums the last rows in another order: 1 ulp apart, so the copies were missed)."""
    from cell.moo._jit import duplicates
    from cell.moo.nsga2 import _weights

    rng = np.random.default_rng(d)
    for n in range(130, 170):
        X, Y = rng.random((100, d)), rng.random((n - 100, d))
        Y[-3:] = X[:3]
        Y[-5] = Y[0]
        expected = np.array([any(np.array_equal(y, z) for z in np.vstack([X, Y[:i]])) for i, y in enumerate(Y)])
        np.testing.assert_array_equal(duplicates(X, Y, _weights(d)), expected)
