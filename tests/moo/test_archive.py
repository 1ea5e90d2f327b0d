"""The grid archive's compiled update (cell.moo._jit_archive) against independent computations:
moocore's non-dominated filter, `crowding_truncate`, and the grid and roulette from their
definitions."""

import moocore
import numpy as np
import pytest

from cell.errors import InputError
from cell.moo.archive import GridArchive
from cell.moo.dominance import crowding_truncate


def _moocore_unique_front(F):
    """The reference set: moocore's unique non-dominated rows, among the all-finite rows when
    there are any (rows holding +inf are dominated by every finite one)."""
    finite = np.isfinite(F).all(axis=1)
    rows = np.flatnonzero(finite) if finite.any() else np.arange(len(F))
    if F.shape[1] == 1:
        return rows[[np.argmin(F[rows, 0])]]
    return rows[moocore.is_nondominated(F[rows], keep_weakly=False)]


def _random_set(rng, n, m):
    """n rows in m objectives on a coarse lattice (ties in single objectives and whole copies)."""
    F = rng.integers(0, 6, (n, m)).astype(float)
    F[rng.random(n) < 0.2] = F[0]
    if rng.random() < 0.3:
        F[rng.random((n, m)) < 0.05] = np.inf
    return F


@pytest.mark.parametrize("m", [1, 2, 3, 4])
def test_unique_front_is_moocores_unique_non_dominated_set(m):
    from cell.moo._jit_archive import unique_front

    rng = np.random.default_rng(m)
    for _ in range(300):
        old = _random_set(rng, int(rng.integers(1, 30)), m)
        old = old[_moocore_unique_front(old)] if rng.random() < 0.9 else old[:0]
        if rng.random() < 0.1:
            old = np.full((1, m), np.inf)  # an archive of one +inf row
        new = _random_set(rng, int(rng.integers(1, 40)), m)
        if len(old):
            new[rng.random(len(new)) < 0.2] = old[0]  # copies of a member come after it
        F = np.concatenate([old, new])
        keep, bad = unique_front(F, len(old))
        assert bad == -1
        np.testing.assert_array_equal(keep, _moocore_unique_front(F))


def test_unique_front_of_continuous_fronts_matches_moocore():
    from cell.moo._jit_archive import unique_front

    rng = np.random.default_rng(7)
    for m in (2, 3):
        for _ in range(50):
            old = rng.random((100, m))
            old = old[_moocore_unique_front(old)]
            F = np.concatenate([old, rng.random((100, m))])
            np.testing.assert_array_equal(unique_front(F, len(old))[0], _moocore_unique_front(F))


def test_unique_front_reports_the_first_row_holding_nan_or_minus_inf():
    from cell.moo._jit_archive import unique_front

    F = np.ones((5, 2))
    F[3, 1] = -np.inf
    F[4, 0] = np.nan
    assert unique_front(F, 0)[1] == 3
    a = GridArchive(10, 5, 0.1, np.random.default_rng(0))
    with pytest.raises(InputError, match="NaN"):
        a.update(np.zeros((5, 1)), F)
    F[4, 0] = 1.0
    with pytest.raises(InputError, match=r"-inf \(first in row 3\)"):
        a.update(np.zeros((5, 1)), F)


def _front(rng, n, m):
    """n points on the simplex-like front sum(f) = 1 (mutually non-dominated, distinct)."""
    F = rng.random((n, m))
    return F / F.sum(axis=1, keepdims=True)


@pytest.mark.parametrize("m", [2, 3])
def test_crowding_archive_keeps_what_crowding_truncate_keeps(m):
    rng = np.random.default_rng(10 + m)
    for _ in range(50):
        F = _front(rng, int(rng.integers(20, 120)), m)
        capacity = int(rng.integers(1, len(F) + 5))
        a = GridArchive(capacity, 10, 0.1, rng, "crowding")
        a.update(np.arange(len(F))[:, None], F)
        np.testing.assert_array_equal(a.X[:, 0], crowding_truncate(F, len(F) - capacity))


