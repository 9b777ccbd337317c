"""`gaitlab play TABLE...`: joint tables played at 1 kHz (PD + feed-forward, with the balance stabilizer unless --no-stabilizer), in MuJoCo or
over the UDP hardware link; prints what the robot did. Exit 1 on a fall or a safety event."""

from __future__ import annotations

import argparse
from pathlib import Path

from gaitlab.cli.common import Subcommands
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK


def register(commands: Subcommands) -> None:
    play = commands.add_parser(
        "play", help="play joint tables on the robot at 1 kHz: PD + feed-forward, with the balance stabilizer"
    )
    play.add_argument("tables", nargs="+", type=Path, metavar="TABLE", help="joint tables, played in order")
    play.add_argument("--robot", default="tulip")
    play.add_argument("--backend", choices=["mujoco", "udp"], default="mujoco")
    play.add_argument("--duration", type=float, help="stop after this much time [s]")
    play.add_argument("--host", default="127.0.0.1", help="robot (or sim-server) address for --backend udp")
    play.add_argument(
        "--port", type=int, default=47100, help="robot (or sim-server) UDP port for --backend udp"
    )
    play.add_argument(
        "--state-timeout-ms",
        type=float,
        default=1.0,
        help="wait this long for each state over UDP [ms] (default 1; more against a sim-server, which runs in lockstep)",
    )
    play.add_argument(
        "--gravity",
        choices=["table", "online", "off"],
        default="table",
        help="gravity feed-forward: the table's column (default), computed on board each tick, or off (PD only)",
    )
    play.add_argument(
        "--no-stabilizer",
        dest="stabilizer",
        action="store_false",
        help="open loop: the table's row with robot.yaml's gains, no balance feedback (docs/balance.md)",
    )
    play.add_argument("--record", type=Path, metavar="OUT.rrd", help="write a rerun recording of the run")
    play.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from runtime.joint_control import GravitySource
    from runtime.playback import format_result, play_on
    from runtime.robot.model import load_robot
    from runtime.table_validation import load_sequence

    robot = load_robot(args.robot)
    tables = load_sequence(args.tables, robot, robot.control_period_s)
    gravity = GravitySource(args.gravity)
    if args.stabilizer:
        from gaitlab.feedforward import with_feedforward

        tables = [with_feedforward(robot, table) for table in tables]
    if args.backend == "udp":
        from runtime.link.udp_backend import UdpBackend

        backend = UdpBackend(robot, (args.host, args.port), timeout_s=args.state_timeout_ms / 1000)
        try:
            result = play_on(robot, backend, tables, args.duration, gravity, stabilizer=args.stabilizer)
        finally:
            backend.close()
    else:
        from runtime.sim.playback import play_on_mujoco

        result = play_on_mujoco(robot, tables, args.duration, gravity, args.stabilizer)
    print(format_result(result, tables))
    if args.record is not None:
        from gaitlab.present.rerun.playback import record_playback

        record_playback(result, robot, args.record, table_names=[t.metadata["gait"] for t in tables])
        print(f"wrote {args.record}")
    return EXIT_CHECK_FAILED if result.fell or result.safety_events else EXIT_OK
