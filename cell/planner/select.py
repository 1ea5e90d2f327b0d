"""Reachability of one robot contact: grasp frames → IK branches → collision filter → pre-grasp.

For a contact (point, closing axis, approach, jaw width; world frame, m) the grasp frames of
`cell.reach.frames.grasp_frames` are tried in their order (straight-on approach first, then tilted
about the closing axis, each followed by its jaw-swapped twin). For each frame the distinct IK
branches of `cell.ik.branches` are tried; a branch is kept when the robot there is collision-free
with the jaws open to the contact's width (`CollisionChecker.check(q, width)`), and the pre-grasp
pose (backed off along the approach) has an IK solution, seeded from the grasp's q, that is
collision-free too. The first such (frame, branch) makes the contact reachable.

Ties: for the contact finally chosen, every frame is tried (its first feasible branch) and the one
with the largest joint-limit margin (the smallest distance of an arm joint to a limit, as a fraction
of its range) is kept: it leaves the most room for the co-carried motion that follows.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from cell.reach import ik
from cell.reach.frames import grasp_frames

#: IK settings of the reach stage: no time budget, so the outcome depends on the seed alone, and
#: no random restarts: the closed-form starts (all UR branches; the Panda over its q7 arcs) and the
#: seed library find a reachable pose's solutions, and an unreachable pose costs ~1.5 ms, not ~13.
IK_OPTIONS = ik.IKOptions(time_budget=None, max_restarts=0)


@dataclass(frozen=True)
class Reach:
    """Outcome for one contact: status "reachable", "ik_failed" or "collision".

    q, q_pregrasp : (nq,) configurations (jaws open to the contact's width + gap), or None
    oMtcp, oMpregrasp : (4, 4) world-frame TCP poses at q and q_pregrasp, or None
    collision : first colliding pair seen (robot geometry, other), or None
    margin : joint-limit margin of q (0..0.5), nan when not reachable
    """

    status: str
    q: np.ndarray | None = None
    q_pregrasp: np.ndarray | None = None
    oMtcp: np.ndarray | None = None
    oMpregrasp: np.ndarray | None = None
    collision: tuple[str, str] | None = None
    margin: float = float("nan")


def joint_margin(robot, q) -> float:
    """Smallest distance of an arm joint to its limits, as a fraction of the joint's range."""
    lo, hi = robot.lower[robot.arm_q], robot.upper[robot.arm_q]
    qa = np.asarray(q)[robot.arm_q]
    return float(np.min(np.minimum(qa - lo, hi - qa) / (hi - lo)))


def _reach_frame(robot, checker, baseMtcp, baseMpre, opening: float, seed):
    """The first IK branch of one grasp frame that is collision-free with a collision-free pre-grasp
    → (Reach or None, first colliding pair seen or None). Poses in the robot's base frame."""
    collision = None
    for branch in ik.branches(robot, baseMtcp, seed=seed, options=IK_OPTIONS):
        q = robot.with_opening(branch.q, opening)
        hits = checker.check(q, first=True)
        if hits:
            collision = collision or hits[0].pair
            continue
        pre = ik.solve(robot, baseMpre, q0=q, seed=seed, options=IK_OPTIONS)
        if not pre.success:
            continue
        q_pre = robot.with_opening(pre.q, opening)
        hits = checker.check(q_pre, first=True)
        if hits:
            collision = collision or hits[0].pair
            continue
        return Reach("reachable", q, q_pre, None, None, None, joint_margin(robot, q)), collision
    return None, collision


def reach_contact(robot, checker, point, axis, approach, width, settings, *, seed=0,
                  best_margin: bool = False) -> Reach:
    """Reach one contact (see the module docstring); `best_margin` tries every frame (the tie rule)."""
    frames = grasp_frames(point[None], axis[None], approach[None], closing_axis=robot.closing_axis,
                          approach_axis=robot.approach_axis, n_rotations=settings.n_rotations,
                          pregrasp=settings.pregrasp)
    baseMo = np.linalg.inv(checker.oMbase)
    opening = min(width + checker.jaw_gap, robot.max_opening)
    best, collision = None, None
    for oMtcp, oMpre in zip(frames.oMtcp[0], frames.oMpregrasp[0]):
        found, hit = _reach_frame(robot, checker, baseMo @ oMtcp, baseMo @ oMpre, opening, seed)
        collision = collision or hit
        if found is None:
            continue
        found = dataclasses.replace(found, oMtcp=oMtcp, oMpregrasp=oMpre)
        if not best_margin:
            return found
        if best is None or found.margin > best.margin:
            best = found
    if best is not None:
        return best
    return Reach("collision" if collision else "ik_failed", collision=collision)
