"""How far a robot point can move between two configurations: the bound behind every dense check.

For each joint j, `link_radii` gives R_j: an upper bound on the distance from joint j's origin to any
point of the collision geometries it carries, over every configuration — the sum of the joint
placements' lengths down the kinematic chain (plus the full travel of prismatic joints on the way)
and the geometry's bounding sphere (coal's local AABB centre and radius) on its last link, or its
origin if that lies farther. Turning joint j by Δ (rad) moves such a point along an arc of at most
R_j·|Δ|; sliding a prismatic joint by Δ (m) moves it by |Δ|. Moving the joints one after the other
(triangle inequality), no point of any link (nor any geometry's origin) moves farther than
Σ_j R_j·|Δq_j| between q and q + Δq along the straight joint-space segment, nor along any path whose
joint-wise total variation is |Δq_j| (`sweep`). Base frame, m, rad.
"""

from __future__ import annotations

import functools

import numpy as np
import pinocchio as pin

from cell.reach.robots import Robot


def link_radii(robot: Robot) -> np.ndarray:
    """(nq,) R_j: m per rad for revolute joints, 1 for prismatic ones (see the module docstring)."""
    return geometry_radii(robot).max(axis=0)


@functools.lru_cache(maxsize=16)
def geometry_radii(robot: Robot) -> np.ndarray:
    """(n_geometries, nq) the same bound for each geometry of `robot.collision_model` on its own (0 for
    the joints it does not hang from). Computed once a robot (read-only)."""
    out = []
    for g in robot.collision_model.geometryObjects:
        g.geometry.computeLocalAABB()
        centre = g.placement.act(np.asarray(g.geometry.aabb_center, dtype=float))
        out.append(_radii(robot.model, g.parentJoint, max(
            float(np.linalg.norm(centre)) + float(g.geometry.aabb_radius),
            float(np.linalg.norm(g.placement.translation)))))
    out = np.array(out)
    out.flags.writeable = False
    return out


def frame_radii(robot: Robot, frame_id: int) -> np.ndarray:
    """(nq,) the same bound for the origin of one frame (e.g. the TCP): it moves at most
    Σ_j R_j·|Δq_j| m between q and q + Δq."""
    frame = robot.model.frames[frame_id]
    return _radii(robot.model, frame.parentJoint, float(np.linalg.norm(frame.placement.translation)))


def _radii(model: pin.Model, joint: int, far: float) -> np.ndarray:
    """(nq,) R_j for the points hanging from `joint` at most `far` m from its origin: the distance
    bound from each joint up the chain (prismatic ones 1), 0 for the other joints."""
    radii = np.zeros(model.nq)
    while joint > 0:
        i = model.joints[joint].idx_q
        radii[i] = 1.0 if _prismatic(model, joint) else far
        far += float(np.linalg.norm(model.jointPlacements[joint].translation)) + _travel(model, joint)
        joint = model.parents[joint]
    return radii


def sweep(radii: np.ndarray, Q: np.ndarray) -> np.ndarray:
    """(k - 1,) m, bound on any robot point's motion between consecutive rows of Q (k, nq)."""
    return np.abs(np.diff(Q, axis=0)) @ radii


def densify(Q: np.ndarray, radii: np.ndarray, step: float) -> np.ndarray:
    """The polyline through the rows of Q (k, nq), resampled so that no robot point moves more than
    `step` m between consecutive rows (straight joint-space segments, original rows kept)."""
    Q = np.asarray(Q, dtype=float)
    counts = np.maximum(1, np.ceil(sweep(radii, Q) / step).astype(int))
    parts = [Q[i] + np.linspace(0.0, 1.0, n, endpoint=False)[:, None] * (Q[i + 1] - Q[i])
             for i, n in enumerate(counts)]
    return np.vstack(parts + [Q[-1:]])


def _prismatic(model: pin.Model, j: int) -> bool:
    return model.joints[j].shortname().startswith("JointModelP")      # PX, PY, PZ, PrismaticUnaligned


def _travel(model: pin.Model, j: int) -> float:
    """m, the largest offset a prismatic joint j adds along the chain (0 for a revolute joint)."""
    if not _prismatic(model, j):
        return 0.0
    i = model.joints[j].idx_q
    return float(max(abs(model.lowerPositionLimit[i]), abs(model.upperPositionLimit[i])))
