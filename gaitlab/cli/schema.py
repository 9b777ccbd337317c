"""`gaitlab schema [KIND] [--out DIR]`: the JSON Schemas of the input files, for editors."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from gaitlab.cli.common import Subcommands
from gaitlab.cli.exit_codes import EXIT_OK


def register(commands: Subcommands) -> None:
    schema = commands.add_parser("schema", help="print the JSON Schema of phase files (or robot.yaml)")
    schema.add_argument(
        "kind",
        nargs="?",
        default="phase-file",
        choices=["phase-file", "robot", "robot-v2", "field", "vision"],
    )
    schema.add_argument("--out", type=Path, help="write every schema into this folder instead")
    schema.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from gaitlab.files import write_atomically
    from gaitlab.schemas import SCHEMAS, schema_text

    if args.out is None:
        sys.stdout.write(schema_text(args.kind))
        return EXIT_OK
    for name in SCHEMAS:
        write_atomically(args.out / f"{name}.schema.json", schema_text(name).encode())
    return EXIT_OK
