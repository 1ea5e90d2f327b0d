"""Closed-form inverse kinematics of the Franka Panda with q7 as the free parameter.

Geometry after Y. He and S. Liu (2021), "Analytical inverse kinematics for Franka Emika Panda — a
geometrical solver for 7-DOF manipulators with unconventional design" (ICCMA 2021): for a given q7 the
flange pose fixes the wrist points p7 and p6; the triangle (p2, joint-4 offset, p6) gives q4, the
tangent condition at joint 6 gives q6 (2 choices), the elbow plane gives q1, q2 (2 choices each) and
q3, and the remaining offset gives q5 — up to 4 solutions per q7. Written here vectorised over many q7
values at once (numpy), in the flange frame `panda_link8` of the Franka DH convention: d1, d3, d5,
d7 (flange) along z, a4 (= −a5) and a7 offsets. A constant `flangeMtcp`, read from the model at load
time, maps the TCP target to the flange; the result is checked against Pinocchio there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cell.errors import RobotError

#: Below this |sin| of the shoulder elevation q2 the shoulder is singular: q1 is kept from q_ref.
SINGULAR = 1e-3


@dataclass(frozen=True, eq=False)
class PandaKinematics:
    """Franka DH lengths (m): `d` = (d1, d3, d5, d7), `a` = (a4, a7); `flangeMtcp` (4, 4); `q7` the
    (k,) values of q7 tried, rad."""

    d: np.ndarray
    a: np.ndarray
    flangeMtcp: np.ndarray
    q7: np.ndarray
    #: Sampling q7 can miss solutions that exist only between samples.
    complete = False

    def inverse(self, baseMtcp: np.ndarray, lower: np.ndarray, upper: np.ndarray,
                q_ref: np.ndarray) -> np.ndarray:
        """(k, 7) solutions within [lower, upper] for a (4, 4) TCP pose, q7 values nearest q_ref's first."""
        T = baseMtcp @ _inv(self.flangeMtcp)
        t7 = self.q7[np.argsort(np.abs(self.q7 - q_ref[6]))]
        t7 = np.concatenate([[np.clip(q_ref[6], lower[6], upper[6])], t7])
        Q = self._solve(T, t7, q_ref)
        ok = np.all((Q >= lower) & (Q <= upper), axis=1)
        return Q[ok]

    def _solve(self, T: np.ndarray, t7: np.ndarray, q_ref: np.ndarray) -> np.ndarray:
        """(4 m, 7) candidate solutions (NaN rows where none) for q7 values t7 (m,)."""
        d1, d3, d5, d7 = self.d
        a4, a7 = self.a
        LL24, LL46 = a4 ** 2 + d3 ** 2, a4 ** 2 + d5 ** 2
        L24, L46 = np.sqrt(LL24), np.sqrt(LL46)
        th_H46, th_342, th_46H = np.arctan(d5 / a4), np.arctan(d3 / a4), np.arctan(a4 / d5)
        R, p = T[:3, :3], T[:3, 3]
        p2 = np.array([0.0, 0.0, d1])
        p7 = p - d7 * R[:, 2]
        # Link 6's x axis in the world: the flange x axis turned back by q7 about the flange z.
        x6 = np.cos(t7)[:, None] * R[:, 0] - np.sin(t7)[:, None] * R[:, 1]         # (m, 3)
        p6 = p7 - a7 * x6
        V26 = p6 - p2
        LL26 = np.einsum("ij,ij->i", V26, V26)
        L26 = np.sqrt(LL26)
        with np.errstate(invalid="ignore", divide="ignore"):
            th_246 = np.arccos((LL24 + LL46 - LL26) / (2 * L24 * L46))
            q4 = th_246 + th_H46 + th_342 - 2 * np.pi
            th_462 = np.arccos((LL26 + LL46 - LL24) / (2 * L26 * L46))
            th_26H = th_46H + th_462
            D26 = -L26 * np.cos(th_26H)
            Z6 = np.cross(R[:, 2], x6)
            Y6 = np.cross(Z6, x6)
            R6 = np.stack([x6, Y6 / np.linalg.norm(Y6, axis=1, keepdims=True),
                           Z6 / np.linalg.norm(Z6, axis=1, keepdims=True)], axis=2)   # (m, 3, 3)
            v = -np.einsum("mji,mj->mi", R6, V26)                                    # R6ᵀ (p2 − p6)
            phi6 = np.arctan2(v[:, 1], v[:, 0])
            theta6 = np.arcsin(D26 / np.hypot(v[:, 0], v[:, 1]))
            q6 = np.stack([np.pi - theta6 - phi6, theta6 - phi6], axis=1)           # (m, 2)
            q6 = np.where(q6 < -np.pi / 2, q6 + 2 * np.pi, np.where(q6 > 3 * np.pi / 2,
                                                                   q6 - 2 * np.pi, q6))
            th_P26 = 1.5 * np.pi - th_462 - th_246 - th_342
            LP6 = L26 * np.sin(th_P26) / np.sin(np.pi - th_P26 - th_26H)
            # Joint 5's axis and the elbow point P, per q6 choice.
            s6, c6 = np.sin(q6), np.cos(q6)
            z5 = s6[..., None] * R6[:, None, :, 0] + c6[..., None] * R6[:, None, :, 1]  # (m, 2, 3)
            V2P = p6[:, None] - LP6[:, None, None] * z5 - p2
            L2P = np.linalg.norm(V2P, axis=2)
            q1 = np.arctan2(V2P[..., 1], V2P[..., 0])
            q2 = np.arccos(V2P[..., 2] / L2P)
            singular = np.abs(np.sin(q2)) < SINGULAR
            q1 = np.where(singular, q_ref[0], q1)
            q2 = np.where(singular, 0.0, q2)
            # The second shoulder choice: q1 ± π (toward 0), −q2.
            q1 = np.stack([q1, np.where(q1 < 0, q1 + np.pi, q1 - np.pi)], axis=2)   # (m, 2, 2)
            q2 = np.stack([q2, -q2], axis=2)
            z3 = V2P / L2P[..., None]
            Y3 = -np.cross(V26[:, None], V2P)
            y3 = Y3 / np.linalg.norm(Y3, axis=2, keepdims=True)
            x3 = np.cross(y3, z3)                                                    # (m, 2, 3)
            c1, s1, c2, s2 = np.cos(q1), np.sin(q1), np.cos(q2), np.sin(q2)
            # x3 in frame 2: R2 = Rz(q1) · R12(q2), R12 = [[c2, −s2, 0], [0, 0, 1], [−s2, −c2, 0]],
            # so R2ᵀ x3 = (c2 u0 − s2 u2, ·, u1) with u = Rz(q1)ᵀ x3.
            u0 = c1 * x3[..., None, 0] + s1 * x3[..., None, 1]
            u1 = -s1 * x3[..., None, 0] + c1 * x3[..., None, 1]
            u2 = np.broadcast_to(x3[..., None, 2], u0.shape)
            q3 = np.arctan2(u1, c2 * u0 - s2 * u2)                                  # (m, 2, 2)
            # q5 from the joint-4 offset point H seen in link 5's frame.
            VH4 = p2 + d3 * z3 + a4 * x3 - p6[:, None] + d5 * z5                  # (m, 2, 3)
            w = np.einsum("mji,mkj->mki", R6, VH4)                                   # R6ᵀ VH4
            q5 = -np.arctan2(-w[..., 2], c6 * w[..., 0] - s6 * w[..., 1])           # (m, 2)
        m = len(t7)
        Q = np.empty((m, 2, 2, 7))
        Q[..., 0], Q[..., 1], Q[..., 2] = q1, q2, q3
        Q[..., 3] = q4[:, None, None]
        Q[..., 4] = q5[..., None]
        Q[..., 5] = q6[..., None]
        Q[..., 6] = t7[:, None, None]
        Q = Q.reshape(-1, 7)
        return Q[np.all(np.isfinite(Q), axis=1)]


