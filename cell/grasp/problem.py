"""The grasp problem the optimiser sees: a point in the object frame, snapped to the nearest candidate.

Decision vector x (3,): a position in the object frame, m, bounded by the candidates' bounding box.
`evaluate` snaps each x to the nearest candidate (scipy `cKDTree`) and returns that candidate's
precomputed objective row, so 10 000 evaluations are a tree query and a lookup. Working in the object
frame makes the search, hence the result, invariant under a rigid motion of the scene. Every
candidate ever evaluated is recorded in `evaluated`, the pool the Pareto layers are sorted from.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


class ContactProblem:
    """A `cell.moo` problem over a finite candidate set.

    points : (n, 3) float, candidate contact points, m, object frame
    F : (n, n_obj) float, each candidate's objectives, all minimised (+inf allowed)
    """

    def __init__(self, points, F):
        points = np.asarray(points, dtype=float)
        self.F = np.asarray(F, dtype=float)
        self.n_var, self.n_obj = 3, self.F.shape[1]
        self.xl, self.xu = points.min(axis=0), points.max(axis=0)
        self.tree = cKDTree(points)
        self.evaluated = np.zeros(len(points), dtype=bool)

    def snap(self, X) -> np.ndarray:
        """Index (n,) of the candidate nearest each row of X (n, 3), object frame."""
        return self.tree.query(np.asarray(X, dtype=float))[1]

    def evaluate(self, X) -> np.ndarray:
        """Objectives (n, n_obj) of the candidates nearest X (n, 3); records them as evaluated."""
        index = self.snap(X)
        self.evaluated[index] = True
        return self.F[index]