def test_an_all_inf_archive_loses_its_first_rows_as_crowding_truncate_does():
    inf = np.inf
    F = np.array([[inf, 1.0, 2.0], [inf, 2.0, 1.0], [1.0, inf, 2.0], [2.0, inf, 1.0], [inf, inf, 0.0]])
    a = GridArchive(2, 10, 0.1, np.random.default_rng(0), "crowding")
    a.update(np.arange(5)[:, None], F)
    np.testing.assert_array_equal(a.X[:, 0], crowding_truncate(F, 3))
    np.testing.assert_array_equal(a.X[:, 0], [3, 4])


def test_grid_truncation_is_water_filling_with_numpys_draws():
    """The rule as numpy code (each member's key: its cell's count minus its random place in the
    cell, plus a random tie; the largest keys go), against the archive's kernel, same draws."""
    rng = np.random.default_rng(6)
    for _ in range(40):
        F = _front(rng, int(rng.integers(20, 150)), int(rng.integers(2, 4)))
        capacity = int(rng.integers(1, len(F)))
        seed = int(rng.integers(1 << 30))
        a = GridArchive(capacity, 4, 0.1, np.random.default_rng(seed), "grid")
        a.update(np.arange(len(F))[:, None], F)
        from cell.moo._jit_archive import grid_cells

        cells = grid_cells(F, 4, 0.1)
        k, excess = len(F), len(F) - capacity
        tie = np.random.default_rng(seed).random((2, k))
        order = np.argsort(cells + tie[0])
        c = cells[order]
        count = np.bincount(c)
        key = count[c] - (np.arange(k) - (np.cumsum(count) - count)[c]) + tie[1]
        gone = order[np.argsort(key)[k - excess:]]
        np.testing.assert_array_equal(a.X[:, 0], np.setdiff1d(np.arange(k), gone))
        np.testing.assert_array_equal(a._cells, cells[a.X[:, 0]])


def test_grid_cells_and_roulette_follow_their_definitions():
    from cell.moo._jit_archive import settle

    rng = np.random.default_rng(3)
    n_div, inflation, pressure = 7, 0.2, 1.5
    for m in (2, 3):
        F = _front(rng, 60, m)
        F[:5] = F[5]  # five members share a cell with a sixth
        keep, G, cells, cum = settle(F, np.arange(60), np.empty(0, bool), 100, np.empty((2, 0)), n_div,
                                     inflation, pressure)
        np.testing.assert_array_equal(keep, np.arange(60))
        np.testing.assert_array_equal(G, F)
        lo, hi = F.min(axis=0), F.max(axis=0)
        width = (hi - lo) * (1 + 2 * inflation) / n_div
        idx = np.minimum(np.floor((F - lo + inflation * (hi - lo)) / width), n_div - 1).astype(int)
        assert (idx >= 0).all()
        np.testing.assert_array_equal(cells, np.ravel_multi_index(idx.T, (n_div,) * m))
        _, inverse, counts = np.unique(cells, return_inverse=True, return_counts=True)
        count = counts[inverse]
        np.testing.assert_allclose(np.diff(cum, prepend=0.0), count ** -(pressure + 1.0), rtol=1e-12)


def test_roulette_picks_are_numpys_searchsorted():
    from cell.moo._jit_archive import roulette_picks

    rng = np.random.default_rng(8)
    cases = [np.cumsum(rng.integers(1, 4, k) ** -2.0) for k in (1, 2, 7, 100, 300)]
    cases += [np.cumsum(np.full(6, 3e-310)), np.zeros(4), np.cumsum([1.0, 0.0, 0.0, 2.0, 1e-17])]
    for cum in cases:
        k = len(cum)
        u = np.concatenate([rng.random(500), [0.0, 1.0 - 2**-53]])
        expected = np.minimum(np.searchsorted(cum, u * cum[-1], side="right"), k - 1)
        np.testing.assert_array_equal(roulette_picks(cum, u), expected)


def test_first_distinct_takes_each_wolfs_first_picks_other_than_the_earlier_leaders():
    from cell.moo._jit_archive import first_distinct

    c = np.random.default_rng(9).integers(0, 4, (6, 300))
    lead = first_distinct(c)
    for w in range(c.shape[1]):
        picks = list(c[:, w])
        beta = next((p for p in picks[1:] if p != picks[0]), picks[1])
        delta = next((p for p in picks[1:] if p not in (picks[0], beta)), picks[1])
        assert list(lead[:, w]) == [picks[0], beta, delta]
    assert (lead[0] != lead[1]).mean() > 0.9  # the rule does spread the leaders here


