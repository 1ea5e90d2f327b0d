"""Smallest distance from the robot to each body region of the person over a motion (coal, m).

The minimum over every sample, robot collision geometry and `BodyPart` capsule of the region, to
within `tolerance`, found by best-first branch and bound over bounds of each (sample, geometry,
capsule) triple, each never above the next:

1. at anchor samples, about every `ANCHOR` m of the link-step bound (`cell.motion.sweep`), the
   distance between a capsule around the geometry (`enclosing_capsules`) and the body's capsule —
   first between their bounding spheres, the capsules' own only where the sphere's bound comes
   within reach of the region's first exact answer; at the samples between, the nearest anchors'
   bounds less the geometry's link-step bound to them (`cell.motion.sweep.geometry_radii`): the
   capsule lies within the geometry's bounding sphere's reach and moves no farther than that, and
   a distance changes no faster than the points move;
2. the distance from the geometry's convex hull (`hulls`: the mesh's hull contains the mesh) to the
   capsule, a GJK query about 10× cheaper than the mesh's (a primitive geometry is its own hull: the
   answer is exact);
3. the exact `coal.distance` of the mesh.

Any answer d at a sample also bounds the same geometry and capsule at a sample its own link-step
bound Δ away from below (d − Δ). Triples are refined in increasing order of their bound until it
exceeds the smallest exact distance d found less `tolerance(d)` = max(`TOLERANCE`, `RELATIVE`·d); the
answer is the smaller of that distance and the bounds of the triples left unrefined: never above the
exact minimum over the samples, at most `tolerance` below it. Distances are between surfaces; 0 means
touching or intersecting. Base frame q, world frame geometry.
"""

from __future__ import annotations

import functools
import heapq

import coal
import numpy as np
import pinocchio as pin

from cell.geometry import segment_distance
from cell.motion.sweep import geometry_radii
from cell.reach.collision import capsule
from cell.reach.robots import Robot

#: m, link-step bound between two anchor samples of the first bound.
ANCHOR = 0.08
#: m, the answer may be this much below the exact minimum over the samples (never above it): the
#: default `[motion].link_step`, the resolution of the samples themselves.
TOLERANCE = 0.01
#: The answer may also be this fraction of itself below: 1 cm up to 0.2 m, 5 cm at 1 m (the
#: clearance matters most where it is small; far from the body, a few centimetres change nothing).
RELATIVE = 0.05
#: Sorted triples taken at a time, dropping those an answer has raised since (fewer Python steps).
CHUNK = 32


@functools.lru_cache(maxsize=16)
def hulls(robot: Robot) -> tuple:
    """The convex hull (`coal.Convex`) of each mesh of `robot.collision_model`, in the geometry's own
    frame; None for a primitive geometry (box, cylinder, ...: convex already). Built once a robot."""
    return tuple(coal.Convex.convexHull(list(np.asarray(g.geometry.vertices(), dtype=float)), False, "Qt")
                 if isinstance(g.geometry, coal.BVHModelBase) else None for g in robot.collision_model.geometryObjects)


@functools.lru_cache(maxsize=16)
def enclosing_capsules(robot: Robot) -> tuple[np.ndarray, np.ndarray]:
    """A capsule around each geometry of `robot.collision_model`: segment ends (G, 2, 3) m in the
    parent joint's frame, radii (G,) m. Its axis is the principal axis of the mesh's vertices (of a
    primitive's local AABB corners) through the AABB centre, its ends the extreme projections on it,
    its radius the largest distance of a vertex from the axis: every vertex, hence the convex
    geometry or the mesh's hull, lies inside it; both ends lie within the AABB's bounding sphere."""
    ends, radii = [], []
    for g in robot.collision_model.geometryObjects:
        shape = g.geometry
        shape.computeLocalAABB()
        if isinstance(shape, coal.BVHModelBase):
            points = np.asarray(shape.vertices(), dtype=float)
        else:
            lo, hi = np.asarray(shape.aabb_local.min_), np.asarray(shape.aabb_local.max_)
            points = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        centre = np.asarray(shape.aabb_center, dtype=float)
        axis = np.linalg.svd(points - points.mean(axis=0), full_matrices=False)[2][0]
        t = (points - centre) @ axis
        radius = np.linalg.norm(points - centre - t[:, None] * axis, axis=1).max()
        local = centre + np.outer([t.min(), t.max()], axis)
        ends.append(local @ g.placement.rotation.T + g.placement.translation)
        radii.append(radius)
    ends, radii = np.array(ends), np.array(radii)
    ends.flags.writeable = radii.flags.writeable = False          # cached: shared by every call
    return ends, radii


def tolerance(d: float) -> float:
    """m, how far below the exact minimum d (m) over the samples an answer may lie."""
    return max(TOLERANCE, RELATIVE * d)


