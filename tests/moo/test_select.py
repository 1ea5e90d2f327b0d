"""The set a run returns (`cell.moo.select`): the pool of every evaluated point, and `spread`."""

import numpy as np
import pytest

from cell.errors import InputError
from cell.moo import FON, ZDT3, minimize
from cell.moo.select import Pool, spread


def _dominated_by_any(F, pool):
    """(len(F),) bool: rows of F some row of pool dominates (pairwise, numpy)."""
    le = (pool[None, :, :] <= F[:, None, :]).all(axis=2)
    lt = (pool[None, :, :] < F[:, None, :]).any(axis=2)
    return (le & lt).any(axis=1)


def _arc(F):
    """Arc length of a two-objective front at each row (rows sorted by f1)."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(F, axis=0), axis=1))])


def test_spread_of_a_dense_curve_is_even_in_arc_length():
    t = np.sort(np.random.default_rng(0).random(5000)) ** 3  # dense at one end
    F = np.column_stack([t, 1.0 - np.sqrt(t)])
    pick = spread(F, 50)
    assert len(pick) == 50 and len(np.unique(pick)) == 50
    gaps = np.diff(_arc(F[pick]))
    total = _arc(F)[-1]
    assert abs(gaps.sum() - total) < 1e-2 * total  # the ends are kept
    assert gaps.max() < 1.2 * total / 49 and gaps.min() > 0.8 * total / 49


def test_spread_fills_a_sparse_stretch_with_distinct_rows():
    # 300 rows crowd the first 30 % of the front, 25 cover the rest: about 41 of 60 arc targets
    # fall on the 25 sparse rows; the largest arc gaps are then split until 60 rows are chosen.
    t = np.concatenate([np.linspace(0.0, 0.3, 300, endpoint=False), np.linspace(0.3, 1.0, 25)])
    F = np.column_stack([t, 1.0 - t])
    pick = spread(F, 60)
    assert len(pick) == 60 and len(np.unique(pick)) == 60
    assert {0, len(F) - 1} <= set(pick.tolist())
    assert np.isin(np.arange(300, 325), pick).all()  # every sparse row is used
    dense = np.sort(t[pick[pick < 300]])
    assert np.diff(dense).max() < 2.5 * 0.7 / 24  # the dense stretch, no coarser than the sparse one


def test_spread_skips_the_gaps_of_a_disconnected_front():
    front = ZDT3().pareto_front(2000)
    pick = spread(front, 100)
    F = front[pick]
    # Evenly along the five pieces: no two chosen rows closer than a third of the mean step.
    steps = np.linalg.norm(np.diff(F, axis=0), axis=1)
    within = steps[steps < 0.1]
    assert len(pick) == 100 and within.min() > 0.3 * within.mean()


def test_spread_of_fewer_rows_than_asked_returns_them_all():
    F = np.array([[0.0, 1.0], [0.5, 0.5], [1.0, 0.0]])
    np.testing.assert_array_equal(spread(F, 10), [0, 1, 2])


def test_pool_is_the_unique_front_of_everything_added_and_copies_its_input():
    rng = np.random.default_rng(3)
    pool, seen = Pool(), []
    X = np.empty((50, 2))
    for _ in range(30):
        X[:] = rng.random((50, 2))  # the caller reuses its array
        F = np.column_stack([X[:, 0], 1.0 - X[:, 0] * X[:, 1]])
        pool.add(X, F)
        seen.append(F.copy())
    Xp, Fp = pool.front(epsilon=0.0)
    every = np.concatenate(seen)
    assert not _dominated_by_any(Fp, every).any()
    assert _dominated_by_any(every, Fp).sum() + len(Fp) == len(every)  # the rest are dominated
    np.testing.assert_array_equal(Fp, np.column_stack([Xp[:, 0], 1.0 - Xp[:, 0] * Xp[:, 1]]))


class Recording:
    """FON, recording every evaluated F."""

    def __init__(self):
        self.p, self.seen = FON(), []
        self.n_var, self.n_obj, self.xl, self.xu, self.name = 3, 2, self.p.xl, self.p.xu, "FON"

    def evaluate(self, X):
        F = self.p.evaluate(X)
        self.seen.append(F.copy())
        return F


@pytest.mark.parametrize("alg", ["mopso", "nsga2", "mogwo"])
def test_the_default_set_comes_from_every_evaluated_point_and_none_dominates_it(alg):
    rec = Recording()
    r = minimize(rec, alg, pop_size=40, n_iter=30, seed=2)
    every = np.concatenate(rec.seen)
    assert len(r.F) == 40 and r.options.final == "spread"
    assert not _dominated_by_any(r.F, every).any()
    np.testing.assert_array_equal(FON().evaluate(r.X), r.F)
    assert len(np.unique(r.F, axis=0)) == len(r.F)


def test_final_is_checked_and_the_papers_variants_return_their_own_set():
    with pytest.raises(InputError, match="final must be 'spread' or 'last'"):
        minimize(FON(), "nsga2", pop_size=10, n_iter=2, final="best")
    for alg, variant in (("mopso", "coello"), ("nsga2", "article"), ("mogwo", "mirjalili")):
        assert minimize(FON(), alg, pop_size=10, n_iter=2, seed=0, variant=variant).options.final == "last"
