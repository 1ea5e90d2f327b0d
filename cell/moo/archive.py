"""The external archive with an adaptive hypercube grid, shared by MOPSO and MOGWO.

Coello Coello, Pulido & Lechuga (2004), section III: the archive keeps the non-dominated points
found so far, at most `capacity`. Objective space is divided into `n_div` equal intervals per
objective over the archive's extent, widened by `inflation` × its range on each side; the grid
follows the archive as it moves (adaptive). When the archive overflows, points are removed from the
most crowded hypercubes first; leaders are drawn by roulette over occupied hypercubes with
probability ∝ 1 / count^pressure (Coello's fitness 10 / count is pressure 1), then uniformly within
the chosen hypercube.
"""

from __future__ import annotations

import numpy as np

from cell.moo.pareto import _non_dominated


class GridArchive:
    """Archive of non-dominated points (`X` (k, n_var), `F` (k, n_obj)) with a hypercube grid."""

    def __init__(self, capacity: int, n_div: int, inflation: float, rng: np.random.Generator):
        self.capacity, self.n_div, self.inflation, self.rng = int(capacity), int(n_div), float(inflation), rng
        self.X = None
        self.F = None
        self._cells = None  # (k,) int hypercube index of each member, set by _grid

    def __len__(self) -> int:
        return 0 if self.F is None else len(self.F)

    def update(self, X: np.ndarray, F: np.ndarray) -> None:
        """Add candidates, keep the non-dominated ones (one copy of identical F), truncate by grid."""
        if self.F is not None:
            X = np.concatenate([self.X, X])
            F = np.concatenate([self.F, F])
        keep = _non_dominated(F)
        X, F = X[keep], F[keep]
        # one copy of identical objective vectors (the archive's oldest)
        order = np.lexsort(F.T[::-1])
        S = F[order]
        dup = np.zeros(len(F), dtype=bool)
        dup[1:] = (S[1:] == S[:-1]).all(axis=1)
        if dup.any():
            keep = np.sort(order[~dup])
            X, F = X[keep], F[keep]
        self.X, self.F = X, F
        cells = self._grid(F)
        excess = len(F) - self.capacity
        if excess > 0:
            keep = self._truncate(cells, excess)
            self.X, self.F = X[keep], F[keep]
            cells = self._grid(self.F)
        self._cells = cells

    def _grid(self, F: np.ndarray) -> np.ndarray:
        """(k,) int hypercube index of each row of F on the grid spanning F (inflated)."""
        G = np.where(np.isfinite(F), F, np.nan)
        lo = np.nanmin(G, axis=0) if np.isfinite(G).any() else np.zeros(F.shape[1])
        hi = np.nanmax(G, axis=0) if np.isfinite(G).any() else np.ones(F.shape[1])
        lo = np.where(np.isfinite(lo), lo, 0.0)
        hi = np.where(np.isfinite(hi), hi, 1.0)
        span = hi - lo
        span = np.where(span > 0, span, 1.0)
        lo = lo - self.inflation * span
        width = span * (1.0 + 2.0 * self.inflation) / self.n_div
        G = np.where(np.isfinite(F), F, hi)  # +inf rows (only when all are) go to the top cell
        idx = np.clip(((G - lo) / width).astype(np.int64), 0, self.n_div - 1)
        weights = self.n_div ** np.arange(F.shape[1] - 1, -1, -1, dtype=np.int64)
        return idx @ weights

    def _truncate(self, cells: np.ndarray, excess: int) -> np.ndarray:
        """Indices kept after removing `excess` members, from the most crowded cells first.

        Removal is water-filling: a member's key is its cell's count minus its (random) place in
        the cell, so removing the largest keys first always takes from a currently fullest cell;
        ties are broken at random.
        """
        k = len(cells)
        tie = self.rng.random(k)
        order = np.lexsort((tie, cells))
        c = cells[order]
        start = np.ones(k, dtype=bool)
        start[1:] = c[1:] != c[:-1]
        first = np.flatnonzero(start)
        gid = np.cumsum(start) - 1
        counts = np.diff(np.append(first, k))
        place = np.arange(k) - first[gid]
        key = np.empty(k, dtype=np.int64)
        key[order] = counts[gid] - place
        removal = np.lexsort((self.rng.random(k), -key))
        return np.sort(removal[excess:])

    def leaders(self, size: int, pressure: float) -> np.ndarray:
        """`size` archive indices drawn by roulette on hypercube density (sparser cells likelier)."""
        cells = self._cells
        order = np.argsort(cells, kind="stable")
        c = cells[order]
        start = np.ones(len(c), dtype=bool)
        start[1:] = c[1:] != c[:-1]
        first = np.flatnonzero(start)
        counts = np.diff(np.append(first, len(c)))
        p = counts.astype(float) ** -pressure
        cum = np.cumsum(p)
        pick = np.searchsorted(cum, self.rng.random(size) * cum[-1], side="right")
        pick = np.minimum(pick, len(first) - 1)
        within = (self.rng.random(size) * counts[pick]).astype(np.int64)
        return order[first[pick] + within]