def clearances(robot: Robot, oMbase: np.ndarray, Q: np.ndarray, parts) -> dict[str, float]:
    """region → smallest robot–region distance over the rows of Q (k, nq), m; {} without parts."""
    if not parts:
        return {}
    model, gm = robot.model, robot.collision_model
    geometries = [g.geometry for g in gm.geometryObjects]
    hull = hulls(robot)
    parent = np.array([g.parentJoint for g in gm.geometryObjects])
    jMg = np.array([g.placement.homogeneous for g in gm.geometryObjects])               # (G, 4, 4)
    ends, around = enclosing_capsules(robot)                                            # (G, 2, 3), (G,)
    data = model.createData()
    regions = {region: np.flatnonzero([p.region == region for p in parts]) for region in dict.fromkeys(
        p.region for p in parts)}

    per = np.concatenate([np.zeros((1, gm.ngeoms)), np.cumsum(np.abs(np.diff(Q, axis=0)) @ geometry_radii(robot).T,
                                                               axis=0)])             # (k, G) per geometry
    cum = per.max(axis=1)
    anchors = np.unique(np.concatenate([np.searchsorted(cum, np.arange(0.0, cum[-1], ANCHOR)), [len(Q) - 1]]))
    M = np.empty((len(anchors), gm.ngeoms, 4, 4))
    for e, i in enumerate(anchors):
        pin.forwardKinematics(model, data, Q[i])
        M[e] = (oMbase @ np.array([m.homogeneous for m in data.oMi]))[parent]
    seg = np.einsum("egij,gkj->egki", M[..., :3, :3], ends) + M[:, :, None, :3, 3]       # (E, G, 2, 3)
    a = np.array([p.a for p in parts], dtype=float)
    b = np.array([p.b for p in parts], dtype=float)
    r = np.array([p.radius for p in parts], dtype=float)
    capsules = [(shape, coal.Transform3s(oMc.rotation, oMc.translation))
                for shape, oMc in (capsule(np.asarray(p.a, dtype=float), np.asarray(p.b, dtype=float), p.radius)
                                   for p in parts)]
    request, placed = coal.DistanceRequest(), [-1]

    def distance(i: int, g: int, p: int, exact: bool) -> float:
        """m, geometry g (its mesh if `exact`, else its hull) to capsule p at sample i."""
        if placed[0] != i:
            pin.forwardKinematics(model, data, Q[i])
            placed[0] = i
        m = oMbase @ data.oMi[int(parent[g])].homogeneous @ jMg[g]
        shape = geometries[g] if exact or hull[g] is None else hull[g]
        d = coal.distance(shape, coal.Transform3s(m[:3, :3], m[:3, 3]), capsules[p][0], capsules[p][1],
                          request, coal.DistanceResult())
        return max(float(d), 0.0)

    # The capsules' bounding spheres first, (E, G, P); the capsules' own distance only where a sphere
    # comes within reach of its region's first exact answer (which bounds the minimum from above),
    # less the link-step bound to the anchors on either side: beyond it no sample between can be
    # the minimum, and the sphere's bound does.
    centre, half = seg.mean(axis=2), 0.5 * np.linalg.norm(ends[:, 1] - ends[:, 0], axis=1)
    bound = segment_distance(centre[:, :, None], a, b) - (half + around)[None, :, None] - r

    upper, first = np.empty(len(parts)), {}
    for region, cols in regions.items():
        e, g, c = np.unravel_index(int(np.argmin(bound[..., cols])), (len(anchors), gm.ngeoms, len(cols)))
        first[region] = int(anchors[e]), int(g), int(c)
        upper[cols] = distance(int(anchors[e]), int(g), int(cols[c]), True)
    step = np.abs(np.diff(per[anchors], axis=0))                                         # (E - 1, G)
    reach = np.maximum(np.vstack([step, step[-1:]]), np.vstack([step[:1], step]))          # (E, G)
    e, g, p = np.nonzero(bound < upper + reach[..., None])
    bound[e, g, p] = _segments_distance(seg[e, g, 0], seg[e, g, 1], a[p], b[p]) - around[g] - r[p]
    right = np.minimum(np.searchsorted(anchors, np.arange(len(Q))), len(anchors) - 1)
    left = np.where(anchors[right] == np.arange(len(Q)), right, np.maximum(right - 1, 0))
    lower = np.maximum(bound[left] - np.abs(per - per[anchors[left]])[..., None],
                       bound[right] - np.abs(per[anchors[right]] - per)[..., None])      # (k, G, P)

    return {region: _smallest(lower[..., cols], per, [h is None for h in hull],
                              lambda i, g, c, exact, cols=cols: distance(i, g, int(cols[c]), exact),
                              first[region], float(upper[cols[0]])) for region, cols in regions.items()}


