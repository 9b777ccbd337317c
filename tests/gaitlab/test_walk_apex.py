"""`walk.apex_fraction`: where along the swing the apex is (docs/phase-files.md)."""

from __future__ import annotations

import numpy as np
import pytest

from gaitlab.phases.gait import Gait
from gaitlab.phases.load import load_gait
from tests.paths import REPOSITORY

LIFT_M = 0.04


def _walk(extra: str) -> Gait:
    text = (
        "robot: tulip\nwalk:\n  steps: 4\n  step_length_m: 0.12\n  turn_deg: 6\n"
        f"  lift_height_m: {LIFT_M}\n{extra}"
    )
    return load_gait(REPOSITORY / "gaits" / "tulip" / "apex.yaml", text.encode())


def _swings(gait: Gait) -> list[tuple[np.ndarray, ...]]:
    """Per swing, of the swing sole in the stance frame: (lift-off, apex, landing) positions [m] and
    (lift-off, apex, landing) roll, pitch, yaw [rad]."""
    out = []
    for lift, land in zip(gait.phases, gait.phases[1:], strict=False):
        if lift.name.endswith(" lift"):
            assert land.name == lift.name.replace(" lift", " land")
            out.append(
                (
                    lift.start.position_swing_in_stance_m,
                    lift.end.position_swing_in_stance_m,
                    land.end.position_swing_in_stance_m,
                    lift.start.rpy_swing_in_stance_rad,
                    lift.end.rpy_swing_in_stance_rad,
                    land.end.rpy_swing_in_stance_rad,
                )
            )
    return out


@pytest.mark.parametrize("share", [0.3, None, 0.8])
def test_the_apex_is_that_share_of_the_way_and_lift_height_up(share: float | None) -> None:
    """`None`: the key left out, the midpoint."""
    swings = _swings(_walk("" if share is None else f"  apex_fraction: {share}\n"))
    share = 0.5 if share is None else share
    assert len(swings) == 4
    for start, apex, end, start_rpy, apex_rpy, end_rpy in swings:
        assert abs(start[2]) < 1e-12 and abs(end[2]) < 1e-12  # lift-off and landing on the ground
        assert apex[2] == pytest.approx(LIFT_M, abs=1e-12)
        travel = np.linalg.norm((end - start)[:2])
        assert travel > 0.1
        assert np.linalg.norm((apex - start)[:2]) == pytest.approx(share * travel, abs=1e-12)
        assert np.linalg.norm((end - apex)[:2]) == pytest.approx((1 - share) * travel, abs=1e-12)
        assert apex_rpy[2] == pytest.approx(start_rpy[2] + share * (end_rpy[2] - start_rpy[2]), abs=1e-12)