def panda_kinematics(model: pin.Model, d, a, flange: str, tcp_frame: str,
                     n_q7: int = 24) -> PandaKinematics:
    """The Panda closed form for `model`, checked against Pinocchio at one configuration."""
    d, a = np.asarray(d, dtype=float), np.asarray(a, dtype=float)
    if d.shape != (4,) or a.shape != (2,) or model.nq < 7:
        raise RobotError(f"Panda kinematics need d = (d1, d3, d5, d7) and a = (a4, a7), got {d}, {a}")
    data = model.createData()

    def pose(q, frame):
        pin.framesForwardKinematics(model, data, np.concatenate([q, np.zeros(model.nq - 7)]))
        return data.oMf[model.getFrameId(frame)].homogeneous

    q = np.array([0.3, -0.5, 0.4, -2.0, 0.6, 1.9, 0.7])
    flangeMtcp = _inv(pose(q, flange)) @ pose(q, tcp_frame)
    lo, hi = model.lowerPositionLimit[6], model.upperPositionLimit[6]
    kin = PandaKinematics(d, a, flangeMtcp, np.linspace(lo, hi, n_q7 + 2)[1:-1])
    Q = kin.inverse(pose(q, tcp_frame), model.lowerPositionLimit[:7], model.upperPositionLimit[:7], q)
    if len(Q) == 0 or np.abs(Q - q).max(axis=1).min() > 1e-6:
        raise RobotError("the Panda closed-form parameters do not match the URDF (checked at one q); "
                         "fix panda_d / panda_a or drop them to use the numerical IK only")
    return kin


def _inv(M: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    out[:3, :3] = M[:3, :3].T
    out[:3, 3] = -M[:3, :3].T @ M[:3, 3]
    return out
