"""cell.object — objects to carry: real-sized built-ins (`objects/`) or user meshes, with mass properties.

`load_object(source, *, mass=None, scale=1.0, pose=None, com=None, inertia=None, convex_hull=False)`
returns a `GraspObject` in the world frame (z up, m, kg); `builtin_objects()` lists the built-in names.
"""

from cell.object.builtin import builtin_objects
from cell.object.load import GraspObject, load_object

__all__ = ["GraspObject", "builtin_objects", "load_object"]
