"""Time a joint path with TOPP-RA (`toppra`): rest to rest, within velocity and acceleration limits,
the TCP speed capped near the person; then sampled so that no robot point moves more than a step.

The path is toppra's cubic spline through the waypoints, over their cumulative joint-space chord
length; a straight segment (two waypoints) away from the person is timed in closed form instead
(`_straight`: the same time-optimal answer, sampled at equal link-step intervals). TOPP-RA holds
the limits at its grid points only; the trajectory is therefore sampled every
`FINE` s and, when a velocity or an acceleration is exceeded between grid points, the joint limits
are scaled down by the worst ratio (plus `SLACK`), when the TCP cap is, the capped bounds alone (all
bounds from the third run on: the excess may lie between grid points the cap does not reach); and it
is timed again, up to `RETRIES` times.
The first run already uses 1 / (1 + `SLACK`) of the limits: the overshoot between grid points is
usually smaller, so one TOPP-RA run per segment is the rule. The TCP cap enters as joint velocity
bounds computed once per grid point (`_grid_cap`), not in a callback per run.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import pinocchio as pin
import toppra
import toppra.algorithm as algo
import toppra.constraint as constraint

from cell.errors import NoPath
from cell.motion.sweep import sweep
from cell.reach.robots import Robot

#: s, the resampling period of the limit check and of the link-step selection.
FINE = 1e-3
#: Extra down-scaling when a limit was exceeded between grid points (fraction).
SLACK = 0.02
RETRIES = 6
#: TOPP-RA grid points per waypoint interval (at least `MIN_GRID` in all).
GRID_PER_KNOT, MIN_GRID = 4, 40
#: Path samples per grid interval of the TCP cap's near-person test.
SUB = 8


@dataclass(frozen=True)
class Timed:
    """A timed segment: `t` (k,) s from 0, `q`, `qd` (k, nq); `duration` s."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    duration: float


def time_path(robot: Robot, Q: np.ndarray, *, vmax: np.ndarray, amax: np.ndarray,
              tcp_cap: Callable[[np.ndarray], np.ndarray] | None = None, speed: float = np.inf,
              radii: np.ndarray, step: float) -> Timed:
    """Rest-to-rest timing of the path through the rows of Q (k, nq).

    vmax, amax : (nq,) rad/s (m/s), rad/s² (m/s²); tcp_cap(q (n, nq)) → (n,) bool: where the TCP
    speed must stay ≤ `speed` m/s. The result is sampled where the link-step bound (`radii`, see
    `cell.motion.sweep`) reaches `step` m, and at both ends.
    """
    Q = np.asarray(Q, dtype=float)
    if len(Q) < 2 or np.all(np.abs(Q[-1] - Q[0]) < 1e-12) and len(Q) == 2:
        return Timed(np.zeros(1), Q[:1], np.zeros_like(Q[:1]), 0.0)
    chord = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(Q, axis=0), axis=1))])
    keep = np.concatenate([[True], np.diff(chord) > 1e-12])
    Q, chord = Q[keep], chord[keep]
    if len(Q) == 2:
        s = np.linspace(0.0, 1.0, max(1, int(np.ceil(sweep(radii, Q)[0] / step))) + 1)
        q = Q[0] + s[:, None] * (Q[1] - Q[0])
        if tcp_cap is None or not np.any(tcp_cap(q)):
            return _straight(Q, s, vmax / (1 + SLACK), amax / (1 + SLACK))
    path = toppra.SplineInterpolator(chord / chord[-1], Q)
    grid = np.linspace(0.0, 1.0, max(MIN_GRID, GRID_PER_KNOT * (len(Q) - 1)) + 1)
    cap = _grid_cap(robot, path, grid, tcp_cap, speed)
    scale = cap_scale = 1.0 / (1 + SLACK)
    for attempt in range(RETRIES):
        sd = _topp(path, grid, np.minimum(scale * vmax, cap_scale * cap), scale * amax)
        t, s, v, q, qd, qdd = _sample(path, grid, sd)
        joints = max(np.max(np.abs(qd) / vmax), np.max(np.abs(qdd) / amax))
        tcp = _tcp_ratio(robot, path, grid, s, v, q, tcp_cap, speed)
        if joints <= 1.0 and tcp <= 1.0:
            q[0], q[-1], qd[[0, -1]] = Q[0], Q[-1], 0.0
            pick = _link_steps(radii, q, step)
            return Timed(t[pick], q[pick], qd[pick], float(t[-1]))
        if tcp > 1.0:                 # the capped bounds; all, if that did not do (between grid points)
            cap_scale /= tcp * (1 + SLACK)
            joints = max(joints, tcp if attempt >= 2 else 0.0)
        if joints > 1.0:
            scale /= joints * (1 + SLACK)
    raise NoPath(f"timing: limits still exceeded between TOPP-RA grid points after {RETRIES} rescalings")


