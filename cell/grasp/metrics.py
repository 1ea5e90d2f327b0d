"""Grasp metrics of the triangle (left hand, right hand, robot contact), vectorised over candidates.

All take `hands` (2, 3) and robot contact `points` (n, 3) in m, world frame (z up), and return (n,)
arrays in natural units and sign: `area` m² (larger is better), `com_distance` m (smaller is better),
`inertial_load` N (smaller is better), `ferrari_canny` unit-less ε (larger is better, 0 = no closure).
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from cell.errors import InputError
from cell.geometry import cross
from cell.settings import LoadSettings

#: The default post-grasp motions ([load].accel, ang_accel): written once, in cell.settings.
_LOAD = LoadSettings()

#: Gravity, m/s², world frame (z up).
GRAVITY = np.array([0.0, 0.0, -9.81])
#: A triangle whose doubled area is below this fraction of its longest edge squared is collinear.
COLLINEAR_TOL = 1e-9
#: Candidates per block in `inertial_load`: bounds the temporaries to about 1 MB.
BLOCK = 2048
#: Rows per matrix product in `inertial_load`: (rows × 6) @ (6 × 32) stays below OpenBLAS's
#: multithreading threshold (m·n·k ≤ 262 144); threaded, it made the metric 2–3× slower on a loaded
#: 2-core machine through oversubscription.
GEMM_ROWS = 1152


def area(hands, points) -> np.ndarray:
    """Area of the triangle (left hand, right hand, point), m², (n,)."""
    h, p = _hands(hands), _points(points)
    return 0.5 * np.linalg.norm(cross(h[1] - h[0], p - h[0]), axis=1)


def com_distance(hands, points, com) -> np.ndarray:
    """Distance from the triangle's centroid to the centre of mass `com` (3,), m, (n,)."""
    h, p = _hands(hands), _points(points)
    centroid = (h[0] + h[1] + p) / 3.0
    return np.linalg.norm(centroid - np.asarray(com, dtype=float), axis=1)


def post_grasp_motions(accel=_LOAD.accel, ang_accel=_LOAD.ang_accel) -> tuple[np.ndarray, np.ndarray]:
    """The 32 motions after the grasp: linear (32, 3) m/s² and angular (32, 3) rad/s² accelerations.

    26 translations of magnitude `accel` along the cube's face, edge and corner directions, then
    6 rotations of magnitude `ang_accel` about ±x, ±y, ±z (world axes), each with the other part zero.
    """
    cube = np.array([d for d in itertools.product((-1.0, 0.0, 1.0), repeat=3) if any(d)])
    cube /= np.linalg.norm(cube, axis=1, keepdims=True)
    axes = np.vstack([np.eye(3), -np.eye(3)])
    linear = np.vstack([accel * cube, np.zeros((6, 3))])
    angular = np.vstack([np.zeros((26, 3)), ang_accel * axes])
    return linear, angular


def motion_wrenches(mass, inertia, *, accel=_LOAD.accel, ang_accel=_LOAD.ang_accel, gravity=GRAVITY) -> np.ndarray:
    """(32, 6) wrenches w = [F; τ] = [m (a − g); I α] the three contacts must supply to the object, one
    per post-grasp motion (`post_grasp_motions`): N and N·m about the CoM, world axes. The object is at
    rest, so no ω × Iω term. mass : kg; inertia : (3, 3) kg·m² about the CoM, world axes."""
    linear, angular = post_grasp_motions(accel, ang_accel)
    force = mass * (linear - np.asarray(gravity, dtype=float))          # (K, 3), N
    torque = angular @ np.asarray(inertia, dtype=float).T               # (K, 3), N·m about the CoM
    return np.hstack([force, torque])


