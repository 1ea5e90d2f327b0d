"""plan_motion goes round a person's body that stands across the straight joint-space route.

The Panda (base at the world origin, on a floor) swings its outstretched arm about joint 1 from one
side to the other; a body (trunk, head, upper arms: `BodyPart` capsules, ISO/TS 15066 regions) stands
where the straight joint-space route passes. Collisions and clearances are recomputed here with coal
from the robot's collision model and capsules built in the test, not with the package's checker.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin
import pytest

import cell
from cell.human import BodyPart
from cell.motion import plan_motion
from cell.motion.clearance import tolerance
from cell.motion.sweep import densify, link_radii
from cell.reach import ik
from cell.reach.collision import Box, CollisionChecker

MARGIN = 0.02
#: m, body centre line in front of the base, where the arm's TCP passes at the route's midpoint.
X = 0.62


@dataclass(frozen=True)
class Body:
    """What `CollisionChecker` and `plan_motion` read of a `cell.human.Person`: its capsules."""

    parts: tuple[BodyPart, ...]


def _part(name, region, a, b, radius):
    return BodyPart(name, region, np.array(a, dtype=float), np.array(b, dtype=float), radius)


BODY = Body((
    _part("trunk", "trunk", [X, 0.0, 0.0], [X, 0.0, 1.25], 0.14),
    _part("head", "head", [X, 0.0, 1.45], [X, 0.0, 1.55], 0.11),
    _part("left_upper_arm", "upper arms", [X, 0.2, 1.25], [X, 0.25, 0.95], 0.05),
    _part("right_upper_arm", "upper arms", [X, -0.2, 1.25], [X, -0.25, 0.95], 0.05),
))


@functools.cache
def setup():
    robot = cell.robot("panda")
    floor = Box("floor", (4.0, 4.0, 0.1), np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -0.05],
                                                    [0, 0, 0, 1.0]]))
    checker = CollisionChecker(robot, np.eye(4), person=BODY, margin=MARGIN, obstacles=[floor])
    out = robot.q_home.copy()
    out[[1, 3, 5]] = 0.2, -1.8, 2.0                            # arm stretched forward, TCP ~0.6 m out
    q_start, q_pre = out.copy(), out.copy()
    q_start[0], q_pre[0] = -1.4, 1.4
    baseMtcp = robot.tcp_pose(q_pre)
    baseMtcp[:3, 3] += 0.05 * (baseMtcp[:3, :3] @ robot.approach_axis)
    grasp = ik.solve(robot, baseMtcp, q0=q_pre, options=ik.IKOptions(time_budget=None, max_restarts=0))
    assert grasp.success
    q_grasp = robot.with_opening(grasp.q, 0.03)
    motion = plan_motion(robot, checker, q_start, q_pre, q_grasp, opening=0.06, person=BODY, seed=0)
    return robot, q_start, q_pre, motion, checker


def _capsules():
    out = []
    for p in BODY.parts:
        axis = p.b - p.a
        z = axis / np.linalg.norm(axis)
        x = np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0])
        x /= np.linalg.norm(x)
        out.append((p, coal.Capsule(p.radius, float(np.linalg.norm(axis))),
                    coal.Transform3s(np.column_stack([x, np.cross(z, x), z]), (p.a + p.b) / 2)))
    return out


def _robot_poses(robot, Q):
    """Per row of Q: (geometry, Transform3s) of every robot collision geometry (base = world)."""
    model, gm = robot.model, robot.collision_model
    data, gd = model.createData(), pin.GeometryData(gm)
    for q in Q:
        pin.updateGeometryPlacements(model, data, gm, gd, q)
        yield [(g.geometry, coal.Transform3s(gd.oMg[i].rotation, gd.oMg[i].translation))
               for i, g in enumerate(gm.geometryObjects)]


def _hits_body(robot, Q, margin):
    """Indices of the rows of Q where a robot geometry comes within `margin` of a body capsule."""
    request = coal.CollisionRequest()
    request.security_margin = margin
    capsules = _capsules()
    return [k for k, poses in enumerate(_robot_poses(robot, Q))
            if any(coal.collide(g, tf, c, ctf, request, coal.CollisionResult())
                   for g, tf in poses for _, c, ctf in capsules)]


def test_the_straight_joint_route_crosses_the_body():
    robot, q_start, q_pre, _, _ = setup()
    straight = np.linspace(q_start, q_pre, 200)
    assert _hits_body(robot, straight, 0.0), "the test scene must put the body across the straight route"


def test_first_collision_is_the_first_row_check_finds():
    robot, q_start, q_pre, _, checker = setup()
    radii = link_radii(robot)
    straight = densify(np.array([q_start, q_pre]), radii, 0.01)
    k, pair = checker.first_collision(straight, radii)
    assert [bool(checker.check(q, first=True)) for q in straight[:k + 1]] == [False] * k + [True]
    assert pair.kind == "human" and pair.other in {p.name for p in BODY.parts}
    assert checker.first_collision(straight[:k], radii) is None


def test_the_motion_goes_round_the_body_clear_by_the_margin():
    robot, q_start, q_pre, m, _ = setup()
    np.testing.assert_array_equal(m.q[0], q_start)
    end = np.flatnonzero(m.segment == m.segments.index("transit"))[-1] + 1    # the segments' boundary
    transit = m.q[:end + 1]
    np.testing.assert_allclose(transit[-1][robot.arm_q], q_pre[robot.arm_q], atol=1e-9)
    assert _hits_body(robot, m.q, MARGIN) == []
    # it got past the body: joint 1 swept from one side of it to the other
    assert np.ptp(transit[:, 0]) > 2.5


def test_clearance_matches_own_distances():
    robot, _, _, m, _ = setup()
    request, capsules = coal.DistanceRequest(), _capsules()
    own = {}
    for poses in _robot_poses(robot, m.q):
        for p, c, ctf in capsules:
            d = min(coal.distance(g, tf, c, ctf, request, coal.DistanceResult()) for g, tf in poses)
            own[p.region] = min(own.get(p.region, np.inf), max(d, 0.0))
    assert set(m.clearance) == set(own)
    for region, d in own.items():
        assert d - tolerance(d) - 1e-9 <= m.clearance[region] <= d + 1e-9, region
        assert m.clearance[region] > MARGIN - tolerance(MARGIN)


if __name__ == "__main__":
    pytest.main([__file__, "-q"])
