"""Grasp frames: each robot contact → candidate TCP poses `oMtcp` and their pre-grasp poses (world, m).

A contact is its point (midway between the jaws), its closing axis and the direction the gripper
approaches along (from outside into the feature), as `cell.contact.Candidates` gives them. Pose k of
a contact puts the robot's TCP closing axis along ±axis and its approach axis along the approach
turned by `tilts[k]` about the closing axis, TCP origin on the point. Poses are ordered by |tilt|,
straight-on first: 0, +δ, −δ, +2δ, … with δ = max_tilt / ⌈(n_tilts − 1) / 2⌉; with `flip`, each
is followed by its twin rotated π about the approach (jaws swapped: the same grasp for symmetric
jaws, another wrist configuration). The pre-grasp pose is the same rotation backed off by
`pregrasp` m against the approach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from cell.errors import InputError
from cell.geometry import cross
from cell.settings import ReachSettings

#: The defaults of [reach] (n_rotations, max_tilt, pregrasp): written once, in cell.settings.
_REACH = ReachSettings()

#: Smallest norm (unit-less) of an approach once made perpendicular to the closing axis.
MIN_PERPENDICULAR = 1e-6


@dataclass(frozen=True, eq=False)
class GraspFrames:
    """Candidate TCP poses of n contacts, r per contact, world frame (m).

    oMtcp, oMpregrasp : (n, r, 4, 4) float, grasp and pre-grasp TCP poses
    tilts : (r,) float, rad, rotation of the approach about the closing axis
    flipped : (r,) bool, jaws swapped (rotated π about the approach)
    """

    oMtcp: np.ndarray
    oMpregrasp: np.ndarray
    tilts: np.ndarray
    flipped: np.ndarray


def grasp_frames(points, axes, approaches, *, closing_axis=(0.0, 1.0, 0.0),
                 approach_axis=(0.0, 0.0, 1.0), n_rotations: int = _REACH.n_rotations,
                 max_tilt: float = _REACH.max_tilt, flip: bool = True,
                 pregrasp: float = _REACH.pregrasp) -> GraspFrames:
    """TCP poses for contacts (see the module docstring for the order of the r = n_rotations poses).

    points : (n, 3) float, m, world — TCP position (midway between the jaws)
    axes : (n, 3) float, world — closing axis (normalised here)
    approaches : (n, 3) float, world — approach direction, from outside into the object
        (its component along the axis is removed)
    closing_axis, approach_axis : (3,) float, TCP frame — the robot's (`Robot.closing_axis`, ...)
    n_rotations : poses per contact (even when `flip`); max_tilt : rad; pregrasp : m
    """
    points, axes, approaches = (_rows(name, a) for name, a in
                                (("points", points), ("axes", axes), ("approaches", approaches)))
    if not points.shape == axes.shape == approaches.shape:
        raise InputError(f"points, axes, approaches must have the same shape (n, 3), got "
                         f"{points.shape}, {axes.shape}, {approaches.shape}")
    if n_rotations < 1 or (flip and n_rotations % 2):
        raise InputError(f"n_rotations must be >= 1 (and even when flip=True), got {n_rotations}")
    if not 0.0 <= max_tilt <= np.pi or not pregrasp >= 0.0:
        raise InputError(f"max_tilt must be in [0, pi] rad and pregrasp >= 0 m, got {max_tilt}, {pregrasp}")
    tcp = _tcp_basis(closing_axis, approach_axis)
    c = _unit("axes", axes)
    a = approaches - np.einsum("ij,ij->i", approaches, c)[:, None] * c
    a = _unit("approaches (perpendicular to the closing axis)", a)
    tilts, flipped = _schedule(n_rotations, max_tilt, flip)
    # Rotating the approach by θ about c (Rodrigues, a ⟂ c): a cos θ + (c × a) sin θ.
    b = cross(c, a)
    cos, sin = np.cos(tilts)[None, :, None], np.sin(tilts)[None, :, None]
    a_k = cos * a[:, None] + sin * b[:, None]                           # (n, r, 3)
    c_k = np.where(flipped[None, :, None], -c[:, None], c[:, None])     # (n, r, 3)
    world = np.stack([c_k, a_k, cross(c_k, a_k)], axis=-1)           # (n, r, 3, 3), columns
    n, r = len(points), len(tilts)
    oMtcp = np.zeros((n, r, 4, 4))
    oMtcp[..., :3, :3] = world @ tcp.T
    oMtcp[..., :3, 3] = points[:, None]
    oMtcp[..., 3, 3] = 1.0
    oMpregrasp = oMtcp.copy()
    oMpregrasp[..., :3, 3] -= pregrasp * a_k
    return GraspFrames(oMtcp, oMpregrasp, tilts, flipped)


def _schedule(n_rotations: int, max_tilt: float, flip: bool):
    n_tilts = n_rotations // 2 if flip else n_rotations
    k = np.arange(n_tilts)
    magnitude = (k + 1) // 2
    step = max_tilt / max(1, int(np.ceil((n_tilts - 1) / 2)))
    tilts = np.where(k % 2 == 1, 1.0, -1.0) * magnitude * step + 0.0  # + 0.0: no −0.0
    if flip:
        return np.repeat(tilts, 2), np.tile([False, True], n_tilts)
    return tilts, np.zeros(n_tilts, dtype=bool)


def _tcp_basis(closing_axis, approach_axis) -> np.ndarray:
    """(3, 3) columns: closing, approach, closing × approach, in the TCP frame."""
    ct, at = (np.asarray(v, dtype=float) for v in (closing_axis, approach_axis))
    if ct.shape != (3,) or at.shape != (3,) or abs(ct @ at) > 1e-9 or \
            not np.allclose([ct @ ct, at @ at], 1.0):
        raise InputError(f"closing_axis {ct} and approach_axis {at} must be orthogonal unit 3-vectors")
    return np.stack([ct, at, cross(ct, at)], axis=1)


def _rows(name: str, a) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    if a.ndim != 2 or a.shape[1] != 3 or not np.all(np.isfinite(a)):
        raise InputError(f"{name} must be a finite (n, 3) array, got shape {a.shape}")
    return a


def _unit(name: str, v: np.ndarray) -> np.ndarray:
    norm = np.linalg.norm(v, axis=1)
    bad = np.flatnonzero(norm < MIN_PERPENDICULAR)
    if bad.size:
        raise InputError(f"{name}: rows {bad[:10].tolist()} have (near) zero length")
    return v / norm[:, None]
