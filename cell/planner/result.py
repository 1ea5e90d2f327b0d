"""What `cell.plan` returns: the chosen grasp with its joint configuration, and every candidate tried."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from cell.planner.scenario import Scenario

Status = Literal["chosen", "reachable", "ik_failed", "collision", "not_checked"]


@dataclass(frozen=True)
class Candidate:
    """One robot contact of the Pareto set (or a later non-dominated layer) and its reach outcome.

    point : (3,) m, world — contact point midway between the jaws
    normal : (3,) outward surface normal; axis : (3,) unit closing axis; width : jaw width needed, m
    objectives : name → value in natural units (area m², com_distance m, inertial_load N)
    layer : non-dominated layer (0 = the Pareto set); rank : position in the ranking (0 = best)
    status : "chosen", "reachable" (feasible, not chosen), "ik_failed", "collision" (see `collision`),
             or "not_checked" (ranked after the chosen one when checking stops early)
    collision : the first colliding pair (a, b) seen for this candidate, or None
    q, tcp_pose : the feasible configuration (nq,) and its TCP pose (4, 4) oMtcp, or None
    """

    point: np.ndarray
    normal: np.ndarray
    axis: np.ndarray
    width: float
    objectives: dict[str, float]
    layer: int
    rank: int
    status: Status
    collision: tuple[str, str] | None = None
    q: np.ndarray | None = None
    tcp_pose: np.ndarray | None = None


@dataclass(frozen=True)
class GraspPlan:
    """The chosen grasp. Poses are (4, 4) in the world frame; `q` has the robot's nq (rad; m for fingers).

    robot : the `cell.reach.Robot` used; base_pose : oMbase; tcp_pose : oMtcp at `q`
    pregrasp_pose : oMtcp backed off along the approach, reached at `q_pregrasp`
    contact : the chosen `Candidate`; objectives : its objective values
    candidates : every candidate considered, best-ranked first, with its status
    timings : stage name → wall time, s
    """

    q: np.ndarray
    q_pregrasp: np.ndarray
    robot: Any
    base_pose: np.ndarray
    tcp_pose: np.ndarray
    pregrasp_pose: np.ndarray
    contact: Candidate
    objectives: dict[str, float]
    scenario: Scenario
    candidates: tuple[Candidate, ...]
    timings: dict[str, float] = field(default_factory=dict)


def _jsonable(value):
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (np.floating, np.integer)):
        return value.item()
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (tuple, list)):
        return [_jsonable(v) for v in value]
    return value


def candidate_to_dict(c: Candidate) -> dict:
    """A JSON-ready dict of a candidate (arrays as lists, m / rad / N)."""
    return _jsonable({k: getattr(c, k) for k in Candidate.__dataclass_fields__})


def plan_to_dict(plan: GraspPlan) -> dict:
    """A JSON-ready dict of a plan: robot and scenario by name, poses as 4×4 lists (world frame)."""
    return {
        "scenario": plan.scenario.name,
        "object": plan.scenario.object.name,
        "robot": plan.robot.name,
        "q": _jsonable(plan.q),
        "q_pregrasp": _jsonable(plan.q_pregrasp),
        "base_pose": _jsonable(plan.base_pose),
        "tcp_pose": _jsonable(plan.tcp_pose),
        "pregrasp_pose": _jsonable(plan.pregrasp_pose),
        "hands": _jsonable(plan.scenario.hands),
        "contact": candidate_to_dict(plan.contact),
        "objectives": _jsonable(plan.objectives),
        "candidates": [candidate_to_dict(c) for c in plan.candidates],
        "timings": _jsonable(plan.timings),
    }