def _straight(Q: np.ndarray, s: np.ndarray, vmax: np.ndarray, amax: np.ndarray) -> Timed:
    """The straight joint segment Q[0] → Q[1] (2, nq) timed rest to rest at its fastest (TOPP-RA's
    answer in closed form): q = Q[0] + s·Δ, s accelerated at the largest rate every joint allows,
    cruising at the largest common speed, braking; sampled at the path parameters s (k,) in [0, 1]."""
    d = Q[1] - Q[0]
    moving = d != 0                                              # some: the ends differ (time_path)
    v = float(np.min(vmax[moving] / np.abs(d[moving])))          # 1/s, top ṡ
    a = float(np.min(amax[moving] / np.abs(d[moving])))          # 1/s², top s̈
    ramp = min(v / a, np.sqrt(1.0 / a))                          # s, accelerating (triangle if shorter)
    top = a * ramp                                               # ṡ reached
    edge = 0.5 * a * ramp ** 2                                   # s covered while accelerating
    duration = 2 * ramp + (1.0 - 2 * edge) / top
    back = np.maximum(1.0 - s, 0.0)
    t = np.where(s <= edge, np.sqrt(2 * s / a),
                 np.where(s < 1.0 - edge, ramp + (s - edge) / top, duration - np.sqrt(2 * back / a)))
    sd = np.where(s <= edge, a * t, np.where(s < 1.0 - edge, top, a * (duration - t)))
    t[-1], sd[[0, -1]] = duration, 0.0
    return Timed(t, Q[0] + s[:, None] * d, sd[:, None] * d, float(duration))


def _topp(path, grid, vgrid, amax) -> np.ndarray:
    """(N + 1,) ṡ at the grid points from TOPP-RA, rest to rest, with joint velocity bounds vgrid
    (N + 1, nq) per grid point and accelerations amax (nq,)."""
    if np.all(vgrid == vgrid[0]):
        velocity = _velocity(tuple(vgrid[0]))
    else:
        bounds = {float(s): np.column_stack([-v, v]) for s, v in zip(grid, vgrid)}
        velocity = constraint.JointVelocityConstraintVarying(lambda s: bounds[float(s)])
    constraints = [velocity, _acceleration(tuple(amax))]
    instance = algo.TOPPRA(constraints, path, gridpoints=grid)
    _, sd, _ = instance.compute_parameterization(0.0, 0.0)
    if sd is None or not np.all(np.isfinite(sd)):
        raise NoPath("timing: TOPP-RA found no feasible time parametrisation of the path")
    return np.maximum(sd, 0.0)


# toppra's constraints hold only their limits, but building one formats them as text (about 1 ms):
# the same limits, met again for every segment of every plan, share one constraint.
@functools.lru_cache(maxsize=64)
def _velocity(vmax: tuple[float, ...]) -> constraint.JointVelocityConstraint:
    return constraint.JointVelocityConstraint(np.column_stack([np.negative(vmax), vmax]))


@functools.lru_cache(maxsize=64)
def _acceleration(amax: tuple[float, ...]) -> constraint.JointAccelerationConstraint:
    return constraint.JointAccelerationConstraint(np.column_stack([np.negative(amax), amax]))


