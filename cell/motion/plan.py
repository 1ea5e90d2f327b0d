"""`plan_motion`: start → pre-grasp → grasp, collision-free and timed (robot base frame q, world frame
geometry; m, rad, s).

Segments, each timed rest to rest (`cell.motion.timing`):

- "transit": q_start → q_pregrasp with q_start's jaws, from roboplan's RRT-Connect, shortcut
  (`cell.motion.transit`);
- "open": the jaws open (or close) to `opening` at the pre-grasp;
- "approach": the TCP along the straight line to the grasp pose, IK (`cell.ik.solve`, seeded from the
  previous step) at ≤ `[motion].approach_step` m;
- "close": the jaws close to q_grasp's width.

Every sample of the timed motion is checked with the `CollisionChecker` (object, person, obstacles,
floor, self: `CollisionChecker.first_collision`, whose test for a link inside the object is vouched
for by the link-step bound while the links are clear of the object's box), and consecutive samples
are chosen so that no robot point moves more than `[motion].link_step` m between them
(`cell.motion.sweep` bounds that from the joint steps). The jaw
geometries may touch the object only in the last `[motion].touch_distance` m of the approach and
while closing. When a transit fails the check (roboplan's mirror of the scene is coarser than the
checker), another is planned from a seed derived from the plan's, up to `[motion].attempts`. Of the
first `[motion].transits` transits planned, the one with the shortest timed duration that passes the
check is kept (the RRT's paths differ by seed: the stool's first checked transit takes 4.01–6.30 s
over eight plan seeds, the best of four 3.32–5.49 s; `python -m cell.bench.transit`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from cell.errors import NoPath, SettingsError, StartError
from cell.geometry import segment_distance
from cell.motion.clearance import clearances
from cell.motion.sweep import frame_radii, link_radii
from cell.motion.timing import Timed, time_path
from cell.motion.transit import plan_transit
from cell.reach import ik
from cell.reach.collision import CollisionChecker
from cell.reach.robots import Robot
from cell.settings import MotionSettings

SEGMENTS = ("transit", "open", "approach", "close")
#: The approach's IK may not move a joint more than this between two TCP steps, rad (a branch flip).
MAX_IK_JUMP = 0.2
_TRACK = ik.IKOptions(time_budget=None, max_restarts=0)


@dataclass(frozen=True)
class Motion:
    """A timed motion from the start configuration to the grasp.

    t : (k,) s, increasing from 0; q, qd : (k, nq) rad, rad/s (jaws m, m/s), robot base frame
    segment : (k,) int, index into `segments` of each sample (a boundary sample belongs to the later
    segment); duration : s; clearance : body region → smallest robot–region distance over the
    motion, m ({} without a person): never above it, at most max(1 cm, 5 %) below
    (`cell.motion.clearance.tolerance`); path : (n, nq) the untimed waypoints (transit and approach).
    No robot point moves more than `[motion].link_step` m between two samples; each was checked.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    segment: np.ndarray
    segments: tuple[str, ...]
    duration: float
    clearance: dict[str, float]
    path: np.ndarray

    def segment_duration(self, name: str) -> float:
        """s, time from the first sample of segment `name` (one of `segments`) to the first of the next
        (or to the end)."""
        k = self.segments.index(name)
        start = self.t[np.argmax(self.segment == k)]
        end = self.t[np.argmax(self.segment == k + 1)] if k + 1 < len(self.segments) else self.t[-1]
        return float(end - start)


