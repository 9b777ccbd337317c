"""Robustness in MuJoCo, the library of `gaitlab robustness`: how often a table survives
perturbations drawn at random (Monte Carlo, a 95 % Wilson interval per gait and per perturbation),
and how much of one perturbation it survives (sweeps, and the balance acceptance thresholds of
docs/balance.md, at the end).

The perturbations themselves are a harness's (the shipped one is `runtime.sim.perturbations`, which
imports nothing of gaitlab). This module takes them through one small interface, stable for harnesses to implement:

- a harness is a module with a mapping `KINDS` (kind name -> `PerturbationKind`);
- a `PerturbationKind` has `parameters` (the names of the values a trial draws, SI units and
  radians: a push's `force_N`, `direction_rad`, `time_fraction`) and
  `play(robot, tables, parameters, seed)`: one MuJoCo playback of the tables under those values
  (`seed` for whatever else the kind draws itself, such as sensor noise), returning the Player's
  `PlaybackResult`;
- gaitlab judges the result (`outcome_of`): a trial survives when it neither falls nor ends more than
  0.10 m or 15 deg off the plan.

A variant of the controller (the stabilizer on or off) is another kind or another harness module. A
perturbation set file (strict YAML, `PerturbationSetFile`; docs/monte-carlo.md) names the harness and,
per perturbation, its kind and a distribution for each parameter. Trials are drawn from one seed, so
a run is reproducible; they run on any executor, a chunk of trials of one table per task (the
table's bytes travel once per chunk, not per trial).
"""

from __future__ import annotations

import importlib
import math
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Literal, Protocol

import numpy as np
from pydantic import Field, model_validator

from gaitlab.executor import Executor
from runtime.config import FieldPath, PositiveReal, Real, StrictModel, YamlDocument, load_yaml, validate
from runtime.errors import InputError, did_you_mean
from runtime.player import PlaybackResult
from runtime.robot.model import Robot
from runtime.sim.perturbation_kinds import OPEN_LOOP, PERTURBATIONS, Kind
from runtime.table import JointTable

Z_95 = 1.959963984540054
"""The standard normal quantile of 97.5 %: a two-sided 95 % interval."""
DEFAULT_HARNESS = "runtime.sim.perturbations"
"""The module whose `KINDS` the perturbation sets use unless they name another."""
MAX_TRIALS = 1000
"""Trials per gait at most (`--trials`, a sweep's robustness)."""
MAX_DISPLACEMENT_ERROR_M = 0.10
MAX_HEADING_ERROR_RAD = math.radians(15)
"""A trial survives when the robot does not fall and ends this close to its planned displacement."""


