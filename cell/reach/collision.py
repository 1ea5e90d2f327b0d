"""Collision filter: the robot at q against itself, the object, the person and static obstacles (coal).

A `CollisionChecker` is built once per (robot, base pose, scene): it copies the robot's Pinocchio
collision model (in the base frame) and adds the world geometry to it, fixed to the universe —
the object (a trimesh mesh → coal BVH), the person's whole body (`cell.human.Person`: one coal
capsule per body segment, named after it, e.g. "left_forearm") and boxes (`Box`: table, floor,
shelves). The pairs checked, each with its kind:

- "self": the robot's SRDF-filtered self-collision pairs, at `self_margin` (default 0: the SRDF
  already leaves out the pairs that touch by design);
- "object": every robot geometry vs the object. Jaw geometries (`Robot.finger_geometries`) are
  checked at zero margin, all others at `margin`: the fingers may touch the object only at the
  contact. Give `check` the contact's jaw `width`: the jaws are then opened to
  min(width + `jaw_gap`, max_opening) so that a finger touching the object means it hits it
  elsewhere than between the jaws;
- "human": every robot geometry vs each of the person's capsules (`Person.parts`), at `margin`;
- "obstacle": every robot geometry vs each box, at `margin`, except the geometries fixed to the
  robot's base (the base stands on the table or floor).

A coal mesh is a surface, so a link wholly inside the object would look free: when nothing else
collides, the origins of the robot's geometries are tested for containment in the object mesh
(watertight meshes only: the winding number for small meshes, `trimesh.Trimesh.contains` beyond),
reported as kind "object" with `other`
"<object> (inside)". A link inside the object with its origin outside is not seen.

The checker keeps its Pinocchio data, coal requests and a broad phase (Pinocchio's sweep-and-prune
manager, which honours the per-pair margins) between calls (model/data separation); it is not
thread-safe. The broad phase (sweep and prune) answers, and names the first colliding pair it meets;
only `check(q)` without `first` then tests every pair, to list them all.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import coal
import numpy as np
import pinocchio as pin
import trimesh

from cell.errors import InputError
from cell.geometry import as_rigid, cross
from cell.reach.robots import Robot, check_base_pose
from cell.settings import ReachSettings

if TYPE_CHECKING:
    from cell.human import Person

#: The defaults of [reach] (margin: the clearance kept from anything the robot may not touch, m;
#: jaw_gap: how much wider than the contact the jaws open, m): written once, in cell.settings.
_REACH = ReachSettings()
#: Containment uses the winding number up to this many object faces, trimesh's ray test beyond.
WINDING_FACES = 2000


@dataclass(frozen=True)
class Box:
    """A static box obstacle: `size` (3,) full extents, m; `pose` (4, 4) `oMbox`, world frame."""

    name: str
    size: tuple[float, float, float]
    pose: np.ndarray

    def __post_init__(self):
        size = np.asarray(self.size, dtype=float)
        if size.shape != (3,) or not np.all(size > 0):
            raise InputError(f"Box {self.name!r}: size must be 3 positive extents (m), got {self.size}")
        as_rigid(self.pose, f"Box {self.name!r} pose", InputError)


@dataclass(frozen=True)
class Collision:
    """A colliding pair: robot geometry `robot`, the other geometry `other`, and the pair's kind
    ("self", "object", "human" or "obstacle")."""

    robot: str
    other: str
    kind: str

    @property
    def pair(self) -> tuple[str, str]:
        return self.robot, self.other


class CollisionChecker:
    """Collision filter of one robot in one scene (see the module docstring for the rules).

    robot : `Robot`; base_pose : (4, 4) `oMbase`, world frame
    object_mesh : `trimesh.Trimesh` in the world frame (e.g. `GraspObject.mesh`), or None
    object_name : the object's name in reported pairs
    person : `cell.human.Person` (see `cell.human.pose_person`), or None
    obstacles : `Box` sequence; margin, self_margin, jaw_gap : m
    """

    def __init__(self, robot: Robot, base_pose=np.eye(4), *, object_mesh: trimesh.Trimesh | None = None,
                 object_name: str = "object", person: Person | None = None, obstacles=(),
                 margin: float = _REACH.margin, self_margin: float = 0.0, jaw_gap: float = _REACH.jaw_gap):
        if not margin >= 0 or not self_margin >= 0 or not jaw_gap >= 0:
            raise InputError(f"margin, self_margin and jaw_gap must be >= 0 m, got {margin}, "
                             f"{self_margin}, {jaw_gap}")
        self.robot, self.margin, self.jaw_gap = robot, margin, jaw_gap
        self.oMbase = check_base_pose(base_pose)
        baseMo = pin.SE3(self.oMbase).inverse()
        gm = robot.collision_model.copy()
        n_robot = gm.ngeoms
        kinds = ["self"] * len(gm.collisionPairs)
        margins = [self_margin] * len(gm.collisionPairs)
        on_base = [g.parentJoint == 0 for g in gm.geometryObjects]
        fingers = set(robot.finger_geometries)

        def add(name, geometry, oMgeom, kind):
            j = gm.addGeometryObject(pin.GeometryObject(name, 0, baseMo * oMgeom, geometry))
            for i in range(n_robot):
                if kind == "obstacle" and on_base[i]:
                    continue
                gm.addCollisionPair(pin.CollisionPair(i, j))
                kinds.append(kind)
                margins.append(0.0 if kind == "object" and i in fingers else margin)

        self.object_mesh, self.object_name = None, object_name
        if object_mesh is not None:
            add(object_name, _bvh(object_mesh), pin.SE3.Identity(), "object")
            self.object_mesh = object_mesh if object_mesh.is_watertight else None
        for part in person.parts if person is not None else ():
            add(part.name, *capsule(part.a, part.b, part.radius), "human")
        for box in obstacles:
            add(box.name, coal.Box(*np.asarray(box.size, dtype=float)), pin.SE3(
                np.asarray(box.pose, dtype=float)), "obstacle")
        self.geometry_model = gm
        self.kinds = tuple(kinds)
        self.names = tuple(g.name for g in gm.geometryObjects)
        self.data = robot.model.createData()
        self._n_robot = n_robot
        self._jaws = np.array([i in fingers for i in range(n_robot)])
        jaw_object = [k for k, pair in enumerate(gm.collisionPairs) if kinds[k] == "object" and pair.first in fingers]
        # A broad phase skips the far pairs: it answers about 13× faster than testing every pair,
        # and its callback keeps the first colliding pair it meets (`first=True` needs no pass over
        # every pair). Sweep-and-prune (SSaP) takes 14 µs a configuration where the dynamic AABB
        # tree took 25 (UR10 in the table scene, 14 robot geometries, 35 in all); coal's AABB-tree
        # "array" manager missed collisions here. A second data and broad phase, without the
        # jaw–object pairs, checks rows where the jaws may touch the object
        # (`first_collision(..., touching=)`) in one query too.
        self._all = self._scene(margins, ())
        self.geometry_data = self._all[0]
        self._touching = self._scene(margins, jaw_object)

    def _scene(self, margins, inactive) -> tuple[pin.GeometryData, object, pin.CollisionCallBackDefault]:
        """A geometry data with the pairs' margins and the `inactive` pairs off, its broad phase, and
        a callback that stops at the first collision."""
        gd = pin.GeometryData(self.geometry_model)
        for request, m in zip(gd.collisionRequests, margins):
            request.security_margin = m
        for k in inactive:
            gd.deactivateCollisionPair(k)
        return (gd, pin.BroadPhaseManager_SSaPCollisionManager(self.robot.model, self.geometry_model, gd),
                pin.CollisionCallBackDefault(self.geometry_model, gd, True))

    def check(self, q, width: float | None = None, first: bool = False) -> list[Collision]:
        """Colliding pairs of the robot at q (nq,), empty when free; at most one when `first`.

        width : the contact's jaw width, m — if given the jaws are opened to width + jaw_gap
        (capped at `max_opening`) before checking; otherwise q's jaw joints are used as they are.
        """
        robot = self.robot
        q = np.asarray(q, dtype=float)
        if q.shape != (robot.model.nq,) or not np.all(np.isfinite(q)):
            raise InputError(f"q must be {robot.model.nq} finite values for {robot.name!r}, got "
                             f"shape {q.shape}")
        if width is not None:
            q = robot.with_opening(q, min(width + self.jaw_gap, robot.max_opening))
        hit = self._first(self._all, q)
        if hit is None:
            return self._inside_object(self.geometry_data) if self.object_mesh is not None else []
        if first:
            return [hit]
        gm, gd = self.geometry_model, self.geometry_data           # every pair, to list them all
        pin.computeCollisions(robot.model, self.data, gm, gd, q, False)
        return [self._collision(k) for k, result in enumerate(gd.collisionResults) if result.isCollision()]

    def _first(self, scene, q: np.ndarray) -> Collision | None:
        """The first colliding pair the broad phase of `scene` meets at q, or None when free."""
        gd, broadphase, callback = scene
        pin.updateGeometryPlacements(self.robot.model, self.data, self.geometry_model, gd, q)
        broadphase.update(False)
        callback.init()
        return self._collision(int(callback.collisionPairIndex)) if broadphase.collide(callback) else None

    def _collision(self, k: int) -> Collision:
        pair = self.geometry_model.collisionPairs[k]
        return Collision(self.names[pair.first], self.names[pair.second], self.kinds[k])

    def is_free(self, q, width: float | None = None) -> bool:
        """True when the robot at q collides with nothing (stops at the first collision)."""
        return not self.check(q, width, first=True)

    def first_collision(self, Q, radii, touching=None) -> tuple[int, Collision] | None:
        """The first row of Q (k, nq) in collision and one colliding pair (as `check(q, first=True)`
        would report it), or None when every row is free; q's jaw joints are used as they are.

        touching : (k,) bool or None — rows where the jaw geometries may touch the object (the end of
        an approach, the jaws closing): their jaw–object pairs and the jaws' containment are not
        tested there; everything else is.

        Every row goes through the broad phase, as in `check`. The containment test is vouched for
        instead where it cannot change: radii (nq,) m/rad (m/m for prismatic joints) bounds how far any
        robot geometry's origin moves per unit of each joint's motion (e.g.
        `cell.motion.sweep.link_radii`), so a row whose origins are all d m outside the object's
        bounding box vouches for the rows after it while Σ radii·|Δq| from it stays below d.
        """
        Q = np.asarray(Q, dtype=float)
        radii = np.asarray(radii, dtype=float)
        nq = self.robot.model.nq
        if Q.ndim != 2 or Q.shape[1] != nq or not np.all(np.isfinite(Q)) or radii.shape != (nq,):
            raise InputError(f"Q must be (k, {nq}) finite configurations and radii ({nq},) for "
                             f"{self.robot.name!r}, got shapes {Q.shape} and {radii.shape}")
        touching = np.zeros(len(Q), dtype=bool) if touching is None else np.asarray(touching, dtype=bool)
        if touching.shape != (len(Q),):
            raise InputError(f"touching must be ({len(Q)},) booleans, one per row of Q, got shape {touching.shape}")
        cum = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(Q, axis=0)) @ radii)])
        lo, hi = self.object_mesh.bounds if self.object_mesh is not None else (None, None)
        outside_until = len(Q) if lo is None else -1      # last row whose origins are vouched outside
        for i, q in enumerate(Q):
            scene = self._touching if touching[i] else self._all
            hit = self._first(scene, q)
            if hit is not None:
                return i, hit
            if outside_until < i:
                gap = _box_gap(self._origins(scene[0]), lo, hi).min()
                if gap > 0:
                    outside_until = int(np.searchsorted(cum, cum[i] + gap)) - 1
                else:
                    inside = self._inside_object(scene[0], skip_jaws=bool(touching[i]))
                    if inside:
                        return i, inside[0]
        return None

    def _origins(self, gd: pin.GeometryData) -> np.ndarray:
        """(n_robot, 3) world positions of the robot geometries' origins (as last placed in `gd`)."""
        base = np.array([gd.oMg[i].translation for i in range(self._n_robot)])
        return base @ self.oMbase[:3, :3].T + self.oMbase[:3, 3]

    def _inside_object(self, gd: pin.GeometryData, skip_jaws: bool = False) -> list[Collision]:
        """Robot geometries (but the jaws, if `skip_jaws`) whose origin is inside the object."""
        points = self._origins(gd)
        lo, hi = self.object_mesh.bounds
        near = np.flatnonzero(np.all((points >= lo) & (points <= hi), axis=1) & ~(skip_jaws & self._jaws))
        if near.size == 0:
            return []
        mesh = self.object_mesh
        if len(mesh.faces) <= WINDING_FACES:
            inside = near[winding_number(mesh.triangles, points[near]) > 0.5]
        else:
            inside = near[mesh.contains(points[near])]
        return [Collision(self.names[i], f"{self.object_name} (inside)", "object") for i in inside]


