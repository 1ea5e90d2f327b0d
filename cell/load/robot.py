"""The robot's share of the object and what it costs the arm, the gripper and the person's hands.

For one robot contact (`point`, closing `axis`, world frame) and the arm at q, over the object at rest
(gravity alone) and the 32 post-grasp motions (`cell.grasp.metrics.post_grasp_motions`, with
`LoadSettings.accel`, `ang_accel`):

1. **Split.** The three contacts supply the wrench w = [m (a − g); I α] by the minimum-norm
   three-point-contact split of `inertial_load` (`cell.grasp.metrics.contact_forces`): f_L, f_R on the
   person's hands, f on the robot contact (N, world; the force each applies to the object). Point
   contacts pass no moment, so the gripper is asked for a force only.
2. **Torques.** The object pushes on the gripper with −f at `point`, and the arm moves with it: at
   the start of each motion, from rest (q̇ = 0, so no Coriolis or centrifugal terms),
   τ = M(q) q̈ + g(q) + Jᵀ [f; (point − tcp) × f], where q̈ = J⁺ [a + α × (tcp − com); α] is the
   least-norm joint acceleration that moves the TCP with the object (a, α: the object's linear
   acceleration at its CoM and its angular one; J⁺ the pseudo-inverse of the TCP's
   `LOCAL_WORLD_ALIGNED` frame Jacobian over the arm joints: J⁻¹ on a 6-joint arm, the least joint
   acceleration on the Panda; at a singularity the least-squares one). M from Pinocchio's `crba`,
   g from `computeGeneralizedGravity` with the world's gravity seen in the base frame; the gripper's
   and the arm's own masses are the URDF's inertias. The arm's own inertia raises the built-in plans'
   torque ratios by 0.05–0.08 (stool/Panda 0.49 → 0.57, chair/UR5 0.27 → 0.33). Ratio `torque` =
   max over motions and arm joints of |τ_j| / effort_j (URDF effort limits).
3. **Payload.** The mass the robot holds at rest, |f_rest| / |g|, plus the gripper's mass, against
   the rated payload (`Robot.payload`, gripper included as datasheets count it).
4. **Grip (pad-friction model).** Each pad squeezes with `grip_force` F (the datasheet's grasp
   force). With the two fingers driven together (one drive, as on the Franka Hand and the 2F-85),
   the pads' normal forces N₁, N₂ keep N₁ + N₂ = 2F while the part of f along the closing axis a
   shifts them apart: N₁ − N₂ = f·a. Coulomb friction on the two pads passes any force across the
   axis up to μ (N₁ + N₂) = μ · 2 · F; the demand is the largest tangential part |f − (f·a) a| over
   the motions. Along the axis the far pad keeps its contact while |f·a| ≤ 2F (beyond, the object
   pushes the jaws open); point contacts put no moment about the closing axis on the pads. Ratio
   `grip` = max(tangential demand / (2 μ F), axial demand / (2 F)).
5. **Hands.** The largest force on each human hand over the motions against
   `LoadSettings.hand_force_limit` (N, per hand). Ratio `hand`.

1.0 is at the limit; `Load.overloaded` when any ratio exceeds 1. Frames: world z up, m, kg, s, N, rad.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cell.errors import LoadError
from cell.geometry import as_rigid
from cell.grasp.metrics import GRAVITY, contact_forces, motion_wrenches, post_grasp_motions
from cell.settings import LoadSettings

#: The ratios a `Load` reports, in the order `Load.worst` breaks ties.
RATIOS = ("torque", "payload", "grip", "hand")
DEFAULT_SETTINGS = LoadSettings()


@dataclass(frozen=True)
class Load:
    """Both partners' loads at one contact and one arm configuration (N, kg, N·m; ratios 1.0 = limit).

    hand_forces : (2,) N, largest force on the left and right human hand over the motions
    robot_force : N, largest force on the robot contact over the motions
    carried_mass : kg, what the robot holds at rest (|f_rest| / |g|) plus its gripper
    torques : (n_arm,) N·m, largest |τ_j| of each arm joint over the motions
    grip_demand : N, largest force the pads must pass by friction (across the closing axis)
    axial_demand : N, largest force along the closing axis (against one pad)
    torque, payload, grip, hand : the four ratios (see the module docstring)
    limiting_joint : name of the arm joint with the largest |τ_j| / effort_j
    limiting_motion : the motion at which it peaks: 0 = at rest, k ≥ 1 = post-grasp motion k − 1
    robot : the robot's name; payload_limit : kg; effort_limit : N·m of the limiting joint;
    grip_capacity : N, μ · 2 · F_grip; axial_capacity : N, 2 · F_grip; hand_force_limit : N
    """

    hand_forces: np.ndarray
    robot_force: float
    carried_mass: float
    torques: np.ndarray
    grip_demand: float
    axial_demand: float
    torque: float
    payload: float
    grip: float
    hand: float
    limiting_joint: str
    limiting_motion: int
    robot: str
    payload_limit: float
    effort_limit: float
    grip_capacity: float
    axial_capacity: float
    hand_force_limit: float

    @property
    def ratios(self) -> dict[str, float]:
        """name → ratio, in `RATIOS` order."""
        return {name: getattr(self, name) for name in RATIOS}

    @property
    def worst(self) -> str:
        """The name of the largest ratio ("torque", "payload", "grip" or "hand")."""
        ratios = self.ratios
        return max(ratios, key=ratios.get)

    @property
    def overloaded(self) -> bool:
        """True when any ratio exceeds 1 (a limit is passed)."""
        return max(self.ratios.values()) > 1.0

    def describe(self, name: str | None = None) -> str:
        """One line on ratio `name` (default: the worst), e.g. "panda_joint6 at 1.82× its effort limit"."""
        name = name or self.worst
        if name == "torque":
            tau = self.torque * self.effort_limit
            return (f"{self.limiting_joint} at {self.torque:.2f}× its effort limit ({tau:.1f} of "
                    f"{self.effort_limit:g} N·m)")
        if name == "payload":
            return (f"the {self.robot} would carry {self.carried_mass:.1f} kg (gripper included), "
                    f"{self.payload:.2f}× its {self.payload_limit:g} kg payload")
        if name == "grip" and self.axial_demand / self.axial_capacity > self.grip_demand / self.grip_capacity:
            return (f"the object pushes {self.axial_demand:.0f} N along the closing axis, {self.grip:.2f}× the "
                    f"2 · F_grip = {self.axial_capacity:.0f} N that keeps the far pad on it")
        if name == "grip":
            return (f"the pads must pass {self.grip_demand:.0f} N by friction, {self.grip:.2f}× what "
                    f"μ · 2 · F_grip = {self.grip_capacity:.0f} N holds")
        if name == "hand":
            return (f"a human hand carries {self.hand_forces.max():.0f} N, {self.hand:.2f}× the "
                    f"{self.hand_force_limit:g} N limit ([load].hand_force_limit)")
        raise LoadError(f"Load.describe: unknown ratio {name!r}; expected one of {', '.join(RATIOS)}")


def robot_load(robot, q, obj, hands, point, axis, *, base_pose,
               settings: LoadSettings = DEFAULT_SETTINGS) -> Load:
    """The `Load` of `robot` at q (nq,) holding `obj` at `point` (3,) m, world, closing along `axis`
    (3,) unit, world, beside the person's `hands` (2, 3) m, world; `base_pose` (4, 4) oMbase."""
    q = np.asarray(q, dtype=float)
    if q.ndim != 1:
        raise LoadError(f"robot_load: q has shape {q.shape}; expected ({robot.model.nq},) (use "
                        f"robot_loads for several configurations)")
    return robot_loads(robot, q[None], obj, hands, point, axis, base_pose=base_pose, settings=settings)[0]


