"""The stabilized walk_forward_retimed on a floor rolled 4° either way (docs/balance.md): the bar the
robustness table states for it, played through the robustness harness and its judge."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from runtime.robot.model import Robot
from runtime.table_validation import load_sequence
from tests.paths import REPOSITORY
from tests.rendering import run_gaitlab

ROLL_DEG = 4.0


@pytest.fixture(scope="module")
def retimed_walk(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """walk_forward retimed (`gaitlab retime`), the table the bar is stated for."""
    out = tmp_path_factory.mktemp("retimed_walk")
    done = run_gaitlab("retime", str(REPOSITORY / "gaits" / "tulip" / "walk_forward.yaml"), "--out", str(out))
    assert done.returncode == 0, done.stderr[-3000:]
    return out / "walk_forward_retimed.table.npz"


@pytest.mark.parametrize("kind", ["floor_roll_left", "floor_roll_right"])
def test_the_stabilized_retimed_walk_holds_a_floor_rolled_4_deg(
    kind: str, retimed_walk: Path, tulip: Robot
) -> None:
    """With the load split as leg force and before the sole tilt it fell both ways (at 5.65 s rolled
    left, 3.50 s rolled right); with the sole tilt (`runtime.balance.sole_tilt`) it holds."""
    from gaitlab.robustness import outcome_of
    from runtime.sim.perturbations import KINDS

    tables = load_sequence([retimed_walk], tulip, tulip.control_period_s)
    outcome = outcome_of(KINDS[kind].play(tulip, tables, {"angle_rad": math.radians(ROLL_DEG)}, 0), tables)
    print(f"{kind} {ROLL_DEG:g} deg: {outcome}")
    assert outcome.survived
