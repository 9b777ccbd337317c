"""Sweep specs (`gaitlab sweep SPEC.yaml`): a base phase file and, per variable, the values to try.

A spec is strict YAML validated by the models below (errors name file:line:col and field, like phase
files). Each variable is a dotted path of the base file's walk or kick (`walk.step_length_m`,
`walk.durations_s.single_support`; the names `gaitlab.optimize.variables` accepts, plus the walk's
step length, width, direction, turn, step count, step period and double-support fraction, and for a
`stability: dynamic` gait its `dynamic.*` planning settings) and gives `values` (a list), a `range` (start,
stop inclusive, step) or `random` draws (a distribution, a count and a seed). The variants are every
combination of the variables' values, the first variable varying slowest. Every value is validated
against the phase-file schema here, before anything runs.
"""

from __future__ import annotations

import hashlib
import itertools
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, StrictInt, model_validator

from gaitlab.optimize.variables import POSTURE_VARIABLES, variable_path, with_values_written
from gaitlab.phases.schema import PhaseFile
from gaitlab.robustness import MAX_TRIALS, Distribution, perturbation_set
from runtime.config import PositiveReal, Real, StrictModel, YamlDocument, load_yaml, validate
from runtime.errors import InputError

MAX_VALUES = 1000
"""Values one variable may give (a list, a range's steps, a random count)."""
MAX_VARIANTS = 10_000
"""Variants one sweep may have (the product of the variables' value counts)."""
SWEEP_VARIABLES = (
    *POSTURE_VARIABLES,
    "step_length_m",
    "step_width_m",
    "direction_deg",
    "turn_deg",
    "steps",
    "step_period_s",
    "double_support_fraction",
)
"""What of a walk or kick may be swept besides `durations_s.<phase kind>`."""
DYNAMIC_SWEEP_VARIABLES = (
    "zmp_margin_m",
    "zmp_shift_m",
    "com_bounce_m",
    "com_bounce_phase",
    "max_torque_fraction",
)
"""What of a dynamic gait's `dynamic:` planning settings may be swept."""
INTEGER_VARIABLES = ("steps",)
RANGE_TOLERANCE = 1e-9
"""A range's stop is included when the last step lands within this fraction of a step of it."""


class Range(StrictModel):
    """start, start + step, … up to stop (included)."""

    start: Real
    stop: Real
    step: PositiveReal

    @model_validator(mode="after")
    def _not_empty(self) -> Range:
        if self.stop < self.start:
            raise ValueError(f"empty range: stop {self.stop} is below start {self.start}")
        if (self.stop - self.start) / self.step + 1 > MAX_VALUES:
            raise ValueError(f"the range gives more than {MAX_VALUES} values; take a larger step")
        return self

    def values(self) -> list[float]:
        count = math.floor((self.stop - self.start) / self.step + RANGE_TOLERANCE) + 1
        return [round(self.start + k * self.step, 12) for k in range(count)]


class Random(Distribution):
    """`count` draws of the distribution with `seed` (not clipped: out-of-schema values are refused)."""

    count: Annotated[StrictInt, Field(ge=1, le=MAX_VALUES)]
    seed: StrictInt

    def values(self) -> list[float]:
        return [float(x) for x in self.draw(np.random.default_rng(self.seed), self.count)]


class Variable(StrictModel):
    """The values of one variable: exactly one of `values`, `range` or `random`."""

    values: Annotated[list[Real], Field(min_length=1, max_length=MAX_VALUES)] | None = None
    range: Range | None = None
    random: Random | None = None

    @model_validator(mode="after")
    def _one(self) -> Variable:
        given = [k for k in ("values", "range", "random") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"give exactly one of values, range or random, found {given or 'none'}")
        return self

    def all_values(self) -> list[float]:
        if self.values is not None:
            return list(self.values)
        return self.range.values() if self.range is not None else self.random.values()  # type: ignore[union-attr]


class Robustness(StrictModel):
    """Monte Carlo robustness of every variant that passes its checks (`gaitlab robustness`)."""

    perturbations: str = Field(description="The perturbation set file, relative to this file.")
    trials: Annotated[StrictInt, Field(ge=1, le=MAX_TRIALS)]
    seed: StrictInt = 1


