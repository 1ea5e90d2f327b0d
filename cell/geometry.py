"""Geometry helpers shared by every stage: rigid transforms, perpendicular bases, horizontal
directions, and the named tolerances they use.

A pose `aMb` is a (4, 4) homogeneous transform of frame b in frame a (m, rad), or anything with a
`homogeneous` attribute (a `pinocchio.SE3`). Vectors are in the world frame unless said otherwise
(z up).
"""

from __future__ import annotations

import math

import numpy as np

from cell.errors import InputError

RIGID_TOL = 1e-6
"""Tolerance on RᵀR = I and the last row (0, 0, 0, 1) of a pose (its rotation must have det > 0)."""

MIN_HORIZONTAL = 1e-3
"""A direction whose horizontal part is shorter than this (unit-less) has no horizontal heading."""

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


def cross(a, b) -> np.ndarray:
    """a × b over the last axis (3,), broadcast: `np.cross`'s result, 3–4× faster (numpy 2's
    `np.cross` costs ~37 µs on two 3-vectors)."""
    a, b = np.broadcast_arrays(np.asarray(a, dtype=float), np.asarray(b, dtype=float))
    out = np.empty(a.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def segment_distance(p, a, b) -> np.ndarray:
    """m, distance from points p to segments a–b (each (..., 3), broadcast over the leading axes,
    a zero-length segment a point) → (...)."""
    p, a, b = (np.asarray(x, dtype=float) for x in (p, a, b))
    ab = b - a
    t = np.clip(((p - a) * ab).sum(-1) / np.maximum((ab * ab).sum(-1), 1e-18), 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * ab), axis=-1)


def perpendicular_basis(axes: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors (..., 3) each, u and v = axes × u, perpendicular to unit `axes` (..., 3) and
    to each other (a right-handed frame u, v, axis up to order). u is axes × x̂, or axes × ŷ where
    the axis is within ~25° of x̂."""
    axes = np.asarray(axes, dtype=float)
    helper = np.where(np.abs(axes[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
    u = cross(axes, helper)
    u /= np.linalg.norm(u, axis=-1, keepdims=True)
    return u, cross(axes, u)


def horizontal_unit(v, what: str, error: type[Exception] = InputError) -> np.ndarray:
    """(3,) unit vector along the horizontal part of `v` (z dropped); `error` naming `what` when `v`
    is not a finite 3-vector or has (almost) no horizontal part."""
    v = np.asarray(v, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise error(f"{what}: expected a finite (3,) vector, got {v!r}")
    norm = math.hypot(v[0], v[1])
    if norm < MIN_HORIZONTAL:
        raise error(f"{what}: {v.tolist()} has no horizontal part; give a direction in the floor plane")
    return np.array([v[0] / norm, v[1] / norm, 0.0])


def frozen(a) -> np.ndarray:
    """A read-only float copy of `a`, for the arrays of frozen results."""
    a = np.array(a, dtype=float)
    a.flags.writeable = False
    return a
