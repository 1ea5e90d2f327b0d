"""Grasp frames: orthonormal TCP poses, closing axis along the contact's, approach ⟂, pre-grasp back-off."""

import numpy as np
import pytest

from cell.errors import InputError
from cell.reach import robot
from cell.reach.frames import grasp_frames


def contacts(n=5, seed=0):
    rng = np.random.default_rng(seed)
    points = rng.uniform(-1, 1, (n, 3))
    axes = rng.normal(size=(n, 3))
    approaches = rng.normal(size=(n, 3))
    return points, axes, approaches


@pytest.mark.parametrize("name", ["panda", "ur5"])
def test_poses_are_rigid_and_put_the_robot_axes_on_the_contact(name):
    r = robot(name)
    points, axes, approaches = contacts()
    g = grasp_frames(points, axes, approaches, closing_axis=r.closing_axis,
                     approach_axis=r.approach_axis)
    assert g.oMtcp.shape == g.oMpregrasp.shape == (5, 8, 4, 4)
    R = g.oMtcp[..., :3, :3]
    assert np.allclose(np.swapaxes(R, -1, -2) @ R, np.eye(3), atol=1e-12)
    assert np.allclose(np.linalg.det(R), 1.0)
    assert np.allclose(g.oMtcp[..., 3, :], [0, 0, 0, 1])
    assert np.allclose(g.oMtcp[..., :3, 3], points[:, None])
    unit_axes = axes / np.linalg.norm(axes, axis=1, keepdims=True)
    closing = R @ r.closing_axis                      # (n, r, 3) world
    approach = R @ r.approach_axis
    sign = np.where(g.flipped, -1.0, 1.0)[None, :, None]
    assert np.allclose(closing, sign * unit_axes[:, None], atol=1e-12)
    assert np.allclose(np.einsum("nri,ni->nr", approach, unit_axes), 0, atol=1e-12)


def test_straight_approach_is_the_given_one_made_perpendicular_and_tilts_turn_it():
    axes = np.array([[0.0, 0.0, 1.0]])
    approaches = np.array([[-1.0, 0.0, 0.3]])          # has a component along the axis
    g = grasp_frames(np.zeros((1, 3)), axes, approaches)
    approach = g.oMtcp[0, :, :3, :3] @ np.array([0.0, 0.0, 1.0])
    assert np.allclose(approach[0], [-1, 0, 0]) and g.tilts[0] == 0 and not g.flipped[0]
    assert np.allclose(approach[1], [-1, 0, 0]) and g.flipped[1]
    # Tilt k turns the approach by tilts[k] about the axis; order by |tilt|.
    angles = np.arctan2(np.cross([-1, 0, 0], approach)[:, 2], approach @ [-1, 0, 0])
    assert np.allclose(angles, g.tilts)
    assert np.all(np.diff(np.abs(g.tilts[::2])) >= 0)
    assert np.isclose(np.abs(g.tilts).max(), np.pi / 3)


def test_pregrasp_is_backed_off_along_the_approach():
    points, axes, approaches = contacts(3, seed=2)
    g = grasp_frames(points, axes, approaches, pregrasp=0.10)
    approach = g.oMtcp[..., :3, :3] @ np.array([0.0, 0.0, 1.0])
    back = g.oMtcp[..., :3, 3] - g.oMpregrasp[..., :3, 3]
    assert np.allclose(np.linalg.norm(back, axis=-1), 0.10)
    assert np.allclose(back, 0.10 * approach)
    assert np.allclose(g.oMpregrasp[..., :3, :3], g.oMtcp[..., :3, :3])


def test_without_flip_every_pose_is_a_distinct_tilt():
    g = grasp_frames(*contacts(2), n_rotations=5, flip=False, max_tilt=np.pi / 2)
    assert g.oMtcp.shape == (2, 5, 4, 4) and not g.flipped.any()
    assert np.allclose(sorted(g.tilts), [-np.pi / 2, -np.pi / 4, 0, np.pi / 4, np.pi / 2])


@pytest.mark.parametrize("kwargs, match", [
    (dict(points=np.zeros((2, 3)), axes=np.zeros((3, 3)) + 1, approaches=np.ones((2, 3))), "same shape"),
    (dict(points=np.zeros((1, 3)), axes=[[0, 0, 1]], approaches=[[0, 0, 2]]), "approaches"),
    (dict(points=np.zeros((1, 3)), axes=[[0, 0, 0]], approaches=[[1, 0, 0]]), "axes"),
    (dict(points=[[np.nan, 0, 0]], axes=[[0, 0, 1]], approaches=[[1, 0, 0]]), "finite"),
    (dict(points=np.zeros((1, 3)), axes=[[0, 0, 1]], approaches=[[1, 0, 0]], n_rotations=3), "even"),
])
def test_bad_contacts_raise_input_error(kwargs, match):
    with pytest.raises(InputError, match=match):
        grasp_frames(**kwargs)