class SweepFile(StrictModel):
    """A sweep: the base phase file and the variables."""

    base: str = Field(description="The phase file the variants are made from, relative to this file.")
    variables: Annotated[dict[str, Variable], Field(min_length=1)]
    tables: Literal["none", "passing", "all"] = Field(
        default="passing", description="Which variants' joint tables are written under tables/."
    )
    robustness: Robustness | None = None


@dataclass(frozen=True)
class Sweep:
    """A validated spec: the base file, the variables' names and every variant's values."""

    spec_path: Path
    spec: SweepFile
    base_path: Path
    base_text: str
    names: tuple[str, ...]
    variants: tuple[tuple[float, ...], ...]
    sha256: str
    """Of the spec and the base file: a resumed sweep must be the same sweep."""

    @property
    def gait_name(self) -> str:
        return self.base_path.stem

    def variant_id(self, index: int) -> str:
        return f"{self.gait_name}-{index:05d}"

    def variant_text(self, index: int) -> str:
        """The phase file of variant `index`: the base with its values and its own name."""
        values: dict[tuple[str, ...], object] = {
            tuple(name.split(".")): value
            for name, value in zip(self.names, self.variants[index], strict=True)
        }
        values[("name",)] = self.variant_id(index)
        return with_values_written(self.base_text, values)


def _typed(name: str, values: list[float]) -> list[float]:
    """Integer variables keep integer values (3, not 3.0); refused when a value is not whole."""
    if name.split(".")[-1] not in INTEGER_VARIABLES:
        return [float(v) for v in values]
    return [int(v) if float(v).is_integer() else v for v in values]


def _validate_values(
    document: YamlDocument, base: YamlDocument, name: str, path: tuple[str, ...], values: list[float]
) -> None:
    """Every value set into the base file must pass the phase-file schema; refused at the variable."""
    for value in sorted(set(values), key=values.index):
        data = dict(base.data)
        node = data
        for part in path[:-1]:
            node[part] = dict(node.get(part) or {})
            node = node[part]
        node[path[-1]] = value
        try:
            validate(PhaseFile, YamlDocument(base.path, data, {}))
        except InputError as error:
            reason = "; ".join(p.message for p in error.problems)
            raise InputError(
                [
                    document.problem(
                        ("variables", name), f"the value {value!r} is refused by {base.path.name}: {reason}"
                    )
                ]
            ) from None


def load_sweep(path: Path) -> Sweep:
    """Read and validate a sweep spec and its base file; InputError (file:line:col) on bad input."""
    document = load_yaml(path)
    spec = validate(SweepFile, document)
    base_path = (path.parent / spec.base).resolve() if not Path(spec.base).is_absolute() else Path(spec.base)
    if not base_path.is_file():
        raise InputError([document.problem(("base",), f"no phase file at {base_path}")])
    base_document = load_yaml(base_path)
    base = validate(PhaseFile, base_document)
    names: list[str] = []
    columns: list[list[float]] = []
    count = 1
    for name, variable in spec.variables.items():
        where = ("variables", name)
        variable_path_ = variable_path(
            base, document, where, name, SWEEP_VARIABLES, ("swept", "sweep"), DYNAMIC_SWEEP_VARIABLES
        )
        values = _typed(name, variable.all_values())
        _validate_values(document, base_document, name, variable_path_, values)
        count *= len(values)
        if count > MAX_VARIANTS:
            raise InputError(
                [
                    document.problem(
                        where, f"the sweep would have more than {MAX_VARIANTS} variants; use fewer values"
                    )
                ]
            )
        names.append(name)
        columns.append(values)
    if spec.robustness is not None:
        perturbation_set(spec.robustness.perturbations, document, ("robustness", "perturbations"))
    base_text = base_path.read_text()
    digest = hashlib.sha256(path.read_bytes() + b"\0" + base_text.encode()).hexdigest()
    variants = tuple(itertools.product(*columns))
    return Sweep(path, spec, base_path, base_text, tuple(names), variants, digest)