def plan_motion(robot: Robot, checker: CollisionChecker, q_start, q_pregrasp, q_grasp, *, opening: float,
                person=None, settings: MotionSettings = MotionSettings(), seed: int = 0) -> Motion:
    """The timed, checked motion q_start → q_pregrasp → q_grasp (see the module docstring).

    q_start, q_pregrasp, q_grasp : (nq,) rad (jaws m); q_grasp's jaws give the closed width.
    opening : m, jaw gap during the approach (e.g. the contact width + `[reach].jaw_gap`).
    person : `cell.human.Person` or None — clearances and the TCP speed cap near the body.
    Raises `StartError` (q_start out of limits or colliding), `NoPath` (no motion within the budget).
    """
    if not isinstance(settings, MotionSettings):
        raise SettingsError(f"settings must be a MotionSettings, got {type(settings).__name__}", key="[motion]")
    q_start = check_start(robot, checker, q_start)
    q_pre = robot.with_opening(_config(robot, q_pregrasp, "q_pregrasp"), opening)
    q_grasp = _config(robot, q_grasp, "q_grasp")
    q_open = robot.with_opening(q_grasp, opening)
    radii = link_radii(robot)
    parts = tuple(person.parts) if person is not None else ()
    oMbase = checker.oMbase
    timing = dict(vmax=settings.velocity_scale * np.asarray(robot.model.velocityLimit, dtype=float),
                  amax=np.full(robot.model.nq, settings.max_acceleration), radii=radii,
                  step=settings.link_step, speed=settings.person_speed,
                  tcp_cap=_near_person(robot, oMbase, parts, settings.person_distance) if parts else None)

    approach = _approach(robot, q_pre, q_open, settings.approach_step)
    tcp = tcp_positions(robot, robot.model.createData(), approach)
    to_go = np.linalg.norm(tcp - tcp[-1], axis=1)
    timed_approach = time_path(robot, approach, **timing)
    touch = np.interp(_progress(timed_approach.q, approach), np.arange(len(approach)), to_go) \
        <= settings.touch_distance
    _verify(checker, timed_approach.q, "approach", radii, touch)
    pre_transit = q_pre.copy()
    pre_transit[robot.finger_q] = q_start[robot.finger_q]
    timed_open = time_path(robot, np.array([pre_transit, q_pre]), **timing)
    _verify(checker, timed_open.q, "open", radii)
    timed_close = time_path(robot, np.array([q_open, q_grasp]), **timing)
    _verify(checker, timed_close.q, "close", radii, np.ones(len(timed_close.q), dtype=bool))

    reasons, timed_rest = [], [timed_open, timed_approach, timed_close]
    planned = []                                       # (timed transit, its waypoints), not yet checked
    for attempt in range(settings.attempts):
        try:
            transit = plan_transit(checker, q_start, pre_transit, seed=_derive(seed, attempt),
                                   time_budget=settings.time_budget)
            planned.append((time_path(robot, transit, **timing), transit))
        except NoPath as exc:
            reasons.append(exc.reason)
        straight = bool(planned) and len(planned[-1][1]) == 2       # every attempt would give it again
        if len(planned) < settings.transits and attempt + 1 < settings.attempts and not straight:
            continue
        for timed_transit, transit in sorted(planned, key=lambda p: p[0].duration):   # the fastest first
            try:
                _verify(checker, timed_transit.q, "transit", radii)
            except NoPath as exc:
                reasons.append(exc.reason)
                continue
            return _assemble(robot, oMbase, parts, [timed_transit, *timed_rest], np.vstack([transit, approach]))
        if straight:
            break
        planned = []
    raise NoPath(f"transit: no checked path in {settings.attempts} attempts ({reasons[-1]}); raise "
                 f"[motion].time_budget or [motion].attempts, or move q_start")


def _assemble(robot, oMbase, parts, timed: list[Timed], path: np.ndarray) -> Motion:
    t, q, qd, seg, offset = [], [], [], [], 0.0
    for k, part in enumerate(timed):
        first = 0 if k == 0 else 1                       # the boundary sample once, in the later segment
        if k > 0:
            seg[-1][-1] = k
        t.append(part.t[first:] + offset)
        q.append(part.q[first:])
        qd.append(part.qd[first:])
        seg.append(np.full(len(part.t) - first, k))
        offset += part.duration
    Q = np.vstack(q)
    return Motion(t=np.concatenate(t), q=Q, qd=np.vstack(qd), segment=np.concatenate(seg),
                  segments=SEGMENTS, duration=offset, clearance=clearances(robot, oMbase, Q, parts),
                  path=path)


def _verify(checker: CollisionChecker, Q: np.ndarray, segment: str, radii: np.ndarray, touching=None) -> None:
    """`NoPath` at the first sample of Q (k, nq) in collision or out of the joint limits; where
    `touching` (k,) is True the jaw geometries may touch the object (`CollisionChecker.first_collision`,
    its containment test vouched for by the link-step bound `radii`)."""
    robot = checker.robot
    outside = np.flatnonzero(np.any((Q < robot.lower - 1e-9) | (Q > robot.upper + 1e-9), axis=1))
    if outside.size:
        raise NoPath(f"{segment}: sample {outside[0]} leaves the joint limits")
    hit = checker.first_collision(Q, radii, touching)
    if hit is not None:
        raise NoPath(f"{segment}: {hit[1].robot} hits {hit[1].other} ({hit[1].kind}) at sample {hit[0]}")


