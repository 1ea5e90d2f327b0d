"""The external archive with an adaptive hypercube grid, shared by MOPSO and MOGWO.

Coello Coello, Pulido & Lechuga (2004), section III: the archive keeps the non-dominated points
found so far, at most `capacity`. Objective space is divided into `n_div` equal intervals per
objective over the archive's extent, widened by `inflation` × its range on each side; the grid
follows the archive as it moves (adaptive). When the archive overflows, points are removed from the
most crowded hypercubes first; leaders are drawn by roulette over occupied hypercubes with
probability ∝ 1 / count^pressure (Coello's fitness 10 / count is pressure 1), then uniformly within
the chosen hypercube. With `truncation="crowding"` an overflowing archive instead loses its least
crowded points first (crowding distance, as SMPSO's archive); the grid still serves the leaders.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.dominance import crowding_truncate, unique_non_dominated


@dataclass(frozen=True)
class ArchiveOptions:
    """The archive's options, shared by `MOPSOOptions` and `MOGWOOptions`.

    archive_size : archive capacity, the size of the returned set (None: pop_size).
    n_div : grid intervals per objective. inflation : grid widening (a fraction of the range).
    pressure : leader roulette weight 1/count^pressure.
    archive : "grid" (truncation in the most crowded hypercubes, the papers') or "crowding"
        (least crowding distance first, as SMPSO's archive).
    """

    archive_size: int | None = None
    n_div: int = 10
    inflation: float = 0.1
    pressure: float = 1.0
    archive: str = "grid"

    def __post_init__(self):
        if self.archive_size is not None and int(self.archive_size) < 1:
            raise InputError(f"archive_size must be a positive integer or None, got {self.archive_size!r}")
        if int(self.n_div) < 1:
            raise InputError(f"n_div must be a positive integer, got {self.n_div!r}")
        if self.inflation < 0:
            raise InputError(f"inflation must be >= 0, got {self.inflation!r}")
        if self.archive not in ("grid", "crowding"):
            raise InputError(f"archive must be 'grid' or 'crowding', got {self.archive!r}")

    def make_archive(self, pop_size: int, rng: np.random.Generator) -> "GridArchive":
        return GridArchive(self.archive_size or pop_size, self.n_div, self.inflation, rng, self.archive,
                           self.pressure)


class GridArchive:
    """Archive of non-dominated points (`X` (k, n_var), `F` (k, n_obj)) with a hypercube grid."""

    def __init__(self, capacity: int, n_div: int, inflation: float, rng: np.random.Generator,
                 truncation: str = "grid", pressure: float = 1.0):
        self.capacity, self.n_div, self.inflation, self.rng = int(capacity), int(n_div), float(inflation), rng
        self.truncation, self.pressure = truncation, float(pressure)
        self.X = None
        self.F = None
        self._cells = None  # (k,) int hypercube index of each member, set by _grid
        self._cum = None  # (k,) cumulative roulette weights of the members

    def __len__(self) -> int:
        return 0 if self.F is None else len(self.F)

    def update(self, X: np.ndarray, F: np.ndarray) -> None:
        """Add candidates, keep the non-dominated ones (one copy of identical F), truncate to capacity."""
        if self.F is not None:
            X = np.concatenate([self.X, X])
            F = np.concatenate([self.F, F])
        keep = unique_non_dominated(F)
        X, F = X[keep], F[keep]
        excess = len(F) - self.capacity
        cells = None
        if excess > 0:
            if self.truncation == "grid":
                cells = self._grid(F)
                keep = self._truncate(cells, excess)
                cells = cells[keep]  # the grid of the full set, until the next update
            else:
                keep = crowding_truncate(F, excess)
            X, F = X[keep], F[keep]
        self.X, self.F = X, F
        self._cells = self._grid(F) if cells is None else cells
        # the leaders' roulette, per member: a cell's weight 1/count^pressure shared by its members
        cells = _dense(self._cells)
        count = np.bincount(cells)[cells]
        self._cum = np.cumsum(count ** -(self.pressure + 1.0))

    def _grid(self, F: np.ndarray) -> np.ndarray:
        """(k,) int hypercube index of each row of F on the grid spanning F (inflated)."""
        if math.isfinite(F.sum()):
            C = np.ascontiguousarray(F.T)  # per objective: reductions along rows cost a third
            lo, hi, G = C.min(axis=1), C.max(axis=1), F
        else:
            finite = np.isfinite(F)
            rows = finite.all(axis=1)
            E = F[rows] if rows.any() else np.zeros((1, F.shape[1]))
            lo, hi = E.min(axis=0), E.max(axis=0)
            G = np.where(finite, F, hi)  # +inf rows (only when all are) go to the top cell
        span = hi - lo
        span[span <= 0] = 1.0
        scale = self.n_div / (span * (1.0 + 2.0 * self.inflation))
        idx = ((G - (lo - self.inflation * span)) * scale).astype(np.int64)
        np.minimum(idx, self.n_div - 1, out=idx)  # >= 0 by construction
        cells = idx[:, 0]
        for j in range(1, idx.shape[1]):
            cells = cells * self.n_div + idx[:, j]
        return cells

    def _truncate(self, cells: np.ndarray, excess: int) -> np.ndarray:
        """Indices kept after removing `excess` members, from the most crowded cells first.

        Removal is water-filling: a member's key is its cell's count minus its (random) place in
        the cell, so removing the largest keys first always takes from a currently fullest cell;
        ties are broken at random.
        """
        k = len(cells)
        cells = _dense(cells)
        tie = self.rng.random((2, k))
        order = np.argsort(cells + tie[0])  # by cell, in random order within each (ids < 2^16)
        c = cells[order]
        count = np.bincount(c)
        start = np.cumsum(count) - count  # first place of each cell in `order`
        key = count[c] - (np.arange(k) - start[c]) + tie[1]  # count − place, random among equals
        keep = np.ones(k, dtype=bool)
        keep[order[np.argpartition(key, k - excess)[k - excess:]]] = False
        return np.flatnonzero(keep)

    def leaders(self, size: int) -> np.ndarray:
        """`size` archive indices drawn by roulette on hypercube density (sparser cells likelier):
        a cell with probability ∝ 1/count^pressure, then a member of it uniformly."""
        cum = self._cum
        pick = np.searchsorted(cum, self.rng.random(size) * cum[-1], side="right")
        return np.minimum(pick, len(cum) - 1, out=pick)


def _dense(cells: np.ndarray) -> np.ndarray:
    """Hypercube indices as small non-negative ints (below 2^16), for `bincount`; order kept."""
    return cells if cells.max() < 1 << 16 else np.unique(cells, return_inverse=True)[1].ravel()
