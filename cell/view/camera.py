"""The meshcat camera: where it stands, what it looks at, and where a world point lands in the image.

A `Camera` is a perspective camera in the world frame (z up, m) looking from `position` at `target`,
with image up as close to world +z as the view allows, and a vertical field of view `fov` (rad).
`set_camera(vis, camera)` places meshcat's default camera so; `camera.project(points, size)` gives
pixel coordinates in an image of `size` = (width, height) px (u to the right, v down, origin at the
top-left corner), the same projection three.js applies, so tests can check where things appear.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from cell.errors import SceneError
from cell.geometry import cross

DEFAULT_FOV = math.radians(40.0)
"""rad, vertical field of view of snapshots (meshcat's own default is 75°, a wide angle)."""

THREE_FROM_WORLD = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])
"""meshcat's camera lives under `/Cameras/default/rotated`, turned +90° about x: three.js y-up axes."""



@dataclass(frozen=True)
class Camera:
    """A perspective camera. target, position : (3,) float, m, world frame; fov : vertical, rad."""

    target: np.ndarray
    position: np.ndarray
    fov: float = DEFAULT_FOV

    def __post_init__(self):
        for name in ("target", "position"):
            v = np.asarray(getattr(self, name), dtype=float)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise SceneError(f"camera {name} must be 3 finite numbers (m, world), got {getattr(self, name)!r}")
            object.__setattr__(self, name, v)
        if np.linalg.norm(self.position - self.target) < 1e-6:
            raise SceneError(f"camera position {self.position} is on its target; move it away")
        if not 0.0 < float(self.fov) < math.pi:
            raise SceneError(f"camera fov must be in (0, pi) rad, got {self.fov!r}")

    def axes(self) -> np.ndarray:
        """(3, 3) rotation worldRcamera, columns = image right, image up, backward (OpenGL camera)."""
        back = (self.position - self.target) / np.linalg.norm(self.position - self.target)
        right = cross([0.0, 0.0, 1.0], back)
        if np.linalg.norm(right) < 1e-9:  # looking straight down or up: three.js keeps world +y up
            right = cross([0.0, 1.0, 0.0], back)
        right /= np.linalg.norm(right)
        return np.column_stack([right, cross(back, right), back])

    def project(self, points, size) -> np.ndarray:
        """(n, 2) pixel coordinates (u right, v down) of `points` (n, 3) m, world, in a `size` image;
        points behind the camera get NaN."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        width, height = size
        local = (points - self.position) @ self.axes()
        depth = -local[:, 2]
        f = 1.0 / math.tan(self.fov / 2.0)
        with np.errstate(divide="ignore", invalid="ignore"):
            x = np.where(depth > 0, f * height / width * local[:, 0] / depth, np.nan)
            y = np.where(depth > 0, f * local[:, 1] / depth, np.nan)
        return np.column_stack([(x + 1.0) * width / 2.0, (1.0 - y) * height / 2.0])


def camera_for(points, *, view_direction=(1.0, -1.0, 0.6), fov: float = DEFAULT_FOV,
               size=(480, 360), margin: float = 1.1) -> Camera:
    """A camera that sees every one of `points` (n, 3) m, world, looking along -`view_direction`
    (world, from the scene toward the camera), at the centre of their bounding box, `margin` ≥ 1
    times further than the tightest fit of their bounding sphere in the `size` image."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    if points.shape[0] == 0 or not np.all(np.isfinite(points)):
        raise SceneError(f"camera_for needs finite (n, 3) points, n >= 1, got shape {points.shape}")
    direction = np.asarray(view_direction, dtype=float)
    if direction.shape != (3,) or not np.linalg.norm(direction) > 0:
        raise SceneError(f"view_direction must be a non-zero 3-vector, got {view_direction!r}")
    centre = (points.min(axis=0) + points.max(axis=0)) / 2.0
    radius = max(float(np.linalg.norm(points - centre, axis=1).max()), 0.05)
    half = min(fov, 2.0 * math.atan(math.tan(fov / 2.0) * size[0] / size[1])) / 2.0
    distance = margin * radius / math.sin(half)
    return Camera(centre, centre + distance * direction / np.linalg.norm(direction), fov)


def set_camera(vis, camera: Camera) -> None:
    """Place meshcat's default camera of `vis` as `camera`.

    meshcat 0.3's orbit controls always aim at the page's origin, whatever `/Cameras/default`'s
    transform: so the scene root `/meshcat` is shifted by -target (everything drawn under it keeps
    its world coordinates relative to that root) and the camera put at `position - target`, in the
    rotated three.js axes of `/Cameras/default/rotated`. A person orbiting in `show` then turns about
    the target.
    """
    import meshcat.transformations as tf

    vis["/meshcat"].set_transform(tf.translation_matrix(-camera.target))
    vis["/Cameras/default"].set_transform(np.eye(4))
    lens = vis["/Cameras/default/rotated/<object>"]
    lens.set_property("position", (THREE_FROM_WORLD @ (camera.position - camera.target)).tolist())
    lens.set_property("fov", math.degrees(camera.fov))
