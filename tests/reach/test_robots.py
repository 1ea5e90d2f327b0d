"""Robots: descriptions as data, models in the base frame, base-pose checks, jaw opening."""

import numpy as np
import pinocchio as pin
import pytest

import cell
from cell.errors import FrameNotFound, GripperTooSmall, RobotError, UnknownName
from cell.reach import check_base_pose, load_robot, robot, robot_names


def test_builtin_robots_are_listed():
    assert {"panda", "ur5"} <= set(robot_names())


@pytest.mark.parametrize("name, nq, n_arm", [("panda", 9, 7), ("ur5", 6, 6)])
def test_robot_models_tcp_and_home(name, nq, n_arm):
    r = cell.robot(name)
    assert r is robot(name)  # cached per name
    assert r.model.nq == nq and r.arm_q.tolist() == list(range(n_arm))
    assert r.model.frames[r.tcp_frame_id].name == r.tcp_frame
    assert np.all(r.q_home >= r.lower) and np.all(r.q_home <= r.upper)
    # SRDF filtering removed pairs, and the robot at home is free of self-collision.
    n = r.collision_model.ngeoms
    assert 0 < len(r.collision_model.collisionPairs) < n * (n - 1) // 2
    data, gdata = r.model.createData(), pin.GeometryData(r.collision_model)
    assert not pin.computeCollisions(r.model, data, r.collision_model, gdata, r.q_home, False)
    assert abs(r.closing_axis @ r.approach_axis) < 1e-12


def test_panda_tcp_is_between_the_fingers_and_closing_axis_is_the_finger_axis():
    r = robot("panda")
    q = r.with_opening(r.q_home, 0.06)
    data = r.model.createData()
    pin.framesForwardKinematics(r.model, data, q)
    oMtcp = data.oMf[r.tcp_frame_id]
    left = data.oMi[r.model.getJointId("panda_finger_joint1")].translation
    right = data.oMi[r.model.getJointId("panda_finger_joint2")].translation
    # The finger joints move apart along the closing axis, symmetric about the TCP's approach line.
    gap = oMtcp.rotation.T @ (left - right)
    assert np.allclose(abs(gap @ r.closing_axis), 0.06, atol=1e-9)
    assert np.allclose(np.cross(gap, r.closing_axis), 0, atol=1e-9)


def test_unknown_robot_lists_known_ones():
    with pytest.raises(UnknownName, match="panda") as info:
        robot("kuka")
    assert "ur5" in info.value.known and info.value.name == "kuka"


@pytest.mark.parametrize("pose", [
    np.diag([1.0, 1.0, -1.0, 1.0]),                 # reflection
    np.diag([2.0, 1.0, 1.0, 1.0]),                  # scale
    np.eye(3),                                      # wrong shape
    np.array([[1, 0, 0, np.nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1.0]]),
    np.array([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 1, 1.0]]),  # bad last row
])
def test_bad_base_pose_is_rejected(pose):
    with pytest.raises(RobotError, match="rigid transform"):
        check_base_pose(pose)


def test_good_base_pose_passes_as_array_or_se3():
    M = pin.SE3(pin.rpy.rpyToMatrix(0.1, -0.2, 0.3), np.array([0.5, 0.1, 0.7]))
    assert np.allclose(check_base_pose(M), M.homogeneous)
    assert np.allclose(check_base_pose(M.homogeneous), M.homogeneous)


def test_with_opening_sets_each_finger_to_half_the_width():
    r = robot("panda")
    q = r.with_opening(r.q_home, 0.05)
    assert np.allclose(q[r.finger_q], 0.025) and np.allclose(q[r.arm_q], r.q_home[r.arm_q])
    with pytest.raises(GripperTooSmall, match="0.09"):
        r.with_opening(r.q_home, 0.09)


def test_fixed_jaw_gripper_keeps_q():
    r = robot("ur5")
    assert np.array_equal(r.with_opening(r.q_home, 0.04), r.q_home)


THIRD = """
name = "ur3"
urdf = "erd:ur_description/urdf/ur3_gripper.urdf"
srdf = "erd:ur_description/srdf/ur3_gripper.srdf"
tcp_frame = "ur3_tcp"
tcp_parent = "tool0"
tcp_offset = [0.0, 0.0, 0.045]
closing_axis = [1.0, 0.0, 0.0]
approach_axis = [0.0, 0.0, 1.0]
max_opening = 0.055
q_home = [0.0, -1.5708, 1.5708, -1.5708, -1.5708, 0.0]
finger_joints = []
finger_geometries = ["tool0_0", "tool0_1"]
"""


def test_a_third_robot_is_one_toml_file(tmp_path):
    path = tmp_path / "ur3.toml"
    path.write_text(THIRD)
    r = load_robot(path)
    assert r.name == "ur3" and r.model.nq == 6 and r.closed_form is None
    tool0 = r.model.getFrameId("tool0")
    data = r.model.createData()
    pin.framesForwardKinematics(r.model, data, r.q_home)
    offset = data.oMf[tool0].actInv(data.oMf[r.tcp_frame_id]).translation
    assert np.allclose(offset, [0, 0, 0.045])


def test_robot_file_with_misspelt_key_names_it(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(THIRD.replace("max_opening", "max_openning"))
    with pytest.raises(RobotError, match="max_openning"):
        load_robot(path)


def test_robot_file_with_unknown_tcp_frame_lists_frames(tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(THIRD.replace('tcp_parent = "tool0"', 'tcp_parent = "tool9"'))
    with pytest.raises(FrameNotFound, match="tool0"):
        load_robot(path)
