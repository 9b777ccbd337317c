"""Small sweep specs for the tests: variants of the shipped step_forward (8.5 s, about 0.3 s each)."""

from __future__ import annotations

from pathlib import Path

from tests.paths import REPOSITORY

STEP_FORWARD = REPOSITORY / "gaits" / "tulip" / "primitives" / "step_forward.yaml"


def write_spec(folder: Path, variables: str, extra: str = "", name: str = "sweep.yaml") -> Path:
    """A spec over step_forward with the YAML `variables` block (indented two spaces) and `extra` keys."""
    folder.mkdir(parents=True, exist_ok=True)
    spec = folder / name
    spec.write_text(f"base: {STEP_FORWARD}\ntables: none\n{extra}variables:\n{variables}")
    return spec


GRID = (
    "  walk.step_length_m: {values: [0.06, 0.10, 0.30]}\n"
    "  walk.lift_height_m: {range: {start: 0.02, stop: 0.06, step: 0.02}}\n"
)
"""9 variants: 6 pass, the 0.30 m steps cannot be reached (recorded as errors)."""