def robot_loads(robot, Q, obj, hands, point, axis, *, base_pose,
                settings: LoadSettings = DEFAULT_SETTINGS) -> tuple[Load, ...]:
    """One `Load` per configuration Q (m, nq) of the same contact (e.g. every IK branch of a grasp);
    arguments as `robot_load`. The split is computed once; the arm's torques for all m at once."""
    return contact_share(robot, obj, hands, point, axis, base_pose=base_pose, settings=settings).loads(Q)


@dataclass(frozen=True, eq=False)
class Share:
    """What one contact asks of the robot whatever the arm's configuration (the split, steps 1, 3–5 of
    the module docstring): `loads(Q)` adds the torques of each configuration (step 2). Built by
    `contact_share`; N, kg, base-frame forces for the torques."""

    robot: object
    hand_forces: np.ndarray
    robot_force: float
    carried_mass: float
    grip_demand: float
    grip_capacity: float
    axial_demand: float
    axial_capacity: float
    hand_force_limit: float
    point_base: np.ndarray        # (3,) m, the contact in the base frame
    forces_base: np.ndarray       # (K, 3) N, the robot's force on the object per motion, base frame
    gravity_base: np.ndarray      # (3,) m/s², gravity in the base frame
    com_base: np.ndarray          # (3,) m, the object's CoM in the base frame
    accels_base: np.ndarray       # (K, 6) the object's [a at the CoM, m/s²; α, rad/s²] per motion, base frame

    def loads(self, Q) -> tuple[Load, ...]:
        """One `Load` per configuration Q (m, nq) (or (nq,) for one)."""
        robot = self.robot
        Q = np.atleast_2d(np.asarray(Q, dtype=float))
        if Q.shape[1] != robot.model.nq or not np.all(np.isfinite(Q)) or len(Q) == 0:
            raise LoadError(f"robot_loads: Q has shape {Q.shape}; expected (m, {robot.model.nq}) finite "
                            f"joint values of the {robot.name}, m >= 1")
        tau = _joint_torques(robot, Q, self)                                  # (m, K, n_arm)
        effort = robot.model.effortLimit[robot.arm_q]
        ratio = np.abs(tau) / effort                                          # (m, K, n_arm)
        best = ratio.reshape(len(Q), -1).argmax(axis=1)
        motions, joints = np.unravel_index(best, ratio.shape[1:])
        peak = np.abs(tau).max(axis=1)                                        # (m, n_arm)
        names = _joint_names(robot)
        return tuple(Load(
            hand_forces=self.hand_forces, robot_force=self.robot_force, carried_mass=self.carried_mass,
            torques=peak[i], grip_demand=self.grip_demand, axial_demand=self.axial_demand,
            torque=float(ratio[i, motions[i], joints[i]]), payload=self.carried_mass / robot.payload,
            grip=max(self.grip_demand / self.grip_capacity, self.axial_demand / self.axial_capacity),
            hand=float(self.hand_forces.max() / self.hand_force_limit), limiting_joint=names[joints[i]],
            limiting_motion=int(motions[i]), robot=robot.name, payload_limit=robot.payload,
            effort_limit=float(effort[joints[i]]), grip_capacity=self.grip_capacity,
            axial_capacity=self.axial_capacity,
            hand_force_limit=self.hand_force_limit) for i in range(len(Q)))

    def torque_ratio(self, q) -> float:
        """The largest |τ_j| / effort_j of one configuration q (nq,) over the motions."""
        tau = _joint_torques(self.robot, np.asarray(q, dtype=float)[None], self)[0]
        return float((np.abs(tau) / self.robot.model.effortLimit[self.robot.arm_q]).max())


