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

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.moo.dominance import as_objectives
from cell.moo.select import EPSILON, RunOptions


@dataclass(frozen=True)
class ArchiveOptions(RunOptions):
    """The archive's options, shared by `MOPSOOptions` and `MOGWOOptions` (and `final`, `RunOptions`).

    archive_size : archive capacity, the size of the returned set (None: pop_size).
    n_div : grid intervals per objective. inflation : grid widening (a fraction of the range).
    pressure : leader roulette weight 1/count^pressure.
    archive : "grid" (truncation in the most crowded hypercubes, the papers') or "crowding"
        (least crowding distance first, as SMPSO's archive).
    epsilon : dominance-resistant members go (`cell.moo._jit_archive.resistant`: another member is
        within epsilon × the archive's range of it or better in every objective and better by more
        somewhere); 0 keeps every non-dominated point (the papers' archive).
    final : the set returned (`RunOptions`).

    Why epsilon: on ZDT6 the archive kept 1–2 points with f1 a hair below the front's end and f2
    up to 7.8 (the front's is at most 0.92): non-dominated, far from the front, and stretching the
    crowding's and the grid's normalisation of f2 eightfold, so the truncation spread the rest
    evenly in f1 alone. Measured (`cell bench --runs 20 --problems all --algorithms mopso,mogwo`,
    mean IGD without → with epsilon 1e-5): MOPSO ZDT6 3.41e-3 → 3.20e-3, DTLZ2 8.51e-2 → 8.08e-2,
    DTLZ4 0.266 → 0.191, SCH, KUR, ZDT1, DTLZ3, DTLZ7 0.2–3 % lower; FON 0.6 %, ZDT2 0.8 %, ZDT3
    1.6 % higher, ZDT4 4 % (its spread is 60 %). MOGWO ZDT6 0.476 → 0.326, DTLZ4 0.145 → 0.067,
    DTLZ2 −3 %; ZDT1 and ZDT3 3 % higher. Over 10 seeds 1e-6 helps ZDT6 less (3.26e-3) and 1e-4 no
    more (3.16e-3) while FON loses 0.9 % and SCH 1.7 % (the fronts' flat ends lose points).
    """

    archive_size: int | None = None
    n_div: int = 10
    inflation: float = 0.1
    pressure: float = 1.0
    archive: str = "grid"
    epsilon: float = EPSILON

    def __post_init__(self):
        super().__post_init__()
        if self.archive_size is not None and int(self.archive_size) < 1:
            raise InputError(f"archive_size must be a positive integer or None, got {self.archive_size!r}")
        if int(self.n_div) < 1:
            raise InputError(f"n_div must be a positive integer, got {self.n_div!r}")
        if self.inflation < 0:
            raise InputError(f"inflation must be >= 0, got {self.inflation!r}")
        if self.archive not in ("grid", "crowding"):
            raise InputError(f"archive must be 'grid' or 'crowding', got {self.archive!r}")
        if not 0.0 <= self.epsilon < 1.0:
            raise InputError(f"epsilon must be in [0, 1) (a fraction of the archive's range), got {self.epsilon!r}")

    def make_archive(self, pop_size: int, rng: np.random.Generator) -> "GridArchive":
        return GridArchive(self.archive_size or pop_size, self.n_div, self.inflation, rng, self.archive,
                           self.pressure, self.epsilon)


class GridArchive:
    """Archive of non-dominated points (`X` (k, n_var), `F` (k, n_obj)) with a hypercube grid;
    `epsilon` > 0 also drops dominance-resistant points (see `ArchiveOptions`; 0: none dropped)."""

    def __init__(self, capacity: int, n_div: int, inflation: float, rng: np.random.Generator,
                 truncation: str = "grid", pressure: float = 1.0, epsilon: float = 0.0):
        self.capacity, self.n_div, self.inflation, self.rng = int(capacity), int(n_div), float(inflation), rng
        self.truncation, self.pressure, self.epsilon = truncation, float(pressure), float(epsilon)
        self.X = None
        self.F = None
        self._cells = None  # (k,) int hypercube index of each member (`_jit_archive.grid_cells`)
        self._cum = None  # (k,) cumulative roulette weights of the members

    def __len__(self) -> int:
        return 0 if self.F is None else len(self.F)

    def update(self, X: np.ndarray, F: np.ndarray) -> None:
        """Add candidates, keep the non-dominated ones (one copy of identical F) but the
        dominance-resistant ones, truncate to capacity.

        Compiled calls (`cell.moo._jit_archive`, `cell.moo._jit.truncate`): the filters, then the
        crowding truncation or the grid's (its random ties drawn here: they depend on how many the
        filter kept), the members' hypercubes and the leaders' roulette.
        """
        from cell.moo._jit import truncate
        from cell.moo._jit_archive import gather, merge_front, settle

        old_X, old_F = (X[:0], F[:0]) if self.F is None else (self.X, self.F)
        keep, G, bad = merge_front(old_F, F, self.epsilon)
        if bad >= 0:
            as_objectives(np.concatenate([old_F, F]))  # raises, naming the row and what it holds
        excess = len(G) - self.capacity
        alive, tie = _ALL, _NO_TIES
        if excess > 0 and self.truncation == "crowding":
            alive = truncate(G, excess)[0]
        elif excess > 0:
            tie = self.rng.random((2, len(G)))
        rows, self.F, self._cells, self._cum = settle(G, keep, alive, self.capacity, tie, self.n_div,
                                                      self.inflation, self.pressure)
        self.X = gather(old_X, X, rows)

    def leaders(self, size: int) -> np.ndarray:
        """`size` archive indices drawn by roulette on hypercube density (sparser cells likelier):
        a cell with probability ∝ 1/count^pressure, then a member of it uniformly."""
        from cell.moo._jit_archive import roulette_picks

        return roulette_picks(self._cum, self.rng.random(size))


_NO_TIES = np.empty((2, 0))  # no grid truncation, no draws
_ALL = np.empty(0, dtype=bool)  # no crowding truncation
