"""`gaitlab getup-sample`: plan a get-up by predictive sampling in MuJoCo around a guide keyframe file
and write it as a `dynamics: simulated` keyframe file (docs/getup.md, "Predictive sampling")."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from gaitlab.cli.common import Subcommands
from gaitlab.cli.exit_codes import EXIT_BAD_INPUT, EXIT_OK
from gaitlab.cli.getup_search import _count, _seeds

if TYPE_CHECKING:
    from gaitlab.getup_sampling import Knot, Search
    from runtime.robot.model import Robot

STARTS = ["face_down", "face_up"]


def _positive(text: str) -> float:
    """An argparse type: a number ≥ 0."""
    try:
        value = float(text)
    except ValueError:
        value = -1.0
    if not value >= 0:
        raise argparse.ArgumentTypeError(f"expected a number >= 0, found {text!r}")
    return value


def _span(text: str) -> slice:
    """An argparse type: `A:B` with 0 <= A < B."""
    parts = text.split(":")
    if len(parts) != 2 or not all(p.isdigit() for p in parts) or int(parts[0]) >= int(parts[1]):
        raise argparse.ArgumentTypeError(f"expected A:B with 0 <= A < B, found {text!r}")
    return slice(int(parts[0]), int(parts[1]))


def register(commands: Subcommands) -> None:
    sample = commands.add_parser(
        "getup-sample", help="predictive sampling of a get-up in MuJoCo around a guide keyframe file"
    )
    sample.add_argument("--start", choices=STARTS, required=True, help="how the robot lies")
    sample.add_argument(
        "--guide", type=Path, required=True, help="keyframe file the search perturbs first (its postures)"
    )
    sample.add_argument("--out", type=Path, required=True, help="keyframe file to write (.yaml)")
    sample.add_argument("--poses", type=_seeds, default=[101], help="lying pose seeds, summed in the cost")
    sample.add_argument("--samples", type=_count, default=20, help="plans per refinement (default: 20)")
    sample.add_argument("--horizon", type=_count, default=5, help="knots looked ahead (default: 5)")
    sample.add_argument("--sigma", type=_positive, default=0.2, help="perturbation [rad] (default: 0.2)")
    sample.add_argument("--calm", type=_positive, default=0.0, help="torso-velocity weight (default: 0)")
    sample.add_argument("--seed", type=int, default=0, help="seed of the search (default: 0)")
    sample.add_argument(
        "--keep",
        type=_count,
        help="take the guide's first KEEP knots as they are (no receding-horizon sampling), then --rise",
    )
    sample.add_argument("--rise", choices=["deep", "upright"], help="append this quasi-static rise to --keep")
    sample.add_argument(
        "--hold", type=int, default=0, help="knots the rise's first squat is held (default: 0)"
    )
    sample.add_argument(
        "--refine",
        type=_span,
        help="A:B: cross-entropy search of knots A..B-1 by the whole motion from --poses",
    )
    sample.add_argument("--rounds", type=_count, default=12, help="--refine rounds (default: 12)")
    sample.add_argument(
        "--population", type=_count, default=10, help="--refine samples a round (default: 10)"
    )
    sample.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    import json
    import math

    from gaitlab.getup_sampling import Search, Weights, guide_of, keyframes_document, plan_get_up
    from runtime.robot.model import load_robot
    from runtime.sim.getup_run import LyingStart

    if not args.out.parent.is_dir():
        print(f"gaitlab getup-sample: --out {args.out}: no folder {args.out.parent}")
        return EXIT_BAD_INPUT
    robot = load_robot("tulip")
    guide = guide_of(robot, args.guide)
    search = Search(
        LyingStart[args.start.upper()],
        tuple(args.poses),
        guide,
        horizon=args.horizon,
        samples=args.samples,
        sigma_rad=args.sigma,
        weights=Weights(calm=args.calm),
        seed=args.seed,
    )

    def report(index: int, knot: Knot, cost: float) -> None:
        print(
            f"knot {index:2d} cost {cost:8.2f} torso tilt {math.degrees(knot.tilt_rad):4.0f} deg, "
            f"height {knot.height_m:.2f} m, CoM {knot.com_to_feet_m:.2f} m from the feet; "
            f"contacts {', '.join(knot.contacts) or 'none'}",
            flush=True,
        )

    if args.keep is not None:
        lying, knots = _kept_and_refined(robot, search, args, print)
    else:
        lying, knots = plan_get_up(robot, search, report)
    command = (
        f"gaitlab getup-sample --start {args.start} --guide {args.guide} --poses {','.join(map(str, args.poses))} "
        f"--samples {args.samples} --horizon {args.horizon} --sigma {args.sigma} --calm {args.calm} --seed {args.seed}"
    )
    if args.keep is not None:
        command += f" --keep {args.keep} --rise {args.rise} --hold {args.hold}"
        if args.refine is not None:
            command += f" --refine {args.refine.start}:{args.refine.stop} --rounds {args.rounds} --population {args.population}"
    document = keyframes_document(
        robot,
        f"getup_{args.start}",
        args.start,
        lying,
        knots,
        f"Get up from lying {args.start.replace('_', ' ')}, planned by predictive sampling in MuJoCo.",
    )
    header = f"# Generated by: {command}\n# Knots {len(knots)} of 0.3 s; torso and contacts as simulated from pose {args.poses[0]}.\n"
    args.out.write_text(header + json.dumps(document, indent=1) + "\n")
    print(f"wrote {args.out}")
    return EXIT_OK


def _kept_and_refined(
    robot: Robot, search: Search, args: argparse.Namespace, say: Callable[..., None]
) -> tuple[Knot, list[Knot]]:
    """The guide's first `--keep` knots, the `--rise`, `--refine`d from the poses; replayed from the
    first pose that stands with them (else the first): its lying knot and knots."""
    import numpy as np

    from gaitlab.getup_sampling import (
        RISE_DEG,
        STOOD_TILT_RAD,
        SYMMETRIC,
        Layout,
        ramped_starts,
        refine,
        replay,
        rise_path,
    )
    from runtime.sim.getup_rollout import servo_model

    model = servo_model(robot)
    layout = Layout.of(robot)
    xs = np.clip(search.guide_rad[: args.keep], layout.low_rad, layout.high_rad)
    if args.rise is not None:
        xs = np.vstack([xs, rise_path(robot, model, RISE_DEG[args.rise], args.hold)])
    starts = ramped_starts(robot, model, search.start, search.pose_seeds)
    x0 = np.zeros(len(SYMMETRIC))
    if args.refine is not None:

        def report(round_index: int, cost: float, stood: int) -> None:
            say(f"round {round_index:2d} cost {cost:7.2f}: {stood} of {len(starts)} poses stood", flush=True)

        xs = refine(
            robot,
            model,
            starts,
            x0,
            xs,
            args.refine,
            args.rounds,
            args.population,
            search.sigma_rad,
            np.random.default_rng(search.seed),
            report,
        )
    replays = [replay(robot, model, start, x0, xs) for start in starts]
    stood = [r for r in replays if r[1][-1].tilt_rad < STOOD_TILT_RAD]
    return (stood or replays)[0]
