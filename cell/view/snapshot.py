"""One call to see a plan: `show(plan)` in a meshcat page a person opens, `snapshot(plan)` as a PNG
rendered offscreen by headless Chromium (see `cell.view.browser`).

Both take a `GraspPlan` (drawn with `scene_from_plan`) or a `Scene`. The camera defaults to
`default_camera(scene, size)`: from the side of the person→robot line, a little above, seeing the
whole cell.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cell.errors import SceneError
from cell.view.browser import Browser
from cell.view.camera import Camera, camera_for, set_camera
from cell.view.scene import Scene, draw_scene, scene_from_plan

DEFAULT_SIZE = (480, 360)
"""px, (width, height) of a snapshot."""

ELEVATION = 0.6
"""Rise of the default view direction per unit of horizontal distance (≈ 31° above the horizon)."""

APPROACH_SECONDS = (2.0, 1.0)
"""s, durations of the animation's two legs: home → pre-grasp, pre-grasp → grasp."""

FPS = 30
"""frames per second of the approach animation."""


def as_scene(plan_or_scene) -> Scene:
    """A `Scene` from a `Scene` (as is) or a `GraspPlan`."""
    if isinstance(plan_or_scene, Scene):
        return plan_or_scene
    from cell.planner.result import GraspPlan

    if isinstance(plan_or_scene, GraspPlan):
        return scene_from_plan(plan_or_scene)
    raise SceneError(f"expected a GraspPlan or a cell.view.Scene, got {type(plan_or_scene).__name__}")


def default_camera(scene: Scene, size=DEFAULT_SIZE) -> Camera:
    """A camera seeing all of `scene` from the person's left side of the person→robot line, above it."""
    person = scene.hands.mean(axis=0) + scene.toward_person
    robot = scene.base_pose[:3, 3] if scene.robot is not None else scene.mesh.centroid
    across = np.array([person[0] - robot[0], person[1] - robot[1], 0.0])
    if np.linalg.norm(across) < 1e-6:
        across = np.array([1.0, 0.0, 0.0])
    side = np.cross([0.0, 0.0, 1.0], across / np.linalg.norm(across))
    return camera_for(scene.points(), view_direction=side + [0.0, 0.0, ELEVATION], size=size)


def render(browser: Browser, scene: Scene, camera: Camera | None = None) -> bytes:
    """PNG bytes of `scene` seen by `camera` (default `default_camera`) in `browser`, replacing
    whatever the browser showed."""
    vis = browser.vis
    vis.delete()
    draw_scene(vis, scene)
    set_camera(vis, camera if camera is not None else default_camera(scene, browser.size))
    return browser.capture()


def snapshot(plan_or_scene, path=None, *, size=None, camera: Camera | None = None,
             browser: Browser | None = None) -> bytes:
    """Render a `GraspPlan` or `Scene` offscreen → PNG bytes of `size` (width, height) px, also written
    to `path` if given.

    browser : a running `Browser` to reuse (its size is used; `size`, if given, must match), else one
    is started for this image and stopped afterwards, on every path. `ViewerError` if Chromium is
    missing (with how to install it) or does not answer in time.
    """
    scene = as_scene(plan_or_scene)
    if path is not None:
        path = Path(path)
        if not path.parent.is_dir():
            raise SceneError(f"snapshot path {str(path)!r}: folder {str(path.parent)!r} does not exist")
    if browser is not None:
        if size is not None and tuple(size) != browser.size:
            raise SceneError(f"size {tuple(size)} differs from the browser's {browser.size}; "
                             f"omit size or start a Browser of that size")
        png = render(browser, scene, camera)
    else:
        with Browser(DEFAULT_SIZE if size is None else size) as own:
            png = render(own, scene, camera)
    if path is not None:
        path.write_bytes(png)
    return png


def show(plan_or_scene, *, vis=None, camera: Camera | None = None, animate: bool = True):
    """Draw a `GraspPlan` or `Scene` in meshcat (a new `meshcat.Visualizer` unless `vis` is given;
    its URL is printed) and return the Visualizer. With `animate` and a plan's pre-grasp, the robot
    moves home → pre-grasp → grasp (`APPROACH_SECONDS`) and stays at the grasp."""
    import meshcat

    scene = as_scene(plan_or_scene)
    if vis is None:
        vis = meshcat.Visualizer()
    vis.delete()
    viz = draw_scene(vis, scene)
    set_camera(vis, camera if camera is not None else default_camera(scene))
    if animate and viz is not None and scene.q_pregrasp is not None:
        animate_approach(vis, viz, approach_path(scene))
    return vis


def approach_path(scene: Scene) -> np.ndarray:
    """(k, nq) configurations home → pre-grasp → grasp at `FPS`, interpolated in joint space."""
    import pinocchio as pin

    if scene.robot is None or scene.q_pregrasp is None:
        raise SceneError("the approach needs a scene with a robot, q and q_pregrasp (a GraspPlan's scene)")
    model = scene.robot.model
    home = scene.q_home if scene.q_home is not None else scene.robot.q_home
    legs = ((home, scene.q_pregrasp), (scene.q_pregrasp, scene.configuration()))
    path = [np.asarray(home, dtype=float)]
    for (qa, qb), seconds in zip(legs, APPROACH_SECONDS):
        n = max(1, round(seconds * FPS))
        path += [pin.interpolate(model, np.asarray(qa, dtype=float), np.asarray(qb, dtype=float), i / n)
                 for i in range(1, n + 1)]
    return np.array(path)


def animate_approach(vis, viz, path) -> None:
    """Play the (k, nq) joint `path` on the robot `viz` (`draw_robot`'s MeshcatVisualizer) as a meshcat
    Animation at `FPS`, once."""
    from meshcat.animation import Animation

    animation = Animation(default_framerate=FPS)
    drawn = viz.viewer
    try:
        for i, q in enumerate(path):
            with animation.at_frame(vis, i) as frame:
                viz.viewer = frame
                viz.display(q)
    finally:
        viz.viewer = drawn
    vis.set_animation(animation, play=True, repetitions=1)


__all__ = ["DEFAULT_SIZE", "animate_approach", "approach_path", "as_scene",
           "default_camera", "render", "show", "snapshot"]
