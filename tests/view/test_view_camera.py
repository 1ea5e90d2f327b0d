"""Camera maths without a browser: the projection, the fit, the checks (pixels: test_view_snapshot)."""

import math

import numpy as np
import pytest

from cell.errors import SceneError
from cell.view import Camera, camera_for


def test_target_projects_to_the_image_centre_and_up_is_up():
    cam = Camera(target=[0.3, -0.2, 0.5], position=[2.0, 1.0, 1.5])
    uv = cam.project([[0.3, -0.2, 0.5], [0.3, -0.2, 0.7]], (480, 360))
    assert np.allclose(uv[0], [240.0, 180.0])
    assert uv[1, 1] < uv[0, 1] - 5  # a point above the target is higher in the image (smaller v)


def test_a_point_at_the_edge_of_the_vertical_field_of_view_lands_on_the_top_row():
    fov = math.radians(40)
    cam = Camera(target=[0, 0, 0], position=[2.0, 0, 0], fov=fov)
    top = [0.0, 0.0, 2.0 * math.tan(fov / 2)]
    assert np.allclose(cam.project([top], (480, 360)), [[240.0, 0.0]])


def test_points_behind_the_camera_have_no_pixel():
    cam = Camera(target=[0, 0, 0], position=[1, 0, 0])
    assert np.all(np.isnan(cam.project([[3.0, 0, 0]], (100, 100))))


def test_camera_for_frames_every_point_inside_the_image():
    rng = np.random.default_rng(3)
    points = rng.uniform([-1, -0.5, 0], [2, 0.5, 1.2], size=(200, 3))
    for direction in ([1, -1, 0.6], [0, 1, 0.2], [-1, 0, 2]):
        uv = camera_for(points, view_direction=direction, size=(480, 360)).project(points, (480, 360))
        assert np.all((uv >= 0) & (uv <= [480, 360]))
        assert np.ptp(uv[:, 0]) > 100 or np.ptp(uv[:, 1]) > 100  # and fills a good part of it


@pytest.mark.parametrize("kwargs, words", [
    (dict(target=[0, 0, 0], position=[0, 0, 0]), "on its target"),
    (dict(target=[0, 0, np.nan], position=[1, 0, 0]), "target"),
    (dict(target=[0, 0], position=[1, 0, 0]), "target"),
    (dict(target=[0, 0, 0], position=[1, 0, 0], fov=4.0), "fov"),
])
def test_a_degenerate_camera_is_refused(kwargs, words):
    with pytest.raises(SceneError, match=words):
        Camera(**kwargs)


def test_camera_for_refuses_no_points():
    with pytest.raises(SceneError, match="points"):
        camera_for(np.zeros((0, 3)))
