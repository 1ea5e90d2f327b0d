"""cell.load.robot_load against an independent computation: the explicit 6×9 grasp matrix and its
pseudo-inverse for the split; Pinocchio's rnea from rest, with the joint accelerations that move the
TCP with the object and the object's force as an external force, for the joint torques; the rated
payload and the pads' friction; for every built-in scenario × robot plan."""

import numpy as np
import pinocchio as pin
import planrecord
import pytest

import cell
from cell.errors import LoadError, SettingsError, Unreachable
from cell.grasp.metrics import post_grasp_motions
from cell.load import robot_load, robot_loads
from cell.settings import LoadSettings

G = np.array([0.0, 0.0, -9.81])
ROBOTS = planrecord.ROBOTS
#: The built-in scenarios' own robots carry their share within every limit.
SOUND = {"table": "ur10", "plank": "ur10", "crate": "panda", "chair": "ur5", "stool": "panda",
         "side_by_side": "ur10"}


def _skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def _independent(plan, accel=2.0, ang_accel=2.0, hand_limit=73.6):
    """The loads recomputed from scratch: (hand forces (2,), robot force, carried mass, |τ| per arm
    joint (n_arm,), torque ratio, payload ratio, grip demand N, grip ratio, hand ratio)."""
    robot, obj, hands = plan.robot, plan.scenario.object, plan.scenario.hands
    p, a = plan.contact.point, plan.contact.axis
    linear, angular = post_grasp_motions(accel, ang_accel)
    linear, angular = np.vstack([np.zeros(3), linear]), np.vstack([np.zeros(3), angular])  # rest first
    wrenches = np.hstack([obj.mass * (linear - G), angular @ obj.inertia.T])             # (33, 6)
    contacts = np.vstack([hands, p])
    grasp = np.vstack([np.hstack([np.eye(3)] * 3), np.hstack([_skew(c - obj.com) for c in contacts])])
    f = (wrenches @ np.linalg.pinv(grasp).T).reshape(-1, 3, 3)                           # (33, contact, 3)
    hand_forces = np.linalg.norm(f[:, :2], axis=2).max(axis=0)
    robot_force = np.linalg.norm(f[:, 2], axis=1)
    carried = robot_force[0] / 9.81 + robot.gripper.mass

    # τ from rnea from rest (v = 0) with the world's gravity in the base frame, the joint accelerations
    # that move the TCP with the object (least-norm, by lstsq; checked by Pinocchio's forward
    # kinematics at second order) and the object's force −f on the gripper as an external force on the
    # TCP's parent joint (rnea returns M a + b − Σ Jᵀ f_ext).
    R, t = plan.base_pose[:3, :3], plan.base_pose[:3, 3]
    model = pin.Model(robot.model)
    model.gravity = pin.Motion(R.T @ G, np.zeros(3))
    data = model.createData()
    q, zero = plan.q, np.zeros(model.nv)
    pin.computeJointJacobians(model, data, q)
    pin.framesForwardKinematics(model, data, q)
    joint = model.frames[robot.tcp_frame_id].parentJoint
    oMj = data.oMi[joint]
    tcp = data.oMf[robot.tcp_frame_id].translation
    J = pin.getFrameJacobian(model, data, robot.tcp_frame_id, pin.LOCAL_WORLD_ALIGNED)
    com = R.T @ (obj.com - t)
    p_joint = oMj.actInv(R.T @ (p - t))                       # the contact point in the joint frame
    tau = []
    for fk, ak, alk in zip(f[:, 2], linear, angular):
        a_b, al_b = R.T @ ak, R.T @ alk
        target = np.hstack([a_b + np.cross(al_b, tcp - com), al_b])     # the TCP's, riding on the object
        qdd = np.zeros(model.nv)
        qdd[robot.arm_q] = np.linalg.lstsq(J[:, robot.arm_q], target, rcond=None)[0]
        pin.forwardKinematics(model, data, q, zero, qdd)
        reached = pin.getFrameClassicalAcceleration(model, data, robot.tcp_frame_id, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(np.hstack([reached.linear, reached.angular]), target, atol=1e-8)
        on_gripper = oMj.rotation.T @ (R.T @ -fk)
        fext = [pin.Force.Zero() for _ in range(model.njoints)]
        fext[joint] = pin.Force(on_gripper, np.cross(p_joint, on_gripper))
        tau.append(pin.rnea(model, data, q, zero, qdd, fext)[robot.arm_q])
    tau = np.abs(np.array(tau))
    effort = robot.model.effortLimit[robot.arm_q]
    tangential = f[:, 2] - np.outer(f[:, 2] @ a, a)
    grip = np.linalg.norm(tangential, axis=1).max()
    axial = np.abs(f[:, 2] @ a).max()            # pushes the object against one pad
    squeeze = robot.gripper.grip_force
    return {"hand_forces": hand_forces, "robot_force": robot_force.max(), "carried_mass": carried,
                "torques": tau.max(axis=0), "torque": (tau / effort).max(), "payload": carried / robot.payload,
                "grip_demand": grip, "axial_demand": axial,
                "grip": max(grip / (robot.gripper.mu * 2 * squeeze), axial / (2 * squeeze)),
                "hand": hand_forces.max() / hand_limit}


def _load(plan, settings=None):
    c = plan.contact
    return robot_load(plan.robot, plan.q, plan.scenario.object, plan.scenario.hands, c.point, c.axis,
                      base_pose=plan.base_pose, settings=settings or LoadSettings())


@pytest.mark.parametrize("scenario, robot", planrecord.feasible_cases())
def test_robot_load_matches_grasp_matrix_and_rnea_for_every_plan(planned, scenario, robot):
    plan = planned(scenario, robot)
    load, expected = _load(plan), _independent(plan)
    for key, value in expected.items():
        np.testing.assert_allclose(getattr(load, key), value, rtol=1e-7, atol=1e-9, err_msg=key)
    assert load.overloaded == (max(expected[k] for k in ("torque", "payload", "grip", "hand")) > 1.0)
    # The limiting joint is the one whose |τ| / effort peaks.
    r = load.torques / plan.robot.model.effortLimit[plan.robot.arm_q]
    assert load.limiting_joint == plan.robot.model.names[int(np.argmax(r)) + 1]


@pytest.mark.parametrize("scenario, robot", sorted(SOUND.items()))
def test_each_builtin_scenario_robot_carries_its_share_within_every_limit(planned, scenario, robot):
    plan = planned(scenario, None)
    assert plan.robot.name == robot
    load, expected = _load(plan), _independent(plan)
    assert not load.overloaded, load.describe()
    assert max(expected[k] for k in ("torque", "payload", "grip", "hand")) <= 1.0


@pytest.mark.parametrize("robot", ROBOTS)
def test_the_heavy_table_overloads_every_robot_by_its_payload(planned, robot):
    with pytest.raises(Unreachable) as raised:
        planned("table_heavy", robot)
    payload = [r for r in raised.value.reasons if r.status == "overload" and r.limit == "payload"]
    assert payload and all(r.ratio > 1.0 for r in payload)
    # the person holds one end: the robot takes close to half of the 20 kg or more wherever it holds
    # (a little less at a leg, where the contacts' horizontal forces share the weight's moment too)
    rob = cell.robot(robot)
    assert min(r.ratio for r in payload) * rob.payload - rob.gripper.mass >= 0.45 * 20.0


def test_the_table_overloads_the_panda_naming_its_payload_and_a_robot_that_can_carry_it(planned):
    with pytest.raises(Unreachable) as raised:
        planned("table", "panda")
    overloads = [r for r in raised.value.reasons if r.status == "overload"]
    assert overloads and {r.limit for r in overloads} == {"payload"}
    assert all("panda would carry" in r.cause and "3 kg payload" in r.cause for r in overloads)
    assert "use a ur10" in str(raised.value)


def test_a_vertical_closing_axis_bears_the_weight_on_the_lower_pad_a_horizontal_one_by_friction(planned):
    """The UR10 closes vertically on the table's top: its share of the weight pushes along the axis,
    against 2 F; the Panda closes horizontally on the crate's rim: the weight is friction's."""
    table, crate = planned("table", "ur10"), planned("crate", "panda")
    assert abs(table.contact.axis[2]) > 0.99 and abs(crate.contact.axis[2]) < 0.01
    vertical, horizontal = _load(table), _load(crate)
    assert vertical.axial_demand > 5 * vertical.grip_demand
    assert vertical.grip == pytest.approx(vertical.axial_demand / (2 * table.robot.gripper.grip_force))
    assert "along the closing axis" in vertical.describe("grip")
    assert horizontal.grip_demand > 5 * horizontal.axial_demand
    assert horizontal.grip == pytest.approx(horizontal.grip_demand / horizontal.grip_capacity)
    assert "by friction" in horizontal.describe("grip")


def test_several_configurations_at_once_are_the_single_ones(planned):
    plan = planned("crate", "panda")
    r, c, rng = plan.robot, plan.contact, np.random.default_rng(1)
    Q = np.vstack([plan.q, r.lower + (r.upper - r.lower) * rng.random((4, r.model.nq))])
    many = robot_loads(r, Q, plan.scenario.object, plan.scenario.hands, c.point, c.axis,
                       base_pose=plan.base_pose)
    for q, load in zip(Q, many):
        one = robot_load(r, q, plan.scenario.object, plan.scenario.hands, c.point, c.axis,
                         base_pose=plan.base_pose)
        assert np.allclose(one.torques, load.torques) and one.limiting_joint == load.limiting_joint
    assert len({round(load.torque, 9) for load in many}) == 5   # the posture changes the torques


def test_a_tilted_base_sees_gravity_in_its_own_frame(planned):
    """A robot on a wall (base turned 90° about x): τ from rnea with the base-frame gravity."""
    plan = planned("crate", "panda")
    tilted = plan.base_pose @ pin.SE3(pin.rpy.rpyToMatrix(np.pi / 2, 0.0, 0.0), np.zeros(3)).homogeneous
    moved = type(plan)(**{**plan.__dict__, "base_pose": tilted})
    np.testing.assert_allclose(_load(moved).torques, _independent(moved)["torques"], rtol=1e-7)
    assert not np.allclose(_load(moved).torques, _load(plan).torques)


def test_slower_motions_and_a_higher_hand_limit_lower_the_ratios(planned):
    plan = planned("plank", "ur10")
    base, gentle = _load(plan), _load(plan, LoadSettings(accel=0.5, ang_accel=0.5, hand_force_limit=150.0))
    assert gentle.robot_force < base.robot_force and gentle.hand < base.hand
    np.testing.assert_allclose(gentle.hand, _independent(plan, 0.5, 0.5, 150.0)["hand"], rtol=1e-9)
    assert gentle.payload == base.payload          # the payload share is the object at rest


@pytest.mark.parametrize("change, match", [
    ({"q": np.zeros(3)}, "expected \\(m, 9\\)"),
    ({"q": np.full(9, np.nan)}, "finite"),
    ({"point": np.zeros(2)}, "point"),
    ({"axis": np.array([0.0, 0.0, 2.0])}, "unit closing axis"),
    ({"base_pose": np.diag([1.0, 1.0, -1.0, 1.0])}, "base_pose"),
])
def test_bad_input_raises_load_error_naming_it(planned, change, match):
    plan = planned("crate", "panda")
    args = {"q": plan.q, "point": plan.contact.point, "axis": plan.contact.axis, "base_pose": plan.base_pose}
    args.update(change)
    with pytest.raises(LoadError, match=match):
        robot_load(plan.robot, args["q"], plan.scenario.object, plan.scenario.hands, args["point"],
                   args["axis"], base_pose=args["base_pose"])


def test_collinear_contacts_raise_load_error(planned):
    plan = planned("crate", "panda")
    hands = plan.scenario.hands
    on_line = hands[0] + 2.0 * (hands[1] - hands[0])
    with pytest.raises(LoadError, match="collinear"):
        robot_load(plan.robot, plan.q, plan.scenario.object, hands, on_line, plan.contact.axis,
                   base_pose=plan.base_pose)


@pytest.mark.parametrize("value", [0.0, -10.0, float("inf")])
def test_hand_force_limit_must_be_positive(value):
    with pytest.raises(SettingsError, match=r"\[load\].hand_force_limit") as info:
        LoadSettings(hand_force_limit=value)
    assert info.value.key == "[load].hand_force_limit"
