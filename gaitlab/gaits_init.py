"""`gaitlab gaits init ROBOT --out DIR`: the shipped behaviours of the reference robot (TULip) scaled
to another robot, each checked as `gaitlab check` checks it.

The scale factors compare the robot with the reference (docs/robots.md, "Gaits for a new robot"):

    s_leg  = leg reach (hip pitch → knee → ankle roll) of the robot / of the reference
    s_foot = contact rectangle length (x) of the robot / of the reference
    s_hip  = standing distance between the sole centres of the robot / of the reference

Every length of a phase file (a key ending `_m`) is multiplied by s_leg, except a walk's
`step_length_m`: forward and backward steps by min(s_leg, s_foot) (the CoM crosses the double
support polygon, which the feet's length bounds), side steps by min(s_leg, s_hip), diagonal ones
by the smaller of both. `com_height_m` keeps the reference's ratio to the standing CoM height.
Angles and durations are kept; `required_static_margin_m` is dropped (the robot's own default holds), and
so are `max_torque_fraction` and the torso roll (`torso_roll_deg`): they fit the reference's motors to
its plan, the robot's own limits decide its reserve.

A scaled walk that `gaitlab check` refuses is tried again, in this order, until one passes: the feet
set wider apart (`step_width_m` = standing width + 2, then 4 cm: narrow hips put the feet too close for
turning or side stepping), then each of those with steps of 1/2 and 1/3 of the length or turn and as
many more swings as keep the total (displacement (N − 1)·Δ, `runtime.phases.compose`). The first
variant that passes is written; when none does, the scaled file is written and its failures reported.
A kick that fails is tried again with 80 % and then 60 % of its scaled reach (the strike moves the
ZMP most: Kestrel's 0.15 m kick keeps 17 mm of the 20 mm its default gains ask for, 0.12 m keeps 25).
"""

from __future__ import annotations

import io
import math
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from ruamel.yaml import YAML

from gaitlab.checks.result import GaitReport, Status
from gaitlab.errors import UsageError
from gaitlab.files import write_atomically
from gaitlab.phases.reach import LegReach
from gaitlab.phases.standing import standing_width_m
from runtime import resources
from runtime.config import load_yaml
from runtime.robot.model import Robot, floor_placement_of_base, load_robot
from runtime.robot.side import SIDES

REFERENCE_ROBOT = "tulip"
"""The robot whose shipped behaviours are scaled."""


@dataclass(frozen=True)
class Scale:
    """The factors of the module docstring, and the CoM height ratio of the reference."""

    leg: float
    foot: float
    hip: float
    com_height_m: float  # standing CoM height of the robot × the reference's com_height / its standing CoM

    def step(self, direction_deg: float) -> float:
        """Factor of a walk's step length in direction `direction_deg` (0 forward, 90 left)."""
        along, across = abs(math.cos(math.radians(direction_deg))), abs(math.sin(math.radians(direction_deg)))
        factors = [self.leg]
        if along > 1e-9:
            factors.append(self.foot)
        if across > 1e-9:
            factors.append(self.hip)
        return min(factors)


def standing_com_height_m(robot: Robot) -> float:
    """Height of the CoM above the floor in the standing posture [m]."""
    base = floor_placement_of_base(robot, robot.q_standing_rad)
    return float(base.act(robot.position_com_in_base_m(robot.q_standing_rad))[2])


def _foot_length_m(robot: Robot) -> float:
    return min(float(np.ptp(robot.contact_corners_in_sole_m(s)[:, 0])) for s in SIDES)


def scale_between(robot: Robot, reference: Robot, reference_com_height_m: float) -> Scale:
    """The factors from `reference` (whose gaits walk at `reference_com_height_m`) to `robot`."""
    reach, reach_ref = LegReach.of(robot).reach_m, LegReach.of(reference).reach_m
    ratio = reference_com_height_m / standing_com_height_m(reference)
    return Scale(
        leg=min(reach[s] for s in SIDES) / min(reach_ref[s] for s in SIDES),
        foot=_foot_length_m(robot) / _foot_length_m(reference),
        hip=standing_width_m(robot) / standing_width_m(reference),
        com_height_m=ratio * standing_com_height_m(robot),
    )