def _approach(robot: Robot, q_pre: np.ndarray, q_open: np.ndarray, step: float) -> np.ndarray:
    """(n, nq) IK along the straight TCP line from q_pre's TCP to q_open's, ≤ step m apart, jaws open."""
    start, goal = robot.tcp_pose(q_pre), robot.tcp_pose(q_open)
    n = max(1, int(np.ceil(np.linalg.norm(goal[:3, 3] - start[:3, 3]) / step)))
    Q = [q_pre]
    for s in np.linspace(0.0, 1.0, n + 1)[1:-1]:
        target = goal.copy()
        target[:3, 3] = (1 - s) * start[:3, 3] + s * goal[:3, 3]
        res = ik.solve(robot, target, q0=Q[-1], options=_TRACK)
        if not res.success or np.max(np.abs(res.q - Q[-1])) > MAX_IK_JUMP:
            raise NoPath(f"approach: IK lost the straight TCP line at {s:.0%} of the way")
        Q.append(res.q)
    Q.append(q_open)
    if np.max(np.abs(Q[-1] - Q[-2])) > MAX_IK_JUMP:
        raise NoPath("approach: q_grasp is on another IK branch than the tracked line")
    return np.array(Q)


def _progress(Q: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """(k,) fractional knot index of each row of Q (nearest knot segment), for the approach's TCP."""
    nearest = np.argmin(np.linalg.norm(Q[:, None] - knots[None], axis=2), axis=1)
    return nearest.astype(float)


def _near_person(robot: Robot, oMbase: np.ndarray, parts, distance: float):
    """q (n, nq) → (n,) bool: the TCP is within `distance` m of a body capsule's surface.

    A row whose TCP is d from the body vouches for the rows after it while the TCP's link-step bound
    (`frame_radii`) summed from it stays below |d − distance| (as far, or as near): FK runs only there."""
    a = np.array([p.a for p in parts], dtype=float)
    b = np.array([p.b for p in parts], dtype=float)
    r = np.array([p.radius for p in parts], dtype=float)
    radii = frame_radii(robot, robot.tcp_frame_id)
    data = robot.model.createData()

    def gap(q) -> float:
        pin.framesForwardKinematics(robot.model, data, q)
        tcp = oMbase[:3, :3] @ data.oMf[robot.tcp_frame_id].translation + oMbase[:3, 3]
        return float(np.min(segment_distance(tcp, a, b) - r)) - distance

    def near(Q):
        cum = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(Q, axis=0)) @ radii)])
        out, i = np.zeros(len(Q), dtype=bool), 0
        while i < len(Q):
            g = gap(Q[i])
            j = max(i + 1, int(np.searchsorted(cum, cum[i] + abs(g))))   # the TCP crosses no |g| before
            out[i:j] = g < 0
            i = j
        return out
    return near


def tcp_positions(robot: Robot, data, Q: np.ndarray) -> np.ndarray:
    """(k, 3) m, the TCP origin in the base frame at each row of Q (k, nq); `data` is reused."""
    out = np.empty((len(Q), 3))
    for i, q in enumerate(Q):
        pin.framesForwardKinematics(robot.model, data, q)
        out[i] = data.oMf[robot.tcp_frame_id].translation
    return out


def _config(robot: Robot, q, name: str) -> np.ndarray:
    q = np.asarray(q, dtype=float)
    if q.shape != (robot.model.nq,) or not np.all(np.isfinite(q)):
        raise StartError(f"{name} must be {robot.model.nq} finite values for {robot.name!r}, got shape "
                         f"{q.shape}", key=name)
    return q


def check_start(robot: Robot, checker: CollisionChecker, q_start) -> np.ndarray:
    q = _config(robot, q_start, "q_start")
    names = list(robot.model.names)[1:]
    for j, (v, lo, hi) in enumerate(zip(q, robot.lower, robot.upper)):
        if not lo - 1e-9 <= v <= hi + 1e-9:
            raise StartError(f"q_start: joint {names[j] if j < len(names) else j} = {v:.4g} is outside "
                             f"[{lo:.4g}, {hi:.4g}]; change [robot].q_start", key="[robot].q_start")
    hits = checker.check(q, first=True)
    if hits:
        raise StartError(f"q_start is in collision: {hits[0].robot} with {hits[0].other} ({hits[0].kind}); "
                         f"change [robot].q_start", key="[robot].q_start")
    return q


def _derive(seed: int, attempt: int) -> int:
    """A 32-bit roboplan seed for one transit attempt, from the plan's seed."""
    return int(np.random.default_rng([seed, attempt]).integers(2**31 - 1))
