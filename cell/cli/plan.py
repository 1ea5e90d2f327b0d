"""`cell plan`: plan a scenario from the command line, print the grasp and q, write JSON and a PNG."""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

DEFAULT_SCENARIO = "table"


HELP = "plan a co-carry grasp: print the chosen contact and the robot's joint configuration"


def _seed(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = -1
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected an integer >= 0, got {text!r}")
    return value


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from cell.settings import SearchSettings, choices

    parser.add_argument("scenario", nargs="?", default=DEFAULT_SCENARIO,
                        help=f"built-in scenario name or TOML file (default: {DEFAULT_SCENARIO})")
    parser.add_argument("--robot", help="override the scenario's robot (a robots/ name: panda, ur5, ur10)")
    parser.add_argument("--algorithm", choices=choices(SearchSettings, "algorithm"),
                        help="override the scenario's [search].algorithm")
    parser.add_argument("--seed", type=_seed, help="override the scenario's seed (an integer >= 0)")
    parser.add_argument("--check-all", action="store_true",
                        help="check every candidate's reachability, not only up to the chosen one")
    parser.add_argument("--json", metavar="FILE", type=Path, help="write the plan as JSON")
    parser.add_argument("--snapshot", metavar="FILE", type=Path, help="write a PNG of the cell")
    parser.add_argument("--view", choices=("cell", "grasp"), default="cell",
                        help="the snapshot's view: the whole cell (default) or a close-up of the grasp")
    parser.add_argument("--open", action="store_true", help="show the plan in meshcat and wait")


def run(args: argparse.Namespace) -> int:
    return run_plan(args.scenario, robot=args.robot, algorithm=args.algorithm, seed=args.seed,
                    check_all=args.check_all, json_path=args.json, snapshot_path=args.snapshot,
                    view=args.view, open_viewer=args.open)


def run_plan(scenario, *, robot=None, algorithm=None, seed=None, check_all: bool = False,
             json_path: Path | None = None, snapshot_path: Path | None = None, view: str = "cell",
             open_viewer: bool = False) -> int:
    """Plan `scenario`, print the summary, write the JSON plan and the PNG snapshot if asked, and with
    `open_viewer` keep meshcat open until Ctrl-C (or SIGTERM/SIGHUP); `check_all` classifies every
    candidate (`[reach].check_all`). The output paths are checked before planning. Returns the exit
    code: 0, or 1 when the snapshot could not be made. The `cell plan` command and the demos run this."""
    from cell.planner.plan import plan
    from cell.planner.result import plan_to_dict
    from cell.planner.scenario import load_scenario

    outputs = {flag: check_output(path, flag) for flag, path in
               (("--json", json_path), ("--snapshot", snapshot_path)) if path is not None}
    scenario = load_scenario(scenario)
    if check_all:
        scenario = scenario.replace("reach", check_all=True)
    result = plan(scenario, robot=robot, algorithm=algorithm, seed=seed)
    print(summary(result))
    if "--json" in outputs:
        outputs["--json"].write_text(json.dumps(plan_to_dict(result), indent=2))
        print(f"plan written to {outputs['--json']}")
    code = 0
    if "--snapshot" in outputs and not write_snapshot(result, outputs["--snapshot"], view):
        code = 1
    if open_viewer:
        keep_open(result)
    return code


def check_output(path, flag: str) -> Path:
    """`path` as a Path a file can be written to (its folder created), else `OutputPathError` naming
    `flag` — checked before any planning or rendering."""
    from cell.errors import OutputPathError

    path = Path(path)
    if path.is_dir():
        raise OutputPathError(f"{flag} {str(path)!r} is a folder; give a file name", key=flag)
    for parent in path.parents:
        if parent.exists() and not parent.is_dir():
            raise OutputPathError(f"{flag} {str(path)!r}: {str(parent)!r} is a file, not a folder; "
                                  "give a path in a folder", key=flag)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, prefix=".cell-write-check-"):
            pass
    except OSError as exc:
        raise OutputPathError(f"{flag} {str(path)!r} cannot be written ({exc.strerror}); give a "
                              "writable path", key=flag) from None
    return path


def keep_open(result) -> None:
    """Show the plan in meshcat, print its URL and wait for Ctrl-C; the server is stopped on exit."""
    from cell.view import show

    vis = show(result)
    try:
        print(f"meshcat: {vis.url()}  (Ctrl-C to stop)", flush=True)
        while True:
            time.sleep(1.0)
    except KeyboardInterrupt as exc:
        if type(exc) is not KeyboardInterrupt:  # SIGTERM / SIGHUP: stop the server, then exit as told
            raise
    finally:
        server = getattr(vis.window, "server_proc", None)
        if server is not None:
            server.kill()
            server.wait()


def write_snapshot(result, path: Path, view: str = "cell") -> bool:
    """Write the plan's PNG to `path`; when the browser is missing or fails, say why (and how to get
    Chromium) and return False."""
    from cell.errors import ViewerError
    from cell.view import snapshot

    start = time.perf_counter()
    try:
        snapshot(result, path, view=view)
    except ViewerError as exc:
        print(f"snapshot not written: {exc}", file=sys.stderr)
        return False
    print(f"snapshot written to {path} ({time.perf_counter() - start:.1f} s)")
    return True


def _fmt(v) -> str:
    import numpy as np

    return "[" + ", ".join(f"{x:+.4f}" for x in np.asarray(v, dtype=float).ravel()) + "]"


def summary(result) -> str:
    """A few lines a person can read: scenario, robot, contact, objectives, q, the loads, the motion and
    its clearance to the person, per-stage times."""
    c, load, motion, posture = result.contact, result.load, result.motion, result.posture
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
        f"posture    joint margin {posture.margin:.2f} rad, manipulability {posture.manipulability:.3f}",
        f"load       human hands {load.hand_forces[0]:.0f} N / {load.hand_forces[1]:.0f} N (left/right), robot "
        f"{load.robot_force:.0f} N ({load.carried_mass:.1f} kg with its gripper); ratios torque "
        f"{load.torque:.2f} ({load.limiting_joint}), payload {load.payload:.2f}, grip {load.grip:.2f}, "
        f"hand {load.hand:.2f}",
        f"motion     {motion.duration:.2f} s from the start, {len(motion.t)} samples; closest to the person "
        + (f"≥ {min(motion.clearance.values()):.3f} m ({min(motion.clearance, key=motion.clearance.get)})"
           if motion.clearance else "(no person)"),
        f"candidates {len(result.candidates)}: " + ", ".join(f"{n} {k}" for k, n in sorted(counts.items())),
        "time       " + ", ".join(f"{k} {v * 1000:.0f} ms" for k, v in result.timings.items()),
    ]
    return "\n".join(lines)