def split_matrices(hands, points, com) -> tuple[np.ndarray, np.ndarray]:
    """The minimum-norm three-contact split: H (n, 3, 3, 6) with f_c = H[:, c] @ w the force (N,
    world) contact c (0 left hand, 1 right hand, 2 robot) applies to the object for a wrench
    w (6,) = [F; τ] about `com` (3,) m; and `collinear` (n,) bool (H is meaningless there).

    f = G⁺ w solves G f = w, G the 6×9 grasp matrix of three point contacts (forces only: no contact
    passes a moment). About the contacts' centroid c̄ (same f; G Gᵀ becomes block-diagonal) this is
    f_i = F/3 + (M⁻¹ τ̄) × r_i with r_i = p_i − c̄, M = Σ (|r_i|² I − r_i r_iᵀ), τ̄ = τ + (com − c̄) × F.
    """
    return _split(_hands(hands), _points(points), np.asarray(com, dtype=float))


def contact_forces(hands, points, com, wrenches) -> np.ndarray:
    """(n, 3, K, 3) force each contact (left hand, right hand, robot) applies to the object for each of
    the K wrenches (K, 6) (`motion_wrenches`), N, world frame; NaN for collinear contacts."""
    H, collinear = split_matrices(hands, points, com)
    f = np.einsum("ncij,kj->ncki", H, np.asarray(wrenches, dtype=float))
    f[collinear] = np.nan
    return f


def inertial_load(hands, points, mass, com, inertia, *, accel=_LOAD.accel, ang_accel=_LOAD.ang_accel,
                  gravity=GRAVITY) -> np.ndarray:
    """Largest force on a human hand over the post-grasp motions, N, (n,); +inf for collinear contacts.

    For each motion the three contacts supply the wrench `motion_wrenches`, shared by the
    minimum-norm split (`split_matrices`): f_i = H_i w, H_i (3, 6) per candidate, and all motions are
    one matrix product. mass : kg; com : (3,) m, world; inertia : (3, 3) kg·m² about the CoM, world axes.
    """
    h, p = _hands(hands), _points(points)
    wrench = motion_wrenches(mass, inertia, accel=accel, ang_accel=ang_accel, gravity=gravity)
    com = np.asarray(com, dtype=float)
    out = np.empty(len(p))
    for start in range(0, len(p), BLOCK):
        out[start:start + BLOCK] = _hand_load(h, p[start:start + BLOCK], wrench, com)
    return out


def _split(h, p, com, n_contacts=3):
    """H (n, n_contacts, 3, 6) of the first `n_contacts` contacts and `collinear` (see `split_matrices`)."""
    n = len(p)
    contacts = np.stack([np.broadcast_to(h[0], p.shape), np.broadcast_to(h[1], p.shape), p], axis=1)
    centroid = contacts.mean(axis=1)                                    # (n, 3)
    r = contacts - centroid[:, None]                                    # (n, 3, 3)
    M = (np.einsum("nij,nij->n", r, r)[:, None, None] * np.eye(3)
         - np.einsum("nci,ncj->nij", r, r))
    adj = np.stack([cross(M[:, 1], M[:, 2]), cross(M[:, 2], M[:, 0]), cross(M[:, 0], M[:, 1])],
                   axis=2)                                              # adjugate of symmetric M
    det = np.einsum("ni,ni->n", M[:, 0], adj[:, :, 0])
    edges = np.stack([contacts[:, 1] - contacts[:, 0], p - contacts[:, 0], p - contacts[:, 1]], axis=1)
    longest = np.einsum("nei,nei->ne", edges, edges).max(axis=1)
    doubled_area = np.linalg.norm(cross(edges[:, 0], edges[:, 1]), axis=1)
    collinear = doubled_area <= COLLINEAR_TOL * longest
    Minv = adj / np.where(collinear, 1.0, det)[:, None, None]
    skew_d = _skew(com - centroid)
    H = np.empty((n, n_contacts, 3, 6))
    for i in range(n_contacts):
        B = _skew(r[:, i]) @ Minv
        H[:, i, :, :3] = np.eye(3) / 3.0 - B @ skew_d
        H[:, i, :, 3:] = -B
    return H, collinear