def wilson_interval(survived: int, trials: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval of a success rate `survived`/`trials` (two-sided, `z` quantile)."""
    if trials <= 0:
        return (0.0, 1.0)
    p = survived / trials
    denominator = 1 + z * z / trials
    centre = (p + z * z / (2 * trials)) / denominator
    half = z * math.sqrt(p * (1 - p) / trials + z * z / (4 * trials * trials)) / denominator
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass(frozen=True)
class TrialOutcome:
    """What one perturbed playback did: fell, and how far it ended from its plan [m, rad]."""

    fell: bool
    displacement_error_m: float
    heading_error_rad: float
    detail: str = ""

    @property
    def survived(self) -> bool:
        return (
            not self.fell
            and self.displacement_error_m <= MAX_DISPLACEMENT_ERROR_M
            and abs(self.heading_error_rad) <= MAX_HEADING_ERROR_RAD
        )


def outcome_of(result: PlaybackResult, tables: list[JointTable]) -> TrialOutcome:
    """A perturbed playback judged against the tables' plan: fell, and how far off it ended."""
    from runtime.playback import planned_displacement

    dx, dy, dyaw = planned_displacement(tables)
    got = result.displacement_xy_m
    error = math.inf if got is None else math.hypot(float(got[0]) - dx, float(got[1]) - dy)
    heading = math.remainder(float(result.heading_change_rad) - dyaw, math.tau)
    events = "; ".join(f"{e.state.value} at {e.time_s:.2f} s: {e.detail}" for e in result.safety_events)
    return TrialOutcome(bool(result.fell), error, heading, events)


class PerturbationKind(Protocol):
    """One kind of perturbation of the harness (on-board types only: the harness lives in
    runtime/sim/ and imports nothing of gaitlab): its parameters (SI units and radians, e.g. a push's
    `force_N`, `direction_rad`, `time_fraction`) and one MuJoCo playback under given values (`seed`:
    of what the kind draws itself, e.g. sensor noise)."""

    @property
    def parameters(self) -> tuple[str, ...]: ...

    def play(
        self, robot: Robot, tables: list[JointTable], parameters: Mapping[str, float], seed: int
    ) -> PlaybackResult: ...


class Distribution(StrictModel):
    """A distribution of one parameter: uniform or loguniform over [low, high], normal(mean, std)."""

    distribution: Literal["uniform", "loguniform", "normal"]
    low: Real | None = None
    high: Real | None = None
    mean: Real | None = None
    std: PositiveReal | None = None

    @model_validator(mode="after")
    def _parameters(self) -> Distribution:
        if self.distribution == "normal":
            if self.mean is None or self.std is None or self.low is not None or self.high is not None:
                raise ValueError("a normal distribution takes mean and std (and no low or high)")
        elif self.low is None or self.high is None or self.mean is not None or self.std is not None:
            raise ValueError(f"a {self.distribution} distribution takes low and high (and no mean or std)")
        elif not self.low < self.high:
            raise ValueError(f"low {self.low} must be below high {self.high}")
        elif self.distribution == "loguniform" and self.low <= 0:
            raise ValueError(f"a loguniform distribution needs low > 0, found {self.low}")
        return self

    def draw(self, rng: np.random.Generator, count: int) -> np.ndarray:
        if self.distribution == "normal":
            return rng.normal(self.mean or 0.0, self.std or 1.0, count)
        low, high = float(self.low or 0.0), float(self.high or 0.0)
        if self.distribution == "uniform":
            return rng.uniform(low, high, count)
        return np.exp(rng.uniform(np.log(low), np.log(high), count))


class PerturbationSpec(StrictModel):
    kind: str = Field(description="A kind of the harness (its `KINDS` key).")
    parameters: dict[str, Distribution] = Field(default_factory=dict)


class PerturbationSetFile(StrictModel):
    """A named set of perturbations: each trial draws one of them (in turn) and its parameters."""

    harness: str = Field(
        default=DEFAULT_HARNESS, description="Module whose KINDS are the perturbation kinds."
    )
    perturbations: Annotated[dict[str, PerturbationSpec], Field(min_length=1)]


@dataclass(frozen=True)
class PerturbationSet:
    name: str
    harness: str
    perturbations: Mapping[str, PerturbationSpec]


def harness_kinds(module: str) -> Mapping[str, PerturbationKind]:
    """The `KINDS` of a harness module: ImportError when it cannot be imported, TypeError naming the
    first entry that is not a `PerturbationKind`."""
    kinds = getattr(importlib.import_module(module), "KINDS", None)
    if not isinstance(kinds, Mapping):
        raise TypeError(f"{module} has no KINDS mapping of perturbation kinds")
    for name, kind in kinds.items():
        parameters = getattr(kind, "parameters", None)
        if not (
            isinstance(parameters, tuple) and all(isinstance(p, str) for p in parameters)
        ) or not callable(getattr(kind, "play", None)):
            raise TypeError(
                f"{module}.KINDS['{name}'] is not a perturbation kind: it needs `parameters` (a tuple of "
                "names) and `play(robot, tables, parameters, seed)` (gaitlab.robustness.PerturbationKind)"
            )
    return kinds


def perturbation_set(
    reference: str, document: YamlDocument | None = None, where: FieldPath = (), text: bytes | None = None
) -> PerturbationSet:
    """Load a perturbation set file (a path, relative to `document`'s folder when given; or its
    contents `text`, shipped to a worker) and check its kinds and parameters against the harness.
    InputError, located, when it cannot be used."""
    base = document.path.parent if document is not None else Path(".")
    path = Path(reference) if Path(reference).is_absolute() else base / reference
    if text is None and not path.is_file():
        problem = f"no perturbation set file at {path}"
        if document is not None:
            raise InputError([document.problem(where, problem)])
        raise InputError.single(path, problem)
    set_document = load_yaml(path, text)
    spec = validate(PerturbationSetFile, set_document)
    try:
        kinds = harness_kinds(spec.harness)
    except (ImportError, TypeError) as error:
        raise InputError(
            [
                set_document.problem(
                    ("harness",), f"cannot use the perturbation harness '{spec.harness}': {error}"
                )
            ]
        ) from None
    for name, perturbation in spec.perturbations.items():
        kind = kinds.get(perturbation.kind)
        if kind is None:
            raise InputError(
                [
                    set_document.problem(
                        ("perturbations", name, "kind"),
                        f"no perturbation kind '{perturbation.kind}'{did_you_mean(perturbation.kind, kinds)}; "
                        f"the harness has {', '.join(sorted(kinds))}",
                    )
                ]
            )
        wrong = sorted(set(perturbation.parameters) ^ set(kind.parameters))
        if wrong:
            parameter = wrong[0]
            raise InputError(
                [
                    set_document.problem(
                        ("perturbations", name, "parameters"),
                        f"'{perturbation.kind}' takes the parameters {', '.join(kind.parameters)}; "
                        f"'{parameter}' is {'unknown' if parameter in perturbation.parameters else 'missing'}",
                    )
                ]
            )
    return PerturbationSet(path.stem, spec.harness, spec.perturbations)


@dataclass(frozen=True)
class Trial:
    """One perturbed playback: which perturbation of the set, and its drawn parameter values."""

    index: int
    perturbation: str
    kind: str
    parameters: tuple[tuple[str, float], ...]
    seed: int
    """Handed to the kind's `play` (from the run's seed and the trial's index)."""


def draw_trials(perturbations: PerturbationSet, trials: int, seed: int) -> list[Trial]:
    """`trials` trials cycling through the set's perturbations, parameters drawn from `seed`."""
    rng = np.random.default_rng(seed)
    names = list(perturbations.perturbations)
    drawn: list[Trial] = []
    for index in range(trials):
        name = names[index % len(names)]
        spec = perturbations.perturbations[name]
        values = tuple((p, float(d.draw(rng, 1)[0])) for p, d in sorted(spec.parameters.items()))
        own = int(np.random.SeedSequence([seed, index]).generate_state(1)[0])
        drawn.append(Trial(index, name, spec.kind, values, own))
    return drawn


@dataclass(frozen=True)
class TrialBatch:
    """A task: some trials of one gait's table, shipped as the table file's bytes."""

    gait: str
    robot: str
    table: bytes
    harness: str
    trials: tuple[Trial, ...]


@dataclass(frozen=True)
class TrialResult:
    gait: str
    trial: Trial
    outcome: TrialOutcome


def table_of(robot_name: str, gait: str, data: bytes) -> tuple[Robot, JointTable]:
    """The robot and a table shipped as its file's bytes, validated as the player would (a worker's)."""
    from runtime.robot.model import load_robot
    from runtime.table import read_table
    from runtime.table_validation import check_sequence, validate_table

    robot = load_robot(robot_name)
    with tempfile.TemporaryDirectory(prefix="gaitlab-trial-") as folder:
        path = Path(folder) / f"{gait}.table.npz"
        path.write_bytes(data)
        table = read_table(path)
        validate_table(table, robot, path, robot.control_period_s)
        check_sequence([(path, table)], robot, robot.control_period_s)
    return robot, table


def run_batch(batch: TrialBatch) -> list[TrialResult]:
    """Play every trial of `batch` (in this process; a worker of any executor)."""
    robot, table = table_of(batch.robot, batch.gait, batch.table)
    kinds = harness_kinds(batch.harness)
    return [
        TrialResult(
            batch.gait,
            trial,
            outcome_of(kinds[trial.kind].play(robot, [table], dict(trial.parameters), trial.seed), [table]),
        )
        for trial in batch.trials
    ]


@dataclass(frozen=True)
class Survival:
    """Survival of one gait under one perturbation (or "all"), with its 95 % Wilson interval."""

    gait: str
    perturbation: str
    trials: int
    survived: int

    @property
    def rate(self) -> float:
        return self.survived / self.trials if self.trials else 0.0

    @property
    def interval(self) -> tuple[float, float]:
        return wilson_interval(self.survived, self.trials)


def survival(results: Sequence[TrialResult]) -> list[Survival]:
    """Per gait, per perturbation and over all of them ("all"), in first-seen order."""
    counts: dict[tuple[str, str], list[int]] = {}
    for result in results:
        for key in ((result.gait, result.trial.perturbation), (result.gait, "all")):
            tally = counts.setdefault(key, [0, 0])
            tally[0] += 1
            tally[1] += result.outcome.survived
    return [Survival(gait, perturbation, n, s) for (gait, perturbation), (n, s) in counts.items()]


def batches(
    tables: Mapping[str, tuple[str, bytes]],
    perturbations: PerturbationSet,
    trials: Sequence[Trial],
    chunk: int,
) -> list[TrialBatch]:
    """Tasks of `chunk` trials each for every gait of `tables` (gait → (robot, table bytes))."""
    return [
        TrialBatch(gait, robot, data, perturbations.harness, tuple(trials[i : i + chunk]))
        for gait, (robot, data) in tables.items()
        for i in range(0, len(trials), max(1, chunk))
    ]


def run_trials(
    executor: Executor,
    tasks: Sequence[TrialBatch],
    progress: Callable[[int, int, list[TrialResult]], None] | None = None,
) -> list[TrialResult]:
    """Every trial's result, in task order; `progress` sees each batch as it finishes."""
    from gaitlab.executor import run_all

    return [result for batch in run_all(executor, run_batch, tasks, progress) for result in batch]


# Sweeps: one perturbation at a time, stepped in magnitude until the table no longer survives
# (`runtime.sim.perturbation_kinds` gives each kind's display unit, nominal value, first step and
# limit). A sweep doubles its step away from nominal until a trial fails (or the limit is reached),
# then bisects `BISECTIONS` times between the last value held and the first that failed; with
# explicit values (`KIND=V1,V2,...`) only those are played. One sweep is one executor task.

BISECTIONS = 3
"""Bisection steps between the last value held and the first that failed."""


@dataclass(frozen=True)
class Bar:
    """What the balance acceptance set asks the stabilizer to hold of one perturbation (in the kind's display unit)."""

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
class SweepPoint:
    """One played value (the kind's display unit) and how the run ended."""

    value: float
    outcome: TrialOutcome

    @property
    def failed(self) -> bool:
        return not self.outcome.survived

    @property
    def reason(self) -> str:
        o = self.outcome
        if o.fell or o.detail:
            return o.detail or "FALL"
        if o.displacement_error_m > MAX_DISPLACEMENT_ERROR_M:
            return f"ended {o.displacement_error_m:.2f} m off the plan"
        return f"ended {math.degrees(abs(o.heading_error_rad)):.0f} deg off the plan" if self.failed else ""


@dataclass
class Sweep:
    """The points of one (table, kind, stabilized or open loop) and what they say."""

    table: str
    kind: str
    stabilized: bool
    points: list[SweepPoint] = field(default_factory=list)

    def _harder(self, point: SweepPoint) -> float:
        spec = PERTURBATIONS[self.kind]
        return math.copysign(1.0, spec.step) * (point.value - spec.nominal)

    @property
    def held(self) -> float | None:
        """Hardest value held with no easier value failing (None when even the easiest played failed)."""
        held = None
        for point in sorted(self.points, key=self._harder):
            if point.failed:
                break
            held = point.value
        return held

    @property
    def first_failure(self) -> SweepPoint | None:
        failures = [p for p in self.points if p.failed]
        return min(failures, key=self._harder) if failures else None

    @property
    def meets_bar(self) -> bool | None:
        """Whether the hardest value held reaches the bar (None for a kind without one)."""
        bar, held = BAR.get(self.kind), self.held
        if bar is None:
            return None
        return (
            held is not None
            and math.copysign(1.0, PERTURBATIONS[self.kind].step) * (held - bar.value) >= -1e-9
        )


def parse_perturbations(specs: Sequence[str]) -> dict[str, list[float] | None]:
    """`KIND` (swept), `KIND=V1,V2` (those values, display units), `bar` or `all` → kind → values
    (None: sweep). InputError naming the spec for an unknown kind or a negative or non-finite value."""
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
                f"unknown kind '{name}'{did_you_mean(name, PERTURBATIONS)}; expected one of "
                f"{', '.join(PERTURBATIONS)}, bar, all",
                field=spec,
            )
        chosen[name] = (
            None if not values_text else [_magnitude(name, t, spec) for t in values_text.split(",")]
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
    """One sweep to run (picklable; the table travels as its file's bytes, workers read no file)."""

    robot: str
    gait: str
    table: bytes
    kind: str
    stabilized: bool
    values: tuple[float, ...] | None
    harness: str = DEFAULT_HARNESS


def run_sweep(task: SweepTask) -> Sweep:
    """The points of one task (a worker's job)."""
    robot, table = table_of(task.robot, task.gait, task.table)
    harness = harness_kinds(task.harness)[task.kind if task.stabilized else task.kind + OPEN_LOOP]
    spec = PERTURBATIONS[task.kind]

    def play(value: float) -> SweepPoint:
        result = harness.play(robot, [table], {spec.parameter: spec.si(value)}, 0)
        return SweepPoint(value, outcome_of(result, [table]))

    points = [play(v) for v in task.values] if task.values is not None else bracket(spec, play)
    return Sweep(task.gait, task.kind, task.stabilized, points)


def bracket(spec: Kind, play: Callable[[float], SweepPoint]) -> list[SweepPoint]:
    """Double the step away from nominal until a failure (or the limit), then bisect `BISECTIONS` times."""
    points: list[SweepPoint] = []
    held, step = spec.nominal, spec.step
    while True:
        value = held + step
        value = min(value, spec.limit) if step > 0 else max(value, spec.limit)
        points.append(play(value))
        if points[-1].failed:
            failed_at = value
            break
        if value == spec.limit:
            return points
        held, step = value, 2 * step
    for _ in range(BISECTIONS):
        value = 0.5 * (held + failed_at)
        points.append(play(value))
        if points[-1].failed:
            failed_at = value
        else:
            held = value
    return points


def run_sweeps(
    executor: Executor,
    tasks: Sequence[SweepTask],
    progress: Callable[[int, int, Sweep], None] | None = None,
) -> list[Sweep]:
    """Every sweep of `tasks` on `executor`, in task order."""
    from gaitlab.executor import run_all

    return run_all(executor, run_sweep, tasks, progress)


def _shown(value: float, unit: str) -> str:
    return f"{value:g}x" if unit == "x" else f"{value:g} {unit}"


def _held(sweep: Sweep) -> str:
    """What a sweep held: the hardest value, `>=` it when nothing failed, or where the first failed."""
    unit = PERTURBATIONS[sweep.kind].unit
    held, first = sweep.held, sweep.first_failure
    if held is None:
        return f"fails at {_shown(first.value, unit)}" if first is not None else "-"
    return f">= {_shown(held, unit)}" if first is None else _shown(held, unit)


@dataclass(frozen=True)
class SweepRow:
    """One kind of one table: what open loop and the stabilizer hold, and the stabilized verdict."""

    kind: str
    open_loop: str
    stabilized: str
    verdict: str
    """`>= 60 N: met`, `... NOT met (at V: why)`, or "" (no bar, or not swept stabilized)."""
    meets_bar: bool | None


def sweep_rows(sweeps: Sequence[Sweep], table: str) -> list[SweepRow]:
    """The rows of `table`'s robustness table, one per kind in first-swept order."""
    rows = []
    for kind in dict.fromkeys(s.kind for s in sweeps if s.table == table):
        cells, verdict, meets = [], "", None
        for stabilized in (False, True):
            found = [s for s in sweeps if (s.table, s.kind, s.stabilized) == (table, kind, stabilized)]
            cells.append(_held(found[0]) if found else "-")
            if found and stabilized and kind in BAR:
                sweep, first = found[0], found[0].first_failure
                meets = sweep.meets_bar
                verdict = f"{BAR[kind].text}: {'met' if meets else 'NOT met'}"
                if first is not None and not meets:
                    verdict += f" (at {_shown(first.value, PERTURBATIONS[kind].unit)}: {first.reason})"
        rows.append(SweepRow(kind, cells[0], cells[1], verdict, meets))
    return rows


def table_labels(paths: Sequence[Path], gaits: Sequence[str]) -> list[str]:
    """A name per table for the printed tables: its gait's name, or, where tables share a gait's
    name, its path relative to the tables' common folder (the argument's position, `#2`, when even
    that is shared: the same file given twice)."""
    folder = Path(os.path.commonpath([p.resolve().parent for p in paths])) if paths else Path()
    shared = {g for g in gaits if gaits.count(g) > 1}
    labels = [
        p.resolve().relative_to(folder).as_posix() if g in shared else g
        for p, g in zip(paths, gaits, strict=True)
    ]
    return [f"{label} #{i + 1}" if labels.count(label) > 1 else label for i, label in enumerate(labels)]


def format_sweeps(tables: Sequence[tuple[str, Sequence[Sweep]]]) -> str:
    """One row group per table (its label and its sweeps, `table_labels`): each kind with what open
    loop and the stabilizer hold, and the bar."""
    lines: list[str] = []
    for label, sweeps in tables:
        lines.append(label)
        lines.append(f"  {'perturbation':<18} {'open loop holds':>20} {'stabilized holds':>20}   bar")
        for table in dict.fromkeys(s.table for s in sweeps):
            for row in sweep_rows(sweeps, table):
                lines.append(f"  {row.kind:<18} {row.open_loop:>20} {row.stabilized:>20}   {row.verdict}")
    return "\n".join(lines) + "\n"
