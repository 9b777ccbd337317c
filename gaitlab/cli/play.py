"""`gaitlab play TABLE...`: joint tables played at 1 kHz (PD + feed-forward, with the balance stabilizer
where it can run, `--no-stabilizer` for open loop), in MuJoCo or
over the UDP hardware link; prints what the robot did. Exit 1 on a fall or a safety event."""

from __future__ import annotations

import argparse
from pathlib import Path

from gaitlab.cli.common import DURATION_S, Subcommands, number
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK


def register(commands: Subcommands) -> None:
    play = commands.add_parser(
        "play", help="play joint tables on the robot at 1 kHz: PD + feed-forward, with the balance stabilizer"
    )
    play.add_argument("tables", nargs="+", type=Path, metavar="TABLE", help="joint tables, played in order")
    play.add_argument(
        "--robot",
        help="robot name or folder (default: the robot named in the first table's metadata)",
    )
    play.add_argument("--backend", choices=["mujoco", "udp"], default="mujoco")
    play.add_argument("--duration", type=DURATION_S, help="stop after this much time [s]")
    play.add_argument("--host", default="127.0.0.1", help="robot (or sim-server) address for --backend udp")
    play.add_argument(
        "--key-file",
        type=Path,
        help="link key (hex, mode 0600) for --backend udp: the authenticated protocol (docs/hardware-protocol.md)",
    )
    play.add_argument(
        "--allow-remote", action="store_true", help="allow a non-loopback --host (needs --key-file)"
    )
    play.add_argument(
        "--port", type=int, default=47100, help="robot (or sim-server) UDP port for --backend udp"
    )
    play.add_argument(
        "--state-timeout-ms",
        type=number("a finite time > 0 [ms]", 0.0, above=True),
        default=1.0,
        help="wait this long for each state over UDP [ms] (default 1; more against a sim-server, which runs in lockstep)",
    )
    play.add_argument(
        "--feedforward",
        "--gravity",
        dest="feedforward",
        choices=["table", "inverse_dynamics", "gravity", "online", "off"],
        default="table",
        help="torque added to the PD: the table's best (default: its inverse dynamics, gravity for a "
        "version-1 table), its inverse dynamics, its gravity compensation, gravity computed on board "
        "each tick, or off (PD only)",
    )
    play.add_argument(
        "--stabilizer",
        dest="stabilizer",
        action="store_true",
        default=None,
        help="close the balance loop, or exit 2 saying why it cannot (default: on where it can: a robot "
        "with a stabilizer section, version-2 tables, the table's feed-forward; else open loop, said so)",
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
    from runtime.joint_control import GravitySource, feedforward_column
    from runtime.playback import format_result, play_on
    from runtime.robot.model import load_robot
    from runtime.table_validation import load_sequence, robot_of_tables

    robot = load_robot(args.robot or robot_of_tables(args.tables))
    tables = load_sequence(args.tables, robot, robot.control_period_s)
    gravity = GravitySource(args.feedforward)
    for table in tables:
        feedforward_column(table, gravity)  # refuses a source the table lacks before anything moves
    from runtime.balance.loop import check_playable, unplayable

    if args.stabilizer:
        check_playable(robot, tables, gravity)
    open_loop_because = unplayable(robot, tables, gravity) if args.stabilizer is None else None
    stabilizer = args.stabilizer is True or (args.stabilizer is None and open_loop_because is None)
    if args.backend == "udp":
        from runtime.link.auth import load_key
        from runtime.link.udp_backend import UdpBackend

        backend = UdpBackend(
            robot,
            (args.host, args.port),
            timeout_s=args.state_timeout_ms / 1000,
            allow_remote=args.allow_remote,
            key=load_key(args.key_file) if args.key_file is not None else None,
        )
        try:
            result = play_on(robot, backend, tables, args.duration, gravity, stabilizer=stabilizer)
        finally:
            backend.close()
    else:
        from runtime.sim.playback import play_on_mujoco

        result = play_on_mujoco(robot, tables, args.duration, gravity, stabilizer)
    print(format_result(result, tables))
    if open_loop_because is not None:
        print(f"  stabilizer         off (open loop): {open_loop_because}")
    if args.record is not None:
        from gaitlab.present.rerun.playback import record_playback

        names = [t.metadata["gait"] for t in tables]
        record_playback(result, robot, args.record, table_names=names, tables=tables)
        print(f"wrote {args.record}")
    return EXIT_CHECK_FAILED if result.fell or result.safety_events else EXIT_OK
