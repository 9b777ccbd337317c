"""`gaitlab robustness` sweeps: the bracketing against a known threshold, the perturbation specs and
their errors, the harness's kinds (stabilized and open loop, one SI parameter each), and bad input
at the command line (exit 2, a message naming it, no output file)."""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path

import pytest

from gaitlab import strict_json
from gaitlab.robustness import (
    BAR,
    BISECTIONS,
    Sweep,
    SweepPoint,
    TrialOutcome,
    bracket,
    format_sweeps,
    parse_perturbations,
    table_labels,
)
from runtime.errors import InputError
from runtime.robot.model import Robot
from runtime.sim.perturbation_kinds import OPEN_LOOP, PERTURBATIONS
from runtime.sim.perturbations import KINDS
from runtime.table import encode_table
from tests.rendering import run_gaitlab
from tests.runtime.tables import synthetic_table


def _falls_beyond(threshold: float, harder: float) -> Callable[[float], SweepPoint]:
    def play(value: float) -> SweepPoint:
        return SweepPoint(value, TrialOutcome(harder * (value - threshold) > 0, 0.0, 0.0))

    return play


@pytest.mark.parametrize(("kind", "threshold"), [("push_forward", 47.0), ("torque", 0.63), ("box", 11.2)])
def test_bracket_finds_the_threshold_within_its_resolution(kind: str, threshold: float) -> None:
    spec = PERTURBATIONS[kind]
    harder = math.copysign(1.0, spec.step)
    trials = bracket(spec, _falls_beyond(threshold, harder))
    sweep = Sweep("t", kind, True, trials)
    held, fell = sweep.held, sweep.first_failure
    assert held is not None and fell is not None
    assert harder * (held - threshold) <= 0 < harder * (fell.value - threshold)
    # the doubling ends at its first fall; that last step is then halved BISECTIONS times
    first_fall = next(i for i, t in enumerate(trials) if t.failed)
    before = trials[first_fall - 1].value if first_fall else spec.nominal
    last_step = abs(trials[first_fall].value - before)
    assert len(trials) == first_fall + 1 + BISECTIONS
    assert abs(fell.value - held) == pytest.approx(last_step / 2**BISECTIONS)


def test_a_sweep_stops_at_the_limit_when_nothing_falls() -> None:
    spec = PERTURBATIONS["delay"]
    trials = bracket(spec, _falls_beyond(math.inf, 1.0))
    assert trials[-1].value == spec.limit and not any(t.failed for t in trials)


def test_perturbation_specs() -> None:
    assert list(parse_perturbations([])) == list(BAR)
    assert parse_perturbations(["box=2,4.5", "delay"]) == {"box": [2.0, 4.5], "delay": None}
    assert set(parse_perturbations(["all"])) == set(PERTURBATIONS)
    for spec, message in [
        ("boxx=2", "unknown kind 'boxx' (did you mean 'box'?)"),
        ("box=-1", "expected a finite magnitude >= 0 [mm], found '-1'"),
        ("delay=nan", "found 'nan'"),
        ("torque=inf", "found 'inf'"),
    ]:
        with pytest.raises(InputError, match=re.escape(message)):
            parse_perturbations([spec])


def test_the_harness_has_every_kind_stabilized_and_open_loop_with_one_si_parameter() -> None:
    assert set(KINDS) == set(PERTURBATIONS) | {name + OPEN_LOOP for name in PERTURBATIONS}
    for name, spec in PERTURBATIONS.items():
        assert KINDS[name].stabilized and not KINDS[name + OPEN_LOOP].stabilized
        assert KINDS[name].parameters == KINDS[name + OPEN_LOOP].parameters == (spec.parameter,)
        assert spec.si(spec.nominal + spec.step) * spec.per_si == pytest.approx(spec.nominal + spec.step)
    assert PERTURBATIONS["box"].si(10.0) == pytest.approx(0.010)
    assert PERTURBATIONS["floor_uphill"].si(4.0) == pytest.approx(math.radians(4.0))
    assert PERTURBATIONS["delay"].si(8.0) == pytest.approx(0.008)


