"""Real pixels from real Chromium: things appear where the camera says, in their colours, or not at all."""

import io
from dataclasses import replace

import meshcat.geometry as mg
import meshcat.transformations as tf
import numpy as np
import pytest
from PIL import Image

from cell.errors import SceneError
from cell.view import COLOURS, Camera, default_camera, render, set_camera, show, snapshot
from cell.view.scene import human_body_of, robot_points, set_background
from cell.view.snapshot import APPROACH_SECONDS, FPS, approach_path
from viewtest import SIZE, box_mask, chair_scene, colour_mask, rgb, table_scene

MARKERS = {"object": [0.4, 0.1, 0.3], "human": [-0.3, 0.5, 0.9], "robot": [0.9, -0.4, 0.1],
           "chosen": [0.1, -0.2, 1.1]}


def test_drawn_points_land_on_the_pixel_the_camera_projects(browser):
    vis = browser.vis
    vis.delete()
    set_background(vis)
    for part, point in MARKERS.items():
        r, g, b = (int(255 * c) for c in COLOURS[part])
        vis["markers"][part].set_object(mg.Sphere(0.02), mg.MeshBasicMaterial(color=(r << 16) | (g << 8) | b))
        vis["markers"][part].set_transform(tf.translation_matrix(point))
    cam = Camera(target=[0.3, 0.0, 0.5], position=[2.2, -1.6, 1.4], fov=np.radians(45))
    set_camera(vis, cam)
    image = rgb(browser.capture())
    for part, uv in zip(MARKERS, cam.project(list(MARKERS.values()), SIZE)):
        v, u = np.nonzero(colour_mask(image, part))
        assert len(u) > 10, part
        assert np.allclose([u.mean() + 0.5, v.mean() + 0.5], uv, atol=1.5), part


@pytest.fixture(scope="module")
def table_images(browser):
    """The table scene with the robot, without it, and its camera (the same for both)."""
    scene = table_scene("panda")
    cam = default_camera(scene, SIZE)
    return scene, cam, rgb(render(browser, scene, cam)), rgb(render(browser, table_scene(None), cam))


def test_the_snapshot_is_not_blank(table_images):
    _, _, image, _ = table_images
    background = np.all(image == 255, axis=2)
    assert 0.2 < background.mean() < 0.9
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 200


def test_object_hands_and_robot_appear_in_their_colours_where_projected(table_images):
    scene, cam, image, _ = table_images
    body = human_body_of(scene)
    expected = {"object": scene.mesh.vertices, "human": np.vstack([body.starts, body.ends]),
                "robot": robot_points(scene.robot, scene.base_pose, scene.q)}
    for part, points in expected.items():
        mask = colour_mask(image, part)
        inside = box_mask(image.shape, cam.project(points, SIZE), pad=25)
        assert mask.sum() > 300, f"{part}: only {mask.sum()} pixels of its colour"
        assert mask[inside].sum() > 0.98 * mask.sum(), f"{part}: drawn outside where projected"
        assert not mask[~box_mask(image.shape, cam.project(points, SIZE), pad=60)].any()


def test_without_the_robot_no_robot_pixels_remain(table_images):
    _, _, with_robot, without_robot = table_images
    assert colour_mask(with_robot, "robot").sum() > 1000
    assert colour_mask(without_robot, "robot").sum() < 10
    assert colour_mask(without_robot, "object").sum() > 0.9 * colour_mask(with_robot, "object").sum()


def test_candidates_are_coloured_by_status(table_images):
    _, _, image, _ = table_images
    for status in ("chosen", "reachable", "ik_failed"):
        assert colour_mask(image, status, tol=0.05).sum() > 3, status  # balls of a few pixels


def test_snapshot_writes_the_png_it_returns_at_the_size_asked(browser, tmp_path):
    path = tmp_path / "chair.png"
    png = snapshot(chair_scene(), path, browser=browser)
    assert path.read_bytes() == png
    with Image.open(io.BytesIO(png)) as image:
        assert image.format == "PNG" and image.size == SIZE
    assert colour_mask(rgb(png), "robot").sum() > 300 and colour_mask(rgb(png), "object").sum() > 300


