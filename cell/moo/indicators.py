"""Quality indicators of an approximation set F against a true front P (every objective minimised).

F : (n, n_obj) float, the set found; P : (p, n_obj) float, points of the true Pareto front (e.g.
`problem.pareto_front(1000)`). All are computed in raw objective space; rows must be finite.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from cell.errors import InputError


def _points(F, name: str, n_obj: int | None = None) -> np.ndarray:
    F = np.asarray(F, dtype=float)
    if F.ndim != 2 or len(F) == 0 or (n_obj is not None and F.shape[1] != n_obj):
        want = f"(n, {n_obj})" if n_obj is not None else "(n, n_obj)"
        raise InputError(f"{name} must be a non-empty {want} array of objective vectors, got shape {F.shape}")
    if not np.isfinite(F).all():
        row = int(np.flatnonzero(~np.isfinite(F).all(axis=1))[0])
        raise InputError(f"{name} row {row} is not finite ({F[row]}); indicators need finite objectives")
    return F


def gd(F, P) -> float:
    """Generational distance (Van Veldhuizen & Lamont 1998): GD = √(Σᵢ dᵢ²) / n.

    dᵢ is the Euclidean distance from the i-th of the n points of F to the nearest point of P.
    0 when every point of F lies on P.
    """
    F = _points(F, "F")
    P = _points(P, "P", F.shape[1])
    d = cKDTree(P).query(F)[0]
    return float(np.sqrt((d**2).sum()) / len(F))


def igd(F, P) -> float:
    """Inverted generational distance: IGD = (1/p) Σⱼ dⱼ, the mean Euclidean distance from each
    of the p points of P to the nearest point of F. Small only if F is both close to and spread
    over the whole front."""
    F = _points(F, "F")
    P = _points(P, "P", F.shape[1])
    return float(cKDTree(F).query(P)[0].mean())


def spacing(F) -> float:
    """Spacing (Schott 1995): SP = √( 1/(n−1) Σᵢ (d̄ − dᵢ)² ), the standard deviation of the gaps.

    dᵢ = min_{j≠i} Σₘ |fᵢₘ − fⱼₘ| is the L1 distance from point i to its nearest other point of F
    and d̄ their mean; 0 for evenly spaced points. NaN when F has fewer than 2 points.
    """
    F = _points(F, "F")
    n = len(F)
    if n < 2:
        return float("nan")
    d = cKDTree(F).query(F, k=2, p=1)[0][:, 1]
    return float(np.sqrt(((d.mean() - d) ** 2).sum() / (n - 1)))


def hv(F, ref) -> float:
    """Hypervolume: the measure of the region dominated by F and bounded by the point `ref`.

    ref : (n_obj,) float; points of F not strictly better than ref in every objective add nothing.
    Computed by `moocore.hypervolume` (exact; O(n log n) in 2 and 3 objectives). Larger is better.
    """
    import moocore

    F = _points(F, "F")
    ref = np.asarray(ref, dtype=float)
    if ref.shape != (F.shape[1],) or not np.isfinite(ref).all():
        raise InputError(f"ref must be a finite ({F.shape[1]},) reference point, got {ref!r}")
    return float(moocore.hypervolume(F, ref=ref))
