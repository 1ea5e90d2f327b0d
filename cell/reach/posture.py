"""How sound an arm posture is: joint-limit margin, manipulability, torque ratio, distance to the person.

For one configuration q (nq,) of a `Robot` (rad; m for the jaws), in the robot's base frame:

- `joint_margin` (rad): the smallest distance of an arm joint to one of its limits, min over the arm
  joints of min(q − lower, upper − q). Leaves room for the co-carried motion that follows.
- `manipulability` (Yoshikawa, m³ for a revolute arm): sqrt(det(J Jᵀ)) of the 6 × n_arm Jacobian J of
  the TCP frame over the arm joints (the jaws' columns left out). It is the same in any frame the
  Jacobian is written in (a change of frame or of reference point is a 6 × 6 map of determinant ±1),
  and 0 at a singularity.
- the torque ratio: the largest |τ_i| / effort limit_i the robot needs to carry its share at q, from
  a callable the planner passes (`torque_ratio(q) -> float`, e.g. built on `cell.load.robot_load`);
  nan when none is given.
- `person_distance` (m): the smallest distance between the robot's collision geometries and the
  collision checker's geometries of kind "human" (coal distance, the person's capsules); nan when
  the checker has no person. About 10 ms a configuration on the Panda, so `best_posture` computes
  it only for the few postures that can still win.
- the travel (rad): the largest turn of an arm joint from where the arm starts (the planner's
  q_start), each joint on its reading nearest the start (`unwrap_toward`): a branch that flips the
  elbow or winds a wrist costs a long, sweeping motion next to the person; nan without a start.

The score, larger is better, adds five terms, each in [0, 1] and saturated at a goal beyond which a
posture gains nothing (`ReachSettings`: `posture_margin` rad, `posture_manipulability`,
`posture_clearance` m, `posture_travel` rad):

    score = min(margin / posture_margin, 1) + min(manipulability / posture_manipulability, 1)
            + min(person_distance / posture_clearance, 1) + (1 − min(torque_ratio, 1))
            + (1 − min(travel / posture_travel, 1))

A term whose value is nan (no torque callable, no person, no start) is left out; a negative margin
counts 0.
Equal scores keep the first posture in (frame, branch) order.

`refine_posture` then follows the arm's self-motion (a redundant arm's null space, at the same TCP
pose) uphill: `cell.ik.branches` samples a Panda's q7 in steps of about 0.2 rad, and the best
posture often lies between two samples (e.g. table/Panda: margin 0.54 → 0.61 rad, manipulability
0.070 → 0.080). A pattern search: from q, step ±`step` rad along each null-space direction of the
TCP Jacobian, project back on the pose by IK (the Panda's closed form at the new q7), keep the
first step that raises the score and is accepted (collision-free), else halve the step, down to
`min_step`. A non-redundant arm (the UR5) has no self-motion: q is returned as it is.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cell.geometry import segment_distance
from cell.reach import ik


@dataclass(frozen=True)
class Posture:
    """A posture's score and its parts.

    margin : rad, smallest distance of an arm joint to a limit; manipulability : Yoshikawa's, of the
    6 × n_arm TCP Jacobian; torque_ratio : largest |τ| / effort limit (nan when not computed);
    person_distance : m, robot to the person's geometry (nan without a person); frame : index of
    the grasp frame (`cell.reach.frames.grasp_frames` order); branch : index of the IK branch in
    `cell.ik.branches` order for that frame; score : see the module docstring; travel : rad, the
    largest joint turn from the start (nan when not scored).
    """

    margin: float
    manipulability: float
    torque_ratio: float
    person_distance: float
    frame: int
    branch: int
    score: float
    travel: float = math.nan


def joint_margin(robot, q) -> float:
    """Smallest distance of an arm joint to its limits, rad (negative outside them)."""
    qa = np.asarray(q, dtype=float)[robot.arm_q]
    return float(np.min(np.minimum(qa - robot.lower[robot.arm_q], robot.upper[robot.arm_q] - qa)))


def manipulability(robot, q, data=None) -> float:
    """Yoshikawa's manipulability sqrt(det(J Jᵀ)) of the TCP's 6 × n_arm Jacobian at q.

    The arm's q indices are its velocity indices too (revolute and prismatic joints: nq = nv).
    data : a `robot.model.createData()` to reuse, or None.
    """
    data = robot.model.createData() if data is None else data
    J = pin.computeFrameJacobian(robot.model, data, np.asarray(q, dtype=float), robot.tcp_frame_id,
                                 pin.LOCAL)[:, robot.arm_q]
    return float(math.sqrt(max(np.linalg.det(J @ J.T), 0.0)))


def person_distance(checker, q) -> float:
    """Smallest distance (m) from the robot at q to the checker's geometries of kind "human"; nan
    when there are none, 0 when they touch. Exact: the pairs are queried in increasing order of a
    lower bound (the robot geometry's bounding sphere to the body capsule's axis, less both radii)
    until the bound reaches the smallest distance found."""
    pairs = np.array([k for k, kind in enumerate(checker.kinds) if kind == "human"], dtype=int)
    if not pairs.size:
        return math.nan
    robot, gm, gd = checker.robot, checker.geometry_model, checker.geometry_data
    pin.updateGeometryPlacements(robot.model, checker.data, gm, gd, np.asarray(q, dtype=float))
    first = np.array([gm.collisionPairs[int(k)].first for k in pairs])
    second = np.array([gm.collisionPairs[int(k)].second for k in pairs])
    bounds = _bounds(gm, gd, first, second)
    best = math.inf
    for k, bound in zip(pairs[np.argsort(bounds, kind="stable")], np.sort(bounds, kind="stable")):
        if bound >= best:
            break
        best = min(best, pin.computeDistance(gm, gd, int(k)).min_distance)
    return float(max(0.0, best))


def _bounds(gm, gd, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(n,) m, lower bounds of the distances between robot geometries `first` and body capsules (or
    spheres) `second` (n,) as placed in `gd`: bounding sphere to capsule axis, less both radii."""
    robot, body = np.unique(first), np.unique(second)
    centre, radius = np.empty((len(robot), 3)), np.empty(len(robot))
    for n, g in enumerate(robot):
        shape = gm.geometryObjects[int(g)].geometry
        shape.computeLocalAABB()
        centre[n], radius[n] = gd.oMg[int(g)].act(np.asarray(shape.aabb_center, dtype=float)), shape.aabb_radius
    a, b, r = np.empty((len(body), 3)), np.empty((len(body), 3)), np.empty(len(body))
    for n, g in enumerate(body):
        shape, oMb = gm.geometryObjects[int(g)].geometry, gd.oMg[int(g)]
        half = getattr(shape, "halfLength", 0.0)
        a[n], b[n], r[n] = oMb.act(np.array([0.0, 0.0, -half])), oMb.act(np.array([0.0, 0.0, half])), shape.radius
    i, j = np.searchsorted(robot, first), np.searchsorted(body, second)
    return segment_distance(centre[i], a[j], b[j]) - radius[i] - r[j]


