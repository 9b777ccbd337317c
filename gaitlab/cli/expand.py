"""`gaitlab expand FILE`: the explicit phase list a phase file means."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gaitlab.cli.common import Subcommands
from gaitlab.cli.exit_codes import EXIT_OK


def register(commands: Subcommands) -> None:
    expand = commands.add_parser("expand", help="print the explicit phase list a phase file means")
    expand.add_argument("file", type=Path, help="phase file (YAML)")
    expand.add_argument("--out", type=Path, help="write to this file instead of standard output")
    expand.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.motion.load import is_keyframe_file, load_motion
    from gaitlab.motion.table import expand_motion_to_yaml
    from gaitlab.phases.expand import expand_to_yaml
    from gaitlab.phases.load import load_gait
    from runtime.config import load_yaml

    if is_keyframe_file(load_yaml(args.file)):
        text = expand_motion_to_yaml(load_motion(args.file))
    else:
        text = expand_to_yaml(load_gait(args.file))
    if args.out is None:
        sys.stdout.write(text)
    else:
        from gaitlab.files import write_atomically

        write_atomically(args.out, text.encode())
    return EXIT_OK
