"""Pareto dominance: non-dominated filtering, non-dominated sorting, crowding distance.

Every objective is minimised. Point a dominates b when a <= b in every objective and a < b in at
least one; identical points do not dominate each other. A row holding `+inf` is a degenerate,
infinitely bad point: it is dominated by every all-finite row (whatever its other entries), and
such rows are compared with one another only when no finite row exists. NaN and `-inf` are errors.

Every function takes `F : (n, n_obj) float` (a 1-D array is one objective) and is exact for any n.
The filtering is moocore's C code (`is_nondominated`, O(n log n) in two and three objectives), so
the grasp search's front needs no compiler; the archives of MOPSO and MOGWO filter with their own
kernel (`cell.moo._jit_archive.unique_front`: it skips the member-member checks an archive never
needs, and is tested against moocore). The sorting, the crowding distance and the truncation are the
compiled kernels of `cell.moo._jit`, which the engine's hot loops call too: one implementation each.
"""

from __future__ import annotations

import math

import moocore
import numpy as np

from cell.errors import InputError


def as_objectives(F, name: str = "F") -> np.ndarray:
    """F as a float (n, n_obj) array; raises `InputError` naming `name` on a bad shape, NaN or -inf."""
    F = np.asarray(F, dtype=float)
    if F.ndim == 1:
        F = F[:, None]
    if F.ndim != 2:
        raise InputError(f"{name} must be an (n, n_obj) array of objective values, got shape {F.shape}")
    total = F.sum()  # one reduction: NaN or -inf anywhere shows here (math: numpy's scalar ufuncs cost µs)
    if math.isnan(total) or total == -math.inf:
        for bad, what in ((np.isnan(F), "NaN"), (np.isneginf(F), "-inf")):
            if bad.any():
                row = int(np.flatnonzero(bad.any(axis=1))[0])
                raise InputError(f"{name} holds {what} (first in row {row}); objectives must be numbers or +inf")
    return F


def _finite_rows(F: np.ndarray) -> np.ndarray | None:
    """Mask of the all-finite rows, or None when every row is finite (the common, fast case)."""
    return None if math.isfinite(F.sum()) else np.isfinite(F).all(axis=1)


def _nd(F: np.ndarray, keep_weakly: bool) -> np.ndarray:
    n, m = F.shape
    if n <= 1:
        return np.ones(n, dtype=bool)
    if m == 1:
        low = F[:, 0] == F[:, 0].min()
        if not keep_weakly:
            low[np.flatnonzero(low)[1:]] = False
        return low
    return moocore.is_nondominated(F, keep_weakly=keep_weakly)


def _nd_split(F: np.ndarray, keep_weakly: bool) -> np.ndarray:
    finite = _finite_rows(F)
    if finite is None or not finite.any():
        return _nd(F, keep_weakly)
    mask = np.zeros(len(F), dtype=bool)
    mask[finite] = _nd(F[finite], keep_weakly)
    return mask


def non_dominated(F) -> np.ndarray:
    """Mask (n,) bool of the rows of F that no other row dominates (identical rows all kept).

    Rows holding +inf are kept only if every row holds +inf.
    """
    return _nd_split(as_objectives(F), keep_weakly=True)


def unique_non_dominated(F) -> np.ndarray:
    """Indices (k,) int, ascending, of the non-dominated rows of F with one copy (the first) of
    identical rows: the set an archive keeps."""
    return np.flatnonzero(_nd_split(as_objectives(F), keep_weakly=False))


def non_dominated_rank(F) -> np.ndarray:
    """Non-dominated sorting: the index (n,) int64 of each row's front, 0 = the non-dominated set.

    Front k+1 is the non-dominated set once fronts 0..k are removed; identical rows share a front.
    Rows holding +inf come after every finite row (their fronts numbered on from the last finite one).
    The compiled kernel `cell.moo._jit.pareto_rank` (efficient non-dominated sort, O(n log n) in two
    objectives), which NSGA-II's survival calls too.
    """
    from cell.moo._jit import pareto_rank

    return pareto_rank(np.ascontiguousarray(as_objectives(F)))


def crowding_distance(F, groups=None) -> np.ndarray:
    """Crowding distance of Deb et al. (2002), within each group (front) separately.

    F : (n, n_obj) float (+inf entries count as 0). groups : (n,) int labels (e.g. ranks) or None
    (one group). Returns (n,) float: for each objective, the gap between a point's two neighbours
    in that objective divided by the group's range in it, summed over objectives; the first and
    last point of a group in any objective (and every point of a group of <= 2) get +inf. An
    objective with zero range in a group adds nothing. A row identical to an earlier row of its
    group gets 0 and is left out of its neighbours' gaps (as pymoo), so copies of a front's end
    do not all inherit its +inf.
    """
    from cell.moo._jit import crowding

    F = np.ascontiguousarray(_finite_or_zero(as_objectives(F)))
    return crowding(F, np.zeros(len(F), dtype=np.int64) if groups is None else np.asarray(groups))


def _finite_or_zero(F: np.ndarray) -> np.ndarray:
    return F if _finite_rows(F) is None else np.where(np.isfinite(F), F, 0.0)


def crowding_truncate(F, excess: int) -> np.ndarray:
    """Indices (k − excess,) ascending of the rows of F (k, n_obj) kept after removing `excess` of
    least crowding distance: an archive's or a last front's truncation (SMPSO's archive).

    Degenerate (+inf) rows go first, then copies of an identical row (crowding 0). Then the rows go
    one at a time, the least crowded first (ties: the lower in f1, then the lower index), the
    crowding distances recomputed after each removal ("remove one, recompute"), so the survivors
    stay evenly spread: removal by one-shot crowding opens gaps where neighbours go together.
    A removal changes only its neighbours' distances (the ends, +inf, stay), which `_truncate`
    updates; once every remaining row is an end, the distances are recomputed in full.
    """
    return _truncate(as_objectives(F), excess)[0]


def truncate_with_crowding(F: np.ndarray, excess: int) -> tuple[np.ndarray, np.ndarray | None]:
    """`crowding_truncate` of a checked F (`as_objectives`), and the crowding distances (k − excess,)
    of the rows kept, exactly `crowding_distance(F[kept])`, when the one-by-one removal ran (None
    otherwise: nothing or only +inf rows and copies removed, or ends only left at the last)."""
    return _truncate(F, excess)


def _truncate(F: np.ndarray, excess: int):
    """`truncate_with_crowding` of a checked F: the compiled kernel `cell.moo._jit.truncate` (the
    one-by-one removal on doubly linked objective orders, a removal recomputing its neighbours'
    distances by the same sum in the same order as `crowding_distance`), which NSGA-II's survival
    calls too."""
    n = len(F)
    if excess <= 0:
        return np.arange(n), None
    if excess > n:
        raise InputError(f"cannot remove {excess} of {n} rows")
    from cell.moo._jit import truncate

    alive, cd, exact = truncate(np.ascontiguousarray(F), excess)
    kept = np.flatnonzero(alive)
    return kept, (cd[kept] if exact else None)
