"""The `cell` command line: `cell plan`, `cell scenarios`, `cell bench`.

Each command lives in the module of its stage, which provides `HELP` (one line), `add_arguments(parser)`
and `run(args) -> int` (the exit code). Heavy imports happen inside `run`, so `cell --help` is quick.

Exit codes: 0 success, 1 the task could not be done (e.g. no reachable grasp), 2 bad input.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from cell.errors import CellError, InputError

COMMANDS = {
    "bench": "cell.moo.bench",
}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="cell", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    modules = {}
    for name, module_name in COMMANDS.items():
        module = importlib.import_module(module_name)
        modules[name] = module
        module.add_arguments(sub.add_parser(name, help=module.HELP, description=module.HELP))
    args = parser.parse_args(argv)
    try:
        return int(modules[args.command].run(args))
    except InputError as exc:
        print(f"cell {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except CellError as exc:
        print(f"cell {args.command}: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())
