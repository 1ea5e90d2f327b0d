"""Built-in objects: real-sized meshes built from the TOML specs in `cell.objects` (`objects/`).

Each spec gives a `name`, a `mass` (kg), a `description` and a list of `[[part]]` solids in the
object frame (z up, bottom at z = 0, metres): `shape = "box"` with `size = [x, y, z]`, or
`shape = "cylinder"` with `radius`, `height` and an optional `axis` (default z); every part has a
`center` and an optional `op = "union" | "subtract"` (default union). The parts are fused by manifold3d
through `trimesh.boolean`, so the result is one watertight solid. Built meshes are cached in memory.
"""

from __future__ import annotations

import functools
import importlib.resources
import tomllib

import numpy as np
import trimesh

from cell.errors import MeshError, UnknownName

_SHAPES = ("box", "cylinder")


@functools.lru_cache(maxsize=None)
def builtin_objects() -> list[str]:
    """Names of the built-in objects, sorted."""
    files = importlib.resources.files("cell.objects").iterdir()
    return sorted(f.name[: -len(".toml")] for f in files if f.name.endswith(".toml"))


@functools.lru_cache(maxsize=None)
def builtin_spec(name: str) -> dict:
    """The parsed TOML spec of built-in object `name`; `UnknownName` lists the known ones."""
    if name not in builtin_objects():
        raise UnknownName("object", name, builtin_objects())
    text = importlib.resources.files("cell.objects").joinpath(f"{name}.toml").read_text()
    return tomllib.loads(text)


@functools.lru_cache(maxsize=None)
def builtin_mesh(name: str) -> trimesh.Trimesh:
    """The watertight mesh of built-in object `name`, object frame, m. Cached: callers must copy it."""
    spec = builtin_spec(name)
    solid = None
    for i, part in enumerate(spec["part"]):
        mesh = _part_mesh(part, f"{name}.toml part {i}")
        if solid is None:
            solid = mesh
        elif part.get("op", "union") == "union":
            solid = trimesh.boolean.union([solid, mesh], engine="manifold")
        else:
            solid = trimesh.boolean.difference([solid, mesh], engine="manifold")
    if solid is None or not solid.is_watertight:
        raise MeshError(f"built-in object {name!r}: its parts do not fuse into one watertight solid")
    return solid


def _part_mesh(part: dict, where: str) -> trimesh.Trimesh:
    shape = part.get("shape")
    if shape not in _SHAPES:
        raise MeshError(f"{where}: shape {shape!r}; expected one of {', '.join(_SHAPES)}")
    if part.get("op", "union") not in ("union", "subtract"):
        raise MeshError(f"{where}: op {part['op']!r}; expected 'union' or 'subtract'")
    if shape == "box":
        mesh = trimesh.creation.box(extents=part["size"])
    else:
        mesh = trimesh.creation.cylinder(radius=part["radius"], height=part["height"], sections=32)
        axis = np.asarray(part.get("axis", (0.0, 0.0, 1.0)), dtype=float)
        mesh.apply_transform(trimesh.geometry.align_vectors([0.0, 0.0, 1.0], axis))
    mesh.apply_translation(part["center"])
    return mesh
