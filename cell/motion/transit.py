"""Start → pre-grasp: a joint path from roboplan's RRT-Connect, shortcut, in a mirror of the checker's scene.

roboplan (Pinocchio + coal, C++) plans in its own `Scene`: the robot's, from its URDF and SRDF, is
built once a robot (35 ms for the UR10) and given the world geometry of the checker it plans for,
all in the robot's base frame (swapped when another checker of the same robot plans next; not
thread-safe, like the checker): boxes, spheres and capsules (the cylinder that holds the capsule:
one geometry, as roboplan rebuilds its collision data for each geometry added) inflated by the
checker's `margin`, the object's mesh as it is (roboplan keeps no per-pair margin). Pairs between
two world geometries and between the robot's base links and the boxes are switched off, as in the
checker. The mirror only guides the search: `cell.motion.plan` checks the timed result densely with
the checker itself and asks for another plan (a seed derived from the plan's) when the mirror let
something through.

Why roboplan and not OMPL (both measured by `python -m cell.bench.motion`): OMPL 2.0.1's Python
bindings expose no RNG seed and no way to replace RRT-Connect's state sampler, so two plans from the
same seed differ; roboplan seeds each planner (`RRT.setRngSeed`, `PathShortcutter` seed) and was
also the faster of the two on the built-in scenarios.
"""

from __future__ import annotations

import itertools
import tempfile
import weakref
from dataclasses import dataclass
from pathlib import Path

import coal
import numpy as np
import roboplan.core as rc
import roboplan.rrt as rr
import trimesh

from cell.errors import NoPath
from cell.reach.collision import CollisionChecker

#: Group name of the arm joints in the mirrored scene.
GROUP = "cell_arm"
#: RRT-Connect edge collision-check step in the mirror, rad (the dense check is the checker's).
EDGE_STEP = 0.02
_COLOUR = np.array([0.5, 0.5, 0.5, 1.0])
_scenes: "weakref.WeakKeyDictionary[object, _Scene]" = weakref.WeakKeyDictionary()   # by Robot


@dataclass(frozen=True, eq=False)
class Mirror:
    """roboplan's scene of one checker: `scene`, the arm joints' names and `index` (roboplan's joint
    order → indices into the robot's q)."""

    scene: rc.Scene
    arm_names: tuple[str, ...]
    index: np.ndarray


@dataclass(eq=False)
class _Scene:
    """A robot's roboplan scene and whose world geometry it holds now (`world`: the names added)."""

    mirror: Mirror
    world: list[str]
    owner: "weakref.ref[CollisionChecker] | None" = None


def mirror(checker: CollisionChecker) -> Mirror:
    """The roboplan scene mirroring `checker`: its robot's scene (built on first use, then cached per
    robot), holding this checker's world geometry."""
    robot = checker.robot
    if robot not in _scenes:
        _scenes[robot] = _Scene(_build(robot), [])
    held = _scenes[robot]
    if held.owner is None or held.owner() is not checker:
        for name in held.world:
            held.mirror.scene.removeGeometry(name)
        held.world, held.owner = _populate(held.mirror.scene, checker), weakref.ref(checker)
    return held.mirror


def plan_transit(checker: CollisionChecker, q_start: np.ndarray, q_goal: np.ndarray, *, seed: int,
                 time_budget: float) -> np.ndarray:
    """(k, nq) waypoints from q_start to q_goal (both (nq,), same jaw values), shortcut; the jaws keep
    q_start's values. The straight joint-space segment when it is free in the mirror (checked at
    `EDGE_STEP`), else RRT-Connect. `NoPath` when roboplan finds none within `time_budget` s."""
    m = mirror(checker)
    arm = checker.robot.arm_q
    q_start, q_goal = np.asarray(q_start, dtype=float), np.asarray(q_goal, dtype=float)
    q_end = q_start.copy()
    q_end[arm] = q_goal[arm]
    if not rc.hasCollisionsAlongPath(m.scene, q_start[m.index], q_end[m.index], EDGE_STEP, bisection=True):
        return np.array([q_start, q_end])                         # the straight segment is free
    m.scene.setJointPositions(q_start[m.index])
    options = rr.RRTOptions(group_name=GROUP, rrt_connect=True, max_planning_time=time_budget,
                            max_nodes=100_000, collision_check_step_size=EDGE_STEP)
    planner = rr.RRT(m.scene, options)
    planner.setRngSeed(seed)
    try:
        path = planner.plan(rc.JointConfiguration(list(m.arm_names), q_start[arm]),
                            rc.JointConfiguration(list(m.arm_names), q_goal[arm]))
    except RuntimeError as exc:
        raise NoPath(f"transit: roboplan RRT-Connect found no path ({exc})") from exc
    shortcutter = rc.PathShortcutter(m.scene, rc.PathShortcuttingOptions(
        group_name=GROUP, max_step_size=EDGE_STEP, seed=seed))
    waypoints = np.array(shortcutter.shortcut(path).positions, dtype=float)
    Q = np.repeat(q_start[None], len(waypoints), axis=0)
    Q[:, arm] = waypoints
    Q[0], Q[-1, arm] = q_start, q_goal[arm]
    return Q


