"""Benchmark (`make bench`, 30 s to 2 minutes with the load): how much faster the shipped walk_forward
retimes than the design it replaced, and what limits the retiming of both (docs/balance.md, "What
limits the retimed walk").

The baseline is walk_forward as it was, 12 swings of 10 cm (`BASELINE`, 29.2 s retimed when the 1.5x
was asked); the shipped one takes 7 swings of 18.3 cm. Both are retimed in the same run by the
shipped `retime_gait` (what `gaitlab retime` does: toppra, the 1 kHz checks, the tightening) at the
default excursion; asserted: they cover the same distance and the shipped walk is at least
`SPEED_UP` times faster.

Then the paths are built once and every moving phase is retimed by toppra alone (no 1 kHz checks, no
tightening) at each ZMP-CoM excursion of `EXCURSIONS_M` and each joint acceleration limit of
`ACCELERATIONS_RAD_S2` (the shipped walk at the default excursion only); the durations are summed
per phase kind. Oracle: a double-support transfer starts and ends at rest (every phase does) and
moves the CoM by D per axis; in the linear inverted pendulum the ZMP-CoM excursion bounds the CoM's
acceleration, |c̈| ≤ ω² E with ω² = g / z, so no timing of that path is faster than the bang-bang
one, T = 2 √(D / (ω² E)) on the slower axis. Asserted, on both: the retimed transfers come within
`TRANSFER_SLACK` of that closed form (toppra is not what limits them; the full dynamics differ from
the pendulum by the legs' angular momentum and the CoM height) and a grid twice as fine changes no
phase's duration by more than `GRID_SLACK` (the gridding is not what limits it either); on the
baseline, at the default excursion even an unlimited joint acceleration leaves it slower than 1 /
`SPEED_UP` of its retimed duration (no rest-to-rest retiming of its path reaches 1.5x at 20 mm: the
gait had to change). Reported as well: the closed form summed over the CoM shifts (transfers,
initial, final), the least any timing of these CoM shifts could take even if the steps did not stop
the CoM and took no time of their own.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import gaitlab.retime.path as retime_path
from gaitlab.analysis import analyser_for
from gaitlab.model.dynamics import dynamics_of
from gaitlab.phases.gait import Gait
from gaitlab.phases.load import load_gait
from gaitlab.retime.constraints import ZMP_EXCURSION_M, KinematicLimits, zmp_margin_at_rest_m
from gaitlab.retime.gait import retime_gait
from gaitlab.retime.phase import PhaseSettings, retime_phase
from runtime.playback import planned_displacement
from tests.paths import REPOSITORY

EXCURSIONS_M = (0.02, 0.025, 0.03, 0.04, math.inf)
ACCELERATIONS_RAD_S2 = (20.0, 40.0, math.inf)
SPEED_UP = 1.5
"""The shipped walk_forward retimed must be at least this many times faster than the baseline retimed."""
TRANSFER_SLACK = 0.15
GRID_SLACK = 0.01
GRAVITY_M_S2 = 9.81
SHIPPED = REPOSITORY / "gaits" / "tulip" / "walk_forward.yaml"
BASELINE = b"""robot: tulip
description: walk_forward before 7 swings of 18.3 cm replaced it, 12 swings of 10 cm (1.1 m).
walk:
  steps: 12
  step_length_m: 0.10
  lift_height_m: 0.04
  com_height_m: 0.62
  durations_s: {initial: 1.5, single_support: 2.0, double_support: 1.5, final: 1.5}