def _sample(path, grid, sd):
    """The path timed by ṡ (N + 1,) at the grid points, constant s̈ between them (toppra's
    "ParametrizeConstAccel", vectorised), every `FINE` s and at the end → t, s, ṡ (k,), q, qd, qdd
    (k, nq)."""
    ds = np.diff(grid)
    dt = 2 * ds / np.maximum(sd[:-1] + sd[1:], 1e-12)
    u = (sd[1:] ** 2 - sd[:-1] ** 2) / (2 * ds)
    knots = np.concatenate([[0.0], np.cumsum(dt)])
    t = np.linspace(0.0, knots[-1], max(2, int(np.ceil(knots[-1] / FINE)) + 1))
    k = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(u) - 1)
    tau = t - knots[k]
    s = np.clip(grid[k] + sd[k] * tau + 0.5 * u[k] * tau ** 2, 0.0, 1.0)
    v = sd[k] + u[k] * tau
    dq = path(s, 1)
    return t, s, v, path(s), dq * v[:, None], path(s, 2) * (v ** 2)[:, None] + dq * u[k][:, None]


def _grid_cap(robot, path, grid, tcp_cap, speed) -> np.ndarray:
    """(N + 1, nq) joint velocity bounds at the grid points that keep the TCP at ≤ speed where capped
    (inf elsewhere): the fastest-moving joint's bound is speed·|q'_k| / |J q'| (so ṡ ≤ speed / |J q'|).
    A grid point is capped when the TCP is near the person at any of `SUB` samples per grid interval
    on either side of it. Linear in speed."""
    cap = np.full((len(grid), robot.model.nq), np.inf)
    if tcp_cap is None:
        return cap
    fine = _nodes(grid)                                           # the cap near a grid point or between
    near = np.flatnonzero(np.convolve(tcp_cap(path(fine)), np.ones(2 * SUB + 1), mode="same")[::SUB] > 0)
    dq = path(grid[near], 1)
    v = _stretch(robot, path, grid[near])
    k = np.argmax(np.abs(dq), axis=1)
    moving = v > 1e-12
    cap[near[moving], k[moving]] = speed * np.abs(dq[moving, k[moving]]) / v[moving]
    return cap


def _tcp_ratio(robot, path, grid, s, v, q, tcp_cap, speed) -> float:
    """The largest TCP speed over `speed` at the samples (path parameter s, ṡ = v, q) where the cap
    holds: ṡ·|J q'|, with |J q'| interpolated between `_nodes` (`SUB` a grid interval)."""
    if tcp_cap is None:
        return 0.0
    near = np.flatnonzero(tcp_cap(q))
    if near.size == 0:
        return 0.0
    nodes = _nodes(grid)
    j = np.clip(np.searchsorted(nodes, s[near], side="right") - 1, 0, len(nodes) - 2)
    need = np.unique(np.concatenate([j, j + 1]))
    stretch = np.zeros(len(nodes))
    stretch[need] = _stretch(robot, path, nodes[need])
    w = (s[near] - nodes[j]) / (nodes[j + 1] - nodes[j])
    return float(np.max(v[near] * ((1 - w) * stretch[j] + w * stretch[j + 1]))) / speed


def _nodes(grid: np.ndarray) -> np.ndarray:
    """(SUB·N + 1,) path parameters, `SUB` per grid interval."""
    return np.linspace(0.0, 1.0, SUB * (len(grid) - 1) + 1)


def _stretch(robot: Robot, path, s: np.ndarray) -> np.ndarray:
    """(n,) m per unit of s: |J(q(s)) q'(s)|, the TCP's speed along the path at ṡ = 1 (J: the TCP
    origin's linear velocity Jacobian, base frame axes)."""
    q, dq, data = path(s), path(s, 1), robot.model.createData()
    return np.array([np.linalg.norm(pin.computeFrameJacobian(
        robot.model, data, q[i], robot.tcp_frame_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)[:3] @ dq[i])
        for i in range(len(s))])


def _link_steps(radii: np.ndarray, q: np.ndarray, step: float) -> np.ndarray:
    """Indices into the fine samples q where the cumulative link-step bound passes each multiple of
    `step` from the previous pick (the sample before the crossing, so no interval exceeds it; a fine
    interval longer than the step on its own is kept whole), and both ends."""
    cum = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(q, axis=0)) @ radii)])
    pick = [0]
    while pick[-1] < len(q) - 1:
        cross = int(np.searchsorted(cum, cum[pick[-1]] + step, side="right"))   # first sample beyond
        if cross >= len(q):
            pick.append(len(q) - 1)
        else:
            pick.append(cross - 1 if cross - 1 > pick[-1] else cross)
    return np.array(pick)
