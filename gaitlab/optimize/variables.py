"""The free variables of a phase file (validated against its `optimize:` block), the collocation
samples with the task and the timing affine in them, and the file written back with new values."""

from __future__ import annotations

import io
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from ruamel.yaml import YAML

from gaitlab.errors import OptimizeError
from gaitlab.phases.gait import Gait
from gaitlab.phases.load import gait_from_spec
from gaitlab.phases.schema import (
    DynamicSettings,
    KickDurations,
    KickVariables,
    PhaseFile,
    Stability,
    WalkDurations,
    WalkVariables,
)
from runtime.config import FieldPath, YamlDocument
from runtime.errors import InputError, did_you_mean
from runtime.maths.profile import cosine_profile

POSTURE_VARIABLES = (
    "com_height_m",
    "lateral_com_shift_m",
    "com_forward_m",
    "torso_pitch_deg",
    "torso_roll_deg",
    "lift_height_m",
    "kick_height_m",
    "backswing_m",
    "reach_m",
)
"""Variables that may be freed besides `durations_s.*`: all enter the postures affinely."""


SAMPLE_FRACTIONS = (0.25, 0.5, 0.75, 1.0)


@dataclass(frozen=True)
class FreeVariable:
    path: tuple[str, ...]
    lower: float
    upper: float
    start: float

    @property
    def name(self) -> str:
        return ".".join(self.path)

    @property
    def is_duration(self) -> bool:
        return "durations_s" in self.path


def value_at(spec: PhaseFile, path: tuple[str, ...]) -> object:
    node: object = spec
    for part in path:
        node = getattr(node, part, None)
    return node


def with_values(spec: PhaseFile, values: dict[tuple[str, ...], float]) -> PhaseFile:
    """A copy of `spec` with the dotted-path values replaced (models are frozen: rebuild the chain)."""

    def replace(model: Any, path: tuple[str, ...], value: float) -> Any:
        if len(path) == 1:
            return model.model_copy(update={path[0]: value})
        return model.model_copy(update={path[0]: replace(getattr(model, path[0]), path[1:], value)})

    for path, value in values.items():
        spec = replace(spec, path, value)
    return spec


def variable_path(
    spec: PhaseFile,
    document: YamlDocument,
    where: FieldPath,
    name: str,
    allowed: tuple[str, ...] = POSTURE_VARIABLES,
    verb: tuple[str, str] = ("freed", "free"),
    dynamic: tuple[str, ...] = (),
) -> tuple[str, ...]:
    """The dotted path `name` of a numeric variable of `spec`: `<walk|kick>.<one of allowed>`,
    `<walk|kick>.durations_s.<phase kind>` or, for a dynamic gait, `dynamic.<one of dynamic>`;
    refused at `where` of `document` otherwise (the error says what may be given)."""
    block = "walk" if spec.walk is not None else "kick" if spec.kick is not None else None
    path = tuple(name.split("."))
    planning = set(DynamicSettings.model_fields).intersection(dynamic)
    if spec.stability is not Stability.DYNAMIC:
        planning = set()
    roots = [root for root, given in ((block, block), ("dynamic", planning)) if given]
    if path[0] not in roots:
        offered = " or ".join(f"`{root}.<variable>`" for root in roots) or "`walk|kick.<variable>`"
        raise InputError([document.problem(where, f"variables are {offered} paths, found '{name}'")])
    if path[0] == "dynamic":
        fields, choices, kinds, also = set(DynamicSettings.model_fields), planning, set(), ""
    else:
        fields = set((WalkVariables if block == "walk" else KickVariables).model_fields)
        choices = fields.intersection(allowed)
        kinds = set((WalkDurations if block == "walk" else KickDurations).model_fields)
        also = " or durations_s.<phase kind>"
        if path[1:2] == ("durations_s",) and len(path) == 3 and path[2] in kinds:
            return path
    if len(path) == 2 and path[1] in choices:
        return path
    durations = path[1:2] == ("durations_s",)
    known = kinds if durations else fields
    unknown = "" if path[-1] in known else f"no such variable{did_you_mean(path[-1], sorted(known))}; "
    offered = (
        ", ".join(f"durations_s.{k}" for k in sorted(kinds))
        if durations
        else ", ".join(sorted(choices)) + also
    )
    raise InputError(
        [document.problem(where, f"'{name}' cannot be {verb[0]} ({unknown}{verb[1]} {offered})")]
    )


def free_variables(spec: PhaseFile, document: YamlDocument) -> list[FreeVariable]:
    """The file's free variables, validated: known, numeric, set explicitly, inside their bounds."""
    if spec.optimize is None:
        raise InputError(
            [document.problem((), "no `optimize:` block: mark the free variables and their bounds")]
        )
    found = []
    for name, (lower, upper) in spec.optimize.free.items():
        where = ("optimize", "free", name)
        variable_path(spec, document, where, name)
        found.append(free_variable(spec, document, name, lower, upper))
    return found


