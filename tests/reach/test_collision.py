"""Collision filter: known answers for obstacles, margins, the human, the object at the jaws, containment."""

import coal
import numpy as np
import pinocchio as pin
import pytest
import trimesh

from cell.errors import InputError
from cell.human import pose_person
from cell.reach import robot
from cell.reach.collision import Box, CollisionChecker


def translation(p):
    M = np.eye(4)
    M[:3, 3] = p
    return M


FLOOR = Box("floor", (4.0, 4.0, 0.1), translation([0.0, 0.0, -0.05]))
FAR_HANDS = np.array([[2.0, 0.3, 0.8], [2.0, -0.3, 0.8]])


def tcp(r, q):
    return r.tcp_pose(q)[:3, 3]


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_home_away_from_everything_is_free(name):
    r = robot(name)
    checker = CollisionChecker(r, np.eye(4), person=pose_person(FAR_HANDS, [1, 0, 0]), obstacles=[FLOOR])
    assert checker.check(r.q_home) == [] and checker.is_free(r.q_home)


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_box_through_the_hand_is_reported_with_its_pair(name):
    r = robot(name)
    block = Box("block", (0.1, 0.1, 0.1), translation(tcp(r, r.q_home)))
    found = CollisionChecker(r, obstacles=[FLOOR, block]).check(r.q_home)
    assert found and all(c.other == "block" and c.kind == "obstacle" for c in found)
    names = {c.robot for c in found}
    assert names & {r.collision_model.geometryObjects[i].name for i in r.finger_geometries}
    first = CollisionChecker(r, obstacles=[block]).check(r.q_home, first=True)
    assert len(first) == 1 and first[0].pair in {c.pair for c in found}


def test_base_pose_moves_the_world_relative_to_the_robot():
    r = robot("panda")
    block = Box("block", (0.1, 0.1, 0.1), translation(tcp(r, r.q_home) + [1.0, 0, 0]))
    assert CollisionChecker(r, np.eye(4), obstacles=[block]).is_free(r.q_home)
    assert not CollisionChecker(r, translation([1.0, 0, 0]), obstacles=[block]).is_free(r.q_home)


def test_margin_changes_the_answer_at_the_measured_distance():
    r = robot("panda")
    q = r.q_home
    plate_pose = translation(tcp(r, q) - [0, 0, 0.05])
    # Measure the robot–plate distance independently with coal on the robot's own geometry.
    data, gdata = r.model.createData(), pin.GeometryData(r.collision_model)
    pin.updateGeometryPlacements(r.model, data, r.collision_model, gdata, q)
    plate = coal.Box(0.3, 0.3, 0.01)
    distance = min(
        coal.distance(g.geometry, coal.Transform3s(gdata.oMg[i].rotation, gdata.oMg[i].translation),
                      plate, coal.Transform3s(plate_pose[:3, :3], plate_pose[:3, 3]),
                      coal.DistanceRequest(), coal.DistanceResult())
        for i, g in enumerate(r.collision_model.geometryObjects))
    assert 0.01 < distance < 0.06
    box = Box("plate", (0.3, 0.3, 0.01), plate_pose)
    assert CollisionChecker(r, obstacles=[box], margin=distance - 0.003).is_free(q)
    found = CollisionChecker(r, obstacles=[box], margin=distance + 0.003).check(q)
    assert [c.kind for c in found] == ["obstacle"] * len(found) and found


def test_a_robot_hand_through_the_persons_chest_is_a_human_collision_named_by_part():
    r = robot("panda")
    hands = np.array([[0.5, 0.25, 0.9], [0.5, -0.25, 0.9]])
    person = pose_person(hands, [1.0, 0.0, 0.0])
    chest = next(b for b in person.parts if b.name == "chest")
    centre = (chest.a + chest.b) / 2.0
    oMbase = translation(centre - tcp(r, r.q_home))          # the TCP at the middle of the chest
    found = CollisionChecker(r, oMbase, person=person).check(r.q_home)
    assert found and {c.kind for c in found} == {"human"} and "chest" in {c.other for c in found}
    # The old model (hands and forearms: capsules 0.35 m from each hand toward the person, r 0.05 m,
    # at hand height) is far from there: it would have let the robot through the chest.
    old = [(h, h + [0.35, 0.0, 0.0]) for h in hands]
    s = [np.clip((centre - a) @ (b - a) / ((b - a) @ (b - a)), 0, 1) for a, b in old]
    assert min(np.linalg.norm(centre - (a + si * (b - a))) for (a, b), si in zip(old, s)) > 0.05 + 0.1
    assert CollisionChecker(r, oMbase).is_free(r.q_home)


def plate_between_the_jaws(r, q, thickness=0.02):
    """A plate across the Panda's jaws at home: thin along the closing axis (world y)."""
    p = tcp(r, q)
    plate = trimesh.creation.box((0.04, thickness, 0.045))
    plate.apply_translation(p + [0.0, 0.0, -0.0075])   # from 3 cm below to 1.5 cm above the TCP
    return plate


