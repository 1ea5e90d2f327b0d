"""`cell plan` and `cell scenarios`: plan a scenario from the command line, list the built-in ones."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

DEFAULT_SCENARIO = "table"


class Plan:
    HELP = "plan a co-carry grasp: print the chosen contact and the robot's joint configuration"

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        parser.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO,
                            help=f"built-in scenario name or TOML file (default: {DEFAULT_SCENARIO})")
        parser.add_argument("--robot", help="override the scenario's robot (panda, ur5)")
        parser.add_argument("--algorithm", choices=("mopso", "nsga2", "mogwo"),
                            help="override the scenario's optimiser")
        parser.add_argument("--seed", type=int, help="override the scenario's seed")
        parser.add_argument("--json", metavar="FILE", type=Path, help="write the plan as JSON")
        parser.add_argument("--snapshot", metavar="FILE", type=Path, help="write a PNG of the cell")
        parser.add_argument("--open", action="store_true", help="show the plan in meshcat and wait")

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        from cell.planner.plan import plan
        from cell.planner.result import plan_to_dict

        result = plan(args.scenario, robot=args.robot, algorithm=args.algorithm, seed=args.seed)
        print(summary(result))
        if args.json:
            args.json.parent.mkdir(parents=True, exist_ok=True)
            args.json.write_text(json.dumps(plan_to_dict(result), indent=2))
            print(f"plan written to {args.json}")
        if args.snapshot:
            write_snapshot(result, args.snapshot)
        if args.open:
            from cell.view import show

            with show(result) as viewer:
                print(f"meshcat: {viewer.url()}  (Ctrl-C to stop)")
                viewer.wait()
        return 0


class Scenarios:
    HELP = "list the built-in scenarios"

    @staticmethod
    def add_arguments(parser: argparse.ArgumentParser) -> None:
        pass

    @staticmethod
    def run(args: argparse.Namespace) -> int:
        from cell.planner.scenario import load_scenario, scenario_names

        for name in scenario_names():
            s = load_scenario(name)
            print(f"{name:<16} {s.robot:<6} {s.object.name:<8} {s.description}")
        return 0


def write_snapshot(result, path: Path) -> bool:
    """Write the plan's PNG to `path`; without Chromium, say how to get it and return False."""
    from cell.errors import ViewerError
    from cell.view import snapshot

    try:
        snapshot(result, path)
    except ViewerError as exc:
        print(f"snapshot not written: {exc}", file=sys.stderr)
        return False
    print(f"snapshot written to {path}")
    return True


def _fmt(v) -> str:
    return "[" + ", ".join(f"{x:+.4f}" for x in np.asarray(v, dtype=float).ravel()) + "]"


def summary(result) -> str:
    """A few lines a person can read: scenario, robot, contact, objectives, q, per-stage times."""
    c = result.contact
    counts: dict[str, int] = {}
    for cand in result.candidates:
        counts[cand.status] = counts.get(cand.status, 0) + 1
    lines = [
        f"scenario   {result.scenario.name} ({result.scenario.object.name}, {result.scenario.object.mass:.1f} kg)",
        f"robot      {result.robot.name}, base at {_fmt(result.base_pose[:3, 3])} m (world)",
        f"contact    {_fmt(c.point)} m (world), closing axis {_fmt(c.axis)}, jaw width {c.width * 1000:.0f} mm",
        "objectives " + ", ".join(f"{k} = {v:.4g}" for k, v in result.objectives.items()),
        f"q          {_fmt(result.q)} (rad; fingers in m)",
        f"tcp        {_fmt(result.tcp_pose[:3, 3])} m (world)",
        f"candidates {len(result.candidates)}: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())),
        "time       " + ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in result.timings.items()),
    ]
    return "\n".join(lines)
