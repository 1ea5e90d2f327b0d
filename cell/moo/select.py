"""The set a run returns: spread evenly along the front from every non-dominated point it evaluated.

An optimiser's own final set (NSGA-II's population, MOPSO's and MOGWO's archive) is cut to size by a
greedy rule — remove the most crowded point, recompute, repeat. Even from 2 000 points lying
exactly on FON's front, every such rule tried (crowding distance, the Euclidean gap, the least
increase of the sum of squared gaps) ends at IGD 3.87–3.90e-3, where 100 points spaced evenly along
the front reach 3.68e-3: a greedy removal cannot undo an early choice. With `final="spread"` (the
default in two objectives) the run instead keeps the unique non-dominated set of *every* point it
evaluated (`Pool`), drops its dominance-resistant members (`EPSILON`, as the archive's), and
returns the points of it nearest to evenly spaced arc lengths along the front (`spread`). Its
points are never dominated by any point the run evaluated, which the last population need not be.

Measured (`python -m cell bench --runs 20 --peer pymoo --problems all --no-progress`, mean IGD,
`final="last"` → "spread"): MOPSO SCH 1.715e-2 → 1.641e-2, FON 3.966e-3 → 3.775e-3, ZDT2 4.71e-3 →
4.44e-3, ZDT1, ZDT3, ZDT6, KUR within 0.5 %; NSGA-II SCH 1.705e-2 → 1.637e-2, KUR 3.401e-2 →
3.301e-2, FON 4.241e-3 → 4.001e-3, ZDT1 1 % higher, ZDT2–ZDT6 within 0.1 %; MOGWO SCH 1.713e-2 →
1.668e-2, FON 3.943e-3 → 3.799e-3, ZDT1 −1.5 %, ZDT2 −1 %, ZDT3 +0.1 %. It costs 2–3 ms a run at
10 000 evaluations (the pool 1.5, the front 1, `spread` 0.7). Measured and not taken (20 seeds):
arc length over objectives normalised to the pool's range (MOPSO ZDT6 3.22e-3 against 3.19e-3; the
reference fronts and IGD are in the objectives' units); no gap rule (MOPSO ZDT6 3.23e-3, NSGA-II
KUR 3.39e-2); targets sharing a row left unfilled (MOPSO ZDT6 3.25e-3, KUR 7.4e-2 against 6.7e-2).
In three or more objectives arc length has no order to follow: the run's own set is returned.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError

#: Dominance-resistant points go (a fraction of each objective's range; see `ArchiveOptions`).
EPSILON = 1e-5
#: Evaluated rows buffered before the pool compacts them to its non-dominated set.
_BUFFER = 20_000


@dataclass(frozen=True)
class RunOptions:
    """What every algorithm's options share: the set a run returns.

    final : "spread" — in two objectives, the points spread evenly by arc length over the
        non-dominated set of every point evaluated (see `cell.moo.select`); in three or more the
        run's own set. "last" — the run's own final set (the last population's non-dominated
        points, or the archive), as the papers return it.
    """

    final: str = "spread"

    def __post_init__(self):
        if self.final not in ("spread", "last"):
            raise InputError(f"final must be 'spread' or 'last', got {self.final!r}")


class Pool:
    """The unique non-dominated set of every point evaluated: `add(X, F)` after each evaluation,
    `front()` at the end. X (n, n_var), F (n, n_obj) float, the problem's units. Each batch keeps
    only its own unique non-dominated rows (copied: the caller may reuse its arrays); the batches
    are merged into the front at the end, or every `_BUFFER` rows kept, so memory stays bounded."""

    def __init__(self):
        from cell.moo._jit_archive import merge_front, unique_front  # numba: only when a run starts

        self._unique_front, self._merge_front = unique_front, merge_front
        self._X, self._F, self._n = [], [], 0
        self.X = self.F = None

    def add(self, X: np.ndarray, F: np.ndarray) -> None:
        F = np.ascontiguousarray(F, dtype=float)
        keep = self._unique_front(F, 0)[0]
        self._X.append(X[keep])
        self._F.append(F[keep])
        self._n += len(keep)
        if self._n >= _BUFFER:
            self._merge(0.0)

    def front(self, epsilon: float = EPSILON) -> tuple[np.ndarray, np.ndarray]:
        """(X, F): the unique non-dominated points evaluated, less dominance-resistant ones (within
        epsilon × range; 0 keeps them). Rows holding +inf count only when every row does."""
        self._merge(epsilon)
        return self.X, self.F

    def _merge(self, epsilon: float) -> None:
        if self._F:
            if self.F is not None:
                self._X.insert(0, self.X)
                self._F.insert(0, self.F)
            X, F = np.concatenate(self._X), np.concatenate(self._F)
            self._X, self._F, self._n = [], [], 0
            keep, self.F, _ = self._merge_front(F[:0], F, float(epsilon))
            self.X = X[keep]


def spread(F: np.ndarray, k: int) -> np.ndarray:
    """Indices (≤ k,) of k rows of a two-objective non-dominated set F (n, 2), spread evenly by arc
    length along it, in the objectives' own units (as IGD and Spacing measure them: objectives in
    units far apart, say newtons and millimetres, weigh as their numbers do; scale them if that is
    not meant).

    The rows are taken in f1 order; a step longer than 50× the median step is a gap between pieces
    of a disconnected front and counts as zero length (as `cell.moo.problems.resample_front`). Each
    of k evenly spaced arc lengths takes its nearest row; where a stretch of the front holds fewer
    rows than targets (so targets share a row), the largest arc gaps between chosen rows are split
    at the row nearest their middle until k rows are chosen or no gap holds a row.
    """
    n = len(F)
    if n <= k:
        return np.arange(n)
    order = np.lexsort((F[:, 1], F[:, 0]))
    G = F[order]
    step = np.sqrt(((G[1:] - G[:-1]) ** 2).sum(axis=1))
    step[step > 50.0 * np.median(step)] = 0.0
    s = np.concatenate([[0.0], np.cumsum(step)])
    chosen = np.unique(_nearest(s, np.linspace(0.0, s[-1], k), 0, n - 1))
    while len(chosen) < k:
        lo, hi = chosen[:-1], chosen[1:]
        inner = hi - lo > 1
        if not inner.any():
            break
        gaps = np.flatnonzero(inner)[np.argsort(-(s[hi] - s[lo])[inner], kind="stable")][: k - len(chosen)]
        mid = 0.5 * (s[lo[gaps]] + s[hi[gaps]])
        chosen = np.unique(np.concatenate([chosen, _nearest(s, mid, lo[gaps] + 1, hi[gaps] - 1)]))
    return np.sort(order[chosen])


def _nearest(s: np.ndarray, t: np.ndarray, lo, hi) -> np.ndarray:
    """For each target t, the index in [lo, hi] of sorted s nearest to it."""
    right = np.clip(np.searchsorted(s, t), lo, hi)
    left = np.clip(right - 1, lo, hi)
    return np.where(np.abs(s[left] - t) < np.abs(s[right] - t), left, right)
