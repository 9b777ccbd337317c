"""`gaitlab retime PATH... --out DIR`: the fastest timing of each gait within its limits (toppra).

Writes `<gait>_retimed.table.npz` for every gait whose retimed samples pass every check; exit 1
if one could not be retimed so (no table for it), 2 for bad input.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gaitlab.cli.common import DISTANCE_M, Subcommands, number
from gaitlab.cli.exit_codes import EXIT_BAD_INPUT, EXIT_CHECK_FAILED, EXIT_OK
from gaitlab.errors import GaitlabError
from runtime.errors import InputError

ZMP_EXCURSION_DEFAULT_M = 0.02
"""The default of --zmp-excursion [m]; equal to `gaitlab.retime.constraints.ZMP_EXCURSION_M` (a test
checks it), written here so that `gaitlab --help` does not import toppra."""


def register(commands: Subcommands) -> None:
    retime = commands.add_parser(
        "retime",
        help="fastest timing within speed, acceleration, torque and ZMP limits (toppra); writes tables",
    )
    retime.add_argument("paths", nargs="+", type=Path, metavar="PATH", help="phase files or folders of them")
    retime.add_argument("--out", type=Path, required=True, help="folder for the retimed tables")
    retime.add_argument(
        "--zmp-margin",
        type=DISTANCE_M,
        help="ZMP margin every sample must keep [m] (default: the gait's required static margin or the "
        "robot's required_zmp_margin_m, the larger)",
    )
    retime.add_argument(
        "--zmp-excursion",
        type=number("a distance >= 0 [m], or inf", 0.0, infinite=True),
        default=ZMP_EXCURSION_DEFAULT_M,
        help=f"largest |ZMP - CoM| per axis [m] (default {ZMP_EXCURSION_DEFAULT_M}: what PD playback survives; inf: off)",
    )
    retime.add_argument(
        "--zmp-model",
        choices=["full", "point_mass"],
        default="full",
        help="ZMP model of the toppra constraint (checks use the full dynamics)",
    )
    retime.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.export import gait_files
    from gaitlab.files import OutputClaims, write_atomically
    from gaitlab.phases.load import load_gait
    from gaitlab.retime.gait import DYNAMIC_NOT_RETIMED, retime_gait
    from gaitlab.retime.report import format_retime_report
    from runtime.table import SUFFIX, encode_table

    sources = gait_files(args.paths)
    bad, failed = False, False
    claims = OutputClaims()
    for source in sources:
        try:
            gait = load_gait(source)
            if gait.dynamic is not None:
                print(f"{gait.name}: {DYNAMIC_NOT_RETIMED}")
                continue
            result = retime_gait(gait, args.zmp_margin, args.zmp_model, zmp_excursion_m=args.zmp_excursion)
        except (InputError, GaitlabError) as error:
            print(f"gaitlab: error: {error}", file=sys.stderr)
            bad = True
            continue
        print(format_retime_report(result))
        if result.table is None:
            print(f"gaitlab: {result.gait}: not retimed ({result.message})", file=sys.stderr)
            failed = True
            continue
        written = Path(args.out) / f"{result.table.metadata['gait']}{SUFFIX}"
        refusal = claims.refusal(written, source)
        if refusal is not None:
            print(f"gaitlab: error: {refusal}", file=sys.stderr)
            bad = True
            continue
        write_atomically(written, encode_table(result.table))
        print(f"  table: {written}")
    return EXIT_BAD_INPUT if bad else EXIT_CHECK_FAILED if failed else EXIT_OK
