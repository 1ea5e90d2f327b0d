"""One call to see a plan: `show(plan)` in a meshcat page a person opens, `snapshot(plan)` as a PNG
rendered offscreen by headless Chromium (see `cell.view.browser`).

Both take a `GraspPlan` (drawn with `scene_from_plan`) or a `Scene`. The camera defaults to
`default_camera(scene, size)`: from the side of the person→robot line, a little above, seeing the
whole cell; `view="grasp"` is `grasp_camera`, a close-up of the jaws on the object. `show` plays the
plan's trajectory (`plan.motion.t`, `.q`) when it has one, else the approach home → pre-grasp → grasp.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from cell.errors import SceneError
from cell.geometry import cross
from cell.view.browser import Browser
from cell.view.camera import Camera, camera_for, set_camera
from cell.view.scene import Scene, draw_scene, scene_from_plan

DEFAULT_SIZE = (1024, 768)
"""px, (width, height) of a snapshot."""

ELEVATION = 0.6
"""Rise of the default view direction per unit of horizontal distance (≈ 31° above the horizon)."""

APPROACH_SECONDS = (2.0, 1.0)
"""s, durations of the animation's two legs: home → pre-grasp, pre-grasp → grasp."""

FPS = 30
"""frames per second of the approach animation."""

GRASP_HALF_WIDTH = 0.15
"""m, the grasp close-up frames everything within this distance of the TCP."""

VIEWS = ("cell", "grasp")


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
    side = cross([0.0, 0.0, 1.0], across / np.linalg.norm(across))
    return camera_for(scene.points(), view_direction=side + [0.0, 0.0, ELEVATION], size=size)


def grasp_camera(scene: Scene, size=DEFAULT_SIZE) -> Camera:
    """A close-up of the grasp: looking at the TCP across both the closing and the approach axes (so
    both pads and the material between them are in view), from a little above, on the side away
    from the robot's base."""
    if scene.tcp_pose is None or scene.robot is None:
        raise SceneError("the grasp view needs a scene with a robot and a tcp_pose (a GraspPlan's scene)")
    R, tcp = scene.tcp_pose[:3, :3], scene.tcp_pose[:3, 3]
    closing, approach = R @ scene.robot.closing_axis, R @ scene.robot.approach_axis
    side = cross(closing, approach)
    side = side if side @ (tcp - scene.base_pose[:3, 3]) >= 0 else -side     # away from the robot's base
    corners = tcp + GRASP_HALF_WIDTH * np.vstack([np.eye(3), -np.eye(3)])
    return camera_for(corners, view_direction=side + np.array([0.0, 0.0, 0.3]), size=size)


def view_camera(scene: Scene, view: str, size) -> Camera:
    """The camera of a named `view` ("cell": `default_camera`, "grasp": `grasp_camera`)."""
    if view not in VIEWS:
        raise SceneError(f"view {view!r} is not one of {', '.join(VIEWS)}")
    return default_camera(scene, size) if view == "cell" else grasp_camera(scene, size)


def render(browser: Browser, scene: Scene, camera: Camera | None = None, view: str = "cell") -> bytes:
    """PNG bytes of `scene` seen by `camera` (default: the camera of `view`) in `browser`, replacing
    whatever the browser showed."""
    camera = camera if camera is not None else view_camera(scene, view, browser.size)
    vis = browser.vis
    vis.delete()
    draw_scene(vis, scene)
    set_camera(vis, camera)
    return browser.capture()


def snapshot(plan_or_scene, path=None, *, size=None, view: str = "cell", camera: Camera | None = None,
             browser: Browser | None = None) -> bytes:
    """Render a `GraspPlan` or `Scene` offscreen → PNG bytes of `size` (width, height) px (default
    `DEFAULT_SIZE`), also written to `path` if given. view : "cell" (all of it) or "grasp" (the jaws on
    the object, close up); `camera`, if given, replaces the view's.

    browser : a running `Browser` to reuse (its size is used; `size`, if given, must match), else one
    is started for this image and stopped afterwards, on every path. `ViewerError` if Chromium is
    missing (with how to install it) or does not answer in time.
    """
    scene = as_scene(plan_or_scene)
    if view not in VIEWS:
        raise SceneError(f"view {view!r} is not one of {', '.join(VIEWS)}")
    if path is not None:
        path = Path(path)
        if not path.parent.is_dir():
            raise SceneError(f"snapshot path {str(path)!r}: folder {str(path.parent)!r} does not exist")
    if browser is not None:
        if size is not None and tuple(size) != browser.size:
            raise SceneError(f"size {tuple(size)} differs from the browser's {browser.size}; "
                             f"omit size or start a Browser of that size")
        png = render(browser, scene, camera, view)
    else:
        with Browser(DEFAULT_SIZE if size is None else size) as own:
            png = render(own, scene, camera, view)
    if path is not None:
        path.write_bytes(png)
    return png


def show(plan_or_scene, *, vis=None, camera: Camera | None = None, animate: bool = True,
         trajectory=None):
    """Draw a `GraspPlan` or `Scene` in meshcat (a new `meshcat.Visualizer` unless `vis` is given;
    its URL is printed) and return the Visualizer. With `animate`, the robot plays `trajectory`
    ((t (k,) s, q (k, nq)); default the plan's `motion.t`, `motion.q` when it has one) in real time,
    else, given a plan's pre-grasp, moves home → pre-grasp → grasp (`APPROACH_SECONDS`); it stays at
    the last configuration."""
    import meshcat

    motion = getattr(plan_or_scene, "motion", None)
    if trajectory is None and motion is not None:
        trajectory = (motion.t, motion.q)
    scene = as_scene(plan_or_scene)
    if vis is None:
        vis = meshcat.Visualizer()
    vis.delete()
    viz = draw_scene(vis, scene)
    set_camera(vis, camera if camera is not None else default_camera(scene))
    if animate and viz is not None and trajectory is not None:
        animate_approach(vis, viz, resample(*trajectory, robot=scene.robot))
    elif animate and viz is not None and scene.q_pregrasp is not None:
        animate_approach(vis, viz, approach_path(scene))
    return vis


def resample(t, q, *, robot=None, fps: int = FPS) -> np.ndarray:
    """(m, nq) configurations of the trajectory (t (k,) s, increasing; q (k, nq)) at `fps` frames per
    second, linearly interpolated per joint, first and last samples included."""
    t, q = np.asarray(t, dtype=float).reshape(-1), np.asarray(q, dtype=float)
    if q.ndim != 2 or len(q) != len(t) or len(t) < 1 or not np.all(np.isfinite(q)) or \
            not np.all(np.diff(t) > 0) or (robot is not None and q.shape[1] != robot.model.nq):
        raise SceneError(f"a trajectory is increasing times t (k,) s and q (k, nq), got t {t.shape} "
                         f"and q {q.shape}")
    frames = np.append(np.arange(t[0], t[-1], 1.0 / fps), t[-1])
    return np.column_stack([np.interp(frames, t, q[:, j]) for j in range(q.shape[1])])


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


__all__ = ["DEFAULT_SIZE", "VIEWS", "animate_approach", "approach_path", "as_scene", "default_camera",
           "grasp_camera", "render", "resample", "show", "snapshot", "view_camera"]