def winding_number(triangles: np.ndarray, points: np.ndarray) -> np.ndarray:
    """(m,) generalised winding number of a closed triangle mesh at points (m, 3): 1 inside, 0 outside.

    triangles : (F, 3, 3) float, m, outward-oriented. Sum of the triangles' solid angles seen from
    each point (Van Oosterom & Strackee, 1983) over 4π; O(m F), for small meshes.
    """
    a, b, c = (triangles[None, :, k] - points[:, None] for k in range(3))    # (m, F, 3) each
    la, lb, lc = (np.sqrt((v * v).sum(axis=2)) for v in (a, b, c))
    bxc = np.stack([b[..., 1] * c[..., 2] - b[..., 2] * c[..., 1],
                    b[..., 2] * c[..., 0] - b[..., 0] * c[..., 2],
                    b[..., 0] * c[..., 1] - b[..., 1] * c[..., 0]], axis=2)
    det = (a * bxc).sum(axis=2)
    den = la * lb * lc + (a * b).sum(axis=2) * lc + (a * c).sum(axis=2) * lb + (b * c).sum(axis=2) * la
    return np.arctan2(det, den).sum(axis=1) / (2 * np.pi)


def _box_gap(points: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """(m,) m, distance from points (m, 3) to the axis-aligned box [lo, hi] (0 inside)."""
    return np.linalg.norm(np.maximum(np.maximum(lo - points, points - hi), 0.0), axis=1)


def _bvh(mesh: trimesh.Trimesh) -> coal.BVHModelOBBRSS:
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(mesh.faces), len(mesh.vertices))
    bvh.addVertices(np.asarray(mesh.vertices, dtype=float))
    bvh.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
    bvh.endModel()
    return bvh


def capsule(a: np.ndarray, b: np.ndarray, radius: float) -> tuple[coal.ShapeBase, pin.SE3]:
    """A coal capsule (or sphere) from a to b (3,) m, world frame, of `radius` m → (geometry, oMgeom)."""
    axis = b - a
    length = float(np.linalg.norm(axis))
    if length < 1e-9:
        return coal.Sphere(radius), pin.SE3(np.eye(3), 0.5 * (a + b))
    z = axis / length
    x = cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return coal.Capsule(radius, length), pin.SE3(np.column_stack([x, cross(z, x), z]), 0.5 * (a + b))
