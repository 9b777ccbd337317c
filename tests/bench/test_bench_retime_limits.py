"""Benchmark (`make bench`, about 2 minutes): what limits `gaitlab retime` of the shipped walk_forward
(docs/balance.md, "What limits the retimed walk").

The paths are built once and every moving phase is retimed by toppra alone (no 1 kHz checks, no
tightening: the shipped retime needs one attempt on this gait) at each ZMP-CoM excursion of
`EXCURSIONS_M` and each joint acceleration limit of `ACCELERATIONS_RAD_S2`; the durations are
summed per phase kind. Oracle: a double-support transfer starts and ends at rest (every phase does)
and moves the CoM by D per axis; in the linear inverted pendulum the ZMP-CoM excursion bounds the
CoM's acceleration, |c̈| ≤ ω² E with ω² = g / z, so no timing of that path is faster than the
bang-bang one, T = 2 √(D / (ω² E)) on the slower axis. Asserted: the retimed transfers come within
`TRANSFER_SLACK` of that closed form (toppra is not what limits them; the full dynamics differ from
the pendulum by the legs' angular momentum and the CoM height), a grid twice as fine changes no
phase's duration by more than `GRID_SLACK` (the gridding is not what limits it either), and at
the default excursion even an unlimited joint acceleration leaves the walk slower than `BAR_S`
(no rest-to-rest retiming of this path reaches 1.5x at 20 mm). Reported as well: the closed form
summed over the CoM shifts (transfers, initial, final), the least any timing of these CoM shifts
could take even if the steps did not stop the CoM and took no time of their own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gaitlab.retime.path as retime_path
from gaitlab.analysis import analyser_for
from gaitlab.model.dynamics import dynamics_of
from gaitlab.phases.load import load_gait
from gaitlab.retime.constraints import ZMP_EXCURSION_M, KinematicLimits, zmp_margin_at_rest_m
from gaitlab.retime.phase import PhaseSettings, retime_phase
from tests.paths import REPOSITORY

EXCURSIONS_M = (0.02, 0.025, 0.03, 0.04, math.inf)
ACCELERATIONS_RAD_S2 = (20.0, 40.0, math.inf)
TODAY_S = 29.2
"""walk_forward retimed at 20 mm (the figure the 1.5x is asked against) [s]."""
BAR_S = TODAY_S / 1.5
TRANSFER_SLACK = 0.15
GRID_SLACK = 0.01
GRAVITY_M_S2 = 9.81


def _durations(gait_name: str, grid_step_s: float, settings: list[tuple[float, float]]) -> dict:
    """{(excursion, acceleration): [(phase kind, duration [s], closed-form bound [s] or nan)]}."""
    gait = load_gait(REPOSITORY / "gaits" / "tulip" / f"{gait_name}.yaml")
    analyser = analyser_for(gait)
    dynamics, _ = dynamics_of(analyser)
    original = analyser.analyse(gait, 1000.0)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(retime_path, "PATH_STEP_S", grid_step_s)
        paths = retime_path.phase_paths(original)
    along = retime_path.path_dynamics(paths, analyser, dynamics)
    out = {}
    for excursion, acceleration in settings:
        kinematic = KinematicLimits(analyser.robot, analyser.legs.leg_joint_names)
        kinematic.acceleration_rad_s2 = np.full_like(kinematic.acceleration_rad_s2, acceleration)
        rows = []
        for path, d, polygon in zip(paths, along, original.polygons, strict=True):
            if d is None:
                rows.append((path.phase.kind.value, path.phase.duration_s, math.nan))
                continue
            margin = min(gait.required_static_margin_m, zmp_margin_at_rest_m(d, polygon))
            solution = retime_phase(
                path, d, analyser.robot, kinematic, polygon, PhaseSettings(1.0, margin, excursion), "full"
            )
            assert not solution.error, solution.error
            com = d.position_com_in_stance_m
            travel = np.abs(com[-1, :2] - com[0, :2])
            omega2 = GRAVITY_M_S2 / float(com[:, 2].mean())
            bound = float(2 * np.sqrt(travel / (omega2 * excursion)).max())
            rows.append((path.phase.kind.value, solution.duration_s, bound))
        out[excursion, acceleration] = rows
    return out


def test_what_limits_the_retimed_walk() -> None:
    settings = [(e, a) for e in EXCURSIONS_M for a in ACCELERATIONS_RAD_S2]
    found = _durations("walk_forward", retime_path.PATH_STEP_S, settings)
    print()
    print("walk_forward, toppra per phase [s] (sum per kind; single supports are lift + land)")
    for (excursion, acceleration), rows in found.items():
        kinds: dict[str, list[float]] = {}
        for kind, duration, _ in rows:
            kinds.setdefault(kind, []).append(duration)
        total = sum(d for _, d, _ in rows)
        print(
            f"  excursion {1000 * excursion:g} mm, acceleration {acceleration:g} rad/s^2: {total:.3f} s "
            f"({TODAY_S / total:.2f}x of {TODAY_S} s); "
            + ", ".join(f"{k} {sum(v):.2f} s ({len(v)})" for k, v in kinds.items())
        )
    default = found[ZMP_EXCURSION_M, 20.0]
    transfers = [(d, b) for kind, d, b in default if kind == "double_support"]
    shifts = [(d, b) for kind, d, b in default if kind in ("double_support", "initial", "final")]
    floor_s = sum(b for _, b in shifts)
    print(
        f"  at {1000 * ZMP_EXCURSION_M:g} mm: {len(transfers)} transfers retimed to "
        f"{min(d for d, _ in transfers):.3f}-{max(d for d, _ in transfers):.3f} s against the pendulum's "
        f"rest-to-rest bound {min(b for _, b in transfers):.3f}-{max(b for _, b in transfers):.3f} s; "
        f"transfers + initial + final shifts take {sum(d for d, _ in shifts):.2f} s of "
        f"{sum(d for _, d, _ in default):.2f}, their bound alone {floor_s:.2f} s (1.5x is {BAR_S:.2f} s)"
    )
    finer = _durations("walk_forward", retime_path.PATH_STEP_S / 2, [(ZMP_EXCURSION_M, 20.0)])
    change = max(abs(a[1] - b[1]) / a[1] for a, b in zip(default, finer[ZMP_EXCURSION_M, 20.0], strict=True))
    print(f"  a grid twice as fine changes a phase's duration by at most {100 * change:.2f} %")
    assert all(b <= d <= (1 + TRANSFER_SLACK) * b for d, b in transfers), transfers
    assert change <= GRID_SLACK
    unlimited = sum(d for _, d, _ in found[ZMP_EXCURSION_M, math.inf])
    assert unlimited > BAR_S, unlimited
