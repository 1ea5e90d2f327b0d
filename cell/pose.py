"""Rigid transforms: checking a pose given by a user, and building one from position and roll-pitch-yaw.

A pose `aMb` is a (4, 4) homogeneous transform of frame b in frame a (m, rad), or anything with a
`homogeneous` attribute (a `pinocchio.SE3`).
"""

from __future__ import annotations

import math

import numpy as np

from cell.errors import InputError

RIGID_TOL = 1e-6
"""Tolerance on RᵀR = I and the last row (0, 0, 0, 1) of a pose (its rotation must have det > 0)."""

_EYE3, _LAST_ROW = np.eye(3), np.array([0.0, 0.0, 0.0, 1.0])


def rigid_error(M: np.ndarray) -> float:
    """How far a (4, 4) array is from a rigid transform: max |RᵀR − I|, |last row − (0 0 0 1)|;
    inf if it holds NaN/inf or a reflection."""
    R = M[:3, :3]
    error = max(abs(R.T @ R - _EYE3).max(), abs(M[3] - _LAST_ROW).max())
    triple = R[0, 0] * (R[1, 1] * R[2, 2] - R[1, 2] * R[2, 1]) \
        - R[0, 1] * (R[1, 0] * R[2, 2] - R[1, 2] * R[2, 0]) \
        + R[0, 2] * (R[1, 0] * R[2, 1] - R[1, 1] * R[2, 0])
    finite = error == error and math.isfinite(M[:3, 3].sum())
    return float(error) if triple > 0 and finite else math.inf


def as_rigid(M, what: str, error: type[Exception] = InputError) -> np.ndarray:
    """`M` as a (4, 4) float rigid transform; raises `error` naming `what` and the fault if it is not."""
    M = np.asarray(getattr(M, "homogeneous", M), dtype=float)
    if M.shape != (4, 4):
        raise error(f"{what}: shape {M.shape}; expected a finite (4, 4) rigid transform")
    if not np.isfinite(M).all():
        raise error(f"{what}: holds NaN or inf; expected a finite (4, 4) rigid transform")
    if rigid_error(M) > RIGID_TOL:
        raise error(f"{what}: not a rigid transform (rotation orthonormal with det +1, last row "
                    f"0 0 0 1; scale a mesh with `scale`), got:\n{M}")
    return M


def rigid_inverse(M: np.ndarray) -> np.ndarray:
    """Inverse of rigid transforms (..., 4, 4): bMa from aMb, without a general matrix inverse."""
    R = np.swapaxes(M[..., :3, :3], -1, -2)
    out = np.zeros_like(M)
    out[..., :3, :3] = R
    out[..., :3, 3] = -(R @ M[..., :3, 3, None])[..., 0]
    out[..., 3, 3] = 1.0
    return out


def pose_from_xyz_rpy(position, rpy=(0.0, 0.0, 0.0)) -> np.ndarray:
    """(4, 4) rigid transform from a position (m) and roll-pitch-yaw (rad), R = Rz(y) Ry(p) Rx(r)."""
    r, p, y = (float(a) for a in rpy)
    cr, sr, cp, sp, cy, sy = math.cos(r), math.sin(r), math.cos(p), math.sin(p), math.cos(y), math.sin(y)
    M = np.eye(4)
    M[:3, :3] = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    M[:3, 3] = position
    return M
