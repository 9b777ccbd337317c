"""Monte Carlo robustness: how often a table survives perturbations drawn at random, with a 95 %
Wilson interval per gait and per perturbation.

The perturbations themselves are a harness's (issue 14's, in `runtime/sim/`, which imports nothing of
gaitlab). This module takes them through one small interface, stable for harnesses to implement:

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
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal, Protocol

import numpy as np
from pydantic import Field, model_validator

from gaitlab.executor import Executor
from runtime.config import FieldPath, PositiveReal, Real, StrictModel, YamlDocument, load_yaml, validate
from runtime.errors import InputError, did_you_mean
from runtime.player import PlaybackResult
from runtime.robot.model import Robot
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


def run_batch(batch: TrialBatch) -> list[TrialResult]:
    """Play every trial of `batch` (in this process; a worker of any executor)."""
    from runtime.robot.model import load_robot
    from runtime.table import read_table
    from runtime.table_validation import check_sequence, validate_table

    robot = load_robot(batch.robot)
    with tempfile.TemporaryDirectory(prefix="gaitlab-trial-") as folder:
        path = Path(folder) / f"{batch.gait}.table.npz"
        path.write_bytes(batch.table)
        table = read_table(path)
        validate_table(table, robot, path, robot.control_period_s)
        check_sequence([(path, table)], robot, robot.control_period_s)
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