"""
"""walk_forward as it was when its retiming (29.2 s) was asked to become 1.5x faster."""


def _durations(gait: Gait, grid_step_s: float, settings: list[tuple[float, float]]) -> dict:
    """{(excursion, acceleration): [(phase kind, duration [s], closed-form bound [s] or nan)]}."""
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


def _retimed(gait: Gait) -> tuple[float, float]:
    """(duration [s], distance [m]) of `gait` as `gaitlab retime` times it at the default excursion."""
    result = retime_gait(gait)
    assert result.table is not None, result.message
    dx, dy, _ = planned_displacement([result.table])
    return result.retimed_duration_s, math.hypot(dx, dy)


def _analyse(label: str, gait: Gait, baseline_s: float, settings: list[tuple[float, float]]) -> dict:
    """Print and check what limits `gait`'s retiming at `settings` [(excursion, acceleration)], which
    include the default; the durations per setting."""
    found = _durations(gait, retime_path.PATH_STEP_S, settings)
    print(f"{label}, toppra per phase [s] (sum per kind; single supports are lift + land)")
    for (excursion, acceleration), rows in found.items():
        kinds: dict[str, list[float]] = {}
        for kind, duration, _ in rows:
            kinds.setdefault(kind, []).append(duration)
        total = sum(d for _, d, _ in rows)
        print(
            f"  excursion {1000 * excursion:g} mm, acceleration {acceleration:g} rad/s^2: {total:.3f} s "
            f"({baseline_s / total:.2f}x of the baseline's {baseline_s:.3f} s); "
            + ", ".join(f"{k} {sum(v):.2f} s ({len(v)})" for k, v in kinds.items())
        )
    default = found[ZMP_EXCURSION_M, 20.0]
    transfers = [(d, b) for kind, d, b in default if kind == "double_support"]
    shifts = [(d, b) for kind, d, b in default if kind in ("double_support", "initial", "final")]
    print(
        f"  at {1000 * ZMP_EXCURSION_M:g} mm: {len(transfers)} transfers retimed to "
        f"{min(d for d, _ in transfers):.3f}-{max(d for d, _ in transfers):.3f} s against the pendulum's "
        f"rest-to-rest bound {min(b for _, b in transfers):.3f}-{max(b for _, b in transfers):.3f} s; "
        f"transfers + initial + final shifts take {sum(d for d, _ in shifts):.2f} s of "
        f"{sum(d for _, d, _ in default):.2f}, their bound alone {sum(b for _, b in shifts):.2f} s"
    )
    finer = _durations(gait, retime_path.PATH_STEP_S / 2, [(ZMP_EXCURSION_M, 20.0)])
    change = max(abs(a[1] - b[1]) / a[1] for a, b in zip(default, finer[ZMP_EXCURSION_M, 20.0], strict=True))
    print(f"  a grid twice as fine changes a phase's duration by at most {100 * change:.2f} %")
    assert all(b <= d <= (1 + TRANSFER_SLACK) * b for d, b in transfers), transfers
    assert change <= GRID_SLACK
    return found


def test_what_limits_the_retimed_walk() -> None:
    baseline = load_gait(SHIPPED.with_name("walk_forward_12_swings.yaml"), BASELINE)
    candidate = load_gait(SHIPPED)
    (baseline_s, baseline_m), (candidate_s, candidate_m) = _retimed(baseline), _retimed(candidate)
    print()
    print(
        f"gaitlab retime at {1000 * ZMP_EXCURSION_M:g} mm: the 12 swings of 10 cm {baseline_s:.3f} s for "
        f"{baseline_m:.3f} m, the shipped walk_forward {candidate_s:.3f} s for {candidate_m:.3f} m: "
        f"{baseline_s / candidate_s:.3f}x faster (bar {SPEED_UP}x)"
    )
    every = [(e, a) for e in EXCURSIONS_M for a in ACCELERATIONS_RAD_S2]
    old = _analyse("12 swings of 10 cm", baseline, baseline_s, every)
    _analyse("walk_forward", candidate, baseline_s, [(ZMP_EXCURSION_M, a) for a in ACCELERATIONS_RAD_S2])
    unlimited = sum(d for _, d, _ in old[ZMP_EXCURSION_M, math.inf])
    assert unlimited > baseline_s / SPEED_UP, unlimited
    assert candidate_m == pytest.approx(baseline_m, abs=1e-3)
    assert candidate_s * SPEED_UP <= baseline_s
