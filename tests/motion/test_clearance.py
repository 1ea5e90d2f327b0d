"""`cell.motion.clearance`: the capsules around the robot's geometries hold them, and the branch and
bound answers what testing every (sample, geometry, capsule) triple with coal answers."""

import coal
import numpy as np
import pinocchio as pin
import pytest

from cell.motion.clearance import clearances, enclosing_capsules, hulls, tolerance
from cell.reach.robots import robot


def _points(geometry) -> np.ndarray:
    """(n, 3) the mesh's vertices, or 8 corners of a primitive's own local box (its AABB)."""
    if isinstance(geometry, coal.BVHModelBase):
        return np.asarray(geometry.vertices(), dtype=float)
    geometry.computeLocalAABB()
    lo, hi = np.asarray(geometry.aabb_local.min_), np.asarray(geometry.aabb_local.max_)
    return np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])


@pytest.mark.parametrize("name", ["panda", "ur5", "ur10"])
def test_enclosing_capsules_hold_every_vertex_within_the_bounding_sphere(name):
    r = robot(name)
    ends, radii = enclosing_capsules(r)
    for g, go in enumerate(r.collision_model.geometryObjects):
        points = _points(go.geometry) @ go.placement.rotation.T + go.placement.translation   # joint frame
        a, b = ends[g]
        t = np.clip((points - a) @ (b - a) / max((b - a) @ (b - a), 1e-18), 0, 1)
        gap = np.linalg.norm(points - (a + t[:, None] * (b - a)), axis=1)
        assert gap.max() <= radii[g] + 1e-9, go.name
        centre = go.placement.act(np.asarray(go.geometry.aabb_center, dtype=float))
        assert np.linalg.norm(ends[g] - centre, axis=1).max() <= go.geometry.aabb_radius + 1e-9, go.name


def test_hulls_are_never_nearer_than_the_mesh_is_far():
    """The hull holds the mesh: a point's distance to the hull is at most its distance to the mesh."""
    r = robot("ur10")
    rng = np.random.default_rng(3)
    probe = coal.Sphere(1e-4)
    for go, hull in zip(r.collision_model.geometryObjects, hulls(r)):
        if hull is None:
            continue
        for p in rng.normal(scale=0.3, size=(20, 3)):
            tf = coal.Transform3s(np.eye(3), p)
            d_hull = coal.distance(hull, coal.Transform3s(), probe, tf, coal.DistanceRequest(), coal.DistanceResult())
            d_mesh = coal.distance(go.geometry, coal.Transform3s(), probe, tf, coal.DistanceRequest(),
                                   coal.DistanceResult())
            assert max(d_hull, 0.0) <= max(d_mesh, 0.0) + 1e-9


@pytest.mark.parametrize("scenario", ["table", "side_by_side"])
def test_clearances_match_every_triple_tested_with_coal(planned, scenario):
    plan = planned(scenario, "ur10")
    r, parts = plan.robot, plan.human.parts
    Q = plan.motion.q[::15]
    got = clearances(r, plan.base_pose, Q, parts)
    data, request, own = r.model.createData(), coal.DistanceRequest(), {}
    capsules = []
    for p in parts:
        axis = np.asarray(p.b, dtype=float) - p.a
        z = axis / np.linalg.norm(axis)
        x = np.cross(z, [0.0, 0.0, 1.0] if abs(z[2]) < 0.9 else [1.0, 0.0, 0.0])
        x /= np.linalg.norm(x)
        capsules.append((coal.Capsule(p.radius, float(np.linalg.norm(axis))),
                         coal.Transform3s(np.column_stack([x, np.cross(z, x), z]), 0.5 * (np.asarray(p.a) + p.b))))
    for q in Q:
        pin.forwardKinematics(r.model, data, q)
        for go in r.collision_model.geometryObjects:
            m = plan.base_pose @ (data.oMi[go.parentJoint] * go.placement).homogeneous
            tf = coal.Transform3s(m[:3, :3], m[:3, 3])
            for p, (shape, ctf) in zip(parts, capsules):
                d = max(coal.distance(go.geometry, tf, shape, ctf, request, coal.DistanceResult()), 0.0)
                own[p.region] = min(own.get(p.region, np.inf), d)
    assert set(got) == set(own)
    for region, d in own.items():
        assert d - tolerance(d) - 1e-9 <= got[region] <= d + 1e-9, region