def _scaled(value: Any, factor: float) -> Any:
    if isinstance(value, list):
        return [_scaled(v, factor) for v in value]
    return round(float(value) * factor, 4) if isinstance(value, int | float) else value


def _walk_lengths(data: dict[str, Any], visit: Callable[[Any], Any]) -> None:
    for key, value in list(data.items()):
        if isinstance(value, dict):
            _walk_lengths(value, visit)
        elif isinstance(value, list) and value and isinstance(value[0], dict):
            for item in value:
                _walk_lengths(item, visit)
        elif key.endswith("_m"):
            data[key] = visit(value)


def scale_phase_file(data: dict[str, Any], scale: Scale, robot_reference: str, origin: str) -> dict[str, Any]:
    """A phase file's data (as loaded) for the robot: lengths scaled as the module docstring says."""
    out = _deep_copy(data)
    out["robot"] = robot_reference
    out.pop("required_static_margin_m", None)
    out.pop("max_torque_fraction", None)
    _walk_lengths(out, lambda v: _scaled(v, scale.leg))
    for key in ("walk", "kick"):
        composed = out.get(key)
        if composed is None:
            continue
        composed.pop("torso_roll_deg", None)
        if "step_length_m" in composed:
            factor = scale.step(float(data[key].get("direction_deg", 0.0)))
            composed["step_length_m"] = _scaled(data[key]["step_length_m"], factor)
        if "com_height_m" in composed:
            composed["com_height_m"] = round(scale.com_height_m, 4)
    out["description"] = (
        f"{data.get('description', '')} [Scaled from {origin} by gaitlab gaits init: lengths x{scale.leg:.3f}, "
        f"steps x{scale.step(0):.3f} forward, x{scale.step(90):.3f} sideways.]"
    ).strip()
    return out


