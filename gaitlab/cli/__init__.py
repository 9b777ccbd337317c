"""The `gaitlab` command line: one module per command, each `register`ing its parser and a `run`
that turns parsed arguments into an exit code (`exit_codes`). Only this package reads arguments,
prints and chooses exit codes; the work is done by the library. Heavy imports live inside the
commands, so `gaitlab --help` starts fast.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from gaitlab.cli import (
    check,
    demo,
    episodes,
    expand,
    export,
    gaits,
    getup,
    getup_sample,
    getup_search,
    optimize,
    play,
    report,
    retime,
    robot,
    robustness,
    schema,
    sim_server,
    sweep,
    view,
)
from gaitlab.cli.exit_codes import EXIT_BAD_INPUT
from gaitlab.errors import GaitlabError
from runtime.errors import GaitlabRuntimeError

COMMANDS = (
    robot,
    gaits,
    expand,
    schema,
    check,
    export,
    sweep,
    retime,
    optimize,
    play,
    robustness,
    view,
    episodes,
    getup,
    getup_search,
    getup_sample,
    demo,
    report,
    sim_server,
)
"""The command modules, in the order `gaitlab --help` lists them."""


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="gaitlab",
        description="gait design toolchain: phase files -> checked joint tables -> the robot. "
        "Exit codes: 0 ok, 1 a check failed, 2 bad input or usage.",
    )
    commands = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(commands)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run one command; bad input is reported in one line per problem on stderr, exit code 2."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)
    run: Callable[[argparse.Namespace], int] = args.run
    os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering (no command opens a MuJoCo window),
    # chosen before the command's first `import mujoco` fixes the backend for the process
    try:
        return run(args)
    except (GaitlabError, GaitlabRuntimeError) as error:
        print(f"gaitlab: error: {error}", file=sys.stderr)
        return EXIT_BAD_INPUT
