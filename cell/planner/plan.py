"""`cell.plan`: the whole pipeline, from a scenario to the chosen grasp and its joint configuration.

scenario → robot → hands checked on the object → Pareto set of robot contacts (`cell.plan_contacts`)
→ for each contact, best-ranked first: grasp frames, IK, collision filter, pre-grasp
(`cell.planner.select`) → the best-ranked reachable contact, with its q.

Contacts are checked best-ranked first until one is reachable; the rest are "not_checked", or, with
`ReachSettings.check_all`, checked too, so that every candidate carries its own status. When none of
a layer is reachable the next non-dominated layer of everything the optimiser evaluated is tried
(up to `ReachSettings.max_layers`); then `Unreachable` lists why each candidate failed.
The robot's palm depth less the margin is the candidates' finger depth: deeper features would put
the palm into the object.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from cell.contact import check_hands
from cell.errors import ScenarioError, UnknownName, Unreachable
from cell.grasp import plan_contacts
from cell.moo.mopso import VARIANTS
from cell.planner.result import Candidate, GraspPlan
from cell.planner.scenario import Scenario, load_scenario
from cell.planner.select import reach_contact
from cell.reach import check_base_pose
from cell.reach import robot as load_robot
from cell.reach.collision import Box, CollisionChecker
from cell.reach.human import human_body
from cell.timing import StageClock

#: Nothing of the object or the person may be closer than this to the robot's base origin, m.
BASE_CLEARANCE = 0.12


def plan(scenario, *, robot: str | None = None, algorithm: str | None = None,
         seed: int | None = None) -> GraspPlan:
    """Plan the robot's grasp for `scenario` (a `Scenario`, a TOML path or a built-in name).

    robot, algorithm, seed : override the scenario's robot name, optimiser and seed.
    Returns a `GraspPlan` (world frame, m, rad). Raises `ScenarioError`, `HandsError`,
    `UnknownName` for bad input, `Unreachable` when no candidate can be grasped.
    """
    clock = StageClock()
    scenario = _override(load_scenario(scenario), robot, algorithm, seed)
    rob = load_robot(scenario.robot)
    oMbase = check_base_pose(scenario.base_pose)
    obj = scenario.object
    hands = check_hands(obj, scenario.hands, toward_person=scenario.toward_person)
    _check_base_clear(scenario, oMbase)
    clock.lap("setup")

    settings = scenario.planner
    options = {} if rob.palm_depth is None else {"finger_depth": rob.palm_depth - scenario.reach.margin}
    if settings.algorithm == "mopso":
        if settings.mopso not in VARIANTS:
            raise UnknownName("MOPSO variant", settings.mopso, VARIANTS)
        options.update(VARIANTS[settings.mopso])
    pareto = plan_contacts(obj, hands, algorithm=settings.algorithm, pop_size=settings.pop_size,
                           n_iter=settings.n_iter, seed=settings.seed, max_opening=rob.max_opening,
                           clearance=settings.clearance, **options)
    clock.lap("contacts")

    checker = CollisionChecker(
        rob, oMbase, object_mesh=obj.mesh, object_name=obj.name,
        human=human_body(hands.points, hands.toward_person), margin=scenario.reach.margin,
        obstacles=[Box(o.name, tuple(o.size), o.pose) for o in scenario.obstacles])
    ik_seed = 0 if settings.seed is None else settings.seed
    candidates: list[Candidate] = []
    chosen = None
    for number in range(scenario.reach.max_layers):
        layer = pareto.layer(number)
        for rank, i in enumerate(layer.order):
            reach = reach_contact(rob, checker, layer.points[i], layer.axes[i], layer.approaches[i],
                                  float(layer.widths[i]), scenario.reach, seed=ik_seed)
            candidates.append(dataclasses.replace(
                _unchecked(layer, i, number, rank), status=reach.status, collision=reach.collision,
                q=reach.q, tcp_pose=reach.oMtcp))
            if chosen is None and reach.status == "reachable":
                chosen = (len(candidates) - 1, layer, i)
                if not scenario.reach.check_all:
                    candidates += [_unchecked(layer, j, number, later)
                                   for later, j in enumerate(layer.order[rank + 1:], rank + 1)]
                    break
        if chosen is not None or len(layer) == 0:
            break
    clock.lap("reach")
    if chosen is None:
        raise Unreachable(_unreachable_message(scenario, candidates),
                          {f"layer {c.layer} rank {c.rank}": _reason(c) for c in candidates})

    k, layer, i = chosen
    best = reach_contact(rob, checker, layer.points[i], layer.axes[i], layer.approaches[i],
                         float(layer.widths[i]), scenario.reach, seed=ik_seed, best_margin=True)
    candidates[k] = dataclasses.replace(candidates[k], status="chosen", q=best.q, tcp_pose=best.oMtcp)
    clock.lap("select")
    return GraspPlan(q=best.q, q_pregrasp=best.q_pregrasp, robot=rob, base_pose=oMbase,
                     tcp_pose=best.oMtcp, pregrasp_pose=best.oMpregrasp, contact=candidates[k],
                     objectives=candidates[k].objectives, scenario=scenario,
                     candidates=tuple(candidates), timings=clock.laps)


def _unchecked(layer, i: int, number: int, rank: int) -> Candidate:
    """Contact i of a Pareto `layer` as a candidate not (yet) checked for reachability."""
    return Candidate(point=layer.points[i], normal=layer.normals[i], axis=layer.axes[i],
                     width=float(layer.widths[i]),
                     objectives={k: float(v[i]) for k, v in layer.objectives.items()},
                     layer=number, rank=rank, status="not_checked")


def _override(scenario: Scenario, robot, algorithm, seed) -> Scenario:
    planner = scenario.planner
    if algorithm is not None:
        planner = dataclasses.replace(planner, algorithm=algorithm)
    if seed is not None:
        planner = dataclasses.replace(planner, seed=seed)
    return dataclasses.replace(scenario, robot=robot or scenario.robot, planner=planner)


def _check_base_clear(scenario: Scenario, oMbase: np.ndarray) -> None:
    """`ScenarioError` when the object or a hand is at (or around) the robot's base origin."""
    mesh, origin = scenario.object.mesh, oMbase[:3, 3]
    inside = bool(mesh.is_watertight and mesh.contains(origin[None])[0])
    distance = float(np.min(np.linalg.norm(mesh.nearest.on_surface(origin[None])[0] - origin, axis=1)))
    if inside or distance < BASE_CLEARANCE:
        where = "inside the object" if inside else f"{distance:.3f} m from the object"
        raise ScenarioError(f"scenario {scenario.name!r}: the robot base at {np.round(origin, 3).tolist()} "
                            f"is {where}; keep it at least {BASE_CLEARANCE} m clear ([robot].position)")
    hand_distance = float(np.min(np.linalg.norm(scenario.hands - origin, axis=1)))
    if hand_distance < BASE_CLEARANCE:
        raise ScenarioError(f"scenario {scenario.name!r}: a hand is {hand_distance:.3f} m from the robot "
                            f"base; keep the base at least {BASE_CLEARANCE} m from the hands")


def _reason(c: Candidate) -> str:
    if c.status == "collision":
        return f"collision: {c.collision[0]} with {c.collision[1]}"
    return "no IK solution for any grasp frame (out of reach or joint limits)"


def _unreachable_message(scenario: Scenario, candidates: list[Candidate]) -> str:
    lines = [f"scenario {scenario.name!r}: none of the {len(candidates)} candidate contacts is reachable "
             f"and collision-free for the {scenario.robot} at {np.round(scenario.base_pose[:3, 3], 3).tolist()}:"]
    lines += [f"  layer {c.layer} rank {c.rank} at {np.round(c.point, 3).tolist()}: {_reason(c)}"
              for c in candidates[:20]]
    if len(candidates) > 20:
        lines.append(f"  ... and {len(candidates) - 20} more")
    lines.append("move the robot base closer to the object or free the approach")
    return "\n".join(lines)