def posture_score(margin: float, manip: float, distance: float, torque: float, settings,
                  travel: float = math.nan) -> float:
    """The score of the module docstring; `settings` a `ReachSettings`; nan terms are left out."""
    terms = [min(max(margin, 0.0) / settings.posture_margin, 1.0),
             min(manip / settings.posture_manipulability, 1.0)]
    if not math.isnan(travel):
        terms.append(1.0 - min(travel / settings.posture_travel, 1.0))
    if not math.isnan(distance):
        terms.append(min(distance / settings.posture_clearance, 1.0))
    if not math.isnan(torque):
        terms.append(1.0 - min(max(torque, 0.0), 1.0))
    return float(sum(terms))


def refine_posture(robot, baseMtcp, q, objective: Callable[[np.ndarray], float],
                   accept: Callable[[np.ndarray], bool], *, step: float = 0.2, min_step: float = 0.01,
                   seed=0, options: ik.IKOptions | None = None) -> np.ndarray:
    """q (nq,) moved along the arm's self-motion at the TCP pose `baseMtcp` ((4, 4), base frame, m)
    while `objective(q)` rises and `accept(q)` holds (see the module docstring); rad.
    seed, options : of the IK projections (`cell.ik.solve`)."""
    data = robot.model.createData()
    best_q, best = np.asarray(q, dtype=float), objective(q)
    n = len(robot.arm_q)
    while step >= min_step:
        J = pin.computeFrameJacobian(robot.model, data, best_q, robot.tcp_frame_id, pin.LOCAL)[:, robot.arm_q]
        null = np.linalg.svd(J)[2][6:]                 # (n − 6, n) directions of self-motion
        if n <= 6 or len(null) == 0:
            return best_q
        for direction in np.vstack([null, -null]):
            start = best_q.copy()
            start[robot.arm_q] += step * direction
            found = ik.solve(robot, baseMtcp, q0=start, seed=seed, options=options)
            if not found.success or np.abs(found.q - start).max() > step:
                continue  # another branch, not a step along this one
            value = objective(found.q)
            if value > best + 1e-9 and accept(found.q):
                best_q, best = found.q, value
                break
        else:
            step /= 2
    return best_q


def unwrap_toward(robot, configurations, q_ref) -> tuple[np.ndarray, ...]:
    """The same configurations with each revolute arm joint turned by a whole number of turns (2π k,
    the same k for all of them, keeping every one within its limits) to lie nearest `q_ref` (nq,):
    the same arm pose, reached with the least winding from `q_ref` (joints with more than a turn of
    range, as on the UR arms). configurations : sequence of (nq,) rad; returns new arrays."""
    Q = np.array(configurations, dtype=float)
    q_ref = np.asarray(q_ref, dtype=float)
    lo, hi = robot.lower, robot.upper
    wide = np.array([j for j in robot.arm_q if hi[j] - lo[j] > 2 * math.pi], dtype=int)
    if wide.size:
        turns = np.arange(-2, 3)                                           # k, tried in this order
        shifted = Q[None, :, wide] + 2 * math.pi * turns[:, None, None]     # (5, n, J)
        fits = np.all((shifted >= lo[wide]) & (shifted <= hi[wide]), axis=1)
        cost = np.where(fits, np.abs(shifted[:, 0] - q_ref[wide]), np.inf)  # (5, J), to q_ref
        ties = np.where(cost == cost.min(axis=0), np.abs(turns)[:, None], np.inf)
        Q[:, wide] += 2 * math.pi * turns[np.argmin(ties, axis=0)]
    return tuple(Q)
