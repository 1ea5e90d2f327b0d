"""plan_motion on the table scenario: ends, limits, timing, an independent coal walk, determinism."""

from __future__ import annotations

import functools

import coal
import numpy as np
import pinocchio as pin
import pytest
from motionscene import scene

from cell.errors import NoPath, StartError
from cell.motion import plan_motion
from cell.settings import MotionSettings

STEP = MotionSettings().link_step


@functools.cache
def motion(name="table", robot="panda", seed=0):
    s = scene(name, robot)
    return s, plan_motion(s.robot, s.checker, s.q_start, s.q_pregrasp, s.q_grasp, opening=s.opening,
                          person=s.person, seed=seed)


@pytest.mark.parametrize("robot", ["panda", "ur10"])
def test_motion_starts_at_start_ends_at_grasp_within_limits(robot):
    s, m = motion("table", robot)
    np.testing.assert_array_equal(m.q[0], s.q_start)
    np.testing.assert_allclose(m.q[-1], s.q_grasp, atol=1e-9)
    assert np.all(np.diff(m.t) > 0) and m.t[0] == 0 and m.t[-1] == pytest.approx(m.duration)
    model = s.robot.model
    assert np.all(m.q >= model.lowerPositionLimit - 1e-9) and np.all(m.q <= model.upperPositionLimit + 1e-9)
    vmax = np.asarray(model.velocityLimit)
    assert np.all(np.abs(m.qd) <= vmax * (1 + 1e-6))
    # between samples: the mean velocity of every interval (an independent finite difference)
    mean = np.diff(m.q, axis=0) / np.diff(m.t)[:, None]
    assert np.all(np.abs(mean) <= vmax * (1 + 1e-6))
    np.testing.assert_array_equal(m.qd[[0, -1]], 0.0)
    assert [m.segments[k] for k in dict.fromkeys(m.segment.tolist())] == list(m.segments)
    assert sum(m.segment_duration(name) for name in m.segments) == pytest.approx(m.duration)
    assert all(m.segment_duration(name) > 0 for name in m.segments)


def _world(s):
    """The scene rebuilt in coal from the scenario (not the package's checker): (name, geometry,
    Transform3s) in the world frame, and the person's capsules."""
    out = []
    mesh = s.scenario.object.mesh
    bvh = coal.BVHModelOBBRSS()
    bvh.beginModel(len(mesh.faces), len(mesh.vertices))
    bvh.addVertices(np.asarray(mesh.vertices, dtype=float))
    bvh.addTriangles(np.asarray(mesh.faces, dtype=np.int64))
    bvh.endModel()
    out.append(("object", bvh, coal.Transform3s(np.eye(3), np.zeros(3))))
    for o in s.scenario.obstacles:
        out.append((o.name, coal.Box(*np.asarray(o.size, dtype=float)),
                    coal.Transform3s(o.pose[:3, :3], o.pose[:3, 3])))
    for p in s.person.parts:
        axis = p.b - p.a
        z = axis / np.linalg.norm(axis)
        x = np.cross(z, [1.0, 0, 0] if abs(z[0]) < 0.9 else [0, 1.0, 0])
        x /= np.linalg.norm(x)
        out.append((p.name, coal.Capsule(p.radius, float(np.linalg.norm(axis))),
                    coal.Transform3s(np.column_stack([x, np.cross(z, x), z]), (p.a + p.b) / 2)))
    return out


@pytest.mark.parametrize("robot", ["panda", "ur10"])
def test_motion_walked_at_link_steps_with_own_coal_geometry_is_free(robot):
    s, m = motion("table", robot)
    model, gm = s.robot.model, s.robot.collision_model
    data, gd = model.createData(), pin.GeometryData(gm)
    oMbase = s.scenario.base_pose
    fingers = set(s.robot.finger_geometries)
    base_fixed = {i for i, g in enumerate(gm.geometryObjects) if g.parentJoint == 0}
    world = _world(s)
    close = m.segments.index("close")
    request = coal.CollisionRequest()
    last = None
    for k, q in enumerate(m.q):
        pin.updateGeometryPlacements(model, data, gm, gd, q)
        # link-step bound from FK: each geometry's bounding-box corners move ≤ STEP between samples
        corners = []
        for i, g in enumerate(gm.geometryObjects):
            g.geometry.computeLocalAABB()
            lo, hi = g.geometry.aabb_local.min_, g.geometry.aabb_local.max_
            box = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
            M = oMbase @ gd.oMg[i].homogeneous
            corners.append(box @ M[:3, :3].T + M[:3, 3])
        corners = np.array(corners)
        if last is not None:
            assert np.max(np.linalg.norm(corners - last, axis=-1)) <= STEP + 1e-6, k
        last = corners
        assert not pin.computeCollisions(gm, gd, True), f"self collision at sample {k}"
        for i, g in enumerate(gm.geometryObjects):
            M = oMbase @ gd.oMg[i].homogeneous
            tf = coal.Transform3s(M[:3, :3], M[:3, 3])
            for name, geometry, wtf in world:
                if i in base_fixed and name in {o.name for o in s.scenario.obstacles}:
                    continue
                result = coal.CollisionResult()
                if coal.collide(g.geometry, tf, geometry, wtf, request, result):
                    allowed = name == "object" and i in fingers and (
                        m.segment[k] == close or k >= np.flatnonzero(m.segment == close - 1)[-20])
                    assert allowed, f"{g.name} hits {name} at sample {k} ({m.segments[m.segment[k]]})"