def test_fingers_may_touch_the_object_only_at_the_contact():
    r = robot("panda")
    plate = plate_between_the_jaws(r, r.q_home)
    checker = CollisionChecker(r, object_mesh=plate, object_name="plate")
    # Jaws opened to the contact's width + the gap: free, though the fingers are 5 mm from it.
    assert checker.check(r.q_home, width=0.02) == []
    # Jaws (nearly) closed: the fingers cut through the plate.
    closed = checker.check(r.with_opening(r.q_home, 0.002))
    finger_names = {r.collision_model.geometryObjects[i].name for i in r.finger_geometries}
    assert closed and {c.robot for c in closed} <= finger_names
    assert {(c.other, c.kind) for c in closed} == {("plate", "object")}
    # The same plate as an obstacle keeps the full margin from the fingers too.
    box = Box("plate", (0.04, 0.02, 0.045), translation(plate.centroid))
    assert not CollisionChecker(r, obstacles=[box]).is_free(r.with_opening(r.q_home, 0.03))


def test_robot_wholly_inside_the_object_is_not_free():
    r = robot("panda")
    cube = trimesh.creation.box((4.0, 4.0, 4.0))   # surface 2 m from the base: no surface contact
    found = CollisionChecker(r, object_mesh=cube, object_name="crate").check(r.q_home)
    assert found and {c.other for c in found} == {"crate (inside)"}


def test_reported_self_collision_is_a_real_contact():
    r = robot("panda")
    checker = CollisionChecker(r)
    rng = np.random.default_rng(0)
    for _ in range(2000):
        q = np.array(r.q_home)
        q[:7] = rng.uniform(r.lower[:7], r.upper[:7])
        found = checker.check(q)
        if found:
            break
    assert found and {c.kind for c in found} == {"self"}
    names = [g.name for g in r.collision_model.geometryObjects]
    data, gdata = r.model.createData(), pin.GeometryData(r.collision_model)
    pin.updateGeometryPlacements(r.model, data, r.collision_model, gdata, q)
    for c in found:
        i, j = names.index(c.robot), names.index(c.other)
        gi, gj = r.collision_model.geometryObjects[i], r.collision_model.geometryObjects[j]
        result = coal.CollisionResult()
        coal.collide(gi.geometry, coal.Transform3s(gdata.oMg[i].rotation, gdata.oMg[i].translation),
                     gj.geometry, coal.Transform3s(gdata.oMg[j].rotation, gdata.oMg[j].translation),
                     coal.CollisionRequest(), result)
        assert result.isCollision()


@pytest.mark.parametrize("name", ["panda", "ur5", "ur10"])
def test_broad_phase_answers_agree_with_testing_every_pair(name):
    r = robot(name)
    crate = trimesh.creation.box((0.4, 0.3, 0.25))
    crate.apply_translation([0.55, 0.0, 0.85])
    hands = np.array([[0.75, 0.15, 0.9], [0.75, -0.15, 0.9]])
    checker = CollisionChecker(r, object_mesh=crate, person=pose_person(hands, [1, 0, 0]), obstacles=[
        FLOOR, Box("table", (0.8, 1.2, 0.05), translation([0.7, 0.0, 0.7]))])
    gm = checker.geometry_model
    gdata = pin.GeometryData(gm)
    for request, own in zip(gdata.collisionRequests, checker.geometry_data.collisionRequests):
        request.security_margin = own.security_margin
    data, rng, free = r.model.createData(), np.random.default_rng(4), 0
    for _ in range(150):
        q = np.array(r.q_home)
        q[r.arm_q] = rng.uniform(r.lower[r.arm_q], r.upper[r.arm_q])
        every_pair = pin.computeCollisions(r.model, data, gm, gdata, q, False)
        colliding = {(gm.geometryObjects[p.first].name, gm.geometryObjects[p.second].name)
                     for p, res in zip(gm.collisionPairs, gdata.collisionResults) if res.isCollision()}
        found = checker.check(q)
        assert bool(found) >= every_pair   # free only when no pair collides (containment may add)
        one = checker.check(q, first=True)    # the broad phase's first pair: one that collides
        assert len(one) == (1 if found else 0)
        assert not every_pair or one[0].pair in colliding
        if not every_pair:
            free += 1
            assert all(c.other.endswith("(inside)") for c in found)
    assert 10 < free < 140


def test_bad_input_raises_input_error():
    r = robot("panda")
    with pytest.raises(InputError, match="margin"):
        CollisionChecker(r, margin=-0.01)
    with pytest.raises(InputError, match="size"):
        Box("b", (0.1, 0.0, 0.1), np.eye(4))
    with pytest.raises(InputError, match="rigid"):
        Box("b", (0.1, 0.1, 0.1), np.diag([1, 1, -1, 1.0]))
    with pytest.raises(InputError, match="q must be 9"):
        CollisionChecker(r).check(np.zeros(7))
