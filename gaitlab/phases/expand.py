"""`gaitlab expand`: the explicit phase list a phase file means, as a phase file that reloads to it."""

from __future__ import annotations

import json

import numpy as np

from gaitlab import __version__
from gaitlab.phases.gait import Gait

SCHEMA_MODELINE = "# yaml-language-server: $schema=../../docs/schemas/phase-file.schema.json"


SNAP_TO_ZERO = 1e-12
"""Rounding noise below this (e.g. 3.5e-16 deg of yaw after re-expression) is written as 0.0, so that
expanding an expanded file gives the same text."""


def _numbers(values: np.ndarray) -> str:
    return "[" + ", ".join(repr(0.0 if abs(v) < SNAP_TO_ZERO else float(v)) for v in values) + "]"


def expand_to_yaml(gait: Gait) -> str:
    """A phase file with only explicit phases; every number written so that it reads back exactly."""
    if gait.dynamic is None:
        stability = [f"required_static_margin_m: {gait.required_static_margin_m!r}"]
    else:
        settings = gait.dynamic
        stability = [
            "stability: dynamic",
            f"dynamic: {{zmp_margin_m: {settings.zmp_margin_m!r}, zmp_shift_m: {settings.zmp_shift_m!r}, "
            f"com_bounce_m: {settings.com_bounce_m!r}, com_bounce_phase: {settings.com_bounce_phase!r}, "
            f"max_torque_fraction: {settings.max_torque_fraction!r}}}",
            "# The CoM's horizontal path is planned: the x and y of com_in_stance_m below are not used.",
        ]
    lines = [
        SCHEMA_MODELINE,
        f"# Expanded from {gait.source.name} by gaitlab {__version__}.",
        f"robot: {gait.robot_name}",
        f"name: {json.dumps(gait.name)}",
        f"description: {json.dumps(gait.description)}",
        *stability,
        f"ik_gains: {{position_per_s: {gait.ik_gains.position_per_s!r}, orientation_per_s: {gait.ik_gains.orientation_per_s!r}}}",
        "phases:",
    ]
    for index, phase in enumerate(gait.phases):
        end = phase.end
        lines += [
            f"  - name: {json.dumps(phase.name)}  # phase {index}",
            f"    kind: {phase.kind.value}",
            f"    stance: {phase.stance.value}",
            f"    duration_s: {phase.duration_s!r}",
            f"    com_in_stance_m: {_numbers(end.position_com_in_stance_m)}",
            f"    torso_rpy_deg: {_numbers(np.degrees(end.rpy_torso_in_stance_rad))}",
            f"    swing_in_stance_m: {_numbers(end.position_swing_in_stance_m)}",
            f"    swing_rpy_deg: {_numbers(np.degrees(end.rpy_swing_in_stance_rad))}",
        ]
    return "\n".join(lines) + "\n"
