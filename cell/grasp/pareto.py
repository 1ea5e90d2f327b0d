"""`ParetoSet`: the non-dominated robot contacts, their ranking, and the later non-dominated layers.

The pool is every candidate the optimiser evaluated. It is sorted into non-dominated layers
(`cell.moo.non_dominated_rank`; a candidate with an infinite objective comes after every finite one).
Layer 0 is the Pareto set; `layer(i)` gives the i-th, for when no contact of the earlier ones is reachable.

Best compromise (the ranking `order`, `best` = `order[0]`): within a layer, each objective is
oriented for minimisation and normalised to [0, 1] by the layer's min and max (a constant objective
gives 0, an infinite value 1); contacts are ranked by their Euclidean distance to the ideal point
(0, …, 0), ties by candidate index.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from cell.contact import Candidates
from cell.moo import non_dominated_rank


@dataclasses.dataclass(frozen=True, eq=False)
class Pool:
    """Every evaluated candidate: `candidates`, `values` (name → (n,) natural units), `F` (n, n_obj)
    minimised, `rank` (n,) int non-dominated layer of each; `timings` stage → wall time, s."""

    candidates: Candidates
    values: dict
    F: np.ndarray
    rank: np.ndarray
    timings: dict = dataclasses.field(default_factory=dict)


@dataclasses.dataclass(frozen=True, eq=False)
class ParetoSet:
    """One non-dominated layer of robot contacts, world frame, m (k may be 0 past the last layer).

    points : (k, 3) contact points midway between the jaws; normals : (k, 3) outward surface normals
    axes : (k, 3) unit closing axes; widths : (k,) jaw widths, m; approaches : (k, 3) unit approach
    directions (see `cell.contact.Candidates`)
    objectives : name → (k,) values in natural units and sign (area m², com_distance m,
        inertial_load N, force_closure ε)
    best : index of the best compromise (-1 when empty); order : (k,) indices, best first
    index : (k,) indices into the evaluated pool; number : this layer's number (0 = Pareto set)
    pool : everything evaluated (`Pool`), with the planner's per-stage wall times in `pool.timings`
    """

    points: np.ndarray
    normals: np.ndarray
    axes: np.ndarray
    widths: np.ndarray
    approaches: np.ndarray
    objectives: dict
    best: int
    order: np.ndarray
    index: np.ndarray
    number: int
    pool: Pool = dataclasses.field(repr=False)

    def __len__(self) -> int:
        return len(self.widths)

    def layer(self, i: int) -> "ParetoSet":
        """The i-th non-dominated layer of everything evaluated (0 = the Pareto set; empty past the last)."""
        return pareto_layer(self.pool, int(i))


def make_pool(candidates: Candidates, values: dict, F: np.ndarray, timings: dict) -> Pool:
    """Sort evaluated candidates into non-dominated layers; `timings` gains the "sort" stage."""
    start = time.perf_counter()
    rank = non_dominated_rank(F)
    return Pool(candidates, values, F, rank, {**timings, "sort": time.perf_counter() - start})


def compromise_order(F: np.ndarray) -> np.ndarray:
    """Indices (k,) of the rows of F (k, m), minimised, by distance to the normalised ideal point."""
    lo = np.where(np.isfinite(F), F, np.nan)
    low, high = np.nanmin(lo, axis=0, initial=np.inf), np.nanmax(lo, axis=0, initial=-np.inf)
    span = np.where(high > low, high - low, 1.0)
    N = np.where(np.isfinite(F), (F - low) / span, 1.0)
    return np.argsort(np.linalg.norm(N, axis=1), kind="stable")


def pareto_layer(pool: Pool, i: int) -> ParetoSet:
    """The i-th layer of `pool` as a `ParetoSet`."""
    index = np.flatnonzero(pool.rank == i)
    order = compromise_order(pool.F[index]) if len(index) else np.zeros(0, dtype=int)
    cand = pool.candidates.take(index)
    values = {name: _frozen(v[index]) for name, v in pool.values.items()}
    return ParetoSet(points=cand.points, normals=cand.normals, axes=cand.axes, widths=cand.widths,
                     approaches=cand.approaches, objectives=values,
                     best=int(order[0]) if len(order) else -1, order=order, index=index, number=i,
                     pool=pool)


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a
