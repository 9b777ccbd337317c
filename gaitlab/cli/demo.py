"""`gaitlab demo`, what `make demo` runs: robot summary, standing, check + export of the shipped gaits,
the walk played in MuJoCo, the gait report, and one recorded soccer episode."""

from __future__ import annotations

import argparse
from pathlib import Path

from gaitlab.cli.common import DURATION_S, Subcommands, export_progress
from gaitlab.cli.exit_codes import EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.errors import UsageError

TABLES = Path("build/tables")
REPORTS = Path("reports")


def register(commands: Subcommands) -> None:
    demo = commands.add_parser(
        "demo", help="the main job: robot summary, standing, check + export, walk in MuJoCo"
    )
    demo.add_argument("--robot", default="tulip")
    demo.add_argument("--duration", type=DURATION_S, default=3.0, help="standing time [s]")
    demo.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import numpy as np

    from gaitlab.export import ExportResult, export_all, gait_files
    from gaitlab.present.report.build import build_report
    from gaitlab.robot_info import format_robot_info
    from runtime import resources
    from runtime.playback import format_result
    from runtime.robot.model import load_robot
    from runtime.sim.playback import play_on_mujoco
    from runtime.sim.standing import simulate_standing
    from runtime.table_validation import load_sequence

    robot = load_robot(args.robot)
    gaits = resources.find("gaits", robot.name)
    if gaits is None:
        raise UsageError(f"no gaits for {robot.name} (searched {resources.describe_search_path('gaits')})")
    print(format_robot_info(robot))
    print(f"\n[1/5] {robot.name} standing for {args.duration:g} s in MuJoCo (PD at 1 kHz, headless)")
    standing = simulate_standing(robot, args.duration)
    print(
        f"  max torso tilt {np.degrees(standing.max_tilt_rad):.2f} deg, joint error RMS "
        f"{np.degrees(standing.final_joint_error_rms_rad):.3f} deg, feet {standing.foot_force_N['left']:.0f} N / "
        f"{standing.foot_force_N['right']:.0f} N, MuJoCo warnings: {standing.warnings or 'none'}"
    )
    print(f"\n[2/5] checking and exporting the shipped gaits to {TABLES}/")
    results = export_all(gait_files([gaits]), TABLES, ("npz",), jobs=2, progress=export_progress(True))
    failed = [r for r in results if not isinstance(r, ExportResult) or not r.report.passed]
    print("\n[3/5] playing the exported walk in MuJoCo (PD + gravity compensation)")
    tables = load_sequence([TABLES / "walk_forward.table.npz"], robot, robot.control_period_s)
    result = play_on_mujoco(robot, tables)
    print(format_result(result, tables))
    print("\n[4/5] building the report of the shipped behaviours (plots, checks, MuJoCo playback)")
    behaviours = sorted(gaits.glob("*.yaml"))  # the primitives/ subfolder is left out
    index = build_report(behaviours, REPORTS / "gaits", simulate=True, jobs=2)
    print(f"  open {index.resolve()}")
    print("\n[5/5] the dribble-and-kick challenge: retiming the strategy's gaits, then one episode in MuJoCo")
    episode = _episode(gaits, TABLES, REPORTS / "episode.rrd")
    return EXIT_CHECK_FAILED if failed or result.fell or episode != EXIT_OK else EXIT_OK


def _episode(robot_gaits: Path, tables: Path, record: Path) -> int:
    """Retime the strategy's gaits that have no dynamic version (not the kicks) into `tables`, then run
    and record one attacker episode."""
    from gaitlab.cli.episodes import run_episodes
    from gaitlab.episodes import gait_sources, gaits_to_retime
    from gaitlab.files import write_atomically
    from gaitlab.phases.load import load_gait
    from gaitlab.retime.gait import retime_gait
    from runtime.table import SUFFIX, encode_table

    for source in gait_sources(robot_gaits, gaits_to_retime(tables)):
        retimed = retime_gait(load_gait(source))
        if retimed.table is not None:
            write_atomically(
                tables / f"{retimed.table.metadata['gait']}{SUFFIX}", encode_table(retimed.table)
            )
            verdict = f"{retimed.original_duration_s:.1f} s -> {retimed.retimed_duration_s:.1f} s"
        else:
            verdict = f"NOT RETIMED ({retimed.message})"
        print(f"  {retimed.gait}: {verdict}")
    return run_episodes(tables, 1, 1, 900.0, "attacker", 1, record, None)
