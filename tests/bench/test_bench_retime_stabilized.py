"""Benchmark (`make bench`; 20-60 minutes of MuJoCo on 2 shared cores): the ZMP excursion of `gaitlab
retime` the walks survive with the stabilizer, and whether it is the retime default (docs/balance.md,
"Retiming on the stabilizer").

Each excursion of `EXCURSIONS_M` in turn, from 20 mm up: walk_forward, turn_left and side_step_left
retimed at it, each played stabilized as planned (nominal: no fall, no safety event or sensor warning,
within 2 % of the planned distance or heading) and under each perturbation it held when the bar was
first measured (`HELD`), at the bar's value, one run each. The baseline is what the 20 mm retimings
hold in the same run (the stabilizer changes; a kind they no longer hold is no criterion); a larger
excursion holds if every gait walks as planned and keeps the whole baseline. The survey stops at the
first excursion that does not. Asserted: the 20 mm retimings walk as planned, and the largest
excursion that holds (every smaller one holding too) is the retime default `ZMP_EXCURSION_M`, so that
the default is the measured one. Reported per excursion: the durations, the speed-up of walk_forward against 29.2 s
and what each run did.
"""

from __future__ import annotations

import math
import sys

import numpy as np

from gaitlab.executor import LocalExecutor
from gaitlab.phases.load import load_gait
from gaitlab.retime.constraints import ZMP_EXCURSION_M
from gaitlab.retime.gait import retime_gait
from gaitlab.robustness import BAR, Sweep, SweepTask, run_sweeps, table_of
from runtime.playback import planned_displacement
from runtime.sim.playback import play_on_mujoco
from runtime.table import encode_table
from tests.paths import REPOSITORY

EXCURSIONS_M = (0.02, 0.025, 0.03, 0.04)
TODAY_S = 29.2
"""walk_forward retimed at 20 mm (issue 14's figure) [s]."""
_LEVEL = ("push_swing_side", "delay", "floor_uphill", "floor_downhill", "floor_roll_right", "torque")
HELD = {
    "walk_forward": (*_LEVEL, "floor_roll_left"),
    "turn_left": (*_LEVEL, "floor_roll_left"),
    "side_step_left": _LEVEL,
}
"""The bar's perturbations each 20 mm retiming held with the stabilizer when first measured."""


def _nominal(data: bytes, gait: str) -> tuple[bool, float]:
    """(walked as planned: within 2 %, no fall, no sensor warning; the distance or heading error share)."""
    robot, table = table_of("tulip", gait, data)
    played = play_on_mujoco(robot, [table], stabilizer=True)
    dx, dy, dyaw = planned_displacement([table])
    walked = math.inf if played.displacement_xy_m is None else float(np.linalg.norm(played.displacement_xy_m))
    planned = math.hypot(dx, dy)
    error = (
        abs(walked - planned) / planned
        if planned > 0.05
        else abs(played.heading_change_rad - dyaw) / abs(dyaw)
    )
    ok = not played.fell and not played.safety_events and not played.balance_warnings and error <= 0.02
    return ok, error


def _progress(done: int, total: int, sweep: Sweep) -> None:
    point = sweep.points[-1]
    print(
        f"  [{done}/{total}] {sweep.table} {sweep.kind} {point.value:g}: {point.reason or 'held'}",
        file=sys.stderr,
    )


def _survey(excursion: float, executor: LocalExecutor) -> tuple[bool, set[tuple[str, str]]]:
    """Retime the three gaits at `excursion`, play them, print what they did: (every nominal walk as
    planned, the (gait, kind) of `HELD` held)."""
    tasks, lines, nominal_ok = [], [], True
    for gait, kinds in HELD.items():
        result = retime_gait(
            load_gait(REPOSITORY / "gaits" / "tulip" / f"{gait}.yaml"), zmp_excursion_m=excursion
        )
        assert result.table is not None, result.message
        name = f"{gait}_at_{1000 * excursion:g}mm"
        data = encode_table(result.table)
        ok, error = _nominal(data, gait)
        nominal_ok &= ok
        speed = (
            f", {TODAY_S / result.retimed_duration_s:.2f}x of {TODAY_S} s" if gait == "walk_forward" else ""
        )
        lines.append(
            f"{name}: {result.retimed_duration_s:.3f} s{speed}; nominal {'ok' if ok else 'FAILED'} "
            f"({100 * error:.2f} % off)"
        )
        tasks += [SweepTask("tulip", name, data, kind, True, (BAR[kind].value,)) for kind in kinds]
    sweeps = run_sweeps(executor, tasks, _progress)
    print()
    for line in lines:
        print(line)
    held = set()
    for sweep in sweeps:
        point = sweep.points[0]
        print(f"  {sweep.table} {sweep.kind} {point.value:g}: {point.reason or 'held'}")
        if sweep.meets_bar:
            held.add((sweep.table.split("_at_")[0], sweep.kind))
    return nominal_ok, held


def test_the_retime_default_is_the_largest_excursion_that_holds() -> None:
    executor = LocalExecutor(2, start_method="spawn")
    nominal_ok, baseline = _survey(EXCURSIONS_M[0], executor)
    assert nominal_ok, f"at {EXCURSIONS_M[0]} m a gait does not walk as planned"
    largest = EXCURSIONS_M[0]
    for excursion in EXCURSIONS_M[1:]:
        nominal_ok, held = _survey(excursion, executor)
        lost = sorted(baseline - held)
        print(
            f"  {1000 * excursion:g} mm: {'holds' if nominal_ok and not lost else 'does not hold'} what "
            f"{1000 * EXCURSIONS_M[0]:g} mm holds (nominal {'ok' if nominal_ok else 'FAILED'}; lost: "
            f"{', '.join(f'{g} {k}' for g, k in lost) or 'none'})"
        )
        if not nominal_ok or lost:
            break
        largest = excursion
    assert largest == ZMP_EXCURSION_M, (
        f"the survey holds up to {largest} m, the default is {ZMP_EXCURSION_M} m"
    )
