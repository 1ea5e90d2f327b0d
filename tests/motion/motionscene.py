"""A built-in scenario's scene for the motion tests, independent of `cell.plan`: the checker with the
posed person, a grasp `cell.plan` chose (frozen in grasps.json — table/Panda from the planner's record
of commit bdc12c0, table/UR10 from its 12 kg table record, stool/Panda from commit 2750b23's plan — so
that these tests do not move with the planner's records), its pre-grasp by IK 0.10 m back along the
approach, and the jaw widths."""

from __future__ import annotations

import functools
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

import cell
from cell.human import pose_person
from cell.reach import ik
from cell.reach.collision import Box, CollisionChecker

GRASPS = Path(__file__).with_name("grasps.json")
PREGRASP = 0.10


@dataclass(frozen=True, eq=False)
class Scene:
    robot: object
    checker: CollisionChecker
    person: object
    q_start: np.ndarray
    q_pregrasp: np.ndarray
    q_grasp: np.ndarray            # jaws closed to the contact width
    opening: float                 # jaw gap during the approach, m
    scenario: object


@functools.cache
def scene(name: str, robot_name: str | None = None) -> Scene:
    scenario = cell.load_scenario(name)
    robot_name = robot_name or scenario.robot
    robot = cell.robot(robot_name)
    q = np.array(json.loads(GRASPS.read_text())[f"{name}-{robot_name}"])
    opening = float(2 * q[robot.finger_q][0]) if robot.finger_q.size else 0.0
    width = max(opening - scenario.settings.reach.jaw_gap, 0.0)
    person = pose_person(scenario.hands, scenario.toward_person)
    checker = CollisionChecker(robot, scenario.base_pose, object_mesh=scenario.object.mesh,
                               object_name=scenario.object.name, person=person,
                               margin=scenario.settings.reach.margin,
                               obstacles=[Box(o.name, tuple(o.size), o.pose) for o in scenario.obstacles])
    baseMtcp = robot.tcp_pose(q)
    baseMpre = baseMtcp.copy()
    baseMpre[:3, 3] -= PREGRASP * (baseMtcp[:3, :3] @ robot.approach_axis)
    pre = ik.solve(robot, baseMpre, q0=q, options=ik.IKOptions(time_budget=None, max_restarts=0))
    assert pre.success
    q_start = robot.q_home if scenario.q_start is None else scenario.q_start
    return Scene(robot, checker, person, np.array(q_start), pre.q, robot.with_opening(q, width), opening,
                 scenario)
