"""cell.reach — robots, grasp frames, IK and collision: from a contact to a checked joint configuration.

`robot(name) -> Robot` (models in the base frame), `frames.grasp_frames` (contacts → TCP poses),
`ik.solve` / `ik.branches` (Pinocchio IK), `collision.CollisionChecker` (coal, via Pinocchio geometry),
`human.human_body` (the co-carrier's hands and forearms as capsules).
"""

from cell.reach.robots import Robot, check_base_pose, load_robot, robot, robot_names

__all__ = ["Robot", "check_base_pose", "load_robot", "robot", "robot_names"]
