"""Pareto helpers against brute force: non_dominated, non_dominated_rank, crowding_distance."""

import numpy as np
import pytest

from cell.errors import InputError
from cell.moo import crowding_distance, non_dominated, non_dominated_rank


def brute_nd(F):
    n = len(F)
    return np.array([not any((F[j] <= F[i]).all() and (F[j] < F[i]).any() for j in range(n)) for i in range(n)])


def brute_rank(F):
    rank = np.full(len(F), -1)
    left = np.arange(len(F))
    k = 0
    while left.size:
        nd = brute_nd(F[left])
        rank[left[nd]] = k
        left = left[~nd]
        k += 1
    return rank


@pytest.mark.parametrize("m", [1, 2, 3])
def test_non_dominated_and_rank_match_brute_force_with_ties(m):
    rng = np.random.default_rng(m)
    for trial in range(30):
        n = int(rng.integers(1, 40))
        F = rng.integers(0, 5, (n, m)).astype(float) if trial % 2 else rng.random((n, m))
        np.testing.assert_array_equal(non_dominated(F), brute_nd(F))
        np.testing.assert_array_equal(non_dominated_rank(F), brute_rank(F))


@pytest.mark.parametrize("m", [2, 3])
def test_large_sets_take_the_chunked_or_sorted_path_and_agree(m):
    rng = np.random.default_rng(0)
    F = rng.random((1200, m))
    F[:, -1] = 1.0 - F[:, 0] + 0.05 * F[:, -1]  # many points near a front
    D = (F[:, None, :] <= F[None, :, :]).all(2) & (F[:, None, :] < F[None, :, :]).any(2)
    np.testing.assert_array_equal(non_dominated(F), ~D.any(0))
    r = non_dominated_rank(F)
    assert (r[non_dominated(F)] == 0).all() and (r[~non_dominated(F)] > 0).all()
    # a point of front k+1 is dominated by some point of front k
    for k in range(1, min(4, r.max() + 1)):
        assert D[np.ix_(r == k - 1, r == k)].any(axis=0).all()


def test_inf_rows_are_dominated_by_any_finite_row_and_nan_is_an_error():
    F = np.array([[np.inf, 0.0], [1.0, 1.0], [2.0, 0.5], [np.inf, np.inf]])
    np.testing.assert_array_equal(non_dominated(F), [False, True, True, False])
    np.testing.assert_array_equal(non_dominated_rank(F), [1, 0, 0, 2])
    only_inf = np.array([[np.inf, 1.0], [np.inf, 2.0]])
    np.testing.assert_array_equal(non_dominated(only_inf), [True, False])
    with pytest.raises(InputError, match="NaN"):
        non_dominated([[0.0, np.nan]])
    with pytest.raises(InputError, match="NaN"):
        non_dominated_rank([[0.0, 1.0], [np.nan, 0.0]])


def test_crowding_distance_hand_computed():
    F = np.array([[0.0, 4.0], [1.0, 2.0], [3.0, 1.0], [4.0, 0.0]])
    cd = crowding_distance(F)
    # range 4 in both: point 1: (3-0)/4 + (4-1)/4 = 1.5; point 2: (4-1)/4 + (2-0)/4 = 1.25
    np.testing.assert_allclose(cd, [np.inf, 1.5, 1.25, np.inf])
    # per group (front)
    G = np.concatenate([F, F + 10])
    np.testing.assert_allclose(crowding_distance(G, np.repeat([0, 1], 4)), np.tile(cd, 2))


def test_unique_non_dominated_keeps_the_first_copy_of_identical_rows():
    from cell.moo import unique_non_dominated

    F = np.array([[1.0, 0.0], [0.0, 1.0], [0.0, 1.0], [0.5, 0.5], [0.5, 0.5], [1.0, 1.0], [np.inf, 0.0]])
    np.testing.assert_array_equal(unique_non_dominated(F), [0, 1, 3])
    rng = np.random.default_rng(5)
    G = rng.integers(0, 4, (60, 3)).astype(float)
    idx = unique_non_dominated(G)
    nd = brute_nd(G)
    assert nd[idx].all() and len({tuple(r) for r in G[idx]}) == len(idx) == len({tuple(r) for r in G[nd]})


def test_crowding_gives_copies_zero_so_a_front_end_is_not_kept_twice():
    F = np.array([[0.0, 1.0], [0.0, 1.0], [0.5, 0.5], [0.7, 0.3], [1.0, 0.0]])
    cd = crowding_distance(F)
    assert np.isinf(cd[0]) and cd[1] == 0.0 and np.isinf(cd[4])
    # the others as if the copy were not there
    np.testing.assert_allclose(cd[[0, 2, 3, 4]], crowding_distance(F[[0, 2, 3, 4]]))


def test_crowding_truncate_of_more_rows_than_there_are_is_an_input_error():
    from cell.moo.dominance import crowding_truncate

    for F in (np.full((3, 2), np.inf), np.random.default_rng(0).random((5, 3))):
        with pytest.raises(InputError, match="cannot remove"):
            crowding_truncate(F, len(F) + 1)
    assert crowding_truncate(np.full((3, 2), np.inf), 3).size == 0  # all of them: nothing left


