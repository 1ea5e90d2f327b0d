"""Pose the person: stand the human model on the floor behind the hands, facing the object, and move
its trunk and arms so that its grip points are on the hand points (world frame, z up, m, rad).

The person stands with both feet flat on z = floor_z, centred between the hands, facing
-`toward_person`, its pelvis a standing distance d behind the hands' midpoint along `toward_person`.
d, a crouch c (hips, knees and ankles bent by c, 2c, c: the feet stay flat and in place, the pelvis
sinks, for hands low in front) and the 21 joints of the trunk (lumbar, thoracic), clavicles,
shoulders, elbows and wrists are solved together by a damped least-squares IK on the two grip points
(Levenberg–Marquardt steps, weighted so that the arms move before the trunk), with a posture task in
the task's null space pulling toward `REFERENCE` (upright torso, upper arms down and a little forward, elbows bent, the
comfortable standing distance); every step is clipped to the model's joint limits and to
`STANDING` (d). Holds the body cannot make raise `HandsError` with the reason.

With `obstacle=` (the object held, a world-frame mesh) every capsule but the hands' is kept
`CLEARANCE` out of it: when the free posture crosses it, the IK goes on with a row per capsule near
it (coal signed distance, `cell.human.clearance`), so the person steps back, crouches less and bends
the trunk forward; a posture still crossing it raises `HandsError`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from cell.errors import HandsError, SettingsError
from cell.geometry import cross, frozen, horizontal_unit
from cell.human.clearance import BodyCapsules, Obstacle, body_capsules, distances, inside, joint_placements
from cell.human.clearance import obstacle as _obstacle
from cell.human.model import MODEL_STATURE, HumanModel, human_model
from cell.settings import HumanSettings

DEFAULT_SETTINGS = HumanSettings()
"""The `[human]` defaults (frozen: safe as a default argument)."""

REACH_TOLERANCE = 1e-3
"""m, the IK stops when both grip points are this close to the hand points."""
HOLD_TOLERANCE = 0.01
"""m, a grip point farther than this from its hand point after the IK: the hold is refused."""
MAX_ITERATIONS = 150
DAMPING = 1e-3
"""Levenberg–Marquardt damping λ² (m²) of the weighted least-squares step."""
POSTURE_GAIN = 0.1
"""Fraction of the posture error corrected per iteration, in the null space of the hand task."""

TRUNK_JOINTS = ("middle_lumbar_Z", "middle_lumbar_X", "middle_thoracic_Z", "middle_thoracic_X",
                "middle_thoracic_Y")
ARM_JOINTS = tuple(f"{side}_{j}" for side in ("left", "right") for j in (
    "clavicle_joint_X", "shoulder_Z", "shoulder_X", "shoulder_Y", "elbow_Z", "elbow_Y", "wrist_Z",
    "wrist_X"))

REFERENCE = {"shoulder_Z": 0.35, "shoulder_X": 0.15, "elbow_Z": 1.3}
"""rad, the natural posture of the arms (both sides; the URDF's axes are mirrored): upper arm 20°
forward and 9° out, elbow bent 75°; every other joint 0 (upright)."""

STIFFNESS = {"middle": 10.0, "clavicle": 5.0, "wrist": 3.0, "": 1.0}
"""Weight of a joint's motion in the least-squares step, by name (first match): the trunk moves last."""
LEG_JOINTS = ("hip_Z", "knee_Z", "ankle_Z")
CROUCH_COUPLING = np.array([1.0, 2.0, 1.0])
"""A crouch c bends hip, knee and ankle by (c, 2c, c): thigh forward, shank back, foot flat."""
LEG_COUPLING = np.tile(CROUCH_COUPLING, 2)
"""`CROUCH_COUPLING` for both legs (left, right), in the order of `LEG_JOINTS`."""
MAX_CROUCH = 0.6
"""rad, deepest crouch (knees bent 69°)."""
CROUCH_STIFFNESS = 3.0
STANDING_STIFFNESS = 0.5
"""Weight of the standing distance d (m) in the step: stepping is cheaper than bending."""

CLEARANCE = 0.01
"""m, with an obstacle the IK keeps every non-hand capsule this far from it (a posture whose
capsules cross it is refused; the hands hold it and may touch it)."""
PENETRATION_TOLERANCE = 1e-3
"""m, deepest crossing of the obstacle by a non-hand capsule accepted after the IK."""
ACTIVATION = 0.03
"""m, a capsule nearer the obstacle than this may not come nearer (a row of the IK step)."""

STANDING = (0.12, 0.75)
"""m, bounds of the standing distance d (pelvis behind the hands' midpoint) for the URDF's stature
(`MODEL_STATURE`); both scale with the stature."""


@dataclass(frozen=True)
class BodyPart:
    """One body segment as a capsule, world frame: ends a, b (3,) m, radius m; `region` its
    ISO/TS 15066 body region (head, neck, trunk, upper arms, forearms, hands, thighs, lower legs)."""

    name: str
    region: str
    a: np.ndarray
    b: np.ndarray
    radius: float


@dataclass(frozen=True, eq=False)
class Person:
    """The posed co-carrier, world frame (z up, m, rad).

    model : pin.Model at `stature` (root = pelvis, fixed; ISB axes: x forward, y up, z right)
    q : (nq,) rad, within the model's limits; oMroot : (4, 4) pelvis frame in the world
    stature : m; hands : (2, 3) m, the grip points reached (left, right)
    standing_distance : m, pelvis behind the hands' midpoint along toward_person
    parts : capsules of the body segments in the regions asked for
    visual_model : pin.GeometryModel of the meshes (`meshPath`, `meshScale` at this stature);
    mesh_poses : (n_visual, 4, 4) world placement of each of its geometries
    """

    model: pin.Model
    q: np.ndarray
    oMroot: np.ndarray
    stature: float
    hands: np.ndarray
    standing_distance: float
    parts: tuple[BodyPart, ...]
    visual_model: pin.GeometryModel
    mesh_poses: np.ndarray

    def frame_position(self, name: str) -> np.ndarray:
        """(3,) m, world position of the model's frame `name` at `q`."""
        data = pin.Data(self.model)
        pin.framesForwardKinematics(self.model, data, self.q)
        return self.oMroot[:3, :3] @ data.oMf[self.model.getFrameId(name)].translation + self.oMroot[:3, 3]


def pose_person(hands, toward_person, *, settings: HumanSettings = DEFAULT_SETTINGS,
                floor_z: float = 0.0, obstacle=None) -> Person:
    """The person standing on the floor behind `hands`, holding them (see the module docstring).

    hands : (2, 3) float, m, world — left and right hand points on the object
    toward_person : (3,) float, world — from the object toward the person; its horizontal part is used
    settings : `HumanSettings` (stature, regions); floor_z : m, the floor's height
    obstacle : world-frame `trimesh.Trimesh` (the object held) or None — every capsule but the
        hands' is kept `CLEARANCE` from it (the person steps back, crouches less, bends forward)
    Raises `HandsError` when the hands are malformed or no standing person can hold them (clear of
    the obstacle); `MeshError` when the obstacle is not a mesh.
    """
    hands = np.asarray(hands, dtype=float)
    if hands.shape != (2, 3) or not np.all(np.isfinite(hands)):
        raise HandsError(f"hands must be a finite (2, 3) array (left, right; m, world), got shape "
                         f"{hands.shape}")
    t = horizontal_unit(toward_person, "toward_person", HandsError)
    if not isinstance(settings, HumanSettings):
        raise SettingsError(f"settings must be a HumanSettings, got {type(settings).__name__}", key="[human]")
    if not np.isfinite(floor_z):
        raise HandsError(f"floor_z must be a finite height (m), got {floor_z!r}")
    obs = None if obstacle is None else _obstacle(obstacle)
    body = human_model(settings.stature)
    solver = _solver(body)
    _check_hold(body, solver, hands, float(floor_z))

    forward = -t
    R = np.column_stack([forward, [0.0, 0.0, 1.0], cross(forward, [0.0, 0.0, 1.0])])
    mid = hands.mean(axis=0)
    base = np.array([mid[0], mid[1], floor_z + body.pelvis_height])
    data = pin.Data(body.model)
    x, q, root, grips, clearance = _solve(body, solver, hands, R, base, t, data, obs)
    d = float(x[0])
    error = np.linalg.norm(grips - hands, axis=1)
    if not error.max() <= HOLD_TOLERANCE:                  # (NaN: refused)
        k = int(error.argmax())
        side = ("left", "right")[k]
        why = ("too far from where the person could stand" if d >= solver.hi[0] - 1e-6
               else "not reachable from one place in a natural posture")
        clear = "" if obs is None else " clear of the object"
        raise HandsError(f"the {side} hand point {hands[k].round(3).tolist()} is {why}{clear}: the closest "
                         f"grip reached is {error[k]:.3f} m away (stature {body.stature} m); move the "
                         f"hands closer together or to the person's side of the object")
    if not clearance.min() >= -PENETRATION_TOLERANCE:
        k = int(clearance.argmin())
        name = body_capsules(body).names[k]
        depth = "its centre inside" if np.isinf(clearance[k]) else f"{-clearance[k]:.3f} m deep"
        raise HandsError(f"no collision-free posture holds the hands {hands.round(3).tolist()}: the "
                         f"person's {name} stays in the object ({depth}); move the hands to where the "
                         f"person can stand clear of the object (an edge facing toward_person)")
    return _person(body, data, q, _oMroot(R, root), grips, d, settings.regions)


@dataclass(frozen=True, eq=False)
class _Solver:
    """Index sets, bounds and references of the IK at one stature; x = [d, c, q[idx]]."""

    idx: np.ndarray          # (n,) q indices of the trunk and arm joints
    legs: np.ndarray         # (6,) q indices of hip_Z, knee_Z, ankle_Z, left then right
    lo: np.ndarray           # (2 + n,) bounds of x
    hi: np.ndarray
    x_ref: np.ndarray        # (2 + n,) the natural posture and standing distance
    inv_weight: np.ndarray   # (2 + n,) 1 / stiffness
    max_span: float          # m, the widest hold: grip to grip with both arms out sideways
    knee_height: float       # m above the soles
    ankle: int               # frame id of the left ankle (it stays on the floor as the knees bend)
    ankle0: np.ndarray       # (3,) m, its position in the pelvis frame at c = 0 (the feet's place)


@functools.lru_cache(maxsize=8)
def _solver(body: HumanModel) -> _Solver:
    model = body.model
    names = TRUNK_JOINTS + ARM_JOINTS
    joint_q = {model.names[j]: model.joints[j].idx_q for j in range(1, model.njoints)}
    idx = np.array([joint_q[n] for n in names])
    legs = np.array([joint_q[f"{side}_{j}"] for side in ("left", "right") for j in LEG_JOINTS])
    ref = np.array([next((v for k, v in REFERENCE.items() if n.endswith(k)), 0.0) for n in names])
    stiff = np.array([next(v for k, v in STIFFNESS.items() if k in n) for n in names])
    scale = body.stature / MODEL_STATURE
    d_bounds = (STANDING[0] * scale, STANDING[1] * scale)
    data = pin.Data(model)
    q = pin.neutral(model)
    q[idx] = ref
    pin.framesForwardKinematics(model, data, q)
    d_ref = float(np.mean([data.oMf[f].translation[0] for f in body.grip_frames]))
    pin.framesForwardKinematics(model, data, pin.neutral(model))
    shoulders = [data.oMi[model.getJointId(f"{s}_shoulder_Z")].translation for s in ("left", "right")]
    arm = np.linalg.norm(data.oMf[body.grip_frames[0]].translation - shoulders[0])
    knee = data.oMi[model.getJointId("left_knee_Z")].translation[1] + body.pelvis_height
    ankle = model.getFrameId("left_foot_virtual")
    return _Solver(idx=idx, legs=legs, lo=np.r_[d_bounds[0], 0.0, model.lowerPositionLimit[idx]],
                   hi=np.r_[d_bounds[1], MAX_CROUCH, model.upperPositionLimit[idx]],
                   x_ref=np.r_[np.clip(d_ref, *d_bounds), 0.0, ref],
                   inv_weight=1.0 / np.r_[STANDING_STIFFNESS, CROUCH_STIFFNESS, stiff],
                   max_span=float(np.linalg.norm(shoulders[0] - shoulders[1]) + 2 * arm),
                   knee_height=float(knee), ankle=ankle,
                   ankle0=frozen(data.oMf[ankle].translation.copy()))


def _check_hold(body: HumanModel, solver: _Solver, hands: np.ndarray, floor_z: float) -> None:
    span = float(np.linalg.norm(hands[0] - hands[1]))
    if span > solver.max_span:
        raise HandsError(f"the hands are {span:.3f} m apart, farther than the arms allow (at most "
                         f"{solver.max_span:.3f} m at stature {body.stature} m); put them closer together")
    high, low = hands[:, 2].max() - floor_z, hands[:, 2].min() - floor_z
    if high > body.stature:
        raise HandsError(f"a hand is {high:.3f} m above the floor, above the head of a person "
                         f"{body.stature} m tall; lower the hands or raise [human].stature")
    if low < solver.knee_height:
        raise HandsError(f"a hand is {low:.3f} m above the floor, below the knees ({solver.knee_height:.3f} m) "
                         f"of a person {body.stature} m tall; raise the hands")


def _solve(body: HumanModel, solver: _Solver, hands: np.ndarray, R: np.ndarray, base: np.ndarray,
           t: np.ndarray, data: pin.Data, obs: Obstacle | None = None):
    """(x = [d, c, q[idx]], q, root (3,) world, grips (2, 3) world, clearance (m,) m) closest to the
    hand points, `data` left at q; clearance: the signed distances of `BodyCapsules` to `obs` (inf
    without it, and for a capsule farther than `ACTIVATION` from its bounds).

    The crouch c sets hip, knee and ankle to (c, 2c, c): the feet stay flat and the pelvis, its
    orientation unchanged, moves by minus the ankle's motion in the pelvis frame (feet fixed). With
    an obstacle, the free posture first; if a capsule then crosses the obstacle, the IK goes on from
    it with one row per capsule nearer than `ACTIVATION`: its distance may not shrink, and one nearer
    than `CLEARANCE` is pushed out by the difference (the standing distance, the crouch and the
    trunk's flexion resolve it, the hands staying on their points)."""
    x, q, root, grips, clearance = _iterate(body, solver, hands, R, base, t, data, solver.x_ref.copy())
    if obs is None:
        return x, q, root, grips, clearance
    caps = body_capsules(body)
    oMj = joint_placements(body.model, data, _oMroot(R, root), caps.joints)
    clearance = _clearance(obs, caps, oMj, distances(obs, caps, oMj, within=0.0)[0])
    if clearance.min() >= 0.0:               # (a capsule clear of the bounds is clear: inf)
        return x, q, root, grips, clearance
    back = solver.x_ref.copy()
    back[0] = solver.hi[0]
    for start in (x, back):                  # from the free posture; from the farthest stance
        x, q, root, grips, d = _iterate(body, solver, hands, R, base, t, data, start, (caps, obs))
        clearance = _clearance(obs, caps, joint_placements(body.model, data, _oMroot(R, root), caps.joints), d)
        if clearance.min() >= -PENETRATION_TOLERANCE and np.linalg.norm(grips - hands, axis=1).max() <= HOLD_TOLERANCE:
            break
    return x, q, root, grips, clearance


def _iterate(body: HumanModel, solver: _Solver, hands: np.ndarray, R: np.ndarray, base: np.ndarray,
             t: np.ndarray, data: pin.Data, x: np.ndarray, avoid: tuple[BodyCapsules, Obstacle] | None = None):
    """The weighted damped least-squares iterations from x (see `_solve`); `data` is left at the
    q returned, and the clearance returned (with `avoid`) is that of this q."""
    model, idx, legs = body.model, solver.idx, solver.legs
    q = pin.neutral(model)
    request = coal.DistanceRequest()
    request.enable_signed_distance = True
    J = np.empty((6, len(solver.x_ref)))
    J[:3, 0] = J[3:, 0] = t
    clearance = np.full(1, np.inf)
    for _ in range(MAX_ITERATIONS):
        q[idx], q[legs] = x[2:], LEG_COUPLING * x[1]
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        root = base + x[0] * t + R @ (solver.ankle0 - data.oMf[solver.ankle].translation)
        grips = np.array([data.oMf[f].translation for f in body.grip_frames]) @ R.T + root
        e = (hands - grips).reshape(6)
        d_ankle = pin.getFrameJacobian(model, data, solver.ankle, pin.LOCAL_WORLD_ALIGNED)[:3, legs[:3]]
        root_dc = -R @ (d_ankle @ CROUCH_COUPLING)            # (3,) root motion per unit crouch
        reached = np.abs(e).max() < REACH_TOLERANCE / np.sqrt(3)
        if avoid is None and reached:
            break
        J[:3, 1] = J[3:, 1] = root_dc
        for k, f in enumerate(body.grip_frames):
            J[3 * k:3 * k + 3, 2:] = R @ pin.getFrameJacobian(model, data, f, pin.LOCAL_WORLD_ALIGNED)[:3, idx]
        A = J
        if avoid is not None:
            rows, b, clearance = _clearance_rows(body, solver, *avoid, data, R, root, root_dc, t, request)
            if reached and clearance.min() >= 0.5 * CLEARANCE:
                break
            A, e = np.vstack([J, rows]), np.r_[e, b]
        AW = A * solver.inv_weight
        M = A @ AW.T
        M.flat[::len(e) + 1] += DAMPING + e @ e
        pinv = AW.T @ np.linalg.inv(M)                          # weighted, damped
        posture = POSTURE_GAIN * (solver.x_ref - x)
        x = np.clip(x + pinv @ e + posture - pinv @ (A @ posture), solver.lo, solver.hi)
    return x, q, root, grips, clearance


def _clearance_rows(body: HumanModel, solver: _Solver, caps: BodyCapsules, obs: Obstacle, data: pin.Data,
                    R: np.ndarray, root: np.ndarray, root_dc: np.ndarray, t: np.ndarray,
                    request: coal.DistanceRequest):
    """(rows (k, 2 + n), targets (k,) m, clearance (m,) m): d(distance)/dx of the k capsules nearer
    the obstacle than `ACTIVATION`, and how much each must grow (≥ 0)."""
    model, idx, legs = body.model, solver.idx, solver.legs
    d, p, normal = distances(obs, caps, joint_placements(model, data, _oMroot(R, root), caps.joints),
                             within=ACTIVATION, request=request)
    active = np.flatnonzero(d < ACTIVATION)
    rows = np.empty((len(active), 2 + len(idx)))
    for r, k in enumerate(active):
        j = int(caps.joints[k])
        Jj = pin.getJointJacobian(model, data, j, pin.LOCAL_WORLD_ALIGNED)
        arm = R.T @ (p[k] - root) - data.oMi[j].translation
        grow = -normal[k] @ R @ (Jj[:3] - pin.skew(arm) @ Jj[3:])     # (nv,) distance per joint
        rows[r, 0] = -normal[k] @ t
        rows[r, 1] = grow[legs] @ LEG_COUPLING - normal[k] @ root_dc
        rows[r, 2:] = grow[idx]
    return rows, np.maximum(CLEARANCE - d[active], 0.0), d


def _clearance(obs: Obstacle, caps: BodyCapsules, oMj: np.ndarray, d: np.ndarray) -> np.ndarray:
    """(m,) m, the signed distances `d` of the capsules (joints at oMj (m, 4, 4), world) to the
    obstacle, -inf where a capsule's centre is inside it."""
    d = d.copy()
    d[inside(obs, caps, oMj)] = -np.inf
    return d


def _oMroot(R: np.ndarray, root: np.ndarray) -> np.ndarray:
    """(4, 4) the pelvis frame in the world: rotation R (3, 3), origin root (3,) m."""
    oMroot = np.eye(4)
    oMroot[:3, :3], oMroot[:3, 3] = R, root
    return oMroot


def _person(body: HumanModel, data: pin.Data, q: np.ndarray, oMroot: np.ndarray, grips: np.ndarray, d: float,
            regions) -> Person:
    """The `Person` at q (`data` at q: its joint placements are read)."""
    joints, ends, mesh_joints, jMmesh = _body_frames(body)
    oMi = oMroot @ np.array([data.oMi[j].homogeneous for j in range(body.model.njoints)])
    M = oMi[joints]
    ab = (M[:, None, :3, :3] @ ends[..., None])[..., 0] + M[:, None, :3, 3]      # (m, 2, 3) world
    parts = tuple(BodyPart(c.name, c.region, frozen(a), frozen(b), c.radius)
                  for c, (a, b) in zip(body.capsules, ab) if c.region in regions)
    return Person(model=body.model, q=frozen(q), oMroot=frozen(oMroot), stature=body.stature,
                  hands=frozen(grips), standing_distance=d, parts=parts, visual_model=body.visual_model,
                  mesh_poses=frozen(oMi[mesh_joints] @ jMmesh))


@functools.lru_cache(maxsize=8)
def _body_frames(body: HumanModel):
    """What `_person` places, in joint frames: (capsule joints (m,), capsule ends a, b (m, 2, 3) m,
    mesh joints (g,), mesh placements (g, 4, 4))."""
    meshes = body.visual_model.geometryObjects
    return (np.array([c.joint for c in body.capsules]), np.array([[c.a, c.b] for c in body.capsules]),
            np.array([g.parentJoint for g in meshes]), np.array([g.placement.homogeneous for g in meshes]))
