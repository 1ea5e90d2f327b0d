"""The person's body against the object it holds: signed distances (m) from each non-hand capsule
of the posed model to the object's mesh, world frame (z up), with coal.

The object is a coal BVH of its triangles (a surface): coal's signed distance between a capsule and
the mesh is negative when the capsule crosses a triangle (minus the penetration depth). A capsule
wholly inside a closed mesh crosses no triangle, so `inside` tests the capsules' centres for
containment in the (watertight) mesh. The hands hold the object and may touch it: they are left out.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
import trimesh

from cell.errors import MeshError
from cell.reach.collision import WINDING_FACES, _bvh, capsule, winding_number


@dataclass(frozen=True, eq=False)
class Obstacle:
    """A world-frame mesh as a coal BVH; lo, hi (3,) m its axis-aligned bounds."""

    mesh: trimesh.Trimesh
    bvh: coal.BVHModelOBBRSS
    lo: np.ndarray
    hi: np.ndarray


@dataclass(frozen=True, eq=False)
class BodyCapsules:
    """The non-hand capsules of a `HumanModel` as coal geometries fixed to their joints.

    joints : (m,) joint ids; names : (m,) part names; shapes : coal capsules;
    jMc : (m, 4, 4) capsule frame (centre, z along the axis) in its joint frame; reach : (m,) m,
    half length + radius (a bound on any capsule point's distance from its centre)
    """

    joints: np.ndarray
    names: tuple[str, ...]
    shapes: tuple
    jMc: np.ndarray
    reach: np.ndarray


def obstacle(mesh) -> Obstacle:
    """The coal `Obstacle` of `mesh` (a world-frame `trimesh.Trimesh` with faces, m)."""
    if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
        raise MeshError(f"obstacle must be a trimesh.Trimesh with faces (world frame, m), got "
                        f"{type(mesh).__name__}")
    return Obstacle(mesh=mesh, bvh=_bvh(mesh), lo=mesh.bounds[0].copy(), hi=mesh.bounds[1].copy())


@functools.lru_cache(maxsize=8)
def body_capsules(body) -> BodyCapsules:
    """The `BodyCapsules` of a `cell.human.model.HumanModel` (every capsule but the hands'; cached)."""
    kept = [c for c in body.capsules if c.region != "hands"]
    shapes, frames = zip(*(capsule(np.asarray(c.a), np.asarray(c.b), c.radius) for c in kept))
    return BodyCapsules(joints=np.array([c.joint for c in kept]), names=tuple(c.name for c in kept),
                        shapes=shapes, jMc=np.array([M.homogeneous for M in frames]),
                        reach=np.array([0.5 * np.linalg.norm(c.b - c.a) + c.radius for c in kept]))


def distances(obs: Obstacle, caps: BodyCapsules, oMj: np.ndarray, within: float = np.inf,
              request: coal.DistanceRequest | None = None):
    """Signed distances of the capsules to the obstacle.

    oMj : (m, 4, 4) world placement of each capsule's joint; within : m, capsules whose bounding
    sphere is farther than this from the obstacle's bounds are skipped (distance inf).
    Returns (d (m,) m, p (m, 3) the capsule's nearest (deepest) point, n (m, 3) unit: moving the capsule
    along -n increases d), world frame.
    """
    request = request or _request()
    oMc = oMj @ caps.jMc
    centres = oMc[:, :3, 3]
    gap = np.linalg.norm(np.maximum(np.maximum(obs.lo - centres, centres - obs.hi), 0.0), axis=1) - caps.reach
    d, p, n = np.full(len(caps.shapes), np.inf), np.zeros((len(caps.shapes), 3)), np.zeros((len(caps.shapes), 3))
    identity = coal.Transform3s()
    for k in np.flatnonzero(gap < within):
        result = coal.DistanceResult()
        d[k] = coal.distance(caps.shapes[k], coal.Transform3s(oMc[k, :3, :3], oMc[k, :3, 3]), obs.bvh,
                             identity, request, result)
        p[k], n[k] = result.getNearestPoint1(), result.normal
    return d, p, n


def inside(obs: Obstacle, caps: BodyCapsules, oMj: np.ndarray) -> np.ndarray:
    """(m,) bool, the capsule's centre is inside the (watertight) obstacle; all False otherwise
    (the winding number up to `WINDING_FACES` faces, trimesh's ray test beyond, as the collision filter)."""
    centres = (oMj @ caps.jMc)[:, :3, 3]
    out = np.zeros(len(centres), dtype=bool)
    near = np.flatnonzero(np.all((centres >= obs.lo) & (centres <= obs.hi), axis=1))
    if near.size and obs.mesh.is_watertight:
        out[near] = (winding_number(obs.mesh.triangles, centres[near]) > 0.5
                     if len(obs.mesh.faces) <= WINDING_FACES else obs.mesh.contains(centres[near]))
    return out


def _request() -> coal.DistanceRequest:
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    return request


def joint_placements(model: pin.Model, data: pin.Data, oMroot: np.ndarray, joints: np.ndarray) -> np.ndarray:
    """(m, 4, 4) world placements of `joints` from `data.oMi` (forward kinematics done) and oMroot."""
    return oMroot @ np.array([data.oMi[int(j)].homogeneous for j in joints])
