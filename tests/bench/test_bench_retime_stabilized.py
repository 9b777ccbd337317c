"""Benchmark (`make bench`, 15 minutes of MuJoCo or more on 2 cores; not yet run through): the ZMP excursion of `gaitlab
retime` against the balance bar, with the stabilizer (docs/balance.md, "Retiming on the stabilizer").

walk_forward, turn_left and side_step_left retimed at each excursion of `EXCURSIONS_M`, each played
stabilized as planned (nominal) and under every perturbation of the balance bar at the bar's value
(one run each). Asserted: at the retime default (`ZMP_EXCURSION_M`) every table walks as planned (2 %,
no fall) and holds the perturbations it held when the bar was first measured (`HELD`). Reported for
every excursion: the duration, the speed-up against 29.2 s (issue 14 asks 1.5x on walk_forward) and
what each run did; a larger excursion that holds `HELD` for all three is a candidate for the default.
"""

from __future__ import annotations

import math

import numpy as np

from gaitlab.executor import LocalExecutor
from gaitlab.phases.load import load_gait
from gaitlab.retime.constraints import ZMP_EXCURSION_M
from gaitlab.retime.gait import retime_gait
from gaitlab.robustness import BAR, SweepTask, run_sweeps, table_of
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


def test_the_retime_default_holds_the_bar_with_the_stabilizer() -> None:
    tasks, durations, nominal = [], {}, {}
    for excursion in EXCURSIONS_M:
        for gait in HELD:
            result = retime_gait(
                load_gait(REPOSITORY / "gaits" / "tulip" / f"{gait}.yaml"), zmp_excursion_m=excursion
            )
            assert result.table is not None, result.message
            name = f"{gait}@{1000 * excursion:g}mm"
            data = encode_table(result.table)
            durations[name] = result.retimed_duration_s
            nominal[name] = _nominal(data, gait)
            tasks += [SweepTask("tulip", name, data, kind, True, (bar.value,)) for kind, bar in BAR.items()]
    sweeps = run_sweeps(LocalExecutor(2, start_method="spawn"), tasks)
    met = {(s.table, s.kind): bool(s.meets_bar) for s in sweeps}
    print()
    for excursion in EXCURSIONS_M:
        holds_all = True
        for gait, required in HELD.items():
            name = f"{gait}@{1000 * excursion:g}mm"
            held = [kind for kind in BAR if met[name, kind]]
            holds_all &= nominal[name][0] and set(required) <= set(held)
            speed = f", {TODAY_S / durations[name]:.2f}x of {TODAY_S} s" if gait == "walk_forward" else ""
            print(
                f"{name}: {durations[name]:.3f} s{speed}; nominal {'ok' if nominal[name][0] else 'FAILED'} "
                f"({100 * nominal[name][1]:.1f} % off); holds {', '.join(held) or 'none'}"
            )
        print(
            f"  {1000 * excursion:g} mm: {'holds' if holds_all else 'does not hold'} what 20 mm held, all three"
        )
    for gait, required in HELD.items():
        name = f"{gait}@{1000 * ZMP_EXCURSION_M:g}mm"
        assert nominal[name][0], f"{name} does not walk as planned"
        assert all(met[name, kind] for kind in required), f"{name} no longer holds {required}"