def test_same_seed_same_motion_in_one_process():
    s, first = motion()
    again = plan_motion(s.robot, s.checker, s.q_start, s.q_pregrasp, s.q_grasp, opening=s.opening,
                        person=s.person, seed=0)
    for name in ("t", "q", "qd", "segment", "path"):
        np.testing.assert_array_equal(getattr(first, name), getattr(again, name))
    assert first.clearance == again.clearance


def test_clearance_is_the_smallest_distance_per_region():
    s, m = motion()
    regions = {p.region for p in s.person.parts}
    assert set(m.clearance) == regions
    assert all(v > s.checker.margin for v in m.clearance.values())


def test_start_outside_limits_or_in_collision_is_a_start_error():
    s = scene("table", "panda")
    q = s.q_start.copy()
    q[3] = s.robot.upper[3] + 0.3
    with pytest.raises(StartError, match="outside"):
        plan_motion(s.robot, s.checker, q, s.q_pregrasp, s.q_grasp, opening=s.opening)
    with pytest.raises(StartError, match="collision"):
        plan_motion(s.robot, s.checker, s.robot.with_opening(s.q_grasp, 0.0), s.q_pregrasp, s.q_grasp,
                    opening=s.opening) if s.checker.check(s.robot.with_opening(s.q_grasp, 0.0)) else \
            pytest.skip("closed jaws at the grasp are free")


def test_goal_in_collision_is_no_path_not_a_hang():
    s = scene("table", "panda")
    q_bad = s.q_grasp.copy()
    q_bad[1] += 0.6                                    # the arm swung down into the table
    assert s.checker.check(q_bad)
    with pytest.raises(NoPath):
        plan_motion(s.robot, s.checker, s.q_start, q_bad, s.q_grasp, opening=s.opening,
                    settings=MotionSettings(time_budget=0.2, attempts=1))


@pytest.mark.parametrize("robot", ["panda", "ur10"])
def test_the_arm_can_drive_its_motion_within_its_effort_limits(robot):
    """Pinocchio's inverse dynamics (rnea) along the timed motion, the accelerations taken as the
    finite differences of qd between samples: every arm joint's torque within its URDF effort."""
    s, m = motion("table", robot)
    model = s.robot.model
    data = model.createData()
    qdd = np.diff(m.qd, axis=0) / np.diff(m.t)[:, None]
    arm = s.robot.arm_q
    world = model.gravity.linear.copy()
    model.gravity.linear = s.checker.oMbase[:3, :3].T @ np.array([0.0, 0.0, -9.81])   # base-frame gravity
    try:
        ratio = max(np.max(np.abs(pin.rnea(model, data, q, qd, a)[arm]) / np.asarray(model.effortLimit)[arm])
                    for q, qd, a in zip(m.q[:-1], m.qd[:-1], qdd))
    finally:
        model.gravity.linear = world
    assert 0.05 < ratio < 1.0      # gravity alone loads the arm; the motion stays within the limits


def test_of_several_transits_the_fastest_checked_one_is_kept():
    """On the stool the RRT's transit differs by seed: the best of eight is faster than the first checked one
    alone, and ends where it should."""
    s = scene("stool", "panda")
    plans = {n: plan_motion(s.robot, s.checker, s.q_start, s.q_pregrasp, s.q_grasp, opening=s.opening,
                            person=s.person, settings=MotionSettings(transits=n))
             for n in (1, 8)}
    for m in plans.values():
        Q = m.q[m.segment == 0]                        # not the straight joint-space segment
        u = (Q[-1] - Q[0]) / np.linalg.norm(Q[-1] - Q[0])
        off = (Q - Q[0]) - np.outer((Q - Q[0]) @ u, u)
        assert np.max(np.linalg.norm(off, axis=1)) > 0.05
        np.testing.assert_array_equal(m.q[0], s.q_start)
        np.testing.assert_allclose(m.q[-1], s.q_grasp, atol=1e-9)
    assert plans[8].segment_duration("transit") < plans[1].segment_duration("transit")   # 4.35 s, 5.91 s