def _build(robot) -> Mirror:
    """The robot alone in a roboplan scene (URDF, SRDF, the arm group)."""
    if robot.urdf_path is None or robot.srdf_path is None:
        raise NoPath(f"transit: robot {robot.name!r} has no urdf_path / srdf_path to build roboplan's scene "
                     "from; load it with cell.reach.load_robot")
    urdf = Path(robot.urdf_path)
    scene = rc.Scene(robot.name, rc.loadUrdfSceneDescription(
        str(urdf), [str(p) for p in robot.package_dirs] + [str(urdf.parent)]))
    scene.importSrdf(Path(robot.srdf_path).read_text())
    model = robot.model
    arm_names = tuple(model.names[j] for j in range(1, model.njoints)
                      if model.joints[j].idx_q in set(robot.arm_q.tolist()))
    scene.addGroup(GROUP, list(arm_names))
    index = np.array([model.joints[model.getJointId(n)].idx_q for n in scene.getJointNames()], dtype=int)
    return Mirror(scene=scene, arm_names=arm_names, index=index)


def _populate(scene: rc.Scene, checker: CollisionChecker) -> list[str]:
    """Add the checker's world geometry to the robot's scene; → the names added."""
    robot, gm = checker.robot, checker.geometry_model
    n_robot = robot.collision_model.ngeoms
    world, boxes = [], []
    for g in gm.geometryObjects[n_robot:]:
        names = _add(scene, g.name, g.geometry, g.placement.homogeneous, checker.margin)
        world += names
        if isinstance(g.geometry, coal.Box):
            boxes += names
    base_links = {robot.model.frames[g.parentFrame].name for g in robot.collision_model.geometryObjects
                  if g.parentJoint == 0}
    pairs = list(itertools.combinations(world, 2)) + list(itertools.product(base_links, boxes))
    if pairs:
        scene.setCollisions(pairs, False)
    return world


def _add(scene: rc.Scene, name: str, geometry, baseMg: np.ndarray, margin: float) -> list[str]:
    """Add one world geometry (base frame) to the scene, inflated by `margin`; → the names added."""
    tf = np.asfortranarray(baseMg)
    if isinstance(geometry, coal.Box):
        scene.addBoxGeometry(name, "universe", rc.Box(*(2 * np.asarray(geometry.halfSide) + 2 * margin)),
                             tf, _COLOUR)
        return [name]
    if isinstance(geometry, coal.Sphere):
        scene.addSphereGeometry(name, "universe", rc.Sphere(geometry.radius + margin), tf, _COLOUR)
        return [name]
    if isinstance(geometry, coal.Capsule):                  # the cylinder that holds it, caps included
        r = geometry.radius + margin
        scene.addCylinderGeometry(name, "universe", rc.Cylinder(r, 2 * (geometry.halfLength + r)), tf, _COLOUR)
        return [name]
    if isinstance(geometry, coal.BVHModelBase):
        vertices = np.asarray(geometry.vertices(), dtype=float)
        faces = np.array([[t[0], t[1], t[2]] for t in map(geometry.tri_indices, range(geometry.num_tris))],
                         dtype=np.int64)
        with tempfile.NamedTemporaryFile(suffix=".stl", delete=False) as f:
            path = Path(f.name)
        trimesh.Trimesh(vertices, faces, process=False).export(path)
        try:
            scene.addMeshGeometry(name, "universe", rc.Mesh(str(path)), tf, _COLOUR)
        finally:
            path.unlink()
        return [name]
    raise NoPath(f"transit: world geometry {name!r} of type {type(geometry).__name__} cannot be mirrored")