def test_bad_input_exits_2_naming_it(tmp_path: Path, tulip: Robot) -> None:
    out = tmp_path / "out.json"
    table = synthetic_table(tulip, 0.5)
    table.metadata["robot_model_sha256"] = "f" * 64  # another robot's model
    foreign = tmp_path / "foreign.table.npz"
    foreign.write_bytes(encode_table(table))
    for arguments, message in [
        ([str(foreign)], "robot_model_sha256"),
        ([str(foreign), "--perturbation", "wind=3"], "unknown kind 'wind'"),
        ([str(foreign), "--perturbation", "box=-3"], "found '-3'"),
    ]:
        done = run_gaitlab("robustness", *arguments, "--json", str(out), timeout_s=120)
        assert done.returncode == 2, done.stderr
        assert message in done.stderr and "Traceback" not in done.stderr
        assert not out.exists()


def test_a_run_ending_off_the_plan_fails_with_its_reason() -> None:
    off = SweepPoint(5.0, TrialOutcome(False, 0.12, 0.0))
    turned = SweepPoint(5.0, TrialOutcome(False, 0.01, math.radians(20.0)))
    fell = SweepPoint(5.0, TrialOutcome(True, 0.01, 0.0, "fall at 3.20 s: torso tilt 60 deg"))
    fine = SweepPoint(5.0, TrialOutcome(False, 0.09, math.radians(14.0)))
    assert off.failed and off.reason == "ended 0.12 m off the plan"
    assert turned.failed and turned.reason == "ended 20 deg off the plan"
    assert fell.failed and "torso tilt" in fell.reason
    assert not fine.failed and fine.reason == ""


def test_tables_sharing_a_gait_name_are_named_by_their_paths(tmp_path: Path) -> None:
    paths = [
        tmp_path / "a" / "walk.table.npz",
        tmp_path / "b" / "walk.table.npz",
        tmp_path / "a" / "turn.table.npz",
    ]
    assert table_labels(paths, ["walk", "walk", "turn"]) == ["a/walk.table.npz", "b/walk.table.npz", "turn"]
    assert table_labels(paths[:1] * 2, ["walk"] * 2) == ["walk.table.npz #1", "walk.table.npz #2"]
    held, fell = SweepPoint(2.0, TrialOutcome(False, 0.0, 0.0)), SweepPoint(2.0, TrialOutcome(True, 0.0, 0.0))
    text = format_sweeps(
        [
            ("a/walk.table.npz", [Sweep("walk", "delay", True, [held])]),
            ("b/walk.table.npz", [Sweep("walk", "delay", True, [fell])]),
        ]
    )
    groups = text.split("b/walk.table.npz\n")
    assert len(groups) == 2 and groups[0].startswith("a/walk.table.npz\n")
    assert ">= 2 ms" in groups[0] and "fails at 2 ms" not in groups[0]
    assert "fails at 2 ms" in groups[1] and ">= 2 ms" not in groups[1]


def test_the_command_prints_each_table_of_one_gait_name_as_its_own_group(
    tmp_path: Path, tulip: Robot
) -> None:
    paths = []
    for folder, sway_rad in (("a", 0.0), ("b", 0.02)):
        (tmp_path / folder).mkdir()
        paths.append(tmp_path / folder / "walk_forward.table.npz")
        paths[-1].write_bytes(encode_table(synthetic_table(tulip, 0.3, sway_rad, name="walk_forward")))
    out = tmp_path / "out.json"
    arguments = ("--perturbation", "delay=1", "--mode", "open-loop", "--json", str(out))
    done = run_gaitlab("robustness", *map(str, paths), *arguments, timeout_s=300)
    assert done.returncode == 0, done.stderr
    headers = [line for line in done.stdout.splitlines() if line and not line.startswith(" ")]
    assert headers[:2] == ["a/walk_forward.table.npz", "b/walk_forward.table.npz"]
    assert [line.split()[0] for line in done.stdout.splitlines() if line.startswith("  delay")] == [
        "delay"
    ] * 2
    assert [s["table"] for s in strict_json.loads_strict(out.read_bytes())] == ["walk_forward"] * 2