def contact_share(robot, obj, hands, point, axis, *, base_pose,
                  settings: LoadSettings = DEFAULT_SETTINGS) -> Share:
    """The `Share` of one contact: arguments as `robot_load` (no q)."""
    _, h, p, a, oMbase = _check(robot, np.zeros((1, robot.model.nq)), hands, point, axis, base_pose)
    wrenches = np.vstack([motion_wrenches(obj.mass, obj.inertia, accel=0.0, ang_accel=0.0)[:1],
                          motion_wrenches(obj.mass, obj.inertia, accel=settings.accel,
                                          ang_accel=settings.ang_accel)])        # (K, 6), rest first
    accels = np.vstack([np.zeros((1, 6)), np.hstack(post_grasp_motions(settings.accel, settings.ang_accel))])
    f = contact_forces(h, p[None], obj.com, wrenches)[0]                      # (3, K, 3), N, world
    if np.isnan(f).any():
        raise LoadError(f"robot_load: the hands {h.tolist()} and the contact {p.tolist()} are collinear; "
                        f"the three contacts cannot share the object's weight")
    robot_force = np.linalg.norm(f[2], axis=1)                                # (K,)
    gripper, g = robot.gripper, float(np.linalg.norm(GRAVITY))
    tangential = f[2] - np.outer(f[2] @ a, a)
    R = oMbase[:3, :3]
    return Share(robot=robot, hand_forces=np.linalg.norm(f[:2], axis=2).max(axis=1),
                 robot_force=float(robot_force.max()), carried_mass=float(robot_force[0] / g + gripper.mass),
                 grip_demand=float(np.linalg.norm(tangential, axis=1).max()),
                 grip_capacity=gripper.mu * 2.0 * gripper.grip_force,
                 axial_demand=float(np.abs(f[2] @ a).max()), axial_capacity=2.0 * gripper.grip_force,
                 hand_force_limit=settings.hand_force_limit,
                 point_base=R.T @ (p - oMbase[:3, 3]), forces_base=f[2] @ R, gravity_base=R.T @ GRAVITY,
                 com_base=R.T @ (np.asarray(obj.com, dtype=float) - oMbase[:3, 3]),
                 accels_base=np.hstack([accels[:, :3] @ R, accels[:, 3:] @ R]))