def _deep_copy(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _deep_copy(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_deep_copy(v) for v in value]
    return value


REFERENCE_WALK = "walk_backward.yaml"
"""The reference's gait whose CoM height sets the ratio every scaled `com_height_m` keeps: its static
walks' common 0.62 m (walk_forward's long steps walk lower, at 0.60 m, for the knee's reach)."""


WIDENING_M = (0.0, 0.02, 0.04)
"""Extra distance between the feet tried for a walk that fails as scaled [m]."""
SUBDIVISIONS = (1, 2, 3)
"""Steps divided into this many swings each, keeping the total, for a walk that fails as scaled."""


KICK_REACHES = (1.0, 0.8, 0.6)
"""Shares of the scaled reach tried for a kick that fails as scaled."""


def variants(data: dict[str, Any], standing_width_m: float) -> list[dict[str, Any]]:
    """The scaled phase file first, then the retries of the module docstring (walks and kicks)."""
    if "kick" in data:
        out = []
        for share in KICK_REACHES:
            variant = _deep_copy(data)
            variant["kick"]["reach_m"] = round(float(data["kick"]["reach_m"]) * share, 4)
            out.append(variant)
        return out
    walk = data.get("walk")
    if walk is None:
        return [data]
    out = []
    for divide in SUBDIVISIONS:
        for widen in WIDENING_M:
            variant = _deep_copy(data)
            composed = variant["walk"]
            if widen > 0:
                composed["step_width_m"] = round(standing_width_m + widen, 4)
            if divide > 1:
                swings = int(composed["steps"]) - 1
                composed["steps"] = swings * divide + 1
                for key in ("step_length_m", "turn_deg"):
                    if key in composed:
                        composed[key] = round(float(composed[key]) / divide, 6)
            out.append(variant)
    return out


def _yaml_text(data: dict[str, Any], header: str) -> str:
    yaml = YAML(typ="safe", pure=True)
    yaml.default_flow_style = None
    yaml.sort_base_mapping_type_on_output = False  # type: ignore[assignment]  # keep the file's key order
    stream = io.StringIO()
    yaml.dump(data, stream)
    return header + stream.getvalue()


def _schema_modeline(out_dir: Path) -> str:
    """The editor's schema line the shipped phase files start with, where a checkout has the schema."""
    schema = resources.CHECKOUT / "docs" / "schemas" / "phase-file.schema.json"
    if not schema.is_file():
        return ""
    return f"# yaml-language-server: $schema={Path(os.path.relpath(schema, out_dir.resolve())).as_posix()}\n"


def robot_reference(robot: Robot, out_dir: Path) -> str:
    """How a phase file in `out_dir` names the robot: its name when the search path finds this folder,
    else the folder relative to `out_dir`."""
    found = resources.find("robots", robot.name)
    if found is not None and found.resolve() == robot.folder.resolve():
        return robot.name
    relative = os.path.relpath(robot.folder.resolve(), out_dir.resolve())
    return relative if relative.startswith(".") else f"./{relative}"


@dataclass(frozen=True)
class InitResult:
    """One written behaviour and its checks (None when it could not be loaded: `error` says why)."""

    path: Path
    report: GaitReport | None
    error: str | None

    def failures(self) -> list[str]:
        """Each failed check: name, worst against limit, where."""
        if self.report is None:
            return [self.error or "not checked"]
        return [
            f"{r.name}: {r.worst:.4g} against {r.limit:.4g} {r.unit} at t = {r.where.time_s:.2f} s "
            f"({r.where.phase_name}{'; ' + r.where.detail if r.where.detail else ''})"
            for r in self.report.results
            if r.status is Status.FAIL
        ]


def gaits_init(
    robot_name_or_folder: str, out_dir: Path, force: bool = False, jobs: int = 1
) -> list[InitResult]:
    """Write the scaled behaviours into `out_dir` and check each. Raises `UsageError` when files exist."""
    robot = load_robot(robot_name_or_folder)
    reference = load_robot(REFERENCE_ROBOT)
    folder = resources.find("gaits", REFERENCE_ROBOT)
    if folder is None:
        raise UsageError(f"no gaits of the reference robot '{REFERENCE_ROBOT}' on the gait search path")
    sources = sorted(folder.glob("*.yaml"))
    targets = [out_dir / source.name for source in sources]
    existing = [t for t in targets if t.exists()]
    if existing and not force:
        raise UsageError(f"{existing[0]} exists; pass --force to overwrite")
    walk = load_yaml(folder / REFERENCE_WALK).data["walk"]
    scale = scale_between(robot, reference, float(walk["com_height_m"]))
    reference_name = robot_reference(robot, out_dir)
    width = standing_width_m(robot)
    out = []
    for source, target in zip(sources, targets, strict=True):
        data = scale_phase_file(
            load_yaml(source).data, scale, reference_name, f"{REFERENCE_ROBOT}/{source.name}"
        )
        header = _schema_modeline(out_dir) + (
            f"# {target.name} for {robot.name}: written by `gaitlab gaits init`, scaled from {REFERENCE_ROBOT}'s "
            f"{source.name}\n# (docs/robots.md, 'Gaits for a new robot'). Edit freely; `gaitlab check` it.\n"
        )
        tried = variants(data, width)
        checked: list[InitResult] = []
        for variant in tried:
            write_atomically(target, _yaml_text(variant, header).encode())
            checked.append(_check(target, jobs))
            if not checked[-1].failures():
                break
        if checked[-1].failures():  # none passes: the scaled file, with its own failures
            write_atomically(target, _yaml_text(tried[0], header).encode())
            checked.append(checked[0])
        out.append(checked[-1])
    return out


def _check(path: Path, jobs: int) -> InitResult:
    """`gaitlab check` of one phase file, as an `InitResult`."""
    from gaitlab.export import ExportResult, export_all

    (result,) = export_all([path], path.parent, (), jobs)
    if isinstance(result, ExportResult):
        return InitResult(path, result.report, None)
    return InitResult(path, None, "; ".join(f"{p.field}: {p.message}" for p in result.problems[:3]))
