"""`gaitlab robustness`: how much of each perturbation a table survives in MuJoCo, open loop and with
the stabilizer (`runtime.sim.perturbations` says what each perturbation is and what a fall is).

A sweep steps a perturbation away from nominal (first step `Kind.step`, doubling) until the run falls
or `Kind.limit` is reached, then bisects `BISECTIONS` times between the last value held and the
first that fell. With explicit values (`KIND=V1,V2,...`) only those are played. Sweeps are independent
and run on the project's executor (`gaitlab.executor`), one sweep per task.

Stabilized runs need tables of format version 2 (their inverse dynamics and planned contact).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import TYPE_CHECKING, Any

from gaitlab.executor import Executor, LocalExecutor, run_all
from runtime.errors import InputError, did_you_mean
from runtime.sim.perturbation_kinds import PERTURBATIONS, Kind

if TYPE_CHECKING:
    from runtime.robot.model import Robot
    from runtime.table import JointTable

BISECTIONS = 3
"""Bisection steps between the last value held and the first that fell."""


@dataclass(frozen=True)
class Bar:
    """What issue 14 asks the stabilizer to hold of one perturbation."""

    value: float
    text: str


BAR: dict[str, Bar] = {
    "push_swing_side": Bar(60.0, ">= 60 N"),
    "push_stance_side": Bar(60.0, ">= 60 N"),
    "push_forward": Bar(150.0, ">= 150 N"),
    "push_backward": Bar(150.0, ">= 150 N"),
    "delay": Bar(8.0, ">= 8 ms"),
    "box": Bar(10.0, ">= 10 mm"),
    "floor_uphill": Bar(4.0, ">= 4 deg"),
    "floor_downhill": Bar(4.0, ">= 4 deg"),
    "floor_roll_left": Bar(4.0, ">= 4 deg"),
    "floor_roll_right": Bar(4.0, ">= 4 deg"),
    "torque": Bar(0.7, "<= 0.7x"),
}
"""The bar of every perturbation it names; `--perturbation bar` (the default) sweeps these."""


@dataclass(frozen=True)
class Trial:
    """One played value."""

    value: float
    fell: bool
    reason: str
    """Why it counts as a fall ('' when it did not)."""
    distance_error_m: float
    heading_error_deg: float


@dataclass
class Sweep:
    """The trials of one (table, kind, stabilizer on/off) and what they say."""

    table: str
    kind: str
    stabilized: bool
    trials: list[Trial] = field(default_factory=list)

    def _harder(self, trial: Trial) -> float:
        spec = PERTURBATIONS[self.kind]
        return math.copysign(1.0, spec.step) * (trial.value - spec.nominal)

    @property
    def held(self) -> float | None:
        """Hardest value held with no easier value falling (None when even the easiest played fell)."""
        held = None
        for trial in sorted(self.trials, key=self._harder):
            if trial.fell:
                break
            held = trial.value
        return held

    @property
    def first_fall(self) -> Trial | None:
        """The easiest value that fell (None if none did)."""
        falls = [t for t in self.trials if t.fell]
        return min(falls, key=self._harder) if falls else None

    @property
    def meets_bar(self) -> bool | None:
        """Whether the hardest value held reaches the bar (None for a kind without one)."""
        bar = BAR.get(self.kind)
        if bar is None:
            return None
        held = self.held
        return (
            held is not None
            and math.copysign(1.0, PERTURBATIONS[self.kind].step) * (held - bar.value) >= -1e-9
        )


def parse_perturbations(specs: Sequence[str]) -> dict[str, list[float] | None]:
    """`KIND` (swept), `KIND=V1,V2` (those values), `bar` or `all` → kind → values (None: sweep).
    Raises InputError naming the spec for an unknown kind or a negative or non-finite value."""
    chosen: dict[str, list[float] | None] = {}
    for spec in specs or ["bar"]:
        name, _, values_text = spec.partition("=")
        name = name.strip()
        if name in ("all", "bar") and not values_text:
            for kind in PERTURBATIONS if name == "all" else BAR:
                chosen.setdefault(kind, None)
            continue
        if name not in PERTURBATIONS:
            raise InputError.single(
                Path("--perturbation"),
                f"unknown kind '{name}'{did_you_mean(name, PERTURBATIONS)}; expected one of {', '.join(PERTURBATIONS)}, bar, all",
                field=spec,
            )
        chosen[name] = (
            None if not values_text else [_magnitude(name, text, spec) for text in values_text.split(",")]
        )
    return chosen


def _magnitude(kind: str, text: str, spec: str) -> float:
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or value < 0:
        raise InputError.single(
            Path("--perturbation"),
            f"{kind}: expected a finite magnitude >= 0 [{PERTURBATIONS[kind].unit}], found '{text}'",
            field=spec,
        )
    return value


@dataclass(frozen=True)
class SweepTask:
    """One sweep to run (picklable: what a worker process needs)."""

    robot: str
    """Robot name or folder."""
    table: Path
    kind: str
    stabilized: bool
    values: tuple[float, ...] | None


def run_sweep(task: SweepTask) -> Sweep:
    """The trials of one task (a worker's job)."""
    play = _player(task.robot, task.table, task.kind, task.stabilized)
    sweep = Sweep(task.table.name.removesuffix(".table.npz"), task.kind, task.stabilized)
    if task.values is not None:
        sweep.trials = [play(value) for value in task.values]
        return sweep
    sweep.trials = bracket(PERTURBATIONS[task.kind], play)
    return sweep


def bracket(spec: Kind, play: Callable[[float], Trial]) -> list[Trial]:
    """Double the step away from nominal until a fall (or the limit), then bisect `BISECTIONS` times."""
    trials: list[Trial] = []
    held, step = spec.nominal, spec.step
    while True:
        value = held + step
        value = min(value, spec.limit) if step > 0 else max(value, spec.limit)
        trials.append(play(value))
        if trials[-1].fell:
            fell_at = value
            break
        if value == spec.limit:
            return trials
        held, step = value, 2 * step
    for _ in range(BISECTIONS):
        value = 0.5 * (held + fell_at)
        trials.append(play(value))
        if trials[-1].fell:
            fell_at = value
        else:
            held = value
    return trials


def _player(robot_name: str, table_path: Path, kind: str, stabilized: bool) -> Callable[[float], Trial]:
    from runtime.sim.perturbations import KINDS, OPEN_LOOP, judge

    robot, tables = _loaded(robot_name, table_path, stabilized)
    harness = KINDS[kind if stabilized else kind + OPEN_LOOP]
    spec = PERTURBATIONS[kind]

    def play(value: float) -> Trial:
        result = harness.play(robot, tables, {spec.parameter: spec.si(value)}, 0)
        outcome = judge(result, tables)
        return Trial(
            value,
            outcome.fell,
            outcome.reason,
            outcome.distance_error_m,
            math.degrees(outcome.heading_error_rad),
        )

    return play


@lru_cache(maxsize=8)
def _loaded(robot_name: str, table_path: Path, stabilized: bool) -> tuple[Robot, list[JointTable]]:
    """The robot and the table, once per worker (the stabilizer needs a version-2 table)."""
    from runtime.balance.loop import check_playable
    from runtime.robot.model import load_robot
    from runtime.table_validation import load_sequence

    robot = load_robot(robot_name)
    tables = load_sequence([table_path], robot, robot.control_period_s)
    if stabilized:
        check_playable(tables)
    return robot, tables


def run_sweeps(
    robot: str,
    tables: Sequence[Path],
    kinds: dict[str, list[float] | None],
    modes: Sequence[bool],
    executor: Executor | None = None,
    progress: Callable[[int, int, Sweep], None] | None = None,
) -> list[Sweep]:
    """Every (table, kind, mode) sweep, on `executor` (default: this process); in that order."""
    tasks = [
        SweepTask(robot, table, kind, stabilized, None if values is None else tuple(values))
        for table in tables
        for kind, values in kinds.items()
        for stabilized in modes
    ]
    return run_all(executor or LocalExecutor(1), run_sweep, tasks, progress)


def _value(value: float, unit: str) -> str:
    return f"{value:g}x" if unit == "x" else f"{value:g} {unit}"


def _held(sweep: Sweep) -> str:
    """What a sweep held: the hardest value, `>=` it when nothing fell, or where the first fell."""
    unit = PERTURBATIONS[sweep.kind].unit
    held, first = sweep.held, sweep.first_fall
    if held is None:
        return f"falls at {_value(first.value, unit)}" if first is not None else "-"
    return f">= {_value(held, unit)}" if first is None else _value(held, unit)


def format_sweeps(sweeps: list[Sweep]) -> str:
    """One table per gait: each kind with what open loop and the stabilizer hold, and the bar."""
    lines: list[str] = []
    for table in dict.fromkeys(s.table for s in sweeps):
        lines.append(table)
        lines.append(f"  {'perturbation':<18} {'open loop holds':>20} {'stabilized holds':>20}   bar")
        for kind in dict.fromkeys(s.kind for s in sweeps if s.table == table):
            cells = []
            verdict = ""
            for stabilized in (False, True):
                found = [
                    s for s in sweeps if s.table == table and s.kind == kind and s.stabilized == stabilized
                ]
                if not found:
                    cells.append("-")
                    continue
                sweep = found[0]
                cells.append(_held(sweep))
                if stabilized and kind in BAR:
                    verdict = f"{BAR[kind].text}: {'met' if sweep.meets_bar else 'NOT met'}"
                    first = sweep.first_fall
                    if first is not None and not sweep.meets_bar:
                        verdict += f" (at {_value(first.value, PERTURBATIONS[kind].unit)}: {first.reason})"
            lines.append(f"  {kind:<18} {cells[0]:>20} {cells[1]:>20}   {verdict}")
    return "\n".join(lines)


def sweeps_to_json(sweeps: list[Sweep]) -> list[dict[str, object]]:
    """The sweeps as plain data (`--json`; the report reads it back with `sweeps_from_json`)."""
    return [
        {
            "table": s.table,
            "kind": s.kind,
            "unit": PERTURBATIONS[s.kind].unit,
            "stabilized": s.stabilized,
            "held": s.held,
            "meets_bar": s.meets_bar,
            "trials": [asdict(t) for t in s.trials],
        }
        for s in sweeps
    ]


def sweeps_from_json(data: list[dict[str, Any]]) -> list[Sweep]:
    """The inverse of `sweeps_to_json`."""
    return [
        Sweep(
            str(item["table"]),
            str(item["kind"]),
            bool(item["stabilized"]),
            [Trial(**t) for t in item["trials"]],
        )
        for item in data
    ]
