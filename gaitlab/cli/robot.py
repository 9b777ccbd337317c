"""`gaitlab robot info ROBOT` and `gaitlab robot init URDF`: a robot's summary, and a robot.yaml
proposed from its URDF alone."""

from __future__ import annotations

import argparse
from pathlib import Path

from gaitlab.cli.common import Subcommands
from gaitlab.cli.exit_codes import EXIT_OK


def register(commands: Subcommands) -> None:
    robot = commands.add_parser("robot", help="inspect a robot model").add_subparsers(
        dest="robot_command", required=True
    )
    info = robot.add_parser("info", help="mass, height, DoF, limits and the standing support polygon")
    info.add_argument("robot", help="robot name (folder under robots/) or a robot folder")
    info.set_defaults(run=run_info)
    init = robot.add_parser("init", help="propose a robot.yaml from a robot's own URDF (docs/robots.md)")
    init.add_argument("urdf", type=Path, metavar="URDF")
    init.add_argument("--name", required=True, help="robot name (lower case, as its folder)")
    init.add_argument("--out", type=Path, required=True, help="robot folder to write robot.yaml into")
    init.add_argument("--force", action="store_true", help="overwrite an existing robot.yaml")
    init.add_argument(
        "--knee-bend-deg", type=float, default=30.0, help="standing knee bend [deg] (default 30)"
    )
    init.add_argument(
        "--com-height-m",
        type=float,
        help="solve the standing posture with the IK for this CoM height above the soles [m] "
        "(default: the knee bend's)",
    )
    init.set_defaults(run=run_init)


def run_info(args: argparse.Namespace) -> int:
    from gaitlab.robot_info import format_robot_info
    from runtime.robot.model import load_robot

    print(format_robot_info(load_robot(args.robot)))
    return EXIT_OK


def run_init(args: argparse.Namespace) -> int:
    from gaitlab.robot_init import robot_init

    path, questions = robot_init(
        args.urdf, args.name, args.out, args.force, args.knee_bend_deg, args.com_height_m
    )
    print(f"wrote {path}")
    for question in questions:
        print(f"  fill in: {question}")
    return EXIT_OK