def free_variable(
    spec: PhaseFile, document: YamlDocument, name: str, lower: float, upper: float
) -> FreeVariable:
    """The free variable `name` (a dotted path) with bounds, refused unless the file sets it explicitly
    and its value lies inside the bounds."""
    where = ("optimize", "free", name)
    path = tuple(name.split("."))
    value = value_at(spec, path)
    if not isinstance(value, int | float) or isinstance(value, bool):
        raise InputError(
            [document.problem(where, f"set '{name}' explicitly in the file to free it (found {value!r})")]
        )
    if not lower < upper or not lower <= value <= upper:
        raise InputError(
            [
                document.problem(
                    where, f"bounds [{lower}, {upper}] must be increasing and contain the value {value}"
                )
            ]
        )
    return FreeVariable(path, float(lower), float(upper), float(value))


@dataclass(frozen=True)
class CollocationSamples:
    """Collocation samples: phase index, fraction τ, and the affine maps of task and timing in p."""

    phase: np.ndarray
    tau: np.ndarray
    task_base: np.ndarray
    task_gain: np.ndarray
    """(K, 12, n_p): x_d,k = task_base[k] + task_gain[k] @ p."""
    delta_base: np.ndarray
    delta_gain: np.ndarray
    """(K, 12, n_p): xf − x0 of each sample's phase, affine in p."""
    duration_base: np.ndarray
    duration_gain: np.ndarray
    """(n_phases,), (n_phases, n_p): phase durations affine in p."""


def _tasks(gait: Gait, phase: np.ndarray, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    start = np.stack([gait.phases[i].start.vector for i in phase])
    end = np.stack([gait.phases[i].end.vector for i in phase])
    s, _ = cosine_profile(tau)
    return start + s[:, None] * (end - start), end - start


def collocation_samples(
    spec: PhaseFile, document: YamlDocument, variables: list[FreeVariable]
) -> CollocationSamples:
    gait = gait_from_spec(spec, document, check=False)
    count = len(gait.phases)
    phase = np.r_[0, np.repeat(np.arange(count), len(SAMPLE_FRACTIONS))]
    tau = np.r_[0.0, np.tile(SAMPLE_FRACTIONS, count)]
    base, delta = _tasks(gait, phase, tau)
    durations = np.array([p.duration_s for p in gait.phases])
    n = len(variables)
    task_gain, delta_gain = np.zeros((*base.shape, n)), np.zeros((*base.shape, n))
    duration_gain = np.zeros((count, n))
    for j, variable in enumerate(variables):
        step = 0.01 * (variable.upper - variable.lower)
        perturbed = []
        for k in (1, 2):
            other = gait_from_spec(
                with_values(spec, {variable.path: variable.start + k * step}), document, check=False
            )
            if len(other.phases) != count:
                raise OptimizeError(f"{variable.name} changes the number of phases; it cannot be optimized")
            perturbed.append((*_tasks(other, phase, tau), np.array([p.duration_s for p in other.phases])))
        (task1, delta1, time1), (task2, delta2, time2) = perturbed
        for first, second, zero in ((task1, task2, base), (delta1, delta2, delta), (time1, time2, durations)):
            if not np.allclose(second - zero, 2 * (first - zero), atol=1e-9):
                raise OptimizeError(
                    f"{variable.name} does not enter the gait affinely; it cannot be optimized"
                )
        task_gain[:, :, j] = (task1 - base) / step
        delta_gain[:, :, j] = (delta1 - delta) / step
        duration_gain[:, j] = (time1 - durations) / step
    p0 = np.array([v.start for v in variables])
    return CollocationSamples(
        phase,
        tau,
        base - task_gain @ p0,
        task_gain,
        delta - delta_gain @ p0,
        delta_gain,
        durations - duration_gain @ p0,
        duration_gain,
    )


def written_back(path: Path, variables: list[FreeVariable], values: np.ndarray) -> str:
    """The file's text with the new values, comments and layout kept (round-trip YAML)."""
    return with_values_written(
        path.read_text(), {v.path: float(x) for v, x in zip(variables, values, strict=True)}
    )


def with_values_written(text: str, values: dict[tuple[str, ...], object]) -> str:
    """A phase file's `text` with the dotted-path `values` set, comments and layout kept (round-trip
    YAML; the mappings on the way are made when missing)."""
    # ruamel's round-trip loader is safe, and the file was validated (no tags) before
    round_trip = YAML(typ="rt")
    round_trip.preserve_quotes = True
    round_trip.width = 4096
    data = round_trip.load(text)
    for path, value in values.items():
        node = data
        for part in path[:-1]:
            node = node.setdefault(part, {})
        node[path[-1]] = value
    buffer = io.StringIO()
    round_trip.dump(data, buffer)
    return buffer.getvalue()