def test_an_archive_fed_in_batches_holds_the_unique_front_of_all_it_was_given():
    rng = np.random.default_rng(12)
    for m in (2, 3):
        a = GridArchive(10_000, 10, 0.1, rng, "crowding")
        seen = np.empty((0, m))
        for _ in range(8):
            F = _front(rng, 30, m) * (1.0 + 0.3 * rng.random((30, 1)))  # near a front, some behind
            if len(seen):
                F[rng.random(30) < 0.2] = seen[rng.integers(len(seen))]  # copies of earlier rows
            F[rng.random(30) < 0.05, -1] = np.inf
            a.update(len(seen) + np.arange(30)[:, None], F)  # X: the row's number among all given
            seen = np.concatenate([seen, F])
            ref = _moocore_unique_front(seen)
            # the first copy of a row: the earliest given, or the member it copies
            np.testing.assert_array_equal(np.sort(seen[a.X[:, 0].astype(int)], axis=0), np.sort(seen[ref], axis=0))
            np.testing.assert_array_equal(seen[a.X[:, 0].astype(int)], a.F)
        assert len(a) > 20



def _resistant_by_definition(F, epsilon):
    """Row b goes when another row a is within e = epsilon·range or better everywhere and better
    by more than e somewhere (every pair, numpy); none when all would, fewer than 3 rows or +inf."""
    k = len(F)
    if k < 3 or not np.isfinite(F).all():
        return np.zeros(k, dtype=bool)
    e = epsilon * (F.max(axis=0) - F.min(axis=0))
    within = (F[:, None, :] <= F[None, :, :] + e).all(axis=2)  # [a, b]
    beyond = (F[:, None, :] < F[None, :, :] - e).any(axis=2)
    beats = within & beyond
    np.fill_diagonal(beats, False)
    drop = beats.any(axis=0)
    return np.zeros(k, dtype=bool) if drop.all() else drop


@pytest.mark.parametrize("m", [2, 3, 4])
def test_resistant_rows_are_those_of_the_pairwise_definition(m):
    from cell.moo._jit_archive import resistant

    rng = np.random.default_rng(m)
    drops = 0
    for _ in range(300):
        n = int(rng.integers(1, 60))
        t = np.sort(rng.random(n))
        F = np.column_stack([t, 1.0 - t] + [rng.random(n) for _ in range(m - 2)])
        F[rng.random(n) < 0.2, 0] -= 1e-7  # hair-thin advantages
        ends = np.array([[t[0] - 1e-9, 1.0 + 5.0 * rng.random()], [1.0 + 5.0 * rng.random(), -1e-9]])
        F = np.concatenate([F, np.column_stack([ends] + [rng.random(2) for _ in range(m - 2)])])  # beyond each end
        if rng.random() < 0.3:
            F = np.round(F, 2)  # ties
        F = np.ascontiguousarray(F[_moocore_unique_front(F)])
        epsilon = float(rng.choice([1e-5, 1e-3, 0.03, 0.2]))
        expected = _resistant_by_definition(F, epsilon)
        np.testing.assert_array_equal(resistant(F, epsilon), expected)
        drops += expected.sum()
    assert drops > 150  # the sets exercise the rule


def test_an_archive_with_epsilon_drops_a_dominance_resistant_point_and_keeps_it_without():
    # a ZDT6-like front f2 = 1 - f1^2 from its end at f1 = 0.28, and a point a hair below that end
    # in f1 but far above the front: non-dominated, and what the epsilon filter is for
    f1 = np.linspace(0.28, 1.0, 50)
    F = np.column_stack([f1, 1.0 - f1**2])
    far = np.array([[0.28 - 1e-9, 7.5]])
    X = np.zeros((51, 1))
    for epsilon, kept in ((1e-5, 50), (0.0, 51)):
        a = GridArchive(100, 10, 0.1, np.random.default_rng(0), "crowding", epsilon=epsilon)
        a.update(X, np.concatenate([F, far]))
        assert len(a) == kept
        assert (a.F[:, 1].max() == 7.5) == (epsilon == 0.0)


def test_epsilon_must_be_a_fraction():
    from cell.moo.mopso import MOPSOOptions

    for bad in (-1e-3, 1.0):
        with pytest.raises(InputError, match=r"epsilon must be in \[0, 1\)"):
            MOPSOOptions(epsilon=bad)