def _smallest(bounds: np.ndarray, per: np.ndarray, convex: list[bool], distance, first: tuple[int, int, int],
              best: float) -> float:
    """The least distance of the module docstring over one region's triples, m.

    bounds : (k, G, C) lower bounds by sample, geometry and capsule; per : (k, G) cumulative
    link-step bound of each geometry (m); convex : (G,) the geometry is its own hull;
    distance(i, g, c, exact) → m, the hull's (exact False) or the mesh's distance; best : m, the
    exact distance of the triple `first` (i, g, c): an upper bound of the answer."""
    shape = bounds.shape
    flat = bounds.ravel().copy()

    def cut(best: float) -> float:
        """A triple bounded at or above this cannot change the answer (increasing in `best`)."""
        return best - tolerance(best)

    stride = shape[1] * shape[2]                        # flat index of (i, g, c): i·stride + g·C + c

    def answered(f: int, d: float) -> None:
        """Answer d at triple f bounds its geometry and capsule at every sample (d − Δ)."""
        i, gc = divmod(f, stride)
        g = gc // shape[2]
        column = flat[gc::stride]                       # a view: the triple's bounds over the samples
        np.maximum(column, d - np.abs(per[:, g] - per[i, g]), out=column)
        flat[f] = np.inf

    def triple(f: int) -> tuple[int, int, int]:
        i, gc = divmod(f, stride)
        return i, gc // shape[2], gc % shape[2]

    i, g, c = first
    answered((i * shape[1] + g) * shape[2] + c, best)
    near = flat < cut(best)
    floor = float(flat[~near].min(initial=np.inf))      # the least bound left unrefined
    order = np.flatnonzero(near)
    order = order[np.argsort(flat[order], kind="stable")]
    sorted_bounds = flat[order]                         # increasing; `flat` may be raised since
    heap: list[tuple[float, int]] = []                  # hull-refined bounds of mesh triples
    k = 0
    while True:
        low = sorted_bounds[k] if k < len(order) else np.inf           # ≤ every bound from k on
        top = heap[0][0] if heap else np.inf
        if min(low, top) >= cut(best):
            return float(max(min(best, floor, low, top), 0.0))
        if top < low:                                   # a hull bound first: the mesh's answer
            _, f = heapq.heappop(heap)
            d = distance(*triple(f), True)
            best = min(best, d)
            answered(f, d)
            continue
        start = k
        chunk = order[k:k + CHUNK]                      # the next sorted triples, as raised since
        k += len(chunk)
        live = flat[chunk] < cut(best)
        floor = min(floor, float(flat[chunk[~live]].min(initial=np.inf)))
        for j in np.flatnonzero(live).tolist():
            if heap and heap[0][0] < sorted_bounds[start + j]:
                k = start + j                           # a hull bound is lower: the mesh first
                break
            f = int(chunk[j])
            if not flat[f] < cut(best):          # raised by an answer in this chunk
                floor = min(floor, float(flat[f]))
                continue
            i, g, c = triple(f)
            d = distance(i, g, c, False)
            answered(f, d)                              # a hull answer bounds the mesh's too
            if convex[g]:
                best = min(best, d)
            elif d >= cut(best):
                floor = min(floor, d)
            else:
                flat[f] = d
                heapq.heappush(heap, (d, f))


def _segments_distance(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> np.ndarray:
    """Distance between segments p0–p1 and q0–q1 (broadcast over the leading axes, last axis 3), m:
    the closest points' parameters clamped to [0, 1] in turn (Ericson, Real-Time Collision
    Detection, 5.1.9), zero-length segments included."""
    d1, d2, w = p1 - p0, q1 - q0, p0 - q0
    a, e = (d1 * d1).sum(-1), (d2 * d2).sum(-1)
    b, c, f = (d1 * d2).sum(-1), (d1 * w).sum(-1), (d2 * w).sum(-1)
    tiny = 1e-18
    a_, e_ = np.maximum(a, tiny), np.maximum(e, tiny)
    den = a * e - b * b
    s = np.where(den > 1e-12 * a_ * e_, np.clip((b * f - c * e) / np.maximum(den, tiny), 0, 1), 0.0)
    t = (b * s + f) / e_
    s = np.where(t < 0, np.clip(-c / a_, 0, 1), np.where(t > 1, np.clip((b - c) / a_, 0, 1), s))
    t = np.clip(t, 0, 1)
    s = np.where(e > tiny, s, np.clip(-c / a_, 0, 1))     # q a point: s alone
    t = np.where(e > tiny, t, 0.0)
    s = np.where(a > tiny, s, 0.0)                        # p a point: t alone
    t = np.where(a > tiny, t, np.clip(f / e_, 0, 1))
    return np.linalg.norm(w + s[..., None] * d1 - t[..., None] * d2, axis=-1)