def test_snapshot_without_a_browser_starts_and_stops_its_own(tmp_path):
    png = snapshot(table_scene(None, with_candidates=False), size=(320, 240))
    image = rgb(png)
    assert image.shape == (240, 320, 3) and colour_mask(image, "object").sum() > 300


def test_snapshot_refuses_bad_input_before_rendering(browser, tmp_path):
    with pytest.raises(SceneError, match="does not exist"):
        snapshot(table_scene(None), tmp_path / "no" / "such.png", browser=browser)
    with pytest.raises(SceneError, match="differs from the browser"):
        snapshot(table_scene(None), size=(200, 100), browser=browser)
    with pytest.raises(SceneError, match="GraspPlan or a cell.view.Scene"):
        snapshot("table", browser=browser)


def test_show_draws_the_same_scene_into_a_given_visualizer(browser):
    scene = chair_scene()
    cam = default_camera(scene, SIZE)
    assert show(scene, vis=browser.vis, camera=cam) is browser.vis
    image = rgb(browser.capture())
    assert colour_mask(image, "robot").sum() > 300 and colour_mask(image, "human").sum() > 50


def test_the_approach_goes_home_then_pregrasp_then_grasp():
    scene = table_scene("panda")
    robot = scene.robot
    q_pregrasp = robot.q_home + np.r_[0.2 * np.ones(7), 0, 0]
    q = q_pregrasp + np.r_[0.1 * np.ones(7), 0, 0]
    path = approach_path(replace(scene, q=q, q_pregrasp=q_pregrasp, q_home=robot.q_home))
    n1 = round(APPROACH_SECONDS[0] * FPS)
    assert path.shape == (1 + n1 + round(APPROACH_SECONDS[1] * FPS), robot.model.nq)
    assert np.allclose(path[0], robot.q_home) and np.allclose(path[n1], q_pregrasp) and np.allclose(path[-1], q)
    assert np.abs(np.diff(path, axis=0)).max() < 0.02  # small steps: a smooth motion


def _plan():
    """A GraspPlan put together by hand on the built-in table scenario (no planning: fast)."""
    import cell
    from cell.planner.result import Candidate, GraspPlan

    scenario = cell.load_scenario("table")
    robot = cell.robot(scenario.robot)
    q = robot.q_home
    tcp = scenario.base_pose @ robot.tcp_pose(q)
    statuses = ["chosen", "reachable", "ik_failed", "collision", "not_checked"]
    candidates = tuple(
        Candidate(point=np.array([0.6, -0.3 + 0.15 * i, 0.785]), normal=np.array([1.0, 0, 0]),
                  axis=np.array([0, 0, 1.0]), width=0.03, objectives={"area": 0.1 * i, "com_distance": 0.2},
                  layer=0, rank=i, status=s, q=q if s in ("chosen", "reachable") else None)
        for i, s in enumerate(statuses))
    return GraspPlan(q=q, q_pregrasp=q, robot=robot, base_pose=scenario.base_pose, tcp_pose=tcp,
                     pregrasp_pose=tcp, contact=candidates[0], objectives=candidates[0].objectives,
                     scenario=scenario, candidates=candidates)


def test_a_plan_becomes_a_scene_with_candidates_by_status_or_by_objective():
    from cell.view import scene_from_plan
    from cell.view.scene import COLORMAP

    from matplotlib import colormaps

    plan = _plan()
    scene = scene_from_plan(plan)
    assert scene.robot is plan.robot and np.allclose(scene.q, plan.q) and scene.name == "table"
    assert np.allclose(scene.candidate_colours, [COLOURS[c.status] for c in plan.candidates])
    by_area = scene_from_plan(plan, colour_by="area").candidate_colours
    assert np.allclose(by_area[0], colormaps[COLORMAP](0.0)[:3]) and np.allclose(by_area[-1], colormaps[COLORMAP](1.0)[:3])
    with pytest.raises(SceneError, match="not an objective"):
        scene_from_plan(plan, colour_by="volume")


def test_snapshot_of_a_plan_shows_its_robot_object_and_hands(browser):
    image = rgb(snapshot(_plan(), browser=browser))
    for part in ("robot", "object", "human"):
        assert colour_mask(image, part).sum() > 100, part