def _joint_torques(robot, Q, share: Share) -> np.ndarray:
    """(m, K, n_arm) τ = M q̈ + g(q) + J_vᵀ f + J_ωᵀ ((point − tcp) × f) for configurations Q (m, nq) and
    the share's K motions (forces f the robot applies to the object at `point`, the object's
    accelerations), all in the base frame (N, m, s); q̈ = J⁺ [a + α × (tcp − com); α] with
    J⁺ = Jᵀ (J Jᵀ)⁻¹ (full row rank; else the SVD pseudo-inverse). Pinocchio per q, numpy over all
    (the cross products as products with [v]×: (l × f)·J_ω = f·([l]×ᵀ J_ω), α × r = α·[r]× for rows)."""
    model, data = _gravity_model(robot, tuple(np.round(share.gravity_base, 12)))
    fid, arm = robot.tcp_frame_id, robot.arm_q
    block, n, m = _arm_block(robot), len(arm), len(Q)
    g, J, M, tcp = (np.empty((m, *shape)) for shape in ((n,), (6, n), (n, n), (3,)))
    for k, q in enumerate(Q):
        g[k] = pin.computeGeneralizedGravity(model, data, q)[arm]
        pin.computeJointJacobians(model, data, q)
        tcp[k] = pin.updateFramePlacement(model, data, fid).translation
        J[k] = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:, arm]
        M[k] = pin.crba(model, data, q)[block]                              # symmetric (the test's rnea)
    lever = _skew(share.point_base - tcp)                                    # (m, 3, 3) [point − tcp]×
    tau = g[:, None] + share.forces_base @ (J[:, :3] + np.swapaxes(lever, 1, 2) @ J[:, 3:])
    x = np.empty((m, len(share.accels_base), 6))                             # the TCP's [a; α] per motion
    x[..., :3] = share.accels_base[:, :3] + share.accels_base[:, 3:] @ _skew(tcp - share.com_base)
    x[..., 3:] = share.accels_base[:, 3:]
    Jt = np.swapaxes(J, 1, 2)
    try:
        qdd = Jt @ np.linalg.solve(J @ Jt, np.swapaxes(x, 1, 2))            # (m, n, K)
    except np.linalg.LinAlgError:                                            # a singular J
        qdd = np.linalg.pinv(J) @ np.swapaxes(x, 1, 2)
    return tau + np.swapaxes(M @ qdd, 1, 2)


def _skew(v) -> np.ndarray:
    """(m, 3, 3) [v]× of rows v (m, 3): [v]× w = v × w."""
    S = np.zeros((len(v), 3, 3))
    S[:, 0, 1], S[:, 0, 2], S[:, 1, 2] = -v[:, 2], v[:, 1], -v[:, 0]
    S[:, 1, 0], S[:, 2, 0], S[:, 2, 1] = v[:, 2], -v[:, 1], v[:, 0]
    return S


@functools.lru_cache(maxsize=16)
def _arm_block(robot):
    """The index of the arm joints' block of an nv × nv matrix."""
    return np.ix_(robot.arm_q, robot.arm_q)


@functools.lru_cache(maxsize=16)
def _gravity_model(robot, gravity: tuple) -> tuple[pin.Model, pin.Data]:
    """A copy of `robot.model` whose gravity is `gravity` (3,) m/s², base frame (the robot's own model
    is shared and left as it is), and its data (scratch space, reused: not thread-safe)."""
    model = pin.Model(robot.model)
    model.gravity = pin.Motion(np.array(gravity, dtype=float), np.zeros(3))
    return model, model.createData()


@functools.lru_cache(maxsize=16)
def _joint_names(robot) -> list[str]:
    """The arm joints' names (1-dof joints: joint id = q index + 1)."""
    return [robot.model.names[int(j) + 1] for j in robot.arm_q]


def _check(robot, Q, hands, point, axis, base_pose):
    Q = np.asarray(Q, dtype=float)
    if Q.ndim != 2 or Q.shape[1] != robot.model.nq or not np.all(np.isfinite(Q)) or len(Q) == 0:
        raise LoadError(f"robot_loads: Q has shape {Q.shape}; expected (m, {robot.model.nq}) finite "
                        f"joint values of the {robot.name}, m >= 1")
    h, p, a = (np.asarray(v, dtype=float) for v in (hands, point, axis))
    if h.shape != (2, 3) or p.shape != (3,) or a.shape != (3,) or not (
            np.all(np.isfinite(h)) and np.all(np.isfinite(p)) and np.all(np.isfinite(a))):
        raise LoadError(f"robot_load: hands {h.shape}, point {p.shape}, axis {a.shape}; expected (2, 3), "
                        f"(3,), (3,) finite values, m, world frame")
    norm = np.linalg.norm(a)
    if not abs(norm - 1.0) < 1e-6:
        raise LoadError(f"robot_load: axis {a.tolist()} has length {norm:.6g}; expected a unit closing axis")
    return Q, h, p, a / norm, as_rigid(base_pose, "base_pose", LoadError)