def test_crowding_truncate_keeps_the_ends_and_spreads_the_rest():
    from cell.moo.dominance import crowding_truncate

    f1 = np.sort(np.concatenate([np.linspace(0, 0.2, 40), np.linspace(0.8, 1.0, 5), [0.5]]))
    F = np.column_stack([f1, 1.0 - f1])
    keep = crowding_truncate(F, 36)
    assert len(keep) == 10 and (np.diff(keep) > 0).all()
    assert 0 in keep and len(F) - 1 in keep  # the ends (+inf crowding) stay
    assert np.flatnonzero(f1 == 0.5)[0] in keep  # an isolated point is not crowded out
    gaps = np.diff(f1[keep])
    assert gaps.max() < 0.35  # no hole opened by removing neighbours together


def _truncate_one_by_one(F, excess):
    """The documented rule, step by step on the public crowding_distance: copies first, then one row
    at a time, the least crowded of the rows left (crowding recomputed from scratch each time),
    ties by f1 order (then index)."""
    alive = np.ones(len(F), dtype=bool)
    for i in range(len(F)):
        if excess and any((F[j] == F[i]).all() for j in range(i)):
            alive[i] = False
            excess -= 1
    while excess > 0:
        rows = np.flatnonzero(alive)
        cd = crowding_distance(F[rows])
        place = np.empty(len(rows))
        place[np.argsort(F[rows, 0], kind="stable")] = np.arange(len(rows))
        alive[rows[np.lexsort((place, cd))[0]]] = False
        excess -= 1
    return np.flatnonzero(alive)


@pytest.mark.parametrize("n_obj", [2, 3])
@pytest.mark.parametrize("seed", range(4))
def test_crowding_truncate_is_the_one_by_one_rule(n_obj, seed):
    """The heap-and-links removal against the rule applied literally; fronts with and without
    copies, a dominated (mixed) set, and integer ties; `len(F) - 3` leaves only ends at the last."""
    from cell.moo.dominance import crowding_truncate

    rng = np.random.default_rng(seed)
    X = rng.random((60, n_obj))
    front = X / np.linalg.norm(X, axis=1, keepdims=True)  # mutually non-dominated (a sphere's octant)
    with_copies = np.concatenate([front, front[:7]])
    ties = rng.integers(0, 5, (40, n_obj)).astype(float)
    for F in (front, with_copies, X, ties):
        for excess in (1, 5, 23, len(F) - 3):
            np.testing.assert_array_equal(crowding_truncate(F, excess), _truncate_one_by_one(F, excess))


@pytest.mark.parametrize("n_obj", [2, 3])
def test_truncation_returns_the_survivors_crowding_exactly(n_obj):
    """The crowding distances the one-by-one removal leaves are bit for bit those recomputed from
    scratch on the rows kept (NSGA-II's survival reuses them)."""
    from cell.moo.dominance import crowding_truncate, truncate_with_crowding

    rng = np.random.default_rng(n_obj)
    X = rng.random((80, n_obj))
    front = X / np.linalg.norm(X, axis=1, keepdims=True)
    computed = 0
    for F in (front, np.concatenate([front, front[:5]]), X, rng.integers(0, 6, (50, n_obj)).astype(float)):
        for excess in (1, 4, 17, 30):
            kept, cd = truncate_with_crowding(F, excess)
            np.testing.assert_array_equal(kept, crowding_truncate(F, excess))
            if cd is not None:
                computed += 1
                np.testing.assert_array_equal(cd, crowding_distance(F[kept]))
    assert computed >= 10  # copies alone cover the smaller excesses of the second set


def _moocore_rank(F):
    """moocore.pareto_rank (independent C code) with the documented +inf rule: finite rows first,
    +inf rows ranked among themselves after them (+inf as 1e300: moocore misranks infinite entries)."""
    import moocore

    finite = np.isfinite(F).all(axis=1)
    rank = np.empty(len(F), dtype=np.int64)
    for rows, base in ((finite, 0), (~finite, None)):
        if rows.any():
            base = 0 if base is not None or not finite.any() else rank[finite].max() + 1
            rank[rows] = np.asarray(moocore.pareto_rank(np.where(np.isinf(F[rows]), 1e300, F[rows]))) + base
    return rank


@pytest.mark.parametrize("m", [2, 3, 4])
def test_rank_kernel_matches_moocore_with_ties_copies_and_inf_rows(m):
    rng = np.random.default_rng(10 + m)
    for trial in range(300):
        n = int(rng.integers(1, 120))
        F = rng.integers(0, 4, (n, m)).astype(float) if trial % 3 == 0 else rng.random((n, m))
        if trial % 3 == 1:  # a front and its copies
            X = rng.random((n, m))
            F = X / np.linalg.norm(X, axis=1, keepdims=True)
            F[rng.integers(0, n, n // 4)] = F[rng.integers(0, n, n // 4)]
        if trial % 4 == 0:
            F[rng.random((n, m)) < 0.1] = np.inf
        np.testing.assert_array_equal(non_dominated_rank(F), _moocore_rank(F))


def test_rows_holding_inf_are_ranked_by_dominance_among_themselves():
    F = np.array([[0.0, 2.0, np.inf], [np.inf, 1.0, 1.0], [2.0, np.inf, 0.0], [np.inf, 0.0, 1.0], [1.0, 1.0, 1.0]])
    # (inf, 0, 1) is dominated by no other +inf row: front 1, with (0, 2, inf) and (2, inf, 0)
    # (moocore.pareto_rank on the four +inf rows puts it after them)
    np.testing.assert_array_equal(non_dominated_rank(F), [1, 2, 1, 1, 0])
    np.testing.assert_array_equal(non_dominated_rank(F[:4]), brute_rank(F[:4]))