def _hand_load(h, p, wrench, com):
    n = len(p)
    H, collinear = _split(h, p, com, n_contacts=2)
    H = H.reshape(-1, 6)
    f = np.empty((len(H), len(wrench)))
    for row in range(0, len(H), GEMM_ROWS):
        np.matmul(H[row:row + GEMM_ROWS], wrench.T, out=f[row:row + GEMM_ROWS])
    f *= f
    f = f.reshape(n, 2, 3, -1)                                          # (n, hand, xyz, K), N²
    load = np.sqrt((f[:, :, 0] + f[:, :, 1] + f[:, :, 2]).reshape(n, -1).max(axis=1))
    return np.where(collinear, np.inf, load)


def _skew(v: np.ndarray) -> np.ndarray:
    """(n, 3) vectors → (n, 3, 3) matrices [v]× with [v]× u = v × u."""
    S = np.zeros(v.shape[:-1] + (3, 3))
    S[..., 0, 1], S[..., 0, 2], S[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    S[..., 1, 0], S[..., 2, 0], S[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return S


def ferrari_canny(contacts, normals, com, *, mu=0.5, n_edges=8, torque_scale=None) -> np.ndarray:
    """Ferrari–Canny ε (L1 metric) of point contacts with linearised Coulomb cones, (n,).

    contacts : (n, c, 3) m, world; normals : (n, c, 3) outward unit surface normals (the contact
    pushes along −normal); com : (3,) m, the torque reference. Each cone (friction `mu`) is linearised
    with `n_edges` edges of unit normal force; torques are divided by `torque_scale` (m; default the
    largest contact distance from the CoM) so ε is unit-less. ε is the distance from the origin to the
    boundary of the convex hull of all edge wrenches (`scipy.spatial.ConvexHull`), 0 if the origin is
    not strictly inside (no force closure). One hull per candidate: use it on a few thousand at most.
    """
    c = np.asarray(contacts, dtype=float)
    n = np.asarray(normals, dtype=float)
    if c.ndim != 3 or c.shape[2] != 3 or n.shape != c.shape:
        raise InputError(f"contacts {c.shape} and normals {n.shape} must both be (n, c, 3)")
    r = c - np.asarray(com, dtype=float)
    scale = np.linalg.norm(r, axis=2).max(axis=1) if torque_scale is None else np.full(len(c), torque_scale)
    t1 = cross(n, np.where(np.abs(n[..., :1]) < 0.9, [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]))
    t1 /= np.linalg.norm(t1, axis=2, keepdims=True)
    t2 = cross(n, t1)
    angle = 2 * np.pi * np.arange(n_edges) / n_edges
    f = (-n[:, :, None] + mu * (np.cos(angle)[None, None, :, None] * t1[:, :, None]
                               + np.sin(angle)[None, None, :, None] * t2[:, :, None]))   # (n, c, e, 3)
    tau = cross(r[:, :, None], f) / scale[:, None, None, None]
    wrenches = np.concatenate([f, tau], axis=3).reshape(len(c), -1, 6)
    return np.array([_hull_epsilon(w) for w in wrenches])


def _hull_epsilon(w: np.ndarray) -> float:
    try:
        hull = ConvexHull(w)
    except QhullError:  # all wrenches in a lower-dimensional subspace: no closure
        return 0.0
    return max(0.0, float(-hull.equations[:, -1].max()))


def _hands(hands) -> np.ndarray:
    h = np.asarray(hands, dtype=float)
    if h.shape != (2, 3):
        raise InputError(f"hands: shape {h.shape}; expected (2, 3), m, world frame")
    return h


def _points(points) -> np.ndarray:
    p = np.asarray(points, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3:
        raise InputError(f"points: shape {p.shape}; expected (n, 3), m, world frame")
    return p
